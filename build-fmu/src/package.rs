//! Writes the FMU archive: modelDescription.xml, binaries/linux64/<Name>.so, documentation/index.html.

use std::io::Write;
use std::path::Path;

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipWriter};

/// Zips one FMU at `fmu` from its XML, its built shared library and its documentation page.
pub fn write_fmu(fmu: &Path, name: &str, xml: &str, library: &Path, index_html: &str) -> Result<(), String> {
    let so = std::fs::read(library).map_err(|e| {
        format!(
            "{}: {e} (build it with `cargo build --release -p {name}`)",
            library.display()
        )
    })?;
    let file = std::fs::File::create(fmu).map_err(|e| format!("{}: {e}", fmu.display()))?;
    let mut zip = ZipWriter::new(file);
    let opts = SimpleFileOptions::default().compression_method(CompressionMethod::Deflated);
    let entries: [(String, &[u8]); 3] = [
        ("modelDescription.xml".into(), xml.as_bytes()),
        (format!("binaries/linux64/{name}.so"), &so),
        ("documentation/index.html".into(), index_html.as_bytes()),
    ];
    for (path, bytes) in entries {
        zip.start_file(path.as_str(), opts)
            .map_err(|e| format!("{}: {e}", fmu.display()))?;
        zip.write_all(bytes).map_err(|e| format!("{}: {e}", fmu.display()))?;
    }
    zip.finish().map_err(|e| format!("{}: {e}", fmu.display()))?;
    Ok(())
}
