#!/usr/bin/env python3
"""What a test needs beyond the build, checked in one place.

    needs.py THING... [-- COMMAND [ARG...]]

Checks every THING (the names in NEEDS below; `module:NAME` is a Python module of
the project's .venv). For each one missing it prints one line naming it and the
command that installs it, and exits 1: a test that lacks a tool fails and says
what to install, it never passes silently. With everything there, it runs COMMAND
(if given) in its place. Python tests import it: `needs.require("chromium")`.
"""
import os
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
VENV_PYTHON = os.path.join(ROOT, ".venv", "bin", "python")
SETUP = "tools/setup --deps"


def program(*names):
    return lambda: any(shutil.which(n) for n in names)


def venv():
    return os.access(VENV_PYTHON, os.X_OK)


def file_in_checkout(path):
    return lambda: os.path.isfile(os.path.join(ROOT, path))


# Each thing: (how to tell it is there, what it is, the command that installs it).
NEEDS = {
    "python3": (program("python3"), "python3", "sudo apt-get install python3"),
    "venv": (venv, "the project's Python tools (.venv)", SETUP),
    "chromium": (program("chromium", "chromium-browser"), "chromium (the slides' browser test)",
                 "sudo apt-get install chromium"),
    "pandoc": (program("pandoc"), "pandoc (tools/make-slides)", "sudo apt-get install pandoc"),
    "git": (program("git"), "git", "sudo apt-get install git"),
    "ctags": (program("ctags"), "ctags (function lengths)", "sudo apt-get install universal-ctags"),
    "xvfb-run": (program("xvfb-run"), "xvfb-run (a display for the window program)", "sudo apt-get install xvfb"),
    "cmake": (program("cmake"), "cmake", "sudo apt-get install cmake"),
    "g++": (program(os.environ.get("CXX", "g++")), os.environ.get("CXX", "g++") + " (a C++ compiler)",
            "sudo apt-get install build-essential"),
    "original": (file_in_checkout("tests/support/original_stub/render.h"),
                 "the original code's stand-in tests/support/original_stub/render.h",
                 "git checkout -- tests/support/original_stub"),
}


def module_problem(name):
    if not venv():
        return problem("venv")
    found = subprocess.run([VENV_PYTHON, "-c", f"import {name}"], capture_output=True).returncode == 0
    return None if found else f"missing: Python module {name} in .venv; install it with: {SETUP}"


def problem(thing):
    """One line saying what is missing and how to install it, or None if it is there."""
    if thing.startswith("module:"):
        return module_problem(thing[len("module:"):])
    if thing not in NEEDS:
        return f"needs.py: unknown requirement {thing!r} (known: {', '.join(sorted(NEEDS))}, module:NAME)"
    present, what, install = NEEDS[thing]
    return None if present() else f"missing: {what}; install it with: {install}"


def problems(*things):
    """The lines for what is missing, each once (module:X without .venv is .venv's line)."""
    return list(dict.fromkeys(p for p in map(problem, things) if p))


def require(*things):
    """Exit 1, each missing thing on its own line, unless every one is there."""
    missing = problems(*things)
    for line in missing:
        print(line, file=sys.stderr)
    if missing:
        sys.exit(1)


def main(argv):
    things, command = (argv[:argv.index("--")], argv[argv.index("--") + 1:]) if "--" in argv else (argv, [])
    if not things and not command:
        sys.exit(__doc__)
    require(*things)
    if command:
        sys.stdout.flush()
        os.execvp(command[0], command)


if __name__ == "__main__":
    main(sys.argv[1:])
