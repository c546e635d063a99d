//! A tiny software rasteriser: an RGB canvas, anti-aliased round-capped
//! strokes accumulated in a coverage layer, dash patterns and per-pixel-column
//! decimation of long polylines.
//!
//! Coordinates are continuous pixel coordinates: pixel `(i, j)` covers
//! `[i, i+1) × [j, j+1)` and its centre is `(i + 0.5, j + 0.5)`.

/// An RGB colour.
pub type Rgb = [u8; 3];

/// A point in continuous pixel coordinates.
pub type Pt = (f64, f64);

/// An 8-bit RGB image.
pub struct Canvas {
    pub w: i32,
    pub h: i32,
    pub data: Vec<u8>,
}

impl Canvas {
    pub fn new(w: u32, h: u32, bg: Rgb) -> Canvas {
        let mut data = Vec::with_capacity(w as usize * h as usize * 3);
        for _ in 0..(w as usize * h as usize) {
            data.extend_from_slice(&bg);
        }
        Canvas {
            w: w as i32,
            h: h as i32,
            data,
        }
    }

    /// Blends `c` with opacity `a` (0..=1) over pixel `(x, y)`; out-of-bounds
    /// pixels are ignored.
    #[inline]
    pub fn blend(&mut self, x: i32, y: i32, c: Rgb, a: f32) {
        if x < 0 || y < 0 || x >= self.w || y >= self.h || a <= 0.0 {
            return;
        }
        let i = (y as usize * self.w as usize + x as usize) * 3;
        if a >= 1.0 {
            self.data[i..i + 3].copy_from_slice(&c);
            return;
        }
        for (d, &s) in self.data[i..i + 3].iter_mut().zip(&c) {
            let v = *d as f32;
            *d = (v + (s as f32 - v) * a).round() as u8;
        }
    }

    /// Fills the half-open rectangle `[x0, x1) × [y0, y1)`.
    pub fn fill_rect(&mut self, x0: i32, y0: i32, x1: i32, y1: i32, c: Rgb, a: f32) {
        for y in y0.max(0)..y1.min(self.h) {
            for x in x0.max(0)..x1.min(self.w) {
                self.blend(x, y, c, a);
            }
        }
    }

    /// Horizontal 1-px line from `x0` to `x1` inclusive.
    pub fn hline(&mut self, x0: i32, x1: i32, y: i32, c: Rgb) {
        self.fill_rect(x0.min(x1), y, x0.max(x1) + 1, y + 1, c, 1.0);
    }

    /// Vertical 1-px line from `y0` to `y1` inclusive.
    pub fn vline(&mut self, x: i32, y0: i32, y1: i32, c: Rgb) {
        self.fill_rect(x, y0.min(y1), x + 1, y0.max(y1) + 1, c, 1.0);
    }

    /// 1-px outline of the rectangle with inclusive corners.
    pub fn rect_outline(&mut self, x0: i32, y0: i32, x1: i32, y1: i32, c: Rgb) {
        self.hline(x0, x1, y0, c);
        self.hline(x0, x1, y1, c);
        self.vline(x0, y0, y1, c);
        self.vline(x1, y0, y1, c);
    }
}

/// A coverage buffer (0..=1 per pixel) over a rectangular window of the
/// canvas.  Strokes are combined with `max`, so overlapping segments and
/// joints of one polyline never darken each other; the whole layer is then
/// composited once with a single colour.
pub struct Layer {
    ox: i32,
    oy: i32,
    w: i32,
    h: i32,
    cov: Vec<f32>,
    /// Touched area in layer coordinates: (min x, min y, max x, max y).
    dirty: Option<(i32, i32, i32, i32)>,
}

/// Longest piece a segment is split into before rasterising, so that the
/// per-piece bounding box stays tight around the stroke.
const PIECE: f64 = 8.0;

impl Layer {
    /// A layer covering canvas pixels `[ox, ox+w) × [oy, oy+h)`.
    pub fn new(ox: i32, oy: i32, w: i32, h: i32) -> Layer {
        let (w, h) = (w.max(1), h.max(1));
        Layer {
            ox,
            oy,
            w,
            h,
            cov: vec![0.0; w as usize * h as usize],
            dirty: None,
        }
    }

