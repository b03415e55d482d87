# Shared set-up of the figure scripts: build once, run sweeps into results/ (git-ignored).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
scripts/setup.sh >/dev/null
if ! command -v cargo >/dev/null 2>&1; then
    export PATH="${HOME:-/root}/.cargo/bin:${PATH}"
fi
cargo build --release -q -p gaitopt-cli
gaitopt=${CARGO_TARGET_DIR:-target}/release/gaitopt
jobs=${JOBS:-$(nproc)}
mkdir -p results/figures
# runs (or resumes) one sweep, copying the jobs it shares with sweeps already in results/
# (Fig. 4A's mass-1.0, Fig. 4B's 1.3 m/s and Fig. S3's Alexander-Minetti chains are
# Fig. 3A's asymmetric chain); a sweep with non-converged jobs still lets the figure draw
sweep() {
    local reuse=() d
    for d in results/*/; do
        d=${d%/}
        if [ "$d" != "results/$1" ] && [ -f "$d/summary.json" ]; then reuse+=(--reuse "$d"); fi
    done
    "$gaitopt" sweep "configs/sweeps/$1.toml" --out "results/$1" --jobs "$jobs" --resume \
        "${reuse[@]}" || true
}
