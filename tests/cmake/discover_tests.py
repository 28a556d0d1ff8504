#!/usr/bin/env python3
"""Register a doctest program's test cases with CTest, labelled by cost.

    discover_tests.py PROGRAM LABEL WORKING_DIR OUTPUT

Run after each link of PROGRAM (tests/CMakeLists.txt). Each test case becomes
the CTest test "LABEL: name". A test case in the doctest suite "slow" (the long
statistical runs) gets the label `slow`; every other one the labels `quick` and
LABEL, so `ctest -L quick` runs the quick claims of every chapter and
`ctest -L camera` the quick claims of one (`ctest -R "^camera: "` all of them).
"""
import os
import subprocess
import sys


def test_cases(program, *filters):
    out = subprocess.run([program, "--list-test-cases", *filters], check=True,
                         capture_output=True, text=True).stdout
    return [line for line in out.splitlines()
            if line and not line.startswith("[doctest]") and not line.startswith("=====")]


def bracket(text):
    """A CMake bracket argument: never split at ';', nothing expanded."""
    fence = "="
    while f"]{fence}]" in text:
        fence += "="
    return f"[{fence}[{text}]{fence}]"


# What a test prints when a part it needs is not built (tests/support/needs.h,
# skip_test): CTest then reports it as skipped, not passed.
SKIPPED = "SKIPPED: "


def main(program, label, working_dir, output):
    slow = set(test_cases(program, "--test-suite=slow"))
    lines = []
    for name in test_cases(program):
        test = f"{label}: {name}"
        # doctest reads --test-case as a comma-separated list of patterns.
        pattern = name.replace("\\", "\\\\").replace(",", "\\,")
        labels = "slow" if name in slow else f"quick;{label}"
        lines.append(f"add_test({bracket(test)} {bracket(program)} {bracket('--test-case=' + pattern)})")
        lines.append(f"set_tests_properties({bracket(test)} PROPERTIES WORKING_DIRECTORY {bracket(working_dir)}"
                     f" LABELS {bracket(labels)} ENVIRONMENT OMP_WAIT_POLICY=PASSIVE"
                     f" SKIP_REGULAR_EXPRESSION {bracket(SKIPPED)})")
    with open(output + ".tmp", "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(output + ".tmp", output)


if __name__ == "__main__":
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    main(*sys.argv[1:])
