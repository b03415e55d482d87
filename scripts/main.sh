#!/usr/bin/env bash
# Builds gaitopt and runs it: for now the solver check on a built-in problem.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/setup.sh
if ! command -v cargo >/dev/null 2>&1; then
    export PATH="${HOME:-/root}/.cargo/bin:${PATH}"
fi

cargo run --release -p gaitopt-cli -- solver-check
