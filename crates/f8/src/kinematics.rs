//! Body-to-earth kinematics: coordinated, sideslip-free flight, so the
//! velocity vector has the heading of the yaw angle x3 and the climb angle
//! of the flight-path reading.
//!
//! Earth axes: x along the initial heading, y to its right (positive yaw
//! turns toward +y), z the altitude, positive up:
//!
//! vx = V cos(gamma) cos(psi), vy = V cos(gamma) sin(psi), vz = V sin(gamma).

use nalgebra::Vector3;

use crate::model::{BodyState, F8Model, PITCH, YAW};
use crate::readings::FlightPath;

/// Earth-frame velocity (ft/s): x, y and altitude rate.
pub type EarthVelocity = Vector3<f64>;

/// Earth-frame position (ft): x, y and altitude.
pub type EarthPosition = Vector3<f64>;

/// The heading psi (rad) of a body state: the yaw angle x3, converted from
/// the angle unit of the readings.
pub fn heading(model: &F8Model, x: &BodyState) -> f64 {
    x[YAW] * model.readings().radians_per_angle_unit()
}

/// The flight-path angle gamma (rad) of a body state under the flight-path
/// reading; `alpha` is the angle of attack (rad) integrated from u2.
pub fn flight_path_angle(model: &F8Model, x: &BodyState, alpha: f64) -> f64 {
    let theta = x[PITCH] * model.readings().radians_per_angle_unit();
    match model.readings().flight_path {
        FlightPath::PitchAngle => theta,
        FlightPath::PitchMinusAlpha => theta - alpha,
        FlightPath::Level => 0.0,
    }
}

/// The earth-frame velocity of a body state (ft/s).
pub fn earth_velocity(model: &F8Model, x: &BodyState, alpha: f64) -> EarthVelocity {
    let speed = model.airspeed(x);
    let psi = heading(model, x);
    let gamma = flight_path_angle(model, x, alpha);
    let horizontal = speed * gamma.cos();
    EarthVelocity::new(horizontal * psi.cos(), horizontal * psi.sin(), speed * gamma.sin())
}

/// The chapter's initial earth position: the origin at trim altitude.
pub fn initial_position(model: &F8Model) -> EarthPosition {
    EarthPosition::new(0.0, 0.0, model.trim().altitude())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Airspeed, AngleUnit, Readings};
    use approx::assert_relative_eq;

    #[test]
    fn straight_and_level_velocity_is_the_trim() {
        let model = F8Model::thesis(Readings::default());
        let v = earth_velocity(&model, &model.initial_state(), 0.0);
        assert_eq!(v, EarthVelocity::new(700.0, 0.0, 0.0));
        let whole = F8Model::thesis(Readings { airspeed: Airspeed::Whole, ..Readings::default() });
        assert_eq!(earth_velocity(&whole, &whole.initial_state(), 0.0), v);
    }

    #[test]
    fn climb_and_turn_by_hand() {
        let model = F8Model::thesis(Readings::default());
        let mut x = BodyState::zeros();
        x[PITCH] = 0.1;
        x[YAW] = std::f64::consts::FRAC_PI_2;
        let v = earth_velocity(&model, &x, 0.0);
        assert_relative_eq!(v, EarthVelocity::new(0.0, 700.0 * 0.1f64.cos(), 700.0 * 0.1f64.sin()), epsilon = 1e-9);
        let theta_minus_alpha =
            F8Model::thesis(Readings { flight_path: FlightPath::PitchMinusAlpha, ..Readings::default() });
        assert_relative_eq!(flight_path_angle(&theta_minus_alpha, &x, 0.04), 0.06, epsilon = 1e-15);
        let level = F8Model::thesis(Readings { flight_path: FlightPath::Level, ..Readings::default() });
        assert_eq!(earth_velocity(&level, &x, 0.0)[2], 0.0);
        let degrees = F8Model::thesis(Readings { angle_unit: AngleUnit::Degrees, ..Readings::default() });
        x[PITCH] = 30.0;
        assert_relative_eq!(earth_velocity(&degrees, &x, 0.0)[2], 350.0, epsilon = 1e-9);
    }
}
