//! Figure and panel layout: margins, axes, grid, series, frame, labels and
//! legend.

use crate::raster::{decimate, Canvas, Layer, Pt, Rgb, Stroker};
use crate::text::{Face, Fonts, HAlign, TextStyle, VAlign};
use crate::ticks::{axis_with_step, finite_extent, make_axis, widen_degenerate, Axis};
use crate::{
    Figure, LineStyle, Panel, PanelLayout, PixelRect, PlotError, RgbImage, Series, MAX_PIXELS, MIN_PANEL_SIZE, PALETTE,
};

const BG: Rgb = [255, 255, 255];
const INK: Rgb = [20, 20, 20];
const TICK_INK: Rgb = [50, 50, 50];
const FRAME: Rgb = [60, 60, 60];
const GRID: Rgb = [225, 225, 225];
const LEGEND_BORDER: Rgb = [190, 190, 190];
const MUTED: Rgb = [150, 150, 150];

const FIG_TITLE: TextStyle = TextStyle {
    face: Face::Bold,
    size: 20.0,
};
const PANEL_TITLE: TextStyle = TextStyle {
    face: Face::Bold,
    size: 15.0,
};
const LABEL: TextStyle = TextStyle {
    face: Face::Regular,
    size: 14.0,
};
const TICK: TextStyle = TextStyle {
    face: Face::Regular,
    size: 12.5,
};
const LEGEND: TextStyle = TextStyle {
    face: Face::Regular,
    size: 12.5,
};

/// Outer padding of a panel cell.
const PAD: i32 = 10;
const TICK_LEN: i32 = 5;
/// Gap between a tick mark and its label.
const TICK_GAP: i32 = 3;
/// Series line width in pixels.
const LINE_WIDTH: f64 = 1.6;
/// Inner padding of the legend box.
const LPAD: i32 = 7;
/// Length of the line sample in the legend.
const SAMPLE: i32 = 30;
/// Distance of an inside legend from the frame.
const LEGEND_INSET: i32 = 6;

/// Data closer than this (px) to an automatic y limit counts as touching it…
const EDGE_TOUCH: f64 = 1.5;
/// …and the limit is then moved outwards by this many pixels.
const EDGE_ROOM: f64 = 4.0;

/// Dash patterns (on, off, …) in pixels along the path; lines have round
/// caps, so each visible dash is one line width longer than its "on" length.
fn pattern(style: LineStyle) -> &'static [f64] {
    match style {
        LineStyle::Solid => &[],
        LineStyle::Dashed => &[7.0, 5.0],
        LineStyle::Dotted => &[0.8, 3.4],
        LineStyle::DashDot => &[7.0, 4.0, 0.01, 4.0],
    }
}

/// Resolves `rows × cols`, deriving a zero dimension from the panel count.
fn grid(rows: usize, cols: usize, n: usize) -> Result<(usize, usize), PlotError> {
    let (rows, cols) = match (rows, cols) {
        (0, 0) => {
            let c = (1..=n).find(|c| c * c >= n).unwrap_or(n);
            (n.div_ceil(c), c)
        }
        (0, c) => (n.div_ceil(c), c),
        (r, 0) => (r, n.div_ceil(r)),
        rc => rc,
    };
    if rows.saturating_mul(cols) < n {
        return Err(PlotError::InvalidLayout(format!(
            "{n} panels do not fit into a {rows}×{cols} grid"
        )));
    }
    Ok((rows, cols))
}

