//! The model file format (TOML, SI units) and its validation into a [`Model`].
//!
//! ```toml
//! description = "..."
//! [units]                      # base units: M kg, l m, g m/s^2
//! mass = 73.917
//! length = 0.9538
//! gravity = 9.81
//!
//! [[segment]]                  # the first segment is the floating base
//! name = "hat"
//! joint = "phi_hat"            # its rotation coordinate; x, y are its origin
//! rest_angle_deg = 90          # frame angle from the ground x axis at phi = 0
//! mass = 50.85                 # kg
//! inertia = 3.177              # kg m^2 about the CoM
//! com = [0.3155, 0.0]          # m, local frame
//! length = 0.6                 # m along local x
//!
//! [[segment]]
//! name = "thigh_bio"
//! parent = "hat"
//! joint = "hip_bio"            # coordinate name
//! joint_position = [0.0, 0.0]  # m, in the parent's frame
//! rest_angle_deg = 180         # frame angle relative to the parent at zero angle
//! range = [-1.5708, 3.1416]    # rad
//! ...
//!
//! [[point]]  name, segment, position (m, local)
//! [[leg]]    name, hip, knee, ankle (joint names), heel, toe (point names)
//! [[muscle]] name, leg, f_iso (N), v_max (m/s), k_tendon (N/m),
//!            moment_arms = { joint = m, ... }
//! [[actuator]] name, joint, torque_limit (N m)
//! ```
//! Unknown keys are errors. Conversion to non-dimensional values happens here, through
//! [`Units::scale`] only.

