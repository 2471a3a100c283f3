//! Files written atomically (docs/design.md §6): a temporary file in the same directory,
//! renamed into place, so a reader never sees half a file. JSON reports, CSV exports from
//! serde row structs, and raw positions.

use std::path::Path;

use pf_core::Vec3;
use serde::Serialize;

use super::error::FileError;

type Result<T> = std::result::Result<T, FileError>;

/// Writes `contents` to `path` atomically (a temporary file in the same directory, renamed).
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<()> {
    let mut tmp_name = path.file_name().unwrap_or_default().to_os_string();
    tmp_name.push(".tmp");
    let tmp = path.with_file_name(tmp_name);
    std::fs::write(&tmp, contents).map_err(FileError::io(&tmp, "cannot write"))?;
    rename_into_place(&tmp, path)
}

/// The text of `path`; an error names the file.
pub fn read_text(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(FileError::io(path, "cannot read"))
}

/// A temporary name beside `path` that keeps its extension (`plot.png` -> `plot.tmp.png`),
/// for writers that pick the format from it; rename it onto `path` when complete.
pub fn temporary_beside(path: &Path) -> std::path::PathBuf {
    let stem = path.file_stem().unwrap_or_default().to_string_lossy();
    let name = match path.extension() {
        Some(ext) => format!("{stem}.tmp.{}", ext.to_string_lossy()),
        None => format!("{stem}.tmp"),
    };
    path.with_file_name(name)
}

/// Moves a complete temporary file onto `path`.
pub fn rename_into_place(tmp: &Path, path: &Path) -> Result<()> {
    std::fs::rename(tmp, path).map_err(FileError::io(path, "cannot rename into place"))
}

/// Writes any serialisable value as pretty JSON, atomically.
pub fn write_json(path: &Path, value: &impl Serialize) -> Result<()> {
    let mut text = serde_json::to_vec_pretty(value).map_err(|source| FileError::Json {
        path: path.to_path_buf(),
        source,
    })?;
    text.push(b'\n');
    write_atomic(path, &text)
}

/// Writes a CSV file atomically from serde rows (the header from the row type's fields).
pub fn write_csv<T: Serialize>(path: &Path, rows: impl IntoIterator<Item = T>) -> Result<()> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for row in rows {
        w.serialize(row)
            .map_err(FileError::csv(path, "cannot write"))?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| FileError::io(path, "cannot write")(e.into_error()))?;
    write_atomic(path, &bytes)
}

/// Writes positions as little-endian f64 triples, atomically.
pub fn write_positions(path: &Path, x: &[Vec3]) -> Result<()> {
    let bytes: Vec<u8> = x
        .iter()
        .flat_map(|p| [p.x, p.y, p.z])
        .flat_map(f64::to_le_bytes)
        .collect();
    write_atomic(path, &bytes)
}

/// Reads positions written by [`write_positions`].
pub fn read_positions(path: &Path) -> Result<Vec<Vec3>> {
    let bytes = std::fs::read(path).map_err(FileError::io(path, "cannot read"))?;
    if bytes.len() % 24 != 0 {
        let why = format!(
            "{} bytes is not a whole number of positions (24 bytes each)",
            bytes.len()
        );
        return Err(FileError::invalid(path, why));
    }
    let value = |c: &[u8]| f64::from_le_bytes(c.try_into().unwrap_or([0; 8]));
    Ok(bytes
        .chunks_exact(24)
        .map(|c| Vec3::new(value(&c[..8]), value(&c[8..16]), value(&c[16..])))
        .collect())
}
