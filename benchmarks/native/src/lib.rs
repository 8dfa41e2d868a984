//! Native benchmarks of reachplan-core: see benches/ and docs/performance.md.
