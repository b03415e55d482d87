//! The prosthesis drive's limits (`prosthesis.limits`) on the fine integration. The
//! problem imposes them at its samples only (the speed and torque-speed rows at the nodes
//! and RK4 sub-step boundaries, the peak and power rows at the nodes), so between them a
//! solution may pass a limit; `verify` reports how far (it is not one of the checks).

use gaitopt_transcription::integrate::Sample;
use gaitopt_transcription::{DriveLimits, GaitProblem};

/// The largest value of one drive limit's measure over the fine integration, as a
/// fraction of the limit (above 1: past it).
#[derive(Clone, Debug, PartialEq)]
pub struct DriveExcursion {
    /// `speed`, `power`, `peak torque` or `torque-speed line`.
    pub limit: &'static str,
    /// The largest `|measure| / limit`.
    pub fraction: f64,
    /// The phase where it is largest.
    pub phase: String,
}

/// The largest fraction of each set limit seen so far.
pub(super) struct DriveCheck {
    limits: DriveLimits,
    /// The torque control's index and the ankle rate's index in the state.
    at: Option<(usize, usize)>,
    worst: Vec<DriveExcursion>,
}

impl DriveCheck {
    pub(super) fn new(problem: &GaitProblem) -> Self {
        let at = problem.model.actuators().first().map(|a| {
            (
                problem.model.muscles().len(),
                problem.model.nq() + a.coordinate,
            )
        });
        let d = problem.drive;
        let worst = d
            .measures(0.0, 0.0)
            .map(|(limit, _)| DriveExcursion {
                limit,
                fraction: 0.0,
                phase: String::new(),
            })
            .collect();
        Self {
            limits: d,
            at,
            worst,
        }
    }

    /// Takes in the samples of one segment of phase `phase`.
    pub(super) fn add(&mut self, samples: &[Sample], phase: &str) {
        let Some((iu, iw)) = self.at else {
            return;
        };
        let d = self.limits;
        for s in samples {
            let (tau, w) = (s.u[iu], s.x[iw]);
            for (e, (_, m)) in self.worst.iter_mut().zip(d.measures(tau, w)) {
                if m.abs() > e.fraction {
                    e.fraction = m.abs();
                    e.phase = phase.to_string();
                }
            }
        }
    }

    /// Every set limit with the largest fraction of it, largest first.
    pub(super) fn report(mut self) -> Vec<DriveExcursion> {
        self.worst.sort_by(|a, b| b.fraction.total_cmp(&a.fraction));
        self.worst
    }
}
