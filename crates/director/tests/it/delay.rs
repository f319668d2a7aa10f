//! The delay line against a shifted signal.

use director::DelayLine;
use proptest::prelude::*;

#[test]
fn delay_line_shifts_a_signal() {
    let input: Vec<f64> = (0..200).map(|k| (0.1 * k as f64).sin()).collect();
    let mut line = DelayLine::new(17, -5.0);
    let out: Vec<f64> = input.iter().map(|&v| line.push(v)).collect();
    for k in 0..200 {
        let expected = if k < 17 { -5.0 } else { input[k - 17] };
        assert_eq!(out[k], expected);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn delay_line_is_an_exact_shift(steps in 0usize..50, signal in prop::collection::vec(-1e3f64..1e3, 0..120)) {
        let mut line = DelayLine::new(steps, 0.0);
        for (k, &v) in signal.iter().enumerate() {
            let out = line.push(v);
            let expected = if k < steps { 0.0 } else { signal[k - steps] };
            prop_assert_eq!(out.to_bits(), expected.to_bits());
        }
    }
}
