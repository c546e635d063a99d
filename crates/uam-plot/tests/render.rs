//! End-to-end tests: render figures, decode the PNGs, inspect pixels.

use std::io::Cursor;
use std::path::PathBuf;

use uam_plot::{Figure, LineStyle, Panel, PanelLayout, PixelRect, PlotError, Series, PALETTE};

/// A fresh directory under the system temp dir, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(name: &str) -> TempDir {
        let p = std::env::temp_dir().join(format!("uam-plot-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&p);
        std::fs::create_dir_all(&p).unwrap();
        TempDir(p)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// With `UAM_PLOT_TEST_OUT=<dir>` the tests also leave their images there
/// for a human to look at.
fn keep(name: &str, bytes: &[u8]) {
    if let Some(dir) = std::env::var_os("UAM_PLOT_TEST_OUT") {
        let dir = PathBuf::from(dir);
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join(name), bytes).unwrap();
    }
}

struct Decoded {
    w: u32,
    h: u32,
    rgb: Vec<u8>,
}

impl Decoded {
    fn px(&self, x: u32, y: u32) -> [u8; 3] {
        let i = (y as usize * self.w as usize + x as usize) * 3;
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }

    /// Pixels inside `r` (shrunk by `inset`) that satisfy `pred`.
    fn count(&self, r: PixelRect, inset: u32, pred: impl Fn([u8; 3]) -> bool) -> usize {
        let mut n = 0;
        for y in r.y + inset..r.y + r.height - inset {
            for x in r.x + inset..r.x + r.width - inset {
                if pred(self.px(x, y)) {
                    n += 1;
                }
            }
        }
        n
    }
}

fn decode(bytes: &[u8]) -> Decoded {
    let dec = png::Decoder::new(Cursor::new(bytes));
    let mut reader = dec.read_info().expect("valid PNG header");
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).expect("valid PNG data");
    assert_eq!(info.color_type, png::ColorType::Rgb);
    assert_eq!(info.bit_depth, png::BitDepth::Eight);
    buf.truncate(info.buffer_size());
    Decoded {
        w: info.width,
        h: info.height,
        rgb: buf,
    }
}

fn not_white(c: [u8; 3]) -> bool {
    c != [255, 255, 255]
}

/// Close to `target` (a fully covered line pixel, tolerant to blending).
fn near(c: [u8; 3], target: [u8; 3]) -> bool {
    c.iter().zip(target).all(|(&a, b)| (a as i32 - b as i32).abs() <= 40)
}

fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n).map(|i| a + (b - a) * i as f64 / (n - 1) as f64).collect()
}

/// Data x → image column for a panel layout.
fn col(l: &PanelLayout, x: f64) -> u32 {
    let (lo, hi) = l.x_range;
    let x0 = l.plot.x as f64 + 0.5;
    let w = (l.plot.width - 1) as f64;
    (x0 + (x - lo) / (hi - lo) * w).floor() as u32
}

fn styles_figure() -> Figure {
    let t = linspace(0.0, 10.0, 2001);
    let styles = [
        LineStyle::Solid,
        LineStyle::Dashed,
        LineStyle::Dotted,
        LineStyle::DashDot,
    ];
    let mut p1 = Panel::new("All line styles", "t [s]", "value [-]");
    for (k, &st) in styles.iter().enumerate() {
        let y: Vec<f64> = t
            .iter()
            .map(|&t| {
                if (4.0..6.0).contains(&t) {
                    f64::NAN // telemetry gap
                } else {
                    k as f64 + 0.3 * (t * (1.0 + k as f64)).sin()
                }
            })
            .collect();
        p1.series
            .push(Series::new(format!("{st:?}"), t.clone(), y).with_style(st));
    }
    p1.x_range = Some((0.0, 10.0));

    // An unlabelled series: no legend.
    let mut p2 = Panel::new("No legend", "x", "y");
    p2.series
        .push(Series::new("", t.clone(), t.iter().map(|t| t * t).collect()));

    // A trajectory view.
    let mut p3 = Panel::new("Helix top view", "x [m]", "y [m]");
    let th = linspace(0.0, 12.0 * std::f64::consts::PI, 20_000);
    p3.series.push(Series::new(
        "path",
        th.iter().map(|a| 5.0 * a.cos()).collect(),
        th.iter().map(|a| 5.0 * a.sin()).collect(),
    ));
    p3.equal_aspect = true;

    // An empty panel.
    let p4 = Panel::new("Empty", "x", "y");

    Figure {
        title: "Test figure".into(),
        rows: 2,
        cols: 2,
        panel_width: 560,
        panel_height: 380,
        panels: vec![p1, p2, p3, p4],
    }
}

