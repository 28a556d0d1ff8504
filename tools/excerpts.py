"""Code excerpts for the chapters, taken from the real sources.

A chapter quotes code with a cog block (cog is `pip install cogapp`):

    <!-- [[[cog include("src/camera/camera.cpp", "sensor_point") ]]] -->
    <!-- [[[end]]] -->

and the source marks the excerpt with `// ANCHOR: sensor_point` and
`// ANCHOR_END: sensor_point`. `tools/excerpts sync` fills the blocks in;
`tools/excerpts check` (run by ctest, label `book`) fails when any chapter's
excerpt differs from its source.
"""
import csv
import json
import math
import os
import re
import statistics
import string

from tool_common import BENCH_RAY_BUDGET

try:
    import cog  # inside cog; the lint below (python3 tools/excerpts.py) runs without it
except ImportError:
    cog = None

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


def output_lines(path, start=None, stop=None):
    """The lines of a program's saved output (chapters/results/NAME.txt): all of
    them, or from the first line that contains `start` up to, not including, the
    next line that contains `stop`; blank lines at both ends left out."""
    with open(os.path.join(ROOT, path), encoding="utf-8") as f:
        lines = f.read().rstrip("\n").split("\n")
    if start is not None:
        first = next((i for i, line in enumerate(lines) if start in line), None)
        if first is None:
            cog.error(f"{path}: no line contains {start!r}")
        lines = lines[first:]
    if stop is not None:
        last = next((i for i, line in enumerate(lines) if i > 0 and stop in line), None)
        if last is None:
            cog.error(f"{path}: no line after the start contains {stop!r}")
        lines = lines[:last]
    while lines and not lines[0].strip():
        lines.pop(0)
    while lines and not lines[-1].strip():
        lines.pop()
    return lines


def include_output(path, start=None, stop=None):
    """The text a project program printed, saved by tools/make-figures (e.g. a
    Markdown table), copied in verbatim (all of it, or the part output_lines picks)."""
    for line in output_lines(path, start, stop):
        cog.outl(line)


def program_output(path, start=None, stop=None):
    """A program's saved output as a fenced block under a link to its file: the
    chapters' program output, made by tools/make-figures and rerun by
    tests/test_book.cpp."""
    # Links are relative to chapters/, where every chapter lives.
    cog.outl(f"[`{path}`](../{path})")
    cog.outl("")
    cog.outl("```")
    include_output(path, start, stop)
    cog.outl("```")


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


def original_rates(path):
    """Every line of tools/bench-original's output: {name: Figures(base, base_name, unit,
    ours, median, low, high, rounds)} per rate line (bdpt, bdpt-lesson, pt, ..., lt-connect: the
    medians of each rate over the rounds, and each round's Figures(number, base, ours, ratio)), the equal-samples and equal-time errors
    {kind: Figures(original, ours, ratio, original_spp, ours_spp, seconds)}, the machine,
    the settings and the reference's line."""
    round_line = re.compile(r"^round (\d+): (\S+)\s+(original|lesson)\s+([\d.]+) M (.+?)/s\s+edubpt ([\d.]+) M "
                            r".+?/s\s+ratio ([\d.]+)")
    median = re.compile(r"^(\S+)\s+edubpt / (original|lesson): median ([\d.]+) \(range ([\d.]+)-([\d.]+)")
    error = re.compile(r"^error: bdpt equal ((?:samples|time)(?:, sobol)?)\s+"
                       r"original relMSE (\S+) \((\d+) spp(?: in ([\d.]+) s)?\)\s+edubpt relMSE (\S+) \((\d+) spp\)\s+ratio (\S+)")
    found = matching_lines(path, machine=re.compile(r"^machine: (.*)$"), settings=re.compile(r"^settings: (.*)$"),
                           load=re.compile(r"^load: (.*)$"), reference=re.compile(r"^reference: (.*)$"),
                           round=round_line, median=median, error=error)
    if not found["machine"] or not found["settings"] or not found["round"] or not found["median"]:
        cog.error(f"{path}: not the output of tools/bench-original")
    per_name = {}
    for m in found["round"]:
        per_name.setdefault(m[2], []).append(m)
    rates = {}
    for m in found["median"]:
        rounds = per_name.get(m[1], [])
        if not rounds:
            cog.error(f"{path}: a median of {m[1]} without its rounds")
        rates[m[1]] = Figures(base_name=m[2], unit=rounds[0][5], base=statistics.median(float(r[4]) for r in rounds),
                              ours=statistics.median(float(r[6]) for r in rounds), median=float(m[3]),
                              low=float(m[4]), high=float(m[5]),
                              rounds=[Figures(number=int(r[1]), base=float(r[4]), ours=float(r[6]), ratio=float(r[7]))
                                      for r in rounds])
    errors = {m[1]: Figures(original=float(m[2]), original_spp=int(m[3]), seconds=float(m[4]) if m[4] else None,
                            ours=float(m[5]), ours_spp=int(m[6]), ratio=float(m[7])) for m in found["error"]}
    return Figures(rates=rates, errors=errors, rays_alone=rays_alone_bound(path, rates), machine=found["machine"][-1][1],
                   settings=found["settings"][-1][1], load=found["load"][-1][1] if found["load"] else None,
                   reference=found["reference"][-1][1] if found["reference"] else None)


