//! Everything that touches Ipopt's C interface: the problem handle, options, and the
//! `extern "C"` callbacks that carry Ipopt's calls to a [`Problem`].
//!
//! Every callback runs under `catch_unwind` and checks the pointers and sizes Ipopt
//! passes before it builds a slice. A failure is stored in the [`Session`] and makes this
//! and every later callback return `FALSE`, so Ipopt stops; `solve` turns the stored
//! failure into its error.

use std::ffi::CString;
use std::panic::{self, AssertUnwindSafe};
use std::ptr::{self, NonNull};
use std::sync::{Mutex, PoisonError};
use std::time::{Duration, Instant};

use ipopt_sys as sys;
use sys::{Bool, Index, Number, UserDataPtr};

use crate::error::SolveError;
use crate::observer::{IterationInfo, Observer};
use crate::options::RawValue;
use crate::problem::{EvalError, Problem, Scaling};

const TRUE: Bool = 1;
const FALSE: Bool = 0;

/// Serialises every use of Ipopt in the process: MUMPS (sequential build) is not
/// thread-safe, and two solves at once crash it.
static SOLVER_LOCK: Mutex<()> = Mutex::new(());

/// Row and column indices (0-based, as Ipopt's `Index`) of a sparse matrix's nonzeros.
#[derive(Debug, Clone, Default)]
pub(crate) struct Structure {
    pub rows: Vec<Index>,
    pub cols: Vec<Index>,
}

impl Structure {
    pub fn len(&self) -> usize {
        self.rows.len()
    }
}

/// Problem data Ipopt copies when the handle is created.
pub(crate) struct Definition {
    pub n: usize,
    pub m: usize,
    pub x_l: Vec<f64>,
    pub x_u: Vec<f64>,
    pub g_l: Vec<f64>,
    pub g_u: Vec<f64>,
    pub jacobian: Structure,
    /// `None` when Ipopt uses its limited-memory approximation.
    pub hessian: Option<Structure>,
    pub scaling: Option<Scaling>,
}

/// The primal-dual point Ipopt starts from and overwrites with its final iterate.
pub(crate) struct Iterate {
    pub x: Vec<f64>,
    pub g: Vec<f64>,
    pub objective: f64,
    pub mult_g: Vec<f64>,
    pub mult_x_l: Vec<f64>,
    pub mult_x_u: Vec<f64>,
}

/// What the callbacks share during one `IpoptSolve`, reached through Ipopt's user-data
/// pointer.
pub(crate) struct Session<'p, 'o, P: ?Sized> {
    pub problem: &'p mut P,
    pub observer: Option<&'o mut (dyn Observer + 'o)>,
    pub n: usize,
    pub m: usize,
    pub jacobian: Structure,
    pub hessian: Option<Structure>,
    /// Wall-clock limit, measured from the start of `IpoptSolve`.
    pub max_wall_time: Option<Duration>,
    /// The first failure of a callback; once set, every callback returns `FALSE`.
    pub failure: Option<SolveError>,
    /// Recoverable evaluation failures (points Ipopt stepped back from).
    pub recoverable_failures: usize,
    /// The reason of the last recoverable failure.
    pub last_recoverable: Option<String>,
    /// Time spent inside the problem's callbacks.
    pub eval_time: Duration,
    /// The last iteration number the intermediate callback saw.
    pub iterations: usize,
    /// Set when the wall-clock limit stopped the solve.
    pub wall_time_exceeded: bool,
    /// Time spent in `IpoptSolve`.
    pub wall_time: Duration,
    started: Instant,
}

