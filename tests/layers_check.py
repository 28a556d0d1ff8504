#!/usr/bin/env python3
"""tools/check_layers.py catches what it is for: on a small tree of the project's folders,
an include down the layers passes and each kind of include against them fails, with
its file and line: up a layer (core -> engine, the lesson -> the engine, the registry ->
a command), into tests/, two folders of one layer both ways, and a folder in no layer."""
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent / "support"))
from file_tree import CheckerCases  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
CHECK = ROOT / "tools" / "check_layers.py"

# Every layer, each file including the one below it: a tree the checker must pass.
CLEAN = {
    "src/core/scene.h": "#pragma once\n#include <vector>\n#include \"core/vec3.h\"\n",
    "src/core/vec3.h": "#pragma once\n#include <glm/vec3.hpp>\n",
    "src/russian_roulette/roulette_step.h": "#include \"core/rng.h\"\n",
    "src/probability/chi2.h": "#include \"core/sampling.h\"\n",
    "src/mis/mis.h": "#include \"probability/pdf_conversion.h\"\n",
    "src/camera/camera.h": "#include \"core/scene.h\"\n",
    "src/light_tracing/light_tracer.h": "#include \"camera/camera.h\"\n#include \"russian_roulette/roulette_step.h\"\n",
    "src/path_tracing/path_tracer.h": "#include \"camera/camera.h\"\n",
    "src/bdpt/lesson.cpp": "#include \"path_tracing/path_tracer.h\"\n#include \"light_tracing/light_tracer.h\"\n",
    "src/engine/bdpt_engine.h": "#include \"bdpt/bdpt.h\"\n",
    "src/app/algorithms.cpp": "#include \"engine/bdpt_engine.h\"\n",
    "src/convergence/converge_command.cpp": "#include \"app/flag_rules.h\"\n",
    "src/cli/main.cpp": "#include \"convergence/converge_command.h\"\n#include <CLI/CLI.hpp>\n",
    "viewer/options.cpp": "#include \"app/algorithms.h\"\n#include \"viewer/options.h\"\n",
}


cases = CheckerCases("layers checker", lambda root: [sys.executable, str(CHECK), str(root)])


def expect(what, planted, code, text):
    """CLEAN with each {file: line} of `planted` added to its file."""
    files = dict(CLEAN)
    for path, line in planted.items():
        files[path] = files.get(path, "") + line
    cases.expect(what, files, code, text)


CASES = [  # what is planted, {file: include line}, and what the checker must say
    ("every layer on the one below", {}, 0, "0 wrong-way includes in 14 files"),
    ("core includes the engine", {"src/core/scene.h": "engine/lanes.h"},
     1, 'src/core/scene.h:4: includes "engine/lanes.h": core is below engine'),
    ("the lesson includes the engine", {"src/bdpt/lesson.cpp": "engine/bdpt_engine.h"},
     1, 'src/bdpt/lesson.cpp:3: includes "engine/bdpt_engine.h": bdpt is below engine'),
    ("a chapter includes a later chapter", {"src/camera/camera.h": "path_tracing/path_tracer.h"},
     1, 'src/camera/camera.h:2: includes "path_tracing/path_tracer.h": camera is below path_tracing'),
    ("the registry includes a command", {"src/app/algorithms.cpp": "convergence/convergence.h"},
     1, 'src/app/algorithms.cpp:2: includes "convergence/convergence.h": app is below convergence'),
    ("a command includes the viewer", {"src/cli/main.cpp": "viewer/session.h"},
     1, 'src/cli/main.cpp:3: includes "viewer/session.h": cli is below viewer'),
    ("a chapter program includes tests/", {"src/probability/demo.cpp": "support/chi2.h"},
     1, 'src/probability/demo.cpp:1: includes "support/chi2.h": src/ and viewer/ never include tests/'),
    ("the viewer includes tests/", {"viewer/app.cpp": "tests/support/process.h"},
     1, 'viewer/app.cpp:1: includes "tests/support/process.h": src/ and viewer/ never include tests/'),
    ("one layer both ways", {"src/path_tracing/path_tracer.h": "light_tracing/light_tracer.h",
                             "src/light_tracing/light_tracer.cpp": "path_tracing/path_tracer.h"},
     1, "light_tracing and path_tracing include each other"),
    ("a folder in no layer", {"src/extras/thing.cpp": "core/scene.h"}, 1, "src/extras/thing.cpp: folder `extras` is in no layer"),
]
for what, planted, code, text in CASES:
    expect(what, {path: f'#include "{header}"\n' for path, header in planted.items()}, code, text)

cases.finish()
