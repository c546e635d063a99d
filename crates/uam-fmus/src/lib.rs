//! # uam-fmus — the controller, the plant and the scenario as FMI 2.0 Co-Simulation models
//!
//! Three models on the [`uam_fmi`] harness, each declared once in its variable table:
//!
//! | model | type | shared library (cdylib crate) | FMU |
//! |---|---|---|---|
//! | the adaptive INDI controller | [`ControllerFmu`] | `crates/fmu-controller` → `libfmu_controller.so` | `UamController.fmu` |
//! | vehicle + arm + payload | [`PlantFmu`] | `crates/fmu-plant` → `libfmu_plant.so` | `UamPlant.fmu` |
//! | the scenario player (step / helix) | [`ScenarioFmu`] | `crates/fmu-scenario` → `libfmu_scenario.so` | `UamScenario.fmu` |
//!
//! [`ssp`] builds the SSP 1.0 system `UamSystem.ssp` of the three (and the `fmucontainer`
//! description of the same system) from the tables; [`write_scenario_fmu`] packages the third FMU.
//!
//! Every connected port name comes from [`uam_core::ports`], so the plant's outputs and the
//! controller's inputs (and vice versa) match by name. The semantics (timing, initial trim,
//! step handling) are in [`CONTROLLER_DESIGN`] and [`PLANT_DESIGN`], which are also shipped
//! in each FMU as `documentation/design.md`; `documentation/index.html` is generated from the
//! table.
//!
//! [`write_fmus`] packages both FMUs from the cdylibs cargo built. The committed
//! `fmu/<Model>/modelDescription.xml` files are checked against the generator by this
//! crate's tests (`UAM_BLESS=1 cargo test -p uam-fmus` rewrites them).

pub mod controller;
pub mod plant;
pub mod scenario;
pub mod ssp;
pub mod units;

use std::io;
use std::path::{Path, PathBuf};

pub use controller::ControllerFmu;
pub use plant::PlantFmu;
pub use scenario::ScenarioFmu;
use uam_fmi::package::{locate_cdylib, write_fmu};

/// The controller FMU's design notes (`documentation/design.md`).
pub const CONTROLLER_DESIGN: &str = include_str!("../doc/controller.md");
/// The plant FMU's design notes (`documentation/design.md`).
pub const PLANT_DESIGN: &str = include_str!("../doc/plant.md");
/// The scenario FMU's design notes (`documentation/design.md`).
pub const SCENARIO_DESIGN: &str = include_str!("../doc/scenario.md");
/// Cargo library name of the scenario's cdylib crate (`crates/fmu-scenario`).
pub const SCENARIO_LIB: &str = "fmu_scenario";
/// File name of the scenario FMU.
pub const SCENARIO_FMU: &str = "UamScenario.fmu";

/// Cargo library name of the controller's cdylib crate (`crates/fmu-controller`).
pub const CONTROLLER_LIB: &str = "fmu_controller";
/// Cargo library name of the plant's cdylib crate (`crates/fmu-plant`).
pub const PLANT_LIB: &str = "fmu_plant";

/// File names of the two FMUs.
pub const CONTROLLER_FMU: &str = "UamController.fmu";
/// See [`CONTROLLER_FMU`].
pub const PLANT_FMU: &str = "UamPlant.fmu";

/// Writes `out_dir/UamController.fmu` and `out_dir/UamPlant.fmu` (creating `out_dir`) and
/// returns their paths.
///
/// The shared libraries are the cdylibs `libfmu_controller.so` and `libfmu_plant.so` that
/// cargo built next to the running executable (see [`locate_cdylib`]): build them with the
/// same profile first, e.g. `cargo build -p fmu-controller -p fmu-plant` (or depend on the
/// two crates, which makes cargo build them). Use [`write_fmus_from`] to name them.
pub fn write_fmus(out_dir: &Path) -> io::Result<(PathBuf, PathBuf)> {
    write_fmus_from(out_dir, &locate_cdylib(CONTROLLER_LIB)?, &locate_cdylib(PLANT_LIB)?)
}

