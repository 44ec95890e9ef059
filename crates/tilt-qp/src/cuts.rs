//! The exact cone's programs on the active-set solver, by outer approximation: each `C_i`
//! (wedge, floor and the disk `|f_i| ≤ T_max`) is replaced by a polytope that contains it,
//! the wedge and floor with a grid of tangents of the disk. While a rotor's thrust leaves
//! its disk, the grid tangent nearest in angle turns to the radial projection of that
//! thrust (the others back on the grid): the linearisation of `|f_i| − T_max ≤ 0` there, as
//! in sequential quadratic programming (Nocedal & Wright, *Numerical Optimization*, 2nd ed.,
//! §18.1, eq. 18.11), whose Lagrangian Hessian adds `ν_i t_i t_iᵀ / |f_i|` (`ν_i` the disk's
//! multiplier, `t_i` the tangent direction) to the objective. It converges in a few rounds
//! where Kelley's cutting planes (cuts added, no curvature) crawl, and no two tangents of a
//! rotor come closer than half the grid's spacing: near-parallel ones made the dual method
//! cycle. Every polytope contains `C`, so a polytope without solution proves that `C` has
//! none; the answer is certified on the objective itself: a solution of the polytope
//! program without the added curvature that lies in `C` is the cone program's optimum.
//! The starting polytope is built on each call's bounds, and every call starts from it.

use crate::active_set::{ActiveSet, ActiveSetStatus};
use crate::sets::{half_planes, thrust_cap, HalfPlane, RotorBounds, ThrustSet};
use crate::vehicle::Rotor;

/// Excess of a thrust over its disk's radius that counts as inside, relative to the largest
/// radius: well below the solver tolerance, yet ten times the active set's feasibility
/// tolerance, so that every cut added is violated there and moves the solution.
const CONE_TOLERANCE: f64 = 1e-10;
/// Tangents of the starting polytope per rotor, evenly spaced over `[−ε_max, ε_max]`.
const START_TANGENTS: usize = 17;
/// Re-solves per call before Clarabel takes over: the few commands near the edge of `C` whose
/// rotors leave and rejoin their disks from round to round settle within it (16 left more
/// of them to Clarabel and raised the control-loop stream's largest call).
const MAX_ROUNDS: u32 = 24;
/// Rows of one rotor's own cone set before its tangents: the wedge's two and the floor.
const LINEAR_ROWS: usize = 3;

/// The starting polytope of one rotor on its own limits: its wedge and floor (`planes`,
/// [`LINEAR_ROWS`] of them), then its grid of tangents of the disk.
pub(crate) fn outer_half_planes(rotor: &Rotor, planes: Vec<HalfPlane>) -> Vec<HalfPlane> {
    let own = RotorBounds::of(rotor);
    let mut rows = Vec::new();
    outer_rows(rotor, &own, &planes, &mut rows);
    rows
}

/// One rotor's tangents: `used` of them at tilts `first + k step` (`k < used`), from row
/// `row` on.
#[derive(Debug, Clone, Copy)]
struct Grid {
    row: usize,
    first: f64,
    step: f64,
    used: usize,
}

impl Grid {
    /// The row of the tangent nearest in angle to tilt `phi`.
    fn nearest(&self, phi: f64) -> usize {
        let k = if self.step > 0.0 {
            ((phi - self.first) / self.step).round()
        } else {
            0.0
        };
        let last = self.used.saturating_sub(1) as f64;
        // `as` saturates NaN to 0.
        self.row + k.clamp(0.0, last) as usize
    }
}

