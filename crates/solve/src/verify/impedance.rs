//! The impedance prosthesis's law on the fine integration. The problem makes the torque
//! equal to the law at the nodes and interpolates it between them, so between the nodes
//! the torque applied differs from the continuous law at the state the foot is in;
//! `verify` reports how much (it is not one of the checks).

use crate::impedance::Spread;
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
    all: Spread,
    /// The phase of the largest difference.
    worst_phase: String,
    /// Without the blend segments.
    away: Spread,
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
            all: Spread::default(),
            worst_phase: String::new(),
            away: Spread::default(),
        }
    }

    /// Whether segment `seg` of phase `p` is the last before a switch of controller phase.
    pub(super) fn blends(&self, p: usize, seg: usize, segments: usize) -> bool {
        self.law
            .as_ref()
            .is_some_and(|law| seg + 1 == segments && law.switches_after(p))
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
            let (h, d0, d1) = (w[1].t - w[0].t, diff(&w[0]), diff(&w[1]));
            self.all.interval(h, d0, d1);
            if !blend {
                self.away.interval(h, d0, d1);
            }
        }
        for s in samples {
            let d = diff(s);
            if d.abs() > self.all.max {
                self.worst_phase = name.to_string();
            }
            self.all.point(d);
            if !blend {
                self.away.point(d);
            }
        }
    }

    /// The mismatch, `None` without an impedance prosthesis.
    pub(super) fn report(self) -> Option<LawMismatch> {
        self.law.as_ref()?;
        Some(LawMismatch {
            rms_nm: self.all.rms() * self.torque_nm,
            max_nm: self.all.max * self.torque_nm,
            phase: self.worst_phase,
            away_rms_nm: self.away.rms() * self.torque_nm,
            away_max_nm: self.away.max * self.torque_nm,
        })
    }
}
