"""Compose figures from rendered images (used by tools/make-figures).

    figures.py side-by-side OUT.png LABEL=IMAGE.png ...
"""
import sys

from PIL import Image, ImageDraw


def side_by_side(out, items):
    images = [(label, Image.open(path).convert("RGB")) for label, path in items]
    w = sum(im.width for _, im in images) + 8 * (len(images) - 1)
    h = max(im.height for _, im in images) + 22
    canvas = Image.new("RGB", (w, h), "white")
    draw = ImageDraw.Draw(canvas)
    x = 0
    for label, im in images:
        canvas.paste(im, (x, 22))
        draw.text((x + 4, 5), label, fill="black")
        x += im.width + 8
    canvas.save(out, optimize=True)


if __name__ == "__main__":
    if len(sys.argv) < 4 or sys.argv[1] != "side-by-side":
        sys.exit(__doc__)
    side_by_side(sys.argv[2], [a.split("=", 1) for a in sys.argv[3:]])