    /// Clears the coverage (only the touched area).
    pub fn clear(&mut self) {
        if let Some((x0, y0, x1, y1)) = self.dirty.take() {
            for y in y0..=y1 {
                let row = (y * self.w) as usize;
                self.cov[row + x0 as usize..=row + x1 as usize].fill(0.0);
            }
        }
    }

    /// Strokes the segment `a`–`b` (canvas coordinates) with round caps and
    /// half-width `hw`.  A zero-length segment is a dot.
    pub fn segment(&mut self, a: Pt, b: Pt, hw: f64) {
        let a = (a.0 - self.ox as f64, a.1 - self.oy as f64);
        let b = (b.0 - self.ox as f64, b.1 - self.oy as f64);
        let reach = hw + 0.5;
        let len = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
        if !len.is_finite() {
            return;
        }
        let n = ((len / PIECE).ceil() as usize).clamp(1, 1 << 20);
        for k in 0..n {
            let t0 = k as f64 / n as f64;
            let t1 = (k + 1) as f64 / n as f64;
            let p = (a.0 + (b.0 - a.0) * t0, a.1 + (b.1 - a.1) * t0);
            let q = (a.0 + (b.0 - a.0) * t1, a.1 + (b.1 - a.1) * t1);
            self.capsule(p, q, reach);
        }
    }

    /// Coverage of a capsule (layer coordinates), `reach` = half-width + ½ px
    /// of anti-aliasing ramp.
    fn capsule(&mut self, p: Pt, q: Pt, reach: f64) {
        let xmin = ((p.0.min(q.0) - reach).floor().max(0.0)) as i32;
        let ymin = ((p.1.min(q.1) - reach).floor().max(0.0)) as i32;
        let xmax = ((p.0.max(q.0) + reach).ceil().min(self.w as f64 - 1.0)) as i32;
        let ymax = ((p.1.max(q.1) + reach).ceil().min(self.h as f64 - 1.0)) as i32;
        if xmin > xmax || ymin > ymax {
            return;
        }
        let (dx, dy) = (q.0 - p.0, q.1 - p.1);
        let l2 = dx * dx + dy * dy;
        let r2 = reach * reach;
        let mut touched = false;
        for j in ymin..=ymax {
            let cy = j as f64 + 0.5 - p.1;
            let row = (j * self.w) as usize;
            for i in xmin..=xmax {
                let cx = i as f64 + 0.5 - p.0;
                let t = if l2 > 0.0 {
                    ((cx * dx + cy * dy) / l2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let fx = cx - t * dx;
                let fy = cy - t * dy;
                let d2 = fx * fx + fy * fy;
                if d2 >= r2 {
                    continue;
                }
                let c = (reach - d2.sqrt()).min(1.0) as f32;
                let cell = &mut self.cov[row + i as usize];
                if c > *cell {
                    *cell = c;
                }
                touched = true;
            }
        }
        if touched {
            self.dirty = Some(match self.dirty {
                None => (xmin, ymin, xmax, ymax),
                Some((a, b, c, d)) => (a.min(xmin), b.min(ymin), c.max(xmax), d.max(ymax)),
            });
        }
    }

    /// Composites the layer onto `canvas` in colour `c`.  If `occupancy` is
    /// given (same size as the layer), pixels with noticeable coverage are
    /// marked in it.
    pub fn composite(&self, canvas: &mut Canvas, c: Rgb, mut occupancy: Option<&mut [bool]>) {
        let Some((x0, y0, x1, y1)) = self.dirty else {
            return;
        };
        for y in y0..=y1 {
            let row = (y * self.w) as usize;
            for x in x0..=x1 {
                let a = self.cov[row + x as usize];
                if a > 0.0 {
                    canvas.blend(self.ox + x, self.oy + y, c, a);
                    if a > 0.1 {
                        if let Some(occ) = occupancy.as_deref_mut() {
                            occ[row + x as usize] = true;
                        }
                    }
                }
            }
        }
    }
}

/// Liang–Barsky clipping of the segment `a`–`b` to the rectangle
/// `[x0, x1] × [y0, y1]`; returns the visible parameter interval.
pub fn clip_segment(a: Pt, b: Pt, r: (f64, f64, f64, f64)) -> Option<(f64, f64)> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let mut t0 = 0.0f64;
    let mut t1 = 1.0f64;
    for (p, q) in [(-dx, a.0 - r.0), (dx, r.2 - a.0), (-dy, a.1 - r.1), (dy, r.3 - a.1)] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let s = q / p;
            if !s.is_finite() {
                return None;
            }
            if p < 0.0 {
                if s > t1 {
                    return None;
                }
                t0 = t0.max(s);
            } else {
                if s < t0 {
                    return None;
                }
                t1 = t1.min(s);
            }
        }
    }
    Some((t0, t1))
}

