#!/usr/bin/env bash
# Peak memory (maximum resident set size) of one solve process: the default case, one seed,
# cold, from the built-in guess, RUNS times, with the median. Extra arguments are passed to
# `gaitopt solve` (e.g. `--set substeps=8`).
#
#   scripts/bench-memory.sh [RUNS] [gaitopt solve options...]
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-3}
shift || true
source scripts/_gaitopt.sh
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "peak RSS of one solve process, default case, 1 seed, $runs runs, $(nproc) cores, commit $(git rev-parse --short HEAD 2>/dev/null || echo '?')"
python3 - "$gaitopt" "$work" "$runs" "$@" <<'PY'
import os, statistics, subprocess, sys, time
gaitopt, work, runs, extra = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4:]
peaks = []
for k in range(runs):
    t = time.time()
    child = subprocess.Popen([gaitopt, "solve", "configs/paper/amputee.toml", "--set", "seeds=1",
                              "--set", "strategy.starts=1", "--out", f"{work}/run-{k}", "-q", *extra],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(child.pid, 0)  # this child's own resource usage
    peak = usage.ru_maxrss / 1024
    peaks.append(peak)
    print(f"run {k + 1}: exit {os.waitstatus_to_exitcode(status)}, wall {time.time() - t:.1f} s, "
          f"peak RSS {peak:.0f} MB")
print(f"median peak RSS {statistics.median(peaks):.0f} MB over {runs} runs")
PY
