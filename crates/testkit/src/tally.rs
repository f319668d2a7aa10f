//! A recorder of what one property actually ran: how many cases, and what
//! each case's calls returned, written as JSON for `cargo xtask reliability`.
//!
//! Each case reports one [`Outcome`]: `Ok` when every call it made returned
//! `Ok`, else the first error (by variant name, see [`variant_name`]), or a
//! skip with a fixed reason when the case was cut short to keep it cheap.
//! The counters are filled inside the case closure, so they count real
//! executions, not the configured number of cases.

use std::collections::BTreeMap;
use std::fmt::Debug;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use proptest::strategy::Strategy;
use proptest::test_runner::{Config, TestCaseError, TestRunner};
use serde::Serialize;

/// The environment variable naming the directory the tallies are written to.
pub const DIR_VARIABLE: &str = "RELIABILITY_DIR";

/// What one case returned.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Outcome {
    /// Every call of the case returned `Ok` (with finite results, where the
    /// property checks them).
    Ok,
    /// The first call that failed returned this typed error (its variant name).
    Err(String),
    /// The case stopped early on purpose (for example a grid too fine to run
    /// cheaply); the reason is the label counted.
    Skipped(&'static str),
}

impl Outcome {
    /// The outcome of a typed error: its variant name.
    pub fn err<E: Debug>(error: &E) -> Self {
        Outcome::Err(variant_name(&format!("{error:?}")))
    }

    /// `Ok` or the variant name of the error.
    pub fn of<T, E: Debug>(result: &Result<T, E>) -> Self {
        match result {
            Ok(_) => Outcome::Ok,
            Err(e) => Outcome::err(e),
        }
    }

    /// This outcome if it is not `Ok`, else `next`: the first failure of a
    /// sequence of independent calls.
    #[must_use]
    pub fn then(self, next: Outcome) -> Outcome {
        if self == Outcome::Ok { next } else { self }
    }

    /// The label counted in the tally: `Ok`, the variant name, or
    /// `skipped (reason)`.
    pub fn label(&self) -> String {
        match self {
            Outcome::Ok => "Ok".to_string(),
            Outcome::Err(name) => name.clone(),
            Outcome::Skipped(reason) => format!("skipped ({reason})"),
        }
    }
}

/// Unwraps an `Ok` inside a tallied case, or ends the case with the error's
/// [`Outcome`]. The enclosing closure must return
/// `Result<Outcome, TestCaseError>`.
#[macro_export]
macro_rules! try_case {
    ($result:expr) => {
        match $result {
            Ok(value) => value,
            Err(error) => return Ok($crate::Outcome::err(&error)),
        }
    };
}

/// The variant name of an error from its `Debug` text: the leading
/// identifier, plus one nested level for a wrapper, never any numbers or
/// strings. A tuple wrapper `Lti(Diverged { .. })` gives `Lti(Diverged)`; a
/// struct wrapper with a `source` field, `InSection { section: "plant",
/// source: InvalidParameter { .. } }`, gives `InSection(InvalidParameter)`.
pub fn variant_name(debug: &str) -> String {
    let name = leading_identifier(debug);
    if name.is_empty() {
        return "unnamed error".to_string();
    }
    let rest = &debug[name.len()..];
    let inner = if let Some(inside) = rest.strip_prefix('(') {
        leading_identifier(inside)
    } else if rest.trim_start().starts_with('{') {
        rest.find("source: ").map_or("", |at| leading_identifier(&rest[at + "source: ".len()..]))
    } else {
        ""
    };
    // An identifier starts with a letter: numbers and strings are never nested names.
    if inner.starts_with(|c: char| c.is_ascii_alphabetic()) { format!("{name}({inner})") } else { name.to_string() }
}

fn leading_identifier(text: &str) -> &str {
    let end = text.find(|c: char| !(c.is_ascii_alphanumeric() || c == '_')).unwrap_or(text.len());
    let ident = &text[..end];
    if ident.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_') { ident } else { "" }
}

/// The record written for one property (`<crate>.<property>.json`).
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Record {
    /// The crate under test.
    #[serde(rename = "crate")]
    pub crate_name: String,
    /// The property (test function) name.
    pub property: String,
    /// The entry points the property calls (markdown).
    pub entry_points: String,
    /// The input classes it draws (markdown).
    pub input_classes: String,
    /// Cases run.
    pub cases: u64,
    /// Count of each outcome label; the counts sum to `cases`.
    pub returns: BTreeMap<String, u64>,
}

/// The recorder of one property: its description and counters.
///
/// Thread-safe: proptest runs a property's cases on one thread, but the
/// counters sit behind a mutex so a tally may be shared freely.
#[derive(Debug)]
pub struct Tally {
    crate_name: String,
    property: String,
    entry_points: String,
    input_classes: String,
    returns: Mutex<BTreeMap<String, u64>>,
}

impl Tally {
    /// An empty tally for `property` of `crate_name` (pass
    /// `env!("CARGO_PKG_NAME")`).
    pub fn new(crate_name: &str, property: &str) -> Self {
        Self {
            crate_name: crate_name.to_string(),
            property: property.to_string(),
            entry_points: String::new(),
            input_classes: String::new(),
            returns: Mutex::new(BTreeMap::new()),
        }
    }

    /// Sets the entry points the property calls (markdown, one table cell).
    #[must_use]
    pub fn entry_points(mut self, text: &str) -> Self {
        self.entry_points = text.to_string();
        self
    }

    /// Sets the input classes the property draws (markdown, one table cell).
    #[must_use]
    pub fn input_classes(mut self, text: &str) -> Self {
        self.input_classes = text.to_string();
        self
    }

