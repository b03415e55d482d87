//! Solver settings: the Ipopt options gaitopt uses, typed, documented and validated, plus
//! a raw escape hatch for the rest.
//!
//! Field names are Ipopt's own option names (snake_case) and choice values are Ipopt's
//! words (`"limited-memory"`, `"first-order"`), so a configuration file reads like Ipopt's
//! documentation. Defaults are Ipopt 3.11's, except `print_level` (0: silent).

use std::fmt;
use std::path::PathBuf;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

/// A string option given to the wrong enum, e.g. `"ma97"` as a linear solver.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown {what} `{value}`; valid names: {}", .valid.join(", "))]
pub struct ParseChoiceError {
    /// What was being parsed, e.g. "linear solver".
    pub what: &'static str,
    /// The rejected text.
    pub value: String,
    /// The accepted words.
    pub valid: Vec<&'static str>,
}

/// Declares an enum whose values are Ipopt words, with `as_str`, `FromStr` and serde
/// through those words.
macro_rules! ipopt_choice {
    (
        $(#[$meta:meta])*
        pub enum $name:ident ($what:literal) {
            $( $(#[$vmeta:meta])* $variant:ident => $word:literal, )+
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
        #[serde(try_from = "String", into = "&'static str")]
        pub enum $name {
            $( $(#[$vmeta])* $variant, )+
        }

        impl $name {
            /// Every choice.
            pub const ALL: &'static [$name] = &[$($name::$variant),+];

            /// Ipopt's word for this choice.
            pub fn as_str(self) -> &'static str {
                match self {
                    $( $name::$variant => $word, )+
                }
            }
        }

        impl FromStr for $name {
            type Err = ParseChoiceError;

            fn from_str(text: &str) -> Result<Self, Self::Err> {
                $name::ALL
                    .iter()
                    .copied()
                    .find(|choice| choice.as_str() == text)
                    .ok_or_else(|| ParseChoiceError {
                        what: $what,
                        value: text.to_owned(),
                        valid: $name::ALL.iter().map(|choice| choice.as_str()).collect(),
                    })
            }
        }

        impl TryFrom<String> for $name {
            type Error = ParseChoiceError;

            fn try_from(text: String) -> Result<Self, Self::Error> {
                text.parse()
            }
        }

        impl From<$name> for &'static str {
            fn from(choice: $name) -> Self {
                choice.as_str()
            }
        }

        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.as_str())
            }
        }
    };
}

ipopt_choice! {
    /// Where second derivatives come from (Ipopt `hessian_approximation`).
    pub enum Hessian ("Hessian mode") {
        /// The problem's own Hessian of the Lagrangian. A problem whose
        /// `hessian_structure` is `None` is solved with limited-memory whatever this says.
        #[default]
        Exact => "exact",
        /// Ipopt's L-BFGS approximation; the problem's Hessian callbacks are never called.
        LimitedMemory => "limited-memory",
    }
}

ipopt_choice! {
    /// The sparse symmetric indefinite solver (Ipopt `linear_solver`).
    ///
    /// Debian's Ipopt has MUMPS only; the HSL solvers (ma27, ma57, ma77, ma86, ma97) and
    /// Pardiso are missing, and asking for one aborts the whole process, so they are not
    /// offered here and are refused in [`Options::raw`] too.
    pub enum LinearSolver ("linear solver") {
        /// MUMPS (sequential build).
        #[default]
        Mumps => "mumps",
    }
}

ipopt_choice! {
    /// How the barrier parameter is updated (Ipopt `mu_strategy`).
    pub enum MuStrategy ("barrier strategy") {
        /// Fiacco-McCormick: decrease mu once a barrier problem is solved well enough.
        #[default]
        Monotone => "monotone",
        /// Choose mu afresh every iteration; often fewer iterations on large problems.
        Adaptive => "adaptive",
    }
}

ipopt_choice! {
    /// Ipopt's finite-difference check of the problem's derivatives at the starting point
    /// (Ipopt `derivative_test`). Its report is printed only with `print_level` >= 4.
    pub enum DerivativeTest ("derivative test") {
        /// No check.
        #[default]
        None => "none",
        /// Check the gradient and the constraint Jacobian.
        FirstOrder => "first-order",
        /// Check first derivatives and the Hessian (needs an exact Hessian).
        SecondOrder => "second-order",
    }
}

/// A raw Ipopt option value, typed as Ipopt's three option kinds.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum RawValue {
    /// A string option (`AddIpoptStrOption`), e.g. `"adaptive"` or `"yes"`.
    Str(String),
    /// An integer option (`AddIpoptIntOption`).
    Int(i32),
    /// A numeric option (`AddIpoptNumOption`).
    Num(f64),
}

