"""The slides' diagrams, computed from the project's own numbers (tools/make-figures runs it).

    slide_figures.py camera OUT.png SCENE.toml     thin lens: sensor, lens, object plane, a ray
                                                   bundle, the circle of confusion of a point off
                                                   the object plane (the scene's camera values)
    slide_figures.py strategies OUT_GRID.png OUT_PATH.png
                                                   the (s, t) strategies of a 7-eye, 5-light vertex
                                                   sample, and the 6 ways to make a 5-vertex path
    slide_figures.py mis OUT.png MIS.txt           the MIS weights of the lecture's example (the
                                                   table build/chapters/mis prints) as bars
    slide_figures.py walkthrough OUTDIR INSPECT.json S,T
                                                   one traced sample (edubpt inspect --json), side
                                                   and top view, one picture per vertex of each
                                                   subpath; the MIS weights of connection (S, T)
    slide_figures.py joins OUT.png INSPECT.json
                                                   chapter 7: one traced sample's two subpaths (side
                                                   view) and what every join (s, t) of them gave
    slide_figures.py grid OUT.png LABEL=IMAGE.png ...
                                                   rendered images, two a row, labelled
"""
import json
import math
import pathlib
import re
import sys
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Circle, Ellipse, Rectangle  # noqa: E402

EYE = "#1f5fbf"
LIGHT = "#d9730d"
CONNECT = "#2a9d3a"
plt.rcParams.update({"font.size": 11, "font.family": "DejaVu Sans", "savefig.dpi": 130})


def save(fig, out):
    pathlib.Path(out).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, bbox_inches="tight", facecolor="white")
    plt.close(fig)
    print(f"figure: {out}")


# ---------------------------------------------------------------------------
# The thin-lens camera (lecture Part 2: カメラモデル, レンズの公式, 許容錯乱円)

