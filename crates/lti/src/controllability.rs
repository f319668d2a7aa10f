//! The controllability matrix [B, AB, ..., A^{N-1} B] and its rank test.

use nalgebra::DMatrix;

use crate::StateSpace;

impl<const N: usize, const M: usize> StateSpace<N, M> {
    /// The controllability matrix [B, AB, A^2 B, ..., A^{N-1} B], N x (N M).
    pub fn controllability_matrix(&self) -> DMatrix<f64> {
        let mut out = DMatrix::<f64>::zeros(N, N * M);
        let mut block = *self.b();
        for k in 0..N {
            out.view_mut((0, k * M), (N, M)).copy_from(&block);
            block = self.a() * block;
        }
        out
    }

    /// The numerical rank of the controllability matrix: the number of
    /// singular values above `max(N, N M) * eps * sigma_max` (the rule of
    /// MATLAB's and NumPy's `rank`).
    pub fn controllability_rank(&self) -> usize {
        let c = self.controllability_matrix();
        if N == 0 || M == 0 {
            return 0;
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