impl fmt::Display for RawValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RawValue::Str(text) => f.write_str(text),
            RawValue::Int(value) => write!(f, "{value}"),
            RawValue::Num(value) => write!(f, "{value:e}"),
        }
    }
}

impl From<&str> for RawValue {
    fn from(text: &str) -> Self {
        RawValue::Str(text.to_owned())
    }
}

impl From<String> for RawValue {
    fn from(text: String) -> Self {
        RawValue::Str(text)
    }
}

impl From<i32> for RawValue {
    fn from(value: i32) -> Self {
        RawValue::Int(value)
    }
}

impl From<f64> for RawValue {
    fn from(value: f64) -> Self {
        RawValue::Num(value)
    }
}

impl<'de> Deserialize<'de> for RawValue {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_any(RawValueVisitor)
    }
}

struct RawValueVisitor;

impl serde::de::Visitor<'_> for RawValueVisitor {
    type Value = RawValue;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("an Ipopt option value: a string, a 32-bit integer, a number or a boolean")
    }

    fn visit_bool<E: serde::de::Error>(self, value: bool) -> Result<RawValue, E> {
        Ok(RawValue::Str(if value { "yes" } else { "no" }.to_owned()))
    }

    fn visit_i64<E: serde::de::Error>(self, value: i64) -> Result<RawValue, E> {
        i32::try_from(value)
            .map(RawValue::Int)
            .map_err(|_| E::custom(format!("integer {value} does not fit Ipopt's 32-bit Int")))
    }

    fn visit_u64<E: serde::de::Error>(self, value: u64) -> Result<RawValue, E> {
        i32::try_from(value)
            .map(RawValue::Int)
            .map_err(|_| E::custom(format!("integer {value} does not fit Ipopt's 32-bit Int")))
    }

    fn visit_f64<E: serde::de::Error>(self, value: f64) -> Result<RawValue, E> {
        Ok(RawValue::Num(value))
    }

    fn visit_str<E: serde::de::Error>(self, value: &str) -> Result<RawValue, E> {
        Ok(RawValue::Str(value.to_owned()))
    }
}

