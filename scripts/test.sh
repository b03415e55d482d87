#!/usr/bin/env bash
# The whole test suite: setup (Ipopt; OpenSim's Python package and Debian's chromium for
# the export and HTML-report tests, installed when missing), formatting, the size rules of the source tree
# (scripts/code-size.py), every workspace test (release build, shared with scripts/main.sh),
# then clippy with warnings as errors. A missing rustfmt or clippy is an
# error, not a skipped check.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/setup.sh
if ! command -v cargo >/dev/null 2>&1; then
    export PATH="${HOME:-/root}/.cargo/bin:${PATH}"
fi
for tool in fmt clippy; do
    if ! cargo "$tool" --version >/dev/null 2>&1; then
        echo "test: cargo $tool is missing (rustup component add ${tool/fmt/rustfmt})" >&2
        exit 1
    fi
done

# the OpenSim check (crates/cli/tests/opensim_cli.rs) needs OpenSim's Python package
if ! python3 -c 'import opensim' >/dev/null 2>&1; then
    echo "test: installing OpenSim's Python package: python3 -m pip install opensim" >&2
    if ! python3 -m pip --version >/dev/null 2>&1; then
        # Debian's python3 comes without pip
        apt=(apt-get); [[ "$(id -u)" -eq 0 ]] || apt=(sudo apt-get)
        DEBIAN_FRONTEND=noninteractive "${apt[@]}" install -y python3-pip
    fi
    # a Debian-managed python3 refuses plain pip installs (PEP 668): then as its docs allow
    python3 -m pip install opensim || python3 -m pip install --break-system-packages opensim
fi

# the HTML report's browser test (crates/cli/tests/report_html.rs) needs a headless browser
if ! command -v chromium >/dev/null 2>&1; then
    echo "test: installing Debian's chromium for the HTML report's browser test" >&2
    apt=(apt-get); [[ "$(id -u)" -eq 0 ]] || apt=(sudo apt-get)
    DEBIAN_FRONTEND=noninteractive "${apt[@]}" install -y chromium \
        || { "${apt[@]}" update && DEBIAN_FRONTEND=noninteractive "${apt[@]}" install -y chromium; }
fi

cargo fmt --all --check
scripts/code-size.py
cargo test --workspace --release --no-fail-fast
cargo clippy --workspace --all-targets -- -D warnings
