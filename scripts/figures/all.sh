#!/usr/bin/env bash
# Every figure and table of the paper from scratch (sweeps resume where they stopped).
#
# Every sweep runs from one queue of $JOBS (default: every core) worker processes
# (`gaitopt sweep A.toml B.toml ... --out-root results`, docs/sweeps.md): a job starts when
# the job before it in its chain has ended and a slot is free, long chains and cold jobs
# first; the jobs other sweeps share with Fig. 3A's are copied as soon as Fig. 3A has
# solved them; each sweep is certified as soon as its own jobs are done, its re-solves in
# the same queue. A slot is idle only when no job is ready. Each figure script then finds its
# sweeps finished and only draws. Table S5's amputee column comes from Fig. S3's chains at
# lambda = 0.95 (its cold solves, configs/sweeps/tableS5-amputee.toml, are one command
# more, not part of this run: three more cold searches). Last, docs/results.md is written
# from the run (scripts/results-doc.py).
source "$(dirname "$0")/_common.sh"
here=scripts/figures
t0=$(date +%s)
sweeps fig3a fig3a-passive fig3a-non-amputee figS3-non-amputee fig4a figS3 fig4b
# the figure scripts below find every sweep done and only draw: the queue above has
# certified each sweep against all the others, and a sweep resumed alone would read every
# job back to check it against its own jobs only (before the rounds counted across runs,
# fig4a.sh's sweep, resumed alone in the all.sh run at eeb4348, explored again: 50 re-solves)
export GAITOPT_SWEPT=1
for s in fig3a fig3b fig2 fig4a fig4b figS3 figS5; do
    "$here/$s.sh"
done
wall=$(( $(date +%s) - t0 ))
echo "all figures: results/figures/ ($(( wall / 60 )) min)"
# docs/results.md from this run: every table and finding, each solution verified
# (`gaitopt verify`, results/verify.csv); only the wall time and the commit come from here
scripts/results-doc.py --wall-seconds "$wall" --commit "$(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
