use super::series::*;
use super::*;
use std::path::{Path, PathBuf};

/// A default-case solution at full precision (the OpenSim export's fixture: 240 samples).
fn fixture_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../cli/tests/golden/opensim-amputee.json")
}

fn doc() -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(fixture_path()).unwrap()).unwrap()
}

fn parse(doc: &serde_json::Value) -> Solution {
    Solution::parse(&doc.to_string(), Path::new("s.json")).unwrap()
}

fn leg(s: &Solution, name: &str) -> usize {
    s.legs.iter().position(|l| l == name).unwrap()
}

#[test]
fn the_shaded_stance_of_each_leg_adds_up_to_its_duty_factor() {
    let s = parse(&doc());
    for (k, name) in s.legs.iter().enumerate() {
        let shaded: f64 = stance(&s, k).iter().map(|(a, b)| b - a).sum::<f64>() / 100.0;
        let duty = s.summary.duty_factor[name];
        assert!(
            (shaded - duty).abs() < 1e-9,
            "{name}: {shaded} against {duty}"
        );
    }
    // the first phase (H00T) has the biological heel and the prosthetic toe down
    assert_eq!(stance(&s, leg(&s, "bio"))[0].0, 0.0);
    assert_eq!(stance(&s, leg(&s, "pros"))[0].0, 0.0);
}

#[test]
fn the_prosthetic_ankle_power_integrates_to_the_motor_work_the_solver_recorded() {
    let s = parse(&doc());
    let p = joint_power(&s, leg(&s, "pros"), "ankle").unwrap();
    let t = s.summary.stride_time;
    let pos = integral(&p, t, |v| v.max(0.0));
    let neg = integral(&p, t, |v| (-v).max(0.0));
    let want = &s.summary.prosthesis;
    assert!(
        (pos - want.positive_work).abs() < 1e-9 * want.positive_work.max(1.0),
        "{pos} against {}",
        want.positive_work
    );
    assert!(
        (neg - want.negative_work).abs() < 1e-9 * want.negative_work.max(1.0),
        "{neg} against {}",
        want.negative_work
    );
}

#[test]
fn a_joint_moment_is_the_legs_muscle_forces_times_their_moment_arms_plus_the_motor() {
    let d = doc();
    let s = parse(&d);
    let i = 37;
    // by hand from the JSON: every muscle of the leg with its knee moment arm
    let knee: f64 = d["muscles"]
        .as_array()
        .unwrap()
        .iter()
        .enumerate()
        .filter(|(_, m)| m["leg"] == "bio")
        .map(|(k, m)| {
            m["moment_arm"]["knee"].as_f64().unwrap()
                * d["samples"]["muscle_force"][i][k].as_f64().unwrap()
        })
        .sum();
    let got = joint_moment(&s, leg(&s, "bio"), "knee").unwrap().points[i].1;
    assert!((got - knee).abs() < 1e-14, "{got} against {knee}");
    // the prosthetic ankle has no muscle: its moment is the motor's torque
    let motor = d["samples"]["prosthesis_torque"][i].as_f64().unwrap();
    let ankle = joint_moment(&s, leg(&s, "pros"), "ankle").unwrap().points[i].1;
    assert_eq!(ankle, motor);
    assert!(motor != 0.0);
}

#[test]
fn a_legs_ground_force_is_the_sum_of_its_heel_and_toe() {
    let d = doc();
    let s = parse(&d);
    let f = ground_force(&s, leg(&s, "bio"), 1).unwrap();
    for (i, &(_, fy)) in f.points.iter().enumerate() {
        let heel = d["samples"]["contact_force"]["heel_bio"][i][1]
            .as_f64()
            .unwrap();
        let toe = d["samples"]["contact_force"]["toe_bio"][i][1]
            .as_f64()
            .unwrap();
        assert_eq!(fy, heel + toe);
    }
    // a stance leg carries weight: the peak vertical force is near or above body weight
    let peak = f.points.iter().map(|p| p.1).fold(0.0, f64::max);
    assert!(peak > 0.8, "peak vertical force {peak} body weights");
}

#[test]
fn muscles_pair_up_across_the_legs_by_kind() {
    let s = parse(&doc());
    let kinds = muscle_kinds(&s);
    assert_eq!(kinds.len(), 8, "{kinds:?}");
    assert_eq!(kinds[0], "iliopsoas");
    let bio = leg(&s, "bio");
    let pros = leg(&s, "pros");
    assert!(muscle(&s, pros, "vasti", false).is_some());
    assert!(
        muscle(&s, pros, "soleus", false).is_none(),
        "the prosthetic leg has no soleus"
    );
    let a = muscle(&s, bio, "soleus", true).unwrap();
    assert!(a.points.iter().all(|p| (0.0..=1.0 + 1e-9).contains(&p.1)));
}

#[test]
fn every_part_draws_its_panels_and_the_whole_figure_all_of_them() {
    let s = parse(&doc());
    let count = |p| KineticsFigure::new(&s, p, "k").panels();
    assert_eq!(count(KineticsPart::GroundForces), 2);
    assert_eq!(count(KineticsPart::Moments), 6);
    assert_eq!(count(KineticsPart::Muscles), 16);
    assert_eq!(count(KineticsPart::Clearance), 2);
    assert_eq!(count(KineticsPart::All), 26);
    let fig = KineticsFigure::new(&s, KineticsPart::All, "kinetics");
    let svg = crate::to_svg(&fig).unwrap();
    for caption in [
        "ground reaction force, vertical",
        "knee power",
        "soleus, activation",
        "toe height",
    ] {
        assert!(svg.contains(caption), "{caption} missing");
    }
    assert!(
        fig.notes.iter().any(|n| n.contains("toe_pros in 0T00")),
        "{:?}",
        fig.notes
    );
}

#[test]
fn a_file_without_muscles_draws_forces_and_heights_and_says_what_is_missing() {
    let mut d = doc();
    d["muscles"] = serde_json::json!([]);
    let s = parse(&d);
    let fig = KineticsFigure::new(&s, KineticsPart::All, "kinetics");
    assert_eq!(fig.panels(), 4);
    assert!(fig.notes.iter().any(|n| n.contains("no joint moments")));
    assert!(fig.notes.iter().any(|n| n.contains("No muscles")));
}

#[test]
fn an_unconverged_solution_says_so_in_the_title() {
    let mut d = doc();
    d["status"]["converged"] = serde_json::json!(false);
    d["status"]["solver_status"] = serde_json::json!("Maximum_Iterations_Exceeded");
    let s = parse(&d);
    let fig = KineticsFigure::new(&s, KineticsPart::GroundForces, "grf");
    assert!(
        fig.title()
            .contains("NOT CONVERGED: Maximum_Iterations_Exceeded"),
        "{}",
        fig.title()
    );
}