def camera(out, scene_file):
    cam = tomllib.loads(pathlib.Path(scene_file).read_text())["camera"]
    B, A, r = cam["sensor_to_lens"], cam["lens_to_object_plane"], cam["lens_radius"]
    half_h = cam["sensor_height"] / 2
    rows = cam["resolution"][1]
    pixel = cam["sensor_height"] / rows
    F = 1 / (1 / A + 1 / B)
    # u: distance along the axis from the lens towards the scene; h: height above the axis.
    fig, (ax, inset) = plt.subplots(1, 2, figsize=(14, 5.4), gridspec_kw={"width_ratios": [3.2, 1]})
    ax.set_aspect("equal")
    ax.axhline(0, color="#999", lw=0.6, ls=(0, (6, 4)))
    ax.plot([-B, -B], [-half_h, half_h], color="black", lw=3)
    ax.text(-B, half_h + 2, f"sensor\n(height {cam['sensor_height']:g})", ha="center", va="bottom")
    ax.add_patch(Ellipse((0, 0), 2.2, 2 * r, color="#8ecae6", alpha=0.8))
    ax.text(0, r + 2, f"thin lens\nradius {r:g}", ha="center", va="bottom")
    top = 46
    ax.plot([A, A], [-30, top], color="#555", lw=1.2, ls="--")
    ax.text(A, top + 1, "object plane\n(in focus)", ha="center", va="bottom")
    ax.annotate("", (-B, -28), (0, -28), arrowprops=dict(arrowstyle="<->"))
    ax.text(-B / 2, -29.5, f"B = {B:g}", ha="center", va="top")
    ax.annotate("", (0, -28), (A, -28), arrowprops=dict(arrowstyle="<->"))
    ax.text(A / 2, -29.5, f"A = {A:g}", ha="center", va="top")

    # A bundle from one sensor point x_I through the lens to its conjugate x_V.
    h_i = -0.6 * half_h
    h_v = -h_i * A / B
    lens_points = [r * k / 2 for k in (-2, -1, 0, 1, 2)]
    for h0 in lens_points:
        ax.plot([-B, 0, A], [h_i, h0, h_v], color=EYE, lw=1.1)
    ax.plot(-B, h_i, "o", color=EYE)
    ax.text(-B - 1.5, h_i, "$x_I$", ha="right", va="center", color=EYE, fontsize=14)
    ax.plot(A, h_v, "o", color=EYE)
    ax.text(A + 2, h_v, "$x_V = c + (c - x_I)\\,A/B$", ha="left", va="center", color=EYE, fontsize=13)

    # A point P off the object plane images at b != B: a disk on the sensor.
    a = 0.8 * A
    h_p = 0.75 * half_h
    b = 1 / (1 / F - 1 / a)
    h_img = -h_p * b / a

    def on_ray(h0, u):  # height at u (between -b and 0) of the ray from P through lens height h0
        return h0 + (h_img - h0) * (-u / b)

    coc = 2 * r * abs(b - B) / b
    for h0 in (-r, 0, r):
        ax.plot([a, 0, -B], [h_p, h0, on_ray(h0, -B)], color=LIGHT, lw=1.1 if h0 else 0.7)
    ax.plot(a, h_p, "o", color=LIGHT)
    ax.text(a + 2, h_p, f"P, off the object plane:\na = {a:g} from the lens", ha="left", va="center",
            color=LIGHT)

    ax.set_xlim(-B - 22, A + 62)
    ax.set_ylim(-36, top + 12)
    ax.axis("off")
    ax.set_title(f"The thin lens of {pathlib.Path(scene_file).name}:  1/A + 1/B = 1/F,  F = {F:.2f}", fontsize=13)

    # Zoom on the sensor: P's rays cross it before they meet at b, on a disk.
    u_right = -B + 1.5
    for h0 in (-r, r):
        inset.plot([u_right, -b], [on_ray(h0, u_right), h_img], color=LIGHT)
    inset.plot([-B, -B], [h_img - 1.5, h_img + 1.5], color="black", lw=3)
    inset.plot(-b, h_img, "o", color=LIGHT, ms=4)
    inset.text(-b + 0.1, h_img - 0.08, f"P's image,\nb = {b:.2f}", ha="left", va="top", color=LIGHT, fontsize=9)
    c_lo, c_hi = on_ray(r, -B), on_ray(-r, -B)
    inset.annotate("", (-B + 0.15, c_lo), (-B + 0.15, c_hi), arrowprops=dict(arrowstyle="<->", color="#b00"))
    inset.text(-B + 0.3, (c_lo + c_hi) / 2 + 0.05, f"circle of confusion\n2r|b − B|/b = {coc:.3f}\n"
               f"= {coc / pixel:.1f} pixels", ha="left", va="center", color="#b00", fontsize=9)
    inset.set_xlim(-b - 0.4, u_right + 1.8)
    inset.set_ylim(h_img - 0.9, h_img + 0.9)
    inset.set_xticks([]), inset.set_yticks([])
    inset.set_title("P at the sensor (zoomed)", fontsize=11)
    ax.text(A / 2 - 20, -21, "P's rays reach the sensor before they meet:\nP is imaged as a disk",
            color=LIGHT, fontsize=10, ha="center")
    save(fig, out)


# ---------------------------------------------------------------------------
# The strategies of one sample (lecture Part 6: 頂点間の接続, パスの接続とモンテカルロ積分)

