//! Contact sets (which points touch the ground, as constraint rows) and Baumgarte
//! stabilisation.

use crate::error::ModelError;
use crate::model::Model;

/// The ground-frame direction of one contact row.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Axis {
    /// Horizontal (forward): the tangential (friction) force.
    X,
    /// Vertical (up): the normal force, which must be non-negative in stance.
    Y,
}

/// One kinematic constraint row: the velocity of `point` along `axis` is zero.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ContactRow {
    /// Point index in [`Model::points`].
    pub point: usize,
    /// The constrained direction.
    pub axis: Axis,
}

impl ContactRow {
    /// True for a normal-force (`Y`) row.
    pub fn is_normal(&self) -> bool {
        self.axis == Axis::Y
    }
}

/// The points in contact during a phase and their constraint rows.
///
/// Rows per leg, legs in model order: heel only gives heel `x`, heel `y`; toe only
/// gives toe `x`, toe `y`; both (foot flat) gives heel `x`, heel `y`, toe `y` (the
/// fourth constraint would be redundant). The contact force of a row is the force of
/// the ground on the body along that axis.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct ContactSet {
    name: String,
    rows: Vec<ContactRow>,
    points: Vec<usize>,
}

impl ContactSet {
    /// No contact (flight).
    pub fn none() -> ContactSet {
        ContactSet {
            name: "none".into(),
            ..ContactSet::default()
        }
    }

    /// Parses a phase name of two letters per leg (heel letter `H` or `0`, then toe
    /// letter `T` or `0`), e.g. `"HT0T"` = leg 0 heel and toe, leg 1 toe.
    pub fn from_phase_name(model: &Model, name: &str) -> Result<ContactSet, ModelError> {
        let err = |reason: String| ModelError::Phase {
            name: name.to_string(),
            reason,
        };
        let chars: Vec<char> = name.chars().collect();
        let nl = model.legs().len();
        if chars.len() != 2 * nl {
            return Err(err(format!(
                "expected {} letters (heel, toe for each of the legs {}), got {}",
                2 * nl,
                model
                    .legs()
                    .iter()
                    .map(|l| l.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
                chars.len()
            )));
        }
        let mut set = ContactSet {
            name: name.to_string(),
            ..ContactSet::default()
        };
        for (k, leg) in model.legs().iter().enumerate() {
            let (h, t) = (chars[2 * k], chars[2 * k + 1]);
            let heel = match h {
                'H' => true,
                '0' => false,
                c => {
                    return Err(err(format!(
                        "letter {} (heel of leg '{}') is '{c}', allowed 'H' or '0'",
                        2 * k + 1,
                        leg.name
                    )))
                }
            };
            let toe = match t {
                'T' => true,
                '0' => false,
                c => {
                    return Err(err(format!(
                        "letter {} (toe of leg '{}') is '{c}', allowed 'T' or '0'",
                        2 * k + 2,
                        leg.name
                    )))
                }
            };
            set.push_leg(leg.heel, leg.toe, heel, toe);
        }
        Ok(set)
    }

    /// Contact at arbitrary points (both axes each), e.g. for tests. Heel and toe of
    /// one foot given together should use [`ContactSet::from_phase_name`] instead,
    /// which drops the redundant row.
    pub fn from_points(model: &Model, points: &[usize]) -> Result<ContactSet, ModelError> {
        let mut set = ContactSet {
            name: String::new(),
            ..ContactSet::default()
        };
        for &p in points {
            if p >= model.points().len() {
                return Err(ModelError::PointIndex {
                    index: p,
                    count: model.points().len(),
                });
            }
            if set.points.contains(&p) {
                continue;
            }
            set.points.push(p);
            set.rows.push(ContactRow {
                point: p,
                axis: Axis::X,
            });
            set.rows.push(ContactRow {
                point: p,
                axis: Axis::Y,
            });
        }
        set.name = set
            .points
            .iter()
            .map(|&p| model.points()[p].name.as_str())
            .collect::<Vec<_>>()
            .join("+");
        Ok(set)
    }

    fn push_leg(&mut self, heel: usize, toe: usize, h: bool, t: bool) {
        let rows: &[(usize, Axis)] = match (h, t) {
            (true, true) => &[(heel, Axis::X), (heel, Axis::Y), (toe, Axis::Y)],
            (true, false) => &[(heel, Axis::X), (heel, Axis::Y)],
            (false, true) => &[(toe, Axis::X), (toe, Axis::Y)],
            (false, false) => &[],
        };
        for &(point, axis) in rows {
            self.rows.push(ContactRow { point, axis });
        }
        if h {
            self.points.push(heel);
        }
        if t {
            self.points.push(toe);
        }
    }

    /// The phase name (or a label) this set was made from.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Constraint rows in contact-force order.
    pub fn rows(&self) -> &[ContactRow] {
        &self.rows
    }
    /// Number of rows.
    pub fn n_rows(&self) -> usize {
        self.rows.len()
    }
    /// The points in contact.
    pub fn points(&self) -> &[usize] {
        &self.points
    }
    /// True when `point` is in contact.
    pub fn contains(&self, point: usize) -> bool {
        self.points.contains(&point)
    }
    /// True for flight (no rows).
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }
}

/// Baumgarte stabilisation of the contact constraints.
///
/// The acceleration constraint of each row becomes
/// `J qdd + Jdot qd = -2 alpha (J qd) - alpha^2 c(q)`, with `c(q)` the point's height
/// for `Y` rows and no position term for `X` rows (the anchor is not known to the
/// dynamics). `alpha = 0` (the default) is the exact index-reduced DAE; a positive
/// `alpha` (unit `sqrt(g / l)`) pulls drifting points back onto the ground.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Stabilization {
    /// Rate `alpha >= 0`, non-dimensional.
    pub alpha: f64,
}

impl Stabilization {
    /// No stabilisation (`alpha = 0`).
    pub const NONE: Stabilization = Stabilization { alpha: 0.0 };
}
