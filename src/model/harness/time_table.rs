//! A played signal: a time series of three values read from CSV text, linearly interpolated between
//! its rows and held constant beyond its ends. The CSV disturbance of a scenario (`time,D_x,D_y,D_z`)
//! and, later, the WindDisturbance FMU's `csv_file` use it, so both paths play the same numbers.
//!
//! The format is plain: a header row naming the columns, then one row of comma-separated numbers per
//! time; times strictly increasing; extra columns are ignored; no quoting.
//!
//! Every finite double is a valid time or value, so the interpolation cannot take the textbook form
//! v₀ + (t − t₀)/(t₁ − t₀)·(v₁ − v₀) alone: the span t₁ − t₀ overflows for rows at ∓1e308, and so does
//! the difference v₁ − v₀ for values ±1e308. Where (and only where) one of them overflows, [`TimeTable::at`]
//! takes a form that cannot: the span of the halved times, and (1 − w)·v₀ + w·v₁ (its two terms have
//! opposite signs when v₁ − v₀ overflows, and each is at most the larger |v|); every other segment keeps
//! the textbook form bit for bit. A table whose slope (v₁ − v₀)/(t₁ − t₀) is not a finite double is
//! refused (its derivative has no representation; e.g. 1e308 at 0.5 s and −1e308 at 1.5 s).

use nalgebra::Vector3;
use thiserror::Error;

/// What is wrong with a table (line numbers are 1-based, the header is line 1).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TableError {
    #[error("no column `{0}`")]
    MissingColumn(String),
    #[error("line {line}: `{column}` = {text:?} is not a finite number")]
    NotANumber { line: usize, column: String, text: String },
    #[error("line {line}: time {time} is not increasing")]
    NotIncreasing { line: usize, time: f64 },
    #[error("no data rows")]
    Empty,
    #[error("more than {MAX_ROWS} data rows")]
    TooLong,
    #[error("line {line}: the slope of `{column}` from the previous row overflows (not a finite number)")]
    SlopeOverflow { line: usize, column: String },
}

/// The most data rows a table may have (so that a played table fits in a 1 MiB FMU state).
pub const MAX_ROWS: usize = 20_000;

/// Samples (tₖ, vₖ) of three values.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TimeTable {
    t: Vec<f64>,
    v: Vec<[f64; 3]>,
}

