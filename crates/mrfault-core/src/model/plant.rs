//! The base-isolated structure with an optional fault, eqs (4)-(8), as an RK4 system with
//! state `[x, v, w]`.

use crate::model::isolator::BoucWenIsolator;
use crate::model::params::IsolatorParams;
use crate::rk4::{Stage, State, System};
use crate::stages::IsolatorModel;

/// The plant's inputs at one instant: the seismic force and the fault size split by kind.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlantInputs {
    /// `f = -m a_g` [N].
    pub force: f64,
    /// `dA` of a stiffness fault (zero if the fault is of the other kind or absent).
    pub stiffness_delta: f64,
    /// `dA` of a damping fault (zero if the fault is of the other kind or absent).
    pub damping_delta: f64,
    /// Control input of the isolator model (0 for a passive isolator).
    pub u: f64,
}

/// The plant's constants, precomputed once from validated parameters, over an isolator
/// model `M` (the paper's Bouc-Wen isolator by default).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plant<M: IsolatorModel = BoucWenIsolator> {
    params: IsolatorParams,
    isolator: M,
    inv_m: f64,
    inv_d: f64,
}

impl Plant {
    /// The paper's plant for validated `params`.
    pub fn new(params: &IsolatorParams) -> Self {
        Self::with_isolator(params, BoucWenIsolator::new(params))
    }
}

impl<M: IsolatorModel> Plant<M> {
    /// The structure `params` (mass, damping, `D`) on the isolator `isolator`.
    pub fn with_isolator(params: &IsolatorParams, isolator: M) -> Self {
        Self {
            params: *params,
            isolator,
            inv_m: 1.0 / params.m,
            inv_d: 1.0 / params.d,
        }
    }

    /// Its isolator model.
    pub fn isolator(&self) -> &M {
        &self.isolator
    }

    /// The parameters it was built from.
    pub fn params(&self) -> &IsolatorParams {
        &self.params
    }

    /// Restoring force of a state under control `u`, eq (2).
    #[inline]
    pub fn restoring_force(&self, y: &State<3>, u: f64) -> f64 {
        self.isolator.restoring_force(y[0], y[1], y[2], u)
    }

    /// `[x', v', w']` at state `y = [x, v, w]`, eqs (4)-(6) with the fault of eqs (7)-(8).
    #[inline(always)]
    pub fn derivative(&self, y: &State<3>, input: &PlantInputs) -> State<3> {
        let (x, v, w) = (y[0], y[1], y[2]);
        let phi = self.isolator.restoring_force(x, v, w, input.u); // eq (2)
                                                                   // eq (5)
        let accel = (input.force - self.params.c * v - phi) * self.inv_m;
        // eq (6) + Delta: stiffness dA v / D (7) or damping dA v' / D (8).
        let fault = (input.stiffness_delta * v + input.damping_delta * accel) * self.inv_d;
        State::<3>::new(
            v,
            accel,
            self.isolator.hysteresis_rate(v, w, input.u) + fault,
        )
    }
}

/// The plant over one step, its inputs fixed at the step's start, midpoint and end.
pub struct PlantStep<'a, M: IsolatorModel = BoucWenIsolator> {
    /// The plant.
    pub plant: &'a Plant<M>,
    /// Inputs at `Stage::Start`, `Stage::Mid`, `Stage::End`.
    pub inputs: [PlantInputs; 3],
}

impl<M: IsolatorModel> System<3> for PlantStep<'_, M> {
    #[inline(always)]
    fn derivative(&self, stage: Stage, y: &State<3>) -> State<3> {
        let input = match stage {
            Stage::Start => &self.inputs[0],
            Stage::Mid => &self.inputs[1],
            Stage::End => &self.inputs[2],
        };
        self.plant.derivative(y, input)
    }
}