def strategies(out_grid, out_path, n_eye=7, n_light=5):
    fig, ax = plt.subplots(figsize=(10, 5.6))
    cmap = plt.get_cmap("tab10")
    for s in range(n_light + 1):
        for t in range(n_eye + 1):
            n = s + t
            ok = n >= 2
            color = cmap((n - 2) % 10) if ok else "#eee"
            ax.add_patch(Rectangle((t, n_light - s), 0.94, 0.94, color=color, alpha=0.35 if ok else 1))
            label = f"{n} vertices\nlength {n - 1}" if ok else "no path"
            ax.text(t + 0.47, n_light - s + 0.47, label, ha="center", va="center", fontsize=9)
    for t in range(n_eye + 1):
        ax.text(t + 0.47, n_light + 1.1, f"t = {t}", ha="center", fontsize=11, color=EYE)
    for s in range(n_light + 1):
        ax.text(-0.15, n_light - s + 0.47, f"s = {s}", ha="right", va="center", fontsize=11, color=LIGHT)
    ax.text(0.47, -0.35, "the light path\ncrosses the lens", ha="center", va="top", fontsize=9)
    ax.text(n_eye / 2 + 0.5, -0.35, "every other cell: connect $y_{s-1}$ with $x_{t-1}$ by one segment",
            ha="center", va="top", fontsize=9)
    ax.text(-1.2, n_light + 0.47 - n_light, "", fontsize=1)
    ax.text(-0.15, -0.35, "", fontsize=1)
    ax.set_xlim(-1.3, n_eye + 1.1)
    ax.set_ylim(-1.2, n_light + 1.6)
    ax.axis("off")
    ax.set_title(f"One sample: {n_eye} eye vertices × {n_light} light vertices → "
                 f"{(n_eye + 1) * (n_light + 1) - 3} strategies (s, t), s + t vertices each", fontsize=12)
    ax.text(0.47, n_light + 0.2, "", fontsize=1)
    save(fig, out_grid)

    # The six strategies of a path of 5 vertices z_0 (light) ... z_4 (lens).
    k = 5
    fig, ax = plt.subplots(figsize=(10, 5.4))
    for row, s in enumerate(range(k, -1, -1)):
        y = -row
        t = k - s
        xs = list(range(k))
        for i in range(k - 1):
            connecting = (i == s - 1)
            ax.plot([xs[i], xs[i + 1]], [y, y], color=CONNECT if connecting else ("#bbb"),
                    lw=3 if connecting else 2, ls="--" if connecting else "-", zorder=1)
        for i in range(k):
            color = LIGHT if i < s else EYE
            ax.add_patch(Circle((xs[i], y), 0.14, color=color, zorder=2))
        if s == 0:
            note = "the eye subpath hits the light: $z_0$ is an eye vertex"
        elif t == 0:
            note = "the light subpath crosses the lens at $z_4$"
        else:
            note = f"connect $z_{{{s - 1}}}$ (light) with $z_{{{s}}}$ (eye)"
        ax.text(-0.6, y, f"s = {s}, t = {t}", ha="right", va="center", fontsize=12)
        ax.text(k - 0.4, y, note, ha="left", va="center", fontsize=10)
    for i in range(k):
        ax.text(i, 0.45, f"$z_{i}$", ha="center", fontsize=12)
    ax.text(0, -k - 0.65, "on the light", ha="center", fontsize=10)
    ax.text(k - 1, -k - 0.65, "on the lens", ha="center", fontsize=10)
    ax.set_aspect("equal")
    ax.set_xlim(-2.6, k + 4.6)
    ax.set_ylim(-k - 1, 1)
    ax.axis("off")
    ax.set_title("One path of 5 vertices, six strategies: light vertices orange, eye vertices blue, "
                 "the connection dashed", fontsize=11)
    save(fig, out_path)


# ---------------------------------------------------------------------------
# The MIS weights of the lecture's example (lecture 1.5: 具体例)

def mis(out, table_file):
    rows = {}
    for line in pathlib.Path(table_file).read_text().splitlines():
        m = re.match(r"\|\s*([XY])\s*\|(.*)\|\s*$", line)
        if m:
            rows[m.group(1)] = [float(v) for v in m.group(2).split("|")]
    if set(rows) != {"X", "Y"}:
        sys.exit(f"slide_figures.py mis: {table_file}: no rows X and Y in the lecture's example table")
    heuristics = ["balance", "power", "maximum"]
    fig, ax = plt.subplots(figsize=(10, 4.6))
    x = 0
    ticks, labels = [], []
    for point in ("X", "Y"):
        p1, p2, *w = rows[point]
        for h, name in enumerate(heuristics):
            w1, w2 = w[2 * h], w[2 * h + 1]
            ax.bar(x, w1, color=EYE, width=0.7, label="$w_1$" if x == 0 else None)
            ax.bar(x, w2, bottom=w1, color=LIGHT, width=0.7, label="$w_2$" if x == 0 else None)
            for bottom, w_i in ((0, w1), (w1, w2)):
                if w_i > 0.05:
                    ax.text(x, bottom + w_i / 2, f"{w_i:.3f}", ha="center", va="center", color="white")
            ticks.append(x)
            labels.append(name)
            x += 1
        ax.text(x - 2, 1.06, f"at {point}:  $p_1$ = {p1:g},  $p_2$ = {p2:g}", ha="center", fontsize=12)
        x += 0.8
    ax.set_xticks(ticks, labels)
    ax.set_ylim(0, 1.15)
    ax.set_ylabel("weight (w₁ + w₂ = 1)")
    ax.legend(loc="upper right", bbox_to_anchor=(1.12, 1.0))
    for side in ("top", "right"):
        ax.spines[side].set_visible(False)
    ax.set_title(f"The weights build/chapters/mis computes ({pathlib.Path(table_file).name})", fontsize=11)
    save(fig, out)


