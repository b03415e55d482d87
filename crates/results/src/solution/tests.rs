use super::*;

#[test]
fn the_paper_subjects_power_unit_is_about_30_w_per_kg() {
    let u = Units::PAPER_SUBJECT;
    assert!((u.power_w_per_kg() - 30.01).abs() < 0.01);
    assert!((u.time_s() - 0.3118).abs() < 1e-3);
    assert_eq!(u.missing_field(), None);
}

#[test]
fn units_without_a_field_read_nan_there_and_name_it() {
    let u: Units = serde_json::from_str(r#"{"mass_kg": 70, "gravity_m_s2": 9.81}"#).unwrap();
    assert!(u.length_m.is_nan());
    assert_eq!(u.missing_field(), Some("length_m"));
    assert_eq!(Units::default().missing_field(), Some("mass_kg"));
}

#[test]
fn a_refined_solutions_sub_steps_are_read_from_its_problem() {
    let mut doc = SolutionFile {
        problem: serde_json::json!({ "substeps": 8 }),
        ..Default::default()
    };
    assert_eq!(
        doc.refined_substeps(),
        None,
        "not refined: the problem's own"
    );
    doc.problem["refined_from"] = serde_json::json!({ "substeps": 4, "clearance_per_substep": 4 });
    assert_eq!(doc.refined_substeps(), Some(8));
    doc.problem["refined_from"] = serde_json::Value::Null;
    assert_eq!(doc.refined_substeps(), None);
}
