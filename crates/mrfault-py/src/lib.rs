//! Python bindings of `mrfault-core`: conversions, GIL release and exceptions only; every
//! equation lives in the core. One file per domain:
//!
//! * [`params`] holds `IsolatorParams` and `DetectorGains`,
//! * [`ground_motion`] holds `GroundMotion`,
//! * [`fault`] holds `Fault`,
//! * [`damper`] holds `MRDamper` (the semi-active damper),
//! * [`simulate`] holds `simulate`, `Simulation` and `simulate_detect` (fused with `detect`),
//! * [`sensor_noise`] holds `SensorNoise` (the sensors between a simulation and the detector),
//! * [`detect`] holds `detect` and `Detection`,
//! * [`detector`] holds `Detector` (the residual-only view),
//! * [`monitor`] holds `Monitor` and `Step` (samples in, decisions out),
//! * [`verdict`] holds `Alarm` and the cached `Verdict` members,
//! * [`batch`] holds `simulate_many` and `detect_many` (many scenarios in parallel),
//! * [`sweep`] holds `_sweep` (the fused kernel behind `mrfault.evaluate`),
//! * [`estimator`] holds `FaultEstimator`, `estimate_faults` and `FaultEstimates`,
//! * [`identify`] holds `identify`, `Identification` and `predict_force` (calibration),
//! * [`errors`] maps core errors onto `mrfault._errors`, [`arrays`] converts NumPy in and
//!   out, [`repr`] prints floats as Python does.

use pyo3::prelude::*;

/// mimalloc keeps freed pages for reuse: the outputs of one call (tens of MB for a long
/// record) are written into memory the previous call released, instead of pages fresh
/// from the kernel, whose first touch (a page fault each) cost as much as the numerics in
/// `detect` on this VM; batches of scenarios gain the most.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

mod arrays;
mod batch;
mod damper;
mod decision_options;
mod detect;
mod detector;
mod errors;
mod estimator;
mod fault;
mod ground_motion;
mod identify;
mod monitor;
mod out_arrays;
mod params;
mod repr;
mod sensor_noise;
mod sensors;
mod simulate;
mod superstructure;
mod sweep;
mod verdict;

/// Compiled core of mrfault: the observer-based fault detector of Vidal, Acho & Pozo
/// (NOLCOS 2010) for MR dampers in base-isolation systems.
///
/// Import the public names from :mod:`mrfault`, which re-exports this module.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    // The derived sets' decision defaults, for mrfault.detect (sensors.py).
    m.add(
        "ACCELEROMETER_THRESHOLD",
        mrfault_core::sensors::accelerometers::ACCELEROMETER_THRESHOLD,
    )?;
    m.add(
        "ACCELEROMETER_MIN_VELOCITY",
        mrfault_core::sensors::accelerometers::ACCELEROMETER_MIN_VELOCITY,
    )?;
    m.add(
        "ACCELEROMETER_STREAMING_MIN_VELOCITY",
        mrfault_core::sensors::accelerometers::ACCELEROMETER_STREAMING_MIN_VELOCITY,
    )?;
    m.add(
        "LAB_MIN_VELOCITY",
        mrfault_core::sensors::lab::LAB_MIN_VELOCITY,
    )?;
    m.add_class::<params::PyIsolatorParams>()?;
    m.add_class::<params::PyDetectorGains>()?;
    m.add_class::<ground_motion::PyGroundMotion>()?;
    m.add_class::<fault::PyFault>()?;
    m.add_class::<damper::PyMRDamper>()?;
    m.add_class::<simulate::PySimulation>()?;
    m.add_class::<sensor_noise::PySensorNoise>()?;
    m.add_class::<superstructure::PySuperstructure>()?;
    m.add_function(wrap_pyfunction!(sensors::_observer_inputs, m)?)?;
    m.add_function(wrap_pyfunction!(sensors::_decision_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(sensors::_redundant_inputs, m)?)?;
    m.add_function(wrap_pyfunction!(detect::_merge_sensor_alarms, m)?)?;
    m.add_function(wrap_pyfunction!(detect::_detect_held, m)?)?;
    m.add_class::<detect::PyDetection>()?;
    m.add_class::<detector::PyDetector>()?;
    m.add_class::<monitor::PyMonitor>()?;
    m.add_class::<monitor::PyStep>()?;
    m.add_class::<verdict::PyAlarm>()?;
    m.add_function(wrap_pyfunction!(simulate::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(detect::detect, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::simulate_detect, m)?)?;
    m.add_function(wrap_pyfunction!(batch::simulate_many, m)?)?;
    m.add_function(wrap_pyfunction!(batch::detect_many, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_levels, m)?)?;
    m.add_class::<estimator::PyFaultEstimator>()?;
    m.add_class::<estimator::PyFaultEstimates>()?;
    m.add_function(wrap_pyfunction!(estimator::estimate_faults, m)?)?;
    m.add_class::<identify::PyIdentification>()?;
    m.add_function(wrap_pyfunction!(identify::identify, m)?)?;
    m.add_function(wrap_pyfunction!(identify::predict_force, m)?)?;
    errors::register(m)?;
    Ok(())
}
