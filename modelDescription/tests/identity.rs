//! The GUID (FMI 2.0) and the instantiation token (FMI 3.0): each the hash of its description
//! written without it (docs/interface.md "Model description rules"), the same for the same
//! table, and different when the interface it describes changes. And the numbers the
//! descriptions print, which must read back as the same `f64`.

mod common;

use common::{
    parse, TOY, TOY_OTHER_DESCRIPTION, TOY_OTHER_FMI3_ONLY_START, TOY_OTHER_START,
    TOY_WITH_EVENT_MODE,
};
use model_description::guid::{guid, hash_identity, instantiation_token};
use model_description::xml::format_real;
use model_description::{fmi2, fmi3};
use sha2::{Digest, Sha256};

/// The first 128 bits of the SHA-256 of `text`, as lower-case hex: computed here with sha2
/// directly, independently of the crate's formatting.
fn first_128_bits_hex(text: &str) -> String {
    Sha256::digest(text.as_bytes())[..16]
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

fn assert_identity_format(id: &str) {
    assert!(id.starts_with('{') && id.ends_with('}'), "{id}");
    let groups: Vec<&str> = id[1..id.len() - 1].split('-').collect();
    let lengths: Vec<usize> = groups.iter().map(|g| g.len()).collect();
    assert_eq!(lengths, [8, 4, 4, 4, 12], "{id}");
    assert!(
        groups.iter().all(|g| g
            .bytes()
            .all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b))),
        "lower-case hex: {id}"
    );
}

#[test]
fn guid_is_the_hash_of_the_fmi2_description_without_it() {
    let xml = fmi2::model_description_xml(&TOY);
    let id = guid(&TOY);
    assert_identity_format(&id);
    assert_eq!(parse(&xml).attribute("guid"), Some(id.as_str()));
    // Take the attribute out again: what is left hashes to the GUID.
    let without = xml.replacen(&format!(" guid=\"{id}\""), "", 1);
    assert_eq!(without.len() + " guid=\"\"".len() + id.len(), xml.len());
    assert_eq!(
        id.replace(['{', '}', '-'], ""),
        first_128_bits_hex(&without)
    );
    assert_eq!(hash_identity(&without), id);
}

#[test]
fn instantiation_token_is_the_hash_of_the_fmi3_description_without_it() {
    let xml = fmi3::model_description_xml(&TOY);
    let token = instantiation_token(&TOY);
    assert_identity_format(&token);
    assert_eq!(
        parse(&xml).attribute("instantiationToken"),
        Some(token.as_str())
    );
    let without = xml.replacen(&format!(" instantiationToken=\"{token}\""), "", 1);
    assert_eq!(
        without.len() + " instantiationToken=\"\"".len() + token.len(),
        xml.len()
    );
    assert_eq!(
        token.replace(['{', '}', '-'], ""),
        first_128_bits_hex(&without)
    );
    assert_ne!(token, guid(&TOY), "two different descriptions");
}

#[test]
fn output_is_deterministic() {
    assert_eq!(
        fmi2::model_description_xml(&TOY),
        fmi2::model_description_xml(&TOY)
    );
    assert_eq!(
        fmi3::model_description_xml(&TOY),
        fmi3::model_description_xml(&TOY)
    );
    assert_eq!(guid(&TOY), guid(&TOY));
    assert_eq!(instantiation_token(&TOY), instantiation_token(&TOY));
    // A second table (another static, another ModelInfo value) with the same FMI 2.0 content
    // gives the same bytes: nothing depends on addresses or on a particular instance.
    assert_eq!(
        fmi2::model_description_xml(&TOY),
        fmi2::model_description_xml(&TOY_WITH_EVENT_MODE)
    );
}

#[test]
fn identity_changes_with_a_start_value_or_a_description() {
    for changed in [&TOY_OTHER_START, &TOY_OTHER_DESCRIPTION] {
        assert_ne!(guid(&TOY), guid(changed));
        assert_ne!(instantiation_token(&TOY), instantiation_token(changed));
    }
}

#[test]
fn the_guid_follows_the_fmi2_interface_only() {
    // What FMI 2.0 does not describe (an FMI 3.0-only variable, Event Mode, directional
    // derivatives) leaves its GUID alone and changes the token.
    for changed in [&TOY_OTHER_FMI3_ONLY_START, &TOY_WITH_EVENT_MODE] {
        assert_eq!(guid(&TOY), guid(changed));
        assert_ne!(instantiation_token(&TOY), instantiation_token(changed));
    }
}

#[test]
fn reals_print_so_they_round_trip() {
    for value in [
        0.0,
        -0.0,
        1e-4,
        1e-5,
        0.1,
        2.0 / 3.0,
        1e16,
        -1.5e-300,
        f64::MIN_POSITIVE,
        f64::MAX,
        5e-324,
        std::f64::consts::PI,
    ] {
        let text = format_real(value);
        let back: f64 = text.parse().unwrap_or(f64::NAN);
        // Bit for bit: -0.0 stays -0.0, the shortest text that parses back to the same f64.
        assert_eq!(back.to_bits(), value.to_bits(), "{value} printed as {text}");
        // An xs:double lexical form: digits, sign, '.', 'e' only (no "inf", no locale).
        assert!(
            text.bytes()
                .all(|b| b.is_ascii_digit() || b"-.e".contains(&b)),
            "{text}"
        );
    }
    assert_eq!(format_real(1e-4), "0.0001");
    assert_eq!(format_real(1e-5), "1e-5");
    assert_eq!(format_real(10.0), "10.0");
    // The xs:double spellings of the non-finite values.
    assert_eq!(format_real(f64::INFINITY), "INF");
    assert_eq!(format_real(f64::NEG_INFINITY), "-INF");
    assert_eq!(format_real(f64::NAN), "NaN");
}