def rays_alone_bound(path, rates):
    """tools/bench-original's "bdpt rays alone" rounds (None if it printed none): the
    bound that the BDPT's rays alone, at the bare ray rates, set on its rate, as
    Figures(median, low, high) times the original's rate, the median bound `most` (M
    samples/s) and rays' share of the engine's time now, `percent`; and, round by round
    and then the median, the rays' share of the time at ten times the original's rate,
    `share_at_ten` (%), and how many times less than now everything but the rays would
    have to cost there, `rest_factor`."""
    line = re.compile(r"^round (\d+): bdpt rays alone  [\d.]+ \+ [\d.]+ shadow rays per sample, at the bare ray "
                      r"rates (\d+) % of the engine's time: at most ([\d.]+) M samples/s, ([\d.]+) times the "
                      r"original's rate$")
    found = matching_lines(path, bound=line)["bound"]
    if not found:
        return None
    bdpt = {r.number: r for r in rates["bdpt"].rounds}
    shares, factors = [], []
    for m in found:
        r, most = bdpt[int(m[1])], float(m[3])
        ten_times = 10 * r.base  # M samples/s
        shares.append(100 * ten_times / most)
        # Per sample: what is not the rays' time now, and what would be left for it.
        factors.append((1 / r.ours - 1 / most) / (1 / ten_times - 1 / most))
    ratios = [float(m[4]) for m in found]
    return Figures(median=statistics.median(ratios), low=min(ratios), high=max(ratios),
                   most=statistics.median(float(m[3]) for m in found),
                   percent=statistics.median(float(m[2]) for m in found),
                   share_at_ten=statistics.median(shares), rest_factor=statistics.median(factors))


def rays_alone_text(path):
    """Chapter 11's paragraph on what ten times the original's BDPT would take, from
    tools/bench-original's "bdpt rays alone" lines (rays_alone_bound)."""
    f = original_rates(path)
    b = f.rays_alone
    if b is None:
        cog.error(f"{path}: no `bdpt rays alone` lines of tools/bench-original")
    cog.outl(f"Cast at the bare ray rates, a BDPT sample's rays alone would allow at most {b.most:.2f} M samples/s "
             f"on these threads: {b.median:.1f} times the original's rate (the median of the rounds; range "
             f"{b.low:.1f}–{b.high:.1f}). No bookkeeping around the rays can pass that bound.")
    if b.share_at_ten >= 100:
        cog.outl(f"Ten times the original's rate lies beyond it: the rays alone would take {b.share_at_ten:.0f} % "
                 f"of the time that rate allows.")
        return
    cog.outl(f"At ten times the original's rate the rays would take {b.share_at_ten:.0f} % of the engine's time, "
             f"where they take {b.percent:.0f} % now, and everything else a sample does (its vertices, directions "
             f"and pdfs, the connections' contributions and weights, the splats) would have to cost "
             f"{b.rest_factor:.1f} times less than it does.")


