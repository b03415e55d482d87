//! The immutable, non-dimensional [`Model`] and its parts.

use crate::error::ModelError;
use crate::units::Units;
use std::path::Path;

/// A rigid segment of the planar tree (all values non-dimensional).
#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    /// Unique name, e.g. `thigh_bio`.
    pub name: String,
    /// Parent segment index; `None` for the floating base (the first segment).
    pub parent: Option<usize>,
    /// Name of the joint coordinate that rotates this segment relative to its parent
    /// (for the floating base: its absolute rotation coordinate, `phi_hat`).
    pub joint: String,
    /// Index of that rotation coordinate in `q`.
    pub coordinate: usize,
    /// Position of this segment's origin (its proximal joint) in the parent's frame;
    /// `[0, 0]` for the floating base, whose origin is `(q[0], q[1])`.
    pub joint_position: [f64; 2],
    /// Angle of this segment's frame relative to the parent's frame at zero joint
    /// angle, rad (floating base: relative to the ground `x` axis at `phi = 0`).
    pub rest_angle: f64,
    /// Mass.
    pub mass: f64,
    /// Moment of inertia about the centre of mass.
    pub inertia: f64,
    /// Centre of mass in the segment's frame.
    pub com: [f64; 2],
    /// Extent along the local `x` axis (distal joint position; for a foot the ankle
    /// height, i.e. the `x` of the sole).
    pub length: f64,
    /// True for prosthetic segments, whose mass and inertia the prosthesis mass factor
    /// scales.
    pub prosthesis: bool,
}

/// A named point fixed to a segment (joint centres, heel, toe, head).
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    /// Unique name, e.g. `heel_pros`.
    pub name: String,
    /// The segment it is fixed to.
    pub segment: usize,
    /// Position in that segment's frame (non-dimensional).
    pub local: [f64; 2],
}

/// A muscle group with constant moment arms (all values non-dimensional).
#[derive(Clone, Debug, PartialEq)]
pub struct Muscle {
    /// Unique name, e.g. `soleus_bio`.
    pub name: String,
    /// Index of the leg it belongs to.
    pub leg: usize,
    /// Maximal isometric force (unit `M g`).
    pub f_iso: f64,
    /// Maximal shortening velocity (unit `sqrt(g l)`).
    pub v_max: f64,
    /// Linear tendon stiffness (unit `M g / l`).
    pub k_tendon: f64,
    /// Moment arm at each coordinate (length `nq`, zero where the muscle does not cross;
    /// unit `l`). Tension `F` gives joint torque `moment_arms[j] * F`.
    pub moment_arms: Vec<f64>,
}

impl Muscle {
    /// True when the muscle crosses coordinate `coordinate` (non-zero moment arm).
    pub fn crosses(&self, coordinate: usize) -> bool {
        self.moment_arms.get(coordinate).is_some_and(|d| *d != 0.0)
    }
}

/// An ideal joint torque motor (the robotic prosthesis ankle).
#[derive(Clone, Debug, PartialEq)]
pub struct Actuator {
    /// Unique name.
    pub name: String,
    /// The joint coordinate it drives (torque CCW on the distal segment).
    pub coordinate: usize,
    /// Bound `|tau| <= torque_limit` (unit `M g l`).
    pub torque_limit: f64,
}

/// A leg: its joints, its foot and the foot's contact points.
#[derive(Clone, Debug, PartialEq)]
pub struct Leg {
    /// Unique name (`bio`, `pros`, `right`, `left`).
    pub name: String,
    /// Hip coordinate index.
    pub hip: usize,
    /// Knee coordinate index.
    pub knee: usize,
    /// Ankle coordinate index.
    pub ankle: usize,
    /// Heel point index.
    pub heel: usize,
    /// Toe point index.
    pub toe: usize,
    /// Foot segment index.
    pub foot: usize,
    /// True when the foot is a prosthesis.
    pub prosthesis: bool,
}

/// The biped: an immutable planar tree with muscles and actuators, non-dimensional.
///
/// Build it with [`Model::from_file`] or [`Model::from_toml_str`]; evaluate it with
/// the free functions of this crate and a [`crate::Data`] workspace.
#[derive(Clone, Debug)]
pub struct Model {
    pub(crate) origin: String,
    pub(crate) description: String,
    pub(crate) units: Units,
    pub(crate) segments: Vec<Segment>,
    /// Mass and inertia as read from the file (before the prosthesis factor).
    pub(crate) file_mass_inertia: Vec<(f64, f64)>,
    pub(crate) prosthesis_mass_factor: f64,
    pub(crate) coordinate_names: Vec<String>,
    pub(crate) coordinate_limits: Vec<(f64, f64)>,
    pub(crate) points: Vec<Point>,
    pub(crate) muscles: Vec<Muscle>,
    pub(crate) actuators: Vec<Actuator>,
    pub(crate) legs: Vec<Leg>,
    /// `is_ancestor[a * nseg + b]`: segment `a` is `b` or an ancestor of `b`.
    pub(crate) is_ancestor: Vec<bool>,
    /// Generalised force per unit control, row-major `nq x nu`.
    pub(crate) control_map: Vec<f64>,
    /// Non-dimensional gravity (1 when the file's `g` is the base unit).
    pub(crate) gravity: f64,
    /// Non-zero entries `(coordinate, control, value)` of `control_map`.
    pub(crate) control_entries: Vec<(usize, usize, f64)>,
    /// Parent coordinate of each coordinate in the kinematic tree (`usize::MAX` for
    /// `x`): `y` hangs from `x`, the base rotation from `y`, a joint from the rotation
    /// coordinate of its parent segment.
    pub(crate) coordinate_parents: Vec<usize>,
}