/// One rotor's starting polytope for a call's bounds `b` onto `rows`: `linear` (the wedge
/// and floor of [`half_planes_within`](crate::sets::half_planes_within)), then a grid of
/// [`START_TANGENTS`] tangents of the disk `k_f ω_hi²` evenly spaced over `[ε_lo, ε_hi]`
/// (fewer on a narrower interval, never closer than on the rotor's own, the rest parked;
/// one on a rotor that does not tilt). Returns the grid.
fn outer_rows(
    rotor: &Rotor,
    b: &RotorBounds,
    linear: &[HalfPlane],
    rows: &mut Vec<HalfPlane>,
) -> Grid {
    let radius = thrust_cap(rotor, b);
    let [lo, hi] = b.tilt;
    let (width, own) = (hi - lo, 2.0 * rotor.tilt_max);
    let room = if rotor.tilt_max > 0.0 {
        START_TANGENTS
    } else {
        1
    };
    let used = if width >= own {
        room
    } else {
        let spaced = ((room - 1) as f64 * width / own).floor();
        1 + if spaced.is_finite() && spaced > 0.0 {
            spaced as usize
        } else {
            0
        }
    }
    .min(room);
    let step = if used > 1 {
        width / (used - 1) as f64
    } else {
        0.0
    };
    let first = if used > 1 { lo } else { 0.5 * (lo + hi) };
    rows.extend_from_slice(linear);
    let row = rows.len();
    rows.extend((0..used).map(|k| {
        // A thrust of magnitude f at tilt φ is f (−sin φ, cos φ).
        let phi = first + k as f64 * step;
        ([-phi.sin(), phi.cos()], radius)
    }));
    rows.extend((used..room).map(|_| parked(radius)));
    Grid {
        row,
        first,
        step,
        used,
    }
}

/// A grid slot left unused by a narrow tilt interval: `f_z ≤ 4 T_max`, never reached (the
/// grid holds a tangent at the interval's middle).
fn parked(radius: f64) -> HalfPlane {
    ([0.0, 1.0], 4.0 * radius)
}

/// The active-set solver and, for the cone, its moving tangents.
#[derive(Debug, Clone)]
pub(crate) struct Polyhedral {
    solver: ActiveSet,
    cone: Option<Cuts>,
}

#[derive(Debug, Clone)]
struct Cuts {
    /// Each rotor's disk radius for the call, `k_f ω_hi²`.
    radius: Vec<f64>,
    /// Excess over a radius that counts as inside.
    slack: f64,
    /// Each rotor's grid, and the row of it turned off the grid, if any.
    grid: Vec<Grid>,
    turned: Vec<Option<usize>>,
    /// The rotor each row is a tangent of, if it is one.
    tangent_of: Vec<Option<usize>>,
    /// The objective's own `H` and `H⁻¹`, and room for them with the curvature added.
    hessian: Vec<f64>,
    hinv: Vec<f64>,
    curved_hessian: Vec<f64>,
    curved_hinv: Vec<f64>,
    column: Vec<f64>,
    /// Per rotor, the disk's multiplier `ν_i` at the last iterate, then the curvature
    /// `σ_i = ν_i / |f_i|` along the unit tangent `t_i`.
    multiplier: Vec<f64>,
    curvature: Vec<(f64, [f64; 2])>,
    /// Whether the solver holds the curved objective.
    curved: bool,
    /// The rows of the call's starting polytope.
    rows: Vec<HalfPlane>,
}

impl Cuts {
    /// `H + Σ σ_i t_i t_iᵀ` and its inverse by one Sherman–Morrison update per curved rotor
    /// (each term is rank one and positive, so every denominator exceeds 1).
    fn curve(&mut self) {
        let dim = self.column.len();
        self.curved_hessian.copy_from_slice(&self.hessian);
        self.curved_hinv.copy_from_slice(&self.hinv);
        for (i, &(sigma, t)) in self.curvature.iter().enumerate() {
            if sigma <= 0.0 {
                continue;
            }
            let (p, q) = (2 * i, 2 * i + 1);
            for (hrow, v) in self
                .curved_hinv
                .chunks_exact(dim)
                .zip(self.column.iter_mut())
            {
                *v = at(hrow, p) * t[0] + at(hrow, q) * t[1];
            }
            let tv = t[0] * at(&self.column, p) + t[1] * at(&self.column, q);
            let factor = sigma / (1.0 + sigma * tv);
            for (hrow, vr) in self.curved_hinv.chunks_exact_mut(dim).zip(&self.column) {
                for (h, vc) in hrow.iter_mut().zip(&self.column) {
                    *h -= factor * vr * vc;
                }
            }
            for (a, ta) in [(p, t[0]), (q, t[1])] {
                for (b, tb) in [(p, t[0]), (q, t[1])] {
                    if let Some(h) = self.curved_hessian.get_mut(a * dim + b) {
                        *h += sigma * ta * tb;
                    }
                }
            }
        }
    }

