//! The campaign's random inputs: every draw of run `id` follows from (campaign seed, run id, input
//! name) alone, so a run's inputs never depend on how many runs there are, which machine or worker
//! ran them, in which order, or which other inputs the campaign varies.
//!
//! Generator, fixed here for good (results files are compared across versions and machines):
//! - the stream key of input `name` in run `id` is
//!   `k = mix(mix(mix(seed) ^ id) ^ fnv1a(name))`, where `mix` is the **SplitMix64** finaliser
//!   (z += 0x9E3779B97F4A7C15; z = (z ^ z>>30)·0xBF58476D1CE4E5B9; z = (z ^ z>>27)·0x94D049BB133111EB;
//!   z ^ z>>31; Steele, Lea, Flood 2014) and `fnv1a` the 64-bit FNV-1a hash of the name's UTF-8 bytes;
//! - the draws come from the project's one seeded generator, [`Gaussian::new(k)`](Gaussian)
//!   (xorshift64\*, uniform u in (0, 1), Box–Muller normals; see [`crate::model::noise`]):
//!   uniform(lo, hi) = lo + (hi − lo)·u with the first uniform variate; normal(mean, std) =
//!   mean + std·z with the first normal variate;
//! - a per-run noise seed (campaign `noise = "per_run"`) is `stream_key(seed, id, "noise_seed") >> 11`
//!   (53 bits, so it is exact in a float column).

use serde::Deserialize;

use crate::model::noise::Gaussian;

/// The SplitMix64 finaliser of the module doc.
pub fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// 64-bit FNV-1a of `s`'s UTF-8 bytes.
pub fn fnv1a(s: &str) -> u64 {
    s.bytes().fold(0xCBF2_9CE4_8422_2325, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01B3)
    })
}

/// The stream key of input `name` in run `id` (module doc).
pub fn stream_key(seed: u64, id: u64, name: &str) -> u64 {
    mix(mix(mix(seed) ^ id) ^ fnv1a(name))
}

/// The noise seed of run `id` when every run draws its own.
pub fn noise_seed(seed: u64, id: u64) -> u64 {
    stream_key(seed, id, "noise_seed") >> 11
}

/// A distribution of one varied input, as written: `{ uniform = [lo, hi] }` or
/// `{ normal = [mean, std] }`, optionally with its own `seed` instead of the campaign's.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a distribution: { uniform = [lo, hi] } or { normal = [mean, std] }, optionally with a seed"
)]
pub struct DistSpec {
    pub uniform: Option<[f64; 2]>,
    pub normal: Option<[f64; 2]>,
    pub seed: Option<u64>,
}

/// A checked distribution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Dist {
    Uniform { lo: f64, hi: f64 },
    Normal { mean: f64, std: f64 },
}

impl DistSpec {
    /// The distribution, or what is wrong with it.
    pub fn check(&self) -> Result<Dist, String> {
        match (self.uniform, self.normal) {
            (Some([lo, hi]), None) if lo.is_finite() && hi.is_finite() && lo <= hi => Ok(Dist::Uniform { lo, hi }),
            (Some(_), None) => Err("`uniform = [lo, hi]` needs finite lo ≤ hi".into()),
            (None, Some([mean, std])) if mean.is_finite() && std.is_finite() && std >= 0.0 => {
                Ok(Dist::Normal { mean, std })
            }
            (None, Some(_)) => Err("`normal = [mean, std]` needs a finite mean and std ≥ 0".into()),
            _ => Err("give exactly one of `uniform = [lo, hi]`, `normal = [mean, std]`".into()),
        }
    }
}

impl Dist {
    /// The draw of run `id` for input `name` (module doc).
    pub fn draw(&self, seed: u64, id: u64, name: &str) -> f64 {
        let mut g = Gaussian::new(stream_key(seed, id, name));
        match *self {
            Dist::Uniform { lo, hi } => lo + (hi - lo) * g.uniform(),
            Dist::Normal { mean, std } => mean + std * g.sample(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The generator is fixed: these draws hold for ever (results files depend on them).
    #[test]
    fn draws_are_version_stable() {
        assert_eq!(mix(0), 0xE220_A839_7B1D_CDAF);
        assert_eq!(fnv1a("a"), 0xAF63_DC4C_8601_EC8C);
        let u = Dist::Uniform { lo: 0.0, hi: 1.0 };
        let n = Dist::Normal { mean: 0.0, std: 1.0 };
        assert_eq!(u.draw(1, 0, "plant.I_xx"), UNIFORM_SEED1_RUN0);
        assert_eq!(n.draw(1, 7, "controller.k"), NORMAL_SEED1_RUN7);
        assert_eq!(noise_seed(1, 3), NOISE_SEED1_RUN3);
    }

    const UNIFORM_SEED1_RUN0: f64 = 0.24270286164493055;
    const NORMAL_SEED1_RUN7: f64 = -2.4110841875271545;
    const NOISE_SEED1_RUN3: u64 = 6_524_450_218_681_651;

    #[test]
    fn draws_depend_on_seed_run_and_name_only() {
        let u = Dist::Uniform { lo: 2.0, hi: 3.0 };
        let x = u.draw(5, 11, "plant.I_xx");
        assert_eq!(x, u.draw(5, 11, "plant.I_xx"));
        assert!((2.0..3.0).contains(&x));
        assert_ne!(x, u.draw(6, 11, "plant.I_xx"));
        assert_ne!(x, u.draw(5, 12, "plant.I_xx"));
        assert_ne!(x, u.draw(5, 11, "plant.I_yy"));
        let draws: Vec<f64> = (0..20_000)
            .map(|id| Dist::Normal { mean: 1.0, std: 0.5 }.draw(9, id, "k"))
            .collect();
        let mean = draws.iter().sum::<f64>() / draws.len() as f64;
        let var = draws.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / draws.len() as f64;
        assert!(
            (mean - 1.0).abs() < 0.01 && (var.sqrt() - 0.5).abs() < 0.01,
            "{mean} {var}"
        );
        assert!(noise_seed(1, 2) < 1 << 53);
    }

    #[test]
    fn bad_distributions_are_refused() {
        let spec = |uniform, normal| DistSpec {
            uniform,
            normal,
            seed: None,
        };
        assert!(spec(Some([1.0, 0.0]), None).check().is_err());
        assert!(spec(None, Some([0.0, -1.0])).check().is_err());
        assert!(spec(None, None).check().is_err());
        assert!(spec(Some([0.0, 1.0]), Some([0.0, 1.0])).check().is_err());
        assert_eq!(
            spec(None, Some([1.0, 0.5])).check(),
            Ok(Dist::Normal { mean: 1.0, std: 0.5 })
        );
    }
}