def original_summary(path):
    """Chapter 11's table of every ratio to the lecture's original code: each algorithm
    with the engine and with the lesson against the original (lt-connect, which the
    original lacks, the engine against the lesson), then the BDPT's relMSE at equal
    samples and at equal time, from tools/bench-original's output."""
    names = {"bdpt": "BDPT", "pt": "path tracer", "lt": "light tracer (`lt`)",
             "lt-connect": "light tracer with connections"}
    f = original_rates(path)
    cog.outl(f"Measured on: {f.machine}; {f.settings}" + (f"; load {f.load}." if f.load else "."))
    cog.outl("")
    cog.outl("| | code | against | its rate | edubpt's rate | edubpt / it (range) |")
    cog.outl("|---|---|---|---|---|---|")
    for name, r in f.rates.items():
        algo = name.removesuffix("-lesson")
        code = "the lesson" if name.endswith("-lesson") else "the engine"
        against = "the original" if r.base_name == "original" else "the lesson"
        cog.outl(f"| {names.get(algo, algo)} | {code} | {against} | {r.base:.3g} M {r.unit}/s "
                 f"| {r.ours:.3g} M {r.unit}/s | **{r.median:.2f}** ({r.low:.2f}–{r.high:.2f}) |")
    if not f.errors:
        return
    cog.outl("")
    cog.outl(f"The reference: {f.reference}.")
    cog.outl("")
    cog.outl("| BDPT, relMSE of luminance | the original | edubpt's engine | edubpt / original |")
    cog.outl("|---|---|---|---|")
    for kind, e in f.errors.items():
        when = f"equal time ({e.seconds:.3g} s)" if kind.startswith("time") else "equal samples"
        if kind.endswith("sobol"):
            when += ", sobol sampler"
        cog.outl(f"| {when} | {e.original:.3g} ({e.original_spp} spp) | {e.ours:.3g} ({e.ours_spp} spp) "
                 f"| **{e.ratio:.3f}** |")


def original_text(path, template):
    """`template` formatted with tools/bench-original's figures (original_rates):
    "{rates[bdpt].median:.2f}", "{errors[time].ratio:.3f}"."""
    for line in template.format_map(original_rates(path).__dict__).split("\n"):
        cog.outl(line)


def bdpt_profile(path):
    """tools/profile-bdpt's lines: Figures(settings, total, mispredicted, functions
    [(name, percent, per_sample, mispredicted per sample)], parts {name: Figures(percent,
    per_sample)})."""
    found = matching_lines(path, settings=re.compile(r"^profile: (.*)$"),
                           total=re.compile(r"^total: (\d+) instructions per sample, ([\d.]+) mispredicted "
                                            r"branches per sample$"),
                           function=re.compile(r"^function: (.+?) \| ([\d.]+) % \| (-?\d+) per sample \| "
                                               r"(-?[\d.]+) mispredicted per sample$"),
                           part=re.compile(r"^part: (.+?) \| ([-\d.]+) % \| (-?\d+) per sample$"))
    if not found["settings"] or not found["total"] or not found["function"] or not found["part"]:
        cog.error(f"{path}: not the output of tools/profile-bdpt")
    return Figures(settings=found["settings"][-1][1], total=int(found["total"][-1][1]),
                   mispredicted=float(found["total"][-1][2]),
                   functions=[(m[1], float(m[2]), int(m[3]), float(m[4])) for m in found["function"]],
                   parts={m[1]: Figures(percent=float(m[2]), per_sample=int(m[3])) for m in found["part"]})


def profile_table(path, what="parts"):
    """Chapter 11's breakdown of the engine's BDPT sample (tools/profile-bdpt): its
    parts (what="parts") or its functions (what="functions"), share and instructions."""
    f = bdpt_profile(path)
    if what == "parts":
        cog.outl(f"Counted: {f.settings}; {f.total} instructions per sample in all.")
        cog.outl("")
        cog.outl("| part of the sample | share of its instructions | instructions per sample |")
        cog.outl("|---|---|---|")
        for name, part in f.parts.items():
            cog.outl(f"| {name} | **{part.percent:.1f} %** | {part.per_sample} |")
        return
    cog.outl("| function (what LTO left of it) | share | instructions per sample | mispredicted branches per sample |")
    cog.outl("|---|---|---|---|")
    for name, percent, per_sample, mispredicted in f.functions:
        cog.outl(f"| `{name}` | {percent:.1f} % | {per_sample} | {mispredicted:.2f} |")


def profile_text(path, template):
    """`template` formatted with tools/profile-bdpt's figures: "{total}",
    "{parts[shadow rays].percent:.0f}"."""
    for line in template.format_map(bdpt_profile(path).__dict__).split("\n"):
        cog.outl(line)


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
    budget = BENCH_RAY_BUDGET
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
    cog.outl(f"| bare `SceneLanes::intersect_rays`, four at once | | | {float(bares['rays4']):.1f} M | 100 % |")
    cog.outl(f"| bare `SceneLanes::visible_from`, four sharing one end | | | {float(bares['shadow']):.1f} M | 100 % |")
    own, shadow, percent, most = rays
    cog.outl("")
    cog.outl(f"A BDPT sample casts {own} rays of its own and {shadow} shadow rays. At the bare rates (its own "
             f"four at once, its shadow rays as `visible_from`) they take {percent} % of its time: however "
             f"fast everything else became, the rays alone would allow at most {most} M samples a second.")


