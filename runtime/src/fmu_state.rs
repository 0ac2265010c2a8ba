//! The serialized FMU state of both runtimes (fmi2SerializeFMUstate, fmi3SerializeFMUState and
//! their inverses).
//!
//! Layout (integers little-endian):
//!
//! | offset | size | content |
//! | --- | --- | --- |
//! | 0 | 8 | magic: `FMI2RSST` (FMI 2.0) or `FMI3RSST` (FMI 3.0) |
//! | 8 | 4 | format version ([`FORMAT_VERSION`]) |
//! | 12 | 8 | total length of the blob in bytes, this header and the checksum included |
//! | 20 | 4 | identity length `g` |
//! | 24 | g | identity of the FMU that wrote it: its GUID or instantiation token (UTF-8) |
//! | 24 + g | n | payload: JSON of the instance's time, start/stop time, FMI state, dirty flag and model |
//! | 24 + g + n | 4 | CRC-32 (IEEE, `crc32fast`) of every byte before it |
//!
//! JSON holds only finite numbers, and serde_json's `float_roundtrip` reads back every `f64`
//! bit for bit, so a state that round-trips is exactly the state that was taken. A blob is
//! refused when it is shorter than the header, its magic, length or checksum is wrong, it was
//! written by the other standard's runtime, its version is not ours, its identity is another
//! FMU's, or its payload does not decode.

/// The standard a blob belongs to, by its magic.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Standard {
    pub magic: [u8; 8],
    /// As messages name it.
    pub name: &'static str,
    /// What the identity is called in that standard.
    pub identity: &'static str,
}

pub const FMI2: Standard = Standard {
    magic: *b"FMI2RSST",
    name: "FMI 2.0",
    identity: "GUID",
};

pub const FMI3: Standard = Standard {
    magic: *b"FMI3RSST",
    name: "FMI 3.0",
    identity: "instantiation token",
};

const STANDARDS: [Standard; 2] = [FMI2, FMI3];
/// Version of the layout and payload; a blob of any other version is refused.
pub const FORMAT_VERSION: u32 = 1;

const HEADER: usize = 24;
const CHECKSUM: usize = 4;

/// The fields of a structurally valid blob (magic, length and checksum checked).
#[derive(Debug, PartialEq, Eq)]
pub struct Parts<'a> {
    pub standard: Standard,
    pub version: u32,
    pub identity: &'a [u8],
    pub payload: &'a [u8],
}

/// Writes a blob. `version` is [`FORMAT_VERSION`] except in tests that build foreign blobs.
pub fn encode(standard: Standard, version: u32, identity: &str, payload: &[u8]) -> Vec<u8> {
    let total = HEADER + identity.len() + payload.len() + CHECKSUM;
    let mut blob = Vec::with_capacity(total);
    blob.extend_from_slice(&standard.magic);
    blob.extend_from_slice(&version.to_le_bytes());
    blob.extend_from_slice(&(total as u64).to_le_bytes());
    blob.extend_from_slice(&(identity.len() as u32).to_le_bytes());
    blob.extend_from_slice(identity.as_bytes());
    blob.extend_from_slice(payload);
    let checksum = crc32fast::hash(&blob);
    blob.extend_from_slice(&checksum.to_le_bytes());
    blob
}

fn u32_at(blob: &[u8], offset: usize) -> u32 {
    let mut bytes = [0; 4];
    bytes.copy_from_slice(&blob[offset..offset + 4]);
    u32::from_le_bytes(bytes)
}

fn u64_at(blob: &[u8], offset: usize) -> u64 {
    let mut bytes = [0; 8];
    bytes.copy_from_slice(&blob[offset..offset + 8]);
    u64::from_le_bytes(bytes)
}

