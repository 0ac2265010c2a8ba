//! The GUID an FMU checks at fmi2Instantiate: the one of its generated `modelDescription.xml`
//! (`model_description::guid::guid`, a hash of the description without its `guid`).

use std::any::TypeId;
use std::sync::{Mutex, OnceLock};

use model_description::FmuModel;

/// The GUID of model `M` (`"{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}"`), computed once per model
/// type and process from its variable table.
pub fn guid<M: FmuModel>() -> &'static str {
    // A static in a generic function is shared by all its instantiations, hence the map keyed
    // by type. It only ever holds one entry per FMU model linked into the process (one or two),
    // each leaked once: a cache, not mutable state that instances share.
    static CACHE: OnceLock<Mutex<Vec<(TypeId, &'static str)>>> = OnceLock::new();
    let key = TypeId::of::<M>();
    let cache = CACHE.get_or_init(|| Mutex::new(Vec::new()));
    let mut entries = cache
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    if let Some((_, guid)) = entries.iter().find(|(id, _)| *id == key) {
        return guid;
    }
    let guid: &'static str = Box::leak(model_description::guid::guid(M::table()).into_boxed_str());
    entries.push((key, guid));
    guid
}