/// [`write_fmus`] with explicit shared libraries.
pub fn write_fmus_from(out_dir: &Path, controller_lib: &Path, plant_lib: &Path) -> io::Result<(PathBuf, PathBuf)> {
    std::fs::create_dir_all(out_dir)?;
    let controller = out_dir.join(CONTROLLER_FMU);
    write_fmu::<ControllerFmu>(
        &controller,
        controller_lib,
        &[("design.md", CONTROLLER_DESIGN.as_bytes())],
    )?;
    let plant = out_dir.join(PLANT_FMU);
    write_fmu::<PlantFmu>(&plant, plant_lib, &[("design.md", PLANT_DESIGN.as_bytes())])?;
    Ok((controller, plant))
}

/// Writes `out_dir/UamScenario.fmu` (creating `out_dir`) from the cdylib
/// `libfmu_scenario.so` cargo built next to the running executable (build it first, e.g.
/// `cargo build -p fmu-scenario`) and returns its path.
pub fn write_scenario_fmu(out_dir: &Path) -> io::Result<PathBuf> {
    write_scenario_fmu_from(out_dir, &locate_cdylib(SCENARIO_LIB)?)
}

/// [`write_scenario_fmu`] with an explicit shared library.
pub fn write_scenario_fmu_from(out_dir: &Path, scenario_lib: &Path) -> io::Result<PathBuf> {
    std::fs::create_dir_all(out_dir)?;
    let path = out_dir.join(SCENARIO_FMU);
    write_fmu::<ScenarioFmu>(&path, scenario_lib, &[("design.md", SCENARIO_DESIGN.as_bytes())])?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;
    use uam_fmi::{Causality, Fmi2Model};

    #[test]
    fn the_tables_are_valid() {
        uam_fmi::validate_table::<ControllerFmu>();
        uam_fmi::validate_table::<PlantFmu>();
        uam_fmi::validate_table::<ScenarioFmu>();
    }

    fn vr_is_index<M: Fmi2Model>() {
        for (i, v) in M::variables().iter().enumerate() {
            assert_eq!(v.value_reference as usize, i, "{}", v.name);
        }
    }

    #[test]
    fn value_references_are_indices() {
        vr_is_index::<ControllerFmu>();
        vr_is_index::<PlantFmu>();
        vr_is_index::<ScenarioFmu>();
    }

    /// Every controller input named like a plant output is fed by it and vice versa; the
    /// only inputs left unconnected are the scenario's.
    #[test]
    fn ports_connect_by_name() {
        let find =
            |table: &[(&'static str, Causality)], name: &str| table.iter().find(|(n, _)| *n == name).map(|(_, c)| *c);
        let c: Vec<_> = ControllerFmu::variables()
            .iter()
            .map(|v| (v.name, v.causality))
            .collect();
        let p: Vec<_> = PlantFmu::variables().iter().map(|v| (v.name, v.causality)).collect();
        let mut connected = 0;
        for (name, causality) in &c {
            match (causality, find(&p, name)) {
                (Causality::Input, Some(Causality::Output)) | (Causality::Output, Some(Causality::Input)) => {
                    connected += 1
                }
                (Causality::Input, None) => assert!(name.starts_with("ref."), "{name} is fed by nobody"),
                (_, None) => {}
                (_, Some(other)) => {
                    assert!(
                        matches!(causality, Causality::Parameter) && other == Causality::Parameter,
                        "{name}: {causality:?} vs {other:?}"
                    )
                }
            }
        }
        assert_eq!(connected, 20 + 5);
        for (name, causality) in &p {
            if *causality == Causality::Input && find(&c, name).is_none() {
                assert!(
                    name.starts_with("arm.") || name.starts_with("payload."),
                    "{name} is fed by nobody"
                );
            }
        }
    }
}
