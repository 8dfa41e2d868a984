//! What the property-test files share: the deterministic proptest configuration.

use proptest::test_runner::{Config as ProptestConfig, RngAlgorithm, RngSeed};

/// `cases` cases from the fixed seed `seed` (ChaCha), no failure persistence: the same cases on
/// every machine, and no regression file written into the repository.
pub fn seeded(cases: u32, seed: u64) -> ProptestConfig {
    ProptestConfig {
        cases,
        rng_algorithm: RngAlgorithm::ChaCha,
        rng_seed: RngSeed::Fixed(seed),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}
