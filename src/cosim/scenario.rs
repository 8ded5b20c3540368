//! Scenario files (TOML) for the closed loop of our two FMUs, and how one becomes a wired [`Master`].
//!
//! A scenario names the FMUs, their parameters (by FMU variable name, SI), the initial attitude, the
//! command, the disturbance, measurement noise, the duration and the step. Unknown fields are errors,
//! and every error names the file, the line and the field.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use toml::Spanned;

use super::master::Master;
use super::slave::Slave;
use super::CosimError;
use crate::model::reference::{command_at, Signal, Signal3};

/// One scalar signal as written in a scenario file.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum SignalSpec {
    Constant {
        value: f64,
    },
    Sine {
        amplitude: f64,
        omega: f64,
        #[serde(default)]
        offset: f64,
        #[serde(default)]
        phase: f64,
    },
    Cosine {
        amplitude: f64,
        omega: f64,
        #[serde(default)]
        offset: f64,
    },
    Step {
        time: f64,
        #[serde(default)]
        initial: f64,
        r#final: f64,
    },
}

impl SignalSpec {
    /// The model signal, with amplitudes and values multiplied by `scale` (e.g. deg → rad).
    fn to_signal(&self, scale: f64) -> Signal {
        match *self {
            SignalSpec::Constant { value } => Signal::Constant { value: value * scale },
            SignalSpec::Sine {
                amplitude,
                omega,
                offset,
                phase,
            } => Signal::Sinusoid {
                offset: offset * scale,
                amplitude: amplitude * scale,
                omega,
                phase,
            },
            SignalSpec::Cosine {
                amplitude,
                omega,
                offset,
            } => Signal::cos(amplitude * scale, omega, offset * scale),
            SignalSpec::Step { time, initial, r#final } => Signal::Step {
                time,
                initial: initial * scale,
                r#final: r#final * scale,
            },
        }
    }
}

/// Unit of the angles written in the file.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum AngleUnit {
    #[default]
    Rad,
    Deg,
}

impl AngleUnit {
    fn scale(self) -> f64 {
        match self {
            AngleUnit::Rad => 1.0,
            AngleUnit::Deg => std::f64::consts::PI / 180.0,
        }
    }
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FmuPaths {
    pub plant: Option<PathBuf>,
    pub controller: Option<PathBuf>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Initial {
    #[serde(default)]
    pub unit: AngleUnit,
    /// Θ(0) in `unit`.
    pub attitude: [f64; 3],
    /// Ω(0) in `unit` per second.
    #[serde(default)]
    pub rates: [f64; 3],
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CommandSpec {
    #[serde(default)]
    pub unit: AngleUnit,
    pub phi: SignalSpec,
    pub theta: SignalSpec,
    pub psi: SignalSpec,
}

/// The disturbance torque D [N·m].
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum DisturbanceSpec {
    None,
    /// One signal per body axis.
    Signals {
        x: SignalSpec,
        y: SignalSpec,
        z: SignalSpec,
    },
    /// A CSV time series with columns `time, D_x, D_y, D_z`, linearly interpolated (held beyond its ends).
    Csv {
        path: PathBuf,
    },
}

/// Additive Gaussian measurement noise between plant outputs and controller inputs (seeded).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoiseSpec {
    #[serde(default)]
    pub enabled: bool,
    #[serde(default)]
    pub seed: u64,
    /// Standard deviation of the attitude noise [deg].
    #[serde(default)]
    pub attitude_std_deg: f64,
    /// Standard deviation of the rate noise [deg/s].
    #[serde(default)]
    pub rate_std_deg_s: f64,
}

/// Gain-unit convention(s) to run: the scenario runs once per entry.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum GainUnitsSpec {
    Rad,
    Deg,
}

impl GainUnitsSpec {
    pub fn code(self) -> i32 {
        match self {
            GainUnitsSpec::Rad => 0,
            GainUnitsSpec::Deg => 1,
        }
    }

    pub fn label(self) -> &'static str {
        match self {
            GainUnitsSpec::Rad => "rad",
            GainUnitsSpec::Deg => "deg",
        }
    }
}

