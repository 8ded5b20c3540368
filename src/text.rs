//! Numbers in messages, one form for every layer: the model's parameter errors and the FMI runtime's
//! refused values read alike.

/// `x` for a message: as Rust writes it (`0.05`, `-2`, `1000`) in [1e-5, 1e16), else in exponent
/// form (`1e308`, `-2.5e-300`, `5e-324`; `inf`, `NaN`), so a message never spells out 300 digits.
pub fn number(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-5..1e16).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_in_messages_are_short() {
        for (x, text) in [
            (0.0, "0"),
            (0.05, "0.05"),
            (-2.0, "-2"),
            (1e4, "10000"),
            (1e308, "1e308"),
            (-2.5e-300, "-2.5e-300"),
            (-5e-324, "-5e-324"),
            (1.0000000000000001e3, "1000.0000000000001"),
            (f64::NEG_INFINITY, "-inf"),
            (f64::NAN, "NaN"),
        ] {
            assert_eq!(number(x), text);
        }
    }
}
