//! The base-isolated structure with an optional fault, eqs (4)-(8), as an RK4 system with
//! state `[x, v, w]`.

use crate::bouc_wen::BoucWen;
use crate::params::IsolatorParams;
use crate::rk4::{Stage, State, System};

/// The plant's inputs at one instant: the seismic force and the fault size split by kind.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlantInputs {
    /// `f = -m a_g` [N].
    pub force: f64,
    /// `dA` of a stiffness fault (zero if the fault is of the other kind or absent).
    pub stiffness_delta: f64,
    /// `dA` of a damping fault (zero if the fault is of the other kind or absent).
    pub damping_delta: f64,
}

/// The plant's constants, precomputed once from validated parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plant {
    params: IsolatorParams,
    law: BoucWen,
    inv_m: f64,
    inv_d: f64,
}

impl Plant {
    /// The plant for validated `params`.
    pub fn new(params: &IsolatorParams) -> Self {
        Self {
            params: *params,
            law: BoucWen::new(params),
            inv_m: 1.0 / params.m,
            inv_d: 1.0 / params.d,
        }
    }

    /// The parameters it was built from.
    pub fn params(&self) -> &IsolatorParams {
        &self.params
    }

    /// Restoring force of a state, eq (2).
    #[inline]
    pub fn restoring_force(&self, y: &State<3>) -> f64 {
        self.params.restoring_force(y[0], y[2])
    }

    /// `[x', v', w']` at state `y = [x, v, w]`, eqs (4)-(6) with the fault of eqs (7)-(8).
    #[inline(always)]
    pub fn derivative(&self, y: &State<3>, input: &PlantInputs) -> State<3> {
        let (x, v, w) = (y[0], y[1], y[2]);
        let phi = self.params.restoring_force(x, w); // eq (2)
                                                     // eq (5)
        let accel = (input.force - self.params.c * v - phi) * self.inv_m;
        // eq (6) + Delta: stiffness dA v / D (7) or damping dA v' / D (8).
        let fault = (input.stiffness_delta * v + input.damping_delta * accel) * self.inv_d;
        State::<3>::new(v, accel, self.law.rate(v, w) + fault)
    }
}

/// The plant over one step, its inputs fixed at the step's start, midpoint and end.
pub struct PlantStep<'a> {
    /// The plant.
    pub plant: &'a Plant,
    /// Inputs at `Stage::Start`, `Stage::Mid`, `Stage::End`.
    pub inputs: [PlantInputs; 3],
}

impl System<3> for PlantStep<'_> {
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