/// A scenario file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    pub name: String,
    #[serde(default)]
    pub description: String,
    /// Run length [s].
    pub duration: Spanned<f64>,
    /// Communication step h [s].
    pub step: Spanned<f64>,
    /// Unit conventions of the controller gains to run (default: both).
    #[serde(default = "both_units")]
    pub gain_units: Vec<GainUnitsSpec>,
    pub fmus: Option<FmuPaths>,
    /// QuadrotorAttitude parameters by FMU variable name (SI).
    #[serde(default)]
    pub plant: BTreeMap<String, f64>,
    /// UsdeSmcController parameters by FMU variable name (SI); `gain_units` is set from the list above.
    #[serde(default)]
    pub controller: BTreeMap<String, f64>,
    pub initial: Initial,
    pub command: CommandSpec,
    pub disturbance: DisturbanceSpec,
    pub noise: Option<NoiseSpec>,
    /// Where the file was read from (not part of the format).
    #[serde(skip)]
    pub path: PathBuf,
}

fn both_units() -> Vec<GainUnitsSpec> {
    vec![GainUnitsSpec::Rad, GainUnitsSpec::Deg]
}

/// 1-based line of byte offset `pos` in `text`.
fn line_of(text: &str, pos: usize) -> usize {
    text[..pos.min(text.len())].bytes().filter(|b| *b == b'\n').count() + 1
}

impl Scenario {
    /// Reads and checks a scenario file.
    pub fn load(path: &Path) -> Result<Self, CosimError> {
        let text = std::fs::read_to_string(path).map_err(|source| CosimError::Io {
            path: path.display().to_string(),
            source,
        })?;
        Self::parse(&text, path)
    }

    /// Parses scenario text; `path` is used in error messages and to resolve relative paths.
    pub fn parse(text: &str, path: &Path) -> Result<Self, CosimError> {
        let err = |message: String| CosimError::Scenario {
            path: path.display().to_string(),
            message,
        };
        let mut scn: Scenario = toml::from_str(text).map_err(|e| {
            let line = e
                .span()
                .map(|s| format!("line {}: ", line_of(text, s.start)))
                .unwrap_or_default();
            err(format!("{line}{}", e.message().trim()))
        })?;
        scn.path = path.to_path_buf();
        let positive = |field: &str, v: &Spanned<f64>| {
            if v.get_ref().is_finite() && *v.get_ref() > 0.0 {
                Ok(())
            } else {
                Err(err(format!(
                    "line {}: field `{field}` = {} must be a positive number of seconds",
                    line_of(text, v.span().start),
                    v.get_ref()
                )))
            }
        };
        positive("duration", &scn.duration)?;
        positive("step", &scn.step)?;
        if scn.gain_units.is_empty() {
            return Err(err(
                "field `gain_units` must list at least one of \"rad\", \"deg\"".into()
            ));
        }
        if scn.controller.contains_key("gain_units") {
            return Err(err(
                "set the gain units with the top-level field `gain_units`, not in [controller]".into(),
            ));
        }
        Ok(scn)
    }

    pub fn duration(&self) -> f64 {
        *self.duration.get_ref()
    }

    /// Overrides the run length (e.g. a shorter run in a test).
    pub fn set_duration(&mut self, duration: f64) {
        self.duration = Spanned::new(0..0, duration);
    }

    pub fn step(&self) -> f64 {
        *self.step.get_ref()
    }

    pub fn n_steps(&self) -> usize {
        (self.duration() / self.step()).round() as usize
    }

    /// The attitude command x₁ᵈ [rad].
    pub fn command_signals(&self) -> Signal3 {
        let s = self.command.unit.scale();
        [
            self.command.phi.to_signal(s),
            self.command.theta.to_signal(s),
            self.command.psi.to_signal(s),
        ]
    }