/// Checks magic, length and checksum, and splits the blob.
pub fn parse(blob: &[u8]) -> Result<Parts<'_>, String> {
    if blob.len() < HEADER + CHECKSUM {
        return Err(format!(
            "the serialized FMU state is truncated: {} bytes, fewer than the {} of an empty one",
            blob.len(),
            HEADER + CHECKSUM
        ));
    }
    let Some(standard) = STANDARDS.into_iter().find(|s| blob[..8] == s.magic) else {
        return Err("the bytes are not a serialized FMU state of this runtime (bad magic)".into());
    };
    let declared = u64_at(blob, 12);
    if declared != blob.len() as u64 {
        return Err(format!(
            "the serialized FMU state declares {declared} bytes but {} were given (truncated or padded)",
            blob.len()
        ));
    }
    let body = blob.len() - CHECKSUM;
    let stored = u32_at(blob, body);
    let computed = crc32fast::hash(&blob[..body]);
    if stored != computed {
        return Err(format!(
            "the serialized FMU state is corrupt: CRC-32 {computed:08x} of the contents, {stored:08x} stored"
        ));
    }
    let version = u32_at(blob, 8);
    let identity_len = u32_at(blob, 20) as usize;
    if identity_len > body - HEADER {
        return Err("the serialized FMU state is corrupt: identity length out of range".into());
    }
    Ok(Parts {
        standard,
        version,
        identity: &blob[HEADER..HEADER + identity_len],
        payload: &blob[HEADER + identity_len..body],
    })
}

/// The payload of a blob written by this runtime in `standard` for the FMU whose GUID or
/// instantiation token is `identity`.
pub fn decode<'a>(blob: &'a [u8], standard: Standard, identity: &str) -> Result<&'a [u8], String> {
    let parts = parse(blob)?;
    if parts.standard != standard {
        return Err(format!(
            "the serialized FMU state was written by an {} FMU; this FMU is {} (the two \
             standards' states are not interchangeable)",
            parts.standard.name, standard.name
        ));
    }
    if parts.version != FORMAT_VERSION {
        return Err(format!(
            "the serialized FMU state has format version {}; this FMU reads version {FORMAT_VERSION}",
            parts.version
        ));
    }
    if parts.identity != identity.as_bytes() {
        return Err(format!(
            "the serialized FMU state belongs to the FMU with {} {}, not to this one ({identity})",
            standard.identity,
            String::from_utf8_lossy(parts.identity)
        ));
    }
    Ok(parts.payload)
}

#[cfg(test)]
mod tests {
    use super::*;

    const GUID: &str = "{01234567-89ab-cdef-0123-456789abcdef}";

    #[test]
    fn round_trip() {
        let blob = encode(FMI2, FORMAT_VERSION, GUID, b"{\"x\":1}");
        assert_eq!(blob.len(), HEADER + GUID.len() + 7 + CHECKSUM);
        assert_eq!(decode(&blob, FMI2, GUID), Ok(&b"{\"x\":1}"[..]));
    }

    #[test]
    fn every_corruption_is_refused() {
        let blob = encode(FMI2, FORMAT_VERSION, GUID, b"{\"x\":1}");
        for i in 0..blob.len() {
            for bit in 0..8 {
                let mut bad = blob.clone();
                bad[i] ^= 1 << bit;
                assert!(decode(&bad, FMI2, GUID).is_err(), "byte {i} bit {bit}");
            }
        }
        for len in 0..blob.len() {
            assert!(
                decode(&blob[..len], FMI2, GUID).is_err(),
                "truncated to {len}"
            );
        }
        let mut padded = blob.clone();
        padded.push(0);
        assert!(decode(&padded, FMI2, GUID).is_err());
        let foreign = encode(FMI2, FORMAT_VERSION, "{other}", b"{\"x\":1}");
        assert!(matches!(decode(&foreign, FMI2, GUID), Err(e) if e.contains("{other}")));
        let future = encode(FMI2, FORMAT_VERSION + 1, GUID, b"{\"x\":1}");
        assert!(matches!(decode(&future, FMI2, GUID), Err(e) if e.contains("version 2")));
        let other_standard = encode(FMI3, FORMAT_VERSION, GUID, b"{\"x\":1}");
        assert!(matches!(decode(&other_standard, FMI2, GUID), Err(e) if e.contains("FMI 3.0 FMU")));
        assert!(decode(&other_standard, FMI3, GUID).is_ok());
    }
}
