//! Adapter of the `WindDisturbance` FMU: the disturbance torque D(t) on the body axes, the sum of
//! - sinusoids offset + amplitude·sin(ω·t + phase) per axis ([`crate::model::wind`]; default the
//!   paper's Section IV-A disturbance),
//! - a (1 − cos) gust with a peak per axis and a shared start and duration,
//! - a seeded Gauss–Markov turbulence per axis with a shared correlation time
//!   ([`crate::model::turbulence`]; exact for any communication step),
//! - a CSV table `time,D_x,D_y,D_z` played with linear interpolation and held beyond its ends
//!   ([`crate::model::time_table`]), read at initialisation from `csv_file` (absolute, or relative
//!   to the FMU's resources folder; at most [`MAX_CSV_BYTES`] and 20 000 rows).
//!
//! No inputs; the outputs `D_x`, `D_y`, `D_z` are exactly the plant's disturbance inputs. The outputs
//! at a communication point t are D(t) (the runtime hands the model its time); `fmi2DoStep(t, h)`
//! advances the turbulence by h. The turbulence generator and the played table are part of the FMU
//! state.

use serde::{Deserialize, Serialize};

use super::table::{identity, row, variables, NM, PARAMETER, POSITIVE, RAD, RAD_S, S, UNBOUNDED};
use crate::fmi2::contract::{Access, CoSimModel, Environment, ModelError, Restored, Start, Text, Warnings};
use crate::model::defaults;
use crate::model::reference::Sinusoids;
use crate::model::time_table::TimeTable;
use crate::model::turbulence::GaussMarkov;
use crate::model::wind::{Gust, Wind, WindAxis};

/// The largest CSV file `csv_file` may name [bytes] (bounds the work of initialisation).
pub const MAX_CSV_BYTES: u64 = 4 << 20;

/// Default correlation time of the turbulence [s].
pub const TURBULENCE_TAU: f64 = 0.5;

/// Parameters, time, internal states and outputs of the `WindDisturbance` FMU.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct WindDisturbance {
    sinusoid: Sinusoids,
    gust: [f64; 3],
    gust_start: f64,
    gust_duration: f64,
    turbulence_std: [f64; 3],
    turbulence_tau: f64,
    seed: i32,
    csv_file: String,
    /// Built at the end of initialisation.
    turbulence: Option<GaussMarkov>,
    table: Option<TimeTable>,
    /// D(t) [N·m].
    d: [f64; 3],
}

impl WindDisturbance {
    fn wind(&self) -> Wind {
        Wind {
            axes: std::array::from_fn(|i| {
                let s = &self.sinusoid;
                WindAxis {
                    gust: self.gust[i],
                    ..WindAxis::sinusoid(s.offset[i], s.amplitude[i], s.omega[i], s.phase[i])
                }
            }),
            gust: Gust {
                start: self.gust_start,
                duration: self.gust_duration,
            },
        }
    }

    /// The turbulence its parameters describe, from its stationary start (`None` if every σ is 0).
    fn fresh_turbulence(&self) -> Result<Option<GaussMarkov>, String> {
        if self.turbulence_std.iter().all(|s| *s == 0.0) {
            return Ok(None);
        }
        GaussMarkov::new(self.turbulence_std, self.turbulence_tau, self.seed as u32 as u64)
            .map(Some)
            .map_err(|e| e.to_string())
    }

    /// The table `csv_file` names, or `None` if it is empty.
    fn load_table(&self, env: &Environment) -> Result<Option<TimeTable>, String> {
        if self.csv_file.is_empty() {
            return Ok(None);
        }
        let path = env.resolve(&self.csv_file);
        let shown = path.display();
        let size = std::fs::metadata(&path)
            .map_err(|e| format!("csv_file {:?}: cannot read {shown}: {e}", self.csv_file))?
            .len();
        if size > MAX_CSV_BYTES {
            return Err(format!(
                "csv_file {shown}: {size} bytes, more than the {MAX_CSV_BYTES} allowed"
            ));
        }
        let text = std::fs::read_to_string(&path).map_err(|e| format!("csv_file {shown}: {e}"))?;
        TimeTable::parse(&text, ["D_x", "D_y", "D_z"])
            .map(Some)
            .map_err(|e| format!("csv_file {shown}: {e}"))
    }
}