    /// Turns rotor `i`'s grid tangent nearest to `direction` (a unit thrust direction) to
    /// it, the one turned before back on the grid; false if a row cannot be set.
    fn turn(&mut self, solver: &mut ActiveSet, i: usize, direction: [f64; 2]) -> bool {
        let (Some(grid), Some(&radius)) = (self.grid.get(i), self.radius.get(i)) else {
            return false;
        };
        let row = grid.nearest((-direction[0]).atan2(direction[1]));
        let Some(turned) = self.turned.get_mut(i) else {
            return false;
        };
        if let Some(&(a, b)) = turned.filter(|&r| r != row).and_then(|r| self.rows.get(r)) {
            if let Some(r) = *turned {
                solver.set_row(r, a, b);
            }
        }
        *turned = Some(row);
        solver.set_row(row, direction, radius)
    }

    /// Without equalities, each disk's multiplier from the objective's gradient `g = H p + c`
    /// at `p`, `x` with every thrust outside its disk brought radially onto it:
    /// `ν_i = max(0, −d_i · g_i)`, `d_i = p_i / |p_i|`, for rotors on their disk. Unlike
    /// the polytope's multipliers, spread over the tangents of a vertex off the disk, it
    /// varies smoothly with the iterate on a nearly flat objective.
    fn radial_multipliers(&mut self, x: &[f64], c: &[f64]) {
        let dim = self.column.len();
        for (p, (i, &radius)) in self
            .column
            .chunks_exact_mut(2)
            .zip(self.radius.iter().enumerate())
        {
            let f = [at(x, 2 * i), at(x, 2 * i + 1)];
            let shrink = (radius / f[0].hypot(f[1])).min(1.0);
            p.copy_from_slice(&[f[0] * shrink, f[1] * shrink]);
        }
        for (i, (m, &radius)) in self.multiplier.iter_mut().zip(&self.radius).enumerate() {
            let (pi, pj) = (at(&self.column, 2 * i), at(&self.column, 2 * i + 1));
            let norm = pi.hypot(pj);
            *m = 0.0;
            if norm < radius - self.slack {
                continue;
            }
            let gradient = |j: usize| {
                let row = self.hessian.get(j * dim..(j + 1) * dim).unwrap_or(&[]);
                row.iter()
                    .zip(&self.column)
                    .map(|(h, p)| h * p)
                    .sum::<f64>()
                    + at(c, j)
            };
            let radial = (pi * gradient(2 * i) + pj * gradient(2 * i + 1)) / norm;
            *m = (-radial).max(0.0);
        }
    }
}

fn at(v: &[f64], i: usize) -> f64 {
    v.get(i).copied().unwrap_or(0.0)
}

impl Polyhedral {
    /// The polytope program's solver as it is.
    pub fn polytope(solver: ActiveSet) -> Self {
        Self { solver, cone: None }
    }

