//! Test support shared by the adversarial suites of the workspace's crates (issue 8).
//!
//! Two parts, used only as a dev-dependency:
//!
//! - [`strategies`]: the "nasty" `f64` values (NaN, +-inf, 0, -0, a subnormal,
//!   +-1e300, -1, optionally `f64::MAX`, and ordinary values) every suite feeds
//!   its entry points, and the fixed-seed proptest [`config`];
//! - [`tally`]: a [`Tally`] per property that counts the cases actually run and
//!   what each returned, and writes them as JSON when `RELIABILITY_DIR` is set,
//!   so that `cargo xtask reliability` renders `docs/reliability.md` from what
//!   the suite ran.
//!
//! ```
//! use proptest::prelude::*;
//! use testkit::{Outcome, Tally, strategies::nasty, try_case};
//!
//! fn checked_sqrt(x: f64) -> Result<f64, String> {
//!     if x >= 0.0 { Ok(x.sqrt()) } else { Err(format!("{x} is negative or NaN")) }
//! }
//!
//! Tally::new("doc", "sqrt")
//!     .entry_points("`checked_sqrt`")
//!     .input_classes("all nasty values")
//!     .run(testkit::config(100), nasty(), |x| {
//!         let root = try_case!(checked_sqrt(x));
//!         prop_assert!(!root.is_nan());
//!         Ok(Outcome::Ok)
//!     });
//! ```

#![deny(missing_docs)]

pub mod strategies;
pub mod tally;

pub use tally::{Outcome, Tally, variant_name};

use proptest::test_runner::{Config, RngSeed};

/// The seed of every adversarial suite: each run generates the same cases.
pub const SEED: u64 = 2026;

/// A proptest configuration running `cases` cases from the fixed seed
/// [`SEED`], with no failure persistence (so no earlier failure file changes
/// which cases run).
pub fn config(cases: u32) -> Config {
    Config { cases, rng_seed: RngSeed::Fixed(SEED), failure_persistence: None, ..Config::default() }
}
