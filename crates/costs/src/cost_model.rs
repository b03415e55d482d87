//! The choice of cost model: a human metabolic model paired with a prosthesis model.

use crate::human;
use crate::muscle::{MuscleParams, MuscleState};
use crate::prosthesis::{ProsthesisCost, ProsthesisCostParams};
use crate::smooth::Smoothing;
use gaitopt_ad::Scalar;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// A cost model (docs/model.md section 5): the human metabolic cost and the prosthesis cost that
/// goes with it. Written in configuration files and on the command line as
/// `alexander-minetti`, `force-squared` or `work`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CostModel {
    /// Alexander-Minetti muscle cost (eq. 2) with torque-squared plus torque-rate-squared
    /// prosthesis cost (eq. 4); the paper's main model.
    #[default]
    AlexanderMinetti,
    /// Scaled muscle-force-squared with torque-squared prosthesis cost (SI eq. S1).
    ForceSquared,
    /// Muscle-fibre work with absolute prosthesis work (SI eq. S2).
    Work,
}

impl CostModel {
    /// Every model, in the order of the paper's Table S5.
    pub const ALL: [CostModel; 3] = [Self::AlexanderMinetti, Self::ForceSquared, Self::Work];

    /// The name used in configuration files (`alexander-minetti`, `force-squared`, `work`).
    pub fn as_str(self) -> &'static str {
        match self {
            Self::AlexanderMinetti => "alexander-minetti",
            Self::ForceSquared => "force-squared",
            Self::Work => "work",
        }
    }

    /// The prosthesis cost paired with this human cost: Alexander-Minetti with
    /// torque² + eps torque-rate², force-squared with torque², work with |work|.
    pub fn prosthesis(self) -> ProsthesisCost {
        match self {
            Self::AlexanderMinetti => ProsthesisCost::TorqueAndRateSquared,
            Self::ForceSquared => ProsthesisCost::TorqueSquared,
            Self::Work => ProsthesisCost::AbsoluteWork,
        }
    }

    /// Human cost rate of one muscle under this model, see [`human::human_cost_rate`].
    #[inline]
    pub fn human_rate<S: Scalar>(
        self,
        params: &MuscleParams,
        state: &MuscleState<S>,
        smoothing: &Smoothing,
    ) -> S {
        human::human_cost_rate(self, params, state, smoothing)
    }

    /// Prosthesis cost rate of the paired model, see [`ProsthesisCost::rate`].
    #[inline]
    pub fn prosthesis_rate<S: Scalar>(
        self,
        params: &ProsthesisCostParams,
        tau: S,
        taudot: S,
        omega: S,
        smoothing: &Smoothing,
    ) -> S {
        self.prosthesis()
            .rate(params, tau, taudot, omega, smoothing)
    }
}

impl fmt::Display for CostModel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A name that is not a [`CostModel`].
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown cost model `{name}`; valid names are: alexander-minetti, force-squared, work")]
pub struct ParseCostModelError {
    /// The rejected name.
    pub name: String,
}

impl FromStr for CostModel {
    type Err = ParseCostModelError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|m| m.as_str() == s)
            .ok_or_else(|| ParseCostModelError { name: s.to_owned() })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for m in CostModel::ALL {
            assert_eq!(m.as_str().parse::<CostModel>().unwrap(), m);
            assert_eq!(m.to_string(), m.as_str());
            let json = serde_json::to_string(&m).unwrap();
            assert_eq!(json, format!("\"{}\"", m.as_str()));
            assert_eq!(serde_json::from_str::<CostModel>(&json).unwrap(), m);
        }
        assert_eq!(CostModel::default(), CostModel::AlexanderMinetti);
    }

    #[test]
    fn unknown_name_lists_valid_names() {
        for bad in ["", "AlexanderMinetti", "force_squared", "metabolic", "Work"] {
            let err = bad.parse::<CostModel>().unwrap_err();
            assert_eq!(err.name, bad);
            let msg = err.to_string();
            for m in CostModel::ALL {
                assert!(msg.contains(m.as_str()), "{msg}");
            }
            assert!(msg.contains(&format!("`{bad}`")), "{msg}");
        }
        assert!(serde_json::from_str::<CostModel>("\"force_squared\"").is_err());
    }

    #[test]
    fn pairing() {
        assert_eq!(
            CostModel::AlexanderMinetti.prosthesis(),
            ProsthesisCost::TorqueAndRateSquared
        );
        assert_eq!(
            CostModel::ForceSquared.prosthesis(),
            ProsthesisCost::TorqueSquared
        );
        assert_eq!(CostModel::Work.prosthesis(), ProsthesisCost::AbsoluteWork);
    }
}
