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


# ---------------------------------------------------------------------------
# Chapter 11's speed figures: `edubpt bench --engines fast,lesson` (bench.txt) and
# build/chapters/engine (engine-kernels.txt), both written by tools/make-results.sh.

class Figures:
    """Fields for str.format: `{name.field}`, or `{rates[lt-connect].ratio}`."""

    def __init__(self, **fields):
        self.__dict__.update(fields)

    def __getitem__(self, key):
        return self.__dict__[key]


def bench_rates(path):
    """Each algorithm's engine and lesson rates in bench.txt: {name: Figures(fast,
    lesson, unit, fast_cpu, lesson_cpu, ratio)} (rates in M per second), the machine,
    the per-strategy buffers' cost and the BDPT's ray budget."""
    machine = re.compile(r"^machine: (.*)$")
    fast = re.compile(r"^(\S+)\s+([\d.]+) M (.+?)/s\s+[\d.]+ M rays/s\s+\(.*; ([\d.]+) M per CPU second\)\s*$")
    lesson = re.compile(r"^(\S+) lesson\s+([\d.]+) M (.+?)/s\s+[\d.]+ M rays/s\s+\(.*; ([\d.]+) M per CPU second\)"
                        r"\s+fast / lesson = ([\d.]+)\s*$")
    strat = re.compile(r"^bdpt\+strat\s+([\d.]+) M .*\((\d+) MiB\): ([-+]\d+) %")
    budget = re.compile(r"^bdpt\s+rays per sample: ([\d.]+) \+ ([\d.]+) shadow rays; at the bare rates they "
                        r"take ([\d.]+) % of its time: at most ([\d.]+) M samples/s")
    found = matching_lines(path, machine=machine, lesson=lesson, strat=strat, budget=budget, fast=fast)
    rates = {}
    for m in found["fast"]:
        rates[m[1]] = Figures(fast=float(m[2]), unit=m[3], fast_cpu=float(m[4]))
    for m in found["lesson"]:
        if m[1] not in rates:
            cog.error(f"{path}: `{m[1]} lesson` without the engine's line before it")
        r = rates[m[1]]
        r.lesson, r.lesson_cpu, r.ratio = float(m[2]), float(m[4]), float(m[5])
    if not found["machine"] or not found["lesson"] or not found["budget"]:
        cog.error(f"{path}: not the output of `edubpt bench --engines fast,lesson`")
    own, shadow, percent, most = (float(x) for x in found["budget"][-1].groups())
    figures = Figures(machine=found["machine"][-1][1], rates=rates,
                      budget=Figures(own=own, shadow=shadow, percent=percent, most=most))
    if found["strat"]:
        rate, mib, change = found["strat"][-1].groups()
        figures.strategies = Figures(rate=float(rate), mib=int(mib), change=int(change))
    return figures


def bench_text(path, template):
    """`template` formatted with bench.txt's figures (bench_rates): a sentence whose
    numbers come from the file, e.g. "{rates[pt].ratio:.2f}", "{budget.percent:.0f}"."""
    for line in template.format_map(bench_rates(path).__dict__).split("\n"):
        cog.outl(line)


def lesson_table(path):
    """Chapter 11's overall figure: each algorithm with the lesson's code and with
    the engine, from the lines `edubpt bench --engines fast,lesson` printed."""
    names = {"pt": "path tracer", "lt": "light tracer (`lt`)", "lt-connect": "light tracer with connections",
             "bdpt": "BDPT"}
    f = bench_rates(path)
    cog.outl(f"Measured on: {f.machine}.")
    cog.outl("")
    cog.outl("| | the lesson | the engine | engine / lesson | per CPU second: lesson, engine |")
    cog.outl("|---|---|---|---|---|")
    for name, r in f.rates.items():
        if not hasattr(r, "lesson"):
            continue
        cog.outl(f"| {names.get(name, name)} | {r.lesson:.3g} M {r.unit}/s | {r.fast:.3g} M {r.unit}/s "
                 f"| **{r.ratio:.2f}** | {r.lesson_cpu:.3g} M, {r.fast_cpu:.3g} M |")


