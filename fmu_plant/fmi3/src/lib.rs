//! `fmu_plant` for FMI 3.0: the plant of docs/model.md section 1 as an FMI 3.0 Co-Simulation
//! FMU, from the same table and model as the FMI 2.0 one (`plant_fmu::PlantFmu`); the runtime
//! `fmi3` exports the C ABI for it. The binary is packaged as
//! `binaries/x86_64-linux/fmu_plant.so` of `target/fmu/fmi3/fmu_plant.fmu`.

fmi3::export_fmu!(plant_fmu::PlantFmu);