impl TimeTable {
    /// Reads columns `time` and `columns` from CSV `text`.
    pub fn parse(text: &str, columns: [&str; 3]) -> Result<Self, TableError> {
        let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
        let header: Vec<&str> = lines
            .next()
            .map_or(Vec::new(), |(_, h)| h.split(',').map(str::trim).collect());
        let col = |name: &str| {
            header
                .iter()
                .position(|h| *h == name)
                .ok_or_else(|| TableError::MissingColumn(name.into()))
        };
        let idx = [col("time")?, col(columns[0])?, col(columns[1])?, col(columns[2])?];
        let (mut t, mut v): (Vec<f64>, Vec<[f64; 3]>) = (Vec::new(), Vec::new());
        for (k, row) in lines {
            let line = k + 1;
            let cells: Vec<&str> = row.split(',').map(str::trim).collect();
            let num = |j: usize| {
                let text = cells.get(idx[j]).copied().unwrap_or("");
                text.parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| TableError::NotANumber {
                        line,
                        column: header[idx[j]].into(),
                        text: text.into(),
                    })
            };
            if t.len() == MAX_ROWS {
                return Err(TableError::TooLong);
            }
            let time = num(0)?;
            if t.last().is_some_and(|last| time <= *last) {
                return Err(TableError::NotIncreasing { line, time });
            }
            let values = [num(1)?, num(2)?, num(3)?];
            if let (Some(t0), Some(v0)) = (t.last(), v.last()) {
                if let Some(j) = (0..3).find(|&j| !slope_is_finite((*t0, v0[j]), (time, values[j]))) {
                    return Err(TableError::SlopeOverflow {
                        line,
                        column: header[idx[j + 1]].into(),
                    });
                }
            }
            t.push(time);
            v.push(values);
        }
        if t.is_empty() {
            return Err(TableError::Empty);
        }
        Ok(Self { t, v })
    }

    /// What [`TimeTable::parse`] guarantees, for a table restored from outside (an FMU state):
    /// 1 to [`MAX_ROWS`] rows, one value triple per time, all finite, times strictly increasing,
    /// every slope finite.
    pub fn check(&self) -> Result<(), String> {
        if self.t.is_empty() || self.t.len() > MAX_ROWS || self.t.len() != self.v.len() {
            return Err(format!(
                "{} times and {} value rows (1 to {MAX_ROWS}, as many of each)",
                self.t.len(),
                self.v.len()
            ));
        }
        if self.t.iter().chain(self.v.iter().flatten()).any(|x| !x.is_finite()) {
            return Err("a non-finite entry".into());
        }
        if self.t.windows(2).any(|w| w[1] <= w[0]) {
            return Err("times not strictly increasing".into());
        }
        for k in 1..self.t.len() {
            if (0..3).any(|j| !slope_is_finite((self.t[k - 1], self.v[k - 1][j]), (self.t[k], self.v[k][j]))) {
                return Err(format!("the slope into row {} overflows (not a finite number)", k + 1));
            }
        }
        Ok(())
    }

    /// Per column the largest |value|, which the played signal does not exceed in magnitude (up to
    /// the rounding of one interpolation).
    pub fn max_abs(&self) -> [f64; 3] {
        self.v
            .iter()
            .fold([0.0; 3], |m, v| std::array::from_fn(|i| m[i].max(v[i].abs())))
    }

    /// Linear interpolation at t, held constant outside the table (see the module documentation
    /// for the segments whose span or difference overflows).
    pub fn at(&self, t: f64) -> Vector3<f64> {
        let k = self.t.partition_point(|x| *x <= t);
        if k == 0 {
            return Vector3::from(self.v[0]);
        }
        if k == self.t.len() {
            return Vector3::from(self.v[k - 1]);
        }
        let (t0, t1) = (self.t[k - 1], self.t[k]);
        let span = t1 - t0;
        let w = if span.is_finite() {
            (t - t0) / span
        } else {
            // Halving is exact for times this large, and t₀ ≤ t < t₁ keeps the weight in [0, 1).
            (0.5 * t - 0.5 * t0) / (0.5 * t1 - 0.5 * t0)
        };
        let (v0, v1) = (&self.v[k - 1], &self.v[k]);
        Vector3::from_fn(|i, _| {
            let d = v1[i] - v0[i];
            if d.is_finite() {
                v0[i] + w * d
            } else {
                (1.0 - w) * v0[i] + w * v1[i]
            }
        })
    }
}

