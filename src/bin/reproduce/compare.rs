//! The comparisons the report's sentences are made of: each returns the word or the number a
//! sentence needs, from the numbers it compares.

/// `lower` if a < b, else `higher` (the word a comparison sentence needs).
pub fn lower_higher(a: f64, b: f64) -> &'static str {
    if a < b {
        "lower"
    } else {
        "higher"
    }
}

/// (min, max) over the axes of a_i / b_i.
pub fn ratio_range(a: [f64; 3], b: [f64; 3]) -> (f64, f64) {
    let r = [0, 1, 2].map(|i| a[i] / b[i]);
    (
        r.iter().copied().fold(f64::INFINITY, f64::min),
        r.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    )
}

/// Mean of |ours/paper − 1| over the pairs (a never-converging axis counts as infinitely far).
pub fn mean_rel_dev(pairs: &[(Option<f64>, f64)]) -> f64 {
    pairs
        .iter()
        .map(|(o, p)| o.map_or(f64::INFINITY, |o| (o / p - 1.0).abs()))
        .sum::<f64>()
        / pairs.len() as f64
}

/// The label with the smallest value (first on ties).
pub fn closest<'a>(scored: &[(&'a str, f64)]) -> &'a str {
    scored.iter().min_by(|a, b| a.1.total_cmp(&b.1)).map_or("none", |s| s.0)
}

/// ∫|x − mean x| dt of samples x at step h: the IADU of a torque equal to x.
pub fn iadu_of(x: &[f64], h: f64) -> f64 {
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    x.iter().map(|v| (v - mean).abs()).sum::<f64>() * h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comparison_words_follow_the_numbers() {
        assert_eq!(lower_higher(1.0, 2.0), "lower");
        assert_eq!(lower_higher(2.0, 1.0), "higher");
        assert_eq!(ratio_range([2.0, 3.0, 8.0], [1.0, 1.0, 2.0]), (2.0, 4.0));
        assert_eq!(closest(&[("a", 0.3), ("b", 0.1), ("c", 0.2)]), "b");
        assert!((mean_rel_dev(&[(Some(1.1), 1.0), (Some(0.8), 1.0)]) - 0.15).abs() < 1e-12);
        assert_eq!(mean_rel_dev(&[(None, 1.0)]), f64::INFINITY);
    }

    #[test]
    fn iadu_of_a_cosine_is_its_rectified_mean() {
        // ∫|cos(1.6 t)| dt over 60 s ≈ 60·2/π.
        let h = 1e-3;
        let x: Vec<f64> = (0..60_000).map(|n| 1.0 + (1.6 * n as f64 * h).cos()).collect();
        assert!((iadu_of(&x, h) - 120.0 / std::f64::consts::PI).abs() < 0.1);
    }
}
