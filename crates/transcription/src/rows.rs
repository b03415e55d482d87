//! Constraint-row assembly: one code path declares every row's bounds, computes its value
//! and, when asked, its Jacobian entries, so the sparsity pattern (declared once) and the
//! values filled each iteration can never disagree.

/// What a constraint row enforces (for diagnostics and verification reports).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum RowKind {
    /// State continuity between segments and phases (and stride periodicity).
    Continuity,
    /// Post-impact velocities equal the collision map.
    Impact,
    /// The point making contact reaches the ground at the end of the preceding phase.
    Touchdown,
    /// Normal contact impulse at a collision is compressive.
    Impulse,
    /// Normal contact force is non-negative.
    NormalForce,
    /// Tangential force within the friction cone.
    Friction,
    /// Swing points stay above the ground (at the nodes and, by default, at samples of
    /// every RK4 sub-step in between).
    Clearance,
    /// Activation does not exceed 1: `F <= F_iso (1 - vbar)`.
    Activation,
    /// Normalised fibre shortening velocity stays below its bound.
    FibreVelocity,
    /// Approximate left-right symmetry.
    Symmetry,
    /// The prosthetic ankle's speed within `prosthesis.limits.speed` (at the nodes).
    DriveSpeed,
    /// The prosthesis torque within the motor's peak torque at the ankle (at the nodes).
    DrivePeak,
    /// The prosthesis torque and speed within the motor's torque-speed line (at the nodes).
    DriveEnvelope,
    /// The prosthesis power within `prosthesis.limits.power` (at the nodes).
    DrivePower,
    /// The impedance prosthesis's torque equals its law at the node.
    ImpedanceLaw,
    /// The impedance law's equilibrium within its bounds (`K theta_lo <= K theta0 <= K theta_hi`).
    ImpedanceEquilibrium,
}

impl RowKind {
    /// Stable lower-case name.
    pub fn as_str(self) -> &'static str {
        match self {
            RowKind::Continuity => "continuity",
            RowKind::Impact => "impact",
            RowKind::Touchdown => "touchdown",
            RowKind::Impulse => "impulse",
            RowKind::NormalForce => "normal_force",
            RowKind::Friction => "friction",
            RowKind::Clearance => "clearance",
            RowKind::Activation => "activation",
            RowKind::FibreVelocity => "fibre_velocity",
            RowKind::Symmetry => "symmetry",
            RowKind::DriveSpeed => "drive_speed",
            RowKind::DrivePeak => "drive_peak",
            RowKind::DriveEnvelope => "drive_envelope",
            RowKind::DrivePower => "drive_power",
            RowKind::ImpedanceLaw => "impedance_law",
            RowKind::ImpedanceEquilibrium => "impedance_equilibrium",
        }
    }
}

/// A nonlinear term of a row, `coef * (function)`, as the exact Hessian needs it: what the
/// function is and where its inputs come from. Rows list their terms once, when the NLP is
/// built; everything not listed is linear in the unknowns.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Term {
    /// `x_end[i]` of the row's segment (linear in the integrated end state).
    XEnd {
        /// State index.
        i: usize,
        /// Coefficient.
        coef: f64,
    },
    /// Contact force row `r` at the segment start.
    StartForce {
        /// Contact row.
        r: usize,
        /// Coefficient.
        coef: f64,
    },
    /// Contact force row `r` at the phase end, at `(x_end, u(s1))`.
    EndForce {
        /// Contact row.
        r: usize,
        /// Coefficient.
        coef: f64,
    },
    /// Post-collision velocity `i` of the collision at the phase end.
    ImpactQd {
        /// Coordinate.
        i: usize,
        /// Coefficient.
        coef: f64,
    },
    /// Normal impulse row `r` of the collision at the phase end.
    Impulse {
        /// Contact row of the next phase.
        r: usize,
        /// Coefficient.
        coef: f64,
    },
    /// Height of a point at the segment start (`at_end = false`) or at `x_end`.
    Height {
        /// Point index.
        point: usize,
        /// At the integrated end state.
        at_end: bool,
        /// Coefficient.
        coef: f64,
    },
    /// Height of a point inside the segment: in sub-step `step`, at fraction `frac` of
    /// it (0 = its start boundary; inside, on the Hermite dense output).
    SwingHeight {
        /// Point index.
        point: usize,
        /// Sub-step.
        step: usize,
        /// Fraction of the sub-step, in [0, 1).
        frac: f64,
        /// Coefficient.
        coef: f64,
    },
    /// The tendon-rate term `c_i (s1_i - s0_i) / T_p` of muscle `i`'s fibre velocity.
    Rate {
        /// Muscle (control) index.
        i: usize,
        /// Coefficient.
        coef: f64,
    },
    /// `x_k[i]`: state `i` at sub-step boundary `k` (`1 ..= substeps`) of the row's
    /// segment, linear in it (`k = substeps` is the integrated end state).
    SubState {
        /// Sub-step boundary.
        k: usize,
        /// State index.
        i: usize,
        /// Coefficient.
        coef: f64,
    },
    /// The product `p_a p_b` of two different parameters of the row's segment (indices
    /// into `[x0, s0, s1, T]`), e.g. the prosthesis power `torque x ankle rate`.
    Product {
        /// First parameter.
        a: usize,
        /// Second parameter (not `a`).
        b: usize,
        /// Coefficient.
        coef: f64,
    },
}

