//! The readings of Eq. 4.1 that the thesis leaves open, each a documented option.
//!
//! Chapter IV prints the matrices of Eq. 4.1 but not the units of its states
//! and inputs, nor how the earth-frame velocity is formed from them. Every
//! choice this crate had to make is one of the enums below; [`Readings`]
//! bundles one choice of each. [`Readings::all`] enumerates every
//! combination so that a report can show which of them reproduce the
//! chapter's statements.

use std::fmt;
use std::str::FromStr;

use crate::{Error, Result};

/// What the velocity state x5 of Eq. 4.1 holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Airspeed {
    /// x5 is the perturbation of airspeed about the trim airspeed (700 ft/s):
    /// the airspeed is `trim + x5` and the chapter's start is x5(0) = 0. Under
    /// this reading the trim is an equilibrium of Eq. 4.1 (zero state, zero
    /// input), as a linearization about straight and level flight must be.
    Perturbation,
    /// x5 is the whole airspeed: x5(0) = 700 ft/s. The chapter's sentence
    /// "all initial conditions were assumed to be zero, except velocity in
    /// the x-direction" supports it literally; but then the -0.083 x5 term
    /// decelerates the aircraft at 58 ft/s^2 and the 0.002 x5 term pitches it
    /// at 1.4 (rad or deg)/s^2 from the first instant: the start is no trim.
    Whole,
}

/// The unit of the angle-valued states (yaw rate, bank, yaw, pitch rate, pitch).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum AngleUnit {
    /// Radians and rad/s. The x5 row's -32.163 x6 is then the gravity term
    /// g sin(theta) ~ g theta in ft/s^2, which needs theta in radians.
    Radians,
    /// Degrees and deg/s. The u2 column (-94.82) then gives a pitch
    /// acceleration of 4.7 deg/s^2 per 0.05 (rad/s) of command, which is
    /// plausible for a fighter; in radians it is 272 deg/s^2.
    Degrees,
}

/// The unit the input columns of B in Eq. 4.1 expect.
///
/// Commands are always given to this crate in rad/s, the unit of the
/// chapter's limits (|u1| <= pi/2 rad/s, |u2| <= 0.05 rad/s).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum InputUnit {
    /// B acts on rad/s: a command of 0.05 rad/s enters Eq. 4.1 as 0.05.
    RadiansPerSecond,
    /// B acts on deg/s: a command of 0.05 rad/s enters Eq. 4.1 as 2.865.
    DegreesPerSecond,
}

/// How the flight-path angle gamma (the climb angle of the velocity vector)
/// is formed from the states.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FlightPath {
    /// gamma = theta = x6: the velocity vector points along the body axis.
    PitchAngle,
    /// gamma = theta - alpha, with alpha the integral of the angle-of-attack
    /// rate command u2 from zero (alpha is in radians, like u2).
    PitchMinusAlpha,
    /// gamma = 0: the earth velocity stays horizontal and altitude constant.
    Level,
}

/// One choice of each reading of Eq. 4.1.
///
/// The default is the physically consistent linearization: x5 a perturbation
/// about the trim, angles and inputs in radians, gamma = theta.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Readings {
    /// What x5 holds.
    pub airspeed: Airspeed,
    /// Unit of the angle states.
    pub angle_unit: AngleUnit,
    /// Unit the input columns of B expect.
    pub input_unit: InputUnit,
    /// How gamma is formed.
    pub flight_path: FlightPath,
}

impl Default for Readings {
    fn default() -> Self {
        Self {
            airspeed: Airspeed::Perturbation,
            angle_unit: AngleUnit::Radians,
            input_unit: InputUnit::RadiansPerSecond,
            flight_path: FlightPath::PitchAngle,
        }
    }
}

impl Readings {
    /// Every combination of the four readings (2 x 2 x 2 x 3 = 24), in a fixed order.
    pub fn all() -> Vec<Readings> {
        let mut out = Vec::with_capacity(24);
        for airspeed in [Airspeed::Perturbation, Airspeed::Whole] {
            for angle_unit in [AngleUnit::Radians, AngleUnit::Degrees] {
                for input_unit in [InputUnit::RadiansPerSecond, InputUnit::DegreesPerSecond] {
                    for flight_path in [FlightPath::PitchAngle, FlightPath::PitchMinusAlpha, FlightPath::Level] {
                        out.push(Readings { airspeed, angle_unit, input_unit, flight_path });
                    }
                }
            }
        }
        out
    }

