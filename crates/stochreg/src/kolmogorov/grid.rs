//! The log-polar grid rho = ln |x| in [ln R0, ln R_far], theta periodic.

use nalgebra::Vector2;

use crate::{Error, Result};

/// How fine a grid to build. Validated into a [`PolarGrid`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PolarGridConfig {
    /// Radial cells between the target circle and the circle through the
    /// point of interest (the grid is aligned so that point is a node).
    pub radial_cells_to_point: usize,
    /// Cells around the circle; a multiple of 4 keeps the grid symmetric.
    pub angular_cells: usize,
    /// The far boundary radius, where u = 0 is imposed; it is rounded up to
    /// a whole number of radial cells.
    pub far_radius: f64,
    /// Time steps per interval of constant drift (at least 2).
    pub substeps: usize,
}

impl PolarGridConfig {
    /// A grid whose resolution is `level` times that of the coarsest useful
    /// grid (8 radial cells to the point, 32 around, 2 substeps), with the far
    /// boundary at `far_radius`.
    pub fn refined(level: usize, far_radius: f64) -> Self {
        Self { radial_cells_to_point: 8 * level, angular_cells: 32 * level, far_radius, substeps: 2 * level }
    }
}

/// A validated log-polar grid aligned so that a given point is a node.
#[derive(Debug, Clone, PartialEq)]
pub struct PolarGrid {
    pub(crate) rho0: f64,
    pub(crate) h_rho: f64,
    /// Radial cells; nodes 0..=radial_cells, node 0 on the target circle.
    pub(crate) radial_cells: usize,
    pub(crate) theta0: f64,
    pub(crate) angular_cells: usize,
    pub(crate) substeps: usize,
    /// The radial node index of the point of interest.
    pub(crate) point_node: usize,
}

/// Coarsest grids accepted: fewer cells cannot resolve the target circle or
/// the solution between it and the far boundary.
const MIN_RADIAL_CELLS_TO_POINT: usize = 2;
const MIN_ANGULAR_CELLS: usize = 8;
/// Largest radial cell in log radius: cells wider than this cannot resolve
/// the boundary layer at the target circle.
const MAX_H_RHO: f64 = 0.5;

impl PolarGrid {
    /// The grid for a target of radius `target_radius`, aligned with `point`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a target radius that is not positive and
    /// finite, a non-finite point, a point inside the target, a far radius that
    /// is not finite and beyond the point, or more than 2^16 cells in either
    /// direction; [`Error::GridTooCoarse`] for fewer than 2 radial cells to the
    /// point, fewer than 8 angular cells, fewer than 2 time steps per interval,
    /// or a log-radius step above 0.5.
    pub fn new(config: &PolarGridConfig, target_radius: f64, point: &Vector2<f64>) -> Result<Self> {
        if !(target_radius.is_finite() && target_radius > 0.0) {
            // ln of a NaN or negative radius is NaN, which gave a grid of zero cells.
            return Err(Error::InvalidParameter {
                what: "target radius",
                value: target_radius,
                reason: "must be positive and finite",
            });
        }
        let r = point.norm();
        if !r.is_finite() {
            return Err(Error::InvalidParameter { what: "|x0|", value: r, reason: "must be finite" });
        }
        if r <= target_radius {
            return Err(Error::InvalidParameter {
                what: "|x0|",
                value: r,
                reason: "the point is inside the target set, where the probability is 1",
            });
        }
        if !(config.far_radius.is_finite() && config.far_radius > r) {
            return Err(Error::InvalidParameter {
                what: "far radius",
                value: config.far_radius,
                reason: "must be finite and beyond the point of interest",
            });
        }
        if config.radial_cells_to_point < MIN_RADIAL_CELLS_TO_POINT {
            return Err(Error::GridTooCoarse {
                what: "radial cells between target and point",
                cells: config.radial_cells_to_point as f64,
                required: MIN_RADIAL_CELLS_TO_POINT as f64,
            });
        }
        if config.angular_cells < MIN_ANGULAR_CELLS {
            return Err(Error::GridTooCoarse {
                what: "angular cells",
                cells: config.angular_cells as f64,
                required: MIN_ANGULAR_CELLS as f64,
            });
        }
        if config.substeps < 2 {
            return Err(Error::GridTooCoarse {
                what: "time steps per interval",
                cells: config.substeps as f64,
                required: 2.0,
            });
        }
        let rho0 = target_radius.ln();
        let h_rho = (r.ln() - rho0) / config.radial_cells_to_point as f64;
        if h_rho > MAX_H_RHO {
            return Err(Error::GridTooCoarse {
                what: "radial cells between target and point (log-radius step above 0.5)",
                cells: config.radial_cells_to_point as f64,
                required: ((r.ln() - rho0) / MAX_H_RHO).ceil(),
            });
        }
        let radial_cells = ((config.far_radius.ln() - rho0) / h_rho).ceil() as usize;
        if radial_cells > 1 << 16 || config.angular_cells > 1 << 16 {
            return Err(Error::InvalidParameter {
                what: "grid size",
                // In f64: the product of two counts this large may overflow usize.
                value: radial_cells as f64 * config.angular_cells as f64,
                reason: "more than 2^16 cells in one direction",
            });
        }
        Ok(Self {
            rho0,
            h_rho,
            radial_cells,
            theta0: point[1].atan2(point[0]),
            angular_cells: config.angular_cells,
            substeps: config.substeps,
            point_node: config.radial_cells_to_point,
        })
    }