def lesson_original_table(path):
    """Chapter 11's figure of the lesson's BDPT against the lecture's original code:
    the `bdpt-lesson` rounds and median of tools/bench-original's output (original_rates)."""
    f = original_rates(path)
    lesson = f.rates.get("bdpt-lesson")
    if not lesson or lesson.base_name != "original":
        cog.error(f"{path}: no `bdpt-lesson` lines of tools/bench-original")
    cog.outl(f"Measured on: {f.machine}; {f.settings}" + (f"; load {f.load}." if f.load else "."))
    cog.outl("")
    cog.outl("| round | the original's BDPT | the lesson's BDPT | lesson / original |")
    cog.outl("|---|---|---|---|")
    for r in lesson.rounds:
        cog.outl(f"| {r.number} | {r.base:.3g} M samples/s | {r.ours:.3g} M samples/s | {r.ratio:.2f} |")
    cog.outl(f"| median | | | **{lesson.median:.2f}** ({lesson.low:.2f}–{lesson.high:.2f}) |")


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
    budget = BENCH_RAY_BUDGET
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


# ---------------------------------------------------------------------------
# Chapter 10's tables and figures, from what `edubpt converge` wrote and
# tools/make-results.sh copied to chapters/results/: SCENE-summary.csv (a row per
# run of each study) and SCENE-reference.json (how the reference was made).

def summary_runs(path):
    """SCENE-summary.csv as {study: {run: Figures}}, numbers as floats (None when empty)."""
    studies = {}
    with open(os.path.join(ROOT, path), encoding="utf-8", newline="") as f:
        for row in csv.DictReader(f):
            fields = {}
            for key, value in row.items():
                name = key.replace("-", "_")  # seconds_to_1e-2: seconds_to_1e_2
                try:
                    fields[name] = float(value) if value != "" else None
                except ValueError:
                    fields[name] = value
            studies.setdefault(row["study"], {})[row["algorithm"]] = Figures(**fields)
    return studies


def scene_results(scene):
    """One scene's results: .alg, .heur (by heuristic name), .length, .lens (by run),
    .ref (reference.json), .ref_pinhole when the lens study made one, .meta (the
    run's meta.json: machine, threads, date, seed) and .rise(run): the largest rise
    of the relMSE between two checkpoints (convergence.csv)."""
    studies = summary_runs(f"chapters/results/{scene}-summary.csv")
    figures = Figures(alg=studies.get("algorithms", {}), length=studies.get("path-length", {}),
                      lens=studies.get("lens", {}),
                      heur={run.split("=")[-1]: r for run, r in studies.get("heuristics", {}).items()})
    for name, attribute in (("reference", "ref"), ("reference-pinhole", "ref_pinhole"), ("meta", "meta")):
        record = os.path.join(ROOT, f"chapters/results/{scene}-{name}.json")
        if os.path.exists(record):
            with open(record, encoding="utf-8") as f:
                setattr(figures, attribute, Figures(**json.load(f)))
    figures.rise = lambda run: largest_rise(f"chapters/results/{scene}-convergence.csv", run)
    return figures


def sampler_results(scene):
    """The sampler study of one scene (tools/make-results.sh sampler): {run: Figures} from
    SCENE-sampler-summary.csv, each run with .equal_spp: the relMSE of the other sampler's
    run at this run's final samples per pixel, interpolated log-log along its
    checkpoints (SCENE-sampler-convergence.csv), and .meta (SCENE-sampler-meta.json)."""
    runs = summary_runs(f"chapters/results/{scene}-sampler-summary.csv").get("sampler", {})
    with open(os.path.join(ROOT, f"chapters/results/{scene}-sampler-convergence.csv"), encoding="utf-8",
              newline="") as f:
        rows = list(csv.DictReader(f))

    def rel_mse_at(run, spp):
        points = [(float(r["spp"]), float(r["rel_mse"])) for r in rows if r["algorithm"] == run]
        for (s0, e0), (s1, e1) in zip(points, points[1:]):
            if s0 <= spp <= s1 and e0 > 0 and e1 > 0:
                f = 0 if s1 == s0 else (math.log(spp) - math.log(s0)) / (math.log(s1) - math.log(s0))
                return math.exp(math.log(e0) + f * (math.log(e1) - math.log(e0)))
        return None

    for name, run in runs.items():
        other = name.split(":")[0] if ":sampler=sobol" in name else name + ":sampler=sobol"
        run.equal_spp = rel_mse_at(other, run.spp) if other in runs else None
    with open(os.path.join(ROOT, f"chapters/results/{scene}-sampler-meta.json"), encoding="utf-8") as f:
        meta = Figures(**json.load(f))
    return Figures(runs=runs, meta=meta,
                   gain=lambda algo: runs[algo].rel_mse / runs[algo + ":sampler=sobol"].rel_mse,
                   gain_spp=lambda algo: (runs[algo + ":sampler=sobol"].equal_spp or math.nan)
                   / runs[algo + ":sampler=sobol"].rel_mse)


