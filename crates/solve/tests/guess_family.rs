//! The family of built-in guesses on the paper's problem (reduced sizes): every member is
//! a valid start, its parameters are honoured, and the default member is the original
//! guess bit for bit.

mod legacy_guess;

use gaitopt_model::point_position;
use gaitopt_transcription::guess::{guess_from, initial_guess, GuessParams};
use gaitopt_transcription::{GaitNlp, GaitProblem, Node};
use std::path::Path;

fn problem(sets: &[&str]) -> GaitProblem {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/paper/amputee.toml");
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    gaitopt_solve::load(&path, &sets)
        .unwrap()
        .problem()
        .unwrap()
}

/// Duty factor of each leg and stride time from the phase durations of `z`.
fn timing(p: &GaitProblem, z: &[f64]) -> (Vec<f64>, f64) {
    let layout = p.layout();
    let d: Vec<f64> = (0..layout.phases).map(|k| z[layout.duration(k)]).collect();
    let t: f64 = d.iter().sum();
    let duty = p
        .model
        .legs()
        .iter()
        .map(|leg| {
            p.phases
                .iter()
                .zip(&d)
                .filter(|(ph, _)| ph.contacts.contains(leg.heel) || ph.contacts.contains(leg.toe))
                .map(|(_, d)| d)
                .sum::<f64>()
                / t
        })
        .collect();
    (duty, t)
}

#[test]
fn the_default_member_is_the_original_guess_bit_for_bit() {
    for segments in ["segments=2", "segments=6"] {
        for speed in ["speed=1.3", "speed=0.9"] {
            let p = problem(&[segments, speed]);
            let layout = p.layout();
            let old = legacy_guess::initial_guess(&p, &layout);
            let new = initial_guess(&p, &layout);
            assert_eq!(old.len(), new.len());
            let differ = old
                .iter()
                .zip(&new)
                .filter(|(a, b)| a.to_bits() != b.to_bits())
                .count();
            assert_eq!(differ, 0, "{segments} {speed}: {differ} entries differ");
            assert_eq!(guess_from(&p, &layout, &GuessParams::member(0)), new);
        }
    }
}

#[test]
fn every_member_is_a_valid_start_inside_the_bounds() {
    let p = problem(&["segments=2", "substeps=1"]);
    let layout = p.layout();
    let z0 = initial_guess(&p, &layout);
    let mut nlp = GaitNlp::new(p.clone(), z0).unwrap();
    let (lo, hi) = {
        let (lo, hi) = nlp.variable_bounds();
        (lo.to_vec(), hi.to_vec())
    };
    for k in 0..24 {
        let params = GuessParams::member(k);
        let z = guess_from(&p, &layout, &params);
        assert_eq!(z.len(), layout.len());
        for (i, v) in z.iter().enumerate() {
            assert!(
                v.is_finite() && *v >= lo[i] && *v <= hi[i],
                "member {k} ({params:?}): entry {i} = {v} outside [{}, {}]",
                lo[i],
                hi[i]
            );
        }
        nlp.evaluate(&z, true)
            .unwrap_or_else(|e| panic!("member {k}: {e}"));
        assert!(nlp.objective_value().is_finite(), "member {k}");
        assert!(nlp.violation().0.is_finite(), "member {k}");
        // a fresh NLP builds at every member too
        GaitNlp::new(p.clone(), z).unwrap();
    }
}

#[test]
fn duty_factors_stride_time_and_lean_are_honoured() {
    for speed in ["speed=1.3", "speed=1.0"] {
        let p = problem(&["segments=2", "substeps=1", speed]);
        let layout = p.layout();
        for k in [0, 1, 2, 3, 5, 8, 13, 21] {
            let params = GuessParams::member(k);
            let z = guess_from(&p, &layout, &params);
            let (duty, t) = timing(&p, &z);
            let want_t = params.stride_time * (0.425 / p.speed).sqrt();
            assert!(
                (t - want_t).abs() < 1e-12 * want_t,
                "member {k}: {t} vs {want_t}"
            );
            assert_eq!(duty.len(), 2);
            for (leg, (got, want)) in duty.iter().zip(params.duty).enumerate() {
                assert!(
                    (got - want).abs() < 1e-12,
                    "member {k} leg {leg}: {got} vs {want}"
                );
            }
            let (lo, hi) = p.duration_bounds;
            for ph in 0..layout.phases {
                let d = z[layout.duration(ph)];
                assert!(d > lo && d < hi, "member {k}: phase {ph} lasts {d}");
            }
            for node in layout.all_nodes() {
                let trunk = z[layout.state(node).start + 2];
                assert!(
                    (trunk + params.lean).abs() < 1e-12,
                    "member {k}: trunk {trunk}"
                );
            }
        }
    }
}

