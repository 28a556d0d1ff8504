#!/usr/bin/env python3
"""The book's coverage rules, which tests/test_book.cpp runs (label book):

1. The lecture map: the table under "## The lecture map" in chapters/README.md has a
   row for every section of the lecture in LECTURE_SECTIONS (its number and its slide
   title), and every row links to chapter headings that exist (anchors as
   tools/check_links.py computes them).
2. Chapter 7's budget: chapters/07-bdpt.md has at most BDPT_CHAPTER_LINES lines.
3. The lesson without the engine: no line of chapters 1 to 7, prose, heading or
   excerpt, speaks of lanes (LANE_WORDS). The one exception is simple: in each chapter,
   the first line that links to chapter 11 (11-making-it-fast.md) may; write the one
   sentence that points to the engine so that its lane word stands on the line of the
   link.

    tools/check_book.py [ROOT]    ROOT: the folder holding chapters/ (default: the repository)

Prints one line per problem, "FILE:LINE: message", and exits 1 when there is one.
"""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_links import LINK, headings  # noqa: E402  (one home for the anchors)

# Every section of the lecture's outline (/work/shared/LECTURE.md, the slides' titles):
# the number and the slide title a row of the map must carry.
LECTURE_SECTIONS = [
    ("0", "edubptとは"), ("0", "細かい仕様"),
    ("1.1", "ロシアンルーレット"), ("1.2", "レンダリングのための確率論"), ("1.3", "確率密度の変換"),
    ("1.4", "ジオメトリファクタ"), ("1.5", "マルチプルインポータンスサンプリング"),
    ("2", "カメラモデル"), ("2", "画素の受ける光"), ("2", "光の波長"), ("2", "センシティビティ"),
    ("2", "レンズの公式"), ("2", "許容錯乱円"), ("2", "被写界深度"), ("2", "ボケ"), ("2", "ビネッティング"),
    ("3", "レンダリング方程式"), ("3", "対応するソースコード"),
    ("4", "双方向パストレーシング・理論編"), ("4.1", "双方向パストレが解く式"), ("4.2", "レンダリング方程式"),
    ("5", "双方向パストレーシング・実装編その１"),
    ("5.1", "パストレーシングによるパスのサンプリング"), ("5.1", "完全拡散面"), ("5.1", "完全鏡面"),
    ("5.1", "Diracのδ関数"), ("5.1", "完全ガラス面"), ("5.2", "ライトトレーシングによるパスのサンプリング"),
    ("6", "双方向パストレーシング・実装編その２"),
    ("6", "パスの接続の例"), ("6", "パスの接続とモンテカルロ積分"), ("6", "頂点間の接続"), ("6", "モンテカルロ積分"),
    ("6", "MISの重み計算"), ("6", "MISの重み計算の例"), ("6", "MISの重みの効率的計算"), ("6", "スペキュラ処理"),
    ("6", "パワーヒューリスティック"),
    ("7", "レンダリング結果"),
]
MAP_HEADING = "## The lecture map"
BDPT_CHAPTER = "07-bdpt.md"
BDPT_CHAPTER_LINES = 600
LESSON_CHAPTER = re.compile(r"0[1-7]-.*\.md$")
ENGINE_CHAPTER = "11-making-it-fast.md"
# lane, lanes, Lanes, four-lane, camera_lanes.h, lanes_in (not "planes"); four things
# at a time, at once or in flight, per register; AVX, SIMD, _mm256, [[likely]].
LANE_WORDS = re.compile(r"(?<![A-Za-z])[Ll]anes?(?![a-z])|Lanes|\bfour (?:[\w-]+ ){0,3}(?:at a time|at once|in flight)"
                        r"|per register|\bAVX|\bSIMD\b|_mm256|\[\[likely\]\]", re.IGNORECASE)


def map_rows(readme):
    """(line number, cells) of each row of the lecture map's table."""
    rows, inside = [], False
    with open(readme, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            if line.startswith("#"):
                inside = line.startswith(MAP_HEADING)
                continue
            if inside and line.startswith("|"):
                cells = [c.strip() for c in line.strip().strip("|").split("|")]
                if cells and not re.fullmatch(r"[-: ]*", cells[0]) and cells[0] != "§":
                    rows.append((number, cells))
    return rows


def check_map(chapters):
    readme = os.path.join(chapters, "README.md")
    path = os.path.relpath(readme, os.path.dirname(chapters))
    rows = map_rows(readme)
    if not rows:
        return [f"{path}:1: no lecture map (a table under \"{MAP_HEADING}\")"]
    problems, anchors = [], {}
    for number, cells in rows:
        links = [m.group(1) for m in LINK.finditer(" ".join(cells[2:]))]
        if not links:
            problems.append(f"{path}:{number}: lecture section {cells[0]} {cells[1]}: links to no chapter section")
        for target in links:
            name, _, anchor = target.partition("#")
            full = os.path.join(chapters, name)
            if not re.fullmatch(r"\d\d-[\w-]+\.md", name) or not anchor:
                problems.append(f"{path}:{number}: {target}: not a chapter section (NN-name.md#heading)")
            elif not os.path.exists(full):
                problems.append(f"{path}:{number}: {target}: no such chapter")
            elif anchor not in anchors.setdefault(name, headings(full)):
                problems.append(f"{path}:{number}: {target}: {name} has no heading with this anchor")
    for section, title in LECTURE_SECTIONS:
        if not any(cells[0] == section and title in cells[1] for _, cells in rows if len(cells) > 1):
            problems.append(f"{path}:1: the lecture map has no row for section {section} {title}")
    return problems


def check_budget(chapters):
    path = os.path.join(chapters, BDPT_CHAPTER)
    with open(path, encoding="utf-8") as f:
        count = sum(1 for _ in f)
    if count <= BDPT_CHAPTER_LINES:
        return []
    return [f"chapters/{BDPT_CHAPTER}:{count}: {count} lines, more than its budget of {BDPT_CHAPTER_LINES}"]


def check_lanes(chapters):
    problems = []
    for name in sorted(os.listdir(chapters)):
        if not LESSON_CHAPTER.match(name):
            continue
        pointer_used = False
        with open(os.path.join(chapters, name), encoding="utf-8") as f:
            for number, line in enumerate(f, 1):
                words = LANE_WORDS.findall(line)
                if not words:
                    continue
                if ENGINE_CHAPTER in line and not pointer_used:
                    pointer_used = True  # the chapter's one sentence pointing to chapter 11
                    continue
                problems.append(f"chapters/{name}:{number}: speaks of lanes ({', '.join(words)}): the lesson's "
                                f"chapters leave the engine to chapter 11, but for one line that links to it")
    return problems


def main(argv):
    root = argv[1] if len(argv) > 1 else os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    chapters = os.path.join(root, "chapters")
    problems = check_map(chapters) + check_budget(chapters) + check_lanes(chapters)
    for p in problems:
        print(p)
    print(f"book rules: the lecture map ({len(LECTURE_SECTIONS)} sections), chapter 7's budget, "
          f"no lanes in chapters 1-7: {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
