#!/usr/bin/env python3
"""The code's shape, checked: no long function, no JSON written by hand.

    tools/check-code-shape [--root DIR] [--max-lines N] [--list]

- Every function in src/ and viewer/ is at most N lines (80), from the line of its
  name to its closing brace, except the engine kernels named in KERNELS below.
  Universal Ctags finds the functions and their ends.
- No C++ string literal in src/ or viewer/ holds a JSON key (an escaped quote, a
  name, an escaped quote and a colon): JSON is written with nlohmann::json.

Prints one line per problem, "file:line: what", and exits 1 if there is any; 2 if
ctags is missing. --list prints every function over 60 lines, longest first.
"""
import argparse
import json
import pathlib
import re
import shutil
import subprocess
import sys

# Engine kernels: one loop over lanes or one row of pixels each, kept whole so that
# the data flow between the lanes reads in one place (chapter 11). Their lesson
# twins are short.
KERNELS = {
    ("src/engine/bdpt_engine.cpp", "connect_subpaths"): "the four-lane connections of one sample",
    ("src/engine/bdpt_engine.cpp", "bdpt_row"): "one row of BDPT samples, four pixels at a time",
    ("src/engine/four_paths.cpp", "path_trace_row"): "one row of paths, four in flight",
    ("src/engine/light_tracing_engine.cpp", "light_trace_row"): "one row of light subpaths, four in flight",
}

DIRECTORIES = ("src", "viewer")
SUFFIXES = (".cpp", ".h")
# Inside a string literal, the start of a JSON member written or looked for by hand:
# \"key\":  or  \"" << key << "\": [  or  "\"" + key + "\":"
JSON_KEY_IN_LITERAL = re.compile(r'\\"[A-Za-z_][A-Za-z0-9_]*\\"\s*:|\\"\s*:\s*[\[{]|\\"\s*:"')


def sources(root):
    for d in DIRECTORIES:
        for path in sorted((root / d).rglob("*")):
            if path.suffix in SUFFIXES and path.is_file():
                yield path


def function_lengths(root, files):
    if not shutil.which("ctags"):
        print("check-code-shape: ctags is missing: install it with `apt-get install universal-ctags` "
              "(or run tools/setup --deps)", file=sys.stderr)
        sys.exit(2)
    out = subprocess.run(["ctags", "--output-format=json", "--fields=+ne", "--c++-kinds=f", "-o", "-"]
                         + [str(f.relative_to(root)) for f in files],
                         cwd=root, capture_output=True, text=True, check=True).stdout
    for line in out.splitlines():
        tag = json.loads(line)
        if tag.get("_type") == "tag" and "end" in tag and not tag["name"].startswith("__anon"):
            yield tag["path"], tag["line"], tag["name"], tag["end"] - tag["line"] + 1


def code_without_comments(text):
    """The text with // and /* */ comments blanked, line breaks kept."""
    text = re.sub(r"/\*.*?\*/", lambda m: re.sub(r"[^\n]", " ", m.group()), text, flags=re.S)
    return re.sub(r"//[^\n]*", "", text)


def json_by_hand(root, files):
    for path in files:
        code = code_without_comments(path.read_text(encoding="utf-8"))
        for number, line in enumerate(code.splitlines(), 1):
            if JSON_KEY_IN_LITERAL.search(line):
                yield str(path.relative_to(root)), number


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", default=pathlib.Path(__file__).resolve().parent.parent, type=pathlib.Path,
                        help="the checkout to check (default: this one)")
    parser.add_argument("--max-lines", type=int, default=80, help="the longest function allowed (80)")
    parser.add_argument("--list", action="store_true", help="list the functions over 60 lines and exit")
    args = parser.parse_args()
    root = args.root.resolve()
    files = list(sources(root))
    lengths = sorted(function_lengths(root, files), key=lambda f: -f[3])
    if args.list:
        for path, line, name, length in lengths:
            if length > 60:
                print(f"{length:4d} {path}:{line}: {name}{'  (kernel)' if (path, name) in KERNELS else ''}")
        return 0
    problems = [f"{path}:{line}: {name} is {length} lines (at most {args.max_lines})"
                for path, line, name, length in lengths
                if length > args.max_lines and (path, name) not in KERNELS]
    problems += [f"{path}:{line}: JSON written by hand in a string literal (use nlohmann::json)"
                 for path, line in json_by_hand(root, files)]
    for p in problems:
        print(p)
    if problems:
        return 1
    print(f"check-code-shape: {len(lengths)} functions in {len(files)} files, none over {args.max_lines} lines "
          f"but the {len(KERNELS)} engine kernels; no JSON written by hand")
    return 0


if __name__ == "__main__":
    sys.exit(main())