def sampler_table(scene):
    """Chapter 10's "Stratified samples" table of one scene: each algorithm with the
    independent and the sobol sampler at equal time, and the two at equal samples."""
    R = sampler_results(scene)
    seconds = R.meta.seconds
    cog.outl(f"| algorithm | independent: spp in {seconds:g} s, relMSE | sobol: spp, relMSE "
             "| independent / sobol relMSE, equal time | the same at sobol's spp |")
    cog.outl("|---|---|---|---|---|")
    for algo in ("pt", "lt", "lt-connect", "bdpt"):
        if algo not in R.runs:
            continue
        a, b = R.runs[algo], R.runs[algo + ":sampler=sobol"]
        at_spp = f"{R.gain_spp(algo):.2f}" if b.equal_spp else "–"
        cog.outl(f"| `{algo}` | {a.spp:.0f}, {a.rel_mse:.3g} | {b.spp:.0f}, {b.rel_mse:.3g} "
                 f"| {R.gain(algo):.2f} | {at_spp} |")


def largest_rise(path, run):
    """The largest rise of a run's relMSE from one checkpoint to the next in
    SCENE-convergence.csv: Figures(before, after, seconds_before, seconds_after)."""
    with open(os.path.join(ROOT, path), encoding="utf-8", newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["algorithm"] == run]
    best = None
    for a, b in zip(rows, rows[1:]):
        rise = float(b["rel_mse"]) - float(a["rel_mse"])
        if best is None or rise > best[0]:
            best = (rise, a, b)
    if best is None:
        cog.error(f"{path}: no checkpoints of {run}")
    _, a, b = best
    return Figures(before=float(a["rel_mse"]), after=float(b["rel_mse"]), seconds_before=float(a["seconds"]),
                   seconds_after=float(b["seconds"]))


class _Expressions(string.Formatter):
    """str.format whose fields are Python expressions: "{C.alg['pt'].rel_mse / C.alg['bdpt'].rel_mse:.0f}"."""

    def __init__(self, names):
        super().__init__()
        self.names = names

    def get_field(self, field_name, args, kwargs):
        return eval(field_name, {"__builtins__": {"abs": abs, "min": min, "max": max, "round": round}},
                    self.names), field_name


def results_text(template):
    """`template` with its fields filled from chapter 10's files: C is the Cornell box's
    results, S the small-light scene's (scene_results); CS and SS their sampler studies
    (sampler_results), sampler_rise(scene, algo, sobol) a sampler-study run's largest_rise; also
    `sig2` (two significant digits)."""
    names = {"C": scene_results("cornell"), "S": scene_results("small-light-glass"), "sig2": sig2}
    if os.path.exists(os.path.join(ROOT, "chapters/results/cornell-sampler-summary.csv")):
        names.update(CS=sampler_results("cornell"), SS=sampler_results("small-light-glass"),
                     sampler_rise=lambda scene, algo, sobol=False: largest_rise(
                         f"chapters/results/{scene}-sampler-convergence.csv", algo + (":sampler=sobol" if sobol else "")))
    for line in _Expressions(names).format(template).split("\n"):
        cog.outl(line)


def sig2(x):
    """x to two significant digits, as text: 3.5, 40, 2 800, 28 000."""
    if x == 0:
        return "0"
    digits = 1 - int(math.floor(math.log10(abs(x))))
    value = round(x, digits)
    if digits <= 0:
        return f"{int(value):,}".replace(",", "\u202f" if abs(value) >= 10000 else "")
    return f"{value:.{digits}f}"


def time_to(run, quality):
    """The time to relMSE `quality` (1e-2 or 1e-3): measured, extrapolated along slope
    -1 from the run's last checkpoint, or never for a biased run."""
    measured = getattr(run, "seconds_to_1e_2" if quality == 1e-2 else "seconds_to_1e_3")
    if measured is not None:
        return f"{sig2(measured)} s"
    if run.biased == "biased":
        return "never"
    return f"≈ {sig2(run.seconds * run.rel_mse / quality)} s"


def verdict(run):
    """A run's verdict as chapter 10's tables give it."""
    if run.biased == "biased":
        return f"biased: $\\widehat{{b^2}}$ = {run.bias2:.2g}"
    return "unbiased"