# ---------------------------------------------------------------------------
# One traced sample of the Cornell box, step by step (lecture Part 5:
# パストレーシングによるサンプリングの例, ライトトレーシングによるサンプリングの例)

def walkthrough(outdir, inspection_file, strategy):
    """One picture per vertex of each subpath (walk-eye-N.png, walk-light-N.png), both
    subpaths whole (walk-eye-all.png, walk-light-all.png), and the MIS weights of every
    strategy of the path that connection `strategy` ("s,t") makes (walk-mis.png)."""
    data = json.loads(pathlib.Path(inspection_file).read_text())
    spheres = data["spheres"]
    where = f"{pathlib.Path(data['scene']).name}, pixel ({data['pixel'][0]}, {data['pixel'][1]}), sample {data['sample']}"
    for side, color, letter in (("eye", EYE, "x"), ("light", LIGHT, "y")):
        vertices = data[f"{side}_subpath"]
        for step in list(range(1, len(vertices) + 1)) + ["all"]:
            shown = vertices if step == "all" else vertices[:step]
            fig, axes = plt.subplots(2, 1, figsize=(6.2, 5.6))
            for ax, (name, axis) in zip(axes, (("side view", 1), ("top view", 0))):
                draw_box(ax, spheres, data["camera"], axis)
                zs = [v["position"][2] for v in shown]
                hs = [v["position"][axis] for v in shown]
                ax.plot(zs, hs, color=color, lw=1.6, zorder=3)
                if step != "all" and len(shown) >= 2:
                    ax.plot(zs[-2:], hs[-2:], color=color, lw=3.2, zorder=3)
                for i, v in enumerate(shown):
                    specular = v["kind"] == "specular"
                    ax.plot(zs[i], hs[i], "D" if specular else "o", color=color, zorder=4,
                            ms=8 if (step != "all" and i == len(shown) - 1) else 5)
                    ax.annotate(f"{letter}$_{i}$", (zs[i], hs[i]), xytext=(4, 3), textcoords="offset points",
                                color=color, fontsize=11, zorder=5)
                ax.set_ylabel(name + (" (y up)" if axis == 1 else " (x)"), fontsize=9)
            last = shown[-1]
            beta = last["throughput"]
            if step == "all":
                title = f"the {side} subpath: {len(vertices)} vertices\n({where})"
            else:
                kind = {"lens": "", "light": "", "surface": ", diffuse", "specular": ", specular"}[last["kind"]]
                title = (f"{letter}{step - 1} on {sphere_name(spheres, last['sphere'])}{kind}:  "
                         f"β = ({beta[0]:.4g}, {beta[1]:.4g}, {beta[2]:.4g})")
            axes[0].set_title(title, fontsize=11)
            axes[1].set_xlabel("z  (the camera looks towards −z; ◆ mirror or glass vertex)", fontsize=9)
            fig.tight_layout()
            save(fig, pathlib.Path(outdir, f"walk-{side}-{step if step == 'all' else step - 1}.png"))

    s, t = (int(v) for v in strategy.split(","))
    matches = [c for c in data["connections"] if c["s"] == s and c["t"] == t]
    if not matches:
        sys.exit(f"slide_figures.py walkthrough: {inspection_file}: no connection ({s}, {t})")
    c = matches[0]
    k = c["length"]
    fig, ax = plt.subplots(figsize=(10, 3.9))
    width = 0.27
    for j, (h, col) in enumerate((("power", EYE), ("balance", LIGHT), ("uniform", "#888"))):
        w = c["weights_of_path"][h]
        xs = [i + (j - 1) * width for i in range(len(w))]
        ax.bar(xs, w, width=width, color=col, label=h)
        for x, v in zip(xs, w):
            if v > 0.005:
                ax.text(x, v + 0.02, f"{v:.2f}", ha="center", fontsize=8)
    labels = []
    for i in range(k + 2):
        mark = "" if c["possible"][i] else "\n(impossible)"
        labels.append(f"s = {i}, t = {k + 1 - i}{mark}")
    ax.set_xticks(range(k + 2), labels, fontsize=9)
    ax.set_ylim(0, 1.25)
    ax.set_ylabel("MIS weight")
    ax.legend(loc="upper right", fontsize=9, ncols=3)
    for spine in ("top", "right"):
        ax.spines[spine].set_visible(False)
    ax.set_title(f"Every strategy of the {k + 1}-vertex path that (s, t) = ({s}, {t}) made: {where}", fontsize=10)
    save(fig, pathlib.Path(outdir, "walk-mis.png"))



