//! `binaries/linux64/UamPlant.so` of `UamPlant.fmu`: the 34 FMI 2.0 Co-Simulation functions
//! of [`uam_fmus::PlantFmu`] (model, variables and semantics live in `uam-fmus`; package
//! with `uam_fmus::write_fmus`).

uam_fmi::export_fmi2!(uam_fmus::PlantFmu);