    /// The cone program's solver on `solver`, built on the rows of
    /// [`outer_half_planes`] of `rotors`.
    pub fn cone(mut solver: ActiveSet, rotors: &[Rotor]) -> Self {
        // A solve that cycles fails early: Clarabel takes over. (On the paper's vehicle the
        // rounds that succeed take at most 40 iterations; cycling took the whole 170.)
        solver.cap_iterations(u32::try_from(4 * 2 * rotors.len() + 8).unwrap_or(u32::MAX));
        let mut rows = Vec::new();
        let mut tangent_of = Vec::new();
        let mut grid = Vec::with_capacity(rotors.len());
        for (i, rotor) in rotors.iter().enumerate() {
            let own = RotorBounds::of(rotor);
            let start = rows.len();
            grid.push(outer_rows(
                rotor,
                &own,
                &half_planes(rotor, ThrustSet::Soc),
                &mut rows,
            ));
            tangent_of.extend((start..rows.len()).map(|k| (k - start >= LINEAR_ROWS).then_some(i)));
        }
        let (hessian, hinv) = solver.hessian();
        let (hessian, hinv) = (hessian.to_vec(), hinv.to_vec());
        let n = rotors.len();
        let cone = Cuts {
            radius: rotors.iter().map(Rotor::thrust_max).collect(),
            slack: CONE_TOLERANCE * rotors.iter().map(Rotor::thrust_max).fold(1.0, f64::max),
            grid,
            turned: vec![None; n],
            tangent_of,
            curved_hessian: hessian.clone(),
            curved_hinv: hinv.clone(),
            column: vec![0.0; 2 * n],
            hessian,
            hinv,
            multiplier: vec![0.0; n],
            curvature: vec![(0.0, [0.0; 2]); n],
            curved: false,
            rows,
        };
        Self {
            solver,
            cone: Some(cone),
        }
    }

    /// A call's thrust set: every rotor's half-planes in order (`planes`, the linear ones
    /// for the cone) for `bounds` of `rotors`. The polytope's rows are rewritten; the cone's
    /// starting polytope and disks are rebuilt on the bounds.
    pub fn set_bounds(&mut self, planes: &[HalfPlane], rotors: &[Rotor], bounds: &[RotorBounds]) {
        let Some(cone) = self.cone.as_mut() else {
            self.solver.set_planes(planes);
            return;
        };
        cone.rows.clear();
        let rotors_planes = rotors.iter().zip(bounds).zip(planes.chunks(LINEAR_ROWS));
        for (grid, ((rotor, b), linear)) in cone.grid.iter_mut().zip(rotors_planes) {
            *grid = outer_rows(rotor, b, linear, &mut cone.rows);
        }
        cone.turned.iter_mut().for_each(|t| *t = None);
        for (radius, (rotor, b)) in cone.radius.iter_mut().zip(rotors.iter().zip(bounds)) {
            *radius = thrust_cap(rotor, b);
        }
        self.solver.set_planes(&cone.rows);
    }