# ---------------------------------------------------------------------------
# One sample's subpaths and every join (s, t) of them (chapter 7; lecture Part 6:
# パスの接続の例, パスの接続とモンテカルロ積分)

JOIN_COLORS = {"contributes": CONNECT, "blocked": "#c9c9c9", "specular": "#9fc3e6",
               "not_on_sensor": "#e8d9a0", "zero": "#e0e0e0", "none": "#f4f4f4"}


def joins(out, inspection_file):
    """The eye subpath and the light subpath of one traced sample (edubpt inspect
    --json) in a side view, and beside them the grid of every strategy (s, t): what
    the join gave in this sample (the table build/chapters/bdpt prints, section 0)."""
    data = json.loads(pathlib.Path(inspection_file).read_text())
    eye, light = data["eye_subpath"], data["light_subpath"]
    where = f"{pathlib.Path(data['scene']).name}, pixel ({data['pixel'][0]}, {data['pixel'][1]}), sample {data['sample']}"
    fig, (ax, grid) = plt.subplots(1, 2, figsize=(15, 5.4), gridspec_kw={"width_ratios": [1.35, 1]})
    draw_box(ax, data["spheres"], data["camera"], 1)
    for vertices, color, letter in ((eye, EYE, "x"), (light, LIGHT, "y")):
        zs = [v["position"][2] for v in vertices]
        hs = [v["position"][1] for v in vertices]
        ax.plot(zs, hs, color=color, lw=1.8, zorder=3, label=f"{'eye' if letter == 'x' else 'light'} subpath")
        for i, v in enumerate(vertices):
            ax.plot(zs[i], hs[i], "D" if v["kind"] == "specular" else "o", color=color, ms=6, zorder=4)
            ax.annotate(f"{letter}$_{i}$", (zs[i], hs[i]), xytext=(4, 3), textcoords="offset points",
                        color=color, fontsize=11, zorder=5)
    for c in data["connections"]:
        if c["status"] == "contributes" and c["segment"]:
            a, b = (data[f"{r['subpath']}_subpath"][r["index"]]["position"] for r in c["segment"])
            ax.plot([a[2], b[2]], [a[1], b[1]], color=CONNECT, lw=0.8, ls="--", zorder=2)
    ax.legend(loc="upper right", fontsize=9)
    ax.set_title(f"{len(eye)} eye and {len(light)} light vertices ({where});\n"
                 "dashed: the joins that add light (◆ glass vertex)", fontsize=11)
    ax.set_xlabel("z (the camera looks towards −z)", fontsize=9)

    n_eye, n_light = len(eye), len(light)
    made = {(c["s"], c["t"]): c for c in data["connections"]}
    for s in range(n_light + 1):
        for t in range(n_eye + 1):
            c = made.get((s, t))
            if s + t < 2:
                status, label = "none", "no path"
            elif c is None:
                status, label = "none", "not on\na light" if s == 0 else "no\ncrossing"
            elif c["status"] == "contributes":
                status, label = "contributes", f"adds\nw = {c['weight']['power']:.2f}"
            else:
                status, label = c["status"], c["status"].replace("_", " ")
            y = n_light - s
            grid.add_patch(Rectangle((t, y), 0.94, 0.94, color=JOIN_COLORS[status]))
            grid.text(t + 0.47, y + 0.47, label, ha="center", va="center", fontsize=8,
                      color="white" if status == "contributes" else "#333")
    for t in range(n_eye + 1):
        grid.text(t + 0.47, n_light + 1.15, f"t = {t}", ha="center", fontsize=10, color=EYE)
    for s in range(n_light + 1):
        grid.text(-0.1, n_light - s + 0.47, f"s = {s}", ha="right", va="center", fontsize=10, color=LIGHT)
    grid.set_xlim(-0.9, n_eye + 1.05)
    grid.set_ylim(-0.2, n_light + 1.6)
    grid.set_aspect("equal")
    grid.axis("off")
    grid.set_title(f"every join (s, t): s light vertices y$_0$..y$_{{s-1}}$ and t eye vertices, "
                   f"{(n_eye + 1) * (n_light + 1) - 3} strategies;\nw: its power weight", fontsize=11)
    save(fig, out)


