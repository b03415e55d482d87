//! Figures, tables, animations and exports made from finished results: one
//! `solution.json` (format `gaitopt-solution/1`, see `gaitopt_results::solution`) or the
//! `summary.csv` and per-job solution files of one or more sweeps. This crate reads those
//! files and draws the paper's figures (Fig. 2, 3A, 3B, 4A, 4B, S3, S4, S5) and the
//! kinetics of a solution (ground forces, joint moments and powers, muscles, clearance;
//! [`KineticsFigure`]) as SVG and PNG with `plotters`, writes Table S5 (Markdown and CSV),
//! an animated SVG of a walk (Video V1), OpenSim `.sto` and CSV exports, an OpenSim model
//! of the biped with its motion and ground forces ([`opensim`]), a text report of derived
//! numbers and a self-contained HTML page of a solution or a sweep ([`html`]). It owns
//! only presentation: it never builds, solves or re-integrates a problem (that is
//! `gaitopt-solve`), never writes a sweep (that is `gaitopt-sweep`) and depends on no
//! other gaitopt crate than the formats' (`gaitopt-results`), so it works on any file that
//! follows the format, from this program or another.
//!
//! Units: every number in the inputs is non-dimensional (mass `M`, leg length `l`,
//! gravity `g`); [`Units`] (the `units` of `solution.json`) converts with time
//! `sqrt(l/g)`, force `M g`, torque `M g l` and power `M g^1.5 l^0.5` (a cost rate per body
//! mass: `g^1.5 l^0.5` W/kg, about 30 W/kg per unit). A solution file without `units` is
//! drawn for the paper's subject, [`Units::PAPER_SUBJECT`].
//!
//! PNG text is drawn with the DejaVu Sans font compiled into the crate
//! (`assets/DejaVuSans.ttf`, Bitstream Vera licence in `assets/DejaVuSans-LICENSE.txt`),
//! so PNGs come out the same on a machine with no fonts installed.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod canvas;
mod duty;
pub mod export;
mod gait;
pub mod html;
mod keys;
mod kinetics;
mod legend;
mod markup;
mod mass;
pub mod opensim;
mod pareto;
pub mod report;
mod select;
mod solution;
pub mod stats;
pub mod sweep;
pub mod table;
mod torque;

pub mod animate;

pub use canvas::{save, to_png, to_svg, DrawError, DrawResult, Figure, Format};
pub use gaitopt_results::solution::Units;
pub use select::{load_references, make, FigureKind, Inputs, MakeError, Output};
pub use solution::{Solution, SolutionError, TIME_EPS};
pub use sweep::{Row, SweepError, Sweeps};

pub use duty::DutyFigure;
pub use gait::GaitFigure;
pub use kinetics::{KineticsFigure, KineticsPart};
pub use mass::MassFigure;
pub use pareto::{ParetoFigure, ParetoOptions};
pub use torque::TorqueFigure;
