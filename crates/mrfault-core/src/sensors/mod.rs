//! What stands between the building and the detector: sensors with noise, bias,
//! quantisation and decimation, the seeded generator they draw from, and the front ends
//! that turn the sensors a structure has into the observer's `x, v, Phi`.

pub mod accelerometer_noise;
pub mod accelerometers;
pub mod base_shear;
pub mod building;
pub mod front_end;
mod integration;
pub mod lab;
pub mod monitor;
pub mod noise;
pub mod offline;
pub mod paper;
pub mod rng;
pub mod sets;