impl<'p, 'o, P: Problem + ?Sized> Session<'p, 'o, P> {
    pub fn new(
        problem: &'p mut P,
        observer: Option<&'o mut (dyn Observer + 'o)>,
        definition: &Definition,
        max_wall_time: Option<Duration>,
    ) -> Self {
        Self {
            problem,
            observer,
            n: definition.n,
            m: definition.m,
            jacobian: definition.jacobian.clone(),
            hessian: definition.hessian.clone(),
            max_wall_time,
            failure: None,
            recoverable_failures: 0,
            last_recoverable: None,
            eval_time: Duration::ZERO,
            iterations: 0,
            wall_time_exceeded: false,
            wall_time: Duration::ZERO,
            started: Instant::now(),
        }
    }

    /// Runs one problem callback under `catch_unwind`, timing it and storing its failure.
    fn guard(
        &mut self,
        callback: &'static str,
        body: impl FnOnce(&mut Self) -> Result<(), CallbackError>,
    ) -> Bool {
        if self.failure.is_some() {
            return FALSE;
        }
        let start = Instant::now();
        let outcome = panic::catch_unwind(AssertUnwindSafe(|| body(self)));
        self.eval_time += start.elapsed();
        let failure = match outcome {
            Ok(Ok(())) => return TRUE,
            Ok(Err(CallbackError::Eval(err))) if err.is_recoverable() => {
                self.recoverable_failures += 1;
                self.last_recoverable = Some(err.reason().to_owned());
                return FALSE;
            }
            Ok(Err(CallbackError::Eval(err))) => SolveError::Evaluation {
                callback,
                reason: err.reason().to_owned(),
            },
            Ok(Err(CallbackError::Contract(reason))) => SolveError::Interface { callback, reason },
            Err(payload) => SolveError::Panic {
                callback,
                message: panic_message(payload.as_ref()),
            },
        };
        self.failure = Some(failure);
        FALSE
    }

    /// The intermediate callback's work: count, enforce the wall-clock limit, observe.
    fn iteration(&mut self, info: IterationInfo) -> Bool {
        if self.failure.is_some() {
            return FALSE;
        }
        self.iterations = info.iteration;
        if let Some(limit) = self.max_wall_time {
            if self.started.elapsed() >= limit {
                self.wall_time_exceeded = true;
                return FALSE;
            }
        }
        let Some(observer) = self.observer.as_deref_mut() else {
            return TRUE;
        };
        match panic::catch_unwind(AssertUnwindSafe(|| observer.on_iteration(&info))) {
            Ok(std::ops::ControlFlow::Continue(())) => TRUE,
            Ok(std::ops::ControlFlow::Break(())) => FALSE,
            Err(payload) => {
                self.failure = Some(SolveError::Panic {
                    callback: "observer",
                    message: panic_message(payload.as_ref()),
                });
                FALSE
            }
        }
    }
}

/// Why a callback body failed.
enum CallbackError {
    /// The problem returned an error.
    Eval(EvalError),
    /// Ipopt's arguments do not match the problem it was given.
    Contract(String),
}

impl From<EvalError> for CallbackError {
    fn from(err: EvalError) -> Self {
        CallbackError::Eval(err)
    }
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|text| (*text).to_owned())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "panic with a non-string payload".to_owned())
}

/// Checks that a size Ipopt passed is the one the problem declared.
fn expect_size(what: &str, got: Index, expected: usize) -> Result<(), CallbackError> {
    if usize::try_from(got) == Ok(expected) {
        Ok(())
    } else {
        Err(CallbackError::Contract(format!(
            "{what} = {got}, expected {expected}"
        )))
    }
}

/// # Safety
/// If `ptr` is non-null and `len > 0`, it must point to `len` initialised values that stay
/// valid and unmodified for `'a`.
unsafe fn input<'a, T>(ptr: *const T, len: usize, what: &str) -> Result<&'a [T], CallbackError> {
    if len == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(CallbackError::Contract(format!("{what} is NULL")));
    }
    // SAFETY: non-null, and the caller guarantees `len` readable values for 'a.
    Ok(unsafe { std::slice::from_raw_parts(ptr, len) })
}

