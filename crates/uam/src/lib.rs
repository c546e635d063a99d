//! # uam
//!
//! Scenarios end to end: the closed loop of the adaptive INDI controller
//! (`uam-core`) and the plant (`uam-plant`), metrics, CSV/JSON output, plots
//! and the `uam` command line.

// Index loops over parallel arrays (port names ↔ values) read better than zips here.
#![allow(clippy::needless_range_loop)]

pub mod effectiveness;
pub mod metrics;
pub mod output;
pub mod paper;
pub mod plots;
pub mod ports_doc;
pub mod runner;
#[cfg(feature = "fmu-import")]
pub mod via_fmu;
