#!/bin/sh
# Regenerate every figure of chapter 10 (results) and the speed figures of chapters 10
# and 11 (making it fast):
#   tools/make-results.sh [SECONDS_PER_RUN] [RESOLUTION]    (default 3 s, 320x240)
#   tools/make-results.sh speed    (the speed figures only: about 1.5 min)
#   tools/make-results.sh convergence [SECONDS_PER_RUN] [RESOLUTION]    (no speed figures)
#   tools/make-results.sh sampler [SECONDS_PER_RUN] [RESOLUTION]    (default 2 s, 160x120: the
#     sampler study of chapter 10's "Stratified samples" only, each algorithm with the
#     independent and the sobol sampler on both scenes: 16 runs and 2 references, about 1.5 min)
# Runs `edubpt converge` with every study on scenes/cornell.toml and
# scenes/small-light-glass.toml (reports in out/results/SCENE/report.md, with every
# plot and equal-time comparison), then copies the chapter's figures to
# chapters/images/results-SCENE-*.png, and the CSVs, the report page, the reference's
# record and the benchmark's output (the numbers the chapter quotes) to
# chapters/results/ (SCENE-summary.csv, SCENE-convergence.csv, SCENE-report.md,
# SCENE-meta.json, SCENE-reference*.json); chapter 10's tables and figures are made from them by cog.
# The speed figures: `edubpt bench` (each algorithm with the engine and with the
# lesson's code) to chapters/results/bench.txt, and build/chapters/engine (each
# technique of the engine against the code it replaces, src/engine/demo.cpp) to
# chapters/results/engine-kernels.txt; the chapters take them in through cog
# (tools/excerpts.py: bench_table, lesson_table, kernel_table, ...).
# Time is CPU time / threads (--clock cpu), so a busy machine gives the same numbers,
# only later. With the defaults: 12 + 10 runs of 3 s and 3 references of 24 s, about
# 2.5 min on 2 free cores. The benchmark (build/edubpt bench) measures wall time.
# tools/profile-bdpt counts the engine's BDPT's instructions by function with callgrind
# (chapters/results/profile-bdpt.txt). EDUBPT_ORIGINAL=DIR, a checkout of
# https://github.com/githole/edubpt, also times the lecture's original code against this
# one, the engine and the lesson's code, and compares their errors at equal time
# (tools/bench-original, 3 rounds at 320x240, about 4 min).
set -eu
cd "$(dirname "$0")/.."
SPEED_ONLY= CONVERGENCE_ONLY= SAMPLER_ONLY=
if [ "${1:-}" = speed ]; then SPEED_ONLY=1; shift; fi
if [ "${1:-}" = sampler ]; then SAMPLER_ONLY=1; shift; fi
if [ "${1:-}" = convergence ]; then CONVERGENCE_ONLY=1; shift; fi
SECONDS_PER_RUN=${1:-3}
RESOLUTION=${2:-320x240}
EDUBPT=${EDUBPT:-build/edubpt}
ENGINE=${ENGINE:-build/chapters/engine}
PYTHON=.venv/bin/python
[ -x "$EDUBPT" ] || { echo "tools/make-results.sh: $EDUBPT not built (cmake --build build)" >&2; exit 2; }
[ -x "$ENGINE" ] || { echo "tools/make-results.sh: $ENGINE not built (cmake --build build --target chapter_engine)" >&2; exit 2; }
[ -x "$PYTHON" ] || { echo "tools/make-results.sh: no .venv (run tools/setup)" >&2; exit 2; }

mkdir -p out/results chapters/images chapters/results
# The sampler study (chapter 10, "Stratified samples"): every algorithm with either
# sampler, small and short, to out/results/SCENE-sampler and chapters/results/SCENE-sampler-*.
sampler_study() {
  seconds=${1:-2} resolution=${2:-160x120}
  for scene in cornell small-light-glass; do
    r=out/results/$scene-sampler
    "$EDUBPT" converge "scenes/$scene.toml" --study sampler --time "$seconds" --resolution "$resolution" \
      --clock cpu --exposure "$( [ $scene = small-light-glass ] && echo 1 || echo 0 )" -o "$r" --no-plot -q \
      > "$r.txt"
    cat "$r.txt"
    "$PYTHON" tools/plot_convergence.py "$r" --max-width 440 >/dev/null
    cp "$r/error-sampler.png" "chapters/images/results-$scene-sampler.png"
    cp "$r/summary.csv" "chapters/results/$scene-sampler-summary.csv"
    cp "$r/convergence.csv" "chapters/results/$scene-sampler-convergence.csv"
    cp "$r/meta.json" "chapters/results/$scene-sampler-meta.json"
  done
}
if [ -n "$SAMPLER_ONLY" ]; then
  sampler_study "$@"
  tools/excerpts sync >/dev/null
  echo "tools/make-results.sh: the sampler study in out/results/*-sampler, chapters/results/*-sampler-*"
  exit 0