/// # Safety
/// If `ptr` is non-null and `len > 0`, it must point to `len` writable values that nothing
/// else accesses for `'a`.
unsafe fn output<'a, T>(ptr: *mut T, len: usize, what: &str) -> Result<&'a mut [T], CallbackError> {
    if len == 0 {
        return Ok(&mut []);
    }
    if ptr.is_null() {
        return Err(CallbackError::Contract(format!("{what} is NULL")));
    }
    // SAFETY: non-null, and the caller guarantees `len` exclusively writable values for 'a.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, len) })
}

/// # Safety
/// `user_data` must be null or the `*mut Session<P>` that [`run`] passed to `IpoptSolve`,
/// with no other reference to that session alive.
unsafe fn session<'s, P: ?Sized>(user_data: UserDataPtr) -> Option<&'s mut Session<'s, 's, P>> {
    // SAFETY: per this function's contract the pointer is null or a live, unaliased session.
    unsafe { user_data.cast::<Session<'s, 's, P>>().as_mut() }
}

unsafe extern "C" fn eval_f<P: Problem + ?Sized>(
    n: Index,
    x: *mut Number,
    new_x: Bool,
    obj_value: *mut Number,
    user_data: UserDataPtr,
) -> Bool {
    // SAFETY: Ipopt hands back the user data `run` gave IpoptSolve, during that call only,
    // from the calling thread, one callback at a time.
    let Some(session) = (unsafe { session::<P>(user_data) }) else {
        return FALSE;
    };
    session.guard("objective", |s| {
        expect_size("n", n, s.n)?;
        // SAFETY: Ipopt passes x with n (checked) entries, read-only during the call.
        let x = unsafe { input(x, s.n, "x") }?;
        // SAFETY: obj_value points to one Number that Ipopt lets us write.
        let out = unsafe { output(obj_value, 1, "obj_value") }?;
        out[0] = s.problem.objective(x, new_x != 0)?;
        Ok(())
    })
}

unsafe extern "C" fn eval_grad_f<P: Problem + ?Sized>(
    n: Index,
    x: *mut Number,
    new_x: Bool,
    grad_f: *mut Number,
    user_data: UserDataPtr,
) -> Bool {
    // SAFETY: as in `eval_f`, the user data is our live session.
    let Some(session) = (unsafe { session::<P>(user_data) }) else {
        return FALSE;
    };
    session.guard("gradient", |s| {
        expect_size("n", n, s.n)?;
        // SAFETY: x has n (checked) entries; grad_f is a separate array of n entries.
        let x = unsafe { input(x, s.n, "x") }?;
        // SAFETY: see above; Ipopt expects us to overwrite all n entries.
        let grad = unsafe { output(grad_f, s.n, "grad_f") }?;
        s.problem.gradient(x, new_x != 0, grad)?;
        Ok(())
    })
}

unsafe extern "C" fn eval_g<P: Problem + ?Sized>(
    n: Index,
    x: *mut Number,
    new_x: Bool,
    m: Index,
    g: *mut Number,
    user_data: UserDataPtr,
) -> Bool {
    // SAFETY: as in `eval_f`, the user data is our live session.
    let Some(session) = (unsafe { session::<P>(user_data) }) else {
        return FALSE;
    };
    session.guard("constraints", |s| {
        expect_size("n", n, s.n)?;
        expect_size("m", m, s.m)?;
        // SAFETY: x has n (checked) entries, read-only.
        let x = unsafe { input(x, s.n, "x") }?;
        // SAFETY: g is a separate array of m (checked) entries for us to fill.
        let g = unsafe { output(g, s.m, "g") }?;
        s.problem.constraints(x, new_x != 0, g)?;
        Ok(())
    })
}

