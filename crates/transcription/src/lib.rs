//! The multiple-shooting transcription of the gait problem (Handford & Srinivasan 2016,
//! Methods and docs/model.md section 6).
//!
//! This crate owns the decision-variable [`layout`], the RK4 shooting [`integrate`]r with
//! exact sensitivities, the constraint rows and objective of the [`nlp`] (sparsity declared
//! once, values filled per point, one dynamics evaluation per new point shared by the
//! objective, constraints and Jacobian), and the built-in initial [`guess`]. It does not
//! own the physics (`gaitopt-model`), the cost formulas (`gaitopt-costs`), the solver
//! (`gaitopt-ipopt`) or files and configs (the `gaitopt-solve` layer above).
//!
//! Constraint design, following what is known to make this problem well posed: contact is
//! not re-imposed at nodes (continuity, collision maps and touchdown events already imply
//! it; the integrator keeps drift small through Baumgarte stabilisation); clearance is not
//! imposed at the node where a point has just lifted off; the hip x of the first node is
//! fixed; activation and fibre-velocity bounds are imposed at both ends of every segment,
//! and the cost uses a safe force-velocity denominator everywhere.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod dynamics;
pub mod guess;
pub mod hessian;
pub mod impedance;
pub mod integrate;
pub mod layout;
pub mod nlp;
pub mod problem;
pub mod rows;
pub mod sensitivity;
pub mod stage_cost;
#[cfg(feature = "test-support")]
pub mod testing;

pub use hessian::{BlockUpdate, PartitionedQuasiNewton, UpdateStats};
pub use layout::{Layout, Node};
pub use nlp::{EvalFailure, EvalStats, GaitNlp, HessianModel, IMPULSE_FLOOR};
pub use problem::{
    lambda_allowed, phase_sequence, DriveLimits, GaitProblem, ImpedanceBounds, Phase, ProblemError,
    Prosthesis, ProsthesisKind, Symmetry, PAPER_PHASES,
};
pub use rows::{RowKind, RowMeta};
pub use sensitivity::{SensitivityError, Tangent};