/// Receives rows in order.
pub(crate) struct Rows<'a> {
    /// Row values.
    pub g: &'a mut Vec<f64>,
    /// Lower and upper bounds and kinds, filled when building.
    pub meta: Option<&'a mut RowMeta>,
    /// Jacobian `(row, col, value)` collection when derivatives are wanted.
    pub jac: Option<&'a mut Vec<(usize, usize, f64)>>,
    buf: Vec<(usize, f64)>,
    element: usize,
}

/// Bounds and kinds of all rows.
#[derive(Clone, Debug, Default)]
pub struct RowMeta {
    /// Lower bounds.
    pub lower: Vec<f64>,
    /// Upper bounds.
    pub upper: Vec<f64>,
    /// Kind of each row.
    pub kind: Vec<RowKind>,
    /// The shooting segment (node ordinal) whose parameters carry each row's curvature.
    pub element: Vec<usize>,
    /// Nonlinear terms, `(row, term)`, in row order.
    pub terms: Vec<(usize, Term)>,
}

impl RowMeta {
    /// How far each value of `g` lies outside its row's bounds (0 inside).
    pub fn violations<'g>(&'g self, g: &'g [f64]) -> impl Iterator<Item = f64> + 'g {
        g.iter()
            .zip(self.lower.iter().zip(&self.upper))
            .map(|(v, (lo, hi))| (lo - v).max(v - hi).max(0.0))
    }
}

impl<'a> Rows<'a> {
    pub fn new(
        g: &'a mut Vec<f64>,
        meta: Option<&'a mut RowMeta>,
        jac: Option<&'a mut Vec<(usize, usize, f64)>>,
    ) -> Self {
        g.clear();
        if let Some(j) = jac.as_deref() {
            debug_assert!(j.is_empty());
        }
        Self {
            g,
            meta,
            jac,
            buf: Vec::with_capacity(128),
            element: 0,
        }
    }

    /// Declares a nonlinear term of the next row pushed (recorded when building).
    pub fn term(&mut self, term: Term) {
        let row = self.g.len();
        if let Some(m) = self.meta.as_deref_mut() {
            m.terms.push((row, term));
        }
    }

    /// True when row metadata is being recorded (the NLP is being built).
    pub fn building(&self) -> bool {
        self.meta.is_some()
    }

    /// Names the segment (node ordinal) of the rows pushed from now on.
    pub fn set_element(&mut self, element: usize) {
        self.element = element;
    }

    /// True when Jacobian entries are collected (callers only compute them then).
    pub fn wants_jac(&self) -> bool {
        self.jac.is_some()
    }

    /// Appends a row; `entries` may repeat columns (they are summed).
    pub fn push(
        &mut self,
        kind: RowKind,
        lower: f64,
        upper: f64,
        value: f64,
        entries: &[(usize, f64)],
    ) {
        let row = self.g.len();
        self.g.push(value);
        if let Some(m) = self.meta.as_deref_mut() {
            m.lower.push(lower);
            m.upper.push(upper);
            m.kind.push(kind);
            m.element.push(self.element);
        }
        if let Some(jac) = self.jac.as_deref_mut() {
            self.buf.clear();
            self.buf.extend_from_slice(entries);
            self.buf.sort_by_key(|e| e.0);
            let mut last: Option<usize> = None;
            for &(c, v) in &self.buf {
                if last == Some(c) {
                    jac.last_mut().expect("entry").2 += v;
                } else {
                    jac.push((row, c, v));
                    last = Some(c);
                }
            }
        }
    }
}
