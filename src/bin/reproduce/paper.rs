//! The numbers the paper prints, which the report compares against (typed in from its tables).

/// Table 2, CNTSMC column: (std e whole run [deg], convergence time [s], IAU, IADU [N·m·s]) per axis.
pub const TABLE2_CNTSMC: [[f64; 4]; 3] = [
    [0.3749, 0.371, 109.51, 80.57],
    [0.3741, 0.331, 107.01, 69.18],
    [0.3525, 0.416, 105.70, 73.21],
];

/// Table 2, proposed scheme (the model's copy, used by the main command's table too).
pub fn table2_proposed() -> [[f64; 4]; 3] {
    quadrotor_fmu::model::metrics::PAPER_TABLE2_PROPOSED.map(|(a, b, c, d)| [a, b, c, d])
}

/// Table 3 (pitch): NN then USDE — std e₂ [deg], convergence time [s], share of the loop [%].
pub const TABLE3_NN: [f64; 3] = [0.527, 1.09, 22.5];
pub const TABLE3_USDE: [f64; 3] = [0.289, 0.305, 0.9];

/// Tables 4–5 (experiment, pitch): (std e₂ [deg], convergence time [s], IAU M₂, IADU M₂), CNTSMC then proposed.
pub const EXPERIMENT: [(&str, [f64; 4], [f64; 4]); 2] = [
    (
        "experiment-case1",
        [1.66, 1.116, 253.96, 190.58],
        [0.54, 0.116, 207.26, 168.17],
    ),
    (
        "experiment-case2",
        [0.614, 0.336, 374.03, 294.14],
        [0.332, 0.124, 300.45, 252.13],
    ),
];