def results_table(kind):
    """One of chapter 10's tables: "cornell-algorithms" (with the times to quality),
    "small-light-glass-algorithms", "heuristics" (both scenes), "path-length" and
    "lens" (the Cornell box)."""
    C, S = scene_results("cornell"), scene_results("small-light-glass")
    if kind.endswith("-algorithms"):
        runs = (C if kind.startswith("cornell") else S).alg
        timed = kind.startswith("cornell")
        head = "| run | samples per pixel in 3 s | relMSE | RMSE | RMSE slope |"
        head += " time to relMSE $10^{-2}$ | time to $10^{-3}$ | verdict |" if timed else " verdict |"
        cog.outl(head)
        cog.outl("|---" * (head.count("|") - 1) + "|")
        for name, r in runs.items():
            slope = f"{r.slope_rmse:.2f}".replace("-", "−")
            row = f"| `{name}` | {r.spp:.0f} | {r.rel_mse:.3g} | {r.rmse:.3g} | {slope} |"
            if timed:
                first = time_to(r, 1e-2)
                if first.startswith("≈") and r.rel_mse > 1e-2:
                    first += " (extrapolated)"
                if r.biased == "biased":
                    first = f"never: $\\widehat{{b^2}}$ = {r.bias2:.2g}"
                row += f" {first} | {time_to(r, 1e-3)} | {r.biased} |"
            else:
                row += f" {verdict(r)} |"
            cog.outl(row)
    elif kind == "heuristics":
        cog.outl("| BDPT weights | Cornell box relMSE (spp) | small light relMSE (spp) |")
        cog.outl("|---|---|---|")
        for name in C.heur:
            c, s = C.heur[name], S.heur[name]
            cog.outl(f"| {name} | {c.rel_mse:.3g} ({c.spp:.0f}) | {s.rel_mse:.3g} ({s.spp:.0f}) |")
    elif kind == "path-length":
        labels = {"pt": "Russian roulette, no cap (`pt`)", "pt:max_path_length=2": "roulette and at most 2 segments",
                  "pt:rr=off:max_path_length=4": "no roulette, at most 4 segments",
                  "pt:rr=off:max_path_length=8": "no roulette, at most 8 segments"}
        cog.outl("| path tracer, Cornell box | spp in 3 s | relMSE | $\\widehat{b^2}$ ($z$) | verdict |")
        cog.outl("|---|---|---|---|---|")
        for name, r in C.length.items():
            share = f", $\\widehat{{b^2}}$ is {100 * r.bias2 / r.rel_mse:.0f} % of its relMSE" \
                if r.biased_by_settings == "yes" else ""
            cog.outl(f"| {labels.get(name, name)} | {r.spp:.0f} | {r.rel_mse:.3g} | {r.bias2:.2g} ({r.bias2_z:.1f} σ) "
                     f"| {r.biased}{share} |")
    elif kind == "lens":
        labels = {"pt:lens=pinhole": "`pt`, pinhole", "pt": "`pt`, lens of radius 5",
                  "bdpt:lens=pinhole": "`bdpt`, pinhole", "bdpt": "`bdpt`, lens of radius 5"}
        cog.outl("| Cornell box | spp in 3 s | relMSE against its own reference |")
        cog.outl("|---|---|---|")
        for name, r in C.lens.items():
            cog.outl(f"| {labels.get(name, name)} | {r.spp:.0f} | {r.rel_mse:.3g} |")
    else:
        cog.error(f"results_table: no table {kind}")

# ---------------------------------------------------------------------------
# Chapter 8's pixel tables, as the viewer's --dump-pixel-table wrote them
# (tools/make-viewer-screenshots.sh, chapters/images/viewer-*.csv).

def pixel_table(path):
    """A dumped pixel table: Figures(image=[r, g, b], longer=[r, g, b], passes, at)
    indexable by (s, t): Figures(weighted=[r, g, b], unweighted=[r, g, b], weight, length)."""
    table = Figures(image=None, longer=None, passes=None, strategies={})
    with open(os.path.join(ROOT, path), encoding="utf-8", newline="") as f:
        rows = list(csv.reader(f))
    for row in rows:
        if row and row[0].startswith("# "):
            key = row[0][2:]
            values = [float(x) for x in row[1:]]
            setattr(table, key, values if len(values) > 1 else values[0])
        elif row and row[0].isdigit():
            n = [float(x) for x in row]
            table.strategies[(int(n[0]), int(n[1]))] = Figures(length=int(n[2]), weighted=n[3:6], unweighted=n[6:9],
                                                               weight=n[9])
    if table.image is None or not table.strategies:
        cog.error(f"{path}: not a pixel table of --dump-pixel-table")
    return table


