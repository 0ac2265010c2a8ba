//! The serialized FMU state (fmi2SerializeFMUstate / fmi2DeSerializeFMUstate).
//!
//! Layout (integers little-endian):
//!
//! | offset | size | content |
//! | --- | --- | --- |
//! | 0 | 8 | magic `FMI2RSST` |
//! | 8 | 4 | format version ([`FORMAT_VERSION`]) |
//! | 12 | 8 | total length of the blob in bytes, this header and the checksum included |
//! | 20 | 4 | GUID length `g` |
//! | 24 | g | GUID of the FMU that wrote it (UTF-8) |
//! | 24 + g | n | payload: JSON of the instance's time, start/stop time, FMI state, dirty flag and model |
//! | 24 + g + n | 4 | CRC-32 (IEEE, `crc32fast`) of every byte before it |
//!
//! JSON holds only finite numbers, and serde_json's `float_roundtrip` reads back every `f64`
//! bit for bit, so a state that round-trips is exactly the state that was taken. A blob is
//! refused when it is shorter than the header, its magic, length or checksum is wrong, its
//! version is not ours, its GUID is another FMU's, or its payload does not decode.

/// First bytes of every blob.
pub const MAGIC: [u8; 8] = *b"FMI2RSST";
/// Version of the layout and payload; a blob of any other version is refused.
pub const FORMAT_VERSION: u32 = 1;

const HEADER: usize = 24;
const CHECKSUM: usize = 4;

/// The fields of a structurally valid blob (magic, length and checksum checked).
#[derive(Debug, PartialEq, Eq)]
pub struct Parts<'a> {
    pub version: u32,
    pub guid: &'a [u8],
    pub payload: &'a [u8],
}

/// Writes a blob. `version` is [`FORMAT_VERSION`] except in tests that build foreign blobs.
pub fn encode(version: u32, guid: &str, payload: &[u8]) -> Vec<u8> {
    let total = HEADER + guid.len() + payload.len() + CHECKSUM;
    let mut blob = Vec::with_capacity(total);
    blob.extend_from_slice(&MAGIC);
    blob.extend_from_slice(&version.to_le_bytes());
    blob.extend_from_slice(&(total as u64).to_le_bytes());
    blob.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    blob.extend_from_slice(guid.as_bytes());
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
    if blob[..8] != MAGIC {
        return Err("the bytes are not a serialized FMU state of this runtime (bad magic)".into());
    }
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
    let guid_len = u32_at(blob, 20) as usize;
    if guid_len > body - HEADER {
        return Err("the serialized FMU state is corrupt: GUID length out of range".into());
    }
    Ok(Parts {
        version,
        guid: &blob[HEADER..HEADER + guid_len],
        payload: &blob[HEADER + guid_len..body],
    })
}

/// The payload of a blob written by this runtime for the FMU with GUID `guid`.
pub fn decode<'a>(blob: &'a [u8], guid: &str) -> Result<&'a [u8], String> {
    let parts = parse(blob)?;
    if parts.version != FORMAT_VERSION {
        return Err(format!(
            "the serialized FMU state has format version {}; this FMU reads version {FORMAT_VERSION}",
            parts.version
        ));
    }
    if parts.guid != guid.as_bytes() {
        return Err(format!(
            "the serialized FMU state belongs to the FMU with GUID {}, not to this one ({guid})",
            String::from_utf8_lossy(parts.guid)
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
        let blob = encode(FORMAT_VERSION, GUID, b"{\"x\":1}");
        assert_eq!(blob.len(), HEADER + GUID.len() + 7 + CHECKSUM);
        assert_eq!(decode(&blob, GUID), Ok(&b"{\"x\":1}"[..]));
    }

    #[test]
    fn every_corruption_is_refused() {
        let blob = encode(FORMAT_VERSION, GUID, b"{\"x\":1}");
        for i in 0..blob.len() {
            for bit in 0..8 {
                let mut bad = blob.clone();
                bad[i] ^= 1 << bit;
                assert!(decode(&bad, GUID).is_err(), "byte {i} bit {bit}");
            }
        }
        for len in 0..blob.len() {
            assert!(decode(&blob[..len], GUID).is_err(), "truncated to {len}");
        }
        let mut padded = blob.clone();
        padded.push(0);
        assert!(decode(&padded, GUID).is_err());
        let foreign = encode(FORMAT_VERSION, "{other}", b"{\"x\":1}");
        assert!(matches!(decode(&foreign, GUID), Err(e) if e.contains("{other}")));
        let future = encode(FORMAT_VERSION + 1, GUID, b"{\"x\":1}");
        assert!(matches!(decode(&future, GUID), Err(e) if e.contains("version 2")));
    }
}