pub fn render(fig: &Figure) -> Result<RgbImage, PlotError> {
    let n = fig.panels.len();
    if n == 0 {
        return Err(PlotError::EmptyFigure);
    }
    let (rows, cols) = grid(fig.rows, fig.cols, n)?;
    let (pw, ph) = (fig.panel_width, fig.panel_height);
    if pw < MIN_PANEL_SIZE.0 || ph < MIN_PANEL_SIZE.1 {
        return Err(PlotError::InvalidLayout(format!(
            "panel size {pw}×{ph} px is below the minimum {}×{} px",
            MIN_PANEL_SIZE.0, MIN_PANEL_SIZE.1
        )));
    }
    for (pi, p) in fig.panels.iter().enumerate() {
        for (si, s) in p.series.iter().enumerate() {
            if s.x.len() != s.y.len() {
                return Err(PlotError::LengthMismatch {
                    panel: pi,
                    series: si,
                    x_len: s.x.len(),
                    y_len: s.y.len(),
                });
            }
        }
    }
    let fonts = Fonts::load()?;
    let has_title = !fig.title.trim().is_empty();
    let title_h = if has_title {
        fonts.line_height(FIG_TITLE) + PAD + 4
    } else {
        0
    };
    let w = (cols as u64).saturating_mul(pw as u64);
    let h = (rows as u64).saturating_mul(ph as u64).saturating_add(title_h as u64);
    if w.saturating_mul(h) > MAX_PIXELS || w > i32::MAX as u64 / 4 || h > i32::MAX as u64 / 4 {
        return Err(PlotError::InvalidLayout(format!(
            "image of {w}×{h} px exceeds the limit of {MAX_PIXELS} pixels"
        )));
    }
    let mut canvas = Canvas::new(w as u32, h as u32, BG);
    if has_title {
        let t = fonts.fit(FIG_TITLE, fig.title.trim(), w as f32 - 2.0 * PAD as f32);
        fonts.draw(
            &mut canvas,
            FIG_TITLE,
            &t,
            w as i32 / 2,
            PAD,
            HAlign::Center,
            VAlign::Top,
            INK,
            false,
        );
    }
    let mut layouts = Vec::with_capacity(n);
    for (i, panel) in fig.panels.iter().enumerate() {
        let cell = Cell {
            x: (i % cols) as i32 * pw as i32,
            y: title_h + (i / cols) as i32 * ph as i32,
            w: pw as i32,
            h: ph as i32,
        };
        let mut pr = PanelRenderer {
            fonts: &fonts,
            panel,
            cell,
        };
        let layout = match pr.draw(&mut canvas, false) {
            Some(l) => l,
            None => {
                canvas.fill_rect(cell.x, cell.y, cell.x + cell.w, cell.y + cell.h, BG, 1.0);
                pr.draw(&mut canvas, true).unwrap_or_else(|| unreachable_layout(cell))
            }
        };
        layouts.push(layout);
    }
    Ok(RgbImage {
        width: canvas.w as u32,
        height: canvas.h as u32,
        rgb: canvas.data,
        panels: layouts,
    })
}

/// `draw(.., true)` always returns a layout; this keeps the code panic-free
/// should that ever change.
fn unreachable_layout(c: Cell) -> PanelLayout {
    let r = rect(c.x, c.y, c.x + c.w - 1, c.y + c.h - 1);
    PanelLayout {
        cell: r,
        plot: r,
        legend: None,
        x_range: (0.0, 1.0),
        y_range: (0.0, 1.0),
    }
}

/// Inclusive pixel corners → [`PixelRect`].
fn rect(x0: i32, y0: i32, x1: i32, y1: i32) -> PixelRect {
    PixelRect {
        x: x0.max(0) as u32,
        y: y0.max(0) as u32,
        width: (x1 - x0 + 1).max(0) as u32,
        height: (y1 - y0 + 1).max(0) as u32,
    }
}

#[derive(Clone, Copy)]
struct Cell {
    x: i32,
    y: i32,
    w: i32,
    h: i32,
}

struct Entry {
    label: String,
    color: Rgb,
    style: LineStyle,
}

/// The plot area (frame pixels, inclusive) and its axes.
struct Frame {
    x0: i32,
    y0: i32,
    x1: i32,
    y1: i32,
    xa: Axis,
    ya: Axis,
}

