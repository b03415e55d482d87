//! One entry point per paper figure: which inputs it takes, how it groups them, and the
//! files it writes.

use crate::canvas::{save, DrawError, Format};
use crate::duty::DutyFigure;
use crate::gait::GaitFigure;
use crate::kinetics::{KineticsFigure, KineticsPart};
use crate::mass::MassFigure;
use crate::pareto::{ParetoFigure, ParetoOptions};
use crate::solution::{Solution, SolutionError};
use crate::sweep::{SweepError, Sweeps};
use crate::table;
use crate::torque::TorqueFigure;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// The paper's figures and tables. With the `clap` feature, a command-line value written
/// in kebab case (`fig3a`, `s3`, `table-s5`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
pub enum FigureKind {
    /// Stick figures and joint angles of one or more solutions.
    Fig2,
    /// Pareto fronts without and with symmetry; passive prostheses; non-amputee levels.
    Fig3a,
    /// Prosthesis torque over a stride per lambda, without and with symmetry.
    Fig3b,
    /// Pareto fronts per prosthesis mass.
    Fig4a,
    /// Pareto fronts per walking speed.
    Fig4b,
    /// Pareto fronts per cost model, with non-amputee and replacement levels.
    S3,
    /// Human and prosthesis cost rate against prosthesis mass, linear fits per lambda.
    S4,
    /// Duty factor per leg against lambda.
    S5,
    /// Table S5: non-amputee, replacement and amputee costs per cost model.
    TableS5,
    /// Kinetics of one solution: ground forces, joint moments and powers, muscle forces
    /// and activations, heel and toe heights.
    Kinetics,
    /// Ground reaction forces of one solution.
    Grf,
    /// Joint moments and powers of one solution.
    Moments,
    /// Muscle forces and activations of one solution.
    Muscles,
    /// Heel and toe heights of one solution, with its lowest swing clearance.
    Clearance,
}

impl FigureKind {
    /// Every kind, in the paper's order.
    pub const ALL: [FigureKind; 14] = [
        FigureKind::Fig2,
        FigureKind::Fig3a,
        FigureKind::Fig3b,
        FigureKind::Fig4a,
        FigureKind::Fig4b,
        FigureKind::S3,
        FigureKind::S4,
        FigureKind::S5,
        FigureKind::TableS5,
        FigureKind::Kinetics,
        FigureKind::Grf,
        FigureKind::Moments,
        FigureKind::Muscles,
        FigureKind::Clearance,
    ];

    /// The name used on the command line and as the file stem.
    pub fn name(self) -> &'static str {
        match self {
            FigureKind::Fig2 => "fig2",
            FigureKind::Fig3a => "fig3a",
            FigureKind::Fig3b => "fig3b",
            FigureKind::Fig4a => "fig4a",
            FigureKind::Fig4b => "fig4b",
            FigureKind::S3 => "s3",
            FigureKind::S4 => "s4",
            FigureKind::S5 => "s5",
            FigureKind::TableS5 => "table-s5",
            FigureKind::Kinetics => "kinetics",
            FigureKind::Grf => "grf",
            FigureKind::Moments => "moments",
            FigureKind::Muscles => "muscles",
            FigureKind::Clearance => "clearance",
        }
    }

    /// The kind with this name.
    pub fn from_name(name: &str) -> Result<Self, MakeError> {
        Self::ALL
            .into_iter()
            .find(|k| k.name() == name)
            .ok_or_else(|| MakeError::UnknownFigure(name.into()))
    }

    /// Whether the figure is drawn from solution files (Fig. 2 and the kinetics), not
    /// from sweeps.
    pub fn from_solutions(self) -> bool {
        self == FigureKind::Fig2 || self.kinetics().is_some()
    }

    /// The kinetics part a kinetics figure draws.
    pub fn kinetics(self) -> Option<KineticsPart> {
        match self {
            FigureKind::Kinetics => Some(KineticsPart::All),
            FigureKind::Grf => Some(KineticsPart::GroundForces),
            FigureKind::Moments => Some(KineticsPart::Moments),
            FigureKind::Muscles => Some(KineticsPart::Muscles),
            FigureKind::Clearance => Some(KineticsPart::Clearance),
            _ => None,
        }
    }

    /// Every kind's name, comma-separated.
    pub fn names() -> String {
        Self::ALL.map(Self::name).join(", ")
    }

    /// Default grouping key (one line per value) of the Pareto figures.
    pub fn default_group(self) -> Option<&'static str> {
        match self {
            FigureKind::Fig3a => Some("symmetry"),
            FigureKind::Fig4a => Some("prosthesis.mass_factor"),
            FigureKind::Fig4b => Some("speed"),
            _ => None,
        }
    }

    /// Default panel key (one panel per value).
    pub fn default_panel(self) -> Option<&'static str> {
        match self {
            FigureKind::S3 => Some("cost_model"),
            FigureKind::Fig3b => Some("symmetry"),
            _ => None,
        }
    }

    fn title(self) -> &'static str {
        match self {
            FigureKind::Fig2 => {
                "Fig. 2: optimal gait kinematics (A) and joint angles over one stride (B)"
            }
            FigureKind::Fig3a => {
                "Fig. 3A: human vs prosthesis cost rate (Pareto fronts), without and with symmetry"
            }
            FigureKind::Fig3b => "Fig. 3B: prosthesis torque over one stride for each λ",
            FigureKind::Fig4a => "Fig. 4A: Pareto fronts for prosthetic foot masses",
            FigureKind::Fig4b => "Fig. 4B: Pareto fronts for walking speeds",
            FigureKind::S3 => "Fig. S3: Pareto fronts for the three cost models",
            FigureKind::S4 => "Fig. S4: cost rates against prosthetic foot mass, linear fits per λ",
            FigureKind::S5 => "Fig. S5: duty factor of each leg against λ",
            FigureKind::TableS5 => "Table S5: human cost rate per cost model",
            FigureKind::Kinetics
            | FigureKind::Grf
            | FigureKind::Moments
            | FigureKind::Muscles
            | FigureKind::Clearance => "kinetics over one stride",
        }
    }
}

