//! The GUID an FMU checks at fmi2Instantiate: the one of its generated `modelDescription.xml`
//! (`model_description::guid::guid`, a hash of the description without its `guid`).

use model_description::FmuModel;

/// The GUID of model `M` (`"{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}"`), computed once per model
/// type and process from its variable table.
pub fn guid<M: FmuModel>() -> &'static str {
    fmu_runtime::identity::cached::<M>("FMI 2.0", model_description::guid::guid)
}
