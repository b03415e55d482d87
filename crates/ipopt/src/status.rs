//! How a solve ended, as Ipopt 3.11 reports it (its `ApplicationReturnStatus`), plus the
//! wall-clock limit this crate enforces itself.

use std::fmt;

use ipopt_sys as sys;

/// Outcome of a solve that ran to an end Ipopt itself chose or was asked to stop at.
///
/// An outcome is not an error: an infeasible problem or an iteration limit is information
/// for the caller. Failures of the program's own callbacks are
/// [`SolveError`](crate::SolveError)s instead.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Status {
    /// Optimal to the requested tolerances (`Solve_Succeeded`).
    SolveSucceeded,
    /// Optimal to the "acceptable" tolerances (`Solved_To_Acceptable_Level`).
    SolvedToAcceptableLevel,
    /// Converged to a point of local infeasibility (`Infeasible_Problem_Detected`).
    InfeasibleProblemDetected,
    /// The step became too small to make progress (`Search_Direction_Becomes_Too_Small`).
    SearchDirectionBecomesTooSmall,
    /// The iterates seem to go to infinity (`Diverging_Iterates`).
    DivergingIterates,
    /// The observer asked to stop (`User_Requested_Stop`).
    UserRequestedStop,
    /// A feasible point was found for a square problem (`Feasible_Point_Found`).
    FeasiblePointFound,
    /// `max_iter` was reached (`Maximum_Iterations_Exceeded`).
    MaximumIterationsExceeded,
    /// The feasibility restoration phase failed (`Restoration_Failed`).
    RestorationFailed,
    /// The linear solver failed on the step (`Error_In_Step_Computation`).
    ErrorInStepComputation,
    /// `max_cpu_time` was reached (`Maximum_CpuTime_Exceeded`).
    MaximumCpuTimeExceeded,
    /// Fewer free variables than equality constraints (`Not_Enough_Degrees_Of_Freedom`).
    NotEnoughDegreesOfFreedom,
    /// Ipopt rejected the problem's definition (`Invalid_Problem_Definition`).
    InvalidProblemDefinition,
    /// Ipopt rejected an option when it started (`Invalid_Option`).
    InvalidOption,
    /// A callback produced NaN or infinity (`Invalid_Number_Detected`).
    InvalidNumberDetected,
    /// Ipopt threw an exception it could not recover from (`Unrecoverable_Exception`).
    UnrecoverableException,
    /// A non-Ipopt exception was thrown (`NonIpopt_Exception_Thrown`).
    NonIpoptExceptionThrown,
    /// Ipopt ran out of memory (`Insufficient_Memory`).
    InsufficientMemory,
    /// Ipopt reached an internal error (`Internal_Error`).
    InternalError,
    /// [`Options::max_wall_time`](crate::Options::max_wall_time) was reached; this crate
    /// stops the solve through the intermediate callback (Ipopt 3.11 has no such option).
    WallTimeExceeded,
}

impl Status {
    /// Every status, in Ipopt's order, with ours last.
    pub const ALL: [Status; 20] = [
        Status::SolveSucceeded,
        Status::SolvedToAcceptableLevel,
        Status::InfeasibleProblemDetected,
        Status::SearchDirectionBecomesTooSmall,
        Status::DivergingIterates,
        Status::UserRequestedStop,
        Status::FeasiblePointFound,
        Status::MaximumIterationsExceeded,
        Status::RestorationFailed,
        Status::ErrorInStepComputation,
        Status::MaximumCpuTimeExceeded,
        Status::NotEnoughDegreesOfFreedom,
        Status::InvalidProblemDefinition,
        Status::InvalidOption,
        Status::InvalidNumberDetected,
        Status::UnrecoverableException,
        Status::NonIpoptExceptionThrown,
        Status::InsufficientMemory,
        Status::InternalError,
        Status::WallTimeExceeded,
    ];

    /// True for a (locally) optimal point: `Solve_Succeeded` or
    /// `Solved_To_Acceptable_Level`.
    pub fn is_success(self) -> bool {
        matches!(
            self,
            Status::SolveSucceeded | Status::SolvedToAcceptableLevel
        )
    }