/// Strokes polylines into a [`Layer`] with an optional dash pattern
/// (alternating on/off lengths in pixels, measured along the path).
pub struct Stroker<'a> {
    pub layer: &'a mut Layer,
    /// Empty = solid.
    pub pattern: &'a [f64],
    pub half_width: f64,
    /// Clip rectangle (canvas coordinates, already widened by the stroke
    /// reach); segments are clipped before dashing so that far-away or huge
    /// coordinates cost nothing.
    pub clip: (f64, f64, f64, f64),
}

struct DashState {
    idx: usize,
    rem: f64,
}

impl Stroker<'_> {
    fn advance(&self, st: &mut DashState, d: f64) {
        if self.pattern.is_empty() || d.is_nan() || d <= 0.0 {
            return;
        }
        let period: f64 = self.pattern.iter().sum();
        let mut d = if d.is_finite() { d % period } else { 0.0 };
        // `d < period`, so at most one full cycle is walked.
        for _ in 0..=2 * self.pattern.len() + 1 {
            if d < st.rem {
                st.rem -= d;
                return;
            }
            d -= st.rem;
            st.idx = (st.idx + 1) % self.pattern.len();
            st.rem = self.pattern[st.idx];
        }
    }

    fn inside(&self, p: Pt) -> bool {
        let r = self.clip;
        p.0 >= r.0 && p.0 <= r.2 && p.1 >= r.1 && p.1 <= r.3
    }

    /// Strokes one connected run of points.  The dash pattern restarts at
    /// the beginning of every run.
    pub fn polyline(&mut self, pts: &[Pt]) {
        let Some(&first) = pts.first() else {
            return;
        };
        if pts.iter().all(|&p| p == first) {
            if self.inside(first) {
                self.layer.segment(first, first, self.half_width);
            }
            return;
        }
        let mut st = DashState {
            idx: 0,
            rem: self.pattern.first().copied().unwrap_or(f64::INFINITY),
        };
        for w in pts.windows(2) {
            let (a, b) = (w[0], w[1]);
            let len = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
            if len == 0.0 || !len.is_finite() {
                continue;
            }
            let Some((t0, t1)) = clip_segment(a, b, self.clip) else {
                self.advance(&mut st, len);
                continue;
            };
            let at = |s: f64| {
                let t = s / len;
                (a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t)
            };
            if self.pattern.is_empty() {
                self.layer.segment(at(t0 * len), at(t1 * len), self.half_width);
                continue;
            }
            let (mut s, s1) = (t0 * len, t1 * len);
            self.advance(&mut st, s);
            while s < s1 {
                let e = (s + st.rem).min(s1);
                if st.idx.is_multiple_of(2) {
                    self.layer.segment(at(s), at(e), self.half_width);
                }
                st.rem -= e - s;
                s = e;
                if st.rem <= 1e-9 {
                    st.idx = (st.idx + 1) % self.pattern.len();
                    st.rem = self.pattern[st.idx];
                }
            }
            self.advance(&mut st, len - s1);
        }
    }
}

/// Columns per pixel used by [`decimate`]: a quarter pixel bounds the
/// horizontal error to 0.25 px, so even long, gently curved arcs that stay in
/// one pixel column (trajectory extremes) keep their shape.
const DECIMATION_SUBCOLUMNS: f64 = 4.0;

