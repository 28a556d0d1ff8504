"""What the benchmark scripts of tools/ share (bench-compare, bench-original,
profile-bdpt; excerpts reads their output): one-line errors, the argument parser that
gives them, running a step, scenes/cornell.toml at another resolution, and the pattern
of edubpt bench's ray budget."""
import argparse
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CORNELL = os.path.join(ROOT, "scenes", "cornell.toml")
# edubpt bench's line on the BDPT's rays at the bare ray rates (src/cli/bench.cpp): its
# rays and shadow rays per sample, their share of its time, the rate they alone allow.
BENCH_RAY_BUDGET = re.compile(r"^bdpt\s+rays per sample: ([\d.]+) \+ ([\d.]+) shadow rays; at the bare rates "
                              r"they take ([\d.]+) % of its time: at most ([\d.]+) M samples/s", re.MULTILINE)


def fail(name, message, status=1):
    """`name: message` on stderr, and exit with `status` (2: bad arguments)."""
    print(f"{name}: {message}", file=sys.stderr)
    sys.exit(status)


class Parser(argparse.ArgumentParser):
    """argparse, but a bad argument is one line and exit status 2, not its usage and message."""

    def error(self, message):
        fail(self.prog, f"{message} (see --help)", 2)


def run(name, command, cwd=None):
    """The command's stdout and stderr; a failure stops the script (status 1) with its stderr."""
    result = subprocess.run(command, cwd=cwd, capture_output=True, text=True)
    if result.returncode != 0:
        fail(name, f"`{' '.join(command)}` failed with status {result.returncode}:\n{result.stderr.strip()[-3000:]}")
    return result.stdout, result.stderr


def resolution(text):
    """An argparse type: WIDTHxHEIGHT as (width, height)."""
    match = re.fullmatch(r"(\d+)x(\d+)", text)
    if not match or not (1 <= int(match[1]) <= 16384 and 1 <= int(match[2]) <= 16384):
        raise argparse.ArgumentTypeError(f"{text}: not WIDTHxHEIGHT, each 1..16384")
    return int(match[1]), int(match[2])


def cornell_at(work, width, height):
    """scenes/cornell.toml at another resolution, written into the directory `work`."""
    with open(CORNELL, encoding="utf-8") as f:
        text = f.read()
    text, n = re.subn(r"^resolution = \[\d+, \d+\]", f"resolution = [{width}, {height}]", text, flags=re.MULTILINE)
    if n != 1:
        fail("tools", f"{CORNELL}: no `resolution = [W, H]` line to change")
    path = os.path.join(work, "cornell.toml")
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
    return path
