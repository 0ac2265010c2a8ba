//! `fmu_controller` for FMI 3.0: the controller of docs/model.md section 2 as an FMI 3.0
//! Co-Simulation FMU with Event Mode for its direct feedthrough, from the same table and model
//! as the FMI 2.0 one (`controller_fmu::ControllerFmu`); the runtime `fmi3` exports the C ABI
//! for it. The binary is packaged as `binaries/x86_64-linux/fmu_controller.so` of
//! `target/fmu/fmi3/fmu_controller.fmu`.

fmi3::export_fmu!(controller_fmu::ControllerFmu);