fi
for scene in cornell small-light-glass; do
  [ -z "$SPEED_ONLY" ] || break
  case $scene in
    cornell) studies=algorithms,heuristics,path-length,lens ;;
    # No mirror ball; the lens study is the same question as on the Cornell box.
    small-light-glass) studies=algorithms,heuristics,path-length ;;
  esac
  "$EDUBPT" converge "scenes/$scene.toml" --study "$studies" --time "$SECONDS_PER_RUN" \
    --resolution "$RESOLUTION" --clock cpu --exposure "$( [ $scene = small-light-glass ] && echo 1 || echo 0 )" \
    -o "out/results/$scene" --no-plot -q > "out/results/$scene.txt"
  cat "out/results/$scene.txt"
  "$PYTHON" tools/plot_convergence.py "out/results/$scene" --max-width 440 >/dev/null
  # The chapter's figures: every error plot, the equal-time images of the algorithms.
  r=out/results/$scene
  cp "$r/error-algorithms.png" "chapters/images/results-$scene-convergence.png"
  cp "$r/compare-algorithms.png" "chapters/images/results-$scene-equal-time.png"
  for study in heuristics path-length lens; do
    if [ -f "$r/error-$study.png" ]; then cp "$r/error-$study.png" "chapters/images/results-$scene-$study.png"; fi
  done
  cp "out/results/$scene/summary.csv" "chapters/results/$scene-summary.csv"
  cp "out/results/$scene/convergence.csv" "chapters/results/$scene-convergence.csv"
  cp "out/results/$scene/report.md" "chapters/results/$scene-report.md"
  cp "$r/meta.json" "chapters/results/$scene-meta.json"  # the machine, the date, the references
  for record in "$r"/reference*.json; do cp "$record" "chapters/results/$scene-$(basename "$record")"; done
done
[ -n "$SPEED_ONLY" ] || sampler_study
if [ -n "$CONVERGENCE_ONLY" ]; then
  tools/excerpts sync >/dev/null  # chapter 10's tables are made from these files
  du -ch chapters/images/results-* | tail -1
  echo "tools/make-results.sh: reports in out/results/*/report.md, figures in chapters/images/results-*, numbers in chapters/results/"
  exit 0
fi
# Each algorithm with the engine and with the lesson's code (the NAME lesson lines).
"$EDUBPT" bench scenes/cornell.toml --engines fast,lesson > chapters/results/bench.txt
cat chapters/results/bench.txt
# Each technique of the engine against the code it replaces, one thread, 5 rounds.
"$ENGINE" --rounds 5 --seconds 0.2 > chapters/results/engine-kernels.txt
cat chapters/results/engine-kernels.txt
# Where the engine's BDPT spends its instructions (callgrind, on its own build: about 2 min).
tools/profile-bdpt > chapters/results/profile-bdpt.txt
cat chapters/results/profile-bdpt.txt
# With a checkout of the lecture's original code (EDUBPT_ORIGINAL=DIR), both timed in turns.
if [ -n "${EDUBPT_ORIGINAL:-}" ]; then
  tools/bench-original "$EDUBPT_ORIGINAL" --rounds 3 --resolution 320x240 > chapters/results/bench-original.txt
  cat chapters/results/bench-original.txt
fi
tools/excerpts sync >/dev/null  # the speed tables of chapters 10 and 11 are made from these files
[ -n "$SPEED_ONLY" ] || du -ch chapters/images/results-* | tail -1
echo "tools/make-results.sh: reports in out/results/*/report.md, figures in chapters/images/results-*, numbers in chapters/results/"