/// Ipopt settings for one solve. Every field has Ipopt 3.11's default unless it says
/// otherwise; [`Options::validate`] checks the ranges.
///
/// In a configuration file (TOML shown):
///
/// ```toml
/// tol = 1e-6
/// hessian = "limited-memory"
/// max_wall_time = 600.0
/// raw = { nlp_scaling_method = "none", max_soc = 0 }
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Options {
    /// Relative convergence tolerance on the scaled NLP error (`tol`), > 0.
    pub tol: f64,
    /// Absolute tolerance on the constraint violation (`constr_viol_tol`), > 0.
    pub constr_viol_tol: f64,
    /// Absolute tolerance on the dual infeasibility (`dual_inf_tol`), > 0.
    pub dual_inf_tol: f64,
    /// Absolute tolerance on the complementarity (`compl_inf_tol`), > 0.
    pub compl_inf_tol: f64,
    /// "Acceptable" tolerance: stop after `acceptable_iter` iterations below it
    /// (`acceptable_tol`), > 0.
    pub acceptable_tol: f64,
    /// Consecutive acceptable iterations before stopping (`acceptable_iter`); 0 disables
    /// the acceptable test.
    pub acceptable_iter: u32,
    /// Constraint violation allowed for an acceptable point (`acceptable_constr_viol_tol`),
    /// > 0.
    pub acceptable_constr_viol_tol: f64,
    /// Iteration limit (`max_iter`).
    pub max_iter: u32,
    /// Wall-clock limit in seconds, checked once per iteration by this crate; `None` for
    /// no limit. Reaching it ends with [`Status::WallTimeExceeded`](crate::Status).
    pub max_wall_time: Option<f64>,
    /// CPU-time limit in seconds (`max_cpu_time`); `None` keeps Ipopt's 1e6.
    pub max_cpu_time: Option<f64>,
    /// Console output level (`print_level`), 0 to 12. Default 0 (silent, not Ipopt's 5);
    /// Ipopt's banner is always suppressed (`sb yes`).
    pub print_level: u8,
    /// Also write Ipopt's log to this file (`output_file`); `None` for no file.
    pub output_file: Option<PathBuf>,
    /// Output level of `output_file` (`file_print_level`), 0 to 12.
    pub file_print_level: u8,
    /// Exact or limited-memory Hessian (`hessian_approximation`).
    pub hessian: Hessian,
    /// Correction pairs kept by L-BFGS (`limited_memory_max_history`).
    pub limited_memory_max_history: u32,
    /// Linear solver (`linear_solver`); MUMPS is the only one here.
    pub linear_solver: LinearSolver,
    /// Barrier parameter update (`mu_strategy`).
    pub mu_strategy: MuStrategy,
    /// Initial barrier parameter (`mu_init`), > 0.
    pub mu_init: f64,
    /// Minimum absolute distance of the starting point from its bounds (`bound_push`), > 0.
    pub bound_push: f64,
    /// Minimum relative distance of the starting point from its bounds (`bound_frac`),
    /// in (0, 0.5].
    pub bound_frac: f64,
    /// Relative relaxation of every bound inside Ipopt (`bound_relax_factor`), >= 0. The
    /// final `x` is put back within the original bounds, but the reported objective is
    /// Ipopt's, at the relaxed point; 0 makes both agree exactly.
    pub bound_relax_factor: f64,
    /// Finite-difference check of the derivatives at the start (`derivative_test`).
    pub derivative_test: DerivativeTest,
    /// Relative perturbation of the derivative test (`derivative_test_perturbation`), > 0.
    pub derivative_test_perturbation: f64,
    /// Relative error the derivative test reports as wrong (`derivative_test_tol`), > 0.
    pub derivative_test_tol: f64,
    /// Print every checked entry, not only the wrong ones (`derivative_test_print_all`).
    pub derivative_test_print_all: bool,
    /// Start from given multipliers (`warm_start_init_point`). `solve` turns this on by
    /// itself when it is passed multipliers; without them Ipopt starts from zero
    /// multipliers pushed off the bounds.
    pub warm_start: bool,
    /// Bound push of the primal warm start (`warm_start_bound_push`), > 0.
    pub warm_start_bound_push: f64,
    /// Bound push of the warm-start multipliers (`warm_start_mult_bound_push`), > 0.
    pub warm_start_mult_bound_push: f64,
    /// Further Ipopt options by name, applied last (so they override the fields above).
    /// In TOML either a table `{ name = value }` or a list of `[name, value]` pairs;
    /// `true`/`false` become `"yes"`/`"no"`; give a Number option a decimal point (`1.0`),
    /// as Ipopt refuses an integer for it. Settings that need the missing HSL library (a
    /// `linear_solver` other than `mumps`, `nlp_scaling_method = "equilibration-based"`)
    /// are refused, since Ipopt would abort the process.
    #[serde(deserialize_with = "deserialize_raw")]
    pub raw: Vec<(String, RawValue)>,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            tol: 1e-8,
            constr_viol_tol: 1e-4,
            dual_inf_tol: 1.0,
            compl_inf_tol: 1e-4,
            acceptable_tol: 1e-6,
            acceptable_iter: 15,
            acceptable_constr_viol_tol: 1e-2,
            max_iter: 3000,
            max_wall_time: None,
            max_cpu_time: None,
            print_level: 0,
            output_file: None,
            file_print_level: 5,
            hessian: Hessian::Exact,
            limited_memory_max_history: 6,
            linear_solver: LinearSolver::Mumps,
            mu_strategy: MuStrategy::Monotone,
            mu_init: 0.1,
            bound_push: 1e-2,
            bound_frac: 1e-2,
            bound_relax_factor: 1e-8,
            derivative_test: DerivativeTest::None,
            derivative_test_perturbation: 1e-8,
            derivative_test_tol: 1e-4,
            derivative_test_print_all: false,
            warm_start: false,
            warm_start_bound_push: 1e-3,
            warm_start_mult_bound_push: 1e-3,
            raw: Vec::new(),
        }
    }
}

/// An option outside its allowed range, or one Ipopt refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("invalid Ipopt option `{name}` = {value}: {reason}")]
pub struct OptionsError {
    /// The option's name, as written in a configuration file.
    pub name: String,
    /// The rejected value, as text.
    pub value: String,
    /// The allowed range, or why it was refused.
    pub reason: String,
}

