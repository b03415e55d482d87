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
    /// Swing points stay above the ground.
    Clearance,
    /// Activation does not exceed 1: `F <= F_iso (1 - vbar)`.
    Activation,
    /// Normalised fibre shortening velocity stays below its bound.
    FibreVelocity,
    /// Approximate left-right symmetry.
    Symmetry,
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
        }
    }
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
        }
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
