//! The one Levenberg–Marquardt driver of dhx's geometric fits (a circle; coaxial circles):
//! the damping schedule and the stopping rules in one place, the model in the caller.

use nalgebra::{DefaultAllocator, Dim, OMatrix, OVector, allocator::Allocator};

/// The normal equations of a least-squares problem at one state: `JᵀJ`, `Jᵀr` and the cost
/// `Σ r²` (weighted as the caller weighs its residuals).
pub(crate) struct Normal<D: Dim>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D>,
{
    pub jtj: OMatrix<f64, D, D>,
    pub jtr: OVector<f64, D>,
    pub cost: f64,
}

/// The model a fit minimises.
pub(crate) trait Model {
    /// The parameters.
    type State: Clone;
    /// Their dimension.
    type D: Dim;
    /// The normal equations at `s`.
    fn normal(&self, s: &Self::State) -> Normal<Self::D>
    where
        DefaultAllocator: Allocator<Self::D, Self::D> + Allocator<Self::D>;
    /// The state moved by `step` (a solution of the damped normal equations).
    fn apply(&self, s: &Self::State, step: &OVector<f64, Self::D>) -> Self::State
    where
        DefaultAllocator: Allocator<Self::D>;
    /// The cost at `s` (cheaper than the normal equations).
    fn cost(&self, s: &Self::State) -> f64;
    /// Whether a trial state's normal equations are formed in the same pass as its cost (for
    /// models whose cost pass is most of the normal equations' work: a taken step then needs
    /// one pass over the data, not two).
    const NORMAL_AT_TRIAL: bool = false;
    /// Whether a step, before it is tried, is too small to matter: the fit then ends where
    /// it is (at a minimum, rounding makes every tiny step look uphill, and each try is a
    /// pass over the data).
    /// The damping to start from: small for a start near the minimum, where undamped
    /// (Gauss–Newton) steps converge fastest.
    fn start_damping(&self) -> f64 {
        1e-3
    }
    fn negligible(&self, _step: &OVector<f64, Self::D>) -> bool
    where
        DefaultAllocator: Allocator<Self::D>,
    {
        false
    }
    /// Whether an accepted step from `from` (cost `before`, now `after`) leaves nothing to
    /// gain.
    fn converged(
        &self,
        from: &Self::State,
        step: &OVector<f64, Self::D>,
        before: f64,
        after: f64,
    ) -> bool
    where
        DefaultAllocator: Allocator<Self::D>;
}

/// Tries per iteration before the fit is taken as converged.
const ATTEMPTS: usize = 20;