impl OptionsError {
    fn new(name: &str, value: impl fmt::Display, reason: impl Into<String>) -> Self {
        Self {
            name: name.to_owned(),
            value: value.to_string(),
            reason: reason.into(),
        }
    }
}

/// Largest Ipopt `Int`.
const INT_MAX: u32 = i32::MAX as u32;
/// Ipopt's print levels run from 0 (J_NONE) to 12 (J_ALL).
const MAX_PRINT_LEVEL: u8 = 12;

impl Options {
    /// Checks every field against its allowed range; the error names the field, the
    /// value and the range.
    pub fn validate(&self) -> Result<(), OptionsError> {
        let positive = [
            ("tol", self.tol),
            ("constr_viol_tol", self.constr_viol_tol),
            ("dual_inf_tol", self.dual_inf_tol),
            ("compl_inf_tol", self.compl_inf_tol),
            ("acceptable_tol", self.acceptable_tol),
            (
                "acceptable_constr_viol_tol",
                self.acceptable_constr_viol_tol,
            ),
            ("mu_init", self.mu_init),
            ("bound_push", self.bound_push),
            (
                "derivative_test_perturbation",
                self.derivative_test_perturbation,
            ),
            ("derivative_test_tol", self.derivative_test_tol),
            ("warm_start_bound_push", self.warm_start_bound_push),
            (
                "warm_start_mult_bound_push",
                self.warm_start_mult_bound_push,
            ),
        ];
        let optional_positive = [
            ("max_wall_time", self.max_wall_time),
            ("max_cpu_time", self.max_cpu_time),
        ];
        let positive = positive.into_iter().chain(
            optional_positive
                .into_iter()
                .filter_map(|(n, v)| v.map(|v| (n, v))),
        );
        for (name, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(OptionsError::new(name, value, "must be finite and > 0"));
            }
        }
        if !(self.bound_relax_factor.is_finite() && self.bound_relax_factor >= 0.0) {
            return Err(OptionsError::new(
                "bound_relax_factor",
                self.bound_relax_factor,
                "must be finite and >= 0",
            ));
        }
        if !(self.bound_frac > 0.0 && self.bound_frac <= 0.5) {
            return Err(OptionsError::new(
                "bound_frac",
                self.bound_frac,
                "must be in (0, 0.5]",
            ));
        }
        for (name, level) in [
            ("print_level", self.print_level),
            ("file_print_level", self.file_print_level),
        ] {
            if level > MAX_PRINT_LEVEL {
                return Err(OptionsError::new(name, level, "must be in 0..=12"));
            }
        }
        for (name, count) in [
            ("max_iter", self.max_iter),
            ("acceptable_iter", self.acceptable_iter),
            (
                "limited_memory_max_history",
                self.limited_memory_max_history,
            ),
        ] {
            if count > INT_MAX {
                return Err(OptionsError::new(
                    name,
                    count,
                    format!("must be in 0..={INT_MAX}"),
                ));
            }
        }
        if let Some(path) = &self.output_file {
            if path
                .to_str()
                .is_none_or(|text| text.is_empty() || text.contains('\0'))
            {
                return Err(OptionsError::new(
                    "output_file",
                    path.display(),
                    "must be a non-empty UTF-8 path without NUL bytes",
                ));
            }
        }
        for (name, value) in &self.raw {
            validate_raw(name, value)?;
        }
        Ok(())
    }

    /// The Ipopt settings for the typed fields, in the order they are applied; the raw
    /// options and the settings that depend on the problem are not included.
    pub(crate) fn ipopt_settings(&self) -> Vec<(&'static str, RawValue)> {
        let yes_no = |flag: bool| RawValue::from(if flag { "yes" } else { "no" });
        let mut settings = vec![
            ("print_level", RawValue::Int(self.print_level.into())),
            ("tol", self.tol.into()),
            ("constr_viol_tol", self.constr_viol_tol.into()),
            ("dual_inf_tol", self.dual_inf_tol.into()),
            ("compl_inf_tol", self.compl_inf_tol.into()),
            ("acceptable_tol", self.acceptable_tol.into()),
            ("acceptable_iter", int(self.acceptable_iter)),
            (
                "acceptable_constr_viol_tol",
                self.acceptable_constr_viol_tol.into(),
            ),
            ("max_iter", int(self.max_iter)),
            ("hessian_approximation", self.hessian.as_str().into()),
            (
                "limited_memory_max_history",
                int(self.limited_memory_max_history),
            ),
            ("linear_solver", self.linear_solver.as_str().into()),
            ("mu_strategy", self.mu_strategy.as_str().into()),
            ("mu_init", self.mu_init.into()),
            ("bound_push", self.bound_push.into()),
            ("bound_frac", self.bound_frac.into()),
            ("bound_relax_factor", self.bound_relax_factor.into()),
            ("derivative_test", self.derivative_test.as_str().into()),
            (
                "derivative_test_perturbation",
                self.derivative_test_perturbation.into(),
            ),
            ("derivative_test_tol", self.derivative_test_tol.into()),
            (
                "derivative_test_print_all",
                yes_no(self.derivative_test_print_all),
            ),
            ("warm_start_init_point", yes_no(self.warm_start)),
            ("warm_start_bound_push", self.warm_start_bound_push.into()),
            (
                "warm_start_mult_bound_push",
                self.warm_start_mult_bound_push.into(),
            ),
        ];
        if let Some(seconds) = self.max_cpu_time {
            settings.push(("max_cpu_time", seconds.into()));
        }
        if let Some(path) = self.output_file.as_ref().and_then(|p| p.to_str()) {
            settings.push(("output_file", path.into()));
            settings.push((
                "file_print_level",
                RawValue::Int(self.file_print_level.into()),
            ));
        }
        settings
    }
}

