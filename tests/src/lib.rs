//! System-level pieces written in Rust: scenario files read with serde, and the monolithic
//! closed loop of plant and controller without FMI (continuous-time reference and sampled-data
//! floor). The integration tests under `tests/tests/` load the packaged FMUs from `target/fmu`.

pub mod closed_loop;
pub mod csv;
pub mod golden;
pub mod loop_fmi3;
pub mod master;
pub mod memory_checks;
pub mod packaged;
pub mod packaged_fmi3;
pub mod scenario;
pub mod unload;
