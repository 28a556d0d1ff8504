"""The chapters' exercises: write a lesson function yourself, and let the chapter's
tests grade it claim by claim.

    tools/exercise list                 every exercise, and the one in progress
    tools/exercise start 2.1            replace the function's body with a stub
    tools/exercise check                rebuild (build-dev/), run the exercise's claims
    tools/exercise reset                put the original body back (your attempt is kept)
    tools/exercise selftest [ID ...]    try each exercise's stub and wrong answers (a test)
    tools/exercise book sync|check      write or check the chapters' Exercises sections

The exercises are listed in tools/exercises.toml. `start` refuses a file with
uncommitted changes, and `reset` saves your attempt in .exercise/ before restoring
the original body: nothing of your work is lost.
"""
import json
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
EXERCISES = ROOT / "tools" / "exercises.toml"
STATE_DIR = ROOT / ".exercise"
STATE = STATE_DIR / "active.json"
DEV_BUILD = ROOT / "build-dev"  # selftest --build DIR: another build


class ExerciseError(Exception):
    pass


def load_exercises():
    with open(EXERCISES, "rb") as f:
        return {e["id"]: e for e in tomllib.load(f)["exercise"]}


def find(exercises, exercise_id):
    if exercise_id not in exercises:
        raise ExerciseError(f"no exercise {exercise_id} (tools/exercise list shows them)")
    return exercises[exercise_id]


# --------------------------------------------------------------------------------
# The function's body in its source file

def body_span(text, function):
    """(start, end) of the text between the braces of `function`'s definition: the one
    that starts a line (at namespace level) and is followed by a body."""
    name = re.escape(function)
    for m in re.finditer(rf"^[^\s/#].*?(?<![\w:]){name}\s*\(", text, re.M):
        i = m.end() - 1  # the '(' of the parameter list
        depth = 0
        while True:
            c = text[i]
            depth += c == "("
            depth -= c == ")"
            i += 1
            if depth == 0:
                break
        j = i
        while j < len(text) and text[j] not in "{;":
            j += 1
        if j == len(text) or text[j] == ";":
            continue  # a declaration
        start = j + 1
        depth = 1
        k = start
        while depth:
            c = text[k]
            depth += c == "{"
            depth -= c == "}"
            k += 1
        return start, k - 1
    raise ExerciseError(f"cannot find the definition of {function}")


def with_body(text, function, body):
    start, end = body_span(text, function)
    return text[:start] + body.rstrip() + "\n" + text[end:]


def current_body(text, function):
    start, end = body_span(text, function)
    return text[start:end]


def stub_body(exercise):
    marker = (f"\n    // EXERCISE {exercise['id']}: write this function "
              f"({exercise['chapter']}, {exercise['section']}),"
              f"\n    // then run tools/exercise check.\n")
    return marker + exercise["stub"].strip("\n")


# --------------------------------------------------------------------------------
# Running the claims

def doctest_pattern(name):
    return name.replace("\\", "\\\\").replace(",", "\\,")


def run_claim(program, claim, timeout=600):
    """(passed, first lines of the failure) for one test case of `program`."""
    env = dict(os.environ, OMP_WAIT_POLICY="PASSIVE")
    try:
        r = subprocess.run([str(program), f"--test-case={doctest_pattern(claim)}", "--no-version"],
                           cwd=ROOT, env=env, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return False, [f"did not finish in {timeout} s"]
    out = r.stdout + r.stderr
    if r.returncode == 0 and re.search(r"test cases:\s+1 \|\s+1 passed", out):
        return True, []
    if r.returncode == 0:
        return False, ["the test program does not have this claim"]
    # The first failed check: its line, its values and what the test logged with it.
    out_lines = out.splitlines()
    first = next((n for n, l in enumerate(out_lines) if re.search(r"ERROR:|FATAL ERROR", l)), None)
    lines = []
    if first is not None:
        for l in out_lines[first:first + 12]:
            if l.startswith("====") or (lines and not l.strip()):
                break
            if l.strip():
                lines.append(l.strip())
    if r.returncode < 0:
        lines.append(f"the program died of signal {-r.returncode}")
    return False, lines[:6]


def report(exercise, results):
    held = sum(ok for ok, _ in results.values())
    for claim, (ok, detail) in results.items():
        print(f"  {'holds ' if ok else 'FAILS '} {claim}")
        for line in detail:
            print(f"           {line}")
    print(f"{held} of {len(results)} claims hold.")
    if held < len(results):
        print(f"Reread {exercise['chapter']}, section {exercise['section']}.")
    return held == len(results)


# --------------------------------------------------------------------------------
# The commands a student uses

def git(*args):
    return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True)