use crate::error::ModelError;
use crate::model::{Actuator, Leg, Model, Muscle, Point, Segment};
use crate::units::{Quantity, Units};
use serde::Deserialize;
use std::collections::{BTreeMap, HashSet};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ModelFile {
    #[serde(default)]
    description: String,
    units: UnitsFile,
    segment: Vec<SegmentFile>,
    #[serde(default)]
    point: Vec<PointFile>,
    #[serde(default)]
    leg: Vec<LegFile>,
    #[serde(default)]
    muscle: Vec<MuscleFile>,
    #[serde(default)]
    actuator: Vec<ActuatorFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct UnitsFile {
    mass: f64,
    length: f64,
    gravity: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SegmentFile {
    name: String,
    parent: Option<String>,
    joint: String,
    joint_position: Option<[f64; 2]>,
    rest_angle_deg: f64,
    range: Option<[f64; 2]>,
    mass: f64,
    inertia: f64,
    com: [f64; 2],
    length: f64,
    #[serde(default)]
    prosthesis: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PointFile {
    name: String,
    segment: String,
    position: [f64; 2],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LegFile {
    name: String,
    hip: String,
    knee: String,
    ankle: String,
    heel: String,
    toe: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MuscleFile {
    name: String,
    leg: String,
    f_iso: f64,
    v_max: f64,
    k_tendon: f64,
    moment_arms: BTreeMap<String, f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ActuatorFile {
    name: String,
    joint: String,
    torque_limit: f64,
}

/// Field checks that produce errors naming the origin.
struct Check<'a> {
    origin: &'a str,
}

impl Check<'_> {
    fn err(&self, field: &str, value: impl ToString, allowed: &str) -> ModelError {
        ModelError::invalid(self.origin, field, value, allowed)
    }
    fn positive(&self, field: &str, v: f64) -> Result<f64, ModelError> {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(self.err(field, v, "a finite number > 0"))
        }
    }
    fn non_negative(&self, field: &str, v: f64) -> Result<f64, ModelError> {
        if v.is_finite() && v >= 0.0 {
            Ok(v)
        } else {
            Err(self.err(field, v, "a finite number >= 0"))
        }
    }
    fn finite(&self, field: &str, v: &[f64]) -> Result<(), ModelError> {
        if v.iter().all(|x| x.is_finite()) {
            Ok(())
        } else {
            Err(self.err(field, format!("{v:?}"), "finite numbers"))
        }
    }
    fn unique<'n>(
        &self,
        seen: &mut HashSet<&'n str>,
        field: &str,
        name: &'n str,
    ) -> Result<(), ModelError> {
        if name.is_empty() {
            return Err(self.err(field, "\"\"", "a non-empty name"));
        }
        if !seen.insert(name) {
            return Err(self.err(field, format!("\"{name}\""), "a name not used before"));
        }
        Ok(())
    }
}

fn one_of(names: impl IntoIterator<Item = impl AsRef<str>>) -> String {
    let list: Vec<String> = names
        .into_iter()
        .map(|n| format!("\"{}\"", n.as_ref()))
        .collect();
    format!("one of [{}]", list.join(", "))
}

/// Parses, validates and non-dimensionalises model text.
pub(crate) fn parse(text: &str, origin: &str) -> Result<Model, ModelError> {
    let file: ModelFile = toml::from_str(text).map_err(|e| ModelError::Parse {
        origin: origin.to_string(),
        message: e.to_string(),
    })?;
    build(file, origin)
}

fn build(file: ModelFile, origin: &str) -> Result<Model, ModelError> {
    let c = Check { origin };
    let units = Units {
        mass: c.positive("units.mass", file.units.mass)?,
        length: c.positive("units.length", file.units.length)?,
        gravity: c.positive("units.gravity", file.units.gravity)?,
    };
    let len = |v: f64| units.from_si(Quantity::Length, v);

    // Segments and coordinates.
    if file.segment.is_empty() {
        return Err(c.err("segment", "[]", "at least one [[segment]]"));
    }
    let mut seg_names = HashSet::new();
    let mut coord_names: Vec<String> = vec!["x".into(), "y".into()];
    let mut limits = vec![(f64::NEG_INFINITY, f64::INFINITY); 2];
    let mut segments: Vec<Segment> = Vec::new();
    for (k, s) in file.segment.iter().enumerate() {
        let f = |field: &str| format!("segment '{}'.{field}", s.name);
        c.unique(&mut seg_names, &format!("segment[{k}].name"), &s.name)?;
        let parent = match (&s.parent, k) {
            (None, 0) => None,
            (Some(p), 0) => {
                return Err(c.err(
                    &f("parent"),
                    format!("\"{p}\""),
                    "no parent: the first segment is the floating base",
                ))
            }
            (None, _) => {
                return Err(c.err(
                    &f("parent"),
                    "(missing)",
                    "a segment declared earlier (only the first segment, the floating base, has no parent)",
                ))
            }
            (Some(p), _) => Some(segments.iter().position(|t| &t.name == p).ok_or_else(|| {
                c.err(
                    &f("parent"),
                    format!("\"{p}\""),
                    &format!(
                        "a segment declared earlier: {}",
                        one_of(segments.iter().map(|t| t.name.as_str()))
                    ),
                )
            })?),
        };
        if coord_names.iter().any(|n| n == &s.joint) || s.joint.is_empty() {
            return Err(c.err(
                &f("joint"),
                format!("\"{}\"", s.joint),
                "a non-empty coordinate name not used before (x and y are the base position)",
            ));
        }
        let joint_position = match (parent, s.joint_position) {
            (None, None) => [0.0, 0.0],
            (None, Some(p)) => {
                return Err(c.err(
                    &f("joint_position"),
                    format!("{p:?}"),
                    "absent on the floating base (its origin is (x, y))",
                ))
            }
            (Some(_), None) => {
                return Err(c.err(
                    &f("joint_position"),
                    "(missing)",
                    "[x, y] in m in the parent's frame",
                ))
            }
            (Some(_), Some(p)) => {
                c.finite(&f("joint_position"), &p)?;
                [len(p[0]), len(p[1])]
            }
        };
        let range = match (parent, s.range) {
            (_, None) => (f64::NEG_INFINITY, f64::INFINITY),
            (None, Some(r)) => {
                return Err(c.err(
                    &f("range"),
                    format!("{r:?}"),
                    "absent on the floating base (its rotation is unlimited)",
                ))
            }
            (Some(_), Some(r)) => {
                if r.iter().any(|v| v.is_nan()) || r[0] >= r[1] {
                    return Err(c.err(
                        &f("range"),
                        format!("{r:?}"),
                        "[lower, upper] in rad with lower < upper",
                    ));
                }
                (r[0], r[1])
            }
        };
        c.finite(&f("rest_angle_deg"), &[s.rest_angle_deg])?;
        c.finite(&f("com"), &s.com)?;
        let mass = c.positive(&f("mass"), s.mass)?;
        let inertia = c.positive(&f("inertia"), s.inertia)?;
        let length = c.non_negative(&f("length"), s.length)?;
        coord_names.push(s.joint.clone());
        limits.push(range);
        segments.push(Segment {
            name: s.name.clone(),
            parent,
            joint: s.joint.clone(),
            coordinate: coord_names.len() - 1,
            joint_position,
            rest_angle: s.rest_angle_deg.to_radians(),
            mass: units.from_si(Quantity::Mass, mass),
            inertia: units.from_si(Quantity::Inertia, inertia),
            com: [len(s.com[0]), len(s.com[1])],
            length: len(length),
            prosthesis: s.prosthesis,
        });
    }
    let nq = coord_names.len();
    let joint_coordinate = |field: &str, name: &str| -> Result<usize, ModelError> {
        segments
            .iter()
            .skip(1)
            .find(|s| s.joint == name)
            .map(|s| s.coordinate)
            .ok_or_else(|| {
                c.err(
                    field,
                    format!("\"{name}\""),
                    &one_of(segments.iter().skip(1).map(|s| s.joint.as_str())),
                )
            })
    };
    let segment_of = |coordinate: usize| coordinate - 2;

    // Points.
    let mut seen = HashSet::new();
    let mut points = Vec::new();
    for (k, p) in file.point.iter().enumerate() {
        let f = |field: &str| format!("point '{}'.{field}", p.name);
        c.unique(&mut seen, &format!("point[{k}].name"), &p.name)?;
        let segment = segments
            .iter()
            .position(|s| s.name == p.segment)
            .ok_or_else(|| {
                c.err(
                    &f("segment"),
                    format!("\"{}\"", p.segment),
                    &one_of(segments.iter().map(|s| s.name.as_str())),
                )
            })?;
        c.finite(&f("position"), &p.position)?;
        points.push(Point {
            name: p.name.clone(),
            segment,
            local: [len(p.position[0]), len(p.position[1])],
        });
    }
    let point_index = |field: &str, name: &str| -> Result<usize, ModelError> {
        points.iter().position(|p| p.name == name).ok_or_else(|| {
            c.err(
                field,
                format!("\"{name}\""),
                &one_of(points.iter().map(|p| p.name.as_str())),
            )
        })
    };

    // Legs.
    let mut seen = HashSet::new();
    let mut legs = Vec::new();
    for (k, l) in file.leg.iter().enumerate() {
        let f = |field: &str| format!("leg '{}'.{field}", l.name);
        c.unique(&mut seen, &format!("leg[{k}].name"), &l.name)?;
        let hip = joint_coordinate(&f("hip"), &l.hip)?;
        let knee = joint_coordinate(&f("knee"), &l.knee)?;
        let ankle = joint_coordinate(&f("ankle"), &l.ankle)?;
        let (sh, sk, sa) = (segment_of(hip), segment_of(knee), segment_of(ankle));
        if segments[sk].parent != Some(sh) {
            return Err(c.err(
                &f("knee"),
                format!("\"{}\"", l.knee),
                &format!("a joint whose parent segment is rotated by hip '{}'", l.hip),
            ));
        }
        if segments[sa].parent != Some(sk) {
            return Err(c.err(
                &f("ankle"),
                format!("\"{}\"", l.ankle),
                &format!(
                    "a joint whose parent segment is rotated by knee '{}'",
                    l.knee
                ),
            ));
        }
        let heel = point_index(&f("heel"), &l.heel)?;
        let toe = point_index(&f("toe"), &l.toe)?;
        for (field, name, p) in [("heel", &l.heel, heel), ("toe", &l.toe, toe)] {
            if points[p].segment != sa {
                return Err(c.err(
                    &f(field),
                    format!("\"{name}\""),
                    &format!("a point on the foot segment '{}'", segments[sa].name),
                ));
            }
        }
        if heel == toe {
            return Err(c.err(
                &f("toe"),
                format!("\"{}\"", l.toe),
                "a point other than the heel",
            ));
        }
        legs.push(Leg {
            name: l.name.clone(),
            hip,
            knee,
            ankle,
            heel,
            toe,
            foot: sa,
            prosthesis: segments[sa].prosthesis,
        });
    }

    // Muscles.
    let mut seen = HashSet::new();
    let mut muscles = Vec::new();
    for (k, m) in file.muscle.iter().enumerate() {
        let f = |field: &str| format!("muscle '{}'.{field}", m.name);
        c.unique(&mut seen, &format!("muscle[{k}].name"), &m.name)?;
        let leg = legs.iter().position(|l| l.name == m.leg).ok_or_else(|| {
            c.err(
                &f("leg"),
                format!("\"{}\"", m.leg),
                &one_of(legs.iter().map(|l| l.name.as_str())),
            )
        })?;
        let lg = &legs[leg];
        let own = [lg.hip, lg.knee, lg.ankle];
        if m.moment_arms.is_empty() {
            return Err(c.err(
                &f("moment_arms"),
                "{}",
                "at least one joint = moment arm (m)",
            ));
        }
        let mut arms = vec![0.0; nq];
        for (joint, &d) in &m.moment_arms {
            let field = f(&format!("moment_arms.{joint}"));
            let allowed = one_of(own.iter().map(|&j| coord_names[j].as_str()));
            let j = joint_coordinate(&field, joint).map_err(|_| {
                c.err(
                    &field,
                    format!("\"{joint}\""),
                    &format!("a joint of leg '{}': {allowed}", lg.name),
                )
            })?;
            if !own.contains(&j) {
                return Err(c.err(
                    &field,
                    format!("\"{joint}\""),
                    &format!("a joint of leg '{}': {allowed}", lg.name),
                ));
            }
            c.finite(&field, &[d])?;
            arms[j] = len(d);
        }
        muscles.push(Muscle {
            name: m.name.clone(),
            leg,
            f_iso: units.from_si(Quantity::Force, c.positive(&f("f_iso"), m.f_iso)?),
            v_max: units.from_si(Quantity::Speed, c.positive(&f("v_max"), m.v_max)?),
            k_tendon: units.from_si(Quantity::Stiffness, c.positive(&f("k_tendon"), m.k_tendon)?),
            moment_arms: arms,
        });
    }

    // Actuators.
    let mut actuators = Vec::new();
    for (k, a) in file.actuator.iter().enumerate() {
        let f = |field: &str| format!("actuator '{}'.{field}", a.name);
        c.unique(&mut seen, &format!("actuator[{k}].name"), &a.name)?;
        let coordinate = joint_coordinate(&f("joint"), &a.joint)?;
        let limit = c.positive(&f("torque_limit"), a.torque_limit)?;
        actuators.push(Actuator {
            name: a.name.clone(),
            coordinate,
            torque_limit: units.from_si(Quantity::Torque, limit),
        });
    }

    // Derived tables.
    let ns = segments.len();
    let mut is_ancestor = vec![false; ns * ns];
    for b in 0..ns {
        let mut a = Some(b);
        while let Some(i) = a {
            is_ancestor[i * ns + b] = true;
            a = segments[i].parent;
        }
    }
    let nu = muscles.len() + actuators.len();
    let mut control_map = vec![0.0; nq * nu];
    for (m, muscle) in muscles.iter().enumerate() {
        for j in 0..nq {
            control_map[j * nu + m] = muscle.moment_arms[j];
        }
    }
    for (a, act) in actuators.iter().enumerate() {
        control_map[act.coordinate * nu + muscles.len() + a] = 1.0;
    }
    let mut control_entries = Vec::new();
    for j in 0..nq {
        for u in 0..nu {
            if control_map[j * nu + u] != 0.0 {
                control_entries.push((j, u, control_map[j * nu + u]));
            }
        }
    }
    let mut coordinate_parents = vec![crate::linalg::NO_PARENT, 0];
    for s in &segments {
        coordinate_parents.push(s.parent.map_or(1, |p| segments[p].coordinate));
    }
    let file_mass_inertia = segments.iter().map(|s| (s.mass, s.inertia)).collect();
    Ok(Model {
        origin: origin.to_string(),
        description: file.description,
        gravity: units.from_si(Quantity::Acceleration, units.gravity),
        units,
        segments,
        file_mass_inertia,
        prosthesis_mass_factor: 1.0,
        coordinate_names: coord_names,
        coordinate_limits: limits,
        points,
        muscles,
        actuators,
        legs,
        is_ancestor,
        control_map,
        coordinate_parents,
        control_entries,
    })
}
