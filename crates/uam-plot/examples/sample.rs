//! Renders a demonstration figure: `cargo run --release -p uam-plot --example sample [OUT.png]`.

use std::path::PathBuf;
use std::time::Instant;

use uam_plot::{Figure, LineStyle, Panel, Series};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("uam-plot-sample.png"));

    let n = 35_000;
    let t: Vec<f64> = (0..n).map(|i| i as f64 * 0.001).collect();
    let pos = |f: fn(f64) -> f64| t.iter().map(|&t| f(t)).collect::<Vec<f64>>();

    let positions = Panel::new("Position", "time t [s]", "position [m]")
        .with_series(Series::new("x", t.clone(), pos(|t| 10.0 * (0.3 * t).cos())))
        .with_series(Series::new("y", t.clone(), pos(|t| 10.0 * (0.3 * t).sin())))
        .with_series(Series::new("z", t.clone(), pos(|t| -0.5 * t)).with_style(LineStyle::Dashed))
        .with_series(
            Series::new("z reference", t.clone(), pos(|t| -0.5 * t + 0.8 * (-t).exp())).with_style(LineStyle::Dotted),
        );

    let attitude = Panel::new("Attitude", "time t [s]", "angle [deg]")
        .with_series(Series::new(
            "roll φ",
            t.clone(),
            pos(|t| 5.0 * (2.0 * t).sin() * (-0.1 * t).exp()),
        ))
        .with_series(
            Series::new("pitch θ", t.clone(), pos(|t| 3.0 * (1.3 * t).cos() - 1.0)).with_style(LineStyle::DashDot),
        )
        .with_series(Series::new(
            "yaw ψ",
            t.clone(),
            pos(|t| 0.3 * 180.0 / std::f64::consts::PI * t % 90.0),
        ));

    // Acceleration with sensor noise and a telemetry dropout (NaN gap).
    let mut seed = 12345u64;
    let mut noise = move || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((seed >> 33) as f64 / (1u64 << 31) as f64) - 0.5
    };
    let mut az: Vec<f64> = t
        .iter()
        .map(|&t| -9.81 + 0.4 * (0.5 * t).sin() + 0.3 * noise())
        .collect();
    for v in &mut az[12_000..14_500] {
        *v = f64::NAN;
    }
    let accel = Panel::new("Specific force", "time t [s]", "a_z [m/s²]")
        .with_series(Series::new("measured", t.clone(), az))
        .with_series(
            Series::new("model", t.clone(), pos(|t| -9.81 + 0.4 * (0.5 * t).sin()))
                .with_style(LineStyle::Dashed)
                .with_color([0, 0, 0]),
        );

    let mut traj = Panel::new("Trajectory (top view)", "x [m]", "y [m]");
    traj.equal_aspect = true;
    traj.series.push(Series::new(
        "helix",
        pos(|t| 10.0 * (0.3 * t).cos()),
        pos(|t| 10.0 * (0.3 * t).sin()),
    ));
    traj.series
        .push(Series::new("start", vec![10.0, 10.0], vec![-1.0, 1.0]).with_style(LineStyle::Solid));

    let fig = Figure::new("UAM flight simulation — sample figure", 2, 2)
        .with_panel(positions)
        .with_panel(attitude)
        .with_panel(accel)
        .with_panel(traj);

    let t0 = Instant::now();
    fig.save_png(&out)?;
    println!("wrote {} in {:.1} ms", out.display(), t0.elapsed().as_secs_f64() * 1e3);
    Ok(())
}
