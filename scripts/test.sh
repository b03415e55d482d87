#!/usr/bin/env bash
# The whole test suite: setup, every workspace test (release build, shared with
# scripts/main.sh), then clippy with warnings as errors when clippy is installed.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/setup.sh
if ! command -v cargo >/dev/null 2>&1; then
    export PATH="${HOME:-/root}/.cargo/bin:${PATH}"
fi

cargo test --workspace --release --no-fail-fast
if cargo clippy --version >/dev/null 2>&1; then
    cargo clippy --workspace --all-targets -- -D warnings
else
    echo "test: cargo clippy is not installed; skipping lints"
fi
