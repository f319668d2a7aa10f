//! The adversarial `f64` values every suite draws from, and their "mostly
//! ordinary" mixtures that let most cases reach the solvers.

use proptest::prelude::*;

/// A subnormal value: `f64::MIN_POSITIVE / 4`.
pub const SUBNORMAL: f64 = f64::MIN_POSITIVE / 4.0;

/// Values that break naive numerics, and ordinary ones, with equal weight:
/// NaN, +inf, -inf, 0, -0, [`SUBNORMAL`], 1e300, -1e300, -1, and uniform
/// values in [-10, 10).
pub fn nasty() -> impl Strategy<Value = f64> + Clone {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(-0.0),
        Just(SUBNORMAL),
        Just(1e300),
        Just(-1e300),
        Just(-1.0),
        -10.0f64..10.0,
    ]
}

/// [`nasty`] and `f64::MAX`, with equal weight (eleven classes).
pub fn nasty_with_max() -> impl Strategy<Value = f64> + Clone {
    prop_oneof![10 => nasty(), 1 => Just(f64::MAX)]
}

/// Mostly ordinary, sometimes adversarial: uniform in [`lo`, `hi`) three times
/// in four, else [`nasty`].
pub fn mostly(lo: f64, hi: f64) -> impl Strategy<Value = f64> + Clone {
    ordinary_or_nasty(lo, hi, 3)
}

/// Uniform in [`lo`, `hi`) `weight` times in `weight + 1`, else [`nasty`]: for
/// inputs with many fields, where [`mostly`] would let few cases pass every
/// constructor (15 fields at 3 in 4 are all ordinary in 1.3% of cases; at 15
/// in 16, in 38%).
pub fn ordinary_or_nasty(lo: f64, hi: f64, weight: u32) -> impl Strategy<Value = f64> + Clone {
    prop_oneof![weight => lo..hi, 1 => nasty()]
}

/// "Usually ordinary": [`ordinary_or_nasty`] 7 times in 8, for constructors of about ten fields.
pub fn usually(lo: f64, hi: f64) -> impl Strategy<Value = f64> + Clone {
    ordinary_or_nasty(lo, hi, 7)
}

/// "Ordinary 15 in 16": [`ordinary_or_nasty`] for the inputs a user passes to a solver of about twenty
/// fields, so that most cases reach it.
pub fn often(lo: f64, hi: f64) -> impl Strategy<Value = f64> + Clone {
    ordinary_or_nasty(lo, hi, 15)
}

/// `None` (keep the good value) `keep` times in `keep + 1`, else
/// `Some` of [`nasty`]: for replacing fields of a valid input one at a time.
pub fn sometimes_nasty(keep: u32) -> impl Strategy<Value = Option<f64>> + Clone {
    prop_oneof![keep => Just(None), 1 => nasty().prop_map(Some)]
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;

    fn draws(strategy: impl Strategy<Value = f64>, n: usize) -> Vec<f64> {
        let mut runner = TestRunner::deterministic();
        (0..n).map(|_| strategy.new_tree(&mut runner).map(|t| t.current()).unwrap_or(0.0)).collect()
    }

    #[test]
    fn every_class_is_drawn() {
        let v = draws(nasty_with_max(), 2000);
        assert!(v.iter().any(|x| x.is_nan()));
        for special in [f64::INFINITY, f64::NEG_INFINITY, SUBNORMAL, 1e300, -1e300, -1.0, f64::MAX] {
            assert!(v.contains(&special), "{special} never drawn");
        }
        assert!(v.iter().any(|x| *x == 0.0 && x.is_sign_negative()));
        assert!(v.iter().any(|x| *x == 0.0 && x.is_sign_positive()));
        assert!(v.iter().any(|x| x.abs() < 10.0 && x.fract() != 0.0));
    }

    #[test]
    fn mostly_is_mostly_in_range() {
        let v = draws(mostly(2.0, 3.0), 4000);
        let inside = v.iter().filter(|x| (2.0..3.0).contains(*x)).count();
        // 3 in 4 from the range, plus the rare nasty value that lands in it.
        assert!((2800..3300).contains(&inside), "{inside} of 4000");
    }
}
