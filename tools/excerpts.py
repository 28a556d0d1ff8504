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


def matching_lines(path, **patterns):
    """The lines of the file `path` (from the top of the repository) that match one of
    `patterns` (name=regex, tried in order, first match wins): {name: [match, ...]}."""
    found = {name: [] for name in patterns}
    with open(os.path.join(ROOT, path), encoding="utf-8") as f:
        for line in f:
            for name, pattern in patterns.items():
                if m := pattern.match(line):
                    found[name].append(m)
                    break
    return found


def original_table(path):
    """Chapter 10's comparison with the lecture's original code, from the lines
    tools/bench-original printed: the machine, and each round's rates and ratio."""
    machine = re.compile(r"^machine: (.*)$")
    round_line = re.compile(r"^round (\d+): (bdpt|pt)\s+original ([\d.]+) M (\S+)/s\s+edubpt ([\d.]+) M \S+/s\s+"
                            r"ratio ([\d.]+)")
    median = re.compile(r"^(bdpt|pt)\s+edubpt / original: median ([\d.]+) \(range ([\d.]+)-([\d.]+)")
    found = matching_lines(path, machine=machine, round=round_line, median=median)
    where = found["machine"][-1][1] if found["machine"] else None
    rounds = [m.groups() for m in found["round"]]
    medians = {m[1]: m.groups()[1:] for m in found["median"]}
    if not where or not rounds or set(medians) != {"bdpt", "pt"}:
        cog.error(f"{path}: not the output of tools/bench-original")
    names = {"bdpt": "BDPT", "pt": "path tracer"}
    cog.outl(f"Measured on: {where}, {len(rounds) // 2} rounds.")
    cog.outl("")
    cog.outl("| round | | the original | edubpt | edubpt / original |")
    cog.outl("|---|---|---|---|---|")
    for number, algo, original, unit, ours, ratio in rounds:
        cog.outl(f"| {number} | {names[algo]} | {float(original):.3g} M {unit} | {float(ours):.3g} M {unit} "
                 f"| {ratio} |")
    for algo in ("bdpt", "pt"):
        mid, low, high = medians[algo]
        cog.outl(f"| median | {names[algo]} | | | **{mid}** ({low}–{high}) |")


def bench_table(path):
    """Chapter 10's table of speeds, from the lines `edubpt bench` printed (saved
    by tools/make-results.sh), so that no figure is typed by hand: the machine, the
    table, and the BDPT's rays per sample with the share of its time they take."""
    names = {"pt": "path tracer", "lt": "light tracer (`lt`)",
             "lt-connect": "light tracer with connections", "bdpt": "BDPT"}
    machine = re.compile(r"^machine: (.*)$")
    rate = re.compile(r"^(\S+)\s+([\d.]+) M (.+?)/s\s+([\d.]+) M rays/s\s+\(.*; ([\d.]+) M per CPU second\)")
    bare = re.compile(r"^bare (rays4?|shadow)\s+([\d.]+) M rays/s")
    share = re.compile(r"^(\S+)\s+ray rate =\s*([\d.]+) % of the bare rate( \(four at once\))?")
    budget = re.compile(r"^bdpt\s+rays per sample: ([\d.]+) \+ ([\d.]+) shadow rays; at the bare rates they "
                        r"take ([\d.]+) % of its time: at most ([\d.]+) M samples/s")
    found = matching_lines(path, machine=machine, rate=rate, bare=bare, share=share, budget=budget)
    where = found["machine"][-1][1] if found["machine"] else None
    rows = [m.groups() for m in found["rate"]]
    bares = {m[1]: m[2] for m in found["bare"]}
    shares = {m[1]: f"{float(m[2]):.0f} %" + (" (four at once)" if m[3] else "") for m in found["share"]}
    rays = found["budget"][-1].groups() if found["budget"] else None
    if not rows or len(bares) != 3 or not where or not rays:
        cog.error(f"{path}: not the output of `edubpt bench`")
    cog.outl(f"Measured on: {where}.")
    cog.outl("")
    cog.outl("| | per second | per CPU second | rays per second | of the bare ray rate |")
    cog.outl("|---|---|---|---|---|")
    shares["bdpt"] = f"its rays: {float(rays[2]):.0f} % of its time (below)"
    for name, per_second, unit, rays_per_second, per_cpu in rows:
        cog.outl(f"| {names.get(name, name)} | {float(per_second):.3g} M {unit} | {float(per_cpu):.3g} M "
                 f"| {float(rays_per_second):.1f} M | {shares.get(name, '')} |")
    cog.outl(f"| bare `Scene::intersect` | | | {float(bares['rays']):.1f} M | 100 % |")
    cog.outl(f"| bare `Scene::intersect_rays`, four at once | | | {float(bares['rays4']):.1f} M | 100 % |")
    cog.outl(f"| bare `Scene::visible_segments`, four at once | | | {float(bares['shadow']):.1f} M | 100 % |")
    own, shadow, percent, most = rays
    cog.outl("")
    cog.outl(f"A BDPT sample casts {own} rays of its own and {shadow} shadow rays. At the bare rates (its own "
             f"four at once, its shadow rays as `visible_segments`) they take {percent} % of its time: however "
             f"fast everything else became, the rays alone would allow at most {most} M samples a second.")