impl Frame {
    // Halving first keeps differences of values near ±f64::MAX finite.
    fn px(&self, x: f64) -> f64 {
        let (lo, hi) = (self.xa.lo * 0.5, self.xa.hi * 0.5);
        self.x0 as f64 + 0.5 + (x * 0.5 - lo) / (hi - lo) * self.wf()
    }
    fn py(&self, y: f64) -> f64 {
        let (lo, hi) = (self.ya.lo * 0.5, self.ya.hi * 0.5);
        self.y1 as f64 + 0.5 - (y * 0.5 - lo) / (hi - lo) * self.hf()
    }
    fn wf(&self) -> f64 {
        (self.x1 - self.x0) as f64
    }
    fn hf(&self) -> f64 {
        (self.y1 - self.y0) as f64
    }
    /// Pixel column/row of a tick, snapped for crisp 1-px lines.
    fn snap(v: f64) -> i32 {
        (v - 0.5).round() as i32
    }
}

fn series_color(s: &Series, idx: usize) -> Rgb {
    s.color.unwrap_or(PALETTE[idx % PALETTE.len()])
}

/// A usable explicit range, if any.
fn explicit(r: Option<(f64, f64)>) -> Option<(f64, f64)> {
    match r {
        Some((a, b)) if a.is_finite() && b.is_finite() => Some(widen_degenerate(a, b)),
        _ => None,
    }
}

/// Finite (x, y) pairs of a panel, optionally restricted by the other axis'
/// explicit range.
fn extent(panel: &Panel, want_x: bool, other: Option<(f64, f64)>) -> Option<(f64, f64)> {
    let vals = panel.series.iter().flat_map(|s| {
        s.x.iter().zip(&s.y).filter_map(move |(&x, &y)| {
            if !(x.is_finite() && y.is_finite()) {
                return None;
            }
            let (v, o) = if want_x { (x, y) } else { (y, x) };
            match other {
                Some((lo, hi)) if o < lo || o > hi => None,
                _ => Some(v),
            }
        })
    });
    finite_extent(vals)
}

struct PanelRenderer<'a> {
    fonts: &'a Fonts,
    panel: &'a Panel,
    cell: Cell,
}

