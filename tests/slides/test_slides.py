#!/usr/bin/env python3
"""The slides in a real browser (ctest label `slides`):

1. tools/make-slides builds the deck; check_deck.py opens it in headless Chromium and
   finds no problem on any slide (overflow, images, raw TeX, keys, presenter window,
   one printed page per slide). Screenshots of every slide: build/slides/screenshots/,
   the print layout: build/slides/lecture.pdf.
2. A deck with deliberate faults must fail, each fault reported on its own slide and
   nothing on the good slides: a slide that overflows downwards, one with a code line
   too wide, an image that does not decode, TeX left as text.
3. tools/make-slides refuses a deck whose image file does not exist.
"""
import pathlib
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests" / "slides"))
sys.path.insert(0, str(ROOT / "tests" / "support"))
import check_deck  # noqa: E402
import needs  # noqa: E402

failures = []


def expect(condition, message):
    if not condition:
        failures.append(message)
        print("FAIL:", message)


def build(deck, out):
    return subprocess.run([str(ROOT / "tools" / "make-slides"), str(deck), str(out)],
                          capture_output=True, text=True)


BROKEN_DECK = """---
title: A deck with deliberate faults
---

# A good slide

- One short line, and $x^2$ as math.

# Too long

{long_list}

# Too wide

```
{wide_line}
```

# A broken image

![a PNG that does not decode](broken.png)

# Raw TeX

- The ratio \\frac{{p_s}}{{p_i}} was written without dollars, and $p_s $ has a space before its dollar.

# Markdown left as text

- The next heading has no blank line before it.
# A swallowed slide {{.part}}

# Another good slide

- Nothing wrong here.
"""


def main():
    needs.require("chromium", "pandoc")
    with tempfile.TemporaryDirectory(prefix="edubpt-slides-") as tmp:
        tmp = pathlib.Path(tmp)

        # 1. The real deck.
        html = tmp / "lecture.html"
        r = build(ROOT / "slides" / "lecture.md", html)
        expect(r.returncode == 0, f"tools/make-slides failed: {r.stderr.strip()}")
        if r.returncode == 0:
            count, problems = check_deck.check(html, ROOT / "build" / "slides" / "screenshots",
                                               ROOT / "build" / "slides" / "lecture.pdf")
            print(f"the deck: {count} slides, {len(problems)} problems")
            for p in problems:
                print("  ", p)
            expect(not problems, "the deck has problems (listed above)")
            expect(count >= 80, f"the deck has {count} slides, fewer than 80")
            shots = sorted((ROOT / "build" / "slides" / "screenshots").glob("slide-*.png"))
            expect(len(shots) == count, f"{len(shots)} screenshots for {count} slides")

        # 2. Deliberate faults.
        broken = tmp / "broken"
        broken.mkdir()
        (broken / "broken.png").write_bytes(b"\x89PNG\r\n\x1a\n" + b"not an image" * 20)
        (broken / "deck.md").write_text(BROKEN_DECK.format(
            long_list="\n".join(f"- line {i} of a list far too long for one slide" for i in range(40)),
            wide_line="x = " + "+".join(f"term_{i}" for i in range(60))))
        broken_html = tmp / "broken.html"
        r = build(broken / "deck.md", broken_html)
        expect(r.returncode == 0, f"tools/make-slides failed on the broken deck: {r.stderr.strip()}")
        if r.returncode == 0:
            count, problems = check_deck.check(broken_html)
            print(f"the broken deck: {count} slides, {len(problems)} problems")
            for p in problems:
                print("  ", p)
            on = {n: [p for p in problems if p.startswith(f"slide {n} ")] for n in range(1, count + 1)}
            expect(count == 8, f"the broken deck has {count} slides, not 8")
            expect(any("overflows" in p for p in on.get(3, [])), "the overflowing slide 3 was not reported")
            expect(any("extends past" in p or "overflows" in p or "cut off" in p for p in on.get(4, [])),
                   "the too-wide slide 4 was not reported")
            expect(any("image did not load" in p for p in on.get(5, [])), "the broken image on slide 5 was not reported")
            expect(any("raw TeX" in p for p in on.get(6, [])), "the raw TeX on slide 6 was not reported")
            expect(any("Markdown left as text" in p for p in on.get(7, [])),
                   "the swallowed heading on slide 7 was not reported")
            for good in (1, 2, 8):
                expect(not on.get(good), f"good slide {good} reported: {on.get(good)}")

        # 3. A missing image file stops the build.
        missing = tmp / "missing"
        missing.mkdir()
        (missing / "deck.md").write_text("# A slide\n\n![gone](no-such-image.png)\n")
        r = build(missing / "deck.md", tmp / "missing.html")
        expect(r.returncode != 0, "tools/make-slides built a deck whose image file does not exist")
        expect(not (tmp / "missing.html").exists(), "tools/make-slides wrote a deck with a missing image")

    print("slides: ok" if not failures else f"slides: {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
