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
# each refined seed's full-problem stage is capped at 800 iterations (the config's own cap is
# 3000): the refinements that reach the best optimum take 300-730, and the one that took
# 2044 ended at the worst of the four optima and made the job miss its 10 minutes; a seed
# stopped by the cap is reported as not converged. Without the cap: the same command
# without `--set solver.max_iter=800` (docs/solve.md, "Searching")
"$bin" solve configs/paper/amputee.toml --out "$out" --jobs 2 --set solver.max_iter=800 || status=$?
vstatus=0
"$bin" verify "$out/solution.json" || vstatus=$?
[ "$status" -ne 0 ] || status=$vstatus
# the figures and the page of this run replace an earlier run's
"$bin" plot --force "$out/solution.json"
"$bin" plot --force --figure kinetics "$out/solution.json"
"$bin" report --html --force "$out/solution.json"
echo "results: $out/solution.json, figures: $out/gait.svg $out/kinetics.svg, page: $out/report.html"
exit "$status"