    fn relative(&self, p: &Path) -> PathBuf {
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            self.path.parent().unwrap_or(Path::new(".")).join(p)
        }
    }

    /// The disturbance D(t) [N·m] as a function of time.
    pub fn disturbance(&self) -> Result<Disturbance, CosimError> {
        Ok(match &self.disturbance {
            DisturbanceSpec::None => Disturbance::Signals([Signal::ZERO; 3]),
            DisturbanceSpec::Signals { x, y, z } => {
                Disturbance::Signals([x.to_signal(1.0), y.to_signal(1.0), z.to_signal(1.0)])
            }
            DisturbanceSpec::Csv { path } => Disturbance::Table(TimeTable::read(&self.relative(path))?),
        })
    }

    /// Where the plant and controller FMUs are (default `<fmu_dir>/<Name>.fmu`).
    pub fn fmu_paths(&self, fmu_dir: &Path) -> (PathBuf, PathBuf) {
        let fmus = self.fmus.clone().unwrap_or(FmuPaths {
            plant: None,
            controller: None,
        });
        (
            fmus.plant
                .map(|p| self.relative(&p))
                .unwrap_or_else(|| fmu_dir.join("QuadrotorAttitude.fmu")),
            fmus.controller
                .map(|p| self.relative(&p))
                .unwrap_or_else(|| fmu_dir.join("UsdeSmcController.fmu")),
        )
    }

    /// The plant parameters to set, including the initial state from `[initial]`.
    pub fn plant_parameters(&self) -> BTreeMap<String, f64> {
        let mut p = self.plant.clone();
        let s = self.initial.unit.scale();
        for (i, name) in ["phi_0", "theta_0", "psi_0"].iter().enumerate() {
            p.insert((*name).into(), self.initial.attitude[i] * s);
        }
        for (i, name) in ["p_0", "q_0", "r_0"].iter().enumerate() {
            p.insert((*name).into(), self.initial.rates[i] * s);
        }
        p
    }
}

/// D(t): analytic signals or an interpolated table.
#[derive(Debug, Clone)]
pub enum Disturbance {
    Signals(Signal3),
    Table(TimeTable),
}

impl Disturbance {
    pub fn at(&self, t: f64) -> [f64; 3] {
        match self {
            Disturbance::Signals(s) => [s[0].value(t), s[1].value(t), s[2].value(t)],
            Disturbance::Table(tab) => tab.at(t),
        }
    }
}

/// A time series `time, D_x, D_y, D_z` read from CSV.
#[derive(Debug, Clone)]
pub struct TimeTable {
    t: Vec<f64>,
    v: Vec<[f64; 3]>,
}

impl TimeTable {
    pub fn read(path: &Path) -> Result<Self, CosimError> {
        let err = |message: String| CosimError::Scenario {
            path: path.display().to_string(),
            message,
        };
        let mut rdr = csv::Reader::from_path(path).map_err(|e| err(e.to_string()))?;
        let headers = rdr.headers().map_err(|e| err(e.to_string()))?.clone();
        let col = |name: &str| {
            headers
                .iter()
                .position(|h| h.trim() == name)
                .ok_or_else(|| err(format!("no column `{name}`")))
        };
        let idx = [col("time")?, col("D_x")?, col("D_y")?, col("D_z")?];
        let (mut t, mut v) = (Vec::new(), Vec::new());
        for (row, rec) in rdr.records().enumerate() {
            let line = row + 2;
            let rec = rec.map_err(|e| err(format!("line {line}: {e}")))?;
            let num = |j: usize| -> Result<f64, CosimError> {
                let s = rec.get(idx[j]).unwrap_or("").trim();
                s.parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| {
                    err(format!(
                        "line {line}: `{}` = {s:?} is not a finite number",
                        &headers[idx[j]]
                    ))
                })
            };
            let time = num(0)?;
            if t.last().is_some_and(|last| time <= *last) {
                return Err(err(format!("line {line}: time {time} is not increasing")));
            }
            t.push(time);
            v.push([num(1)?, num(2)?, num(3)?]);
        }
        if t.is_empty() {
            return Err(err("no data rows".into()));
        }
        Ok(Self { t, v })
    }

    /// Linear interpolation, held constant outside the table.
    pub fn at(&self, t: f64) -> [f64; 3] {
        let k = self.t.partition_point(|x| *x <= t);
        if k == 0 {
            return self.v[0];
        }
        if k == self.t.len() {
            return self.v[k - 1];
        }
        let (t0, t1) = (self.t[k - 1], self.t[k]);
        let w = (t - t0) / (t1 - t0);
        std::array::from_fn(|i| self.v[k - 1][i] + w * (self.v[k][i] - self.v[k - 1][i]))
    }
}

