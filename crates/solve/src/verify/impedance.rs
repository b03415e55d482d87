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
    /// The RMS without the last segment before each switch of controller phase (where
    /// the applied torque ramps into the next phase's law).
    pub away_rms_nm: f64,
    /// The largest difference there.
    pub away_max_nm: f64,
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
    /// The same sums without the blend segments: `(sum, span, largest)`.
    away: (f64, f64, f64),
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
            away: (0.0, 0.0, 0.0),
        }
    }

    /// Whether segment `seg` of phase `p` is the last before a switch of controller phase.
    pub(super) fn blends(&self, p: usize, seg: usize, segments: usize) -> bool {
        self.law.as_ref().is_some_and(|law| {
            let n = law.group.len();
            seg + 1 == segments && law.group[p] != law.group[(p + 1) % n]
        })
    }

    /// Takes in the samples of one segment of phase `phase` (index `p`, name `name`);
    /// `blend`: the segment is the last before a switch ([`Self::blends`]).
    pub(super) fn add(&mut self, samples: &[Sample], p: usize, name: &str, blend: bool) {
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
            let e = 0.5 * h * (d0 * d0 + d1 * d1);
            self.sum += e;
            self.span += h;
            if !blend {
                self.away.0 += e;
                self.away.1 += h;
            }
        }
        for s in samples {
            let d = diff(s).abs();
            if d > self.worst.0 {
                self.worst = (d, name.to_string());
            }
            if !blend {
                self.away.2 = self.away.2.max(d);
            }
        }
    }

    /// The mismatch, `None` without an impedance prosthesis.
    pub(super) fn report(self) -> Option<LawMismatch> {
        self.law.as_ref()?;
        let rms = |sum: f64, span: f64| if span > 0.0 { (sum / span).sqrt() } else { 0.0 };
        Some(LawMismatch {
            rms_nm: rms(self.sum, self.span) * self.torque_nm,
            max_nm: self.worst.0 * self.torque_nm,
            phase: self.worst.1,
            away_rms_nm: rms(self.away.0, self.away.1) * self.torque_nm,
            away_max_nm: self.away.2 * self.torque_nm,
        })
    }
}