def active():
    return json.loads(STATE.read_text()) if STATE.exists() else None


def cmd_list(exercises):
    state = active()
    for e in exercises.values():
        mark = "  (in progress)" if state and state["id"] == e["id"] else ""
        print(f"{e['id']}  {e['title']}: {e['function']} in {e['file']}{mark}")


def cmd_start(exercises, exercise_id):
    e = find(exercises, exercise_id)
    state = active()
    if state:
        raise ExerciseError(f"exercise {state['id']} is in progress: tools/exercise reset first "
                            f"(your attempt is kept in .exercise/)")
    path = ROOT / e["file"]
    text = path.read_text()
    in_git = git("rev-parse", "--is-inside-work-tree").stdout.strip() == "true"
    changed = git("diff", "--quiet", "HEAD", "--", e["file"]).returncode if in_git else -1
    if changed == 1:
        raise ExerciseError(f"{e['file']} has uncommitted changes: commit or stash them first, "
                            f"so that start and reset cannot touch your work")
    STATE_DIR.mkdir(exist_ok=True)
    if changed != 0:  # not a git checkout: keep a copy of the whole file instead
        copy = STATE_DIR / f"{Path(e['file']).name}.before-{e['id']}"
        copy.write_text(text)
        print(f"(not a git checkout: {e['file']} is kept as {copy.relative_to(ROOT)})")
    original = current_body(text, e["function"])
    path.write_text(with_body(text, e["function"], stub_body(e)))
    STATE.write_text(json.dumps({"id": e["id"], "file": e["file"], "function": e["function"],
                                 "original": original}, ensure_ascii=False))
    print(f"Exercise {e['id']}: {e['title']}.")
    print(f"Write the body of {e['function']} in {e['file']}:")
    print("\n".join("    " + line for line in e["task"].strip().splitlines()))
    print(f"Read first: {e['chapter']}, section {e['section']}.")
    print("Then: tools/exercise check (rebuilds build-dev/ and runs the claims); "
          "tools/exercise reset puts the original back.")


