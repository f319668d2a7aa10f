//! The controllability matrix [B, AB, ..., A^{N-1} B] and its rank test.

use nalgebra::DMatrix;

use crate::StateSpace;

impl<const N: usize, const M: usize> StateSpace<N, M> {
    /// The controllability matrix [B, AB, A^2 B, ..., A^{N-1} B], N x (N M).
    /// For a large A the higher powers may overflow to infinite (or NaN)
    /// entries; [`StateSpace::controllability_rank`] does not use them then.
    pub fn controllability_matrix(&self) -> DMatrix<f64> {
        let mut out = DMatrix::<f64>::zeros(N, N * M);
        let mut block = *self.b();
        for k in 0..N {
            out.view_mut((0, k * M), (N, M)).copy_from(&block);
            block = self.a() * block;
        }
        out
    }

    /// The controllability matrix of (A / max|A_ij|, B / max|B_ij|) with each
    /// block A^k B divided by its largest entry: the same column space as
    /// [`StateSpace::controllability_matrix`] (every column is only scaled by a
    /// positive number), with entries at most N in magnitude, so it never overflows.
    fn scaled_controllability_matrix(&self) -> DMatrix<f64> {
        let unit = |m: f64| if m > 0.0 { 1.0 / m } else { 1.0 };
        let a = self.a() * unit(self.a().amax());
        let mut out = DMatrix::<f64>::zeros(N, N * M);
        let mut block = self.b() * unit(self.b().amax());
        for k in 0..N {
            out.view_mut((0, k * M), (N, M)).copy_from(&block);
            block = a * block;
            block *= unit(block.amax());
        }
        out
    }

    /// The numerical rank of the controllability matrix: the number of
    /// singular values above `max(N, N M) * eps * sigma_max` (the rule of
    /// MATLAB's and NumPy's `rank`). When the powers of A overflow, the rule is
    /// applied to the rescaled matrix of the same column space instead.
    pub fn controllability_rank(&self) -> usize {
        if N == 0 || M == 0 {
            return 0;
        }
        let mut c = self.controllability_matrix();
        if c.iter().any(|v| !v.is_finite()) {
            // An SVD of a matrix with infinite entries has NaN singular values.
            c = self.scaled_controllability_matrix();
        }
        let sv = c.singular_values();
        let largest = sv.max();
        if largest == 0.0 {
            return 0;
        }
        let tol = (N.max(N * M) as f64) * f64::EPSILON * largest;
        sv.iter().filter(|&&s| s > tol).count()
    }

    /// Whether the pair (A, B) is completely controllable (rank N).
    ///
    /// # Example
    /// ```
    /// use nalgebra::{Matrix2, Vector2};
    /// let pitch = lti::StateSpace::new(Matrix2::new(0.0, 1.0, 0.0, -1.0), Vector2::new(0.0, 1.0))?;
    /// assert!(pitch.is_controllable());
    /// let split = lti::StateSpace::new(Matrix2::new(-1.0, 0.0, 0.0, -2.0), Vector2::new(1.0, 0.0))?;
    /// assert!(!split.is_controllable());
    /// # Ok::<(), lti::Error>(())
    /// ```
    pub fn is_controllable(&self) -> bool {
        self.controllability_rank() == N
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{Matrix3, Vector3};

    use crate::StateSpace;

    #[test]
    fn rank_survives_powers_of_a_that_overflow() {
        // A chain x1' = s x2, x2' = s x3 driven at x3, with s = 1e200: A^2 B = s^3 e1 overflows,
        // which used to give NaN singular values and a panic inside the SVD.
        let s = 1e200;
        let chain =
            StateSpace::new(Matrix3::new(0.0, s, 0.0, 0.0, 0.0, s, 0.0, 0.0, 0.0), Vector3::new(0.0, 0.0, s)).unwrap();
        assert!(chain.controllability_matrix().iter().any(|v| !v.is_finite()));
        assert_eq!(chain.controllability_rank(), 3);
        assert!(chain.is_controllable());
        // Two modes driven, the third untouched: rank 2 whatever the scale.
        let split =
            StateSpace::new(Matrix3::from_diagonal(&Vector3::new(s, 2.0 * s, 3.0 * s)), Vector3::new(s, s, 0.0))
                .unwrap();
        assert!(split.controllability_matrix().iter().any(|v| !v.is_finite()));
        assert_eq!(split.controllability_rank(), 2);
    }
}