/// Hip height at mid-stance is `stance_height` leg lengths above the flat-foot ankle, and
/// a higher stance height straightens the stance knee there; up to 0.93 the hip height is
/// constant, above it the hip vaults (lower in double support).
#[test]
fn the_stance_height_sets_hip_height_and_knee_posture() {
    let p = problem(&["segments=6", "substeps=1"]);
    let layout = p.layout();
    let m = &p.model;
    let q0 = vec![0.0; m.nq()];
    let y = |name: &str| point_position(m, &q0, m.point_index(name).unwrap())[1];
    let leg_length = y("hip") - y("ankle_bio");
    let ankle_h = y("ankle_bio") - y("heel_bio");
    let knee = m.legs()[0].knee;
    let at = |rho: f64| {
        let params = GuessParams {
            stance_height: rho,
            ..GuessParams::default()
        };
        let z = guess_from(&p, &layout, &params);
        let nodes: Vec<Node> = layout.all_nodes().collect();
        let hip: Vec<f64> = nodes
            .iter()
            .map(|n| z[layout.state(*n).start + 1])
            .collect();
        // the node where the hip is highest during the first leg's single stance (phases
        // HT00 and 0T00)
        let (i, top) = nodes
            .iter()
            .enumerate()
            .filter(|(_, n)| n.phase == 2 || n.phase == 3)
            .map(|(i, _)| (i, hip[i]))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        let low = hip.iter().copied().fold(f64::INFINITY, f64::min);
        (top, low, z[layout.state(nodes[i]).start + knee])
    };
    for rho in [0.90, 0.93, 0.96, 0.98] {
        let (top, low, _) = at(rho);
        let want = ankle_h + rho * leg_length;
        assert!(
            (top - want).abs() < 2e-3,
            "rho {rho}: hip {top}, want {want}"
        );
        if rho <= 0.93 {
            assert!(
                (top - low).abs() < 1e-12,
                "rho {rho}: hip moves {low}..{top}"
            );
        } else {
            assert!(top - low > 0.01, "rho {rho}: no vault ({low}..{top})");
        }
    }
    let (_, _, bent) = at(0.90);
    let (_, _, straight) = at(0.98);
    // knee flexion is negative
    assert!(bent < -0.5, "bent knee {bent}");
    assert!(
        straight.abs() < 0.5 * bent.abs(),
        "knee {straight} vs {bent}"
    );
}

#[test]
fn draws_are_deterministic_and_cover_the_box() {
    let a: Vec<GuessParams> = (1..=64).map(GuessParams::member).collect();
    let b: Vec<GuessParams> = (1..=64).map(GuessParams::member).collect();
    assert_eq!(a, b);
    let values = |p: &GuessParams| [p.stride_time, p.stance_height, p.duty[0], p.duty[1], p.lean];
    for (dim, (lo, hi)) in GuessParams::BOX.iter().enumerate() {
        let v: Vec<f64> = a.iter().map(|p| values(p)[dim]).collect();
        let min = v.iter().copied().fold(f64::INFINITY, f64::min);
        let max = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let span = hi - lo;
        assert!(
            min < lo + 0.1 * span && max > hi - 0.1 * span,
            "dim {dim}: {min}..{max}"
        );
        // every half of the range holds a fair share of the draws
        let below = v.iter().filter(|x| **x < lo + 0.5 * span).count();
        assert!(
            (16..=48).contains(&below),
            "dim {dim}: {below} of 64 in the lower half"
        );
    }
    // strongly asymmetric both ways
    assert!(a.iter().any(|p| p.duty[0] - p.duty[1] > 0.12));
    assert!(a.iter().any(|p| p.duty[1] - p.duty[0] > 0.12));
}

/// `strategy.screen_tendon = "rigid"` screens on the rigid-tendon problem: a start screened
/// that way ends where the same start of the rigid-tendon problem ends (same point, same
/// objective), and not where the elastic problem's screening ends.
#[test]
fn the_screening_tendon_is_the_rigid_one_when_asked() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/paper/amputee.toml");
    let screen = |sets: &[&str]| {
        let mut all = vec!["segments=2", "substeps=2", "strategy.screen_max_iter=6"];
        all.extend_from_slice(sets);
        let sets: Vec<String> = all.iter().map(|s| s.to_string()).collect();
        let config = gaitopt_solve::load(&path, &sets).unwrap();
        let problem = config.problem().unwrap();
        let mut quiet = gaitopt_solve::run::Quiet;
        let s = gaitopt_solve::search::screen(&config, &problem, &[1], &mut quiet).unwrap();
        (s[0].result.objective, s[0].result.x.clone())
    };
    let homotopy = screen(&["strategy.screen_tendon=\"rigid\""]);
    let rigid = screen(&["tendon=\"rigid\""]);
    let elastic = screen(&[]);
    assert!(homotopy.0.is_finite(), "{homotopy:?}");
    assert_eq!(homotopy, rigid);
    let moved = homotopy
        .1
        .iter()
        .zip(&elastic.1)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(
        moved > 1e-6 && (homotopy.0 - elastic.0).abs() > 1e-6 * elastic.0.abs(),
        "screened the same as the elastic problem: {} against {}, largest difference {moved:e}",
        homotopy.0,
        elastic.0
    );
}
