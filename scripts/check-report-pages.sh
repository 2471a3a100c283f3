#!/usr/bin/env bash
# Opens report pages in a real browser (Debian's chromium, headless; installed with apt when
# missing), takes a screenshot of each into target/report-screenshots/, and checks each
# page's DOM as the browser built it: every table of the page's Markdown is there with
# rows, every SVG chart is inline, no script, and every relative link points at a file
# that exists. PAGES="a/index.html b/index.html" checks those (default: every index.html
# under results/, written by `pfbench report results`). CI runs it on a small page.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v chromium > /dev/null; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get install -y -q chromium > /dev/null 2>&1 ||
    { apt-get update -q > /dev/null && apt-get install -y -q chromium > /dev/null; }
fi
shots=target/report-screenshots
mkdir -p "$shots"
pages=${PAGES:-$(find results -name index.html -not -path "*/cases/*" | sort)}
[ -n "$pages" ] || { echo "no pages to check (run pfbench report results first)" >&2; exit 1; }
# Headless chromium in a container: no sandbox, no GPU, no /dev/shm (often too small
# there); it crashes now and then (a segmentation fault seen once in 40 pages), so each
# call gets three tries.
browser() {
  local try
  for try in 1 2 3; do
    if chromium --headless --no-sandbox --disable-gpu --disable-dev-shm-usage \
      --hide-scrollbars "$@" 2> /dev/null; then
      return 0
    fi
    echo "chromium failed (try $try of 3): $*" >&2
  done
  return 1
}
failed=0
for page in $pages; do
  url="file://$(realpath "$page")"
  shot="$shots/$(echo "${page%/index.html}" | tr '/' '_').png"
  browser --window-size=1400,2000 --screenshot="$shot" "$url" > /dev/null
  browser --dump-dom "$url" > "$shots/dom.html"
  if ! python3 scripts/check_page_dom.py "$page" "$shots/dom.html"; then
    failed=1
  fi
done
echo "screenshots in $shots"
exit $failed
