//! The identity a description gives its binary: FMI 2.0's `guid` and FMI 3.0's
//! `instantiationToken`, each the hash of its description written without it. The descriptions
//! carry no time stamp, so the same table always gives the same identity, and any change to
//! the interface changes it.

use sha2::{Digest, Sha256};

use crate::table::VariableTable;
use crate::xml::in_memory;
use crate::{fmi2, fmi3};

/// The FMI 2.0 GUID: [`hash_identity`] of the FMI 2.0 description written without `guid`.
pub fn guid<M>(table: &VariableTable<M>) -> String {
    hash_identity(&in_memory(fmi2::write_description(table, None)))
}

/// The FMI 3.0 `instantiationToken`: [`hash_identity`] of the FMI 3.0 description written
/// without it.
pub fn instantiation_token<M>(table: &VariableTable<M>) -> String {
    hash_identity(&in_memory(fmi3::write_description(table, None)))
}

/// SHA-256 of `text`, its first 16 bytes as `{8-4-4-4-12}` lower-case hex.
pub fn hash_identity(text: &str) -> String {
    let digest = Sha256::digest(text.as_bytes());
    let hex: String = digest[..16]
        .iter()
        .map(|byte| format!("{byte:02x}"))
        .collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}