KERNEL = re.compile(r"^kernel: (\w+) \| ([^|]+) \| ([^|]+) \| ns per ([^|]+) \| before (\S+) \| after (\S+) \| "
                    r"speedup (\S+) \((\S+)-(\S+)\)$")
FACT = re.compile(r"^fact: (\w+) = (\S+) \| (.+)$")


def engine_kernels(path):
    """build/chapters/engine's lines: {name: Figures(before, after, unit, before_ns,
    after_ns, speedup, low, high)}, the facts {name: value}, the machine and settings."""
    found = matching_lines(path, machine=re.compile(r"^machine: (.*)$"), settings=re.compile(r"^settings: (.*)$"),
                           kernel=KERNEL, fact=FACT)
    if not found["machine"] or not found["settings"] or not found["kernel"]:
        cog.error(f"{path}: not the output of build/chapters/engine")
    kernels = {m[1]: Figures(before=m[2].strip(), after=m[3].strip(), unit=m[4].strip(), before_ns=float(m[5]),
                             after_ns=float(m[6]), speedup=float(m[7]), low=float(m[8]), high=float(m[9]))
               for m in found["kernel"]}
    facts = {m[1]: float(m[2]) for m in found["fact"]}
    rounds = re.match(r"(\d+) rounds?", found["settings"][-1][1])
    return kernels, facts, found["machine"][-1][1], found["settings"][-1][1], int(rounds[1]) if rounds else 0


def code_names(text):
    """`name` around the function names of a form's description ("Scene::visible, one ...")."""
    name = r"[A-Za-z_][A-Za-z_0-9]*"
    return re.sub(rf"(-f[a-z-]+=\w+|\b{name}(?:::{name})*\([^)]*\)|\b{name}::{name}|\b[a-z]+_[a-z_0-9]+)",
                  r"`\1`", text)


def ns(x):
    """A time in ns as the tables print it: whole ns from 100 on, else three digits."""
    return f"{x:.0f}" if x >= 100 else f"{x:.3g}"


def kernel_table(path, names=None, header=True):
    """The table of build/chapters/engine's kernels (all, or those in `names`), after
    the machine and the settings unless header=False."""
    kernels, _, machine, settings, _ = engine_kernels(path)
    if header:
        cog.outl(f"Measured on: {machine}; {settings}.")
        cog.outl("")
    cog.outl("| kernel | before | after | ns per | before, ns | after, ns | before / after (range) |")
    cog.outl("|---|---|---|---|---|---|---|")
    for name in names or kernels:
        if name not in kernels:
            cog.error(f"{path}: no kernel {name}")
        k = kernels[name]
        cog.outl(f"| `{name}` | {code_names(k.before)} | {code_names(k.after)} | {k.unit} | {ns(k.before_ns)} "
                 f"| {ns(k.after_ns)} | **{k.speedup:.2f}** ({k.low:.2f}–{k.high:.2f}) |")


def engine_text(path, template):
    """`template` formatted with build/chapters/engine's figures: `{pt_four_paths.speedup:.2f}`
    for a kernel's field, `{fp_contract_changes:.2f}` for a fact (`{fp_contract_changes_pct:.0f} %` in percent), `{rounds}`, `{machine}`."""
    kernels, facts, machine, settings, rounds = engine_kernels(path)
    fields = dict(kernels)
    fields.update(facts)
    fields.update({f"{name}_pct": 100 * value for name, value in facts.items()})  # "{x_pct:.0f} %"
    fields.update(machine=machine, settings=settings, rounds=rounds)
    for line in template.format_map(fields).split("\n"):
        cog.outl(line)


def kernel_sentence(path, name):
    """One kernel of build/chapters/engine as a sentence: both forms, their times and
    the median ratio with its range."""
    kernels, _, _, _, rounds = engine_kernels(path)
    if name not in kernels:
        cog.error(f"{path}: no kernel {name}")
    k = kernels[name]
    cog.outl(f"*Measured* (`build/chapters/engine`, kernel `{name}`, median of {rounds} rounds): "
             f"{code_names(k.before)}, {ns(k.before_ns)} ns per {k.unit}; {code_names(k.after)}, "
             f"{ns(k.after_ns)} ns; before / after **{k.speedup:.2f}** ({k.low:.2f}–{k.high:.2f}).")