/// Minimises `model` from `start`: each iteration solves `(JᵀJ + λ diag JᵀJ) δ = −Jᵀr`;
/// a step that does not raise the cost is taken (λ / 3), one that does is tried again with
/// λ × 4, and λ × 10 where the damped matrix is not positive definite. Stops when the model
/// says a taken step converged, after `iterations` taken steps, when no try in
/// [`ATTEMPTS`] lowers the cost, or when λ exceeds 1e12 (the start is a minimum).
/// Returns the state and its normal equations (for the covariance).
pub(crate) fn minimise<M: Model>(
    model: &M,
    start: M::State,
    iterations: usize,
) -> (M::State, Normal<M::D>)
where
    DefaultAllocator: Allocator<M::D, M::D> + Allocator<M::D>,
{
    let mut state = start;
    let mut normal = model.normal(&state);
    let mut lambda = model.start_damping();
    'outer: for _ in 0..iterations {
        for _ in 0..ATTEMPTS {
            let mut a = normal.jtj.clone();
            for i in 0..a.nrows() {
                a[(i, i)] += lambda * normal.jtj[(i, i)].max(1e-30);
            }
            let Some(step) = a.cholesky().map(|ch| ch.solve(&(-&normal.jtr))) else {
                lambda *= 10.0;
                continue;
            };
            if model.negligible(&step) {
                break 'outer;
            }
            let next = model.apply(&state, &step);
            let trial = M::NORMAL_AT_TRIAL.then(|| model.normal(&next));
            let cost = trial.as_ref().map_or_else(|| model.cost(&next), |t| t.cost);
            if cost <= normal.cost {
                let done = model.converged(&state, &step, normal.cost, cost);
                state = next;
                normal = trial.unwrap_or_else(|| model.normal(&state));
                lambda = (lambda / 3.0).max(1e-12);
                if done {
                    break 'outer;
                }
                continue 'outer;
            }
            lambda *= 4.0;
            if lambda > 1e12 {
                break 'outer;
            }
        }
        break;
    }
    (state, normal)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Dyn, U2, Vector2};

    /// Rosenbrock's valley as residuals (1 − x, 10 (y − x²)): a curved, badly scaled
    /// minimum at (1, 1) that plain Gauss–Newton steps overshoot.
    struct Rosenbrock;

    impl Model for Rosenbrock {
        type State = Vector2<f64>;
        type D = U2;
        fn normal(&self, s: &Vector2<f64>) -> Normal<U2> {
            let r = Vector2::new(1.0 - s.x, 10.0 * (s.y - s.x * s.x));
            let j = nalgebra::Matrix2::new(-1.0, 0.0, -20.0 * s.x, 10.0);
            Normal {
                jtj: j.transpose() * j,
                jtr: j.transpose() * r,
                cost: r.norm_squared(),
            }
        }
        fn apply(&self, s: &Vector2<f64>, step: &Vector2<f64>) -> Vector2<f64> {
            s + step
        }
        fn cost(&self, s: &Vector2<f64>) -> f64 {
            (1.0 - s.x).powi(2) + 100.0 * (s.y - s.x * s.x).powi(2)
        }
        fn converged(&self, _: &Vector2<f64>, step: &Vector2<f64>, _: f64, _: f64) -> bool {
            step.norm() < 1e-15
        }
    }

    #[test]
    fn the_driver_finds_a_curved_minimum() {
        let (s, normal) = minimise(&Rosenbrock, Vector2::new(-1.2, 1.0), 500);
        assert!((s - Vector2::new(1.0, 1.0)).norm() < 1e-10, "{s}");
        assert!(normal.cost < 1e-20);
    }

    /// A line fitted to exact points in a dynamic dimension: one step solves it.
    struct Line2(Vec<(f64, f64)>);

    impl Model for Line2 {
        type State = nalgebra::DVector<f64>;
        type D = Dyn;
        fn normal(&self, s: &nalgebra::DVector<f64>) -> Normal<Dyn> {
            let mut jtj = nalgebra::DMatrix::zeros(2, 2);
            let mut jtr = nalgebra::DVector::zeros(2);
            let mut cost = 0.0;
            for &(x, y) in &self.0 {
                let j = nalgebra::DVector::from_vec(vec![x, 1.0]);
                let r = s[0] * x + s[1] - y;
                jtj += &j * j.transpose();
                jtr += &j * r;
                cost += r * r;
            }
            Normal { jtj, jtr, cost }
        }
        fn apply(
            &self,
            s: &nalgebra::DVector<f64>,
            step: &nalgebra::DVector<f64>,
        ) -> nalgebra::DVector<f64> {
            s + step
        }
        fn cost(&self, s: &nalgebra::DVector<f64>) -> f64 {
            self.0
                .iter()
                .map(|&(x, y)| (s[0] * x + s[1] - y).powi(2))
                .sum()
        }
        fn converged(
            &self,
            _: &nalgebra::DVector<f64>,
            step: &nalgebra::DVector<f64>,
            _: f64,
            _: f64,
        ) -> bool {
            step.norm() < 1e-14
        }
    }

    #[test]
    fn dynamic_problems_converge_too() {
        let pts: Vec<(f64, f64)> = (0..10).map(|i| (i as f64, 3.0 * i as f64 - 2.0)).collect();
        let (s, _) = minimise(&Line2(pts), nalgebra::DVector::zeros(2), 100);
        assert!(
            (s[0] - 3.0).abs() < 1e-9 && (s[1] + 2.0).abs() < 1e-9,
            "{s}"
        );
    }
}
