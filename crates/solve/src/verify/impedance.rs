//! The impedance prosthesis's law on the fine integration. The problem makes the torque
//! equal to the law at the nodes and interpolates it between them, so between the nodes
//! the torque applied differs from the continuous law at the state the foot is in;
//! `verify` reports how much (it is not one of the checks).

use gaitopt_transcription::impedance::ImpedanceLaw;
use gaitopt_transcription::integrate::Sample;
use gaitopt_transcription::GaitProblem;

/// The continuous law's torque minus the applied torque over the fine integration, N m.
#[derive(Clone, Debug, PartialEq)]
pub struct LawMismatch {
    /// Time-weighted RMS over the stride.
    pub rms_nm: f64,
    /// Largest absolute difference.
    pub max_nm: f64,
    /// The phase where it is largest.
    pub phase: String,
}

/// The running sums of [`LawMismatch`] (inactive without an impedance prosthesis).
pub(super) struct LawCheck {
    law: Option<ImpedanceLaw>,
    params: Vec<[f64; 3]>,
    nq: usize,
    torque_nm: f64,
    sum: f64,
    span: f64,
    worst: (f64, String),
}

impl LawCheck {
    pub(super) fn new(problem: &GaitProblem, z: &[f64]) -> Self {
        let law = ImpedanceLaw::of(problem);
        let layout = problem.layout();
        let params = law.as_ref().map_or(Vec::new(), |l| {
            (0..l.phases()).map(|k| l.params(&layout, z, k)).collect()
        });
        Self {
            law,
            params,
            nq: problem.model.nq(),
            torque_nm: problem.model.units().torque(),
            sum: 0.0,
            span: 0.0,
            worst: (0.0, String::new()),
        }
    }

    /// Takes in the samples of one segment of phase `phase` (index `p`, name `name`).
    pub(super) fn add(&mut self, samples: &[Sample], p: usize, name: &str) {
        let Some(law) = &self.law else {
            return;
        };
        let params = self.params[law.group[p]];
        let (c, nq) = (law.coordinate, self.nq);
        let diff =
            |s: &Sample| ImpedanceLaw::torque(params, s.x[c], s.x[nq + c]) - s.u[law.control];
        for w in samples.windows(2) {
            let (d0, d1) = (diff(&w[0]), diff(&w[1]));
            let h = w[1].t - w[0].t;
            self.sum += 0.5 * h * (d0 * d0 + d1 * d1);
            self.span += h;
        }
        for s in samples {
            let d = diff(s).abs();
            if d > self.worst.0 {
                self.worst = (d, name.to_string());
            }
        }
    }

    /// The mismatch, `None` without an impedance prosthesis.
    pub(super) fn report(self) -> Option<LawMismatch> {
        self.law.as_ref()?;
        let rms = if self.span > 0.0 {
            (self.sum / self.span).sqrt()
        } else {
            0.0
        };
        Some(LawMismatch {
            rms_nm: rms * self.torque_nm,
            max_nm: self.worst.0 * self.torque_nm,
            phase: self.worst.1,
        })
    }
}