    /// Radians per unit of the angle states (1 or pi/180).
    pub fn radians_per_angle_unit(&self) -> f64 {
        match self.angle_unit {
            AngleUnit::Radians => 1.0,
            AngleUnit::Degrees => std::f64::consts::PI / 180.0,
        }
    }

    /// The factor that turns a command in rad/s into the unit B expects (1 or 180/pi).
    pub fn input_scale(&self) -> f64 {
        match self.input_unit {
            InputUnit::RadiansPerSecond => 1.0,
            InputUnit::DegreesPerSecond => 180.0 / std::f64::consts::PI,
        }
    }
}

macro_rules! reading_text {
    ($ty:ty, $what:literal, $expected:literal, $( $variant:path => $name:literal ),+ $(,)?) => {
        impl $ty {
            /// The short name used in reports and accepted by `FromStr`.
            pub fn name(&self) -> &'static str {
                match self { $( $variant => $name, )+ }
            }
        }
        impl fmt::Display for $ty {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.name())
            }
        }
        impl FromStr for $ty {
            type Err = Error;
            fn from_str(s: &str) -> Result<Self> {
                match s.trim().to_ascii_lowercase().as_str() {
                    $( $name => Ok($variant), )+
                    _ => Err(Error::UnknownReading { what: $what, found: s.to_owned(), expected: $expected }),
                }
            }
        }
    };
}

reading_text!(Airspeed, "airspeed", "perturbation, whole",
    Airspeed::Perturbation => "perturbation", Airspeed::Whole => "whole");
reading_text!(AngleUnit, "angle unit", "rad, deg",
    AngleUnit::Radians => "rad", AngleUnit::Degrees => "deg");
reading_text!(InputUnit, "input unit", "rad/s, deg/s",
    InputUnit::RadiansPerSecond => "rad/s", InputUnit::DegreesPerSecond => "deg/s");
reading_text!(FlightPath, "flight path", "theta, theta-alpha, level",
    FlightPath::PitchAngle => "theta", FlightPath::PitchMinusAlpha => "theta-alpha", FlightPath::Level => "level");

impl fmt::Display for Readings {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "x5 {}, angles {}, B on {}, gamma {}",
            self.airspeed, self.angle_unit, self.input_unit, self.flight_path
        )
    }
}

impl FromStr for Readings {
    type Err = Error;

    /// Parses four comma-separated names in the order of [`Readings`]'
    /// fields, for example `"whole,deg,rad/s,theta"`.
    fn from_str(s: &str) -> Result<Self> {
        let parts: Vec<&str> = s.split(',').collect();
        if parts.len() != 4 {
            return Err(Error::UnknownReading {
                what: "readings",
                found: s.to_owned(),
                expected: "airspeed,angle unit,input unit,flight path (for example whole,deg,rad/s,theta)",
            });
        }
        Ok(Readings {
            airspeed: parts[0].parse()?,
            angle_unit: parts[1].parse()?,
            input_unit: parts[2].parse()?,
            flight_path: parts[3].parse()?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_reading_round_trips_through_text() {
        let all = Readings::all();
        assert_eq!(all.len(), 24);
        for r in all {
            let text = format!("{},{},{},{}", r.airspeed, r.angle_unit, r.input_unit, r.flight_path);
            assert_eq!(text.parse::<Readings>().unwrap(), r);
        }
    }

    #[test]
    fn unknown_readings_are_typed_errors() {
        assert!(matches!("knots".parse::<Airspeed>(), Err(Error::UnknownReading { what: "airspeed", .. })));
        assert!(matches!("grad".parse::<AngleUnit>(), Err(Error::UnknownReading { .. })));
        assert!(matches!("whole,deg".parse::<Readings>(), Err(Error::UnknownReading { what: "readings", .. })));
        assert!(matches!("whole,deg,rad/s,loop".parse::<Readings>(), Err(Error::UnknownReading { .. })));
    }
}