impl Model {
    /// Reads and validates a model file (SI units, TOML).
    pub fn from_file(path: &Path) -> Result<Model, ModelError> {
        let text = std::fs::read_to_string(path).map_err(|source| ModelError::Io {
            path: path.display().to_string(),
            source,
        })?;
        Self::from_toml_str(&text, &path.display().to_string())
    }

    /// Parses and validates model text; `origin` labels error messages.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Model, ModelError> {
        crate::file::parse(text, origin)
    }

    /// Returns the model with every prosthetic segment's mass and inertia set to
    /// `factor` times the file's values (not compounding: the factor is absolute).
    ///
    /// `factor` must be finite and positive; a factor other than 1 on a model without
    /// prosthetic segments is an error.
    pub fn with_prosthesis_mass_factor(mut self, factor: f64) -> Result<Model, ModelError> {
        if !(factor.is_finite() && factor > 0.0) {
            return Err(ModelError::invalid(
                &self.origin,
                "prosthesis_mass_factor",
                factor,
                "a finite number > 0 (the paper uses 0.5 ... 1.5)",
            ));
        }
        if factor != 1.0 && !self.segments.iter().any(|s| s.prosthesis) {
            return Err(ModelError::invalid(
                &self.origin,
                "prosthesis_mass_factor",
                factor,
                "1 only: this model has no segment with `prosthesis = true`",
            ));
        }
        for (s, &(m, i)) in self.segments.iter_mut().zip(&self.file_mass_inertia) {
            let f = if s.prosthesis { factor } else { 1.0 };
            s.mass = m * f;
            s.inertia = i * f;
        }
        self.prosthesis_mass_factor = factor;
        Ok(self)
    }

    /// The prosthesis mass factor in force (1 as read from the file).
    pub fn prosthesis_mass_factor(&self) -> f64 {
        self.prosthesis_mass_factor
    }
    /// Where the model was read from.
    pub fn origin(&self) -> &str {
        &self.origin
    }
    /// The file's free-text description.
    pub fn description(&self) -> &str {
        &self.description
    }
    /// Number of generalised coordinates.
    pub fn nq(&self) -> usize {
        self.coordinate_names.len()
    }
    /// Coordinate names in `q` order: `x`, `y`, the base rotation, then one joint per
    /// further segment in file order.
    pub fn coordinate_names(&self) -> &[String] {
        &self.coordinate_names
    }
    /// Index of a coordinate by name.
    pub fn coordinate_index(&self, name: &str) -> Option<usize> {
        self.coordinate_names.iter().position(|n| n == name)
    }
    /// Range of motion `(lower, upper)` per coordinate, rad; infinite for the base.
    pub fn coordinate_limits(&self) -> &[(f64, f64)] {
        &self.coordinate_limits
    }
    /// Segments in file (topological) order.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }
    /// Muscles in control order.
    pub fn muscles(&self) -> &[Muscle] {
        &self.muscles
    }
    /// Actuators; their torques follow the muscle forces in the control vector.
    pub fn actuators(&self) -> &[Actuator] {
        &self.actuators
    }
    /// Length of the control vector `[muscle forces..., actuator torques...]`.
    pub fn n_controls(&self) -> usize {
        self.muscles.len() + self.actuators.len()
    }
    /// Legs in file order (contact phase letters refer to them in this order).
    pub fn legs(&self) -> &[Leg] {
        &self.legs
    }
    /// Named points.
    pub fn points(&self) -> &[Point] {
        &self.points
    }
    /// Index of a point by name.
    pub fn point_index(&self, name: &str) -> Option<usize> {
        self.points.iter().position(|p| p.name == name)
    }
    /// Index of a segment by name.
    pub fn segment_index(&self, name: &str) -> Option<usize> {
        self.segments.iter().position(|s| s.name == name)
    }
    /// The base units and scales.
    pub fn units(&self) -> &Units {
        &self.units
    }
    /// Sum of segment masses (non-dimensional; 75.004 / 73.917 for the amputee file).
    pub fn total_mass(&self) -> f64 {
        self.segments.iter().map(|s| s.mass).sum()
    }
    /// Non-dimensional gravitational acceleration (acts along `-y`).
    pub fn gravity(&self) -> f64 {
        self.gravity
    }
    /// Generalised force per unit control, row-major `nq x n_controls`: column `m` of a
    /// muscle holds its moment arms, column of an actuator a 1 at its coordinate.
    pub fn control_map(&self) -> &[f64] {
        &self.control_map
    }
    /// Parent coordinate of each coordinate (`usize::MAX` for `x`), the sparsity
    /// pattern of the mass matrix: `M[i][j]` is structurally zero unless one of `i, j`
    /// is on the other's ancestor chain.
    pub fn coordinate_parents(&self) -> &[usize] {
        &self.coordinate_parents
    }
    /// The non-zero entries `(coordinate, control, value)` of [`Model::control_map`].
    pub fn control_entries(&self) -> &[(usize, usize, f64)] {
        &self.control_entries
    }
    /// True when segment `a` is `b` itself or one of its ancestors.
    pub fn is_ancestor_or_self(&self, a: usize, b: usize) -> bool {
        self.is_ancestor[a * self.segments.len() + b]
    }
    /// Largest number of contact rows any [`crate::ContactSet`] of this model can have
    /// (three per leg).
    pub fn max_contact_rows(&self) -> usize {
        3 * self.legs.len()
    }
}