unsafe extern "C" fn eval_jac_g<P: Problem + ?Sized>(
    n: Index,
    x: *mut Number,
    new_x: Bool,
    m: Index,
    nele_jac: Index,
    i_row: *mut Index,
    j_col: *mut Index,
    values: *mut Number,
    user_data: UserDataPtr,
) -> Bool {
    // SAFETY: as in `eval_f`, the user data is our live session.
    let Some(session) = (unsafe { session::<P>(user_data) }) else {
        return FALSE;
    };
    session.guard("jacobian_values", |s| {
        expect_size("n", n, s.n)?;
        expect_size("m", m, s.m)?;
        let nnz = s.jacobian.len();
        expect_size("nele_jac", nele_jac, nnz)?;
        if values.is_null() {
            // Structure request: Ipopt gives two index arrays of nele_jac entries.
            // SAFETY: i_row and j_col are distinct arrays of nele_jac (checked) entries.
            let rows = unsafe { output(i_row, nnz, "iRow") }?;
            // SAFETY: as above.
            let cols = unsafe { output(j_col, nnz, "jCol") }?;
            rows.copy_from_slice(&s.jacobian.rows);
            cols.copy_from_slice(&s.jacobian.cols);
            return Ok(());
        }
        // SAFETY: x has n (checked) entries, read-only.
        let x = unsafe { input(x, s.n, "x") }?;
        // SAFETY: values is a separate, non-null array of nele_jac (checked) entries.
        let values = unsafe { output(values, nnz, "values") }?;
        s.problem.jacobian_values(x, new_x != 0, values)?;
        Ok(())
    })
}

unsafe extern "C" fn eval_h<P: Problem + ?Sized>(
    n: Index,
    x: *mut Number,
    new_x: Bool,
    obj_factor: Number,
    m: Index,
    mult_g: *mut Number,
    _new_lambda: Bool,
    nele_hess: Index,
    i_row: *mut Index,
    j_col: *mut Index,
    values: *mut Number,
    user_data: UserDataPtr,
) -> Bool {
    // SAFETY: as in `eval_f`, the user data is our live session.
    let Some(session) = (unsafe { session::<P>(user_data) }) else {
        return FALSE;
    };
    session.guard("hessian_values", |s| {
        let Some(hessian) = &s.hessian else {
            return Err(CallbackError::Contract(
                "Hessian requested, but the problem is solved with limited-memory".to_owned(),
            ));
        };
        expect_size("n", n, s.n)?;
        expect_size("m", m, s.m)?;
        let nnz = hessian.len();
        expect_size("nele_hess", nele_hess, nnz)?;
        if values.is_null() {
            // SAFETY: i_row and j_col are distinct arrays of nele_hess (checked) entries.
            let rows = unsafe { output(i_row, nnz, "iRow") }?;
            // SAFETY: as above.
            let cols = unsafe { output(j_col, nnz, "jCol") }?;
            rows.copy_from_slice(&hessian.rows);
            cols.copy_from_slice(&hessian.cols);
            return Ok(());
        }
        // SAFETY: x has n (checked) entries, read-only.
        let x = unsafe { input(x, s.n, "x") }?;
        // SAFETY: mult_g has m (checked) entries, read-only.
        let mult_g = unsafe { input(mult_g, s.m, "lambda") }?;
        // SAFETY: values is a separate, non-null array of nele_hess (checked) entries.
        let values = unsafe { output(values, nnz, "values") }?;
        s.problem
            .hessian_values(x, new_x != 0, obj_factor, mult_g, values)?;
        Ok(())
    })
}

unsafe extern "C" fn intermediate<P: Problem + ?Sized>(
    alg_mod: Index,
    iter_count: Index,
    obj_value: Number,
    inf_pr: Number,
    inf_du: Number,
    mu: Number,
    d_norm: Number,
    regularization_size: Number,
    alpha_du: Number,
    alpha_pr: Number,
    ls_trials: Index,
    user_data: UserDataPtr,
) -> Bool {
    // SAFETY: as in `eval_f`, the user data is our live session.
    let Some(session) = (unsafe { session::<P>(user_data) }) else {
        return FALSE;
    };
    session.iteration(IterationInfo {
        iteration: usize::try_from(iter_count).unwrap_or(0),
        objective: obj_value,
        inf_pr,
        inf_du,
        mu,
        d_norm,
        regularization: regularization_size,
        alpha_pr,
        alpha_du,
        ls_trials: usize::try_from(ls_trials).unwrap_or(0),
        restoration: alg_mod == 1,
    })
}

