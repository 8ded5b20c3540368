//! The campaign file (TOML) as written. [`super::Campaign::parse`] checks it.
//!
//! ```toml
//! name = "inertia-and-gains"            # optional (default: the file's stem)
//! scenario = "../scenarios/paper-simulation.toml"   # the base scenario, relative to this file, or
//!                                       # a bundled one by name: "paper-simulation"
//! gain_units = "rad"                    # optional: default the scenario's first
//! duration = 5.0                        # optional: overrides the scenario's [s]
//! seed = 1                              # the sampling seed (default 0)
//! samples = 10                          # random draws per grid point (default 1)
//! noise = "per_run"                     # "scenario" (default: as the file says), "off", or
//!                                       # "per_run": the scenario's [noise] with a seed per run
//! metrics = ["std_ss_deg_1", "iau_1"]   # optional: default all 18
//!
//! [vary]                                # distributions over FMU parameters, by <fmu>.<name>
//! "plant.I_xx" = { uniform = [0.22, 0.30] }
//! "controller.k" = { normal = [0.05, 0.005], seed = 7 }   # own seed (default: the campaign's)
//!
//! [grid]                                # every combination, alphabetical order, last fastest
//! step = [0.001, 0.002]
//! "controller.controller" = [0, 5]
//! noise_seed = [1, 2, 3]                # the scenario's [noise] with these seeds
//! ```
//!
//! Input names: `step`, `noise_seed` (grid only), and `plant.<p>` / `controller.<p>` for any
//! parameter a scenario's `[plant]` / `[controller]` section (or `[initial]`, e.g. `plant.theta_0` in
//! rad) can set.

use std::collections::BTreeMap;

use serde::Deserialize;
use toml::Spanned;

use super::sample::DistSpec;
use crate::model::smc::GainUnits;

/// How the runs' measurement noise is chosen.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NoiseMode {
    /// As the scenario file says (its `[noise] enabled`).
    #[default]
    Scenario,
    /// No noise.
    Off,
    /// The scenario's `[noise]`, seeded per run (see [`super::sample::noise_seed`]).
    PerRun,
}

/// A campaign file as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a campaign file (a TOML table naming its `scenario`)"
)]
pub struct CampaignSpec {
    pub name: Option<String>,
    pub scenario: String,
    pub gain_units: Option<GainUnits>,
    pub duration: Option<Spanned<f64>>,
    #[serde(default)]
    pub seed: u64,
    #[serde(default = "one")]
    pub samples: Spanned<u64>,
    #[serde(default)]
    pub noise: NoiseMode,
    pub metrics: Option<Vec<Spanned<String>>>,
    #[serde(default)]
    pub vary: BTreeMap<String, Spanned<DistSpec>>,
    #[serde(default)]
    pub grid: BTreeMap<String, Spanned<Vec<f64>>>,
}

fn one() -> Spanned<u64> {
    Spanned::new(0..0, 1)
}
