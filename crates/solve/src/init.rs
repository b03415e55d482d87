//! `--init` starts: files and folders of solutions, and solutions of a different model
//! with the same coordinates, phases and segments mapped onto this problem.
//!
//! Mapping from another model (e.g. the non-amputee's 16 muscles onto the amputee's 13
//! muscles and ankle motor): phase durations and states are copied as they are; each
//! muscle force is taken from the source muscle of the same name (without its leg suffix,
//! `_bio`, `_right`, ...) on the leg at the same position (first leg = first leg), as a
//! force (scaled by the two `F_iso`); a muscle with no counterpart starts at 2% of
//! `F_iso`; coordinates compare with the legs renamed by position (`hip_right` = `hip_bio`); the actuator's torque is the net torque of the source muscles that have no
//! counterpart at the actuator's ankle (sum of moment arm x force), divided by the torque
//! limit and clipped to +-1. Multipliers are dropped (the problem's rows differ).
//!
//! A solution at another walking speed is replayed at this problem's speed
//! ([`replay_at_speed`]): the same strides in another time, its phase durations times
//! `v_from / v` and its velocities times `v / v_from`. The optima of Fig. 4B keep their
//! stride length within 10% from 0.7 to 1.5 m/s while their stride time halves, so this
//! start is nearer the optimum than the gait at its old pace, which misses the speed row
//! by the whole speed difference.

use crate::config::Config;
use crate::run::WarmStart;
use gaitopt_results::solution::Layout;
use gaitopt_results::{ResultsError, SolutionFile};
use gaitopt_transcription::GaitProblem;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Why an `--init` path gives no start.
#[derive(Debug, Error)]
pub enum InitError {
    /// A folder that cannot be listed.
    #[error("cannot read folder {path}: {source}")]
    Folder {
        /// The folder.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// A folder with no solution in it or one level down.
    #[error("{}: no solution.json in the folder or its sub-folders", path.display())]
    NoSolution {
        /// The folder.
        path: PathBuf,
    },
    /// A file that is not a readable solution file (names the file and the field).
    #[error(transparent)]
    Read(#[from] ResultsError),
    /// A solution of another problem that cannot be mapped onto this one.
    #[error("{}: {reason}", path.display())]
    Unmappable {
        /// The solution file.
        path: PathBuf,
        /// What does not match.
        reason: MapError,
    },
}

/// What keeps a solution of another model from mapping onto this problem.
#[derive(Debug, Error)]
pub enum MapError {
    /// The file has no `layout`.
    #[error("no layout to map from")]
    NoLayout,
    /// Phases, segments or states differ.
    #[error(
        "cannot map {from_phases} phases x {from_segments} segments with {from_nx} states onto \
         {phases} x {segments} with {nx} (only the muscles and actuators may differ)"
    )]
    Shape {
        /// The file's phases.
        from_phases: usize,
        /// The file's segments per phase.
        from_segments: usize,
        /// The file's state size.
        from_nx: usize,
        /// This problem's phases.
        phases: usize,
        /// This problem's segments per phase.
        segments: usize,
        /// This problem's state size.
        nx: usize,
    },
    /// The coordinates differ even with the legs renamed by position.
    #[error("the coordinates {from:?} are not this model's {model:?} (legs renamed by position)")]
    Coordinates {
        /// The file's coordinates.
        from: Vec<String>,
        /// This model's coordinates.
        model: Vec<String>,
    },
    /// The decision vector's length is not its layout's.
    #[error("the decision vector does not match its layout")]
    Vector,
}

/// Muscle force of a target muscle with no source counterpart, fraction of `F_iso`.
const MISSING_MUSCLE: f64 = 0.02;

/// The solution files named by `paths`: each file as it is, and for each folder its own
/// `solution.json` and every `*/solution.json` one level down (sorted by name).
pub fn expand(paths: &[PathBuf]) -> Result<Vec<PathBuf>, InitError> {
    let mut out = Vec::new();
    for p in paths {
        if p.is_dir() {
            let own = p.join("solution.json");
            if own.is_file() {
                out.push(own.clone());
            }
            let mut subs: Vec<PathBuf> = std::fs::read_dir(p)
                .map_err(|source| InitError::Folder {
                    path: p.clone(),
                    source,
                })?
                .filter_map(|e| e.ok().map(|e| e.path().join("solution.json")))
                .filter(|f| f.is_file())
                .collect();
            subs.sort();
            if subs.is_empty() && !own.is_file() {
                return Err(InitError::NoSolution { path: p.clone() });
            }
            out.extend(subs);
        } else {
            out.push(p.clone());
        }
    }
    Ok(out)
}

