//! Swing clearance of each foot, measured on a fine re-integration of a solution: the
//! lowest height of any heel or toe while it is out of contact (negative = through the
//! floor), and the minimum toe clearance of mid-swing.
//!
//! The constraint rows hold the swing points at or above the ground at the nodes and at
//! the integrator's sub-step boundaries; this looks between those samples, so
//! `gaitopt verify` can fail a foot that dips through the floor where no row looks.
//!
//! Minimum toe clearance (MTC) follows its use in gait analysis: the lowest toe height
//! between the toe's first peak after toe-off and the heel strike that ends the swing
//! (the swing is the part of the stride in which neither the heel nor the toe of that
//! foot is in contact). A swing whose toe rises monotonically to a single peak and then
//! falls has no interior minimum; its MTC is then the toe height at heel strike.

use gaitopt_model::point_state;
use gaitopt_transcription::integrate::{Integrator, Sample, SegmentInput, SegmentResult};
use gaitopt_transcription::GaitProblem;

/// Sub-steps of the fine re-integration, as a multiple of the solve's (the summary's
/// clearance and `gaitopt verify` use the same).
pub const FINE_REFINE: usize = 16;

/// One foot's clearance (non-dimensional lengths).
#[derive(Clone, Debug, PartialEq)]
pub struct FootClearance {
    /// Leg name.
    pub leg: String,
    /// Lowest height of the foot's heel or toe while that point is out of contact.
    pub lowest: f64,
    /// Where it occurs: the point's name and the phase's name.
    pub lowest_at: (String, String),
    /// Minimum toe clearance of mid-swing (`None` when the foot has no swing).
    pub mid_swing_toe: Option<f64>,
}

/// Re-integrates `z` with `substeps` RK4 steps per segment and measures each foot's
/// clearance at every step boundary.
pub fn swing_clearance(
    problem: &GaitProblem,
    z: &[f64],
    substeps: usize,
) -> Result<Vec<FootClearance>, String> {
    let layout = problem.layout();
    let model = &problem.model;
    let nq = model.nq();
    let mut integ = Integrator::new(problem);
    let legs = model.legs();
    let mut out: Vec<FootClearance> = legs
        .iter()
        .map(|l| FootClearance {
            leg: l.name.clone(),
            lowest: f64::INFINITY,
            lowest_at: (String::new(), String::new()),
            mid_swing_toe: None,
        })
        .collect();
    // per leg, the toe height at every sample of the stride and whether the foot swings
    let mut toe_track: Vec<Vec<(f64, bool)>> = vec![Vec::new(); legs.len()];
    for node in layout.all_nodes() {
        let phase = &problem.phases[node.phase];
        let seg = SegmentInput::at(problem, z, node);
        let mut rec: Vec<Sample> = Vec::new();
        let mut res = SegmentResult::default();
        integ
            .values(problem, &seg, substeps, Some(&mut rec), &mut res)
            .map_err(|e| format!("phase {} segment {}: {e}", node.phase, node.seg))?;
        for s in &rec {
            let q = &s.x[..nq];
            let zero = vec![0.0; nq];
            for (k, leg) in legs.iter().enumerate() {
                let mut swinging = true;
                for point in [leg.heel, leg.toe] {
                    if phase.contacts.contains(point) {
                        swinging = false;
                        continue;
                    }
                    let y = point_state(model, q, &zero, point)[1];
                    if y < out[k].lowest {
                        out[k].lowest = y;
                        out[k].lowest_at = (model.points()[point].name.clone(), phase.name.clone());
                    }
                }
                let toe = point_state(model, q, &zero, leg.toe)[1];
                toe_track[k].push((toe, swinging));
            }
        }
    }
    for (k, track) in toe_track.iter().enumerate() {
        out[k].mid_swing_toe = mid_swing_minimum(track);
    }
    Ok(out)
}

/// The MTC of a cyclic toe-height track with swing flags: the lowest height after the
/// first peak of the (longest) swing, up to its end.
fn mid_swing_minimum(track: &[(f64, bool)]) -> Option<f64> {
    let n = track.len();
    // a swing starts where the previous sample (cyclically) is not in swing
    let start = (0..n).find(|&i| track[i].1 && !track[(i + n - 1) % n].1)?;
    let swing: Vec<f64> = (0..n)
        .map(|k| track[(start + k) % n])
        .take_while(|s| s.1)
        .map(|s| s.0)
        .collect();
    let peak = (1..swing.len())
        .find(|&i| swing[i] < swing[i - 1])
        .map_or(swing.len() - 1, |i| i - 1);
    swing[peak..].iter().copied().reduce(f64::min)
}

#[cfg(test)]
mod tests {
    use super::mid_swing_minimum;

    fn track(heights: &[f64]) -> Vec<(f64, bool)> {
        let mut t = vec![(0.0, false), (0.0, false)];
        t.extend(heights.iter().map(|&h| (h, true)));
        t.push((0.0, false));
        t
    }

    #[test]
    fn mid_swing_minimum_is_the_dip_after_the_first_peak() {
        // toe-off, peak 0.05, dip to 0.012, rise to 0.03, down to heel strike at 0.02
        let t = track(&[0.0, 0.03, 0.05, 0.03, 0.012, 0.02, 0.03, 0.02]);
        assert_eq!(mid_swing_minimum(&t), Some(0.012));
    }

    #[test]
    fn a_single_peak_gives_the_height_at_heel_strike() {
        let t = track(&[0.0, 0.02, 0.04, 0.03, 0.025]);
        assert_eq!(mid_swing_minimum(&t), Some(0.025));
    }

    #[test]
    fn a_swing_across_the_stride_end_is_one_swing() {
        // the swing wraps: its end is at the start of the track
        let mut t = vec![(0.03, true), (0.01, true), (0.02, true), (0.0, false)];
        t.extend([(0.0, false), (0.0, true), (0.06, true), (0.04, true)]);
        assert_eq!(mid_swing_minimum(&t), Some(0.01));
    }

    #[test]
    fn no_swing_no_clearance() {
        assert_eq!(mid_swing_minimum(&[(0.0, false), (0.0, false)]), None);
    }
}
