#!/usr/bin/env bash
# The main job: the paper's default case (amputee, robotic prosthesis, lambda 0.95,
# 1.3 m/s) solved end to end, verified, and drawn. Outputs in results/amputee/: the
# solution, the gait and kinetics figures and report.html (one page that opens offline).
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/setup.sh
if ! command -v cargo >/dev/null 2>&1; then
    export PATH="${HOME:-/root}/.cargo/bin:${PATH}"
fi

cargo build --release -p gaitopt-cli
bin=${CARGO_TARGET_DIR:-target}/release/gaitopt
out=results/amputee
status=0
"$bin" solve configs/paper/amputee.toml --out "$out" --jobs 2 || status=$?
vstatus=0
"$bin" verify "$out/solution.json" || vstatus=$?
[ "$status" -ne 0 ] || status=$vstatus
# the figures and the page of this run replace an earlier run's
"$bin" plot --force "$out/solution.json"
"$bin" plot --force --figure kinetics "$out/solution.json"
"$bin" report --html --force "$out/solution.json"
echo "results: $out/solution.json, figures: $out/gait.svg $out/kinetics.svg, page: $out/report.html"
exit "$status"
