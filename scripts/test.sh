#!/usr/bin/env bash
# The project's whole test suite: Rust, Python, the C library, the JavaScript package and the
# explorer page in Chromium. The README's test command and .ci/run run exactly this.
#
# It installs what the tests need and is missing: the Python package with its test extra, the
# wasm32 target of the Rust toolchain, wasm-bindgen's command line (js/scripts/build.mjs), npm
# packages from the committed lock files, and Debian's chromium (as root, or through sudo).
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n== %s\n' "$*"; }

step "Python package and its test dependencies"
pip install ".[test]"

step "Rust core: unit, property and documentation tests; rustdoc without warnings"
cargo test --release -p reachplan-core
RUSTDOCFLAGS="-D warnings" cargo doc --release -p reachplan-core --no-deps --quiet

step "Python tests"
python -m pytest -q

step "C library: build, CMake install, C and C++ tests"
bash crates/reachplan-c/tests/run.sh

step "WebAssembly package: build and Node tests"
rustup target add wasm32-unknown-unknown
(cd js && npm ci --no-audit --no-fund && npm test)

step "Explorer page: build and browser tests in Chromium"
if ! command -v chromium >/dev/null 2>&1; then
    as_root=""
    [ "$(id -u)" -eq 0 ] || as_root="sudo"
    $as_root apt-get install -y --no-install-recommends chromium \
        || { $as_root apt-get update && $as_root apt-get install -y --no-install-recommends chromium; }
fi
(cd web && npm ci --no-audit --no-fund && npm test)

step "all tests passed"
