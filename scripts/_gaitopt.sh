# Sourced by the scripts that run the release binary, from the repository root: installs
# what the system lacks (scripts/setup.sh), builds the CLI and sets `gaitopt` to its path.
scripts/setup.sh >/dev/null
if ! command -v cargo >/dev/null 2>&1; then
    export PATH="${HOME:-/root}/.cargo/bin:${PATH}"
fi
cargo build --release -q -p gaitopt-cli
gaitopt=${CARGO_TARGET_DIR:-target}/release/gaitopt
