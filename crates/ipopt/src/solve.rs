//! The `solve` entry point: checks the problem, builds Ipopt's settings, runs Ipopt and
//! turns what it left behind into a [`SolveResult`].

use std::time::Duration;

use crate::error::SolveError;
use crate::ffi::{self, Definition, Iterate, Session, Structure};
use crate::observer::Observer;
use crate::options::{DerivativeTest, Hessian, Options, RawValue};
use crate::problem::{Problem, Scaling};
use crate::status::Status;

/// Ipopt's infinity: bounds at or beyond ±1e19 are absent (`nlp_*_bound_inf`).
pub const IPOPT_INFINITY: f64 = 1e19;

/// The empty name, which Ipopt 3.11 takes as "read no option file" (and, unlike a missing
/// file, without printing "Using option file"), so a stray `ipopt.opt` in the working
/// directory is never read silently; name a file in [`Options::raw`] to use one on purpose.
const NO_OPTION_FILE: &str = "";

/// Lagrange multipliers of a solution, in Ipopt's sign convention; also the warm start of
/// a later solve.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Multipliers {
    /// One per constraint.
    pub g: Vec<f64>,
    /// One per variable, for its lower bound (>= 0).
    pub x_l: Vec<f64>,
    /// One per variable, for its upper bound (>= 0).
    pub x_u: Vec<f64>,
}

/// What a solve produced; check [`SolveResult::status`] before using the point.
#[derive(Debug, Clone, PartialEq)]
pub struct SolveResult {
    /// How the solve ended.
    pub status: Status,
    /// The final iterate (`n` entries).
    pub x: Vec<f64>,
    /// Constraint values at `x` (`m` entries).
    pub g: Vec<f64>,
    /// Multipliers at `x`.
    pub multipliers: Multipliers,
    /// Ipopt's final objective value; with a nonzero `bound_relax_factor` it is taken at
    /// the point inside the relaxed bounds, before `x` is put back within the bounds.
    pub objective: f64,
    /// Iterations Ipopt took (the last iteration number it reported).
    pub iterations: usize,
    /// Time spent inside Ipopt's solve, callbacks included (not the wait for the solver
    /// lock).
    pub wall_time: Duration,
    /// Time spent inside the problem's callbacks; `wall_time - eval_time` is Ipopt's own
    /// share (linear algebra, line search).
    pub eval_time: Duration,
    /// Evaluations that failed recoverably ([`crate::EvalError::recoverable`]): points
    /// Ipopt stepped back from.
    pub recoverable_failures: usize,
    /// The reason of the last recoverable failure.
    pub last_recoverable_failure: Option<String>,
}

/// Solves `problem` with Ipopt.
///
/// `observer` sees every iteration and may stop the solve; `warm` gives starting
/// multipliers and turns on Ipopt's warm start (`warm_start_init_point`), with the primal
/// start still taken from [`Problem::initial_point`].
///
/// Returns `Ok` whenever Ipopt reached an outcome, successful or not; `Err` when the
/// options or the problem are invalid, or a callback failed or panicked.
///
/// Solves are serialised process-wide (see the crate documentation).
pub fn solve<P: Problem + ?Sized>(
    problem: &mut P,
    options: &Options,
    observer: Option<&mut dyn Observer>,
    warm: Option<&Multipliers>,
) -> Result<SolveResult, SolveError> {
    options.validate()?;
    let mut definition = define(problem, options.hessian)?;
    let (n, m) = (definition.n, definition.m);
    if options.derivative_test == DerivativeTest::SecondOrder && definition.hessian.is_none() {
        return Err(SolveError::InvalidOption {
            name: "derivative_test".to_owned(),
            value: options.derivative_test.to_string(),
            reason: "needs an exact Hessian, but the problem is solved with limited-memory"
                .to_owned(),
        });
    }

    let mut x = vec![0.0; n];
    problem.initial_point(&mut x);
    if let Some(j) = x.iter().position(|v| !v.is_finite()) {
        return Err(SolveError::invalid_problem(format!(
            "initial point x[{j}] = {} is not finite",
            x[j]
        )));
    }
    let multipliers = match warm {
        Some(warm) => check_warm_start(warm, n, m)?.clone(),
        None => Multipliers {
            g: vec![0.0; m],
            x_l: vec![0.0; n],
            x_u: vec![0.0; n],
        },
    };
    let mut iterate = Iterate {
        x,
        g: vec![0.0; m],
        objective: f64::NAN,
        mult_g: multipliers.g,
        mult_x_l: multipliers.x_l,
        mult_x_u: multipliers.x_u,
    };

    let settings = settings(options, &definition, warm.is_some());
    let max_wall_time = options.max_wall_time.map(Duration::from_secs_f64);
    let mut session = Session::new(problem, observer, &definition, max_wall_time);
    let code = ffi::run(&mut definition, &settings, &mut session, &mut iterate)?;
    if let Some(failure) = session.failure.take() {
        return Err(failure);
    }
    let status = if session.wall_time_exceeded {
        Status::WallTimeExceeded
    } else {
        Status::from_code(code).ok_or(SolveError::UnknownStatus { code })?
    };
    Ok(SolveResult {
        status,
        x: iterate.x,
        g: iterate.g,
        multipliers: Multipliers {
            g: iterate.mult_g,
            x_l: iterate.mult_x_l,
            x_u: iterate.mult_x_u,
        },
        objective: iterate.objective,
        iterations: session.iterations,
        wall_time: session.wall_time,
        eval_time: session.eval_time,
        recoverable_failures: session.recoverable_failures,
        last_recoverable_failure: session.last_recoverable.take(),
    })
}