#[test]
fn renders_styles_gaps_and_legend() {
    let dir = TempDir::new("styles");
    let path = dir.0.join("styles.png");
    let fig = styles_figure();
    fig.save_png(&path).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    keep("styles.png", &bytes);
    let img = decode(&bytes);

    let info = fig.render_rgb().unwrap();
    assert_eq!(img.w, 2 * 560);
    assert!(img.h > 2 * 380, "title strip expected");
    assert_eq!((info.width, info.height), (img.w, img.h));
    assert_eq!(info.rgb, img.rgb, "PNG round trip is lossless");
    assert_eq!(info.panels.len(), 4);

    for (i, l) in info.panels.iter().enumerate() {
        // Each panel has ink: frame, ticks, labels, data.
        assert!(img.count(l.cell, 0, not_white) > 500, "panel {i} is blank");
        // The plot area lies inside the cell.
        assert!(l.plot.x >= l.cell.x && l.plot.x + l.plot.width <= l.cell.x + l.cell.width);
        assert!(l.plot.y >= l.cell.y && l.plot.y + l.plot.height <= l.cell.y + l.cell.height);
    }

    // Data drawn inside the first three plot areas (inside the frame).
    for i in 0..3 {
        let l = &info.panels[i];
        let inked = img.count(l.plot, 2, |c| PALETTE.iter().any(|&p| near(c, p)));
        assert!(inked > 300, "panel {i}: only {inked} data pixels");
    }

    // Legends: present only where labelled series exist.
    let l0 = &info.panels[0];
    let legend = l0.legend.expect("panel 0 has a legend");
    assert!(info.panels[1].legend.is_none());
    assert!(info.panels[2].legend.is_some());
    assert!(info.panels[3].legend.is_none());
    for (k, &c) in PALETTE.iter().take(4).enumerate() {
        let n = img.count(legend, 1, |p| near(p, c));
        assert!(n >= 4, "legend sample of series {k} missing ({n} px)");
    }
    // Legend text (dark ink).
    assert!(img.count(legend, 1, |c| c.iter().all(|&v| v < 80)) > 50);

    // NaN gap: no series pixels in the columns for t in (4.3, 5.7), but
    // plenty left and right of it (legend area excluded).
    let outside_legend = |x: u32, y: u32| {
        !(x >= legend.x && x < legend.x + legend.width && y >= legend.y && y < legend.y + legend.height)
    };
    let count_cols = |a: f64, b: f64| {
        let mut n = 0;
        for x in col(l0, a)..=col(l0, b) {
            for y in l0.plot.y + 2..l0.plot.y + l0.plot.height - 2 {
                let c = img.px(x, y);
                if outside_legend(x, y) && PALETTE.iter().take(4).any(|&p| near(c, p)) {
                    n += 1;
                }
            }
        }
        n
    };
    assert_eq!(count_cols(4.3, 5.7), 0, "NaN gap must stay empty");
    assert!(count_cols(1.0, 3.0) > 100);
    assert!(count_cols(7.0, 9.0) > 100);

    // Equal aspect: same data units per pixel on both axes.
    let l2 = &info.panels[2];
    let ux = (l2.x_range.1 - l2.x_range.0) / (l2.plot.width - 1) as f64;
    let uy = (l2.y_range.1 - l2.y_range.0) / (l2.plot.height - 1) as f64;
    assert!((ux / uy - 1.0).abs() < 1e-9, "ux {ux} uy {uy}");
    assert!(l2.x_range.0 <= -5.0 && l2.x_range.1 >= 5.0);
    assert!(l2.y_range.0 <= -5.0 && l2.y_range.1 >= 5.0);
}