    /// Number of unknowns: interior radial nodes times angular nodes.
    pub fn unknowns(&self) -> usize {
        (self.radial_cells - 1) * self.angular_cells
    }

    /// The radius of radial node `i`.
    pub fn radius(&self, i: usize) -> f64 {
        (self.rho0 + self.h_rho * i as f64).exp()
    }

    /// The angle of angular node `j`.
    pub fn angle(&self, j: usize) -> f64 {
        self.theta0 + self.h_theta() * j as f64
    }

    /// Angular step.
    pub fn h_theta(&self) -> f64 {
        std::f64::consts::TAU / self.angular_cells as f64
    }

    /// The far boundary radius actually used (rounded up to whole cells).
    pub fn far_radius(&self) -> f64 {
        self.radius(self.radial_cells)
    }

    /// Radial cells and angular cells.
    pub fn shape(&self) -> (usize, usize) {
        (self.radial_cells, self.angular_cells)
    }

    /// Index of interior node (i, j), i in 1..radial_cells.
    #[inline]
    pub(crate) fn index(&self, i: usize, j: usize) -> usize {
        (i - 1) * self.angular_cells + j
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::Vector2;

    use super::{PolarGrid, PolarGridConfig};
    use crate::Error;

    #[test]
    fn bad_target_radius_is_an_error() {
        // A NaN or negative radius used to give a grid of zero radial cells, whose
        // `unknowns` then underflowed.
        let config = PolarGridConfig::refined(1, 10.0);
        let point = Vector2::new(1.0, 1.0);
        for radius in [f64::NAN, -0.1, 0.0, f64::INFINITY] {
            assert!(
                matches!(
                    PolarGrid::new(&config, radius, &point),
                    Err(Error::InvalidParameter { what: "target radius", .. })
                ),
                "radius {radius}"
            );
        }
        let grid = PolarGrid::new(&config, 0.3, &point).unwrap();
        assert_eq!(grid.unknowns(), (grid.shape().0 - 1) * 32);
    }

    #[test]
    fn oversized_grid_is_an_error_not_an_overflow() {
        let config = PolarGridConfig {
            radial_cells_to_point: usize::MAX / 2,
            angular_cells: 1 << 16,
            far_radius: 1e300,
            substeps: 2,
        };
        assert!(matches!(
            PolarGrid::new(&config, 0.1, &Vector2::new(1.0, 1.0)),
            Err(Error::InvalidParameter { what: "grid size", .. })
        ));
    }
}