/// Errors making a figure.
#[derive(Debug, Error)]
pub enum MakeError {
    /// Not one of [`FigureKind::ALL`].
    #[error("unknown figure `{0}` (one of: {names})", names = FigureKind::names())]
    UnknownFigure(String),
    /// A kinetics figure was given more or fewer than one solution.
    #[error("{0} draws one solution; {1} were given (draw them one at a time)")]
    OneSolution(&'static str, usize),
    /// The figure needs solution files and none was given.
    #[error("{0} needs one or more solution.json files (or choose a sweep figure: --figure NAME --sweep DIR)")]
    NeedsSolutions(&'static str),
    /// The figure needs a sweep and none was given.
    #[error("{0} needs a sweep folder (--sweep DIR)")]
    NeedsSweep(&'static str),
    /// A non-amputee reference path is neither a solution nor a sweep.
    #[error("{0} is neither a solution.json nor a folder holding summary.csv or solution.json")]
    BadReference(PathBuf),
    /// A solution failed to load.
    #[error(transparent)]
    Solution(#[from] SolutionError),
    /// A sweep failed to load.
    #[error(transparent)]
    Sweep(#[from] SweepError),
    /// Drawing or writing failed.
    #[error(transparent)]
    Draw(#[from] DrawError),
    /// A table file could not be written.
    #[error("writing {path}")]
    Io {
        /// Path.
        path: PathBuf,
        /// Cause.
        #[source]
        source: std::io::Error,
    },
}

/// The inputs of [`make`].
#[derive(Clone, Debug)]
pub struct Inputs {
    /// Solution files (Fig. 2).
    pub solutions: Vec<PathBuf>,
    /// Labels of the solutions, in order (missing ones: the solution's description).
    pub labels: Vec<String>,
    /// Sweep folders (rows concatenated).
    pub sweeps: Vec<PathBuf>,
    /// Sweep folders of passive prostheses (Fig. 3A).
    pub passive: Vec<PathBuf>,
    /// Non-amputee references: solution files, or sweep folders whose converged jobs
    /// are references (Fig. 3A, S3, Table S5).
    pub non_amputee: Vec<PathBuf>,
    /// Grouping key override.
    pub group: Option<String>,
    /// Panel key override.
    pub panel: Option<String>,
    /// Lambda of the amputee column of Table S5.
    pub lambda: f64,
    /// Image formats to write.
    pub formats: Vec<Format>,
}

impl Default for Inputs {
    fn default() -> Self {
        Self {
            solutions: Vec::new(),
            labels: Vec::new(),
            sweeps: Vec::new(),
            passive: Vec::new(),
            non_amputee: Vec::new(),
            group: None,
            panel: None,
            lambda: 0.95,
            formats: vec![Format::Svg, Format::Png],
        }
    }
}

/// What [`make`] wrote.
#[derive(Clone, Debug, Default)]
pub struct Output {
    /// Files written.
    pub written: Vec<PathBuf>,
    /// The figure's title (or the table as Markdown for Table S5).
    pub text: String,
}

/// Loads non-amputee references: solution files, folders with a solution.json, or sweep
/// folders (every converged job).
pub fn load_references(paths: &[PathBuf]) -> Result<Vec<Solution>, MakeError> {
    let mut out = Vec::new();
    for p in paths {
        if p.is_file() && p.extension().is_some_and(|e| e == "json") {
            out.push(Solution::load(p)?);
        } else if p.join("summary.csv").is_file()
            || (p.is_file() && p.extension().is_some_and(|e| e == "csv"))
        {
            let s = Sweeps::load(std::slice::from_ref(p))?;
            for r in s.converged() {
                out.push(s.solution(r)?);
            }
        } else if p.join("solution.json").is_file() {
            out.push(Solution::load(&p.join("solution.json"))?);
        } else if !p.exists() {
            return Err(SolutionError::Io {
                path: p.clone(),
                source: std::io::Error::new(std::io::ErrorKind::NotFound, "no such file or folder"),
            }
            .into());
        } else {
            return Err(MakeError::BadReference(p.clone()));
        }
    }
    Ok(out)
}

/// Makes figure `kind` from `inputs` into folder `out`. `None` with solutions: Fig. 2
/// style, named `gait` for one solution and `fig2` for several.
pub fn make(kind: Option<FigureKind>, inputs: &Inputs, out: &Path) -> Result<Output, MakeError> {
    let kind = kind.unwrap_or(FigureKind::Fig2);
    let name = kind.name();
    let group = inputs
        .group
        .clone()
        .or(kind.default_group().map(String::from));
    let panel = inputs
        .panel
        .clone()
        .or(kind.default_panel().map(String::from));
    let sweeps = || -> Result<Sweeps, MakeError> {
        if inputs.sweeps.is_empty() {
            return Err(MakeError::NeedsSweep(name));
        }
        Ok(Sweeps::load(&inputs.sweeps)?)
    };
    let formats = &inputs.formats;
    let (written, text) = match kind {
        FigureKind::Fig2 => {
            if inputs.solutions.is_empty() {
                return Err(MakeError::NeedsSolutions(name));
            }
            let sols = inputs
                .solutions
                .iter()
                .enumerate()
                .map(|(k, p)| Ok((Solution::load(p)?, inputs.labels.get(k).cloned())))
                .collect::<Result<Vec<_>, MakeError>>()?;
            let stem = if sols.len() == 1 { "gait" } else { "fig2" };
            let fig = GaitFigure::new(stem, sols);
            (save(&fig, out, formats)?, fig.title().to_string())
        }
        FigureKind::Kinetics
        | FigureKind::Grf
        | FigureKind::Moments
        | FigureKind::Muscles
        | FigureKind::Clearance => {
            let [path] = inputs.solutions.as_slice() else {
                return match inputs.solutions.len() {
                    0 => Err(MakeError::NeedsSolutions(name)),
                    n => Err(MakeError::OneSolution(name, n)),
                };
            };
            let part = kind.kinetics().expect("a kinetics kind");
            let fig = KineticsFigure::new(&Solution::load(path)?, part, name);
            (save(&fig, out, formats)?, fig.title().to_string())
        }
        FigureKind::Fig3a | FigureKind::Fig4a | FigureKind::Fig4b | FigureKind::S3 => {
            let s = sweeps()?;
            let passive = if inputs.passive.is_empty() {
                None
            } else {
                Some(Sweeps::load(&inputs.passive)?)
            };
            let fig = ParetoFigure::new(
                &s,
                passive.as_ref(),
                ParetoOptions {
                    name: name.into(),
                    // another grouping than the paper's is another figure: say what it shows
                    title: match &group {
                        Some(g) if kind.default_group() != Some(g.as_str()) => format!(
                            "Pareto fronts: human vs prosthesis cost rate, one line per {g}"
                        ),
                        _ => kind.title().into(),
                    },
                    group,
                    panel,
                    references: load_references(&inputs.non_amputee)?,
                },
            )?;
            (save(&fig, out, formats)?, fig.title().to_string())
        }
        FigureKind::Fig3b => {
            let fig = TorqueFigure::new(&sweeps()?, panel.as_deref(), name, kind.title())?;
            (save(&fig, out, formats)?, fig.title().to_string())
        }
        FigureKind::S4 => {
            let fig = MassFigure::new(&sweeps()?, name, kind.title())?;
            (save(&fig, out, formats)?, fig.title().to_string())
        }
        FigureKind::S5 => {
            let fig = DutyFigure::new(&sweeps()?, name, kind.title())?;
            (save(&fig, out, formats)?, fig.title().to_string())
        }
        FigureKind::TableS5 => {
            let s = if inputs.sweeps.is_empty() {
                None
            } else {
                Some(Sweeps::load(&inputs.sweeps)?)
            };
            let refs = load_references(&inputs.non_amputee)?;
            let rows = table::table_s5(s.as_ref(), &refs, inputs.lambda)?;
            let md = table::markdown(&rows, inputs.lambda);
            std::fs::create_dir_all(out).map_err(|source| MakeError::Io {
                path: out.to_path_buf(),
                source,
            })?;
            let mut written = Vec::new();
            for (ext, text) in [("md", md.clone()), ("csv", table::csv(&rows))] {
                let path = out.join(format!("{name}.{ext}"));
                std::fs::write(&path, text).map_err(|source| MakeError::Io {
                    path: path.clone(),
                    source,
                })?;
                written.push(path);
            }
            (written, md)
        }
    };
    Ok(Output { written, text })
}