    /// Ipopt's own word for the status, e.g. `"Solve_Succeeded"`; the wall-clock limit is
    /// `"Maximum_WallTime_Exceeded"`, the name later Ipopt versions use.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::SolveSucceeded => "Solve_Succeeded",
            Status::SolvedToAcceptableLevel => "Solved_To_Acceptable_Level",
            Status::InfeasibleProblemDetected => "Infeasible_Problem_Detected",
            Status::SearchDirectionBecomesTooSmall => "Search_Direction_Becomes_Too_Small",
            Status::DivergingIterates => "Diverging_Iterates",
            Status::UserRequestedStop => "User_Requested_Stop",
            Status::FeasiblePointFound => "Feasible_Point_Found",
            Status::MaximumIterationsExceeded => "Maximum_Iterations_Exceeded",
            Status::RestorationFailed => "Restoration_Failed",
            Status::ErrorInStepComputation => "Error_In_Step_Computation",
            Status::MaximumCpuTimeExceeded => "Maximum_CpuTime_Exceeded",
            Status::NotEnoughDegreesOfFreedom => "Not_Enough_Degrees_Of_Freedom",
            Status::InvalidProblemDefinition => "Invalid_Problem_Definition",
            Status::InvalidOption => "Invalid_Option",
            Status::InvalidNumberDetected => "Invalid_Number_Detected",
            Status::UnrecoverableException => "Unrecoverable_Exception",
            Status::NonIpoptExceptionThrown => "NonIpopt_Exception_Thrown",
            Status::InsufficientMemory => "Insufficient_Memory",
            Status::InternalError => "Internal_Error",
            Status::WallTimeExceeded => "Maximum_WallTime_Exceeded",
        }
    }

    /// The status for an `ApplicationReturnStatus` code, `None` for a code Ipopt 3.11
    /// does not define.
    pub(crate) fn from_code(code: sys::ApplicationReturnStatus) -> Option<Status> {
        let status = match code {
            sys::ApplicationReturnStatus_Solve_Succeeded => Status::SolveSucceeded,
            sys::ApplicationReturnStatus_Solved_To_Acceptable_Level => {
                Status::SolvedToAcceptableLevel
            }
            sys::ApplicationReturnStatus_Infeasible_Problem_Detected => {
                Status::InfeasibleProblemDetected
            }
            sys::ApplicationReturnStatus_Search_Direction_Becomes_Too_Small => {
                Status::SearchDirectionBecomesTooSmall
            }
            sys::ApplicationReturnStatus_Diverging_Iterates => Status::DivergingIterates,
            sys::ApplicationReturnStatus_User_Requested_Stop => Status::UserRequestedStop,
            sys::ApplicationReturnStatus_Feasible_Point_Found => Status::FeasiblePointFound,
            sys::ApplicationReturnStatus_Maximum_Iterations_Exceeded => {
                Status::MaximumIterationsExceeded
            }
            sys::ApplicationReturnStatus_Restoration_Failed => Status::RestorationFailed,
            sys::ApplicationReturnStatus_Error_In_Step_Computation => {
                Status::ErrorInStepComputation
            }
            sys::ApplicationReturnStatus_Maximum_CpuTime_Exceeded => Status::MaximumCpuTimeExceeded,
            sys::ApplicationReturnStatus_Not_Enough_Degrees_Of_Freedom => {
                Status::NotEnoughDegreesOfFreedom
            }
            sys::ApplicationReturnStatus_Invalid_Problem_Definition => {
                Status::InvalidProblemDefinition
            }
            sys::ApplicationReturnStatus_Invalid_Option => Status::InvalidOption,
            sys::ApplicationReturnStatus_Invalid_Number_Detected => Status::InvalidNumberDetected,
            sys::ApplicationReturnStatus_Unrecoverable_Exception => Status::UnrecoverableException,
            sys::ApplicationReturnStatus_NonIpopt_Exception_Thrown => {
                Status::NonIpoptExceptionThrown
            }
            sys::ApplicationReturnStatus_Insufficient_Memory => Status::InsufficientMemory,
            sys::ApplicationReturnStatus_Internal_Error => Status::InternalError,
            _ => return None,
        };
        Some(status)
    }
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_ipopt_code_maps_to_a_status_with_its_own_name() {
        let codes = [
            0, 1, 2, 3, 4, 5, 6, -1, -2, -3, -4, -10, -11, -12, -13, -100, -101, -102, -199,
        ];
        let statuses: Vec<Status> = codes
            .iter()
            .map(|&c| Status::from_code(c).unwrap())
            .collect();
        assert_eq!(statuses, Status::ALL[..19]);
        assert_eq!(Status::from_code(7), None);
        assert_eq!(Status::from_code(-5), None);
        let words: std::collections::HashSet<&str> =
            Status::ALL.iter().map(|s| s.as_str()).collect();
        assert_eq!(words.len(), Status::ALL.len());
    }

    #[test]
    fn only_optimal_outcomes_are_success() {
        let successes: Vec<Status> = Status::ALL.into_iter().filter(|s| s.is_success()).collect();
        assert_eq!(
            successes,
            [Status::SolveSucceeded, Status::SolvedToAcceptableLevel]
        );
        assert_eq!(Status::SolveSucceeded.to_string(), "Solve_Succeeded");
    }
}
