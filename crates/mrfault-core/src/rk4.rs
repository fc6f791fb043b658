//! Classical fixed-step fourth-order Runge-Kutta over fixed-size states: the stages live
//! on the stack, so a step never allocates. One step, [`rk4`], is written over any number
//! type ([`Real`]: `f64`, or eight scenarios side by side); [`rk4_step`] runs it on
//! nalgebra states.

use nalgebra::SVector;

use crate::lane::Real;

/// Largest `lambda h` per RK4 sub-step, `lambda` the fastest rate of the system stepped
/// (the sub-stepping rule is in [`crate::detector::pipeline`]'s module docs).
pub const Z_MAX: f64 = 0.5;
/// Most sub-steps per sampling interval: beyond it the sampling is too coarse for the
/// gains (the seismic force itself is then aliased long before the observer's stability
/// matters), and the configuration is refused.
pub const MAX_SUBSTEPS: u32 = 64;

/// A state vector of `N` components.
pub type State<const N: usize> = SVector<f64, N>;

/// Where in a step a right-hand side is evaluated. RK4 only ever looks at a step's start,
/// its midpoint (twice) and its end, so inputs that are sampled or interpolated can be
/// prepared once per step for exactly these three instants.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// `t`
    Start,
    /// `t + h/2`
    Mid,
    /// `t + h`
    End,
}

impl Stage {
    /// The stage's position in the step, as a fraction of `h`.
    pub fn fraction(self) -> f64 {
        match self {
            Stage::Start => 0.0,
            Stage::Mid => 0.5,
            Stage::End => 1.0,
        }
    }

    /// `0, 1, 2` for the start, midpoint and end: the index of the stage's inputs.
    #[inline(always)]
    pub(crate) fn index(self) -> usize {
        match self {
            Stage::Start => 0,
            Stage::Mid => 1,
            Stage::End => 2,
        }
    }
}

/// An ODE `y' = F(stage, y)` over one step, with whatever inputs it needs already fixed
/// for the three stage instants.
pub trait System<const N: usize> {
    /// The right-hand side at `stage` of the current step.
    fn derivative(&self, stage: Stage, y: &State<N>) -> State<N>;
}

/// A right-hand side of `N` components in the number type `T`, its inputs fixed for a
/// step's three stage instants (as [`System`]).
pub(crate) trait Rates<T, const N: usize> {
    /// The right-hand side at `stage` of the current step.
    fn rates(&self, stage: Stage, y: &[T; N]) -> [T; N];
}

/// `y + k s`, component by component.
#[inline(always)]
fn shifted<T: Real, const N: usize>(y: &[T; N], k: &[T; N], s: f64) -> [T; N] {
    let mut out = *y;
    for i in 0..N {
        out[i] = y[i] + k[i] * s;
    }
    out
}

/// One RK4 step of size `h` from `y`, component by component:
/// `y + (k1 + (k2 + k3) 2 + k4) (h/6)` with the stages at `y + k (h/2)` and `y + k3 h`.
#[inline(always)]
pub(crate) fn rk4<T: Real, S: Rates<T, N>, const N: usize>(
    system: &S,
    y: &[T; N],
    h: f64,
) -> [T; N] {
    let k1 = system.rates(Stage::Start, y);
    let k2 = system.rates(Stage::Mid, &shifted(y, &k1, 0.5 * h));
    let k3 = system.rates(Stage::Mid, &shifted(y, &k2, 0.5 * h));
    let k4 = system.rates(Stage::End, &shifted(y, &k3, h));
    let mut out = *y;
    for i in 0..N {
        out[i] = y[i] + (k1[i] + (k2[i] + k3[i]) * 2.0 + k4[i]) * (h / 6.0);
    }
    out
}

/// A [`System`] on nalgebra states as [`Rates`] on arrays.
struct OnArrays<'a, S>(&'a S);

impl<S: System<N>, const N: usize> Rates<f64, N> for OnArrays<'_, S> {
    #[inline(always)]
    fn rates(&self, stage: Stage, y: &[f64; N]) -> [f64; N] {
        self.0.derivative(stage, &State::from(*y)).into()
    }
}

/// One RK4 step of size `h` from `y` ([`rk4`]).
#[inline(always)]
pub fn rk4_step<S: System<N>, const N: usize>(system: &S, y: &State<N>, h: f64) -> State<N> {
    State::from(rk4(&OnArrays(system), &(*y).into(), h))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Damped rotation `y' = [[-a, -b], [b, -a]] y + [cos t, 0]`, with time-dependent
    /// forcing so that the stage times matter.
    struct Spiral {
        t0: f64,
        h: f64,
    }

    impl System<2> for Spiral {
        fn derivative(&self, stage: Stage, y: &State<2>) -> State<2> {
            let t = self.t0 + stage.fraction() * self.h;
            State::<2>::new(-0.3 * y[0] - 2.0 * y[1] + t.cos(), 2.0 * y[0] - 0.3 * y[1])
        }
    }

    fn integrate(h: f64, t_end: f64) -> State<2> {
        let steps = (t_end / h).round() as usize;
        let mut y = State::<2>::new(1.0, 0.0);
        for k in 0..steps {
            y = rk4_step(
                &Spiral {
                    t0: k as f64 * h,
                    h,
                },
                &y,
                h,
            );
        }
        y
    }

    #[test]
    fn fourth_order_convergence() {
        // Richardson: with y_h - y = C h^4, (y_h - y_{h/2}) / (y_{h/2} - y_{h/4}) = 16.
        let (t_end, h) = (5.0, 0.05);
        let (a, b, c) = (
            integrate(h, t_end),
            integrate(h / 2.0, t_end),
            integrate(h / 4.0, t_end),
        );
        let ratio = (a - b).norm() / (b - c).norm();
        // 16 up to the next term of the error expansion, O(h) relative: 10 % at h = 0.05.
        assert!((ratio - 16.0).abs() < 1.6, "ratio {ratio}");
    }
}
