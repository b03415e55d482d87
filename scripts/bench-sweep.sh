#!/usr/bin/env bash
# Benchmark of a whole sweep (default: Fig. 3A with --jobs 2): runs it RUNS times from
# scratch into temporary folders and prints, per run and as the median over the runs, the
# sweep's wall time and the median job time of its cold and its warm-started jobs.
#
#   scripts/bench-sweep.sh [SWEEP.toml] [RUNS] [JOBS]
set -euo pipefail
cd "$(dirname "$0")/.."
sweep=${1:-configs/sweeps/fig3a.toml}
runs=${2:-3}
jobs=${3:-2}
source scripts/_gaitopt.sh
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "$sweep, --jobs $jobs, $runs runs, $(nproc) cores, commit $(git rev-parse --short HEAD 2>/dev/null || echo '?')"
for k in $(seq 1 "$runs"); do
    t0=$(date +%s.%N)
    "$gaitopt" sweep "$sweep" --out "$work/run-$k" --jobs "$jobs" -q >/dev/null || true
    t1=$(date +%s.%N)
    echo "$t0 $t1" >"$work/run-$k/bench-span"
done
python3 - "$work" "$runs" <<'PY'
import csv, statistics, sys
from pathlib import Path
work, runs = Path(sys.argv[1]), int(sys.argv[2])
walls, colds, warms = [], [], []
for k in range(1, runs + 1):
    d = work / f"run-{k}"
    t0, t1 = map(float, (d / "bench-span").read_text().split())
    rows = list(csv.DictReader(open(d / "summary.csv")))
    ok = sum(r["converged"] == "true" for r in rows)
    cold = [float(r["wall_seconds"]) for r in rows if not r["init"]]
    warm = [float(r["wall_seconds"]) for r in rows if r["init"]]
    walls.append(t1 - t0)
    colds.append(statistics.median(cold) if cold else float("nan"))
    warms.append(statistics.median(warm) if warm else float("nan"))
    print(f"run {k}: wall {t1 - t0:.1f} s, {ok}/{len(rows)} converged, "
          f"cold jobs median {colds[-1]:.1f} s ({len(cold)}), "
          f"warm-started median {warms[-1]:.1f} s ({len(warm)}, {min(warm, default=0):.1f}-{max(warm, default=0):.1f})")
print(f"median of {runs}: wall {statistics.median(walls):.1f} s, "
      f"cold job {statistics.median(colds):.1f} s, warm-started job {statistics.median(warms):.1f} s")
PY
