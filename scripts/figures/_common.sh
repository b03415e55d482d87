# Shared set-up of the figure scripts: build once, run sweeps into results/ (git-ignored).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
source scripts/_gaitopt.sh
jobs=${JOBS:-$(nproc)}
mkdir -p results/figures
# runs (or resumes) sweeps from one queue of $jobs worker processes, each into results/<name>
# (gaitopt sweep A.toml B.toml ... --out-root results): a job ready when the one before it
# in its chain has ended, the jobs that a sweep listed earlier solves the same way copied
# as soon as it has (Fig. 4A's mass-1.0, Fig. 4B's 1.3 m/s and Fig. S3's
# Alexander-Minetti chains are Fig. 3A's asymmetric chain), each sweep certified as soon
# as its jobs are done. Other sweep folders already in results/ are passed with --reuse.
# A sweep with non-converged jobs still lets the figures draw.
sweeps() {
    # all.sh has run every sweep in one queue, certification included: a figure script
    # run after it only draws (a sweep run again alone would certify its resumed jobs anew)
    if [ -n "${GAITOPT_SWEPT:-}" ]; then return 0; fi
    local reuse=() files=() d s listed
    for s in "$@"; do files+=("configs/sweeps/$s.toml"); done
    for d in results/*/; do
        d=${d%/}
        listed=0
        for s in "$@"; do [ "$d" = "results/$s" ] && listed=1; done
        if [ "$listed" = 0 ] && [ -f "$d/summary.json" ]; then reuse+=(--reuse "$d"); fi
    done
    "$gaitopt" sweep "${files[@]}" --out-root results --jobs "$jobs" --resume \
        "${reuse[@]}" || true
}
# one sweep: the queue of one
sweep() {
    sweeps "$1"
}