/// Every Ipopt setting for this solve, in the order they are applied (later wins).
fn settings(
    options: &Options,
    definition: &Definition,
    warm_start: bool,
) -> Vec<(String, RawValue)> {
    let fixed = [("sb", "yes"), ("option_file_name", NO_OPTION_FILE)];
    let mut settings: Vec<(String, RawValue)> = fixed
        .into_iter()
        .map(|(name, value)| (name.to_owned(), value.into()))
        .collect();
    let owned = |(name, value): (&str, RawValue)| (name.to_owned(), value);
    settings.extend(options.ipopt_settings().into_iter().map(owned));
    if definition.hessian.is_none() {
        settings.push(owned(("hessian_approximation", "limited-memory".into())));
    }
    if definition.scaling.is_some() {
        settings.push(owned(("nlp_scaling_method", "user-scaling".into())));
    }
    if warm_start {
        settings.push(owned(("warm_start_init_point", "yes".into())));
    }
    settings.extend(options.raw.iter().cloned());
    settings
}

/// Asks the problem for everything Ipopt copies at creation, and checks it.
fn define<P: Problem + ?Sized>(problem: &P, hessian: Hessian) -> Result<Definition, SolveError> {
    let n = problem.num_variables();
    let m = problem.num_constraints();
    if n == 0 {
        return Err(SolveError::invalid_problem("the problem has no variables"));
    }
    for (what, count) in [("variables", n), ("constraints", m)] {
        if i32::try_from(count).is_err() {
            return Err(SolveError::invalid_problem(format!(
                "{count} {what} exceed Ipopt's 32-bit indices"
            )));
        }
    }
    let (mut x_l, mut x_u) = (vec![0.0; n], vec![0.0; n]);
    let (mut g_l, mut g_u) = (vec![0.0; m], vec![0.0; m]);
    problem.bounds(&mut x_l, &mut x_u, &mut g_l, &mut g_u);
    clamp_bounds("x", &mut x_l, &mut x_u)?;
    clamp_bounds("g", &mut g_l, &mut g_u)?;

    let jacobian = structure("Jacobian", &problem.jacobian_structure(), m, n, false)?;
    let hessian = match hessian {
        Hessian::LimitedMemory => None,
        Hessian::Exact => problem
            .hessian_structure()
            .map(|entries| structure("Hessian", &entries, n, n, true))
            .transpose()?,
    };
    let scaling = problem.scaling();
    if let Some(scaling) = &scaling {
        check_scaling(scaling, n, m)?;
    }
    Ok(Definition {
        n,
        m,
        x_l,
        x_u,
        g_l,
        g_u,
        jacobian,
        hessian,
        scaling,
    })
}

/// Rejects NaN and crossed bounds; maps infinities (and anything beyond ±1e19) to Ipopt's
/// ±1e19.
fn clamp_bounds(what: &str, lower: &mut [f64], upper: &mut [f64]) -> Result<(), SolveError> {
    for (i, (l, u)) in lower.iter_mut().zip(upper.iter_mut()).enumerate() {
        if l.is_nan() || u.is_nan() {
            return Err(SolveError::invalid_problem(format!(
                "bound of {what}[{i}] is NaN ({what}_l = {l}, {what}_u = {u})"
            )));
        }
        if *l > *u {
            return Err(SolveError::invalid_problem(format!(
                "{what}_l[{i}] = {l} is above {what}_u[{i}] = {u}"
            )));
        }
        *l = l.max(-IPOPT_INFINITY);
        *u = u.min(IPOPT_INFINITY);
    }
    Ok(())
}

/// Checks a sparsity pattern against the matrix size (and the lower triangle for the
/// Hessian) and converts it to Ipopt's indices.
fn structure(
    what: &str,
    entries: &[(usize, usize)],
    rows: usize,
    cols: usize,
    lower_triangle: bool,
) -> Result<Structure, SolveError> {
    if i32::try_from(entries.len()).is_err() {
        return Err(SolveError::invalid_problem(format!(
            "{} {what} nonzeros exceed Ipopt's 32-bit indices",
            entries.len()
        )));
    }
    let mut structure = Structure {
        rows: Vec::with_capacity(entries.len()),
        cols: Vec::with_capacity(entries.len()),
    };
    for (k, &(row, col)) in entries.iter().enumerate() {
        if row >= rows || col >= cols {
            return Err(SolveError::invalid_problem(format!(
                "{what} entry {k} at ({row}, {col}) is outside the {rows} x {cols} matrix"
            )));
        }
        if lower_triangle && row < col {
            return Err(SolveError::invalid_problem(format!(
                "{what} entry {k} at ({row}, {col}) is above the diagonal; \
                 give the lower triangle (row >= col)"
            )));
        }
        // In range of i32: both are below n or m, which were checked to fit.
        structure.rows.push(row as i32);
        structure.cols.push(col as i32);
    }
    Ok(structure)
}