/// An `IpoptProblem`, freed on drop.
struct Handle(NonNull<sys::IpoptProblemInfo>);

impl Handle {
    /// Creates the Ipopt problem for `P`'s callbacks; `None` if Ipopt refuses it.
    fn create<P: Problem + ?Sized>(definition: &mut Definition) -> Option<Handle> {
        let index = |count: usize| Index::try_from(count).ok();
        let n = index(definition.n)?;
        let m = index(definition.m)?;
        let nele_jac = index(definition.jacobian.len())?;
        let nele_hess = index(definition.hessian.as_ref().map_or(0, Structure::len))?;
        // SAFETY: the bound arrays have n resp. m entries (or are NULL when empty), and
        // Ipopt copies them before returning; the callbacks match the C signatures and
        // are valid for as long as the program runs.
        let raw = unsafe {
            sys::CreateIpoptProblem(
                n,
                ptr_or_null(&mut definition.x_l),
                ptr_or_null(&mut definition.x_u),
                m,
                ptr_or_null(&mut definition.g_l),
                ptr_or_null(&mut definition.g_u),
                nele_jac,
                nele_hess,
                0, // C-style (0-based) indices
                Some(eval_f::<P>),
                Some(eval_g::<P>),
                Some(eval_grad_f::<P>),
                Some(eval_jac_g::<P>),
                Some(eval_h::<P>),
            )
        };
        NonNull::new(raw).map(Handle)
    }

    /// Sets one option; `false` if Ipopt refuses it.
    fn set_option(&self, name: &CString, value: &RawValue) -> Result<bool, std::ffi::NulError> {
        let keyword = name.as_ptr().cast_mut();
        let accepted = match value {
            RawValue::Str(text) => {
                let text = CString::new(text.as_str())?;
                // SAFETY: live handle; both strings are NUL-terminated and Ipopt only
                // reads them (it copies into its own strings) despite the `char*`.
                unsafe {
                    sys::AddIpoptStrOption(self.0.as_ptr(), keyword, text.as_ptr().cast_mut())
                }
            }
            // SAFETY: live handle; the keyword is NUL-terminated and only read.
            RawValue::Int(number) => unsafe {
                sys::AddIpoptIntOption(self.0.as_ptr(), keyword, *number)
            },
            // SAFETY: as above.
            RawValue::Num(number) => unsafe {
                sys::AddIpoptNumOption(self.0.as_ptr(), keyword, *number)
            },
        };
        Ok(accepted != FALSE)
    }

    fn set_scaling(&self, scaling: &Scaling) -> bool {
        let mut variables = scaling.variables.clone().unwrap_or_default();
        let mut constraints = scaling.constraints.clone().unwrap_or_default();
        // SAFETY: live handle; the arrays are NULL (no scaling) or have n resp. m entries
        // (checked when the problem was prepared), and Ipopt copies them.
        let accepted = unsafe {
            sys::SetIpoptProblemScaling(
                self.0.as_ptr(),
                scaling.objective,
                ptr_or_null(&mut variables),
                ptr_or_null(&mut constraints),
            )
        };
        accepted != FALSE
    }

    fn set_intermediate_callback<P: Problem + ?Sized>(&self) -> bool {
        // SAFETY: live handle; the callback matches the C signature.
        let accepted =
            unsafe { sys::SetIntermediateCallback(self.0.as_ptr(), Some(intermediate::<P>)) };
        accepted != FALSE
    }
}

impl Drop for Handle {
    fn drop(&mut self) {
        // SAFETY: the pointer came from CreateIpoptProblem and is freed exactly once.
        unsafe { sys::FreeIpoptProblem(self.0.as_ptr()) }
    }
}