/// Reduces a run of pixel-space points without visible change: consecutive
/// points that fall into the same quarter-pixel column are replaced by (at
/// most) the first, the lowest, the highest and the last of them, in their
/// original order.  Works for non-monotonic x too (trajectories).  The
/// output has at most four points per column change.
pub fn decimate(pts: &[Pt], out: &mut Vec<Pt>) {
    out.clear();
    let n = pts.len();
    if n <= 4 {
        out.extend_from_slice(pts);
        return;
    }
    let col = |p: Pt| (p.0 * DECIMATION_SUBCOLUMNS).floor() as i64;
    let mut i = 0;
    while i < n {
        let c = col(pts[i]);
        let mut j = i + 1;
        while j < n && col(pts[j]) == c {
            j += 1;
        }
        if j - i <= 4 {
            out.extend_from_slice(&pts[i..j]);
        } else {
            let (mut imin, mut imax) = (i, i);
            for k in i..j {
                if pts[k].1 < pts[imin].1 {
                    imin = k;
                }
                if pts[k].1 > pts[imax].1 {
                    imax = k;
                }
            }
            let (m1, m2) = if imin <= imax { (imin, imax) } else { (imax, imin) };
            for k in [i, m1, m2, j - 1] {
                if out.last() != Some(&pts[k]) {
                    out.push(pts[k]);
                }
            }
        }
        i = j;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimation_keeps_extremes_and_order() {
        let pts: Vec<Pt> = (0..1000)
            .map(|i| (10.0 + i as f64 * 0.0002, (i as f64 * 0.37).sin() * 50.0))
            .collect();
        let mut out = Vec::new();
        decimate(&pts, &mut out);
        assert!(out.len() <= 4 && out.len() >= 2);
        let ymin = pts.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
        let ymax = pts.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
        assert!(out.iter().any(|p| p.1 == ymin));
        assert!(out.iter().any(|p| p.1 == ymax));
        assert_eq!(out[0], pts[0]);
        assert_eq!(*out.last().unwrap(), pts[999]);

        // Sparse data is untouched.
        let pts: Vec<Pt> = (0..50).map(|i| (i as f64 * 3.0, i as f64)).collect();
        decimate(&pts, &mut out);
        assert_eq!(out, pts);
    }

    #[test]
    fn clipping() {
        let r = (0.0, 0.0, 10.0, 10.0);
        assert_eq!(clip_segment((-5.0, 5.0), (15.0, 5.0), r), Some((0.25, 0.75)));
        assert_eq!(clip_segment((-5.0, -5.0), (-1.0, 20.0), r), None);
        assert_eq!(clip_segment((1.0, 1.0), (2.0, 2.0), r), Some((0.0, 1.0)));
    }

    #[test]
    fn stroke_covers_expected_pixels() {
        let mut layer = Layer::new(0, 0, 20, 10);
        let mut s = Stroker {
            layer: &mut layer,
            pattern: &[],
            half_width: 0.75,
            clip: (-2.0, -2.0, 22.0, 12.0),
        };
        s.polyline(&[(2.0, 5.5), (18.0, 5.5)]);
        let row: f32 = (0..10).map(|y| layer.cov[y * 20 + 10]).sum();
        assert!((row - 1.5).abs() < 0.3, "coverage across line {row}");
        layer.clear();
        assert!(layer.cov.iter().all(|&c| c == 0.0));
    }

    #[test]
    fn dashes_leave_gaps() {
        let mut layer = Layer::new(0, 0, 100, 10);
        let mut s = Stroker {
            layer: &mut layer,
            pattern: &[6.0, 6.0],
            half_width: 0.75,
            clip: (-2.0, -2.0, 102.0, 12.0),
        };
        s.polyline(&[(0.0, 5.5), (100.0, 5.5)]);
        let on = (0..100).filter(|&x| layer.cov[5 * 100 + x] > 0.5).count();
        assert!(on > 35 && on < 75, "{on}");
    }
}