/// Instance names used in the master (and in `"instance.variable"` paths).
pub const PLANT: &str = "plant";
pub const CONTROLLER: &str = "controller";

const MEASUREMENTS: [&str; 6] = ["phi", "theta", "psi", "p", "q", "r"];
const COMMANDS: [&str; 9] = [
    "phi_ref",
    "theta_ref",
    "psi_ref",
    "phi_ref_dot",
    "theta_ref_dot",
    "psi_ref_dot",
    "phi_ref_ddot",
    "theta_ref_ddot",
    "psi_ref_ddot",
];
const TORQUES: [&str; 3] = ["M_x", "M_y", "M_z"];
const DISTURBANCES: [&str; 3] = ["D_x", "D_y", "D_z"];
/// Controller outputs recorded besides M.
const DIAGNOSTICS: [&str; 12] = [
    "G_hat_1", "G_hat_2", "G_hat_3", "s_1", "s_2", "s_3", "e_1", "e_2", "e_3", "tau_1", "tau_2", "tau_3",
];

/// Loads both FMUs, sets the parameters and wires the canonical closed loop of design.md §3.
/// External signals, in order: the 9 command values of [`COMMANDS`], then D_x, D_y, D_z.
pub fn build_master(scn: &Scenario, fmu_dir: &Path, units: GainUnitsSpec) -> Result<Master, CosimError> {
    let (plant_path, ctrl_path) = scn.fmu_paths(fmu_dir);
    let mut m = Master::new();
    m.add(Slave::load(&plant_path, PLANT)?);
    m.add(Slave::load(&ctrl_path, CONTROLLER)?);
    for (name, value) in scn.plant_parameters() {
        m.slave_mut(PLANT)?.set_by_name(&name, value)?;
    }
    for (name, value) in &scn.controller {
        m.slave_mut(CONTROLLER)?.set_by_name(name, *value)?;
    }
    m.slave_mut(CONTROLLER)?
        .set_by_name("gain_units", units.code() as f64)?;
    let noise = scn.noise.clone().filter(|n| n.enabled);
    if let Some(n) = &noise {
        m.seed(n.seed);
    }
    for (i, name) in MEASUREMENTS.iter().enumerate() {
        let std = noise
            .as_ref()
            .map_or(0.0, |n| if i < 3 { n.attitude_std_deg } else { n.rate_std_deg_s })
            .to_radians();
        m.connect_noisy(&format!("{PLANT}.{name}"), &format!("{CONTROLLER}.{name}"), std)?;
    }
    for name in COMMANDS {
        m.external(&format!("{CONTROLLER}.{name}"))?;
    }
    for name in DISTURBANCES {
        m.external(&format!("{PLANT}.{name}"))?;
    }
    for name in TORQUES {
        m.connect(&format!("{CONTROLLER}.{name}"), &format!("{PLANT}.{name}"))?;
    }
    for name in MEASUREMENTS {
        m.record(&format!("{PLANT}.{name}"), name)?;
    }
    for name in &COMMANDS[..3] {
        m.record(&format!("{CONTROLLER}.{name}"), name)?;
    }
    for name in TORQUES {
        m.record(&format!("{CONTROLLER}.{name}"), name)?;
    }
    for name in DISTURBANCES {
        m.record(&format!("{PLANT}.{name}"), name)?;
    }
    for name in DIAGNOSTICS {
        m.record(&format!("{CONTROLLER}.{name}"), name)?;
    }
    Ok(m)
}

/// Fills the external signals of [`build_master`] at time t.
pub fn externals<'a>(command: &'a Signal3, disturbance: &'a Disturbance) -> impl FnMut(f64, &mut [f64]) + 'a {
    move |t, out| {
        let c = command_at(command, t);
        for i in 0..3 {
            out[i] = c.x_d[i];
            out[3 + i] = c.x_d_dot[i];
            out[6 + i] = c.x_d_ddot[i];
        }
        out[9..12].copy_from_slice(&disturbance.at(t));
    }
}
