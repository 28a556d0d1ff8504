#!/usr/bin/env python3
"""Plots and the Markdown page of a convergence report (chapter 10, "results").

    .venv/bin/python tools/plot_convergence.py OUT_DIR [--max-width PIXELS]

OUT_DIR is what `edubpt converge` wrote: convergence.csv (every checkpoint),
summary.csv (every run of every study), meta.json, crops.json, images/*.png and
reference*.png. This script adds, per study S:
  error-S.png    RMSE and relMSE against seconds, log-log, with the slope -1/2
                 (RMSE) and -1 (relMSE) lines, the 1e-2 and 1e-3 thresholds
  compare-S.png  the equal-time images side by side with crops of the hard regions
and report.md, the page that puts them together with the time-to-quality table.
"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from PIL import Image  # noqa: E402

THRESHOLDS = (1e-2, 1e-3)
CROP_TITLES = {"caustic": "caustic (glass ball)", "mirror": "mirror ball", "light": "near the light"}


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def series(rows, run):
    pts = [(float(r["seconds"]), int(r["spp"]), float(r["rel_mse"]), float(r["rmse"]),
            float(r["reference_floor"])) for r in rows if r["algorithm"] == run]
    return [np.array(c) for c in zip(*pts)] if pts else None


def fnum(x, digits=3):
    return f"{x:.{digits}g}"


def time_to_quality(row, q):
    """Measured seconds to relMSE q, else an extrapolation along slope -1, else why not."""
    column = {1e-2: "seconds_to_1e-2", 1e-3: "seconds_to_1e-3"}[q]
    if row[column]:
        return fnum(float(row[column])) + " s"
    rel, secs = float(row["rel_mse"]), float(row["seconds"])
    if row["biased"] == "biased":
        bias2 = float(row["bias2"])
        if bias2 >= q:
            return f"never (bias² {fnum(bias2, 2)})"
        return "—"
    if rel > 0:
        return f"≈ {fnum(secs * rel / q, 2)} s (extrapolated)"
    return "—"


def plot_errors(rows, runs, summary, path, title):
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4), dpi=90)
    floor = None
    for i, run in enumerate(runs):
        s = series(rows, run)
        if s is None:
            continue
        t, _, rel, rmse, fl = s
        biased = summary[run]["biased"] == "biased"
        style = "--" if biased else "-"
        label = run + (" (biased)" if biased else "")
        ok = rmse > 0
        ax1.loglog(t[ok], rmse[ok], style, marker=".", ms=3, label=label, color=f"C{i}")
        ok = rel > 0
        ax2.loglog(t[ok], rel[ok], style, marker=".", ms=3, label=label, color=f"C{i}")
        floor = fl[-1] if floor is None else min(floor, fl[-1])
    # Guide lines: slope -1/2 for RMSE, -1 for relMSE, through the middle of the plotted data.
    for ax, slope, name in ((ax1, -0.5, "slope −½"), (ax2, -1.0, "slope −1")):
        x0, x1 = ax.get_xlim()
        y0, y1 = ax.get_ylim()
        xm, ym = math.sqrt(x0 * x1), math.sqrt(y0 * y1)
        xs = np.array([x0, x1])
        ax.loglog(xs, ym * (xs / xm) ** slope, ":", color="k", lw=1, label=name)
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
    lo, hi = ax2.get_ylim()
    for q in THRESHOLDS:
        if lo < q < hi:
            ax2.axhline(q, color="grey", lw=0.8, ls="-.")
            ax2.text(ax2.get_xlim()[0], q, f" relMSE {q:g}", va="bottom", fontsize=7, color="grey")
    if floor and lo < floor < hi:
        ax2.axhline(floor, color="brown", lw=0.8, ls=":")
        ax2.text(ax2.get_xlim()[1], floor, "reference's own noise (subtracted) ", va="bottom", ha="right",
                 fontsize=7, color="brown")
    ax1.set_xlabel("render time [s]")
    ax1.set_ylabel("RMSE (reference noise removed)")
    ax2.set_xlabel("render time [s]")
    ax2.set_ylabel("relMSE (reference noise removed)")
    ax1.grid(True, which="both", lw=0.3)
    ax2.grid(True, which="both", lw=0.3)
    ax1.legend(fontsize=7, loc="lower left")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    save_small(fig, path, colors=64)


def save_small(fig, path, colors=None):
    """Save a figure as PNG; with `colors`, as a palette image (noisy renders compress badly)."""
    fig.savefig(path)
    plt.close(fig)
    if colors:
        im = Image.open(path).convert("RGB")
        im.quantize(colors=colors, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE).save(
            path, optimize=True)


def compare_images(out_dir, runs, summary, crops, meta, path, title, max_width):
    refs = meta["references"]
    rows = []
    for run in runs:
        r = summary[run]
        png = os.path.join(out_dir, os.path.splitext(r["image"])[0] + ".png")
        rows.append((f"{run}\n{int(r['spp'])} spp, relMSE {fnum(float(r['rel_mse']))}", png))
    # One reference row per reference the runs use.
    seen = []
    for run in runs:
        ref = summary[run]["reference"]
        if ref not in seen:
            seen.append(ref)
    for ref in seen:
        info = next((v for v in refs.values() if os.path.splitext(v["png"])[0] == os.path.splitext(ref)[0]), None)
        png = os.path.join(out_dir, os.path.splitext(ref)[0] + ".png")
        name = "reference" + ("" if ref == "reference.exr" else " (" + os.path.splitext(ref)[0][10:] + ")")
        if info:
            name += f"\n{info['algorithm']}, {info['spp']} spp"
        rows.append((name, png))
    imgs = [np.asarray(Image.open(p).convert("RGB")) for _, p in rows]
    h, w = imgs[0].shape[:2]
    ncols = 1 + len(crops)
    scale = min(1.0, max_width / (w * (1 + 0.5 * len(crops))))
    fig_w = (w * scale * (1 + 0.5 * len(crops))) / 90 + 0.3
    fig_h = (h * scale) / 90 * len(rows) + 0.5
    fig, axes = plt.subplots(len(rows), ncols, figsize=(fig_w, fig_h), dpi=90,
                             gridspec_kw={"width_ratios": [2] + [1] * len(crops) if crops else [1]},
                             squeeze=False)
    for i, ((label, _), im) in enumerate(zip(rows, imgs)):
        ax = axes[i][0]
        ax.imshow(im, interpolation="antialiased")
        ax.text(0.01, 0.99, label, transform=ax.transAxes, va="top", ha="left", fontsize=6.5, color="white",
                bbox=dict(facecolor="black", alpha=0.6, lw=0, pad=1.5))
        for j, c in enumerate(crops):
            ax.add_patch(plt.Rectangle((c["x"] - 0.5, c["y"] - 0.5), c["width"], c["height"], fill=False,
                                       ec=f"C{j + 1}", lw=1))
            cax = axes[i][1 + j]
            cax.imshow(im[c["y"]:c["y"] + c["height"], c["x"]:c["x"] + c["width"]], interpolation="nearest")
            for side in cax.spines.values():
                side.set_edgecolor(f"C{j + 1}")
                side.set_linewidth(2)
            if i == 0:
                cax.set_title(CROP_TITLES.get(c["name"], c["name"]), fontsize=7)
        for a in axes[i]:
            a.set_xticks([])
            a.set_yticks([])
    fig.suptitle(title, fontsize=9)
    fig.tight_layout(pad=0.3, rect=(0, 0, 1, 1 - 0.3 / fig_h))
    save_small(fig, path, colors=96)


def markdown_table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir")
    ap.add_argument("--max-width", type=int, default=560, help="width of the image comparisons, pixels")
    args = ap.parse_args()
    d = args.dir
    meta = json.load(open(os.path.join(d, "meta.json")))
    crops = json.load(open(os.path.join(d, "crops.json")))
    rows = read_csv(os.path.join(d, "convergence.csv"))
    summary_rows = read_csv(os.path.join(d, "summary.csv"))
    scene = os.path.splitext(os.path.basename(meta["scene"]))[0]
    budget = f"{fnum(meta['seconds'])} s per run" if meta["seconds"] else f"{meta['spp']} passes per run"

    md = [f"# Convergence report: `{meta['scene']}`", ""]
    md.append(f"{meta['width']}×{meta['height']} pixels, {budget}, {meta['threads']} threads on "
              f"{meta['machine']} ({meta['hardware_threads']} hardware threads), {meta['date']}, seed {meta['seed']}.")
    md.append("")
    md.append("Errors are against a reference with the reference's own noise taken out: "
              "relMSE = mean over pixels and channels of ((I − R)² − Var R) / (R² + "
              f"{meta['rel_mse_epsilon']:g} R̄²), R̄ the reference's mean; RMSE = √(mean((I − R)² − Var R)). "
              f"Time is {'CPU time / threads' if meta.get('clock') == 'cpu' else 'wall-clock time'} of rendering "
              "(scoring excluded).")
    md.append("")
    for key, ref in meta["references"].items():
        md.append(f"- reference ({key}): `{ref['file']}`, {ref['algorithm']}, {ref['spp']} spp, seed {ref['seed']}, "
                  f"{fnum(ref['seconds'])} s")
    md.append("")
    for st in meta["studies"]:
        name, runs = st["name"], st["runs"]
        summary = {r["algorithm"]: r for r in summary_rows if r["study"] == name}
        plot = f"error-{name}.png"
        comp = f"compare-{name}.png"
        plot_errors(rows, runs, summary, os.path.join(d, plot), f"{scene}: {st['question']}")
        compare_images(d, runs, summary, crops, meta, os.path.join(d, comp),
                       f"{scene}, equal time ({budget})", args.max_width)
        md += [f"## {name}", "", st["question"], "", f"![error against time]({plot})", "",
               f"![equal-time images]({comp})", ""]
        table = []
        for run in runs:
            r = summary[run]
            table.append([f"`{run}`", fnum(float(r["seconds"])), r["spp"], fnum(float(r["samples_per_second"]) / 1e6),
                          fnum(float(r["rel_mse"])), fnum(float(r["rmse"])), fnum(float(r["slope_rmse"]), 2),
                          time_to_quality(r, 1e-2), time_to_quality(r, 1e-3),
                          r["biased"] + (" (by its settings)" if r["biased_by_settings"] == "yes" else "")])
        md.append(markdown_table(["run", "seconds", "spp", "M samples/s", "relMSE", "RMSE", "RMSE slope",
                                  "time to relMSE 1e-2", "time to relMSE 1e-3", "verdict"], table))
        md.append("")
        for run in runs:
            md.append(f"- `{run}`: {summary[run]['verdict']}")
        md.append("")
    md += ["Files: `convergence.csv` (every checkpoint), `summary.csv` (every run), `images/` (equal-time images, "
           "linear EXR and sRGB PNG), `crops.json` (the crop regions, projected from the scene through the camera).",
           ""]
    with open(os.path.join(d, "report.md"), "w") as f:
        f.write("\n".join(md))
    print(f"report: {os.path.join(d, 'report.md')}")


if __name__ == "__main__":
    sys.exit(main())
