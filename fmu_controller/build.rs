//! Links the cdylib as every shipped FMI 2.0 FMU (`fmu_link`: only the fmi2* functions
//! exported, NODELETE).

fn main() {
    fmu_link::ship_cdylib(fmu_link::Standard::Fmi2);
}
