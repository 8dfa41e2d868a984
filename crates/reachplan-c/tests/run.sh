#!/usr/bin/env bash
# The C library's test suite: builds libreachplan (cargo), runs the crate's cargo tests (the
# header check, status mapping), installs the library with CMake into a temporary prefix, and
# builds and runs the C tests and the C / C++ examples from a consumer project that finds it with
# find_package(reachplan). Writes only under cargo's target directory. Exits non-zero on failure.
set -euo pipefail

crate="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
root="$(cd "$crate/../.." && pwd)"
target="${CARGO_TARGET_DIR:-$root/target}"
work="$target/reachplan-c-tests"
rm -rf "$work"
mkdir -p "$work"

cd "$root"
cargo build --release --package reachplan-c
cargo test --release --package reachplan-c

cmake -S "$crate" -B "$work/library" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_INSTALL_PREFIX="$work/prefix" -DREACHPLAN_CARGO_TARGET_DIR="$target"
cmake --build "$work/library"
cmake --install "$work/library"

cmake -S "$crate/tests" -B "$work/consumer" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$work/prefix"
cmake --build "$work/consumer"
ctest --test-dir "$work/consumer" --output-on-failure

# The pkg-config file of the same installation (where pkg-config is installed).
if command -v pkg-config > /dev/null; then
    flags="$(PKG_CONFIG_PATH="$work/prefix/lib/pkgconfig" pkg-config --cflags --libs reachplan)"
    # shellcheck disable=SC2086
    cc -std=c11 "$crate/examples/plan.c" $flags -Wl,-rpath,"$work/prefix/lib" -o "$work/plan_pkg_config"
    "$work/plan_pkg_config" > /dev/null
    echo "pkg-config: the C example builds and runs"
else
    echo "pkg-config not installed: its check is skipped"
fi
