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
//! A property is written as a closure over one generated case that returns
//! the case's [`Outcome`]; [`Tally::run`] runs it from the fixed seed and then
//! writes the tally (only when `RELIABILITY_DIR` is set, to an absolute path:
//! cargo runs each test binary in its package's directory):
//!
//! ```no_run
//! use proptest::prelude::*;
//! use testkit::{Outcome, Tally, strategies::nasty, try_case};
//!
//! fn checked_sqrt(x: f64) -> Result<f64, String> {
//!     if x >= 0.0 { Ok(x.sqrt()) } else { Err(format!("{x} is negative or NaN")) }
//! }
//!
//! Tally::new(env!("CARGO_PKG_NAME"), "sqrt")
//!     .entry_points("`checked_sqrt`")
//!     .input_classes("all nasty values")
//!     .run(testkit::config(100), nasty(), |x| {
//!         let root = try_case!(checked_sqrt(x));
//!         prop_assert!(!root.is_nan());
//!         Ok(Outcome::Ok)
//!     });
//! ```
//!
//! The counters can also be read directly, without writing anything:
//!
//! ```
//! use testkit::{Outcome, Tally};
//!
//! let tally = Tally::new("doc", "example");
//! tally.record(&Outcome::Ok);
//! tally.record(&Outcome::of(&Err::<(), _>(std::fmt::Error)));
//! let record = tally.record_so_far();
//! assert_eq!(record.cases, 2);
//! assert_eq!(record.returns["Error"], 1);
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
