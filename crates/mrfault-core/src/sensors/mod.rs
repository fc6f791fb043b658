//! What stands between the building and the detector: sensors with noise, bias,
//! quantisation and decimation, and the seeded generator they draw from.

pub mod noise;
pub mod rng;
