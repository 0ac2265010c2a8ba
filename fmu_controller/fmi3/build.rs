//! Links the cdylib as every shipped FMI 3.0 FMU (`fmu_link`: only the fmi3* functions
//! exported, NODELETE).

fn main() {
    fmu_link::ship_cdylib(fmu_link::Standard::Fmi3);
}