    /// Counts one case with `outcome`.
    pub fn record(&self, outcome: &Outcome) {
        let mut returns = self.returns.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        *returns.entry(outcome.label()).or_insert(0) += 1;
    }

    /// The counters so far, as the record that [`Tally::finish`] writes.
    pub fn record_so_far(&self) -> Record {
        let returns = self.returns.lock().unwrap_or_else(std::sync::PoisonError::into_inner).clone();
        Record {
            crate_name: self.crate_name.clone(),
            property: self.property.clone(),
            entry_points: self.entry_points.clone(),
            input_classes: self.input_classes.clone(),
            cases: returns.values().sum(),
            returns,
        }
    }

    /// Runs the property: `body` once per generated case (counted from inside
    /// the case), then [`Tally::finish`].
    ///
    /// # Panics
    /// When a case fails (a `prop_assert!` or a panic in `body`), with
    /// proptest's minimal failing input; when the tally cannot be written.
    pub fn run<S: Strategy>(
        self,
        config: Config,
        strategy: S,
        body: impl Fn(S::Value) -> Result<Outcome, TestCaseError>,
    ) {
        let mut runner = TestRunner::new(config);
        let result = runner.run(&strategy, |value| {
            let outcome = body(value)?;
            self.record(&outcome);
            Ok(())
        });
        if let Err(failure) = result {
            panic!("{}::{}: {failure}", self.crate_name, self.property);
        }
        self.finish();
    }

    /// Writes `$RELIABILITY_DIR/<crate>.<property>.json` when the variable is
    /// set; does nothing otherwise. Call once, after the runner returns.
    ///
    /// # Panics
    /// When the directory cannot be created or the file cannot be written:
    /// a tally asked for and lost would make the generated tables lie.
    pub fn finish(&self) {
        let Some(dir) = std::env::var_os(DIR_VARIABLE).map(PathBuf::from) else { return };
        if let Err(e) = self.write_to(&dir) {
            panic!("cannot write the tally of {}::{} to {}: {e}", self.crate_name, self.property, dir.display());
        }
    }

    /// Writes `<dir>/<crate>.<property>.json` (creating `dir`) and returns its path.
    ///
    /// # Errors
    /// The I/O error of creating the directory or writing the file.
    pub fn write_to(&self, dir: &Path) -> std::io::Result<PathBuf> {
        let record = self.record_so_far();
        let path = dir.join(format!("{}.{}.json", record.crate_name, record.property));
        let text = serde_json::to_string_pretty(&record).map_err(std::io::Error::other)? + "\n";
        std::fs::create_dir_all(dir)?;
        std::fs::write(&path, text)?;
        Ok(path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug)]
    #[allow(dead_code)]
    enum Inner {
        Diverged { step: usize, value: f64 },
        Plain,
    }

    #[derive(Debug)]
    #[allow(dead_code)]
    enum Outer {
        Lti(Inner),
        Count(u64),
        Named(String),
        InSection { section: &'static str, source: Box<Inner> },
        Flat { what: &'static str, value: f64 },
    }

    #[test]
    fn variant_names_keep_one_nested_level_and_no_numbers() {
        let name = |e: &Outer| variant_name(&format!("{e:?}"));
        assert_eq!(name(&Outer::Lti(Inner::Diverged { step: 3, value: f64::NAN })), "Lti(Diverged)");
        assert_eq!(name(&Outer::Lti(Inner::Plain)), "Lti(Plain)");
        assert_eq!(name(&Outer::Count(17)), "Count");
        assert_eq!(name(&Outer::Named("Diverged".into())), "Named");
        assert_eq!(
            name(&Outer::InSection { section: "plant", source: Box::new(Inner::Diverged { step: 1, value: 2.0 }) }),
            "InSection(Diverged)"
        );
        assert_eq!(name(&Outer::Flat { what: "x", value: -1.0 }), "Flat");
        assert_eq!(variant_name("12 apples"), "unnamed error");
        assert_eq!(variant_name("\"text\""), "unnamed error");
    }

    #[test]
    fn outcomes_compose_to_the_first_failure() {
        let bad: Result<(), Outer> = Err(Outer::Count(1));
        assert_eq!(Outcome::Ok.then(Outcome::of(&bad)), Outcome::Err("Count".into()));
        assert_eq!(Outcome::of(&bad).then(Outcome::Ok), Outcome::Err("Count".into()));
        assert_eq!(Outcome::Ok.then(Outcome::Ok).label(), "Ok");
        assert_eq!(Outcome::Skipped("long grid").label(), "skipped (long grid)");
    }

    #[test]
    fn counts_are_real_executions() {
        let tally = Tally::new("testkit", "counting").entry_points("`f`").input_classes("integers");
        let mut runner = TestRunner::new(crate::config(37));
        let result = runner.run(&(0u32..10), |n| {
            tally.record(&if n < 5 { Outcome::Ok } else { Outcome::Err("Big".into()) });
            Ok(())
        });
        assert!(result.is_ok());
        let record = tally.record_so_far();
        assert_eq!(record.cases, 37);
        assert_eq!(record.returns.values().sum::<u64>(), 37);
        assert!(record.returns.keys().all(|k| k == "Ok" || k == "Big"));
        let dir = std::env::temp_dir().join(format!("testkit-tally-{}", std::process::id()));
        let path = tally.write_to(&dir).unwrap();
        assert!(path.ends_with("testkit.counting.json"));
        let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        assert_eq!(json["crate"], "testkit");
        assert_eq!(json["cases"], 37);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