def build_dev(targets):
    if not (DEV_BUILD / "CMakeCache.txt").exists():
        subprocess.run(["cmake", "--preset", "dev"], cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
    r = subprocess.run(["cmake", "--build", str(DEV_BUILD), "--target", *targets], cwd=ROOT,
                       capture_output=True, text=True)
    if r.returncode != 0:
        errors = [l for l in (r.stdout + r.stderr).splitlines() if "error" in l]
        print("The build fails:")
        for line in errors[:10]:
            print("  " + line)
        return False
    return True


def cmd_check(exercises, exercise_id=None):
    state = active()
    if exercise_id is None:
        if not state:
            raise ExerciseError("no exercise in progress: tools/exercise start ID (tools/exercise list)")
        exercise_id = state["id"]
    e = find(exercises, exercise_id)
    t0 = time.monotonic()
    if not build_dev([e["program"]]):
        return 1
    built = time.monotonic()
    results = {c: run_claim(DEV_BUILD / e["program"], c) for c in e["claims"]}
    print(f"Exercise {e['id']} ({e['function']}), built in {built - t0:.0f} s, "
          f"claims run in {time.monotonic() - built:.0f} s:")
    return 0 if report(e, results) else 1


def cmd_reset(exercises):
    state = active()
    if not state:
        raise ExerciseError("no exercise in progress")
    e = find(exercises, state["id"])
    path = ROOT / e["file"]
    text = path.read_text()
    start, end = body_span(text, e["function"])
    kept = STATE_DIR / f"{e['id']}-{e['function'].replace('::', '_')}-{time.strftime('%Y%m%d-%H%M%S')}.txt"
    kept.write_text(text[start:end])
    path.write_text(text[:start] + state["original"] + text[end:])
    STATE.unlink()
    print(f"{e['function']} is the original again; your attempt is kept in {kept.relative_to(ROOT)}.")


# --------------------------------------------------------------------------------
# selftest: every stub and wrong answer, built beside the development build.
#
# Rebuilding the whole development build for each variant would take minutes. A
# variant changes one file, so only the objects that include it change: they are
# compiled again with the build's own commands into a temporary directory, with the
# variant's file found first, and the test program is linked from them and the
# build's other objects. Only the objects the linker really takes (its --trace) count.

def ninja(*args):
    return subprocess.run(["ninja", "-C", str(DEV_BUILD), *args], capture_output=True, text=True,
                          check=True).stdout


def object_deps():
    deps, obj = {}, None
    for line in ninja("-t", "deps").splitlines():
        if line and not line[0].isspace():
            obj = os.path.normpath(os.path.join(DEV_BUILD, line.split(":")[0]))
            deps[obj] = set()
        elif line.strip() and obj:
            deps[obj].add(os.path.normpath(os.path.join(DEV_BUILD, line.strip())))
    return deps


def compile_commands():
    """The build's compile commands by the object each writes."""
    commands = {}
    with open(DEV_BUILD / "compile_commands.json") as f:
        for c in json.load(f):
            args = shlex.split(c["command"])
            output = args[args.index("-o") + 1]
            commands[os.path.normpath(os.path.join(c["directory"], output))] = c
    return commands


class Overlay:
    def __init__(self, program, deps, compile_by_object):
        """`deps` (object_deps) and `compile_by_object` (compile_commands) are the
        build's, the same for every program."""
        self.program = program
        commands = ninja("-t", "commands", program).splitlines()[-1]
        self.link = next(part for part in commands.split(" && ")
                         if f" -o {program} " in part + " ")
        self.deps = deps
        self.members = {}  # archive -> its member objects in the build
        self.compile = compile_by_object
        # The objects the linker takes: given on its line, or archive members that its
        # map lists as included.
        with tempfile.TemporaryDirectory() as tmp:
            link_map = Path(tmp) / "link.map"
            subprocess.run(shlex.split(self.link.replace(f"-o {program}", f"-o {tmp}/a.out")) +
                           [f"-Wl,-Map,{link_map}"], cwd=DEV_BUILD, capture_output=True, check=True)
            map_text = link_map.read_text()
        self.linked = []  # (object in the build, the archive it came from or None)
        for a in shlex.split(self.link):
            if a.endswith(".o"):
                self.linked.append((os.path.normpath(os.path.join(DEV_BUILD, a)), None))
        included = re.split(r"\n(?:Discarded|Allocating|Memory Configuration)", map_text)[0]
        for line in included.splitlines():
            m = re.match(r"(\S+\.a)\(([^)]+\.o)\)", line)
            if not m:
                continue
            archive = os.path.normpath(os.path.join(DEV_BUILD, m.group(1)))
            if not archive.startswith(str(DEV_BUILD)):
                continue  # a system library
            members = [o for o in self.archive_members(archive) if os.path.basename(o) == m.group(2)]
            if len(members) != 1:
                raise ExerciseError(f"{m.group(1)} has {len(members)} members named {m.group(2)}")
            self.linked.append((members[0], archive))

    def archive_members(self, archive):
        cache = self.members
        if archive not in cache:
            rel = os.path.relpath(archive, DEV_BUILD)
            out = ninja("-t", "query", rel)
            inputs = out.split("input:")[1].split("outputs:")[0].split()
            cache[archive] = [os.path.normpath(os.path.join(DEV_BUILD, i)) for i in inputs
                              if i.endswith(".o")]
        return cache[archive]

    def build(self, file, text, workdir):
        """Link `program` with `file` replaced by `text`; return the program's path."""
        overlay_src = Path(workdir) / "overlay"
        changed = overlay_src / file
        changed.parent.mkdir(parents=True, exist_ok=True)
        changed.write_text(text)
        source = str(ROOT / file)
        affected = [(obj, ar) for obj, ar in self.linked if source in self.deps.get(obj, ())]
        if not affected:
            raise ExerciseError(f"{self.program} does not use {file}")
        replaced = {}
        for n, (obj, _) in enumerate(affected):
            c = self.compile[obj]
            args = shlex.split(c["command"])
            out_obj = Path(workdir) / "objects" / str(n) / os.path.basename(obj)
            out_obj.parent.mkdir(parents=True, exist_ok=True)
            new, skip = [], 0
            for a in args:
                if skip:
                    skip -= 1
                    continue
                if a in ("-MT", "-MF"):
                    skip = 1
                    continue
                if a == "-MD":
                    continue
                if os.path.normpath(os.path.join(c["directory"], a)) == source:
                    a = str(changed)
                new.append(a)
            new[new.index("-o") + 1] = str(out_obj)
            new.insert(1, f"-I{overlay_src / 'src'}")
            r = subprocess.run(new, cwd=c["directory"], capture_output=True, text=True)
            if r.returncode != 0:
                raise ExerciseError(f"the variant does not compile:\n{r.stderr[:2000]}")
            replaced[obj] = str(out_obj)
        link = shlex.split(self.link)
        archives = {ar for _, ar in affected if ar}
        for archive in archives:
            new_archive = Path(workdir) / os.path.basename(archive)
            members = [replaced.get(o, o) for o in self.archive_members(archive)]
            subprocess.run(["ar", "qcs", str(new_archive), *members], check=True)
            link = [str(new_archive) if os.path.normpath(os.path.join(DEV_BUILD, a)) == archive else a
                    for a in link]
        link = [replaced.get(os.path.normpath(os.path.join(DEV_BUILD, a)), a) for a in link]
        out = Path(workdir) / self.program
        link[link.index("-o") + 1] = str(out)
        subprocess.run(link, cwd=DEV_BUILD, check=True, capture_output=True)
        return out


def cmd_selftest(exercises, ids):
    global DEV_BUILD
    prebuilt = ids[:1] == ["--build"]  # a build that is there already (the test command's)
    if prebuilt:
        DEV_BUILD = Path(ids[1]).resolve()
        ids = ids[2:]
    chosen = [find(exercises, i) for i in ids] if ids else list(exercises.values())
    if not prebuilt and not build_dev([e["program"] for e in chosen]):
        return 1
    failures = 0
    deps, compile_by_object = object_deps(), compile_commands()
    for e in chosen:
        original_text = (ROOT / e["file"]).read_text()
        overlay = Overlay(e["program"], deps, compile_by_object)
        t0 = time.monotonic()
        # The original passes every claim.
        for claim in e["claims"]:
            ok, detail = run_claim(DEV_BUILD / e["program"], claim)
            if not ok:
                print(f"{e['id']}: the original fails '{claim}': {detail}")
                failures += 1
        variants = [("the stub", stub_body(e), None)] + \
                   [(w["name"], "\n" + w["body"].strip("\n"), w["claim"]) for w in e["wrong"]]
        with tempfile.TemporaryDirectory(prefix="edubpt-exercise-") as tmp:
            for n, (name, body, must_fail) in enumerate(variants):
                program = overlay.build(e["file"], with_body(original_text, e["function"], body),
                                        Path(tmp) / str(n))
                results = {c: run_claim(program, c) for c in e["claims"]}
                failed = [c for c, (ok, _) in results.items() if not ok]
                if must_fail is None:
                    good = len(failed) == len(e["claims"])  # the stub fails every claim
                    expect = "every claim fails"
                else:
                    good = must_fail in failed
                    expect = f"'{must_fail}' fails"
                print(f"{e['id']} {e['function']}, {name}: {len(failed)} of {len(e['claims'])} claims fail"
                      f" ({'as expected' if good else 'EXPECTED ' + expect})")
                for c in failed:
                    detail = results[c][1]
                    print(f"    fails: {c}" + (f": {detail[0]}" if detail else ""))
                failures += not good
        print(f"{e['id']}: {len(variants)} variants in {time.monotonic() - t0:.0f} s")
    print("selftest:", "every exercise grades as it should" if not failures else f"{failures} problems")
    return 1 if failures else 0


# --------------------------------------------------------------------------------
# The chapters' "Exercises" sections, made from tools/exercises.toml

BOOK_INTRO = (
    "Write a lesson function yourself and let the chapter's tests grade it: "
    "`tools/exercise start ID` replaces its body with a stub (not while the file has "
    "uncommitted changes), `tools/exercise check` says claim by claim what holds, and "
    "`tools/exercise reset` puts the original back, your attempt kept in `.exercise/` "
    "([how long each step takes](../README.md#working-through-the-chapters)).")


def book_section(chapter_exercises):
    import textwrap
    paragraphs = ["## Exercises", BOOK_INTRO]
    for e in chapter_exercises:
        title = e["title"][0].lower() + e["title"][1:]
        paragraphs.append(
            f"**Exercise {e['id']}: {title}** (`tools/exercise start {e['id']}`). In "
            f"[`{e['file']}`](../{e['file']}), write the body of `{e['function']}`. "
            + " ".join(e["task"].split()))
        claims = "; ".join(f"*{c}*" for c in e["claims"])
        mistakes = " and ".join(w["name"] for w in e["wrong"])
        paragraphs.append(
            f"It is right when these claims of [`tests/{e['program']}.cpp`](../tests/{e['program']}.cpp) "
            f"hold: {claims}. Among the mistakes they catch: {mistakes}.")
    return "\n\n".join(p if p.startswith("#") else
                        textwrap.fill(p, 90, break_long_words=False, break_on_hyphens=False)
                        for p in paragraphs) + "\n"


def cmd_book(exercises, mode):
    """The section sits before each chapter's last line (its navigation links)."""
    chapters = {}
    for e in exercises.values():
        chapters.setdefault(e["chapter"], []).append(e)
    stale = []
    for chapter, chapter_exercises in chapters.items():
        path = ROOT / chapter
        text = path.read_text()
        head, nav = text.rstrip("\n").rsplit("\n", 1)
        start = head.find("\n## Exercises\n")
        before = head[:start] if start >= 0 else head
        wanted = before.rstrip("\n") + "\n\n" + book_section(chapter_exercises) + "\n" + nav + "\n"
        if wanted != text:
            stale.append(chapter)
            if mode == "sync":
                path.write_text(wanted)
    if mode == "check" and stale:
        for chapter in stale:
            print(f"{chapter}: its Exercises section differs from tools/exercises.toml "
                  f"(tools/exercise book sync)", file=sys.stderr)
        return 1
    print(f"{'updated' if mode == 'sync' else 'checked'}: {len(chapters)} chapters' Exercises sections"
          + (f" ({len(stale)} changed)" if mode == "sync" else ""))
    return 0


def main(argv):
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__.strip())
        return 0
    exercises = load_exercises()
    command, args = argv[0], argv[1:]
    try:
        if command == "list":
            cmd_list(exercises)
        elif command == "start" and len(args) == 1:
            cmd_start(exercises, args[0])
        elif command == "check" and len(args) <= 1:
            return cmd_check(exercises, *args)
        elif command == "reset" and not args:
            cmd_reset(exercises)
        elif command == "book" and args in (["sync"], ["check"]):
            return cmd_book(exercises, args[0])
        elif command == "selftest":
            return cmd_selftest(exercises, args)
        else:
            print(f"tools/exercise: unknown command '{' '.join(argv)}' (tools/exercise --help)",
                  file=sys.stderr)
            return 2
    except ExerciseError as err:
        print(f"tools/exercise: {err}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