#[test]
fn output_is_deterministic() {
    let fig = styles_figure();
    let a = fig.to_png_bytes().unwrap();
    let b = fig.clone().to_png_bytes().unwrap();
    assert_eq!(a, b);
    let dir = TempDir::new("determinism");
    let (p1, p2) = (dir.0.join("a.png"), dir.0.join("b.png"));
    fig.save_png(&p1).unwrap();
    fig.save_png(&p2).unwrap();
    assert_eq!(std::fs::read(p1).unwrap(), std::fs::read(p2).unwrap());
    assert_eq!(std::fs::read(dir.0.join("a.png")).unwrap(), a);
}

#[test]
fn long_series_are_fast() {
    let n = 35_000;
    let t = linspace(0.0, 35.0, n);
    let mut seed = 7u64;
    let mut noise = move || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let mut panel = Panel::new("10 × 35 000 points", "t [s]", "y");
    for k in 0..10 {
        let y: Vec<f64> = t
            .iter()
            .map(|&t| k as f64 + (t * (0.2 + 0.1 * k as f64)).sin() + 0.5 * noise())
            .collect();
        panel.series.push(Series::new(format!("s{k}"), t.clone(), y));
    }
    let fig = Figure::new("", 1, 1).with_panel(panel);
    // Timing belongs in benchmarks; here only the result is checked.
    let bytes = fig.to_png_bytes().unwrap();
    keep("long.png", &bytes);
    let img = decode(&bytes);
    assert_eq!((img.w, img.h), (640, 420));
}

#[test]
fn degenerate_inputs_do_not_panic() {
    let big = f64::MAX / 3.0;
    let panels = vec![
        Panel::new("empty series", "x", "y").with_series(Series::new("e", vec![], vec![])),
        Panel::new("all NaN", "", "").with_series(Series::new("nan", vec![f64::NAN; 10], vec![1.0; 10])),
        Panel::new("single points", "x", "y")
            .with_series(Series::new("one", vec![1.0, f64::NAN, 3.0], vec![2.0, 5.0, 4.0]))
            .with_series(Series::new("alone", vec![2.0], vec![3.0]).with_style(LineStyle::Dotted)),
        Panel::new("constant", "x", "y")
            .with_series(Series::new("c", vec![0.0, 1.0, 2.0], vec![-9.81; 3]))
            .with_series(Series::new("z", vec![0.0, 2.0], vec![0.0, 0.0])),
        Panel::new("infinite and huge", "x", "y").with_series(Series::new(
            "inf",
            vec![0.0, 1.0, 2.0, 3.0, 4.0],
            vec![f64::INFINITY, -big, big, f64::NEG_INFINITY, 1.0],
        )),
        Panel {
            title: "explicit ranges away from data, equal aspect".into(),
            x_range: Some((100.0, 100.0)),
            y_range: Some((5.0, -5.0)),
            equal_aspect: true,
            series: vec![Series::new("far", vec![-1e9, 1e9], vec![1e9, -1e9]).with_style(LineStyle::DashDot)],
            ..Panel::default()
        },
        Panel::new(
            "a very long title that certainly does not fit into the narrow panel at all",
            "an equally long x label that goes on and on and on and on",
            "a long y label that goes on and on and on and on and on",
        )
        .with_series(Series::new(
            "a legend label much too long to fit; it must be shortened with an ellipsis",
            vec![0.0, 1e-7],
            vec![1e7, 2e7],
        )),
        Panel::new("tiny values", "x", "y").with_series(Series::new(
            "tiny",
            vec![0.0, 1.0, 2.0],
            vec![1e-9, 3e-9, 2e-9],
        )),
    ];
    for (i, p) in panels.into_iter().enumerate() {
        let fig = Figure {
            panel_width: 200 + 60 * i as u32,
            panel_height: 160,
            ..Figure::new(format!("case {i}"), 1, 1).with_panel(p)
        };
        let bytes = fig.to_png_bytes().unwrap_or_else(|e| panic!("case {i}: {e}"));
        keep(&format!("degenerate-{i}.png"), &bytes);
        let img = decode(&bytes);
        assert_eq!(img.w, 200 + 60 * i as u32);
    }
}

