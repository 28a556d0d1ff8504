#!/usr/bin/env bash
# Regenerate the pictures of chapter 08 (chapters/images/viewer-*.png) with the
# headless viewer: no display needed. Usage:
#   tools/make-viewer-screenshots.sh [BUILD_DIR]     (default: build)
# SPP=N changes the number of passes (default 32); a run takes a few minutes on
# two cores. The per-pixel tables shown are written next to the pictures (CSV).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
viewer=$build/edubpt-viewer-headless
cli=$build/edubpt
out=$root/chapters/images
spp=${SPP:-32}
[ -x "$viewer" ] || { echo "no $viewer: build the project first" >&2; exit 1; }
mkdir -p "$out"
# Scenes and the reference go to the build tree; the paths the pictures show
# are relative to the project's root.
cd "$root"
tmp=$build/viewer-screenshots
mkdir -p "$tmp"
case "$tmp" in "$root"/*) tmp=${tmp#"$root"/} ;; esac

# The lecture's glass-ball scene (a small light above a glass ball, which
# focuses it into a caustic on the floor) at 320 x 240 pixels.
sed 's/^resolution = \[640, 480\]/resolution = [320, 240]/' "$root/scenes/small-light-glass.toml" > "$tmp/glass.toml"
caustic=160,208  # a pixel in the caustic under the ball
wall=100,119     # the back wall, left of the ball: lit by the light directly and indirectly
glow=160,24      # the ceiling just beside the light

shot() {  # shot NAME ARGS...: one screenshot of the whole interface
    local name=$1; shift
    echo "  $name.png"
    "$viewer" "$tmp/glass.toml" --spp "$spp" --width 1600 --height 900 --exposure 1 --tile-exposure 2 -q \
        --screenshot "$out/$name.png" "$@"
}

echo "writing to $out ($spp passes each):"
shot viewer-overview --click-pixel "$caustic" --dump-pixel-table "$out/viewer-caustic-power.csv"
shot viewer-caustic-tile --select-tile 4,1
shot viewer-glow --click-pixel "$glow" --dump-pixel-table "$out/viewer-glow-power.csv"
shot viewer-weights-power --tiles weight --grid-share 0.62 --click-pixel "$wall" \
    --dump-pixel-table "$out/viewer-wall-power.csv"
shot viewer-weights-balance --tiles weight --grid-share 0.62 --heuristic balance --click-pixel "$wall" \
    --dump-pixel-table "$out/viewer-wall-balance.csv"
shot viewer-unweighted --tiles unweighted --click-pixel "$caustic" --heuristic balance \
    --dump-pixel-table "$out/viewer-caustic-balance.csv"

# One sample taken apart (the inspect mode): a click traces that pixel's sample
# with the lesson's BDPT; the JSON beside each picture is what the panel lists.
sed 's/^resolution = \[640, 480\]/resolution = [320, 240]/' "$root/scenes/cornell.toml" > "$tmp/cornell.toml"
inspect_shot() {  # inspect_shot NAME SCENE PIXEL SAMPLE CONNECTION
    echo "  $1.png"
    "$viewer" "$2" --spp "$spp" --width 1600 --height 900 --exposure 1 -q --inspect \
        --click-pixel "$3" --inspect-sample "$4" --inspect-select "$5" --click 150,880 \
        --screenshot "$out/$1.png" --dump-inspection "$out/$1.json"
}
inspect_shot viewer-inspect-green "$tmp/cornell.toml" 160,125 1 1,2
inspect_shot viewer-inspect-caustic "$tmp/glass.toml" 146,198 0 4,1
inspect_shot viewer-inspect-lens "$tmp/cornell.toml" 30,55 0 2,0

# The inspection's latency, click to drawing: twelve scripted clicks, in the
# off-screen program and in the window under Xvfb (both software OpenGL here),
# into chapters/results/inspect-latency.txt, which chapter 8 quotes.
latency() {  # latency PROGRAM...: the viewer's line about the inspection
    "$@" "$tmp/cornell.toml" --spp 4 --width 1600 --height 900 --inspect \
        $(for p in 160,125 30,55 146,198 250,60 80,200 200,150 120,40 300,220 10,10 170,100 60,120 240,180; do
              echo --click-pixel $p; done) 2>&1 | sed -n 's/^edubpt-viewer: inspection of/inspection of/p'
}
echo "  ../results/inspect-latency.txt"
{
    echo "Measured on: $(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //'), $(nproc) cores, $(date -u +%Y-%m-%d)."
    echo
    echo "- \`edubpt-viewer-headless\` (OSMesa): $(latency "$viewer")"
    if command -v xvfb-run >/dev/null; then
        echo "- \`edubpt-viewer\` under \`xvfb-run\` (Mesa llvmpipe): $(latency xvfb-run -a -s "-screen 0 1600x900x24" "$build/edubpt-viewer" --frames 10)"
    fi
} > "$root/chapters/results/inspect-latency.txt"

# The error plot needs a reference: a long render of the command line, small.
sed 's/^resolution = \[640, 480\]/resolution = [160, 120]/' "$root/scenes/small-light-glass.toml" > "$tmp/glass-small.toml"
echo "  reference for the error plot (160 x 120, 512 passes)"
"$cli" render "$tmp/glass-small.toml" --algo bdpt --spp 512 --seed 99 -q -o "$tmp/reference.pfm" 2>/dev/null
echo "  viewer-error.png"
"$viewer" "$tmp/glass-small.toml" --reference "$tmp/reference.pfm" --seconds 20 --width 1600 --height 900 \
    --exposure 1 --tile-exposure 2 -q --screenshot "$out/viewer-error.png"
echo "done"
