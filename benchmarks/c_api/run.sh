#!/usr/bin/env bash
# A planning call plus one sample through the C API (linked shared and static) against the same
# through the core's Rust API, same loop and clock, run back to back in rounds; prints the best
# time of each (ns per plan + sample) and the ratios C / Rust. Builds into cargo's target dir.
#   bash benchmarks/c_api/run.sh            (ROUNDS=8 by default)
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
target="${CARGO_TARGET_DIR:-$root/target}"
out="$target/c_api_benchmark"
mkdir -p "$out"

cd "$root"
cargo build --release --package reachplan-c --lib --example c_api_rust_baseline
lib="$target/release"
cc -std=c11 -O2 -I"$root/crates/reachplan-c/include" "$here/plan_and_sample.c" -L"$lib" -lreachplan \
    -Wl,-rpath,"$lib" -o "$out/c_shared"
cc -std=c11 -O2 -I"$root/crates/reachplan-c/include" "$here/plan_and_sample.c" "$lib/libreachplan.a" \
    -lpthread -ldl -lm -o "$out/c_static"

# Rounds of short runs, the three programs alternating case by case, so that a change of load
# hits all three alike; each run is itself the best of its repeats.
rounds="${ROUNDS:-8}"
iterations=100000
: > "$out/times.txt"
for round in $(seq "$rounds"); do
    for case in minimum_jerk_1d minimum_jerk_3d minimum_time_order_3_1d; do
        "$target/release/examples/c_api_rust_baseline" "$case" "$iterations" | sed 's/^/rust /' >> "$out/times.txt"
        "$out/c_shared" "$case" "$iterations" | sed 's/^/c_shared /' >> "$out/times.txt"
        "$out/c_static" "$case" "$iterations" | sed 's/^/c_static /' >> "$out/times.txt"
    done
done

printf "%-26s %10s %10s %10s %12s %12s %14s %14s\n" "case (ns per plan + sample)" "Rust API" "C shared," "C static," "C shared," "C static," "shared / Rust" "static / Rust"
printf "%-26s %10s %10s %10s %12s %12s %14s %14s\n" "" "" "new handle" "new handle" "into handle" "into handle" "new | into" "new | into"
# Best of the rounds per (program, case, way), then the ratios: C with a new handle per call,
# and C re-planning into one handle (the `_into` calls), each against the Rust API.
awk '
    { key = $1 " " $2 " " ($4 == "into" ? "into" : "new"); if (!(key in best) || $3 < best[key]) best[key] = $3; cases[$2] = 1 }
    END {
        for (c in cases) {
            r = best["rust " c " new"]; s = best["c_shared " c " new"]; t = best["c_static " c " new"]
            si = best["c_shared " c " into"]; ti = best["c_static " c " into"]
            printf "%-26s %10.1f %10.1f %10.1f %12.1f %12.1f %7.2f |%5.2f %7.2f |%5.2f\n", c, r, s, t, si, ti, s / r, si / r, t / r, ti / r
        }
    }' "$out/times.txt" | sort
