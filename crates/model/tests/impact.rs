//! The inelastic impact map stops the new contact points, dissipates energy and
//! conserves what it must.

mod common;

use common::{amputee, random_state, rng};
use gaitopt_model::{
    angular_momentum_about, impact, kinetic_energy, linear_momentum, point_position, point_state,
    Axis, ContactSet, Data,
};

#[test]
fn impact_stops_new_contact_rows_and_dissipates_energy() {
    let model = amputee();
    let mut data = Data::new(&model);
    let mut r = rng(31);
    for phase in ["H00T", "HT0T", "0TH0", "0THT", "HTHT"] {
        let set = ContactSet::from_phase_name(&model, phase).unwrap();
        for _ in 0..10 {
            let (q, qd) = random_state(&model, &mut r);
            impact(&model, &mut data, &q, &qd, &set).unwrap();
            let qp = data.qd_plus.clone();
            for row in set.rows() {
                let s = point_state(&model, &q, &qp, row.point);
                let v = if row.axis == Axis::X { s[2] } else { s[3] };
                assert!(v.abs() < 1e-12, "{phase}: row velocity {v}");
            }
            let (e0, e1) = (
                kinetic_energy(&model, &q, &qd),
                kinetic_energy(&model, &q, &qp),
            );
            assert!(e1 <= e0 + 1e-14, "{phase}: energy grew {e0} -> {e1}");
            assert!(e1 < e0 - 1e-6, "{phase}: nothing dissipated");
            // Impulses are the momentum jump (x) and the momentum jump (y): sum Lambda = dp.
            let (p0, p1) = (
                linear_momentum(&model, &q, &qd),
                linear_momentum(&model, &q, &qp),
            );
            let (mut lx, mut ly) = (0.0, 0.0);
            for (row, l) in set.rows().iter().zip(&data.impulses) {
                match row.axis {
                    Axis::X => lx += l,
                    Axis::Y => ly += l,
                }
            }
            assert!((p1[0] - p0[0] - lx).abs() < 1e-12 && (p1[1] - p0[1] - ly).abs() < 1e-12);
            // Applying the map again changes nothing.
            impact(&model, &mut data, &q, &qp, &set).unwrap();
            for (a, b) in data.qd_plus.iter().zip(&qp) {
                assert!((a - b).abs() < 1e-12);
            }
            assert!(data.impulses.iter().all(|l| l.abs() < 1e-12));
        }
    }
}

#[test]
fn single_point_impact_conserves_angular_momentum_about_that_point() {
    let model = amputee();
    let mut data = Data::new(&model);
    let mut r = rng(32);
    for phase in ["H000", "000T", "0T00", "00H0"] {
        let set = ContactSet::from_phase_name(&model, phase).unwrap();
        assert_eq!(set.points().len(), 1);
        let p = set.points()[0];
        for _ in 0..10 {
            let (q, qd) = random_state(&model, &mut r);
            impact(&model, &mut data, &q, &qd, &set).unwrap();
            let c = point_position(&model, &q, p);
            let h0 = angular_momentum_about(&model, &q, &qd, c);
            let h1 = angular_momentum_about(&model, &q, &data.qd_plus, c);
            assert!((h1 - h0).abs() < 1e-12, "{phase}: {h0} -> {h1}");
            // ...but not about another point (the impulse has a moment there).
            let hip = model.point_index("hip").unwrap();
            let o = point_position(&model, &q, hip);
            let g0 = angular_momentum_about(&model, &q, &qd, o);
            let g1 = angular_momentum_about(&model, &q, &data.qd_plus, o);
            assert!((g1 - g0).abs() > 1e-6);
        }
    }
}

#[test]
fn empty_contact_set_leaves_velocities_unchanged() {
    let model = amputee();
    let mut data = Data::new(&model);
    let (q, qd) = random_state(&model, &mut rng(33));
    impact(&model, &mut data, &q, &qd, &ContactSet::none()).unwrap();
    assert_eq!(data.qd_plus, qd);
    assert!(data.impulses.is_empty());
}

/// The part of `b` not along `a`, relative to `|b|`.
fn off_parallel(a: &[f64], b: &[f64]) -> f64 {
    let dot = |u: &[f64], v: &[f64]| u.iter().zip(v).map(|(x, y)| x * y).sum::<f64>();
    let k = dot(a, b) / dot(a, a);
    let rest: Vec<f64> = b.iter().zip(a).map(|(y, x)| y - k * x).collect();
    dot(&rest, &rest).sqrt() / dot(b, b).sqrt()
}

#[test]
fn a_toe_landing_scales_one_impulse_pattern_by_the_approach_speed() {
    // The points already on the ground arrive at rest, so the impulses of a collision
    // that adds one normal row (a toe, foot flat) are that toe's approach speed times a
    // pattern of the posture alone: at a soft landing they all vanish together with
    // parallel gradients (why the NLP's impulse rows stop just below zero). A heel
    // strike adds two rows (heel x and y): its impulses span two directions.
    let model = amputee();
    let mut data = Data::new(&model);
    let mut r = rng(47);
    for (before, after, parallel) in [("H00T", "HT0T", true), ("0T00", "0TH0", false)] {
        let old = ContactSet::from_phase_name(&model, before).unwrap();
        let new = ContactSet::from_phase_name(&model, after).unwrap();
        let (q, _) = random_state(&model, &mut r);
        let mut patterns = Vec::new();
        for _ in 0..2 {
            let (_, qd) = random_state(&model, &mut r);
            // a velocity at which the old contact set is at rest
            impact(&model, &mut data, &q, &qd, &old).unwrap();
            let at_rest = data.qd_plus.clone();
            impact(&model, &mut data, &q, &at_rest, &new).unwrap();
            patterns.push(data.impulses.clone());
        }
        let off = off_parallel(&patterns[0], &patterns[1]);
        if parallel {
            assert!(off < 1e-9, "{before} -> {after}: {off}");
        } else {
            assert!(off > 1e-3, "{before} -> {after}: {off}");
        }
    }
}