/// A pointer to the vector's data, or NULL for an empty vector (Ipopt treats NULL as
/// "absent", and a dangling pointer is never handed to C).
fn ptr_or_null(values: &mut [f64]) -> *mut f64 {
    if values.is_empty() {
        ptr::null_mut()
    } else {
        values.as_mut_ptr()
    }
}

/// Creates the Ipopt problem, applies `settings` in order, solves from `iterate` and frees
/// the problem, all under the process-wide solver lock. Returns Ipopt's status code; the
/// callbacks' failures, timings and counts are left in `session`.
pub(crate) fn run<P: Problem + ?Sized>(
    definition: &mut Definition,
    settings: &[(String, RawValue)],
    session: &mut Session<'_, '_, P>,
    iterate: &mut Iterate,
) -> Result<sys::ApplicationReturnStatus, SolveError> {
    // A poisoned lock only means an earlier solve panicked outside Ipopt; the lock guards
    // no data, so it is safe to go on.
    let _lock = SOLVER_LOCK.lock().unwrap_or_else(PoisonError::into_inner);
    let handle = Handle::create::<P>(definition).ok_or_else(|| {
        SolveError::invalid_problem("Ipopt refused the problem (CreateIpoptProblem returned NULL)")
    })?;

    for (name, value) in settings {
        let refused = |reason: &str| SolveError::InvalidOption {
            name: name.clone(),
            value: value.to_string(),
            reason: reason.to_owned(),
        };
        let keyword = CString::new(name.as_str()).map_err(|_| refused("NUL byte in the name"))?;
        match handle.set_option(&keyword, value) {
            Ok(true) => {}
            Ok(false) if matches!(value, RawValue::Int(_)) => {
                return Err(refused(
                    "Ipopt refused it (unknown option, wrong type or value out of range; \
                     a Number option needs a decimal point, e.g. 1.0)",
                ))
            }
            Ok(false) => {
                return Err(refused(
                    "Ipopt refused it (unknown option, wrong type or value out of range)",
                ))
            }
            Err(_) => return Err(refused("NUL byte in the value")),
        }
    }
    if let Some(scaling) = &definition.scaling {
        if !handle.set_scaling(scaling) {
            return Err(SolveError::invalid_problem(
                "Ipopt refused the scaling factors",
            ));
        }
    }
    if !handle.set_intermediate_callback::<P>() {
        return Err(SolveError::invalid_problem(
            "Ipopt refused the intermediate callback",
        ));
    }

    session.started = Instant::now();
    let user_data: UserDataPtr = ptr::from_mut(session).cast();
    // SAFETY: live handle; x and mult_x_* have n entries, g and mult_g have m (or are NULL
    // when m = 0), obj_val is one Number; all stay valid and untouched by Rust during the
    // call. user_data points to `session`, which outlives the call and is only reached
    // through that pointer while Ipopt runs.
    let code = unsafe {
        sys::IpoptSolve(
            handle.0.as_ptr(),
            iterate.x.as_mut_ptr(),
            ptr_or_null(&mut iterate.g),
            &mut iterate.objective,
            ptr_or_null(&mut iterate.mult_g),
            iterate.mult_x_l.as_mut_ptr(),
            iterate.mult_x_u.as_mut_ptr(),
            user_data,
        )
    };
    session.wall_time = session.started.elapsed();
    drop(handle);
    Ok(code)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::Hs071;
    use crate::{solve, Options, Status};

    /// A panic while the solver lock is held poisons it; later solves must still run.
    #[test]
    fn poisoned_solver_lock_does_not_block_later_solves() {
        let poisoner = std::thread::spawn(|| {
            let _lock = SOLVER_LOCK.lock();
            panic!("poison the solver lock");
        });
        assert!(poisoner.join().is_err());
        assert!(SOLVER_LOCK.is_poisoned());

        let result = solve(&mut Hs071, &Options::default(), None, None).unwrap();
        assert_eq!(result.status, Status::SolveSucceeded);
    }
}
