//! Writes `UamScenario.fmu`, `UamController.fmu`, `UamPlant.fmu` and `UamSystem.ssp` into a
//! directory (default `target/ssp`), and
//! `UamSystem.json`, the `fmucontainer` description of the same system (helix, uam-adaptive).
//!
//! Build the cdylibs with the same profile first:
//! `cargo build --release -p fmu-scenario -p fmu-controller -p fmu-plant`, then
//! `cargo run --release -p uam-fmus --example write_ssp -- DIR`.

use std::path::PathBuf;

fn main() -> std::io::Result<()> {
    let dir = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "target/ssp".into()));
    let (c, p) = uam_fmus::write_fmus(&dir)?;
    let s = uam_fmus::write_scenario_fmu(&dir)?;
    let ssp = uam_fmus::ssp::write_uam_ssp(&dir)?;
    let json = dir.join("UamSystem.json");
    let text = uam_fmus::ssp::container_description(
        &uam_fmus::ssp::uam_components(&dir),
        &uam_fmus::ssp::DEFAULT_BINDINGS,
        uam_core::controller::DEFAULT_SAMPLE_PERIOD,
    )
    .map_err(std::io::Error::other)?;
    std::fs::write(&json, text)?;
    for f in [s, c, p, ssp, json] {
        println!("{}", f.display());
    }
    Ok(())
}