def sphere_name(spheres, index):
    return "the lens" if index < 0 else next(s["name"] for s in spheres if s["id"] == index)


def draw_box(ax, spheres, camera, axis):
    """The Cornell box from the side (axis 1: y up) or from above (axis 0: x), z to the right."""
    lo, hi = (0, 81.6) if axis == 1 else (1, 99)
    ax.add_patch(Rectangle((0, lo), 250, hi - lo, fill=False, color="#888"))
    for s in spheres:
        if s["radius"] > 1000:
            continue
        face = {"mirror": "#ccd", "glass": "#cef"}.get(s["material"], "#dfd")
        if any(s["emission"]):
            face = "#ffe066"
        c = s["center"]
        ax.add_patch(Circle((c[2], c[axis]), s["radius"], facecolor=face, edgecolor="#777", alpha=0.8, lw=0.8))
        ax.text(c[2], c[axis], s["name"], ha="center", va="center", fontsize=8, color="#555")
    lens = camera["lens_center"]
    r = camera["lens_radius"]
    ax.plot([lens[2], lens[2]], [lens[axis] - r, lens[axis] + r], color="#3a86c8", lw=3)
    sensor = camera["sensor_center"]
    half = (camera["sensor_height"] if axis == 1 else camera["sensor_width"]) / 2
    ax.plot([sensor[2], sensor[2]], [sensor[axis] - half, sensor[axis] + half], color="black", lw=2)
    ax.set_aspect("equal")
    ax.set_xlim(-5, 255)
    ax.set_ylim(lo - 5, hi + 5)
    ax.tick_params(labelsize=7)


# ---------------------------------------------------------------------------
# Rendered images in a labelled grid (レンダリング結果: BDPT samples per pixel)

def image_grid(out, *items):
    """image_grid OUT LABEL=IMAGE ...: two images a row, each labelled above, at most 480
    pixels wide, in a palette of 256 colours (a small file)."""
    from PIL import Image, ImageDraw, ImageFont
    images = [(label, Image.open(path).convert("RGB")) for label, path in (a.split("=", 1) for a in items)]
    w, h = images[0][1].size
    if w > 480:
        w, h = 480, round(h * 480 / w)
    font = ImageFont.truetype(matplotlib.font_manager.findfont("DejaVu Sans"), max(14, h // 20))
    band = font.size + 10
    columns = 2
    rows = (len(images) + columns - 1) // columns
    canvas = Image.new("RGB", (columns * w + (columns - 1) * 8, rows * (h + band)), "white")
    draw = ImageDraw.Draw(canvas)
    for i, (label, im) in enumerate(images):
        x, y = (i % columns) * (w + 8), (i // columns) * (h + band)
        draw.text((x + 4, y + 4), label, fill="black", font=font)
        canvas.paste(im.resize((w, h), Image.Resampling.LANCZOS), (x, y + band))
    pathlib.Path(out).parent.mkdir(parents=True, exist_ok=True)
    canvas.quantize(256, method=Image.Quantize.MEDIANCUT).save(out, optimize=True)
    print(f"figure: {out}")


def main(argv):
    commands = {"camera": (camera, 2), "strategies": (strategies, 2), "mis": (mis, 2),
                "walkthrough": (walkthrough, 3), "joins": (joins, 2), "grid": (image_grid, None)}
    if len(argv) < 2 or argv[1] not in commands:
        sys.exit(__doc__)
    count = commands[argv[1]][1]
    if (count is not None and len(argv) - 2 != count) or (count is None and len(argv) < 4):
        sys.exit(__doc__)
    commands[argv[1]][0](*argv[2:])


if __name__ == "__main__":
    main(sys.argv)
