#!/usr/bin/env python3
"""tools/check-code-shape catches what it is for: a function of 81 lines fails and
one of 80 passes; JSON keys written in a string literal fail, one in a comment
passes; an engine kernel may be long."""
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent / "support"))
from file_tree import CheckerCases  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
CHECK = ROOT / "tools" / "check_code_shape.py"


def function(name, lines):
    """A C++ function `lines` lines long, its name's line and its brace included."""
    body = [f"    x += {i};" for i in range(lines - 3)]
    return "\n".join([f"int {name}(int x) {{", *body, "    return x;", "}"]) + "\n"


cases = CheckerCases("code shape checker", lambda root: [sys.executable, str(CHECK), "--root", str(root)])
expect = cases.expect

expect("80 lines", {"src/a.cpp": function("eighty", 80)}, 0)
expect("81 lines", {"src/a.cpp": function("eighty_one", 81)}, 1, "src/a.cpp:1: eighty_one is 81 lines (at most 80)")
expect("in viewer/", {"viewer/b.cpp": function("long_panel", 120)}, 1, "viewer/b.cpp:1: long_panel is 120 lines")
expect("a kernel", {"src/engine/bdpt_engine.cpp": function("bdpt_row", 200)}, 0)
expect("a key in a literal", {"src/j.cpp": 'const char* s = "{\\"spp\\": 3}";\n'}, 1,
       "src/j.cpp:1: JSON written by hand")
expect("a key by concatenation", {"src/j.cpp": '\n\nvoid f(std::ostream& o, const char* k) { o << "\\"" << k << "\\": [1]"; }\n'},
       1, "src/j.cpp:3: JSON written by hand")
expect("a key looked for by hand", {"src/j.cpp": 'auto at = line.find("\\"" + key + "\\":");\n'}, 1,
       "src/j.cpp:1: JSON written by hand")
expect("a key in a comment", {"src/j.cpp": '// writes {\\"spp\\": 3}\n/* and {\\"seed\\": 1} */\nint x;\n'}, 0)
expect("an error message with a quoted name", {"src/j.cpp": 'auto m = "run \\"" + label + "\\": unknown";\n'}, 0)

cases.finish()