/// A count already checked to fit Ipopt's `Int` (larger ones saturate).
fn int(count: u32) -> RawValue {
    RawValue::Int(i32::try_from(count).unwrap_or(i32::MAX))
}

fn validate_raw(name: &str, value: &RawValue) -> Result<(), OptionsError> {
    let label = format!("raw.{name}");
    if name.is_empty() || name.contains(|c: char| c.is_whitespace() || c == '\0') {
        return Err(OptionsError::new(
            &label,
            value,
            "an option name must be non-empty, without spaces or NUL bytes",
        ));
    }
    match value {
        RawValue::Str(text) if text.contains('\0') => Err(OptionsError::new(
            &label,
            value,
            "must not contain NUL bytes",
        )),
        RawValue::Num(number) if !number.is_finite() => {
            Err(OptionsError::new(&label, value, "must be finite"))
        }
        _ => match aborting_setting(name, value) {
            Some(reason) => Err(OptionsError::new(&label, value, reason)),
            None => Ok(()),
        },
    }
}

/// Settings that make Debian's Ipopt abort the whole process (it tries to load the HSL
/// library it was built without), with the reason they are refused.
fn aborting_setting(name: &str, value: &RawValue) -> Option<&'static str> {
    let text = match value {
        RawValue::Str(text) => text.as_str(),
        _ => return None,
    };
    match (name, text) {
        ("linear_solver", solver) if solver != LinearSolver::Mumps.as_str() => {
            Some("only `mumps` is available in this Ipopt build (no HSL or Pardiso)")
        }
        ("nlp_scaling_method", "equilibration-based") => {
            Some("needs HSL's MC19, which this Ipopt build lacks (it would abort the process)")
        }
        _ => None,
    }
}

/// Accepts `raw` as a table `{ name = value, ... }` or as a list of `[name, value]` pairs.
fn deserialize_raw<'de, D>(deserializer: D) -> Result<Vec<(String, RawValue)>, D::Error>
where
    D: serde::Deserializer<'de>,
{
    struct RawVisitor;

    impl<'de> serde::de::Visitor<'de> for RawVisitor {
        type Value = Vec<(String, RawValue)>;

        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            f.write_str("a table of Ipopt options or a list of [name, value] pairs")
        }

        fn visit_map<A: serde::de::MapAccess<'de>>(
            self,
            mut map: A,
        ) -> Result<Self::Value, A::Error> {
            let mut entries = Vec::new();
            while let Some(entry) = map.next_entry()? {
                entries.push(entry);
            }
            Ok(entries)
        }

        fn visit_seq<A: serde::de::SeqAccess<'de>>(
            self,
            mut seq: A,
        ) -> Result<Self::Value, A::Error> {
            let mut entries = Vec::new();
            while let Some(entry) = seq.next_element()? {
                entries.push(entry);
            }
            Ok(entries)
        }
    }

    deserializer.deserialize_any(RawVisitor)
}

#[cfg(test)]
mod tests;
