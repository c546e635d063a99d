//! # uam
//!
//! Scenarios end to end: the closed loop of the adaptive INDI controller
//! (`uam-core`) and the plant (`uam-plant`), metrics, CSV/JSON output, plots
//! and the `uam` command line.

pub mod effectiveness;
pub mod metrics;
pub mod output;
pub mod runner;
pub mod plots;
