//! Batch runs: many closed loops of one scenario through the FMUs, in parallel across cores (rayon),
//! each varied in plant inertia and disturbance amplitude, each reduced to one row of Table 2 metrics.
//!
//! Two designs:
//! - a full-factorial **sweep**: a common inertia scale s_I (I_ii = s_I·I_ii of the scenario, all three
//!   axes) times a disturbance scale s_D (D(t) → s_D·D(t)), each on an even grid;
//! - a seeded **Monte Carlo**: per run, independent I_ii = (1 + U(−ε, ε))·I_ii and s_D ~ U(a, b). All
//!   draws are made up front from one `StdRng::seed_from_u64(seed)`, so a row depends only on the seed
//!   and its run number, never on the number of threads or the order in which runs finish.
//!
//! A run that fails (e.g. gimbal lock at a large disturbance) becomes a row with its error message and
//! what the FMU logged ([`super::fmu_log`]).

use std::path::Path;
use std::time::Instant;

use rand::{Rng, SeedableRng};
use rayon::prelude::*;

use super::fmu_log;
use super::run::{metric_names, metric_values, run_scenario_recording};
use super::scenario::{Record, ScenarioFile};
use super::CosimError;
use crate::model::metrics::AxisMetrics;
use crate::model::smc::GainUnits;

/// An even grid of `n` points from `lo` to `hi` (just `lo` when n = 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    pub lo: f64,
    pub hi: f64,
    pub n: usize,
}

impl Grid {
    pub fn point(&self, k: usize) -> f64 {
        if self.n <= 1 {
            self.lo
        } else {
            self.lo + (self.hi - self.lo) * k as f64 / (self.n - 1) as f64
        }
    }
}

/// How the runs of a batch are chosen.
#[derive(Debug, Clone, PartialEq)]
pub enum Design {
    /// Full factorial: every inertia scale with every disturbance scale.
    Sweep {
        inertia_scale: Grid,
        disturbance_scale: Grid,
    },
    /// `n` seeded random runs: each I_ii scaled by 1 + U(−spread, spread), D scaled by U(lo, hi).
    MonteCarlo {
        n: usize,
        seed: u64,
        inertia_spread: f64,
        disturbance_scale: (f64, f64),
    },
}

/// One run of a batch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSpec {
    pub index: usize,
    /// Multipliers of I_xx, I_yy, I_zz.
    pub inertia_scale: [f64; 3],
    /// Multiplier of D(t).
    pub disturbance_scale: f64,
}

impl Design {
    /// The runs, in order.
    pub fn runs(&self) -> Vec<RunSpec> {
        match *self {
            Design::Sweep {
                inertia_scale,
                disturbance_scale,
            } => (0..inertia_scale.n)
                .flat_map(|i| (0..disturbance_scale.n).map(move |j| (i, j)))
                .enumerate()
                .map(|(index, (i, j))| RunSpec {
                    index,
                    inertia_scale: [inertia_scale.point(i); 3],
                    disturbance_scale: disturbance_scale.point(j),
                })
                .collect(),
            Design::MonteCarlo {
                n,
                seed,
                inertia_spread,
                disturbance_scale: (lo, hi),
            } => {
                let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
                let mut uniform = |a: f64, b: f64| if b > a { rng.random_range(a..b) } else { a };
                (0..n)
                    .map(|index| RunSpec {
                        index,
                        inertia_scale: std::array::from_fn(|_| 1.0 + uniform(-inertia_spread, inertia_spread)),
                        disturbance_scale: uniform(lo, hi),
                    })
                    .collect()
            }
        }
    }
}

/// The outcome of one run.
#[derive(Debug, Clone)]
pub struct RunSummary {
    pub spec: RunSpec,
    /// I_xx, I_yy, I_zz actually set [kg·m²].
    pub inertia: [f64; 3],
    pub metrics: Result<[AxisMetrics; 3], String>,
    /// Wall time of this run (load + run + metrics) [s].
    pub wall: f64,
}