impl PanelRenderer<'_> {
    fn text_w(&self, st: TextStyle, s: &str) -> i32 {
        self.fonts.width(st, s).ceil() as i32
    }

    /// Picks the largest tick count ≤ `target` whose labels do not collide.
    fn fit_axis(&self, lo: f64, hi: f64, target: usize, round_out: bool, len_px: f64, horizontal: bool) -> Axis {
        let tick_lh = self.fonts.line_height(TICK) as f64;
        for t in (1..=target.max(1)).rev() {
            let a = make_axis(lo, hi, t, round_out);
            if a.ticks.len() < 2 || t == 1 {
                return a;
            }
            let spacing = a.step / (a.hi - a.lo) * len_px;
            let need = if horizontal {
                a.labels
                    .iter()
                    .map(|l| self.text_w(TICK, &tick_text(l)))
                    .max()
                    .unwrap_or(0) as f64
                    + 14.0
            } else {
                tick_lh + 6.0
            };
            if spacing >= need {
                return a;
            }
        }
        make_axis(lo, hi, 1, round_out)
    }

    fn axes(&self, w_px: f64, h_px: f64, xr: (f64, f64), yr: (f64, f64)) -> (Axis, Axis) {
        let p = self.panel;
        let auto_x = explicit(p.x_range).is_none();
        let auto_y = explicit(p.y_range).is_none();
        let xt = ((w_px / 70.0) as usize).clamp(2, 12);
        let yt = ((h_px / 40.0) as usize).clamp(2, 12);
        if !p.equal_aspect {
            let xa = self.fit_axis(xr.0, xr.1, xt, auto_x, w_px, true);
            let mut ya = self.fit_axis(yr.0, yr.1, yt, auto_y, h_px, false);
            if auto_y {
                // Data running along the top or bottom edge (zeros,
                // saturations) would hide under the frame: give it a few
                // pixels of room.  The ticks stay the same.
                let ppu = h_px / (ya.hi - ya.lo);
                let room = EDGE_ROOM / ppu;
                let lo = if (yr.0 - ya.lo) * ppu < EDGE_TOUCH {
                    ya.lo - room
                } else {
                    ya.lo
                };
                let hi = if (ya.hi - yr.1) * ppu < EDGE_TOUCH {
                    ya.hi + room
                } else {
                    ya.hi
                };
                if (lo < ya.lo || hi > ya.hi) && lo.is_finite() && hi.is_finite() {
                    ya = axis_with_step(lo, hi, ya.step);
                }
            }
            return (xa, ya);
        }
        let xa = make_axis(xr.0, xr.1, xt, auto_x);
        let ya = make_axis(yr.0, yr.1, yt, auto_y);
        let ux = (xa.hi - xa.lo) / w_px;
        let uy = (ya.hi - ya.lo) / h_px;
        let u = ux.max(uy);
        if !(u.is_finite() && u > 0.0) {
            return (xa, ya);
        }
        let (cx, cy) = (xa.lo * 0.5 + xa.hi * 0.5, ya.lo * 0.5 + ya.hi * 0.5);
        let (hx, hy) = (u * w_px * 0.5, u * h_px * 0.5);
        let (xlo, xhi) = if ux < u { (cx - hx, cx + hx) } else { (xa.lo, xa.hi) };
        let (ylo, yhi) = if uy < u { (cy - hy, cy + hy) } else { (ya.lo, ya.hi) };
        let xa = self.fit_axis(xlo, xhi, xt, false, w_px, true);
        let ya = self.fit_axis(ylo, yhi, yt, false, h_px, false);
        // Same scale on both axes: use the same (coarser) step for a square
        // grid; its spacing in pixels satisfies both label constraints.
        let step = xa.step.max(ya.step);
        if step.is_finite() && xa.ticks.len() >= 2 && ya.ticks.len() >= 2 {
            (axis_with_step(xa.lo, xa.hi, step), axis_with_step(ya.lo, ya.hi, step))
        } else {
            (xa, ya)
        }
    }

    /// Draws the panel.  Returns `None` (having drawn everything but the
    /// legend) if the legend could not be placed inside without hiding data
    /// and `legend_outside` was not requested.
    fn draw(&mut self, canvas: &mut Canvas, legend_outside: bool) -> Option<PanelLayout> {
        let fonts = self.fonts;
        let p = self.panel;
        let c = self.cell;

        // Legend entries and box size.
        let max_label_w = (c.w as f32 * 0.36).max(40.0);
        let entries: Vec<Entry> = p
            .series
            .iter()
            .enumerate()
            .filter(|(_, s)| !s.label.trim().is_empty())
            .map(|(i, s)| Entry {
                label: fonts.fit(LEGEND, s.label.trim(), max_label_w),
                color: series_color(s, i),
                style: s.style,
            })
            .collect();
        let legend_lh = fonts.line_height(LEGEND);
        let row_h = legend_lh + 2;
        let legend_w =
            LPAD + SAMPLE + 8 + entries.iter().map(|e| self.text_w(LEGEND, &e.label)).max().unwrap_or(0) + LPAD;
        let legend_h = 2 * LPAD + entries.len() as i32 * row_h - 2;
        let outside = legend_outside && !entries.is_empty();

        // Fixed margins.
        let tick_lh = fonts.line_height(TICK);
        let label_lh = fonts.line_height(LABEL);
        let has_title = !p.title.trim().is_empty();
        let has_xl = !p.x_label.trim().is_empty();
        let has_yl = !p.y_label.trim().is_empty();
        let top_m =
            PAD + if has_title {
                fonts.line_height(PANEL_TITLE) + 2
            } else {
                0
            } + tick_lh / 2;
        let bottom_m = PAD + if has_xl { label_lh + 4 } else { 0 } + tick_lh + TICK_LEN + TICK_GAP;
        let base_left = PAD + if has_yl { label_lh + 6 } else { 0 } + TICK_LEN + TICK_GAP;
        let base_right = PAD + if outside { legend_w + 12 } else { 0 };

        // Data ranges.
        let ux = explicit(p.x_range);
        let uy = explicit(p.y_range);
        let has_data = extent(p, true, None).is_some();
        let xr = ux.or_else(|| extent(p, true, uy)).unwrap_or((0.0, 1.0));
        let yr = uy.or_else(|| extent(p, false, ux)).unwrap_or((0.0, 1.0));

        // Margins depend on tick labels, which depend on the plot size:
        // iterate until the margins are large enough (they only grow).
        let mut left_m = base_left + 24;
        let mut right_m = base_right;
        let mut frame = None;
        for _ in 0..6 {
            let x0 = c.x + left_m;
            let y0 = c.y + top_m;
            let x1 = (c.x + c.w - right_m - 1).max(x0 + 20);
            let y1 = (c.y + c.h - bottom_m - 1).max(y0 + 20);
            let (xa, ya) = self.axes((x1 - x0) as f64, (y1 - y0) as f64, xr, yr);
            let f = Frame { x0, y0, x1, y1, xa, ya };
            let ytw =
                f.ya.labels
                    .iter()
                    .map(|l| self.text_w(TICK, &tick_text(l)))
                    .max()
                    .unwrap_or(0);
            let need_left = base_left + ytw;
            let need_right = match (f.xa.ticks.last(), f.xa.labels.last()) {
                (Some(&t), Some(l)) => {
                    let half = self.text_w(TICK, &tick_text(l)) / 2 + 1;
                    let room = x1 - Frame::snap(f.px(t));
                    base_right.max(PAD / 2 + half - room)
                }
                _ => base_right,
            };
            let done = need_left <= left_m && need_right <= right_m;
            left_m = left_m.max(need_left);
            right_m = right_m.max(need_right);
            frame = Some(f);
            if done {
                break;
            }
        }
        let f = frame?;
        let (x0, y0, x1, y1) = (f.x0, f.y0, f.x1, f.y1);
        let mut layout = PanelLayout {
            cell: rect(c.x, c.y, c.x + c.w - 1, c.y + c.h - 1),
            plot: rect(x0, y0, x1, y1),
            legend: None,
            x_range: (f.xa.lo, f.xa.hi),
            y_range: (f.ya.lo, f.ya.hi),
        };

        // Panel title, centred over the plot area but kept inside the cell.
        if has_title {
            let t = fonts.fit(PANEL_TITLE, p.title.trim(), (c.w - 2 * PAD) as f32);
            let tw = self.text_w(PANEL_TITLE, &t);
            let cx = ((x0 + x1) / 2).min(c.x + c.w - PAD - tw / 2).max(c.x + PAD + tw / 2);
            fonts.draw(
                canvas,
                PANEL_TITLE,
                &t,
                cx,
                c.y + PAD,
                HAlign::Center,
                VAlign::Top,
                INK,
                false,
            );
        }

        // Grid.
        for &t in &f.xa.ticks {
            let x = Frame::snap(f.px(t));
            if x > x0 && x < x1 {
                canvas.vline(x, y0 + 1, y1 - 1, GRID);
            }
        }
        for &t in &f.ya.ticks {
            let y = Frame::snap(f.py(t));
            if y > y0 && y < y1 {
                canvas.hline(x0 + 1, x1 - 1, y, GRID);
            }
        }

        // Series.
        let lw = x1 - x0 + 1;
        let lh = y1 - y0 + 1;
        let mut layer = Layer::new(x0, y0, lw, lh);
        let mut occupancy = vec![false; (lw * lh) as usize];
        let reach = LINE_WIDTH / 2.0 + 1.0;
        let clip = (
            x0 as f64 - reach,
            y0 as f64 - reach,
            (x1 + 1) as f64 + reach,
            (y1 + 1) as f64 + reach,
        );
        let mut run: Vec<Pt> = Vec::new();
        let mut dec: Vec<Pt> = Vec::new();
        for (i, s) in p.series.iter().enumerate() {
            let mut st = Stroker {
                layer: &mut layer,
                pattern: pattern(s.style),
                half_width: LINE_WIDTH / 2.0,
                clip,
            };
            let mut flush = |run: &mut Vec<Pt>, st: &mut Stroker| {
                if !run.is_empty() {
                    decimate(run, &mut dec);
                    st.polyline(&dec);
                    run.clear();
                }
            };
            for (&x, &y) in s.x.iter().zip(&s.y) {
                let q = (f.px(x), f.py(y));
                if x.is_finite() && y.is_finite() && q.0.is_finite() && q.1.is_finite() {
                    run.push(q);
                } else {
                    flush(&mut run, &mut st);
                }
            }
            flush(&mut run, &mut st);
            layer.composite(canvas, series_color(s, i), Some(&mut occupancy));
            layer.clear();
        }

        if !has_data {
            fonts.draw(
                canvas,
                LABEL,
                "no data",
                (x0 + x1) / 2,
                (y0 + y1) / 2,
                HAlign::Center,
                VAlign::Center,
                MUTED,
                false,
            );
        }

        // Frame, ticks and tick labels.
        canvas.rect_outline(x0, y0, x1, y1, FRAME);
        for (&t, l) in f.xa.ticks.iter().zip(&f.xa.labels) {
            let x = Frame::snap(f.px(t)).clamp(x0, x1);
            canvas.vline(x, y1 + 1, y1 + TICK_LEN, FRAME);
            fonts.draw(
                canvas,
                TICK,
                &tick_text(l),
                x,
                y1 + TICK_LEN + TICK_GAP,
                HAlign::Center,
                VAlign::Top,
                TICK_INK,
                false,
            );
        }
        for (&t, l) in f.ya.ticks.iter().zip(&f.ya.labels) {
            let y = Frame::snap(f.py(t)).clamp(y0, y1);
            canvas.hline(x0 - TICK_LEN, x0 - 1, y, FRAME);
            fonts.draw(
                canvas,
                TICK,
                &tick_text(l),
                x0 - TICK_LEN - TICK_GAP,
                y,
                HAlign::Right,
                VAlign::Center,
                TICK_INK,
                false,
            );
        }

        // Axis labels.
        if has_xl {
            let t = fonts.fit(LABEL, p.x_label.trim(), (c.w - 2 * PAD) as f32);
            let tw = self.text_w(LABEL, &t);
            let cx = ((x0 + x1) / 2).min(c.x + c.w - PAD - tw / 2).max(c.x + PAD + tw / 2);
            fonts.draw(
                canvas,
                LABEL,
                &t,
                cx,
                c.y + c.h - PAD,
                HAlign::Center,
                VAlign::Bottom,
                INK,
                false,
            );
        }
        if has_yl {
            let t = fonts.fit(LABEL, p.y_label.trim(), (c.h - 2 * PAD) as f32);
            let tw = self.text_w(LABEL, &t);
            let cy = ((y0 + y1) / 2).min(c.y + c.h - PAD - tw / 2).max(c.y + PAD + tw / 2);
            fonts.draw(
                canvas,
                LABEL,
                &t,
                c.x + PAD,
                cy,
                HAlign::Left,
                VAlign::Center,
                INK,
                true,
            );
        }

        // Legend.
        if entries.is_empty() {
            return Some(layout);
        }
        let (bx, by, h, alpha) = if outside {
            (x1 + 12, y0, y1 - y0 + 1, 1.0)
        } else {
            let (bx, by) = self.best_inside(&f, &occupancy, legend_w, legend_h)?;
            (bx, by, legend_h, 0.9)
        };
        let h = self.draw_legend(canvas, &entries, bx, by, legend_w, h, alpha);
        layout.legend = Some(rect(bx, by, bx + legend_w - 1, by + h - 1));
        Some(layout)
    }

    /// The least-covering legend position inside the plot area, if one hides
    /// (almost) no data.
    fn best_inside(&self, f: &Frame, occ: &[bool], w: i32, h: i32) -> Option<(i32, i32)> {
        let pw = f.x1 - f.x0 + 1;
        let ph = f.y1 - f.y0 + 1;
        if w > pw - 2 * LEGEND_INSET || h > ph - 2 * LEGEND_INSET {
            return None;
        }
        let left = LEGEND_INSET;
        let right = pw - LEGEND_INSET - w;
        let top = LEGEND_INSET;
        let bottom = ph - LEGEND_INSET - h;
        let mid_x = (pw - w) / 2;
        let mid_y = (ph - h) / 2;
        let candidates = [
            (right, top),
            (left, top),
            (right, bottom),
            (left, bottom),
            (right, mid_y),
            (left, mid_y),
            (mid_x, top),
            (mid_x, bottom),
        ];
        let mut best: Option<(usize, (i32, i32))> = None;
        for &(lx, ly) in &candidates {
            let mut count = 0usize;
            for y in ly..ly + h {
                let row = (y * pw) as usize;
                count += occ[row + lx as usize..row + (lx + w) as usize]
                    .iter()
                    .filter(|&&o| o)
                    .count();
            }
            if best.is_none_or(|(b, _)| count < b) {
                best = Some((count, (lx, ly)));
            }
        }
        let (count, (lx, ly)) = best?;
        let tolerated = (w * h) as usize / 300;
        (count <= tolerated).then_some((f.x0 + lx, f.y0 + ly))
    }

    #[allow(clippy::too_many_arguments)]
    fn draw_legend(
        &self,
        canvas: &mut Canvas,
        entries: &[Entry],
        bx: i32,
        by: i32,
        w: i32,
        max_h: i32,
        alpha: f32,
    ) -> i32 {
        let fonts = self.fonts;
        let row_h = fonts.line_height(LEGEND) + 2;
        let fit_rows = ((max_h - 2 * LPAD + 2) / row_h).max(1) as usize;
        let (shown, more) = if entries.len() <= fit_rows {
            (entries.len(), 0)
        } else {
            let s = fit_rows.saturating_sub(1);
            (s, entries.len() - s)
        };
        let rows = shown + usize::from(more > 0);
        let h = 2 * LPAD + rows as i32 * row_h - 2;
        canvas.fill_rect(bx, by, bx + w, by + h, BG, alpha);
        canvas.rect_outline(bx, by, bx + w - 1, by + h - 1, LEGEND_BORDER);
        let mut layer = Layer::new(bx + LPAD - 2, by, SAMPLE + 4, h);
        for (k, e) in entries.iter().take(shown).enumerate() {
            let cy = by + LPAD + k as i32 * row_h + row_h / 2 - 1;
            let yline = cy as f64 + 0.5;
            let x_a = (bx + LPAD) as f64;
            let mut st = Stroker {
                layer: &mut layer,
                pattern: pattern(e.style),
                half_width: LINE_WIDTH / 2.0,
                clip: (x_a - 2.0, yline - 4.0, x_a + SAMPLE as f64 + 2.0, yline + 4.0),
            };
            st.polyline(&[(x_a, yline), (x_a + SAMPLE as f64, yline)]);
            layer.composite(canvas, e.color, None);
            layer.clear();
            fonts.draw(
                canvas,
                LEGEND,
                &e.label,
                bx + LPAD + SAMPLE + 8,
                cy,
                HAlign::Left,
                VAlign::Center,
                INK,
                false,
            );
        }
        if more > 0 {
            let cy = by + LPAD + shown as i32 * row_h + row_h / 2 - 1;
            fonts.draw(
                canvas,
                LEGEND,
                &format!("+{more} more"),
                bx + LPAD,
                cy,
                HAlign::Left,
                VAlign::Center,
                MUTED,
                false,
            );
        }
        h
    }
}

/// Tick label as displayed: typographic minus sign.
fn tick_text(l: &str) -> String {
    l.replace('-', "\u{2212}")
}
