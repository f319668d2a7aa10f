//! The validated continuous state-space model x' = A x + B u + C w (Eq. 2.2, Eq. 3.1).

use nalgebra::{SMatrix, SVector};

use crate::Result;
use crate::check::{finite_matrix, symmetric_psd};

/// A continuous linear time-invariant plant with `N` states and `M` inputs,
///
/// x'(t) = A x(t) + B u(t) + C w(t),
///
/// where the optional noise term is stored as its diffusion matrix
/// Q = C W C^T (the left side of Eq. 3.3), W being the intensity of the
/// white noise w: E{w(t1) w(t2)^T} = W delta(t2 - t1).
///
/// Fields are private: a value of this type always has finite entries and,
/// where present, a symmetric positive semi-definite diffusion.
///
/// # Example
/// ```
/// use nalgebra::{Matrix2, Vector2};
/// use lti::StateSpace;
/// // The Chapter III example: x1' = x2 + w1, x2' = -2 x1 - 3 x2 + u + w2.
/// let plant = StateSpace::new(Matrix2::new(0.0, 1.0, -2.0, -3.0), Vector2::new(0.0, 1.0))?
///     .with_noise(Matrix2::identity(), Matrix2::identity())?;
/// assert_eq!(plant.diffusion(), Some(&Matrix2::identity()));
/// # Ok::<(), lti::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateSpace<const N: usize, const M: usize> {
    a: SMatrix<f64, N, N>,
    b: SMatrix<f64, N, M>,
    diffusion: Option<SMatrix<f64, N, N>>,
}

impl<const N: usize, const M: usize> StateSpace<N, M> {
    /// A noise-free plant x' = A x + B u.
    ///
    /// # Errors
    /// [`crate::Error::NonFiniteEntry`] naming the first NaN or infinite entry of A or B.
    pub fn new(a: SMatrix<f64, N, N>, b: SMatrix<f64, N, M>) -> Result<Self> {
        finite_matrix("A", &a)?;
        finite_matrix("B", &b)?;
        Ok(Self { a, b, diffusion: None })
    }

    /// A noise-free plant from matrices the caller has already proven finite
    /// (debug builds still check).
    pub(crate) fn from_finite(a: SMatrix<f64, N, N>, b: SMatrix<f64, N, M>) -> Self {
        debug_assert!(a.iter().chain(b.iter()).all(|v| v.is_finite()), "non-finite state-space matrices");
        Self { a, b, diffusion: None }
    }

    /// Adds white noise C w of intensity W (Eq. 3.1); stores Q = C W C^T.
    ///
    /// # Errors
    /// [`crate::Error::NonFiniteEntry`] for a non-finite entry of C or W, and
    /// [`crate::Error::NotSymmetric`] or [`crate::Error::NotPositiveSemidefinite`]
    /// when W is not a valid intensity.
    pub fn with_noise<const P: usize>(self, c: SMatrix<f64, N, P>, w: SMatrix<f64, P, P>) -> Result<Self> {
        finite_matrix("C", &c)?;
        symmetric_psd("noise intensity W", &w)?;
        let q = c * w * c.transpose();
        // Symmetrize: the product is symmetric in exact arithmetic only.
        let q = (q + q.transpose()) * 0.5;
        Ok(Self { diffusion: Some(q), ..self })
    }

    /// Adds white noise given directly by its diffusion Q = C W C^T.
    ///
    /// # Errors
    /// As [`StateSpace::with_noise`], for Q.
    pub fn with_diffusion(self, q: SMatrix<f64, N, N>) -> Result<Self> {
        symmetric_psd("diffusion Q", &q)?;
        Ok(Self { diffusion: Some(q), ..self })
    }

    /// The state matrix A.
    pub fn a(&self) -> &SMatrix<f64, N, N> {
        &self.a
    }

    /// The input matrix B.
    pub fn b(&self) -> &SMatrix<f64, N, M> {
        &self.b
    }

    /// The noise diffusion Q = C W C^T, if the plant has noise.
    pub fn diffusion(&self) -> Option<&SMatrix<f64, N, N>> {
        self.diffusion.as_ref()
    }

    /// The right-hand side A x + B u of the noise-free dynamics.
    pub fn derivative(&self, x: &SVector<f64, N>, u: &SVector<f64, M>) -> SVector<f64, N> {
        self.a * x + self.b * u
    }
}
