//! A pure time delay of a whole number of simulation steps.

use std::collections::VecDeque;

/// A first-in first-out delay of `steps` samples: what goes in at step k comes
/// out at step k + steps. Before the line has filled, it outputs the
/// `initial` value (the pilot has not yet reacted).
#[derive(Debug, Clone, PartialEq)]
pub struct DelayLine<T: Clone> {
    buffer: VecDeque<T>,
    steps: usize,
}

impl<T: Clone> DelayLine<T> {
    /// A delay of `steps` samples, initially full of `initial`.
    pub fn new(steps: usize, initial: T) -> Self {
        Self { buffer: std::iter::repeat_n(initial, steps).collect(), steps }
    }

    /// The delay in samples.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// Pushes `value` in and returns the value that entered `steps` samples ago
    /// (with zero steps, `value` itself).
    pub fn push(&mut self, value: T) -> T {
        // The line always holds `steps` values; with zero steps it is empty and
        // `value` passes straight through.
        match self.buffer.pop_front() {
            Some(oldest) => {
                self.buffer.push_back(value);
                oldest
            }
            None => value,
        }
    }

    /// The values in the line, oldest (next out) first.
    pub fn pending(&self) -> impl Iterator<Item = &T> {
        self.buffer.iter()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_delay_is_identity() {
        let mut d = DelayLine::new(0, 0.0);
        assert_eq!(d.push(3.0), 3.0);
        assert_eq!(d.pending().count(), 0);
    }

    #[test]
    fn values_come_out_steps_later() {
        let mut d = DelayLine::new(2, 0);
        let out: Vec<i32> = (1..=5).map(|v| d.push(v)).collect();
        assert_eq!(out, vec![0, 0, 1, 2, 3]);
        assert_eq!(d.pending().count(), 2);
    }

    #[test]
    fn pending_is_oldest_first() {
        let mut d = DelayLine::new(2, 0);
        d.push(1);
        assert_eq!(d.pending().copied().collect::<Vec<_>>(), vec![0, 1]);
    }
}
