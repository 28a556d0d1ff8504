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

# The error plot needs a reference: a long render of the command line, small.
sed 's/^resolution = \[640, 480\]/resolution = [160, 120]/' "$root/scenes/small-light-glass.toml" > "$tmp/glass-small.toml"
echo "  reference for the error plot (160 x 120, 512 passes)"
"$cli" render "$tmp/glass-small.toml" --algo bdpt --spp 512 --seed 99 -q -o "$tmp/reference.pfm" 2>/dev/null
echo "  viewer-error.png"
"$viewer" "$tmp/glass-small.toml" --reference "$tmp/reference.pfm" --seconds 20 --width 1600 --height 900 \
    --exposure 1 --tile-exposure 2 -q --screenshot "$out/viewer-error.png"
echo "done"
