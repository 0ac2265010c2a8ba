//! `fmu_plant`: the plant of docs/model.md section 1 as an FMI 2.0 Co-Simulation FMU. The whole
//! FMU is `plant_fmu::PlantFmu` (its variable table and model); the runtime `fmi2` exports the C
//! ABI for it.

fmi2::export_fmu!(plant_fmu::PlantFmu);