/// Reads `path` as a start of `problem`: as it is when its decision vector fits, else
/// mapped from its model (see the module documentation).
pub fn read_init(
    path: &Path,
    config: &Config,
    problem: &GaitProblem,
) -> Result<WarmStart, InitError> {
    let doc = SolutionFile::read(path)?;
    let mut start = crate::solution::warm_start_of(&doc);
    if start.x.len() == problem.layout().len() {
        start.source_lambda = crate::predict::same_but_lambda(&doc.problem, config);
    } else if let Some(other) = other_params(&doc, &start.x, problem) {
        start = other;
    } else {
        start = map_model(&doc, &start.x, problem).map_err(|reason| InitError::Unmappable {
            path: path.to_path_buf(),
            reason,
        })?;
    }
    replay_at_speed(&mut start, doc.summary.speed, problem);
    Ok(start)
}

/// Relative speed difference below which a start is taken at its own pace.
const SAME_SPEED: f64 = 1e-9;

/// `start`, a solution walking at the non-dimensional speed `from`, replayed at
/// `problem.speed`: every phase duration times `a = from / problem.speed` (within the
/// duration bounds), every coordinate velocity divided by `a`; positions, forces and torques
/// as they were. The speed row then holds as it did, and the kinematics are the same
/// strides in another time; what changes is the dynamics' balance against gravity, which
/// the solve restores. The start is then no solution of this problem (`replayed_from`):
/// its seed takes the cold path from the intermediate stage (`strategy.middle_substeps`;
/// the one-sub-step stage when there is none) to the full problem, and the multipliers are
/// dropped. A warm re-solve from them ran its 300 iterations to no optimum, and the full
/// problem straight from the point took more iterations to a worse optimum than the
/// one-sub-step stage first (docs/sweeps.md, "Starts from another speed"); the
/// intermediate stage first took 24% less time than the one-sub-step stage (docs/solve.md).
/// Nothing changes when `from` is not a finite positive speed or equals this one.
pub fn replay_at_speed(start: &mut WarmStart, from: f64, problem: &GaitProblem) {
    let a = from / problem.speed;
    if !(from > 0.0 && a.is_finite()) || (a - 1.0).abs() <= SAME_SPEED {
        return;
    }
    let layout = problem.layout();
    let nq = problem.model.nq();
    let (lo, hi) = problem.duration_bounds;
    for k in 0..layout.phases {
        let d = &mut start.x[layout.duration(k)];
        *d = (*d * a).clamp(lo, hi);
    }
    for node in layout.all_nodes() {
        let state = layout.state(node);
        for v in &mut start.x[state.start + nq..state.end] {
            *v /= a;
        }
    }
    start.multipliers = None;
    start.source_lambda = None;
    // a guess of this problem, not a neighbour whose integration needed refining
    start.refined_substeps = None;
    start.replayed_from = Some(from);
}

/// The nodes of `x` (a solution of the same model and grid) with the parameters after
/// the nodes that `problem` has: an ideal-torque (robotic) solution as the start of an
/// impedance problem gets the law fitted to its node torques, an impedance solution as
/// the start of a robotic problem loses its law's parameters. The multipliers are
/// dropped (the rows differ). `None` when the nodes do not fit.
fn other_params(doc: &SolutionFile, x: &[f64], problem: &GaitProblem) -> Option<WarmStart> {
    let layout = problem.layout();
    let from = doc.layout.as_ref()?;
    let same = from.phases == layout.phases
        && from.segments == layout.segments
        && from.nx == layout.nx
        && from.nu == layout.nu;
    let nodes = layout.params_start();
    if !same || x.len() < nodes || doc.coordinates != problem.model.coordinate_names() {
        return None;
    }
    let mut z = x[..nodes].to_vec();
    z.resize(layout.len(), 0.0);
    gaitopt_transcription::impedance::fill_initial_params(problem, &mut z);
    Some(WarmStart {
        x: z,
        multipliers: None,
        source_lambda: None,
        replayed_from: None,
        refined_substeps: None,
    })
}

/// Source muscle as stored in a solution file.
struct SourceMuscle {
    base: String,
    leg: usize,
    f_iso: f64,
    ankle_arm: f64,
}

