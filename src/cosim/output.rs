//! Writes a run to disk: a CSV time series (column `time` first, then FMU variable names) and PNG
//! plots like the paper's Figs. 5–7 (attitude tracking in degrees, control torques, USDE estimate
//! against the true lumped disturbance).

use std::io::Write;
use std::path::Path;

use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};

use super::master::Recording;
use super::CosimError;

/// The plots' colours (matplotlib's first four and two more), in the order series are drawn.
pub const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(127, 127, 127),
];
pub const BLUE: RGBColor = PALETTE[0];
pub const RED: RGBColor = PALETTE[1];
pub const GREEN: RGBColor = PALETTE[2];

fn io_err(path: &Path) -> impl Fn(std::io::Error) -> CosimError + '_ {
    move |source| CosimError::Io {
        path: path.display().to_string(),
        source,
    }
}

/// Writes the recording (plus optional extra columns) as CSV with full precision.
pub fn write_csv(path: &Path, rec: &Recording, extra: &[(&str, Vec<f64>)]) -> Result<(), CosimError> {
    let file = std::fs::File::create(path).map_err(io_err(path))?;
    let mut w = std::io::BufWriter::new(file);
    let header: Vec<&str> = rec
        .columns
        .iter()
        .map(String::as_str)
        .chain(extra.iter().map(|(n, _)| *n))
        .collect();
    writeln!(w, "{}", header.join(",")).map_err(io_err(path))?;
    let width = rec.columns.len();
    let mut line = String::new();
    for (r, row) in rec.data.chunks_exact(width).enumerate() {
        line.clear();
        for (j, x) in row.iter().chain(extra.iter().map(|(_, c)| &c[r])).enumerate() {
            if j > 0 {
                line.push(',');
            }
            line.push_str(&format!("{x:e}"));
        }
        writeln!(w, "{line}").map_err(io_err(path))?;
    }
    w.flush().map_err(io_err(path))
}

/// Fonts tried for plot text, in order (Debian's fonts-dejavu-core provides the first).
const FONT_PATHS: [&str; 3] = [
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
];

/// Registers a TrueType font for plotters' pure-Rust text renderer (once per process).
pub fn ensure_font() -> Result<(), String> {
    static FONT: std::sync::OnceLock<Result<(), String>> = std::sync::OnceLock::new();
    FONT.get_or_init(|| {
        let bytes = FONT_PATHS.iter().find_map(|p| std::fs::read(p).ok()).ok_or_else(|| {
            format!("no font for plot labels found (tried {FONT_PATHS:?}); install fonts-dejavu-core")
        })?;
        let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
        register_font("sans-serif", FontStyle::Normal, bytes).map_err(|_| "cannot parse the plot font".to_string())
    })
    .clone()
}

/// One line of a panel.
pub struct Series<'a> {
    pub label: &'a str,
    pub color: RGBColor,
    pub y: &'a [f64],
}

/// One panel (sub-plot) of a figure.
pub struct Panel<'a> {
    pub y_label: &'a str,
    pub series: Vec<Series<'a>>,
}

/// A figure of vertically stacked panels sharing the time axis.
pub fn plot(path: &Path, title: &str, t: &[f64], panels: &[Panel]) -> Result<(), String> {
    ensure_font()?;
    let root = BitMapBackend::new(path, (1200, 300 * panels.len() as u32 + 40)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let root = root.titled(title, ("sans-serif", 22)).map_err(|e| e.to_string())?;
    let areas = root.split_evenly((panels.len(), 1));
    let (t0, t1) = (t.first().copied().unwrap_or(0.0), t.last().copied().unwrap_or(1.0));
    for (area, panel) in areas.iter().zip(panels) {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for s in &panel.series {
            for y in s.y.iter().filter(|y| y.is_finite()) {
                lo = lo.min(*y);
                hi = hi.max(*y);
            }
        }
        if !(lo.is_finite() && hi.is_finite()) {
            (lo, hi) = (-1.0, 1.0);
        }
        let pad = ((hi - lo) * 0.05).max(1e-9);
        let mut chart = ChartBuilder::on(area)
            .margin(8)
            .x_label_area_size(35)
            .y_label_area_size(70)
            .build_cartesian_2d(t0..t1, (lo - pad)..(hi + pad))
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc("time [s]")
            .y_desc(panel.y_label)
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(|e| e.to_string())?;
        for s in &panel.series {
            let color = s.color;
            chart
                .draw_series(LineSeries::new(
                    t.iter().copied().zip(s.y.iter().copied()),
                    // 1 px: thick polylines get miter spikes where a chattering signal zigzags.
                    color.stroke_width(1),
                ))
                .map_err(|e| e.to_string())?
                .label(s.label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(|e| e.to_string())?;
    }
    root.present().map_err(|e| e.to_string())
}
