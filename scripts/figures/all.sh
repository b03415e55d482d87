#!/usr/bin/env bash
# Every figure and table of the paper from scratch (sweeps resume where they stopped).
#
# Fig. 3A's sweep runs first, on every core: the other sweeps copy the jobs they share
# with it (--reuse). The rest run as two streams of one worker process each, so that a
# sweep of one chain (or one job) does not leave a core idle; each figure script then
# finds its sweeps finished and only draws.
source "$(dirname "$0")/_common.sh"
here=scripts/figures
t0=$(date +%s)
sweep fig3a
# runs in the background (a subshell): one worker process at a time
stream() {
    local log=$1 s
    shift
    jobs=1
    for s in "$@"; do
        sweep "$s"
    done >"$log" 2>&1
}
stream results/stream-a.log fig3a-passive fig3a-non-amputee figS3-non-amputee fig4a &
a=$!
stream results/stream-b.log figS3 fig4b &
b=$!
echo "two streams of sweeps running; progress: results/stream-a.log, results/stream-b.log"
wait "$a" || true
wait "$b" || true
for s in fig3a fig3b fig2 fig4a fig4b figS3 figS5; do
    "$here/$s.sh"
done
echo "all figures: results/figures/ ($(( ($(date +%s) - t0) / 60 )) min)"