    /// Solves with linear term `c` and equality right-hand side `e`; for the cone, `Failed`
    /// also when the rounds run out or a tangent cannot be set. The iterations of every
    /// round are summed.
    pub fn solve(&mut self, c: &[f64], e: &[f64]) -> (ActiveSetStatus, u32) {
        let Some(cone) = self.cone.as_mut() else {
            return self.solver.solve(c, e);
        };
        // Every call starts from the starting polytope: a round's optimum depends on its
        // polytope alone (the active set refactors canonically), so results do not depend
        // on the commands before.
        for row in cone.turned.iter_mut().filter_map(Option::take) {
            if let Some(&(a, b)) = cone.rows.get(row) {
                self.solver.set_row(row, a, b);
            }
        }
        cone.curvature.iter_mut().for_each(|k| k.0 = 0.0);
        let mut total = 0u32;
        for _ in 0..MAX_ROUNDS {
            let curved = cone.curvature.iter().any(|k| k.0 > 0.0);
            if curved {
                cone.curve();
                self.solver
                    .set_hessian(&cone.curved_hessian, &cone.curved_hinv);
            } else if cone.curved {
                self.solver.set_hessian(&cone.hessian, &cone.hinv);
            }
            cone.curved = curved;
            // The curvature's anchor is the last iterate, where `t_i ⟂ f_i`: the linear
            // term is unchanged.
            let (status, iterations) = self.solver.solve(c, e);
            total = total.saturating_add(iterations);
            if status != ActiveSetStatus::Optimal {
                return (status, total);
            }
            if e.is_empty() {
                cone.radial_multipliers(self.solver.x(), c);
            } else {
                cone.multiplier.iter_mut().for_each(|m| *m = 0.0);
                for (k, l) in self.solver.active_rows() {
                    if let Some(Some(i)) = cone.tangent_of.get(k) {
                        if let Some(m) = cone.multiplier.get_mut(*i) {
                            *m += l;
                        }
                    }
                }
            }
            let mut outside = false;
            for i in 0..cone.radius.len() {
                let radius = at(&cone.radius, i);
                let x = self.solver.x();
                let f = [at(x, 2 * i), at(x, 2 * i + 1)];
                let norm = f[0].hypot(f[1]);
                let sigma = at(&cone.multiplier, i) / norm;
                let direction = [f[0] / norm, f[1] / norm];
                if let Some(k) = cone.curvature.get_mut(i) {
                    *k = if sigma.is_finite() && sigma > 0.0 {
                        (sigma, [-direction[1], direction[0]])
                    } else {
                        (0.0, [0.0; 2])
                    };
                }
                let out = norm > radius + cone.slack;
                outside |= out;
                // The linearisation of |g| − T at f, |f| + f·(g − f)/|f| − T ≤ 0, is d·g ≤ T;
                // on the disk after a curved round it moves there too, for the check.
                if (out || (curved && sigma > 0.0)) && !cone.turn(&mut self.solver, i, direction) {
                    return (ActiveSetStatus::Failed, total);
                }
            }
            if !outside {
                if !curved {
                    return (ActiveSetStatus::Optimal, total);
                }
                // In C on the curved objective: once more on the program's own.
                cone.curvature.iter_mut().for_each(|k| k.0 = 0.0);
            }
        }
        (ActiveSetStatus::Failed, total)
    }

    /// The last iterate: the optimum after [`ActiveSetStatus::Optimal`].
    pub fn x(&self) -> &[f64] {
        self.solver.x()
    }
}