/// Runs `spec` of `file` through the FMUs in `fmu_dir` and reduces it to Table 2's metrics.
pub fn run_one(file: &ScenarioFile, fmu_dir: &Path, units: GainUnits, spec: &RunSpec) -> RunSummary {
    let start = Instant::now();
    let mut scn = file.with_units(units);
    for k in 0..3 {
        scn.plant_inertia[(k, k)] *= spec.inertia_scale[k];
    }
    let inertia = std::array::from_fn(|k| scn.plant_inertia[(k, k)]);
    let fmus = file.fmu_paths(fmu_dir);
    let (result, messages) =
        fmu_log::capture(|| run_scenario_recording(&scn, &fmus, spec.disturbance_scale, Record::Metrics, |_| {}));
    let metrics = result
        .map(|r| r.metrics)
        .map_err(|e| fmu_log::with_messages(e, &messages));
    RunSummary {
        spec: *spec,
        inertia,
        metrics,
        wall: start.elapsed().as_secs_f64(),
    }
}

/// Runs every spec in parallel on rayon's global pool; `done()` after each run. Rows come back in
/// `specs` order.
pub fn run_batch(
    file: &ScenarioFile,
    fmu_dir: &Path,
    units: GainUnits,
    specs: &[RunSpec],
    done: impl Fn() + Sync,
) -> Vec<RunSummary> {
    specs
        .par_iter()
        .map(|spec| {
            let r = run_one(file, fmu_dir, units, spec);
            done();
            r
        })
        .collect()
}

/// The CSV header of [`write_rows`].
pub fn header() -> Vec<String> {
    let mut h: Vec<String> = [
        "run",
        "I_xx",
        "I_yy",
        "I_zz",
        "inertia_scale_x",
        "inertia_scale_y",
        "inertia_scale_z",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    h.push("disturbance_scale".into());
    h.push("status".into());
    h.extend(metric_names());
    h.push("wall_ms".into());
    h
}

/// Writes one row per run.
pub fn write_rows(path: &Path, rows: &[RunSummary]) -> Result<(), CosimError> {
    let io = |e: std::io::Error| CosimError::Io {
        path: path.display().to_string(),
        source: e,
    };
    let csv_err = |e: csv::Error| io(std::io::Error::other(e));
    let mut w = csv::Writer::from_path(path).map_err(csv_err)?;
    w.write_record(header()).map_err(csv_err)?;
    for r in rows {
        let mut rec: Vec<String> = vec![r.spec.index.to_string()];
        rec.extend(r.inertia.iter().map(|x| x.to_string()));
        rec.extend(r.spec.inertia_scale.iter().map(|x| x.to_string()));
        rec.push(r.spec.disturbance_scale.to_string());
        match &r.metrics {
            Ok(m) => {
                rec.push("ok".into());
                rec.extend(
                    metric_values(m)
                        .iter()
                        .map(|v| v.map_or(String::new(), |x| x.to_string())),
                );
            }
            Err(e) => {
                rec.push(e.replace(['\n', '\r'], " "));
                rec.extend(std::iter::repeat_n(String::new(), 18));
            }
        }
        rec.push(format!("{:.3}", r.wall * 1e3));
        w.write_record(&rec).map_err(csv_err)?;
    }
    w.flush().map_err(io)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sweep_is_full_factorial_and_monte_carlo_is_seeded() {
        let sweep = Design::Sweep {
            inertia_scale: Grid { lo: 0.8, hi: 1.2, n: 3 },
            disturbance_scale: Grid { lo: 0.0, hi: 2.0, n: 5 },
        };
        let runs = sweep.runs();
        assert_eq!(runs.len(), 15);
        assert_eq!(runs[0].inertia_scale, [0.8; 3]);
        assert_eq!(runs[14].disturbance_scale, 2.0);
        assert!((runs[7].inertia_scale[0] - 1.0).abs() < 1e-15);
        let mc = |seed| Design::MonteCarlo {
            n: 100,
            seed,
            inertia_spread: 0.2,
            disturbance_scale: (0.5, 1.5),
        };
        assert_eq!(mc(7).runs(), mc(7).runs());
        assert_ne!(mc(7).runs(), mc(8).runs());
        for r in mc(7).runs() {
            assert!(r.inertia_scale.iter().all(|s| (0.8..1.2).contains(s)));
            assert!((0.5..1.5).contains(&r.disturbance_scale));
        }
        assert_eq!(header().len(), 9 + 18 + 1);
    }
}