/// Maps the decision vector `x` of the solution `doc` onto `problem`.
fn map_model(doc: &SolutionFile, x: &[f64], problem: &GaitProblem) -> Result<WarmStart, MapError> {
    let layout = problem.layout();
    let model = &problem.model;
    let Some(Layout {
        phases,
        segments,
        nx,
        nu,
        ..
    }) = doc.layout
    else {
        return Err(MapError::NoLayout);
    };
    if phases != layout.phases || segments != layout.segments || nx != layout.nx {
        return Err(MapError::Shape {
            from_phases: phases,
            from_segments: segments,
            from_nx: nx,
            phases: layout.phases,
            segments: layout.segments,
            nx: layout.nx,
        });
    }
    let coords: Vec<&str> = doc.coordinates.iter().map(String::as_str).collect();
    let legs: Vec<&str> = doc.legs.iter().map(String::as_str).collect();
    // coordinates compare by name with the legs renamed by position (hip_right = hip_bio)
    let renamed: Vec<String> = coords
        .iter()
        .map(|c| {
            legs.iter()
                .zip(model.legs())
                .find_map(|(l, t)| {
                    c.strip_suffix(l)
                        .and_then(|b| b.strip_suffix('_'))
                        .map(|b| format!("{b}_{}", t.name))
                })
                .unwrap_or_else(|| c.to_string())
        })
        .collect();
    if renamed != model.coordinate_names() {
        return Err(MapError::Coordinates {
            from: doc.coordinates.clone(),
            model: model.coordinate_names().to_vec(),
        });
    }
    let src: Vec<SourceMuscle> = doc
        .muscles
        .iter()
        .map(|m| {
            let name = m.name.as_str();
            let leg_name = m.leg.as_str();
            let leg = legs
                .iter()
                .position(|l| *l == leg_name)
                .unwrap_or(usize::MAX);
            SourceMuscle {
                base: base_name(name, leg_name).to_string(),
                leg,
                f_iso: m.f_iso,
                ankle_arm: m.moment_arm.ankle,
            }
        })
        .collect();
    let n_src_muscles = src.len();
    if nu < n_src_muscles || x.len() != layout.phases + layout.phases * layout.segments * (nx + nu)
    {
        return Err(MapError::Vector);
    }
    // target muscle i <- source muscle
    let tgt_legs = model.legs();
    let from: Vec<Option<usize>> = model
        .muscles()
        .iter()
        .map(|m| {
            let base = base_name(&m.name, &tgt_legs[m.leg].name);
            src.iter().position(|s| s.base == base && s.leg == m.leg)
        })
        .collect();
    let used: Vec<bool> = (0..src.len()).map(|j| from.contains(&Some(j))).collect();
    let mut z = vec![0.0; layout.len()];
    for k in 0..layout.phases {
        z[layout.duration(k)] = x[k];
    }
    let node_len = nx + nu;
    for (idx, node) in layout.all_nodes().enumerate() {
        let s0 = layout.phases + idx * node_len;
        let xs = layout.state(node).start;
        z[xs..xs + nx].copy_from_slice(&x[s0..s0 + nx]);
        let su = &x[s0 + nx..s0 + node_len];
        let cs = layout.controls(node).start;
        for (i, m) in model.muscles().iter().enumerate() {
            z[cs + i] = match from[i] {
                Some(j) => su[j] * src[j].f_iso / m.f_iso,
                None => MISSING_MUSCLE,
            };
        }
        for (a_i, a) in model.actuators().iter().enumerate() {
            let leg = tgt_legs.iter().position(|l| l.ankle == a.coordinate);
            let torque: f64 = src
                .iter()
                .enumerate()
                .filter(|(j, s)| !used[*j] && Some(s.leg) == leg)
                .map(|(j, s)| s.ankle_arm * su[j] * s.f_iso)
                .sum();
            z[cs + model.muscles().len() + a_i] = (torque / a.torque_limit).clamp(-1.0, 1.0);
        }
    }
    gaitopt_transcription::impedance::fill_initial_params(problem, &mut z);
    Ok(WarmStart {
        x: z,
        multipliers: None,
        source_lambda: None,
        replayed_from: None,
        refined_substeps: None,
    })
}

