//! The certification keys of a sweep file (`certify`, `certify_rounds`, `certify_margin`,
//! `certify_explore_rounds`, `certify_follow_margin`) and their limits.

use super::{invalid, SpecError};

/// The certification settings of a sweep file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CertifySettings {
    /// Whether to check and repair the front after the chains (`certify`, default true).
    pub enabled: bool,
    /// Most rounds of re-solves (`certify_rounds`, default
    /// [`crate::certify::DEFAULT_ROUNDS`], 0 ..= [`MAX_CERTIFY_ROUNDS`]; 0 checks and marks
    /// the jobs without re-solving any).
    pub rounds: usize,
    /// Relative margin of the dominance check (`certify_margin`, default
    /// [`crate::certify::DEFAULT_MARGIN`], 0 <= margin <= [`MAX_CERTIFY_MARGIN`]): job i is
    /// beaten by a solution only when that solution's objective under i's weights is below
    /// `J_i - margin |J_i|`.
    pub margin: f64,
    /// The rounds in which neighbour starts are planned (`certify_explore_rounds`, default
    /// every round, 0 ..= [`MAX_CERTIFY_ROUNDS`]): after them a round re-solves only the
    /// jobs that another solution beats, so that certification ends once the dominance
    /// repairs do (0: no neighbour starts at all).
    pub explore_rounds: usize,
    /// After the exploring rounds, a job whose current solution is a re-solve that lowered
    /// its objective by more than this fraction is offered to its neighbours along the
    /// other varied numeric keys (mass, speed) that were not tried from it, in the next
    /// round (`certify_follow_margin`, `0 < f < 1`; absent: never). Those neighbours are
    /// other problems, so no dominance check can see what the moved solution offers them;
    /// only a start from it can.
    pub follow_margin: Option<f64>,
}

impl Default for CertifySettings {
    fn default() -> Self {
        Self {
            enabled: true,
            rounds: crate::certify::DEFAULT_ROUNDS,
            margin: crate::certify::DEFAULT_MARGIN,
            explore_rounds: MAX_CERTIFY_ROUNDS,
            follow_margin: None,
        }
    }
}

/// Largest `certify_rounds` allowed.
pub const MAX_CERTIFY_ROUNDS: usize = 100;
/// Largest `certify_margin` allowed.
pub const MAX_CERTIFY_MARGIN: f64 = 0.1;

/// The certification keys as the file gives them, each optional.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct RawCertify {
    pub(super) enabled: Option<bool>,
    pub(super) rounds: Option<i64>,
    pub(super) explore_rounds: Option<i64>,
    pub(super) margin: Option<f64>,
    pub(super) follow_margin: Option<f64>,
}

/// A count of rounds, `0 ..= MAX_CERTIFY_ROUNDS`, from `key`'s value; `zero` says what 0
/// means.
fn rounds_count(key: &str, value: i64, zero: &str) -> Result<usize, SpecError> {
    usize::try_from(value)
        .ok()
        .filter(|r| *r <= MAX_CERTIFY_ROUNDS)
        .ok_or_else(|| {
            invalid(
                key,
                value,
                &format!("a whole number 0 <= {key} <= {MAX_CERTIFY_ROUNDS} (0: {zero})"),
            )
        })
}

/// The settings from the file's keys: each optional, the rounds and margins within their
/// limits.
pub(super) fn certify_settings(raw: RawCertify) -> Result<CertifySettings, SpecError> {
    let mut certify = CertifySettings::default();
    if let Some(enabled) = raw.enabled {
        certify.enabled = enabled;
    }
    if let Some(rounds) = raw.rounds {
        certify.rounds = rounds_count(
            "certify_rounds",
            rounds,
            "check and mark the jobs without re-solving",
        )?;
    }
    if let Some(explore) = raw.explore_rounds {
        certify.explore_rounds = rounds_count(
            "certify_explore_rounds",
            explore,
            "no neighbour starts, only the repairs of beaten jobs",
        )?;
    }
    if let Some(margin) = raw.margin {
        if !(0.0..=MAX_CERTIFY_MARGIN).contains(&margin) {
            return Err(invalid(
                "certify_margin",
                margin,
                &format!("a relative margin 0 <= certify_margin <= {MAX_CERTIFY_MARGIN}"),
            ));
        }
        certify.margin = margin;
    }
    if let Some(follow) = raw.follow_margin {
        if !(follow > 0.0 && follow < 1.0) {
            return Err(invalid(
                "certify_follow_margin",
                follow,
                "a fraction 0 < certify_follow_margin < 1 of the moved job's objective \
                 (leave it out to offer moved solutions only in the exploring rounds)",
            ));
        }
        certify.follow_margin = Some(follow);
    }
    Ok(certify)
}
