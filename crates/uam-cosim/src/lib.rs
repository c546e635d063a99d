//! # uam-cosim — the two FMUs co-simulated, checked against the native closed loop
//!
//! A test-only crate (nothing in this library). Its tests package `UamController.fmu` and
//! `UamPlant.fmu` from the cdylibs of `fmu-controller` and `fmu-plant` (dev-dependencies, so
//! cargo builds them) and import them with the `fmi` crate (which needs libclang at build
//! time: `apt-get install libclang-dev`). The master in `tests/common` connects the FMUs by
//! matching port names and runs the native runner's loop order.
//!
//! | test | what |
//! |---|---|
//! | `tests/cosim_native.rs` | helix and step test (adaptive, fixed, bare UAV) vs `uam::runner::run`: every CSV column of every row bit-identical |
//! | `tests/fmu_state.rs` | get/set FMU state at 10 s, rerun to 20 s; serialize → free → deserialize into fresh instances |
//! | `tests/misuse.rs` | illegal calls on the real FMUs return `fmi2Error` with a logged message; instances free cleanly |
//! | `tests/concurrency.rs` | two instances of each FMU in two threads == the same runs sequentially |
//! | `benches/fmu_cosim_helix.rs` | the 35 s helix natively vs through both FMUs |
//!
//! `cargo test --release -p uam-cosim` (about a second per test in release; the debug build
//! of the plant is slow, about 1.5 min for `cosim_native`), `cargo bench -p uam-cosim`.
