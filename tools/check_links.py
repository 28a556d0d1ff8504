#!/usr/bin/env python3
"""Check the book's links: every relative link and image in the chapters, the
slides and the READMEs points at a file that exists (and, for #Lx-Ly, at lines
that exist; for #heading, at a heading that exists), and every numbered chapter
links to its neighbours, to its code in src/ and to its test in tests/.

    tools/check_links.py        (ctest runs it, label `book`)
"""
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LINK = re.compile(r"!?\[(?:[^\]\[]|\[[^\]]*\])*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
FENCE = re.compile(r"^\s*(```|~~~)")


def markdown_files():
    files = ["README.md", "CONTRIBUTING.md"]
    for folder in ("chapters", "slides"):
        path = os.path.join(ROOT, folder)
        if os.path.isdir(path):
            files += [os.path.join(folder, f) for f in sorted(os.listdir(path)) if f.endswith(".md")]
    return [f for f in files if os.path.exists(os.path.join(ROOT, f))]


def slug(heading):
    """GitHub's anchor for a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"[`*_]", "", heading.strip().lower())
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def headings(path):
    result = set()
    in_fence = False
    with open(path, encoding="utf-8") as f:
        for line in f:
            if FENCE.match(line):
                in_fence = not in_fence
            elif not in_fence and line.startswith("#"):
                result.add(slug(line.lstrip("#")))
    return result


def links_of(path):
    """(line number, target) of every link outside code blocks."""
    in_fence = False
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            if FENCE.match(line):
                in_fence = not in_fence
                continue
            if in_fence:
                continue
            for m in LINK.finditer(line):
                yield number, m.group(1)


def check_target(source, target):
    """None if the link resolves, else what is wrong."""
    if re.match(r"^[a-z]+:", target) or target.startswith("#") and not target[1:]:
        return None  # external (http:, mailto:) links are not checked offline
    path, _, anchor = target.partition("#")
    full = os.path.normpath(os.path.join(ROOT, os.path.dirname(source), path)) if path else os.path.join(ROOT, source)
    if not os.path.exists(full):
        return f"{path}: no such file"
    if not anchor:
        return None
    lines = re.fullmatch(r"L(\d+)(?:-L(\d+))?", anchor)
    if lines:
        last = int(lines.group(2) or lines.group(1))
        with open(full, encoding="utf-8", errors="replace") as f:
            count = sum(1 for _ in f)
        return None if last <= count else f"{target}: the file has only {count} lines"
    if full.endswith(".md") and anchor not in headings(full):
        return f"{target}: no heading with anchor #{anchor}"
    return None


def check_chapter(source, targets):
    """A numbered chapter links to prev/next, its code and its test."""
    problems = []
    name = os.path.basename(source)
    if not re.match(r"\d\d-", name):
        return problems
    if not any(t.startswith("../src/") for t in targets):
        problems.append("links to no code in src/")
    if not any(re.match(r"\.\./tests/test_\w+\.cpp", t) for t in targets):
        problems.append("links to no test in tests/")
    chapters = sorted(f for f in os.listdir(os.path.join(ROOT, "chapters")) if re.match(r"\d\d-.*\.md$", f))
    i = chapters.index(name)
    for neighbour in ([chapters[i - 1]] if i > 0 else []) + ([chapters[i + 1]] if i + 1 < len(chapters) else []):
        if neighbour not in targets:
            problems.append(f"does not link to its neighbour {neighbour}")
    if "README.md" not in targets:
        problems.append("does not link to the contents (README.md)")
    return problems


def main():
    errors = []
    count = 0
    for source in markdown_files():
        targets = []
        for line, target in links_of(os.path.join(ROOT, source)):
            count += 1
            targets.append(target.partition("#")[0])
            problem = check_target(source, target)
            if problem:
                errors.append(f"{source}:{line}: {problem}")
        if source.startswith("chapters" + os.sep):
            errors += [f"{source}: {p}" for p in check_chapter(source, targets)]
    for e in errors:
        print(e)
    print(f"links: {count} checked in {len(markdown_files())} files, {len(errors)} problems")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
