//! Writes the FMU archive: modelDescription.xml, binaries/<platform>/<Name>.<ext> per platform built,
//! documentation/ (index.html and the reference result).

use std::io::Write;
use std::path::Path;

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipWriter};

/// Zips one FMU at `fmu` from its XML, its shared libraries (path inside the archive, file on disk)
/// and its documentation files (name inside `documentation/`, contents).
pub fn write_fmu(
    fmu: &Path,
    xml: &str,
    binaries: &[(String, &Path)],
    documentation: Vec<(String, Vec<u8>)>,
) -> Result<(), String> {
    let mut entries: Vec<(String, Vec<u8>)> = vec![("modelDescription.xml".into(), xml.as_bytes().to_vec())];
    for (inside, library) in binaries {
        let bytes = std::fs::read(library).map_err(|e| {
            format!(
                "{}: {e} (build it with `cargo build-fmu`, or package only what is built with --platform)",
                library.display()
            )
        })?;
        entries.push((inside.clone(), bytes));
    }
    entries.extend(
        documentation
            .into_iter()
            .map(|(name, bytes)| (format!("documentation/{name}"), bytes)),
    );
    write_zip(fmu, entries)
}

/// Writes the archive `path` with `entries` (path inside the archive, contents), deflated.
pub fn write_zip(path: &Path, entries: Vec<(String, Vec<u8>)>) -> Result<(), String> {
    let file = std::fs::File::create(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut zip = ZipWriter::new(file);
    let opts = SimpleFileOptions::default().compression_method(CompressionMethod::Deflated);
    for (inside, bytes) in entries {
        zip.start_file(inside.as_str(), opts)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        zip.write_all(&bytes).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    zip.finish().map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(())
}
