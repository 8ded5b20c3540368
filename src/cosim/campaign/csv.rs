//! The `batch` command's table of a campaign: one CSV row per run, `run`, the inputs, the kept
//! metrics, then `error` (empty for a run that succeeded). Numbers are written in Rust's shortest
//! round-trip form, so a reader gets back exactly the same doubles; an undefined metric is empty.

use std::path::Path;

use super::{Campaign, RunRow};
use crate::cosim::CosimError;

/// The header of [`write`].
pub fn header(campaign: &Campaign) -> Vec<String> {
    let mut h = vec!["run".to_string()];
    h.extend(campaign.input_names());
    h.extend(campaign.metric_names());
    h.push("error".into());
    h
}

/// One row of [`write`].
pub fn record(campaign: &Campaign, row: &RunRow) -> Vec<String> {
    let mut rec = vec![row.id.to_string()];
    rec.extend(row.inputs.iter().map(f64::to_string));
    match &row.outcome {
        Ok(metrics) => {
            rec.extend(metrics.iter().map(|m| m.map_or(String::new(), |x| x.to_string())));
            rec.push(String::new());
        }
        Err(e) => {
            rec.extend(std::iter::repeat_n(String::new(), campaign.metric_names().len()));
            rec.push(e.replace(['\n', '\r'], " "));
        }
    }
    rec
}

/// Writes `rows` to `path`.
pub fn write(path: &Path, campaign: &Campaign, rows: &[RunRow]) -> Result<(), CosimError> {
    let io = |e: std::io::Error| CosimError::Io {
        path: path.display().to_string(),
        source: e,
    };
    let csv_err = |e: ::csv::Error| io(std::io::Error::other(e));
    let mut w = ::csv::Writer::from_path(path).map_err(csv_err)?;
    w.write_record(header(campaign)).map_err(csv_err)?;
    for r in rows {
        w.write_record(record(campaign, r)).map_err(csv_err)?;
    }
    w.flush().map_err(io)
}
