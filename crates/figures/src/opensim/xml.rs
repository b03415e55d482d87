//! The XML files of the OpenSim export: the model (`.osim`), the ExternalLoads and the
//! InverseDynamicsTool setup, in OpenSim 4's format (`OpenSimDocument Version="40000"`).

use super::biped::{Biped, Body};
use super::tables::num;
use crate::markup::escape;
use std::fmt::Write;

const HEAD: &str =
    "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n<OpenSimDocument Version=\"40000\">\n";
const TAIL: &str = "</OpenSimDocument>\n";

fn vec3(v: [f64; 2]) -> String {
    format!("{} {} 0", num(v[0]), num(v[1]))
}

fn coordinate(out: &mut String, name: &str) {
    let range = if name == "pelvis_tx" || name == "pelvis_ty" {
        "-1000 1000"
    } else {
        "-6.2831853071795862 6.2831853071795862"
    };
    let _ = write!(
        out,
        "\t\t\t\t\t\t<Coordinate name=\"{name}\">\n\t\t\t\t\t\t\t<default_value>0</default_value>\n\t\t\t\t\t\t\t<range>{range}</range>\n\t\t\t\t\t\t\t<clamped>false</clamped>\n\t\t\t\t\t\t\t<locked>false</locked>\n\t\t\t\t\t\t</Coordinate>\n"
    );
}

fn offset_frame(out: &mut String, name: &str, parent: &str, at: [f64; 2]) {
    let _ = write!(
        out,
        "\t\t\t\t\t\t<PhysicalOffsetFrame name=\"{name}\">\n\t\t\t\t\t\t\t<socket_parent>{parent}</socket_parent>\n\t\t\t\t\t\t\t<translation>{}</translation>\n\t\t\t\t\t\t\t<orientation>0 0 0</orientation>\n\t\t\t\t\t\t</PhysicalOffsetFrame>\n",
        vec3(at)
    );
}

fn body(out: &mut String, b: &Body) {
    let i = num(b.inertia);
    let _ = write!(
        out,
        "\t\t\t\t<Body name=\"{}\">\n\t\t\t\t\t<mass>{}</mass>\n\t\t\t\t\t<mass_center>{}</mass_center>\n\t\t\t\t\t<inertia>{i} {i} {i} 0 0 0</inertia>\n\t\t\t\t</Body>\n",
        b.name,
        num(b.mass),
        vec3(b.com)
    );
}

fn joint(out: &mut String, bodies: &[Body], b: &Body) {
    let (kind, parent_name, parent_path) = match b.parent {
        None => ("PlanarJoint", "ground".to_string(), "/ground".to_string()),
        Some(p) => {
            let n = &bodies[p].name;
            ("PinJoint", n.clone(), format!("/bodyset/{n}"))
        }
    };
    let (pf, cf) = (
        format!("{parent_name}_offset"),
        format!("{}_offset", b.name),
    );
    let _ = write!(
        out,
        "\t\t\t\t<{kind} name=\"{}\">\n\t\t\t\t\t<socket_parent_frame>{pf}</socket_parent_frame>\n\t\t\t\t\t<socket_child_frame>{cf}</socket_child_frame>\n\t\t\t\t\t<coordinates>\n",
        b.joint
    );
    for c in &b.coordinates {
        coordinate(out, c);
    }
    out.push_str("\t\t\t\t\t</coordinates>\n\t\t\t\t\t<frames>\n");
    offset_frame(out, &pf, &parent_path, b.location_in_parent);
    offset_frame(out, &cf, &format!("/bodyset/{}", b.name), [0.0, 0.0]);
    let _ = writeln!(out, "\t\t\t\t\t</frames>\n\t\t\t\t</{kind}>");
}

fn bound(v: f64) -> String {
    if v.is_infinite() {
        if v > 0.0 { "inf" } else { "-inf" }.to_string()
    } else {
        num(v)
    }
}

fn forces(out: &mut String, b: &Biped) {
    out.push_str("\t\t<ForceSet name=\"forceset\">\n\t\t\t<objects>\n");
    for a in &b.actuators {
        let _ = write!(
            out,
            "\t\t\t\t<CoordinateActuator name=\"{}\">\n\t\t\t\t\t<min_control>{}</min_control>\n\t\t\t\t\t<max_control>{}</max_control>\n\t\t\t\t\t<coordinate>{}</coordinate>\n\t\t\t\t\t<optimal_force>{}</optimal_force>\n\t\t\t\t</CoordinateActuator>\n",
            a.name,
            bound(a.control_range[0]),
            bound(a.control_range[1]),
            a.coordinate,
            num(a.optimal_force)
        );
    }
    out.push_str("\t\t\t</objects>\n\t\t\t<groups />\n\t\t</ForceSet>\n");
}

fn markers(out: &mut String, b: &Biped) {
    out.push_str("\t\t<MarkerSet name=\"markerset\">\n\t\t\t<objects>\n");
    for c in &b.contacts {
        let _ = write!(
            out,
            "\t\t\t\t<Marker name=\"{}\">\n\t\t\t\t\t<socket_parent_frame>/bodyset/{}</socket_parent_frame>\n\t\t\t\t\t<location>{}</location>\n\t\t\t\t\t<fixed>true</fixed>\n\t\t\t\t</Marker>\n",
            c.name,
            c.body,
            vec3(c.position)
        );
    }
    out.push_str("\t\t\t</objects>\n\t\t\t<groups />\n\t\t</MarkerSet>\n");
}

