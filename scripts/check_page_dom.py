"""Checks the DOM a browser built from a report page (scripts/check-report-pages.sh).

Usage: check_page_dom.py PAGE DOM. PAGE is the index.html file (for its directory and its
Markdown report), DOM the browser's --dump-dom output. Prints one line per page; exits 1
when a check fails.
"""

import os
import sys
from html.parser import HTMLParser


class Dom(HTMLParser):
    """Counts what the checks need: tables and their rows, inline SVGs, scripts, links."""

    def __init__(self):
        super().__init__()
        self.tables = 0
        self.rows = 0
        self.svgs = 0
        self.figures = 0
        self.scripts = 0
        self.links = []
        self.images = []
        self.sections = set()

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "table":
            self.tables += 1
        elif tag == "tr":
            self.rows += 1
        elif tag == "svg":
            self.svgs += 1
        elif tag == "figure" and attrs.get("id", "").startswith("plot-"):
            self.figures += 1
        elif tag == "img" and "src" in attrs:
            self.images.append(attrs["src"])
        elif tag == "section" and "id" in attrs:
            self.sections.add(attrs["id"])
        elif tag == "script":
            self.scripts += 1
        elif tag == "a" and "href" in attrs:
            self.links.append(attrs["href"])


def markdown_rows(directory):
    """Table rows (header and body) of the directory's Markdown reports, if any."""
    rows = 0
    for name in sorted(os.listdir(directory)):
        if name.endswith(".md") and name != "README.md":
            with open(os.path.join(directory, name), encoding="utf-8") as f:
                rows += sum(1 for l in f if l.startswith("|") and not l.startswith("|---"))
    return rows


def main():
    page, dom_file = sys.argv[1], sys.argv[2]
    directory = os.path.dirname(page)
    dom = Dom()
    with open(dom_file, encoding="utf-8") as f:
        dom.feed(f.read())
    problems = []
    if dom.scripts:
        problems.append(f"{dom.scripts} script elements")
    # A link's fragment (#section) names a place in the file, not a file.
    missing = [
        l for l in dom.links + dom.images
        if "://" not in l and not l.startswith("#")
        and not os.path.exists(os.path.join(directory, l.split("#")[0]))
    ]
    if missing:
        problems.append(f"links to missing files: {missing[:3]}")
    files = os.listdir(directory)
    if "metadata" in dom.sections:  # a report's page
        svg_files = [n for n in files if n.endswith(".svg")]
        if dom.figures != len(svg_files) or dom.svgs < len(svg_files):
            problems.append(
                f"{dom.figures} plots, {dom.svgs} svg elements for {len(svg_files)} SVG files"
            )
        if dom.tables < 2:
            problems.append("no table beside the metadata")
        md = markdown_rows(directory)
        if md and dom.rows < md:
            problems.append(f"{dom.rows} table rows for {md} Markdown rows")
    elif "files" in dom.sections:  # a README's page
        png_files = [n for n in files if n.endswith(".png")]
        if len(dom.images) != len(png_files):
            problems.append(f"{len(dom.images)} images for {len(png_files)} PNG files")
    elif not any(l.endswith("index.html") for l in dom.links):  # an index
        problems.append("an index that links no page")
    status = "FAIL " + "; ".join(problems) if problems else "ok"
    print(f"{page}: {dom.tables} tables, {dom.rows} rows, {dom.svgs} svg, "
          f"{len(dom.links)} links: {status}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
