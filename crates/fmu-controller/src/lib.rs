//! `binaries/linux64/UamController.so` of `UamController.fmu`: the 34 FMI 2.0 Co-Simulation
//! functions of [`uam_fmus::ControllerFmu`] (model, variables and semantics live in
//! `uam-fmus`; package with `uam_fmus::write_fmus`).

uam_fmi::export_fmi2!(uam_fmus::ControllerFmu);
