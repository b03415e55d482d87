#!/usr/bin/env bash
# Every figure and table of the paper from scratch (sweeps resume where they stopped).
set -euo pipefail
here="$(dirname "$0")"
for s in fig3a fig3b fig2 fig4a fig4b figS3 figS5; do
    "$here/$s.sh"
done
echo "all figures: results/figures/"