#[cfg(test)]
#[allow(clippy::indexing_slicing, clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::sets::{half_planes, ThrustSet};
    use crate::vehicle::TiltRotorVehicle;

    /// min |f − t|² over one rotor's cone set, `t` outside the disk inside the wedge: the
    /// radial projection `T_max t / |t|`, reached by cuts from the outer polytope.
    #[test]
    fn projects_onto_the_disk() {
        let vehicle = TiltRotorVehicle::regular(4, 0.25, 2.5e-5, 5e-7, 100.0, 500.0, 1.0).unwrap();
        let rotor = vehicle.rotors()[0].clone();
        let radius = rotor.thrust_max();
        let planes = vec![outer_half_planes(
            &rotor,
            half_planes(&rotor, ThrustSet::Soc),
        )];
        let eye = vec![2.0, 0.0, 0.0, 2.0];
        let solver = ActiveSet::new(
            eye.clone(),
            vec![0.5, 0.0, 0.0, 0.5],
            vec![],
            &planes,
            radius,
        );
        let mut cone = Polyhedral::cone(solver, &[rotor]);
        for tilt in [0.05f64, -0.3, 0.7] {
            let t = [-2.0 * radius * tilt.sin(), 2.0 * radius * tilt.cos()];
            let (status, _) = cone.solve(&[-2.0 * t[0], -2.0 * t[1]], &[]);
            assert_eq!(status, ActiveSetStatus::Optimal);
            // In the disk to the slack, at the optimal cost (|t| − T)² to 1e-9: the cost is
            // flat along the circle at the optimum, so the point itself is closer than
            // √(2 slack / T) in angle only.
            let x = cone.x();
            assert!(
                x[0].hypot(x[1]) <= radius * (1.0 + 2.0 * CONE_TOLERANCE),
                "{x:?}"
            );
            let cost = (x[0] - t[0]).powi(2) + (x[1] - t[1]).powi(2);
            assert!(
                (cost - radius * radius).abs() <= 1e-9 * radius * radius,
                "{x:?}"
            );
            assert!(((-x[0]).atan2(x[1]) - tilt).abs() < 2e-5, "{x:?}");
        }
        // Inside the disk: the unconstrained minimiser itself, no cut needed.
        let (status, _) = cone.solve(&[0.0, -radius], &[]);
        assert_eq!(status, ActiveSetStatus::Optimal);
        assert!((cone.x()[1] - radius / 2.0).abs() < 1e-12 * radius);
        assert!(cone.x()[0].abs() < 1e-12 * radius);
    }

    /// On any tilt interval a rotor's block keeps its size; its tangents touch the call's
    /// disk inside the interval, no two closer than on the rotor's own grid; the nearest
    /// tangent to a tilt is the grid's nearest.
    #[test]
    fn grids_on_narrow_intervals() {
        let vehicle = TiltRotorVehicle::regular(4, 0.25, 2.5e-5, 5e-7, 100.0, 500.0, 1.0).unwrap();
        let rotor = vehicle.rotors()[0].clone();
        let own = RotorBounds::of(&rotor);
        let linear = half_planes(&rotor, ThrustSet::Soc);
        let own_step = 2.0 * rotor.tilt_max / (START_TANGENTS - 1) as f64;
        for (lo, hi) in [
            (-1.0, 1.0),
            (-0.3, 0.5),
            (0.2, 0.2 + 1e-9),
            (0.4, 0.4),
            (-0.1, 0.05),
        ] {
            let b = RotorBounds {
                speed: [150.0, 400.0],
                tilt: [lo * rotor.tilt_max, hi * rotor.tilt_max],
            };
            let mut rows = Vec::new();
            let grid = outer_rows(&rotor, &b, &linear, &mut rows);
            assert_eq!(rows.len(), LINEAR_ROWS + START_TANGENTS);
            assert!(grid.used >= 1 && grid.used <= START_TANGENTS);
            let cap = thrust_cap(&rotor, &b);
            let tilts: Vec<f64> = rows[grid.row..grid.row + grid.used]
                .iter()
                .map(|&(a, r)| {
                    assert!((a[0].hypot(a[1]) - 1.0).abs() < 1e-15 && r == cap);
                    (-a[0]).atan2(a[1])
                })
                .collect();
            for t in &tilts {
                assert!(*t >= b.tilt[0] - 1e-15 && *t <= b.tilt[1] + 1e-15, "{t}");
            }
            for pair in tilts.windows(2) {
                assert!(pair[1] - pair[0] >= own_step * (1.0 - 1e-12), "{tilts:?}");
            }
            for k in 0..=100 {
                let phi = b.tilt[0] - 0.1 + (b.tilt[1] - b.tilt[0] + 0.2) * k as f64 / 100.0;
                let best = (0..grid.used)
                    .min_by(|&i, &j| (tilts[i] - phi).abs().total_cmp(&(tilts[j] - phi).abs()))
                    .unwrap();
                let got = grid.nearest(phi) - grid.row;
                assert!(
                    (tilts[got] - phi).abs() <= (tilts[best] - phi).abs() + 1e-12,
                    "{phi}: {got} against {best}"
                );
            }
        }
        // The rotor's own interval gives the construction's rows.
        let mut rows = Vec::new();
        outer_rows(&rotor, &own, &linear, &mut rows);
        assert_eq!(rows, outer_half_planes(&rotor, linear));
    }
}
