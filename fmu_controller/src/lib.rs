//! `fmu_controller`: the controller of docs/model.md section 2 as an FMI 2.0 Co-Simulation FMU.
//! The whole FMU is `controller_fmu::ControllerFmu` (its variable table and model); the runtime
//! `fmi2` exports the C ABI for it.

fmi2::export_fmu!(controller_fmu::ControllerFmu);
