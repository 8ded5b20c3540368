//! A played signal: a time series of three values read from CSV text, linearly interpolated between
//! its rows and held constant beyond its ends. The CSV disturbance of a scenario (`time,D_x,D_y,D_z`)
//! and, later, the WindDisturbance FMU's `csv_file` use it, so both paths play the same numbers.
//!
//! The format is plain: a header row naming the columns, then one row of comma-separated numbers per
//! time; times strictly increasing; extra columns are ignored; no quoting.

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
        let (mut t, mut v) = (Vec::new(), Vec::new());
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
            t.push(time);
            v.push([num(1)?, num(2)?, num(3)?]);
        }
        if t.is_empty() {
            return Err(TableError::Empty);
        }
        Ok(Self { t, v })
    }

    /// What [`TimeTable::parse`] guarantees, for a table restored from outside (an FMU state):
    /// 1 to [`MAX_ROWS`] rows, one value triple per time, all finite, times strictly increasing.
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
        Ok(())
    }

    /// Linear interpolation at t, held constant outside the table.
    pub fn at(&self, t: f64) -> Vector3<f64> {
        let k = self.t.partition_point(|x| *x <= t);
        if k == 0 {
            return Vector3::from(self.v[0]);
        }
        if k == self.t.len() {
            return Vector3::from(self.v[k - 1]);
        }
        let (t0, t1) = (self.t[k - 1], self.t[k]);
        let w = (t - t0) / (t1 - t0);
        Vector3::from_fn(|i, _| self.v[k - 1][i] + w * (self.v[k][i] - self.v[k - 1][i]))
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
    }
}
