#!/usr/bin/env python3
"""tools/check_draw_order.py catches what it is for: on a small tree, draws in an order
the code states pass (one per statement, uniform2(), a braced list, a comment or a
string that names two), and each call that takes two draws as arguments fails, with
its file and line: a direct call, a call nested in another, one inside a lambda, one in
one branch of ?:, one in viewer/ and one in tests/."""
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent / "support"))
from file_tree import CheckerCases  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
CHECK = ROOT / "tools" / "check_draw_order.py"

# Draws in a stated order: a tree the checker must pass.
CLEAN = {
    "src/core/sampling.h": "\n".join([
        "inline Vec3 ordered(Rng& rng) {",
        "    const double u1 = rng.uniform(), u2 = rng.uniform();  // f(rng.uniform(), rng.uniform())",
        "    const auto [v1, v2] = rng.uniform2();",
        "    const Vec3 o{rng.uniform(), rng.uniform(), rng.uniform()};",
        "    log(\"f(rng.uniform(), rng.uniform())\");",
        "    return sample(u1, u2) + sample(v1, v2) + o;",
        "}", ""]),
}

cases = CheckerCases("draw order checker", lambda root: [sys.executable, str(CHECK), str(root)])

CASES = [  # what is planted, {file: text}, and what the checker must say
    ("draws in a stated order", {}, 0, "draw order: 0 unordered draws"),
    ("a direct call", {"src/light_tracing/light.cpp": "void f(Rng& rng) {\n    y.n = sample_uniform_sphere(rng.uniform(), rng.uniform());\n}\n"},
     1, "src/light_tracing/light.cpp:2: two draws in one call's arguments"),
    ("a call in a call", {"src/a.cpp": "\n\nVec3 d = Frame(n).to_world(sample(rng.uniform(), rng.uniform()));\n"},
     1, "src/a.cpp:3: two draws in one call's arguments, in an order C++ leaves open: (rng.uniform(), rng.uniform())"),
    ("two draws split over nested calls", {"src/b.cpp": "x = f(g(rng.uniform()), rng.uniform2());\n"},
     1, "src/b.cpp:1: two draws"),
    ("a lambda's body", {"src/c.h": "auto s = [](Rng& g) { return sphere(g.uniform(), g.uniform()); };\n"},
     1, "src/c.h:1: two draws"),
    ("one branch of ?:", {"src/d.h": "x = i == 0 ? light(rng.uniform()) : lobe(rng.uniform(), rng.uniform());\n"},
     1, "src/d.h:1: two draws"),
    ("the viewer", {"viewer/e.cpp": "p = pick(rng.uniform(),\n         rng.uniform());\n"}, 1, "viewer/e.cpp:1: two draws"),
    ("a test", {"tests/test_f.cpp": "CHECK(a.uniform() == b.uniform());\n"}, 1, "tests/test_f.cpp:1: two draws"),
]
for what, planted, code, text in CASES:
    cases.expect(what, {**CLEAN, **planted}, code, text)

cases.finish()
