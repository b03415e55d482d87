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
# runs (or resumes) one sweep; a sweep with non-converged jobs still lets the figure draw
sweep() {
    "$gaitopt" sweep "configs/sweeps/$1.toml" --out "results/$1" --jobs "$jobs" --resume || true
}
