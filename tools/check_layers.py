#!/usr/bin/env python3
"""Includes run one way only: each folder of src/ (and viewer/) may include its own
headers and those of the layers below it, never those above, never tests/.

    tools/check_layers.py [ROOT]

The layers, lowest first, as CONTRIBUTING.md tells them: core; the chapters' lesson code
(russian_roulette, probability, mis; camera; path_tracing, light_tracing; bdpt); the
engine; the algorithm registry (app); the commands (convergence, cli); the viewer.
Folders in one layer may include each other one way, never both ways. A folder that is
in no layer is an error too: a new folder takes its place here first. Prints one line
per wrong include, `file:line: includes "header": reason`, and exits 1 if there is any.
"""
import os
import re
import sys

LAYERS = [
    ["core"],
    ["russian_roulette", "probability", "mis"],
    ["camera"],
    ["path_tracing", "light_tracing"],
    ["bdpt"],
    ["engine"],
    ["app"],
    ["convergence", "cli"],
    ["viewer"],
]
RANK = {folder: rank for rank, layer in enumerate(LAYERS) for folder in layer}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.MULTILINE)


def sources(root):
    """(folder, path relative to root) of every source file of src/ and viewer/."""
    for top in ("src", "viewer"):
        for directory, _, files in os.walk(os.path.join(root, top)):
            for name in sorted(files):
                if name.endswith((".h", ".cpp")):
                    path = os.path.relpath(os.path.join(directory, name), root)
                    parts = path.split(os.sep)
                    yield ("viewer" if top == "viewer" else parts[1] if len(parts) > 2 else ""), path


def includes(root, path):
    """(line number, included path) of every quoted include of a file."""
    with open(os.path.join(root, path), errors="replace") as f:
        text = f.read()
    for m in INCLUDE.finditer(text):
        yield text.count("\n", 0, m.start()) + 1, m.group(1)


def wrong_includes(root):
    """Every include against the layers, as (file, line, header, reason)."""
    found = []
    edges = {}  # (from folder, to folder) -> first (file, line, header), for same-layer cycles
    for folder, path in sources(root):
        if folder not in RANK:
            found.append((path, 1, "", f"folder `{folder or path}` is in no layer of tools/check_layers.py"))
            continue
        for line, header in includes(root, path):
            if "/" not in header:
                continue  # a header beside the file, or a library's
            target = header.split("/")[0]
            if target in ("tests", "support") and not os.path.isdir(os.path.join(root, "src", target)):
                found.append((path, line, header, "src/ and viewer/ never include tests/"))
            elif target == folder or target not in RANK:
                continue  # its own folder, or a library (glm/, nlohmann/, CLI/, ...)
            elif RANK[target] > RANK[folder]:
                found.append((path, line, header, f"{folder} is below {target} ({' <- '.join(layer_names())})"))
            elif RANK[target] == RANK[folder]:
                edges.setdefault((folder, target), (path, line, header))
    for (a, b), (path, line, header) in sorted(edges.items()):
        if (b, a) in edges:
            found.append((path, line, header, f"{a} and {b} include each other"))
    return found


def layer_names():
    return [", ".join(layer) for layer in LAYERS]


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    if len(sys.argv) > 2 or not os.path.isdir(os.path.join(root, "src")):
        print("usage: tools/check_layers.py [ROOT] (ROOT: the checkout, with src/ in it)", file=sys.stderr)
        return 2
    found = wrong_includes(root)
    for path, line, header, reason in found:
        print(f'{path}:{line}: includes "{header}": {reason}' if header else f"{path}: {reason}")
    checked = sum(1 for _ in sources(root))
    print(f"{len(found)} wrong-way includes in {checked} files")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
