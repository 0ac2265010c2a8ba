//! The identity an FMU binary checks at instantiation (FMI 2.0's GUID, FMI 3.0's instantiation
//! token): computed from the model's table once per model, standard and process, then kept.

use std::any::TypeId;
use std::sync::{Mutex, OnceLock};

use model_description::{FmuModel, VariableTable};

/// The identity of model `M` that `compute` gives (`standard` keeps the two standards' apart).
pub fn cached<M: FmuModel>(
    standard: &'static str,
    compute: fn(&VariableTable<M>) -> String,
) -> &'static str {
    // A static in a generic function is shared by all its instantiations, hence the map keyed
    // by type. It only ever holds one entry per FMU model and standard linked into the process,
    // each leaked once: a cache, not mutable state that instances share.
    type Entries = Vec<((TypeId, &'static str), &'static str)>;
    static CACHE: OnceLock<Mutex<Entries>> = OnceLock::new();
    let key = (TypeId::of::<M>(), standard);
    let cache = CACHE.get_or_init(|| Mutex::new(Vec::new()));
    let mut entries = cache
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    if let Some((_, identity)) = entries.iter().find(|(k, _)| *k == key) {
        return identity;
    }
    let identity: &'static str = Box::leak(compute(M::table()).into_boxed_str());
    entries.push((key, identity));
    identity
}
