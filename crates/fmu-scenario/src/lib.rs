//! `binaries/linux64/UamScenario.so` of `UamScenario.fmu`: the 34 FMI 2.0 Co-Simulation
//! functions of [`uam_fmus::ScenarioFmu`] (model, variables and semantics live in
//! `uam-fmus`; package with `uam_fmus::write_scenario_fmu`).

uam_fmi::export_fmi2!(uam_fmus::ScenarioFmu);