fn check_scaling(scaling: &Scaling, n: usize, m: usize) -> Result<(), SolveError> {
    if !(scaling.objective.is_finite() && scaling.objective != 0.0) {
        return Err(SolveError::invalid_problem(format!(
            "objective scaling {} must be finite and nonzero",
            scaling.objective
        )));
    }
    for (what, factors, len) in [
        ("variable", &scaling.variables, n),
        ("constraint", &scaling.constraints, m),
    ] {
        let Some(factors) = factors else { continue };
        if factors.len() != len {
            return Err(SolveError::invalid_problem(format!(
                "{} {what} scaling factors for {len} {what}s",
                factors.len()
            )));
        }
        if let Some(i) = factors.iter().position(|f| !(f.is_finite() && *f > 0.0)) {
            return Err(SolveError::invalid_problem(format!(
                "{what} scaling factor {i} = {} must be finite and > 0",
                factors[i]
            )));
        }
    }
    Ok(())
}

fn check_warm_start(warm: &Multipliers, n: usize, m: usize) -> Result<&Multipliers, SolveError> {
    for (what, values, len) in [
        ("g", &warm.g, m),
        ("x_l", &warm.x_l, n),
        ("x_u", &warm.x_u, n),
    ] {
        if values.len() != len {
            return Err(SolveError::invalid_problem(format!(
                "warm-start multipliers.{what} has {} entries, expected {len}",
                values.len()
            )));
        }
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            return Err(SolveError::invalid_problem(format!(
                "warm-start multipliers.{what}[{i}] = {} is not finite",
                values[i]
            )));
        }
    }
    Ok(warm)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn infinite_bounds_become_ipopt_infinity_and_nan_is_refused() {
        let (mut l, mut u) = (
            vec![f64::NEG_INFINITY, -3.0, -2e20],
            vec![f64::INFINITY, 4.0, 0.0],
        );
        clamp_bounds("x", &mut l, &mut u).unwrap();
        assert_eq!(l, [-1e19, -3.0, -1e19]);
        assert_eq!(u, [1e19, 4.0, 0.0]);

        let err = clamp_bounds("g", &mut [f64::NAN], &mut [1.0]).unwrap_err();
        assert!(err.to_string().contains("g[0] is NaN"), "{err}");
        let err = clamp_bounds("x", &mut [0.0, 2.0], &mut [1.0, 1.0]).unwrap_err();
        assert!(
            err.to_string().contains("x_l[1] = 2 is above x_u[1] = 1"),
            "{err}"
        );
    }

    #[test]
    fn structure_out_of_range_or_upper_triangle_is_refused() {
        let err = structure("Jacobian", &[(0, 0), (2, 1)], 2, 4, false).unwrap_err();
        assert!(err.to_string().contains("entry 1 at (2, 1)"), "{err}");
        let err = structure("Hessian", &[(0, 1)], 4, 4, true).unwrap_err();
        assert!(err.to_string().contains("above the diagonal"), "{err}");
        let ok = structure("Hessian", &[(1, 0), (3, 3)], 4, 4, true).unwrap();
        assert_eq!((ok.rows, ok.cols), (vec![1, 3], vec![0, 3]));
    }

    #[test]
    fn raw_options_come_last_and_the_option_file_is_pinned() {
        let options = Options {
            raw: vec![("mu_init".into(), RawValue::Num(1e-3))],
            ..Options::default()
        };
        let definition = Definition {
            n: 1,
            m: 0,
            x_l: vec![0.0],
            x_u: vec![1.0],
            g_l: vec![],
            g_u: vec![],
            jacobian: Structure::default(),
            hessian: None,
            scaling: None,
        };
        let settings = settings(&options, &definition, true);
        assert_eq!(settings[0], ("sb".into(), "yes".into()));
        assert_eq!(
            settings[1],
            ("option_file_name".into(), NO_OPTION_FILE.into())
        );
        let position = |name: &str| settings.iter().rposition(|(n, _)| n == name).unwrap();
        assert_eq!(
            settings[position("hessian_approximation")].1,
            "limited-memory".into()
        );
        assert_eq!(settings[position("warm_start_init_point")].1, "yes".into());
        assert_eq!(
            settings.last().unwrap(),
            &("mu_init".into(), RawValue::Num(1e-3))
        );
    }
}