/// The model file: bodies, a PlanarJoint to ground (`pelvis_tilt`, `pelvis_tx`,
/// `pelvis_ty`), PinJoints about z, one CoordinateActuator per muscle and joint crossed
/// and one for the prosthesis, and a marker on each contact point.
pub fn model(name: &str, description: &str, b: &Biped) -> String {
    let mut out = String::from(HEAD);
    let _ = write!(
        out,
        "\t<Model name=\"{name}\">\n\t\t<credits>{}</credits>\n\t\t<publications>Handford and Srinivasan, Scientific Reports 6, 19983 (2016)</publications>\n\t\t<length_units>meters</length_units>\n\t\t<force_units>N</force_units>\n\t\t<gravity>0 {} 0</gravity>\n\t\t<Ground name=\"ground\" />\n",
        escape(description),
        num(-b.gravity)
    );
    out.push_str("\t\t<BodySet name=\"bodyset\">\n\t\t\t<objects>\n");
    for body_ in &b.bodies {
        body(&mut out, body_);
    }
    out.push_str("\t\t\t</objects>\n\t\t\t<groups />\n\t\t</BodySet>\n");
    out.push_str("\t\t<JointSet name=\"jointset\">\n\t\t\t<objects>\n");
    for body_ in &b.bodies {
        joint(&mut out, &b.bodies, body_);
    }
    out.push_str("\t\t\t</objects>\n\t\t\t<groups />\n\t\t</JointSet>\n");
    forces(&mut out, b);
    markers(&mut out, b);
    out.push_str("\t</Model>\n");
    out.push_str(TAIL);
    out
}

/// The ExternalLoads: one ExternalForce per contact point, force and point in ground,
/// read from `datafile` (a path relative to this file).
pub fn external_loads(b: &Biped, datafile: &str) -> String {
    let mut out = String::from(HEAD);
    out.push_str("\t<ExternalLoads name=\"external_loads\">\n\t\t<objects>\n");
    for c in &b.contacts {
        let p = &c.name;
        let _ = write!(
            out,
            "\t\t\t<ExternalForce name=\"{p}\">\n\t\t\t\t<applied_to_body>{}</applied_to_body>\n\t\t\t\t<force_expressed_in_body>ground</force_expressed_in_body>\n\t\t\t\t<point_expressed_in_body>ground</point_expressed_in_body>\n\t\t\t\t<force_identifier>{p}_ground_force_v</force_identifier>\n\t\t\t\t<point_identifier>{p}_ground_force_p</point_identifier>\n\t\t\t\t<torque_identifier>{p}_ground_torque_</torque_identifier>\n\t\t\t\t<data_source_name>{datafile}</data_source_name>\n\t\t\t</ExternalForce>\n",
            c.body
        );
    }
    let _ = write!(
        out,
        "\t\t</objects>\n\t\t<groups />\n\t\t<datafile>{datafile}</datafile>\n\t</ExternalLoads>\n"
    );
    out.push_str(TAIL);
    out
}

/// File names the InverseDynamicsTool setup refers to (relative to the setup file).
#[derive(Clone, Debug)]
pub struct SetupFiles<'a> {
    /// The model.
    pub model: &'a str,
    /// The coordinates.
    pub motion: &'a str,
    /// The ExternalLoads.
    pub external_loads: &'a str,
    /// Where the tool writes its generalised forces.
    pub output: &'a str,
}

/// The InverseDynamicsTool setup: the whole motion, every model force (the actuators)
/// excluded, the ground forces applied, no filtering.
pub fn setup_id(b: &Biped, files: &SetupFiles, time_range: [f64; 2]) -> String {
    let excluded: Vec<&str> = b.actuators.iter().map(|a| a.name.as_str()).collect();
    let mut out = String::from(HEAD);
    let _ = write!(
        out,
        "\t<InverseDynamicsTool name=\"gaitopt\">\n\t\t<results_directory>.</results_directory>\n\t\t<model_file>{}</model_file>\n\t\t<time_range>{} {}</time_range>\n\t\t<forces_to_exclude>{}</forces_to_exclude>\n\t\t<external_loads_file>{}</external_loads_file>\n\t\t<coordinates_file>{}</coordinates_file>\n\t\t<lowpass_cutoff_frequency_for_coordinates>-1</lowpass_cutoff_frequency_for_coordinates>\n\t\t<output_gen_force_file>{}</output_gen_force_file>\n\t\t<joints_to_report_body_forces />\n\t\t<output_body_forces_file>Unassigned</output_body_forces_file>\n\t</InverseDynamicsTool>\n",
        files.model,
        num(time_range[0]),
        num(time_range[1]),
        excluded.join(" "),
        files.external_loads,
        files.motion,
        files.output
    );
    out.push_str(TAIL);
    out
}
