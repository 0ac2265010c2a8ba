//! The instantiation token an FMU checks at fmi3InstantiateCoSimulation: the one of its
//! generated FMI 3.0 `modelDescription.xml` (`model_description::guid::instantiation_token`, a
//! hash of the description without it).

use model_description::FmuModel;

/// The instantiation token of model `M`, computed once per model type and process from its
/// variable table.
pub fn instantiation_token<M: FmuModel>() -> &'static str {
    fmu_runtime::identity::cached::<M>("FMI 3.0", model_description::guid::instantiation_token)
}