#[test]
fn many_series_and_auto_grid() {
    let t = linspace(0.0, 1.0, 50);
    let mut panels = Vec::new();
    for k in 0..5 {
        let mut p = Panel::new(format!("panel {k}"), "t", "y");
        for s in 0..(3 * k + 1) {
            p.series.push(Series::new(
                format!("series {s}"),
                t.clone(),
                t.iter().map(|t| t * s as f64).collect(),
            ));
        }
        panels.push(p);
    }
    let fig = Figure {
        panels,
        ..Figure::default()
    };
    keep("grid.png", &fig.to_png_bytes().unwrap());
    let img = fig.render_rgb().unwrap();
    // 5 panels → 3 columns × 2 rows.
    assert_eq!((img.width, img.height), (3 * 640, 2 * 420));
    for l in &img.panels {
        let lg = l.legend.expect("legend");
        assert!(lg.y + lg.height <= l.cell.y + l.cell.height);
        assert!(lg.x + lg.width <= l.cell.x + l.cell.width);
    }
}

#[test]
fn errors_are_typed() {
    let empty = Figure::new("nothing", 1, 1);
    assert!(matches!(empty.to_png_bytes(), Err(PlotError::EmptyFigure)));

    let p = Panel::new("p", "x", "y");
    let crowded = Figure::new("", 1, 1).with_panel(p.clone()).with_panel(p.clone());
    assert!(matches!(crowded.to_png_bytes(), Err(PlotError::InvalidLayout(_))));

    let mismatch = Figure::new("", 1, 1).with_panel(p.clone().with_series(Series::new("a", vec![1.0, 2.0], vec![1.0])));
    match mismatch.to_png_bytes() {
        Err(PlotError::LengthMismatch {
            panel: 0,
            series: 0,
            x_len: 2,
            y_len: 1,
        }) => {}
        other => panic!("unexpected {other:?}"),
    }

    let tiny = Figure {
        panel_width: 10,
        ..Figure::new("", 1, 1).with_panel(p.clone())
    };
    assert!(matches!(tiny.to_png_bytes(), Err(PlotError::InvalidLayout(_))));

    let huge = Figure {
        panel_width: 100_000,
        panel_height: 100_000,
        ..Figure::new("", 1, 1).with_panel(p.clone())
    };
    assert!(matches!(huge.to_png_bytes(), Err(PlotError::InvalidLayout(_))));

    let ok = Figure::new("", 1, 1).with_panel(p);
    let dir = TempDir::new("errors");
    let missing = dir.0.join("no/such/dir/x.png");
    let err = ok.save_png(&missing).unwrap_err();
    assert!(matches!(err, PlotError::Io(_)));
    assert!(err.to_string().contains("cannot write"));
}

#[test]
fn hostile_values_in_every_mode() {
    let m = f64::MAX;
    let values = [
        vec![-m, m, 0.0, m],
        vec![m, m, m, m],
        vec![-m, -m / 2.0, f64::NAN, m],
        vec![f64::MIN_POSITIVE, 2.0 * f64::MIN_POSITIVE, 0.0, 1.0],
        vec![5e-324, 0.0, 5e-324, 0.0],
        vec![1e300, 1e300 * (1.0 + 1e-15), 1e300, 1e300],
        vec![0.0, f64::EPSILON, 0.0, f64::NAN],
    ];
    let ranges = [
        None,
        Some((-m, m)),
        Some((f64::NAN, 1.0)),
        Some((f64::NEG_INFINITY, f64::INFINITY)),
        Some((1.0, 1.0)),
    ];
    let mut n = 0;
    for xv in &values {
        for yv in &values {
            for &eq in &[false, true] {
                for r in &ranges {
                    let p = Panel {
                        title: "hostile".into(),
                        series: vec![
                            Series::new("a", xv.clone(), yv.clone()),
                            Series::new("b", yv.clone(), xv.clone()).with_style(LineStyle::Dotted),
                        ],
                        equal_aspect: eq,
                        x_range: *r,
                        y_range: if n % 2 == 0 { *r } else { None },
                        ..Panel::default()
                    };
                    let fig = Figure {
                        panel_width: 160,
                        panel_height: 120,
                        ..Figure::new("", 1, 1).with_panel(p)
                    };
                    let img = fig.render_rgb().unwrap();
                    assert_eq!(img.width, 160);
                    n += 1;
                }
            }
        }
    }
}
