#!/usr/bin/env python3
"""Random numbers are drawn in an order the code states: no function call takes two
draws among its arguments.

    tools/check_draw_order.py [ROOT]

C++ leaves the order in which a call's arguments are evaluated to the compiler, so
`f(rng.uniform(), rng.uniform())` gives one image with GCC and another elsewhere.
The code draws a 2-D sample's two numbers with `rng.uniform2()` (src/core/rng.h), or
one statement per draw. This reads every statement of src/, viewer/ and tests/ and reports a
call whose parentheses hold two or more `uniform(`/`uniform2(` calls (braces inside
them excepted: a braced list is evaluated left to right), the innermost such call.
Prints one line per call, `file:line: ...`, and exits 1 if there is any.
"""
import os
import re
import sys

DRAW = re.compile(r"\buniform2?\(")
COMMENT = re.compile(r"//[^\n]*|/\*.*?\*/", re.DOTALL)
STRING = re.compile(r'"(?:\\.|[^"\\])*"')


def blank(match):
    """The matched text as spaces, its line breaks kept: offsets and lines stay."""
    return re.sub(r"[^\n]", " ", match.group(0))


def unordered_calls(text):
    """(offset, call text) of each call in `text` (comments and strings blanked)
    whose parentheses hold two draws."""
    found = []
    # A statement: up to its ';', with the braced lists in it (braces that hold no ';').
    for statement in re.finditer(r"(?:[^;{}]|\{[^{};]*\})*;", text):
        body = statement.group(0)
        if len(DRAW.findall(body)) < 2:
            continue
        # For each '(' that opens a call, the draws inside it, not counting braced lists.
        stack = []  # (kind, position, draws)
        for i, ch in enumerate(body):
            if ch in "({":
                stack.append([ch, i, 0])
            elif ch in ")}" and stack:
                kind, start, draws = stack.pop()
                if kind == "(" and draws >= 2:
                    found.append((statement.start() + start, body[start:i + 1]))
                    draws = 0  # reported here, the innermost call that holds them
                if stack and kind == "(":
                    stack[-1][2] += draws
            elif DRAW.match(body, i) and stack:
                stack[-1][2] += 1
    return found


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    problems = 0
    for folder in ("src", "viewer", "tests"):
        for directory, _, files in os.walk(os.path.join(root, folder)):
            for name in sorted(files):
                if not name.endswith((".h", ".cpp")):
                    continue
                path = os.path.join(directory, name)
                with open(path, encoding="utf-8") as f:
                    source = f.read()
                text = STRING.sub(blank, COMMENT.sub(blank, source))
                for offset, call in unordered_calls(text):
                    line = text.count("\n", 0, offset) + 1
                    call = " ".join(call.split())
                    print(f"{os.path.relpath(path, root)}:{line}: two draws in one call's arguments, in an order "
                          f"C++ leaves open: {call[:80]}; draw them one statement each, or with uniform2()")
                    problems += 1
    print(f"draw order: {problems} unordered draw{'s' if problems != 1 else ''}", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
