#!/usr/bin/env python3
"""Attributes the samples of `perf script --inline -F ip,sym,srcline` to pfbench's own
functions: each sample goes to the innermost frame whose source file is one of ours (inlined
frames included), so time spent in inlined nalgebra/std code counts for the function of ours
that called it. Prints the top functions by share of all samples.

usage: perf script -i perf.data --inline --full-source-path -F ip,sym,srcline | profile-attribute.py [TOP]
"""
import collections
import os
import re
import sys

OURS = re.compile(r"/crates/(pf-[a-z]+/src/[^:]+\.rs)")
FRAME = re.compile(r"^\s+[0-9a-f]+ (.*)$")
LINE = re.compile(r"^\s+(\S+?\.rs):\d+")


def short(sym):
    """The function's name without generic arguments and closure suffixes."""
    depth, out = 0, []
    for ch in sym:
        if ch == "<":
            depth += 1
        elif ch == ">":
            depth -= 1
        elif depth == 0:
            out.append(ch)
    name = "".join(out).replace(" (inlined)", "").strip()
    return re.sub(r"::\{\{?closure[^}]*\}?\}", "", name).split("::")[-1] or sym


GLUE = re.compile(r"^(\{closure#\d+\}|helper|call_mut|call_once|call|for_each|map|sum|fold)$")


def attribute(sample):
    """`file: function` of the innermost frame of ours; a closure or iterator glue is named
    by the function of the same file that encloses it."""
    ours = [(OURS.search(f).group(1), s) for s, f in sample if OURS.search(f)]
    if not ours:
        return f"(outside pfbench) {sample[0][0]}"
    file, name = ours[0]
    if GLUE.match(name):
        outer = next((s for f, s in ours if f == file and not GLUE.match(s)), None)
        if outer:
            return f"{file}: {outer} (closure)"
    return f"{file}: {name}"


def main():
    top = int(sys.argv[1]) if len(sys.argv) > 1 else 12
    counts, total = collections.Counter(), 0
    sample, sym = [], None

    def flush():
        nonlocal total
        if not sample:
            return
        total += 1
        counts[attribute(sample)] += 1

    for raw in sys.stdin:
        if not raw.strip():
            flush()
            sample = []
            continue
        m = FRAME.match(raw)
        if m:
            sym = short(m.group(1))
            continue
        m = LINE.match(raw)
        if m and sym is not None:
            sample.append((sym, m.group(1)))
            sym = None
        elif sym is not None:
            sample.append((sym, "?"))
            sym = None
    flush()
    # Samples outside our code (kernel, allocator, thread pool idle) go by their leaf symbol.
    for key, n in counts.most_common(top):
        print(f"{100.0 * n / max(total, 1):6.2f}%  {key}")
    print(f"({total} samples)")


if __name__ == "__main__":
    main()