class _PixelTable:
    """t[s, t] for a strategy's row; t.image, t.longer, t.passes, and t.red_of(lengths)."""

    def __init__(self, path):
        self._t = pixel_table(path)

    def __getitem__(self, key):
        return self._t.strategies[key]

    def __getattr__(self, name):
        return getattr(self._t, name)

    def red_of(self, lengths, but=()):
        """The red weighted light of every strategy whose path length is in `lengths`,
        leaving out the strategies in `but`."""
        return sum(r.weighted[0] for key, r in self._t.strategies.items() if r.length in lengths and key not in but)


def sci(x):
    """x in LaTeX as one digit times a power of ten: $3 \\cdot 10^{-7}$."""
    mantissa, exponent = f"{x:.0e}".split("e")
    return f"${mantissa} \\cdot 10^{{{int(exponent)}}}$"


def pixel_text(template):
    """`template` with its fields from chapter 8's pixel tables: glow, caustic,
    caustic_balance, wall_power, wall_balance (chapters/images/viewer-NAME.csv)."""
    names = {name.replace("-", "_"): _PixelTable(f"chapters/images/viewer-{name}.csv")
             for name in ("glow-power", "caustic-power", "caustic-balance", "wall-power", "wall-balance")}
    names.update(glow=names.pop("glow_power"), caustic=names.pop("caustic_power"), sci=sci)
    for line in _Expressions(names).format(template).split("\n"):
        cog.outl(line)

# ---------------------------------------------------------------------------
# The book's lint (tools/excerpts check runs it after cog): prose that quotes code
# must name code that exists, and no excerpt or program output may stand in a
# chapter without the cog markers that keep it in sync.

# Backticked words in prose that look like code but name no code: commands,
# tools, file formats and the values of flags.
PROSE_ALLOWLIST = {
    "apt-get", "cmake", "cog", "ctest", "ninja", "sudo", "pip", "gdb", "perf", "valgrind", "callgrind",
    "python3", "pandoc", "doctest", "git", "grep", "main", "book",
    "_w", "_a", "_proj",  # the suffixes that name a pdf's measure
}
SOURCE_DIRS = ("src", "tests", "tools", "viewer", "scenes", "slides")
IDENT = r"[A-Za-z_~][A-Za-z0-9_]*"
# `name`, `a::b`, `f()`, `f(x, y)`, `a.b`, `a->b`, `x[i]`, `name<T>`: code.
CODE_SPAN = re.compile(rf"^(?:{IDENT}(?:::|\.|->))*{IDENT}(?:<[^<>`]*>)?(?:\([^()`]*\)|\[[^\[\]`]*\])?$")
FILE_SPAN = re.compile(r"^[\w.+-]*(?:/[\w.*+-]+)+/?$|^[\w-]+\.(?:cpp|h|py|md|toml|txt|csv|json|sh|exr|png|pfm)$")
COG_START = re.compile(r"\[\[\[cog\b")
COG_END = re.compile(r"\[\[\[end\]\]\]")
EXCERPT_HEADER = re.compile(r"^\[`([^`]+)`, lines \d+–\d+\]\(")


def source_words(root):
    """Every identifier in the project's sources, and the set of their files."""
    words, files = set(), set()
    for top in SOURCE_DIRS:
        for dirpath, _, names in os.walk(os.path.join(root, top)):
            for name in names:
                path = os.path.join(dirpath, name)
                files.add(os.path.relpath(path, root))
                if not name.endswith((".cpp", ".h", ".py", ".sh", ".toml", ".txt", ".md", ".glsl")) and "." in name:
                    continue
                try:
                    with open(path, encoding="utf-8") as f:
                        words.update(re.findall(r"[A-Za-z_][A-Za-z0-9_]*", f.read()))
                except (UnicodeDecodeError, OSError):
                    pass
    for name in os.listdir(root):
        if name.endswith((".txt", ".md")) or name == "CMakeLists.txt":
            files.add(name)
    # The CTest labels: tests/test_NAME.cpp runs under label NAME.
    words.update(re.sub(r"^tests/test_|\.cpp$", "", f) for f in files if re.match(r"tests/test_\w+\.cpp$", f))
    return words, files


def source_blocks(root):
    """The text of every source file a code block could be copied from, each line
    stripped, for the check of blocks without cog markers."""
    texts = []
    for top in ("src", "tests", "viewer", "tools", "scenes"):
        for dirpath, _, names in os.walk(os.path.join(root, top)):
            for name in names:
                if name.endswith((".cpp", ".h", ".py", ".toml")) or "." not in name:
                    try:
                        with open(os.path.join(dirpath, name), encoding="utf-8") as f:
                            texts.append("\n".join(l.strip() for l in f.read().split("\n")))
                    except (UnicodeDecodeError, OSError):
                        pass
    return texts