variables! {
static VARIABLES: [Variable<WindDisturbance>; 26] = [
    output(["D_x", "D_y", "D_z"], 0, NM,
        ["Disturbance torque about body x", "Disturbance torque about body y", "Disturbance torque about body z"], d),
    parameter(["D_x_offset", "D_y_offset", "D_z_offset"], 100, defaults::DISTURBANCE_OFFSET, NM, [UNBOUNDED; 3],
        ["Constant part of D_x (paper: 1)", "Constant part of D_y (paper: 1)", "Constant part of D_z (paper: 1)"],
        sinusoid.offset),
    parameter(["D_x_amplitude", "D_y_amplitude", "D_z_amplitude"], 103, defaults::DISTURBANCE_AMPLITUDE, NM,
        [UNBOUNDED; 3],
        ["Amplitude of the sinusoid amplitude*sin(omega*t + phase) in D_x (paper: 0.5)",
         "Amplitude of the sinusoid in D_y (paper: 0.4)", "Amplitude of the sinusoid in D_z (paper: 1)"],
        sinusoid.amplitude),
    parameter(["D_x_omega", "D_y_omega", "D_z_omega"], 106, defaults::DISTURBANCE_OMEGA, RAD_S, [UNBOUNDED; 3],
        ["Angular frequency of the sinusoid in D_x (paper: 2)", "Angular frequency of the sinusoid in D_y (paper: 1)",
         "Angular frequency of the sinusoid in D_z (paper: 1.6)"],
        sinusoid.omega),
    parameter(["D_x_phase", "D_y_phase", "D_z_phase"], 109, defaults::DISTURBANCE_PHASE, RAD, [UNBOUNDED; 3],
        ["Phase of the sinusoid in D_x (paper: pi/2, a cosine)", "Phase of the sinusoid in D_y (paper: 0)",
         "Phase of the sinusoid in D_z (paper: pi/2, a cosine)"],
        sinusoid.phase),
    parameter(["D_x_gust", "D_y_gust", "D_z_gust"], 112, [0.0; 3], NM, [UNBOUNDED; 3],
        ["Peak of the (1 - cos) gust in D_x: peak*(1 - cos(2*pi*(t - gust_start)/gust_duration))/2 during the gust",
         "Peak of the (1 - cos) gust in D_y", "Peak of the (1 - cos) gust in D_z"],
        gust),
    parameter("gust_start", 115, 0.0, S, UNBOUNDED, "Start time of the gust", gust_start),
    parameter("gust_duration", 116, 1.0, S, POSITIVE, "Duration of the gust (> 0)", gust_duration),
    parameter(["D_x_turbulence_std", "D_y_turbulence_std", "D_z_turbulence_std"], 117, [0.0; 3], NM, [POSITIVE; 3],
        ["Standard deviation of the Gauss-Markov turbulence in D_x (0: none)",
         "Standard deviation of the Gauss-Markov turbulence in D_y (0: none)",
         "Standard deviation of the Gauss-Markov turbulence in D_z (0: none)"],
        turbulence_std),
    parameter("turbulence_tau", 120, TURBULENCE_TAU, S, POSITIVE,
        "Correlation time of the turbulence (> 0): autocorrelation std^2*exp(-|lag|/turbulence_tau)", turbulence_tau),
    integer("seed", 121, 1, "Seed of the turbulence generator (xorshift64* + Box-Muller): the same seed gives the same torques", seed),
    row("csv_file", 122,
        "CSV file time,D_x,D_y,D_z added to D (linear interpolation, held beyond the ends), absolute or relative to the FMU's resources folder; empty = none",
        PARAMETER, Some(Start::String("")), None,
        Access::String(Text { get: |m| &m.csv_file, set: Some(|m, v| m.csv_file = v.to_owned()) })),
];
}

impl CoSimModel for WindDisturbance {
    identity!(
        "WindDisturbance",
        "{b3c1e8f0-4d2a-4a6b-9e37-5f0c2d8a1b94}",
        "Disturbance torque on the body axes: sinusoids, a (1 - cos) gust, Gauss-Markov turbulence and CSV playback",
        direct_feedthrough: false,
        table: VARIABLES
    );

    fn exit_initialization(&mut self, env: &Environment) -> Result<Warnings, ModelError> {
        let invalid = |e: String| ModelError::Error(format!("invalid parameter: {e}"));
        self.wind().validate().map_err(|e| invalid(e.to_string()))?;
        self.turbulence = self.fresh_turbulence().map_err(invalid)?;
        self.table = self.load_table(env).map_err(invalid)?;
        Ok(Vec::new())
    }

    type Outputs = [f64; 3];

    fn save_outputs(&self) -> [f64; 3] {
        self.d
    }

    fn restore_outputs(&mut self, d: [f64; 3]) {
        self.d = d;
    }

    fn update_outputs(&mut self, t: f64) -> Result<(), ModelError> {
        let mut d = self.wind().torque(t);
        if let Some(turbulence) = &self.turbulence {
            for (d, x) in d.iter_mut().zip(turbulence.torque()) {
                *d += x;
            }
        }
        if let Some(table) = &self.table {
            for (d, x) in d.iter_mut().zip(table.at(t).iter()) {
                *d += x;
            }
        }
        self.d = d;
        Ok(())
    }

    fn do_step(&mut self, _t: f64, h: f64) -> Result<(), ModelError> {
        if let Some(turbulence) = &mut self.turbulence {
            turbulence.advance(h);
        }
        Ok(())
    }

    /// Past initialisation the parameters are valid (they were checked then and are fixed), the
    /// turbulence exists exactly when a σ is non-zero and the table when `csv_file` is set; restored
    /// turbulence and tables must be what their parameters and the table format allow.
    fn validate_state(&self, restored: Restored) -> Result<(), String> {
        if restored.initialized {
            self.wind().validate().map_err(|e| e.to_string())?;
        }
        match &self.turbulence {
            Some(t) => t
                .check_restored(self.turbulence_std, self.turbulence_tau)
                .map_err(|e| format!("turbulence: {e}"))?,
            None if restored.initialized && self.turbulence_std.iter().any(|s| *s != 0.0) => {
                return Err("turbulence: missing although a turbulence_std is set".into())
            }
            None => {}
        }
        match &self.table {
            Some(table) => table.check().map_err(|e| format!("CSV table: {e}")),
            None if restored.initialized && !self.csv_file.is_empty() => {
                Err("CSV table: missing although csv_file is set".into())
            }
            None => Ok(()),
        }
    }
}
