//! Output of figures: one drawing routine, rendered to SVG (text) and PNG (bitmap with the
//! bundled font).

use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Once;
use thiserror::Error;

/// The result of a drawing routine; plotters' errors are boxed.
pub type DrawResult = Result<(), Box<dyn std::error::Error + Send + Sync>>;

/// Errors writing a figure.
#[derive(Debug, Error)]
pub enum DrawError {
    /// plotters failed while drawing.
    #[error("drawing {figure}: {message}")]
    Draw {
        /// Figure name.
        figure: String,
        /// plotters' message.
        message: String,
    },
    /// The output could not be written.
    #[error("writing {path}")]
    Io {
        /// Path.
        path: PathBuf,
        /// Cause.
        #[source]
        source: std::io::Error,
    },
}

/// A figure that can be drawn on any plotters backend.
pub trait Figure {
    /// File stem of the figure (`fig3a`, `gait`).
    fn name(&self) -> &str;
    /// Size in pixels (SVG user units).
    fn size(&self) -> (u32, u32);
    /// Draws the whole figure on `root`.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static;
}

/// Output file formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Scalable vector graphics (text stays text).
    Svg,
    /// Bitmap (text drawn with the bundled DejaVu Sans).
    Png,
}

impl Format {
    /// File extension.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Svg => "svg",
            Format::Png => "png",
        }
    }
}

pub(crate) const FONT: &str = "sans-serif";

static FONT_ONCE: Once = Once::new();

/// Registers the bundled font as `sans-serif` (once per process).
pub(crate) fn ensure_font() {
    FONT_ONCE.call_once(|| {
        // The bytes are a valid TrueType font compiled into the crate; a failure here
        // would be a broken asset, seen by every test.
        let _ = plotters::style::register_font(
            FONT,
            FontStyle::Normal,
            include_bytes!("../assets/DejaVuSans.ttf"),
        );
    });
}

fn draw_error(figure: &str, e: impl std::fmt::Display) -> DrawError {
    DrawError::Draw {
        figure: figure.into(),
        message: e.to_string(),
    }
}

/// Renders a figure to SVG text.
pub fn to_svg(fig: &impl Figure) -> Result<String, DrawError> {
    ensure_font();
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, fig.size()).into_drawing_area();
        root.fill(&WHITE).map_err(|e| draw_error(fig.name(), e))?;
        fig.draw(&root).map_err(|e| draw_error(fig.name(), e))?;
        root.present().map_err(|e| draw_error(fig.name(), e))?;
    }
    Ok(text)
}

/// Renders a figure to a PNG file.
pub fn to_png(fig: &impl Figure, path: &Path) -> Result<(), DrawError> {
    ensure_font();
    let root = BitMapBackend::new(path, fig.size()).into_drawing_area();
    root.fill(&WHITE).map_err(|e| draw_error(fig.name(), e))?;
    fig.draw(&root).map_err(|e| draw_error(fig.name(), e))?;
    root.present().map_err(|e| draw_error(fig.name(), e))?;
    Ok(())
}

/// Writes `dir/<name>.<ext>` for each format; returns the paths written.
pub fn save(fig: &impl Figure, dir: &Path, formats: &[Format]) -> Result<Vec<PathBuf>, DrawError> {
    std::fs::create_dir_all(dir).map_err(|source| DrawError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut written = Vec::new();
    for &format in formats {
        let path = dir.join(format!("{}.{}", fig.name(), format.extension()));
        match format {
            Format::Svg => {
                let text = to_svg(fig)?;
                std::fs::write(&path, text).map_err(|source| DrawError::Io {
                    path: path.clone(),
                    source,
                })?;
            }
            Format::Png => to_png(fig, &path)?,
        }
        written.push(path);
    }
    Ok(written)
}
