//! `uam-plot` — a small, dependable line-plot library that writes PNG files.
//!
//! It draws grids of 2-D line-plot panels (time series, trajectory
//! projections) with automatic "nice" axis ranges, tick labels, grid lines,
//! axis labels, panel titles, legends, a colour-blind-friendly palette and
//! four line styles.
//!
//! ```no_run
//! use uam_plot::{Figure, LineStyle, Panel, Series};
//! let t: Vec<f64> = (0..1000).map(|i| i as f64 * 0.01).collect();
//! let z: Vec<f64> = t.iter().map(|t| (2.0 * t).sin()).collect();
//! let mut panel = Panel::new("Altitude", "t [s]", "z [m]");
//! panel.series.push(Series::new("z", t.clone(), z).with_style(LineStyle::Solid));
//! let mut fig = Figure::new("Flight 1", 1, 1);
//! fig.panels.push(panel);
//! fig.save_png(std::path::Path::new("altitude.png")).unwrap();
//! ```
//!
//! # Design choice: own rasteriser + `png` + `ab_glyph` + embedded Noto Sans
//!
//! The crate must build on a bare machine with only the Rust toolchain, so
//! everything is pure Rust from crates.io:
//!
//! * **Lines** are drawn by a small software rasteriser in this crate
//!   (`raster.rs`): anti-aliased round-capped strokes accumulated in a
//!   coverage layer per series (joints never double-darken), dash patterns
//!   measured along the path in pixels, clipping before dashing, and
//!   per-pixel-column min/max decimation for very long series.
//! * **PNG** encoding uses the [`png`] crate.
//! * **Text** uses real TrueType outlines: [`ab_glyph`] rasterises glyphs of
//!   Noto Sans Regular/Bold, whose TTF files ship inside the `ttf-noto-sans`
//!   crate (`include_bytes!`, nothing is read from the system or the
//!   network).  This gives smooth, proportional, legible labels, including
//!   Greek letters and symbols such as `φ θ ψ ω ²`, which a hand-made ASCII
//!   bitmap font would not.
//!
//! `plotters` (without default features, with `bitmap_backend` +
//! `ab_glyph`) was considered.  It would need the same font crate and TTF
//! rasteriser anyway, has dashed and dotted series but no dash-dot, and
//! leaves stroke quality, decimation and legend placement to the caller.
//! Owning the drawing code (a few hundred lines) keeps the dependency tree
//! small (the three crates above plus their pure-Rust internals) and the
//! output fully under our control and byte-for-byte deterministic.
//!
//! # Behaviour
//!
//! * Non-finite values (NaN, ±∞) in `x` or `y` break a line: the points on
//!   each side are not connected.  An isolated finite point is drawn as a dot.
//! * Automatic ranges cover all finite data and are rounded outwards to the
//!   tick step; when only `x_range` is given, the automatic y-range covers
//!   the data inside that x-range.  If data runs along an automatic y-limit
//!   (e.g. a signal that is zero for a while) that limit is moved out by a
//!   few pixels so the line is not hidden under the frame.  Explicit ranges
//!   are kept exactly (apart from `equal_aspect` widening; an empty range
//!   such as `(5, 5)` is widened by ±10 %, a reversed one is swapped).
//! * `equal_aspect` widens one axis (never narrows) so that one data unit has
//!   the same length in x and y.
//! * The legend shows series with a non-empty label.  It is put into the
//!   corner of the plot area (or edge middle) that covers the least data; if
//!   every candidate would hide data it goes to the right of the plot area.
//! * Output is deterministic: the same figure always gives the same bytes.
//! * Speed: 10 series × 35 000 points render and encode in about 0.15 s in a
//!   release build (long runs are reduced per quarter-pixel column to their
//!   first/min/max/last points before stroking, which is visually lossless).
//!
//! `cargo run --release -p uam-plot --example sample -- out.png` draws a
//! demonstration figure (time series, NaN gap, all line styles, helix top
//! view).

#![forbid(unsafe_code)]

mod raster;
mod render;
mod text;
mod ticks;

use std::fmt;
use std::path::Path;

/// The line pattern of a series.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LineStyle {
    #[default]
    Solid,
    Dashed,
    Dotted,
    DashDot,
}

/// One line: `x` and `y` must have equal lengths.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Series {
    /// Legend text; an empty label keeps the series out of the legend.
    pub label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub style: LineStyle,
    /// Line colour; `None` picks [`PALETTE`]`[index % len]` by the series'
    /// index in its panel.
    pub color: Option<[u8; 3]>,
}

impl Series {
    /// A solid series in the palette colour.
    pub fn new(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Series {
        Series {
            label: label.into(),
            x,
            y,
            style: LineStyle::Solid,
            color: None,
        }
    }

    pub fn with_style(mut self, style: LineStyle) -> Series {
        self.style = style;
        self
    }

    pub fn with_color(mut self, color: [u8; 3]) -> Series {
        self.color = Some(color);
        self
    }
}

/// One plot area with its axes, title and legend.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    /// Same data scale on both axes (trajectory views).
    pub equal_aspect: bool,
    /// Fixed y-range `(lo, hi)`; `None` = automatic.
    pub y_range: Option<(f64, f64)>,
    /// Fixed x-range `(lo, hi)`; `None` = automatic.
    pub x_range: Option<(f64, f64)>,
}

impl Panel {
    pub fn new(title: impl Into<String>, x_label: impl Into<String>, y_label: impl Into<String>) -> Panel {
        Panel {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            ..Panel::default()
        }
    }

    pub fn with_series(mut self, s: Series) -> Panel {
        self.series.push(s);
        self
    }
}

