//! The biped model: a planar tree of rigid segments with muscles, a prosthesis actuator
//! and ground contact, and its constrained dynamics.
//!
//! This crate owns the model file format (`configs/models/*.toml`, SI units), its
//! validation and non-dimensionalisation ([`Model`], [`Units`]), kinematics, the
//! equations of motion with kinematic contact constraints ([`forward_dynamics`]), the
//! inelastic impact map ([`impact`]) and their exact Jacobians
//! ([`forward_dynamics_jacobian`], [`impact_jacobian`]). It does not own muscle
//! activation or energetics (the force-velocity relation and costs live in
//! `gaitopt-costs`), the gait phases' timing, integration or any optimisation
//! (`gaitopt-transcription`). Algorithms are free functions over an immutable
//! [`Model`] and a preallocated [`Data`] workspace, generic over
//! [`gaitopt_ad::Scalar`] so that `f64` gives values and `Dual<N>` exact derivatives.
//!
//! # Conventions for reading results
//! - **Units**: everything is non-dimensional with base mass `M` (73.917 kg, body mass
//!   without prosthesis), length `l` (0.9538 m, leg length) and `g` (9.81 m/s²): time
//!   `sqrt(l/g)`, speed `sqrt(g l)`, force `M g`, torque `M g l`, power
//!   `M g^1.5 l^0.5`. [`Units::scale`] is the only conversion; gravity is 1.
//! - **Frames**: ground `x` forward, `y` up, angles and torques counter-clockwise
//!   positive. A segment's frame has its origin at its proximal joint (HAT: the hip)
//!   and local `x` toward the distal joint (HAT: up; thigh, shank: down; foot: down from
//!   the ankle, parallel to the shank at zero ankle angle).
//! - **Coordinates** ([`Model::coordinate_names`]): `x, y` (hip position), `phi_hat`
//!   (trunk rotation from upright), then one joint angle per segment in file order:
//!   `hip_bio, knee_bio, ankle_bio, hip_pros, knee_pros, ankle_pros` for the amputee,
//!   `..._right, ..._left` for the non-amputee. Joint angle = CCW rotation of the distal
//!   segment relative to the proximal one, zero standing upright: hip flexion,
//!   **knee extension** and ankle dorsiflexion are positive.
//! - **Controls**: `[muscle forces (file order)..., actuator torques...]`. A muscle of
//!   tension `F` applies `d_j F` at every joint `j` it crosses (CCW on the distal
//!   segment); shortening velocity is `v_mtu = sum_j d_j qd_j`.
//! - **Contact** ([`ContactSet`]): rows per leg in leg order; heel only: heel `x, y`;
//!   toe only: toe `x, y`; foot flat: heel `x`, heel `y`, toe `y`. Contact forces and
//!   impulses are those of the ground on the body along the row's axis (normal force =
//!   `Y` row, positive when pushing up).
//! - **Baumgarte** ([`Stabilization`]): each row's acceleration constraint is
//!   `J qdd + Jdot qd = -2 alpha J qd - alpha^2 c(q)` with `c` = point height for `Y`
//!   rows, none for `X` rows; `alpha = 0` (default) is the exact index-reduced DAE.
//! - **Singular configurations** give [`ModelError::Singular`] (thresholds
//!   [`MASS_PIVOT_TOLERANCE`], [`SCHUR_PIVOT_TOLERANCE`]), never NaN.
//!
//! # Decisions where the specification is silent
//! - The file describes the tree, not equations: each segment gives its parent, joint
//!   position in the parent's frame and `rest_angle_deg`, the angle of its frame
//!   relative to the parent's at zero joint angle (HAT 90° from the ground `x` axis,
//!   thigh 180° from the HAT, shank and foot 0°). Named points (joint centres, head,
//!   heel, toe) are listed explicitly. The base's translation coordinates are always
//!   `x` and `y`; the first segment is the floating base.
//! - The foot's `length` is its ankle height (0.07 m, the `x` of the sole), which makes
//!   the leg length thigh + shank + foot length = 1.
//! - Masses and inertias must be `> 0`, lengths `>= 0`; a joint `range` may be omitted
//!   (unlimited) but must satisfy `lower < upper`. A muscle's moment-arm keys must be
//!   joints of its own leg; muscle and actuator names share one namespace (they name
//!   the controls).
//! - The prosthesis mass factor is absolute (relative to the file), not compounding; a
//!   factor other than 1 on a model without prosthetic segments is an error.
//! - [`impact`] makes every row of the new contact set still (rows already at rest are
//!   unaffected); it does not enforce compressive impulses, which the optimiser
//!   constrains.
//! - Non-finite inputs are errors; the Jacobians use the implicit-function theorem on
//!   the KKT system with dual numbers only in an `O(n)` inverse-dynamics residual (see
//!   `jacobian.rs`).
#![forbid(unsafe_code)]
#![warn(missing_docs)]
// Dense small-matrix code reads best with explicit index loops.
#![allow(clippy::needless_range_loop)]

mod contact;
mod dynamics;
mod error;
mod file;
mod jacobian;
mod kinematics;
mod linalg;
mod model;
mod units;

pub use contact::{Axis, ContactRow, ContactSet, Stabilization};
pub use dynamics::{
    forward_dynamics, generalized_forces, impact, inverse_dynamics, mass_matrix,
    muscle_tendon_velocities, Data,
};
pub use error::ModelError;
pub use jacobian::{
    forward_dynamics_jacobian, forward_dynamics_weighted_jacobian,
    forward_dynamics_weighted_rows_at_solution, impact_jacobian, DynamicsJacobian, ImpactJacobian,
    JacobianWorkspace,
};
pub use kinematics::{
    angular_momentum_about, center_of_mass, kinetic_energy, linear_momentum, point_position,
    point_state, potential_energy, segment_endpoints,
};
pub use linalg::{MASS_PIVOT_TOLERANCE, SCHUR_PIVOT_TOLERANCE};
pub use model::{Actuator, Leg, Model, Muscle, Point, Segment};
pub use units::{Quantity, Units};