/// `name` without its leg suffix `_<leg>`.
fn base_name<'a>(name: &'a str, leg: &str) -> &'a str {
    name.strip_suffix(leg)
        .and_then(|n| n.strip_suffix('_'))
        .unwrap_or(name)
}

#[cfg(test)]
mod tests {
    use super::*;
    use gaitopt_ipopt::Multipliers;
    use gaitopt_transcription::guess::initial_guess;

    fn problem(speed: f64) -> GaitProblem {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/paper/amputee.toml");
        let sets = ["segments=2".to_string(), format!("speed={speed}")];
        crate::load(&path, &sets).unwrap().problem().unwrap()
    }

    fn start_of(x: Vec<f64>) -> WarmStart {
        let n = x.len();
        WarmStart {
            x,
            multipliers: Some(Multipliers {
                g: vec![1.0; 3],
                x_l: vec![0.0; n],
                x_u: vec![0.0; n],
            }),
            source_lambda: Some(0.5),
            replayed_from: None,
            refined_substeps: Some(8),
        }
    }

    #[test]
    fn a_start_from_another_speed_walks_the_same_strides_in_the_time_of_this_speed() {
        let (fast, slow) = (problem(1.3), problem(0.9));
        let layout = fast.layout();
        let x = initial_guess(&fast, &layout);
        let mut start = start_of(x.clone());
        replay_at_speed(&mut start, fast.speed, &slow);
        let a = 1.3 / 0.9;
        let nq = fast.model.nq();
        let (lo, hi) = slow.duration_bounds;
        for k in 0..layout.phases {
            let d = layout.duration(k);
            assert!(
                (start.x[d] - (x[d] * a).clamp(lo, hi)).abs() < 1e-12,
                "phase {k}"
            );
        }
        // the stride asked for by the periodicity row (speed x stride time) is the old one
        let stride = |z: &[f64], v: f64| {
            v * (0..layout.phases)
                .map(|k| z[layout.duration(k)])
                .sum::<f64>()
        };
        let clamped = (0..layout.phases).any(|k| !(lo..=hi).contains(&(x[layout.duration(k)] * a)));
        assert!(!clamped, "the guess's phases fit the bounds when slowed");
        assert!((stride(&start.x, slow.speed) - stride(&x, fast.speed)).abs() < 1e-12);
        for node in layout.all_nodes() {
            let s = layout.state(node);
            for i in s.clone() {
                let want = if i - s.start < nq { x[i] } else { x[i] / a };
                assert!((start.x[i] - want).abs() < 1e-14, "state entry {i}");
            }
            for i in layout.controls(node) {
                assert_eq!(start.x[i], x[i], "controls stay");
            }
        }
        assert!(start.multipliers.is_none() && start.source_lambda.is_none());
        // a guess of this problem: it passes on no refinement of its walk at the other speed
        assert_eq!(start.refined_substeps, None);
        assert_eq!(start.replayed_from, Some(fast.speed));
        // back at the old speed: the old start, to rounding
        replay_at_speed(&mut start, slow.speed, &fast);
        let back = start
            .x
            .iter()
            .zip(&x)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(back < 1e-12, "{back}");
    }

    #[test]
    fn a_start_at_this_speed_or_without_one_is_taken_as_it_is() {
        let p = problem(1.3);
        let x = initial_guess(&p, &p.layout());
        for from in [p.speed, f64::NAN, 0.0] {
            let mut start = start_of(x.clone());
            replay_at_speed(&mut start, from, &p);
            assert_eq!(start.x, x, "from {from}");
            assert!(start.multipliers.is_some() && start.source_lambda.is_some());
            assert_eq!(start.replayed_from, None);
            assert_eq!(start.refined_substeps, Some(8));
        }
    }

    #[test]
    fn a_replayed_phase_stays_within_the_duration_bounds() {
        let (fast, slow) = (problem(1.5), problem(0.3));
        let layout = fast.layout();
        let mut start = start_of(initial_guess(&fast, &layout));
        replay_at_speed(&mut start, fast.speed, &slow);
        let (lo, hi) = slow.duration_bounds;
        let d: Vec<f64> = (0..layout.phases)
            .map(|k| start.x[layout.duration(k)])
            .collect();
        assert!(
            d.iter().all(|&t| (lo..=hi).contains(&t)),
            "{d:?} in [{lo}, {hi}]"
        );
        assert!(
            d.contains(&hi),
            "5x slower reaches the longest phase: {d:?}"
        );
    }
}
