//! Prosthesis drive design from gaitopt's result files: what an engineer needs to pick a
//! motor, a transmission and a battery for the optimal prosthesis torque of a solution,
//! and a controller that reproduces it.
//!
//! This crate owns:
//! - the prosthetic ankle's trajectory in SI with its quadrature and differentiation
//!   ([`profile`]) and its mechanics: torque (peak, RMS), power, work, speed and angle
//!   ranges, stretches on the range-of-motion bound ([`mechanics`]);
//! - motor and transmission files and their validation ([`motor`]), the sizing of a motor
//!   at a transmission ratio (torque, current, losses, electrical energy with and without
//!   regeneration, the voltage/speed, peak-current and thermal limits) and the search for
//!   the best ratio ([`sizing`]);
//! - the battery for a day of walking ([`battery`]);
//! - the fit of a phase-based impedance law ([`fit`]), or an impedance prosthesis's
//!   optimised law evaluated on its solution, and its export for firmware ([`firmware`]);
//! - the comparison of a solution's human cost with other solutions' ([`compare`]: the
//!   ideal torque, the best passive foot);
//! - the design report (format `gaitopt-design/1`, JSON and Markdown: [`report`],
//!   [`markdown`]), a front's design points ([`front`]) and the design figures
//!   ([`charts`], drawn on `gaitopt-figures`' canvas).
//!
//! It reads result files through `gaitopt-results` and never builds or solves a problem:
//! it depends on no solver crate.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod battery;
pub mod charts;
pub mod compare;
pub mod error;
pub mod firmware;
pub mod fit;
pub mod front;
pub mod markdown;
pub mod mechanics;
pub mod motor;
pub mod profile;
pub mod report;
pub mod sizing;

pub use error::DesignError;
pub use motor::{Catalogue, Motor, Transmission};
pub use profile::Profile;
pub use report::{design, DesignOptions, DesignReport};
