"""Code excerpts for the chapters, taken from the real sources.

A chapter quotes code with a cog block (cog is `pip install cogapp`):

    <!-- [[[cog include("src/camera/camera.cpp", "sensor_point") ]]] -->
    <!-- [[[end]]] -->

and the source marks the excerpt with `// ANCHOR: sensor_point` and
`// ANCHOR_END: sensor_point`. `tools/excerpts sync` fills the blocks in;
`tools/excerpts check` (run by ctest, label `book`) fails when any chapter's
excerpt differs from its source.
"""
import os
import re

import cog

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MARK = re.compile(r"^\s*//\s*ANCHOR(_END)?:\s*(\S+)\s*$")


def extract(path, anchor):
    """Lines between the anchor's markers, other markers left out, dedented;
    with the 1-based line numbers of the first and last line."""
    with open(os.path.join(ROOT, path), encoding="utf-8") as f:
        lines = f.read().split("\n")
    start = end = None
    for i, line in enumerate(lines):
        m = MARK.match(line)
        if m and m.group(2) == anchor:
            if m.group(1) is None and start is None:
                start = i + 1
            elif m.group(1) and start is not None:
                end = i
                break
    if start is None or end is None:
        cog.error(f"{path}: no ANCHOR {anchor} ... ANCHOR_END {anchor}")
    body = [l for l in lines[start:end] if not MARK.match(l)]
    indent = min((len(l) - len(l.lstrip()) for l in body if l.strip()), default=0)
    return [l[indent:] for l in body], start + 1, end


def include(path, anchor, lang="cpp"):
    body, first, last = extract(path, anchor)
    # Links are relative to chapters/, where every chapter lives.
    cog.outl(f"[`{path}`, lines {first}–{last}](../{path}#L{first}-L{last})")
    cog.outl("")
    cog.outl(f"```{lang}")
    for line in body:
        cog.outl(line)
    cog.outl("```")


def include_output(path):
    """The text a project program printed, saved by tools/make-figures (e.g. a
    Markdown table), copied in verbatim."""
    with open(os.path.join(ROOT, path), encoding="utf-8") as f:
        for line in f.read().rstrip("\n").split("\n"):
            cog.outl(line)