/// A grid of `rows × cols` panels, filled row by row, under an optional title.
///
/// The image is `cols · panel_width` pixels wide and
/// `rows · panel_height` (+ title strip) pixels high.  `rows` or `cols` may be
/// 0 to have it derived from the number of panels (both 0: a near-square
/// grid).
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    pub title: String,
    pub rows: usize,
    pub cols: usize,
    pub panel_width: u32,
    pub panel_height: u32,
    pub panels: Vec<Panel>,
}

impl Default for Figure {
    fn default() -> Figure {
        Figure {
            title: String::new(),
            rows: 0,
            cols: 0,
            panel_width: 640,
            panel_height: 420,
            panels: Vec::new(),
        }
    }
}

/// Smallest accepted panel size in pixels.
pub const MIN_PANEL_SIZE: (u32, u32) = (120, 100);
/// Largest accepted image size in pixels (width · height).
pub const MAX_PIXELS: u64 = 100_000_000;

/// The default series colours: the Okabe–Ito colour-blind-safe palette (its
/// yellow, too faint on white, replaced by grey), in an order that keeps the
/// first three (typical x/y/z) clearly apart.
pub const PALETTE: [[u8; 3]; 8] = [
    [0, 114, 178],   // blue
    [213, 94, 0],    // vermillion
    [0, 158, 115],   // bluish green
    [204, 121, 167], // reddish purple
    [230, 159, 0],   // orange
    [86, 180, 233],  // sky blue
    [0, 0, 0],       // black
    [128, 128, 128], // grey
];

impl Figure {
    /// An empty figure with 640 × 420 px panels.
    pub fn new(title: impl Into<String>, rows: usize, cols: usize) -> Figure {
        Figure {
            title: title.into(),
            rows,
            cols,
            ..Figure::default()
        }
    }

    pub fn with_panel(mut self, p: Panel) -> Figure {
        self.panels.push(p);
        self
    }

    /// Renders the figure and writes it as an 8-bit RGB PNG file.
    pub fn save_png(&self, path: &Path) -> Result<(), PlotError> {
        let bytes = self.to_png_bytes()?;
        std::fs::write(path, bytes).map_err(PlotError::Io)
    }

    /// Renders the figure into PNG file contents.
    pub fn to_png_bytes(&self) -> Result<Vec<u8>, PlotError> {
        let img = self.render_rgb()?;
        let mut out = Vec::new();
        {
            let mut enc = png::Encoder::new(&mut out, img.width, img.height);
            enc.set_color(png::ColorType::Rgb);
            enc.set_depth(png::BitDepth::Eight);
            enc.set_compression(png::Compression::Fast);
            let mut w = enc.write_header().map_err(png_err)?;
            w.write_image_data(&img.rgb).map_err(png_err)?;
            w.finish().map_err(png_err)?;
        }
        Ok(out)
    }

    /// Renders the figure into raw RGB pixels.
    pub fn render_rgb(&self) -> Result<RgbImage, PlotError> {
        render::render(self)
    }
}

/// Raw rendering result: `width · height` RGB triplets, row-major, plus
/// where everything was put.
#[derive(Debug, Clone, PartialEq)]
pub struct RgbImage {
    pub width: u32,
    pub height: u32,
    pub rgb: Vec<u8>,
    /// One entry per panel, in the order of [`Figure::panels`].
    pub panels: Vec<PanelLayout>,
}

/// A rectangle in image pixels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PixelRect {
    pub x: u32,
    pub y: u32,
    pub width: u32,
    pub height: u32,
}

/// Where a panel was drawn (useful for tests and image post-processing).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PanelLayout {
    /// The panel's cell in the figure grid.
    pub cell: PixelRect,
    /// The plot area including its 1-px frame.  Data value `x_range.0` maps
    /// to the centre of the frame's left column, `x_range.1` to the centre of
    /// its right column (likewise for y, bottom to top).
    pub plot: PixelRect,
    /// The legend box, if a legend was drawn.
    pub legend: Option<PixelRect>,
    /// Visible x data interval.
    pub x_range: (f64, f64),
    /// Visible y data interval.
    pub y_range: (f64, f64),
}

/// Everything that can go wrong while making a figure.
#[derive(Debug)]
pub enum PlotError {
    /// Writing the file failed.
    Io(std::io::Error),
    /// PNG encoding failed (other than I/O).
    Png(String),
    /// The figure has no panels.
    EmptyFigure,
    /// Grid or size problem (too many panels for `rows × cols`, panels too
    /// small, image too large).
    InvalidLayout(String),
    /// A series' `x` and `y` have different lengths.
    LengthMismatch {
        panel: usize,
        series: usize,
        x_len: usize,
        y_len: usize,
    },
    /// The embedded font could not be parsed (should never happen).
    Font(&'static str),
}

fn png_err(e: png::EncodingError) -> PlotError {
    match e {
        png::EncodingError::IoError(e) => PlotError::Io(e),
        e => PlotError::Png(e.to_string()),
    }
}

impl fmt::Display for PlotError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlotError::Io(e) => write!(f, "cannot write plot: {e}"),
            PlotError::Png(e) => write!(f, "PNG encoding failed: {e}"),
            PlotError::EmptyFigure => write!(f, "figure has no panels"),
            PlotError::InvalidLayout(m) => write!(f, "invalid figure layout: {m}"),
            PlotError::LengthMismatch {
                panel,
                series,
                x_len,
                y_len,
            } => write!(
                f,
                "panel {panel}, series {series}: x has {x_len} values but y has {y_len}"
            ),
            PlotError::Font(m) => write!(f, "font error: {m}"),
        }
    }
}

impl std::error::Error for PlotError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            PlotError::Io(e) => Some(e),
            _ => None,
        }
    }
}

impl From<std::io::Error> for PlotError {
    fn from(e: std::io::Error) -> PlotError {
        PlotError::Io(e)
    }
}
