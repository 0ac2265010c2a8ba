//! The committed `modelDescription.xml` files: each must be what its table writes, so that a
//! change of the interface is a reviewed diff. `--update` rewrites a stale one.

use std::fs;
use std::path::Path;

/// Compares the generated description with the committed one; with `update`, rewrites it.
/// Returns what it did, in words.
pub fn check_committed(path: &Path, generated: &str, update: bool) -> Result<String, String> {
    let shown = path.display();
    let committed = match fs::read_to_string(path) {
        Ok(text) => Some(text),
        Err(error) if error.kind() == std::io::ErrorKind::NotFound => None,
        Err(error) => return Err(format!("cannot read {shown}: {error}")),
    };
    match committed {
        Some(text) if text == generated => Ok(format!("{shown} is up to date")),
        _ if update => {
            fs::write(path, generated).map_err(|e| format!("cannot write {shown}: {e}"))?;
            Ok(format!(
                "{shown} rewritten from the variable table: review the diff and commit it"
            ))
        }
        None => Err(format!(
            "{shown} is missing. Generate it with `cargo fmu --update` and commit it."
        )),
        Some(text) => Err(format!(
            "{shown} is stale: the variable table changed the interface ({}). Run `cargo fmu \
             --update`, review the diff (value references, units, start values, GUID) and \
             commit it.",
            first_difference(&text, generated)
        )),
    }
}

fn first_difference(committed: &str, generated: &str) -> String {
    let mut committed_lines = committed.lines();
    let mut generated_lines = generated.lines();
    let mut number = 1;
    loop {
        match (committed_lines.next(), generated_lines.next()) {
            (Some(a), Some(b)) if a == b => number += 1,
            (None, None) => return "they differ only in line endings".to_owned(),
            (a, b) => {
                return format!(
                    "first difference at line {number}: committed {:?}, generated {:?}",
                    a.map(str::trim).unwrap_or("<end of file>"),
                    b.map(str::trim).unwrap_or("<end of file>")
                )
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmus::{committed_descriptions, describe, FMUS};
    use crate::layout::Layout;
    use crate::test_fixtures::{scratch, toy_table};
    use model_description::fmi2::model_description_xml;
    use model_description::Standard;

    /// `cargo test` fails when a committed description is stale (`cargo fmu` fails too).
    #[test]
    fn committed_descriptions_are_current() -> Result<(), String> {
        let layout = Layout::of_this_workspace();
        let checked = committed_descriptions(&layout, FMUS.iter(), false)?;
        assert_eq!(checked.len(), FMUS.len());
        Ok(())
    }

    #[test]
    fn stale_missing_and_updated_descriptions() -> Result<(), String> {
        let dir = scratch("stale")?;
        let path = dir.join("modelDescription.xml");
        let generated = model_description_xml(toy_table());
        assert_eq!(
            describe(toy_table(), Standard::Fmi2)?.model_description,
            generated
        );

        let missing = check_committed(&path, &generated, false)
            .err()
            .unwrap_or_default();
        assert!(
            missing.contains("is missing") && missing.contains("--update"),
            "{missing}"
        );

        let done = check_committed(&path, &generated, true)?;
        assert!(done.contains("rewritten"), "{done}");
        assert_eq!(
            fs::read_to_string(&path).map_err(|e| e.to_string())?,
            generated
        );
        assert!(check_committed(&path, &generated, false)?.contains("up to date"));

        let edited = generated.replace("start=\"1.5\"", "start=\"2.5\"");
        assert_ne!(edited, generated);
        fs::write(&path, &edited).map_err(|e| e.to_string())?;
        let stale = check_committed(&path, &generated, false)
            .err()
            .unwrap_or_default();
        assert!(
            stale.contains("is stale") && stale.contains("start=\\\"2.5\\\""),
            "{stale}"
        );
        assert_eq!(
            fs::read_to_string(&path).map_err(|e| e.to_string())?,
            edited,
            "untouched"
        );
        let _ = fs::remove_dir_all(&dir);
        Ok(())
    }
}
