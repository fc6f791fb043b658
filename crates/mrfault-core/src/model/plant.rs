//! The base-isolated structure with an optional fault, eqs (4)-(8), as an RK4 system with
//! state `[x, v, w]`.

use crate::lane::Real;
use crate::model::isolator::BoucWenIsolator;
use crate::model::params::IsolatorParams;
use crate::rk4::{rk4, Rates, Stage, State, System};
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
    structure: Structure<f64>,
}

/// The structure's constants for eqs (5)-(8): `c`, `1/m`, `1/D`, in the number type `T`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Structure<T> {
    c: T,
    inv_m: T,
    inv_d: T,
}

/// The seismic force and the fault size split by kind, in the number type `T` (the
/// passive part of [`PlantInputs`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Forcing<T> {
    pub(crate) force: T,
    pub(crate) stiffness_delta: T,
    pub(crate) damping_delta: T,
}

impl<T: Real> Structure<T> {
    /// The structures `params[0..T::WIDTH]` side by side.
    pub(crate) fn gather(params: &[IsolatorParams]) -> Self {
        Self {
            c: T::from_fn(|l| params[l].c),
            inv_m: T::from_fn(|l| 1.0 / params[l].m),
            inv_d: T::from_fn(|l| 1.0 / params[l].d),
        }
    }

    /// `[x', v', w']` at velocity `v` given the restoring force `phi` (2) and the
    /// fault-free hysteresis rate `rate` (3): eqs (4)-(6) with the fault of (7)-(8).
    #[inline(always)]
    pub(crate) fn rates(&self, v: T, phi: T, rate: T, input: &Forcing<T>) -> [T; 3] {
        // eq (5)
        let accel = (input.force - self.c * v - phi) * self.inv_m;
        // eq (6) + Delta: stiffness dA v / D (7) or damping dA v' / D (8).
        let fault = (input.stiffness_delta * v + input.damping_delta * accel) * self.inv_d;
        [v, accel, rate + fault]
    }
}

/// The paper's passive plant, eqs (2)-(8), in the number type `T`: for the sweep kernel,
/// eight plants (their parameters may differ) side by side in [`crate::lane::F64x8`]. Its
/// equations are [`Plant`]'s: the same [`Structure::rates`] and [`BoucWenIsolator`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PassivePlant<T> {
    structure: Structure<T>,
    isolator: BoucWenIsolator<T>,
}

impl<T: Real> PassivePlant<T> {
    /// The plants of `params[0..T::WIDTH]` (validated), or `None` if their Bouc-Wen
    /// exponents differ.
    pub(crate) fn gather(params: &[IsolatorParams]) -> Option<Self> {
        let isolators: Vec<BoucWenIsolator> = params.iter().map(BoucWenIsolator::new).collect();
        Some(Self {
            structure: Structure::gather(params),
            isolator: BoucWenIsolator::gather(&isolators)?,
        })
    }

    /// The restoring force (2) at state `y`.
    #[inline(always)]
    pub(crate) fn restoring_force(&self, y: &[T; 3]) -> T {
        self.isolator.force(y[0], y[2])
    }

    /// `[x', v', w']`, eqs (4)-(8).
    #[inline(always)]
    pub(crate) fn derivative(&self, y: &[T; 3], input: &Forcing<T>) -> [T; 3] {
        let [x, v, w] = *y;
        let phi = self.isolator.force(x, w); // (2)
        self.structure
            .rates(v, phi, self.isolator.law().rate(v, w), input)
    }

    /// One RK4 step of size `h` with the inputs at the step's start, midpoint and end.
    #[inline(always)]
    pub(crate) fn step(&self, y: &[T; 3], inputs: &[Forcing<T>; 3], h: f64) -> [T; 3] {
        rk4(
            &PassivePlantStep {
                plant: self,
                inputs,
            },
            y,
            h,
        )
    }
}

/// A [`PassivePlant`] over one step.
struct PassivePlantStep<'a, T> {
    plant: &'a PassivePlant<T>,
    inputs: &'a [Forcing<T>; 3],
}

impl<T: Real> Rates<T, 3> for PassivePlantStep<'_, T> {
    #[inline(always)]
    fn rates(&self, stage: Stage, y: &[T; 3]) -> [T; 3] {
        self.plant.derivative(y, &self.inputs[stage.index()])
    }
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
            structure: Structure::gather(std::slice::from_ref(params)),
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
        let forcing = Forcing {
            force: input.force,
            stiffness_delta: input.stiffness_delta,
            damping_delta: input.damping_delta,
        };
        let rate = self.isolator.hysteresis_rate(v, w, input.u);
        State::<3>::from(self.structure.rates(v, phi, rate, &forcing))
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
