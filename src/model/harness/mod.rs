//! What runs the math: the typed scenario, the sampled-data closed loop, the seeded measurement noise
//! and the interpolated time table. Shared by the library loop and the co-simulation master, so both
//! paths play the same signals and draw the same noise.

pub mod closed_loop;
pub mod noise;
pub mod scenario;
pub mod time_table;
