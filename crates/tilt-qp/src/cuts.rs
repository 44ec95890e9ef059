//! The exact cone's programs on the active-set solver, by outer approximation (Kelley's
//! cutting planes, *The cutting-plane method for solving convex programs*, J. SIAM 8(4),
//! 1960): each `C_i` (wedge, floor and the disk `|f_i| ≤ T_max`) is replaced by a polytope
//! that contains it, the wedge and floor with tangents of the disk; while a rotor's thrust
//! leaves its disk, the tangent at the radial projection of that thrust (the disk's
//! supporting line there) is added and the program re-solved from the last working set.
//! Each polytope contains `C`, so a solution that lies in `C` is the cone program's
//! optimum, and a polytope without solution proves that `C` has none.

use crate::active_set::{ActiveSet, ActiveSetStatus};
use crate::sets::HalfPlane;
use crate::vehicle::Rotor;

/// Excess of a thrust over its disk's radius that counts as inside, relative to the largest
/// radius: well below the solver tolerance, yet ten times the active set's feasibility
/// tolerance, so that every cut added is violated there and moves the solution.
const CONE_TOLERANCE: f64 = 1e-10;
/// Tangents of the starting polytope per rotor, evenly spaced over `[−ε_max, ε_max]`.
const START_TANGENTS: usize = 17;
/// Re-solves per call before Clarabel takes over.
const MAX_ROUNDS: u32 = 24;

/// The starting polytope of one rotor: its wedge and floor, then tangents of the disk.
pub(crate) fn outer_half_planes(rotor: &Rotor, mut planes: Vec<HalfPlane>) -> Vec<HalfPlane> {
    let radius = rotor.thrust_max();
    let tangents = if rotor.tilt_max > 0.0 {
        START_TANGENTS
    } else {
        1
    };
    let step = 2.0 * rotor.tilt_max / (tangents.max(2) - 1) as f64;
    planes.extend((0..tangents).map(|k| {
        // A thrust of magnitude f at tilt φ is f (−sin φ, cos φ).
        let phi = -rotor.tilt_max + k as f64 * step;
        ([-phi.sin(), phi.cos()], radius)
    }));
    planes
}

/// The active-set solver and, for the cone, its cuts.
#[derive(Debug, Clone)]
pub(crate) struct Polyhedral {
    solver: ActiveSet,
    cone: Option<Cuts>,
}

#[derive(Debug, Clone)]
struct Cuts {
    /// Each rotor's disk radius `T_max`.
    radius: Vec<f64>,
    /// Excess over a radius that counts as inside.
    slack: f64,
    /// Rows of the starting polytope; the cuts follow them.
    base: usize,
    /// Cuts kept over calls: beyond this many, those outside the working set are dropped
    /// at the start of a call.
    keep: usize,
    /// Whether the call's bounds are narrower than the vehicle's: the cuts and the starting
    /// polytope are the vehicle's own disks and wedges, so Clarabel solves such calls.
    standing_aside: bool,
}

impl Polyhedral {
    /// The polytope program's solver as it is.
    pub fn polytope(solver: ActiveSet) -> Self {
        Self { solver, cone: None }
    }

    /// The cone program's solver on `solver`, built on the rows of
    /// [`outer_half_planes`] of `rotors`.
    pub fn cone(mut solver: ActiveSet, rotors: &[Rotor]) -> Self {
        let n = rotors.len();
        // A call adds at most n cuts a round; kept cuts are at most 4n.
        solver.reserve_rows(4 * n + n * MAX_ROUNDS as usize);
        let cone = Cuts {
            radius: rotors.iter().map(Rotor::thrust_max).collect(),
            slack: CONE_TOLERANCE * rotors.iter().map(Rotor::thrust_max).fold(1.0, f64::max),
            base: solver.row_count(),
            keep: 4 * n,
            standing_aside: false,
        };
        Self {
            solver,
            cone: Some(cone),
        }
    }

    /// A call's thrust set, every rotor's half-planes in order: the polytope's rows are
    /// rewritten; the cone's cuts stand aside unless the bounds are the vehicle's `own`.
    pub fn set_planes(&mut self, planes: &[HalfPlane], own: bool) {
        match self.cone.as_mut() {
            None => self.solver.set_planes(planes),
            Some(cone) => cone.standing_aside = !own,
        }
    }

    /// Solves with linear term `c` and equality right-hand side `e`; for the cone,
    /// `Failed` also when the rounds or the room for cuts run out, or when its cuts stand
    /// aside. The iterations of every round are summed.
    pub fn solve(&mut self, c: &[f64], e: &[f64]) -> (ActiveSetStatus, u32) {
        let Some((base, keep, aside)) = self
            .cone
            .as_ref()
            .map(|cone| (cone.base, cone.keep, cone.standing_aside))
        else {
            return self.solver.solve(c, e);
        };
        if aside {
            return (ActiveSetStatus::Failed, 0);
        }
        if self.solver.row_count() > base + keep {
            self.solver.drop_inactive_rows(base);
        }
        let mut total = 0u32;
        for _ in 0..MAX_ROUNDS {
            let (status, iterations) = self.solver.solve(c, e);
            total = total.saturating_add(iterations);
            if status != ActiveSetStatus::Optimal {
                return (status, total);
            }
            match self.add_cuts() {
                Some(0) => return (ActiveSetStatus::Optimal, total),
                Some(_) => {}
                None => break,
            }
        }
        (ActiveSetStatus::Failed, total)
    }

    /// The tangent cut at the radial projection of every thrust outside its disk: how many,
    /// or `None` if the room for cuts ran out.
    fn add_cuts(&mut self) -> Option<usize> {
        let cone = self.cone.as_ref()?;
        let mut added = 0;
        for (rotor, &radius) in cone.radius.iter().enumerate() {
            let x = self.solver.x();
            let (fy, fz) = (
                x.get(2 * rotor).copied().unwrap_or(0.0),
                x.get(2 * rotor + 1).copied().unwrap_or(0.0),
            );
            let norm = fy.hypot(fz);
            if norm > radius + cone.slack {
                if !self.solver.push_row(rotor, [fy / norm, fz / norm], radius) {
                    return None;
                }
                added += 1;
            }
        }
        Some(added)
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
}
