//! The golden data of `tests/golden/` (see its README for provenance and tolerances), found
//! through [`test_support::golden_dir`].

use std::collections::HashMap;
use std::io::Read;

/// A golden CSV: columns by name.
pub struct Golden {
    pub columns: HashMap<String, Vec<f64>>,
}

impl Golden {
    /// Reads `<golden dir>/<file>` (gzip CSV): `tests/golden/` of the repository, or
    /// `$FMU_GOLDEN_DIR` when set.
    pub fn load(file: &str) -> Result<Self, String> {
        let path = test_support::golden_dir().join(file);
        let raw = std::fs::read(&path).map_err(|e| {
            format!(
                "{}: {e} (the golden data is committed in tests/golden/ of the repository; \
                 {} points the tests at another folder)",
                path.display(),
                test_support::GOLDEN_DIR_VARIABLE
            )
        })?;
        let mut text = String::new();
        flate2::read::GzDecoder::new(raw.as_slice())
            .read_to_string(&mut text)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        let mut lines = text.lines();
        let header: Vec<String> = lines
            .next()
            .ok_or("empty golden file")?
            .split(',')
            .map(|s| s.trim().to_owned())
            .collect();
        let mut columns: Vec<Vec<f64>> = vec![Vec::new(); header.len()];
        for line in lines.filter(|l| !l.trim().is_empty()) {
            for (column, cell) in columns.iter_mut().zip(line.split(',')) {
                column.push(cell.trim().parse().map_err(|e| format!("{cell}: {e}"))?);
            }
        }
        Ok(Golden {
            columns: header.into_iter().zip(columns).collect(),
        })
    }

    pub fn column(&self, name: &str) -> &[f64] {
        self.columns.get(name).map_or(&[], Vec::as_slice)
    }

    pub fn len(&self) -> usize {
        self.column("time").len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}
