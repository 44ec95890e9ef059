//! The dual active-set path for polytope sets against Clarabel on the same programs.

mod common;

use common::{assert_reproduces, inside, relative, Draws};
use tilt_qp::{ThrustSet, TiltAllocate, TiltAllocator, TiltRotorVehicle, TiltSettings, TiltStatus};

/// Commands compared in all (spread over the vehicles and sets below); 600 in debug builds,
/// where Clarabel at a tight tolerance is ten times slower.
const COMMANDS: usize = if cfg!(debug_assertions) { 600 } else { 10_000 };

/// A random walk of thrusts inside `C` (so a smooth stream, as in a control loop); every
/// third command is scaled up by 1.2–3 so that most of those saturate. Both paths must
/// agree on the status and on the cost at the returned point to 1e-9, respect every bound,
/// and solve (reproducing `u`) every command built inside `C`.
#[test]
fn active_set_matches_clarabel_on_polytope_programs() {
    let mut rng = Draws(0x9E37_79B9_7F4A_7C15);
    let configs: Vec<(usize, usize, f64)> = [4usize, 6, 8, 12, 16]
        .iter()
        .flat_map(|&n| {
            [
                (n, 4, 0.0),
                (n, 8, 0.0),
                (n, if n <= 8 { 16 } else { 6 }, 0.3),
            ]
        })
        .collect();
    let per_config = COMMANDS / configs.len();
    let (mut saturated, mut total, mut worst) = (0, 0, 0.0f64);
    for &(n, facets, smoothing) in &configs {
        let vehicle = TiltRotorVehicle::regular(n, 0.25, 2.5e-5, 5e-7, 100.0, 500.0, 1.0).unwrap();
        let settings = TiltSettings {
            shortcut: false,
            ..TiltSettings::default()
                .with_thrust_set(ThrustSet::Polytope { facets })
                .with_smoothing(smoothing)
        };
        let mut fast = TiltAllocator::new(vehicle.clone(), settings.clone()).unwrap();
        let mut reference = TiltAllocator::new(
            vehicle.clone(),
            TiltSettings {
                active_set: false,
                tolerance: 1e-13,
                max_iter: 400,
                ..settings
            },
        )
        .unwrap();
        let mut draws: Vec<[f64; 2]> = (0..n).map(|_| [rng.unit(), rng.unit()]).collect();
        for k in 0..per_config {
            for d in draws.iter_mut() {
                for v in d.iter_mut() {
                    *v = (*v + 0.08 * (rng.unit() - 0.5)).clamp(0.0, 1.0);
                }
            }
            let mut u = vehicle.wrench(&inside(&vehicle, &draws, |e| (e / facets as f64).cos()));
            let producible = k % 3 != 0;
            if !producible {
                let gain = 1.2 + 1.8 * rng.unit();
                u.iter_mut().for_each(|x| *x *= gain);
            }
            let a = fast.allocate(&u).unwrap();
            let b = reference.allocate(&u).unwrap();
            let what = format!("n = {n}, facets = {facets}, λ = {smoothing}, command {k}: {u:?}");
            assert_eq!(a.status, b.status, "{what}");
            let quadratic: f64 = a.thrust.as_flattened().iter().map(|x| x * x).sum();
            let rel = relative(a.cost, b.cost, (1.0 + smoothing) * quadratic);
            worst = worst.max(rel);
            assert!(
                rel <= 1e-9,
                "{what}: cost {} against Clarabel's {} ({:?}, {} and {} iterations)",
                a.cost,
                b.cost,
                a.status,
                a.iterations,
                b.iterations
            );
            assert_eq!(a.violations, 0, "{what}");
            if producible {
                assert_eq!(a.status, TiltStatus::Solved, "{what}");
            }
            match a.status {
                TiltStatus::Solved => assert_reproduces(&a, &u, &what),
                TiltStatus::Saturated => saturated += 1,
                other => panic!("{what}: {other:?}"),
            }
            total += 1;
        }
    }
    println!("largest relative cost difference {worst:.2e}, {saturated} of {total} saturated");
    // The stream exercises both programs.
    assert!(
        saturated * 5 > total / 3 && saturated < total / 2,
        "{saturated} of {total} saturated"
    );
}

/// Commands ~1e8 beyond reach (from the Python suite's wild wrenches) once made the
/// fallback's active set claim infeasibility, or miss a bound, through rounding; they
/// saturate within every bound.
#[test]
fn huge_commands_saturate_on_polytopes() {
    let vehicle = TiltRotorVehicle::nery_bezerra_santos().unwrap();
    for facets in [1, 2, 4] {
        let settings = TiltSettings::default().with_thrust_set(ThrustSet::Polytope { facets });
        for u in [
            [-5.79e7, -6.33e8, -7.06e7, -3.12e8, -1.41e8, 6.16e8],
            [-3.09e8, 2.32e7, -5.24e8, 9.35e7, -5.22e8, -9.57e8],
            [-2.39e8, 2.38e8, -1.25e8, 7.93e8, 3.30e8, -1.29e9],
            [4.26e7, 8.70e7, 3.25e7, -1.56e7, -9.17e7, -1.35e7],
            [-4.11e7, 2.26e7, 3.22e7, 4.26e7, -7.21e7, -4.65e7],
        ] {
            let mut qp = TiltAllocator::new(vehicle.clone(), settings.clone()).unwrap();
            let r = qp.allocate(&u).unwrap();
            let what = format!("facets = {facets}, {u:?}");
            assert_eq!(
                (r.status, r.violations),
                (TiltStatus::Saturated, 0),
                "{what}"
            );
        }
    }
}
