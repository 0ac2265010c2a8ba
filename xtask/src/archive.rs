//! The `.fmu` itself: a zip with fixed time stamps, so the same inputs give the same bytes, and
//! written beside its final name then renamed, so a reader never sees half an FMU.

use std::fs;
use std::io::Write as _;
use std::path::Path;

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipWriter};

/// One file of the archive.
pub struct Entry<'a> {
    pub name: String,
    pub contents: &'a [u8],
    /// Unix permissions: 0o755 for the binary, 0o644 otherwise.
    pub mode: u32,
}

/// Writes `out_path` with `entries`, in their order.
pub fn write_fmu(out_path: &Path, entries: &[Entry<'_>]) -> Result<(), String> {
    if let Some(dir) = out_path.parent() {
        fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    let partial = out_path.with_extension("fmu.partial");
    let shown = partial.display();
    let file = fs::File::create(&partial).map_err(|e| format!("cannot create {shown}: {e}"))?;
    let mut zip = ZipWriter::new(file);
    // The default time stamp is fixed (1980-01-01): the same inputs give the same archive.
    let options = SimpleFileOptions::default().compression_method(CompressionMethod::Deflated);
    for entry in entries {
        let name = entry.name.as_str();
        zip.start_file(name, options.unix_permissions(entry.mode))
            .map_err(|e| format!("{shown}: cannot add {name}: {e}"))?;
        zip.write_all(entry.contents)
            .map_err(|e| format!("{shown}: cannot write {name}: {e}"))?;
    }
    zip.finish()
        .map_err(|e| format!("cannot finish {shown}: {e}"))?;
    fs::rename(&partial, out_path)
        .map_err(|e| format!("cannot rename {shown} to {}: {e}", out_path.display()))?;
    Ok(())
}