def prose_spans(line):
    """The backticked spans of a line of prose, outside $math$."""
    line = re.sub(r"\$[^$]*\$", "", line)
    return re.findall(r"(?<!`)`([^`\n]+)`(?!`)", line)


def span_problem(span, words, files, root, chapter_dir):
    """Why a backticked span of prose names nothing (None when it is fine)."""
    text = span.strip()
    if text in PROSE_ALLOWLIST:
        return None
    if "/" in text and FILE_SPAN.match(text):
        path = text.rstrip("/")
        if path.startswith(("build/", "out/", ".venv/", "/")) or "*" in path \
                or re.search(r"(^|/)[A-Z]{2,}\b", path):
            return None  # made by the build or a run, or a pattern
        if os.path.exists(os.path.join(root, path)) or os.path.exists(os.path.join(chapter_dir, path)):
            return None
        return f"`{text}`: no such file"
    if not CODE_SPAN.match(text):
        return None  # a command, a flag, a formula: not a code identifier
    if re.fullmatch(r"[a-z]+", text) and text in words:
        return None
    head = re.sub(r"(<[^<>]*>)?(\([^()]*\)|\[[^\[\]]*\])?$", "", text)
    names = [n for n in re.split(r"::|\.|->", head) if n]
    if re.fullmatch(r"[\w-]+\.(cpp|h|py|toml)", text):  # a source file by its name alone
        return None if any(f.endswith("/" + text) or f == text for f in files) else f"`{text}`: no such file"
    if re.fullmatch(r"[\w-]+\.\w+", text):
        return None  # a file a run writes (report.md, weighted_sS_tT.exr)
    missing = [n for n in names if n.lstrip("~") not in words]
    if missing:
        return f"`{text}`: {', '.join(missing)} is in none of {', '.join(SOURCE_DIRS)}"
    return None


def lint(paths, root=ROOT):
    """Problems of the chapters `paths`: prose naming code that does not exist,
    cog blocks without an end, excerpts and program output without cog markers.
    Returns the problems as 'file:line: message'."""
    words, files = source_words(root)
    sources = None
    problems = []
    for path in paths:
        with open(path, encoding="utf-8") as f:
            lines = f.read().split("\n")
        chapter_dir = os.path.dirname(os.path.abspath(path))
        in_cog, cog_line, fence, fence_lang, block = False, 0, None, "", []
        for number, line in enumerate(lines, 1):
            if COG_START.search(line):
                if in_cog:
                    problems.append(f"{path}:{cog_line}: cog block without [[[end]]]")
                in_cog, cog_line = True, number
                continue
            if COG_END.search(line):
                if not in_cog:
                    problems.append(f"{path}:{number}: [[[end]]] without a cog block")
                in_cog = False
                continue
            if in_cog:
                continue
            if line.startswith("```"):
                if fence is None:
                    fence, fence_lang, block = number, line[3:].strip(), []
                else:
                    if fence_lang not in ("sh", "toml"):
                        sources = sources if sources is not None else source_blocks(root)
                        text = "\n".join(l.strip() for l in block if l.strip())
                        if len(block) >= 2 and any(text in s for s in sources):
                            problems.append(f"{path}:{fence}: a block copied from the sources without its cog "
                                            f"markers (include)")
                        else:
                            problems.append(f"{path}:{fence}: a ```{fence_lang} block typed by hand: code and "
                                            f"program output come in through cog (include, program_output)")
                    fence = None
                continue
            if fence is not None:
                block.append(line)
                continue
            if EXCERPT_HEADER.match(line):
                problems.append(f"{path}:{number}: an excerpt's header without cog markers around it")
            for span in prose_spans(line):
                if problem := span_problem(span, words, files, root, chapter_dir):
                    problems.append(f"{path}:{number}: {problem}")
        if in_cog:
            problems.append(f"{path}:{cog_line}: cog block without [[[end]]]")
        if fence is not None:
            problems.append(f"{path}:{fence}: code block without its closing ```")
    return problems


if __name__ == "__main__":
    import sys
    if len(sys.argv) < 2:
        sys.exit("usage: python3 tools/excerpts.py CHAPTER.md ...  (the book's lint: prose, cog markers)")
    found = lint(sys.argv[1:])
    for p in found:
        print(p, file=sys.stderr)
    if found:
        sys.exit(1)
    print(f"lint: {len(sys.argv) - 1} files: every backticked name exists, every block has its cog markers")
