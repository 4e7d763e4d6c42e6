//! Integration tests of proppack-core, one binary (as parry and jiff do).
//! Every test that builds a packing calls `proppack_core::check` on it.

mod analysis;
#[cfg(feature = "nalgebra")]
mod convert;
mod errors;
mod geometry;
mod hard_cases;
mod io;
mod io_hostile;
mod io_liggghts;
mod lattice;
mod layering;
mod loading;
mod measures;
mod packing;
mod periodic;
mod picture;
mod sizes;

use proptest::test_runner::{Config as ProptestConfig, RngSeed};

/// The seed of every property test when the `CI` environment variable is
/// set (as CI services and `.ci/run` do).
const CI_SEED: u64 = 0x7072_6f70_7061_636b;

/// The configuration of every property test in this suite: the failures
/// recorded in `tests/proptest-regressions/` first, then `cases` random cases.
///
/// Locally each run draws a fresh seed, so runs keep exploring; with `CI`
/// set the seed is [`CI_SEED`], so that CI passes or fails the same way on
/// every run. `PROPTEST_RNG_SEED=<n>` always wins. A CI failure is
/// reproduced locally by `CI=1 cargo test -p proppack-core --test suite NAME`;
/// proptest adds the failing case's seed to the regressions file, which is
/// committed with the fix.
fn proptest_config(cases: u32) -> ProptestConfig {
    let mut config = ProptestConfig::with_cases(cases);
    if std::env::var_os("CI").is_some() && std::env::var_os("PROPTEST_RNG_SEED").is_none() {
        config.rng_seed = RngSeed::Fixed(CI_SEED);
    }
    config
}
