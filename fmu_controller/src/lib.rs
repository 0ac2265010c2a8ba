//! `fmu_controller`: the controller of MODEL.md section 2, eqs. (5)-(24), as an FMI 2.0
//! Co-Simulation FMU. The whole FMU is `controller_model::fmu::ControllerFmu` (its variable table
//! and model); the runtime `fmi2` exports the C ABI for it.

fmi2::export_fmu!(controller_model::fmu::ControllerFmu);