/// Whether the slope (v₁ − v₀)/(t₁ − t₀) between two rows, t₀ < t₁, is a finite double. A finite
/// difference over any span is computed as it stands (an overflowing span makes it 0, and the true
/// slope is tiny); an overflowing difference (values of opposite signs) is halved first, over a finite
/// span, and has |slope| < 2 over an overflowing one (|v₁ − v₀| ≤ 2·max, t₁ − t₀ > max).
fn slope_is_finite((t0, v0): (f64, f64), (t1, v1): (f64, f64)) -> bool {
    let (dt, dv) = (t1 - t0, v1 - v0);
    if dv.is_finite() {
        (dv / dt).is_finite()
    } else if dt.is_finite() {
        ((0.5 * v1 - 0.5 * v0) / dt * 2.0).is_finite()
    } else {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const D: [&str; 3] = ["D_x", "D_y", "D_z"];

    #[test]
    fn interpolates_and_holds_beyond_the_ends() {
        let tab = TimeTable::parse("time, D_x,D_y,D_z,extra\n0,1,2,3,9\n2,3,2,-1,9\n", D).unwrap();
        assert_eq!(tab.at(-1.0), Vector3::new(1.0, 2.0, 3.0));
        assert_eq!(tab.at(0.5), Vector3::new(1.5, 2.0, 2.0));
        assert_eq!(tab.at(2.0), Vector3::new(3.0, 2.0, -1.0));
        assert_eq!(tab.at(7.0), Vector3::new(3.0, 2.0, -1.0));
    }

    #[test]
    fn bad_tables_are_rejected_with_the_line() {
        let err = |text: &str| TimeTable::parse(text, D).unwrap_err().to_string();
        assert_eq!(err("time,D_x,D_y\n0,1,2\n"), "no column `D_z`");
        assert_eq!(
            err("time,D_x,D_y,D_z\n0,1,2,3\n1,1,x,3\n"),
            "line 3: `D_y` = \"x\" is not a finite number"
        );
        assert_eq!(
            err("time,D_x,D_y,D_z\n1,1,2,3\n1,1,2,3\n"),
            "line 3: time 1 is not increasing"
        );
        assert_eq!(err("time,D_x,D_y,D_z\n"), "no data rows");
        assert_eq!(
            err("time,D_x,D_y,D_z\n0.5,0,1e308,0\n1.5,0,-1e308,0\n"),
            "line 3: the slope of `D_y` from the previous row overflows (not a finite number)"
        );
        assert_eq!(
            err("time,D_x,D_y,D_z\n0,0,0,0\n5e-324,0,0,1\n"),
            "line 3: the slope of `D_z` from the previous row overflows (not a finite number)"
        );
    }

    #[test]
    fn rows_at_the_ends_of_the_doubles_interpolate_without_overflow() {
        // The span 2e308 overflows: the weight at t = 0 is 1/2, not (0 + 1e308)/inf = 0.
        let tab = TimeTable::parse("time,D_x,D_y,D_z\n-1e308,1,1,2\n1e308,4,3,4\n", D).unwrap();
        assert_eq!(tab.at(0.0), Vector3::new(2.5, 2.0, 3.0));
        assert_eq!(tab.at(-1e308), Vector3::new(1.0, 1.0, 2.0));
        assert_eq!(tab.at(5e307), Vector3::new(3.25, 2.5, 3.5));
        // The difference 2e308 overflows, the slope 2e308/1e308 = 2 does not.
        let tab = TimeTable::parse("time,D_x,D_y,D_z\n0,-1e308,0,0\n1e308,1e308,0,0\n", D).unwrap();
        assert_eq!(tab.at(0.0)[0], -1e308);
        assert_eq!(tab.at(5e307)[0], 0.0);
        assert_eq!(tab.at(7.5e307)[0], 5e307);
        assert_eq!(tab.at(f64::MAX)[0], 1e308);
        // Both at once.
        let tab = TimeTable::parse("time,D_x,D_y,D_z\n-1e308,-1e308,0,0\n1e308,1e308,0,0\n", D).unwrap();
        assert_eq!(tab.at(0.0)[0], 0.0);
        assert_eq!(tab.at(5e307)[0], 5e307);
        assert!(tab.check().is_ok());
    }

    #[test]
    fn ordinary_segments_keep_the_textbook_form_bit_for_bit() {
        let text = "time,D_x,D_y,D_z\n0,0.1,-0.3,1e-3\n0.7,2.9,0.35,-4\n3.1,-1.3,1e5,0.2\n";
        let tab = TimeTable::parse(text, D).unwrap();
        let rows = [
            (0.0, [0.1, -0.3, 1e-3]),
            (0.7, [2.9, 0.35, -4.0]),
            (3.1, [-1.3, 1e5, 0.2]),
        ];
        for n in 0..3100 {
            let t = n as f64 * 1e-3;
            let k = rows.iter().rposition(|r| r.0 <= t).unwrap().min(1);
            let ((t0, v0), (t1, v1)) = (rows[k], rows[k + 1]);
            let w = (t - t0) / (t1 - t0);
            let at = tab.at(t);
            for i in 0..3 {
                assert_eq!(
                    at[i].to_bits(),
                    (v0[i] + w * (v1[i] - v0[i])).to_bits(),
                    "t = {t}, column {i}"
                );
            }
        }
    }

    #[test]
    fn a_restored_table_with_an_overflowing_slope_is_refused() {
        let mut tab = TimeTable::parse("time,D_x,D_y,D_z\n0.5,0,0,0\n1.5,0,0,0\n", D).unwrap();
        assert!(tab.check().is_ok());
        tab.v[0][1] = 1e308;
        tab.v[1][1] = -1e308;
        assert_eq!(
            tab.check().unwrap_err(),
            "the slope into row 2 overflows (not a finite number)"
        );
    }
}
