//! The cone's programs (Problem 2 and the fallback) by moving tangents on the active-set
//! solver against Clarabel on the same programs.

mod common;

use common::{assert_reproduces, inside, relative, Draws};
use tilt_qp::{
    TiltAllocate, TiltAllocation, TiltAllocator, TiltRotorVehicle, TiltSettings, TiltStatus,
};

/// Commands compared in all (spread over the vehicles below); 200 in debug builds, where
/// Clarabel at a tight tolerance is ten times slower.
const COMMANDS: usize = if cfg!(debug_assertions) { 200 } else { 10_000 };

/// `settings` on the active set (the tangents) and on Clarabel alone.
fn with_and_without_active_set(
    vehicle: &TiltRotorVehicle,
    settings: TiltSettings,
) -> (TiltAllocator, TiltAllocator) {
    let alone = TiltSettings {
        active_set: false,
        ..settings.clone()
    };
    (
        TiltAllocator::new(vehicle.clone(), settings).unwrap(),
        TiltAllocator::new(vehicle.clone(), alone).unwrap(),
    )
}

/// A random walk of thrusts inside `C` (so a smooth stream, as in a control loop); every
/// third command is scaled up by 1.2–3 so that most of those saturate. Both paths must
/// agree on the status, the cut path's cost at the returned point must be Clarabel's or
/// lower, up to 1e-9, every bound respected and every command built inside `C` solved
/// (reproducing `u`).
#[test]
fn cone_cuts_match_clarabel_on_cone_programs() {
    let mut rng = Draws(0x9E37_79B9_7F4A_7C15);
    let configs: Vec<(usize, f64)> = [4usize, 6, 8, 12, 16]
        .iter()
        .flat_map(|&n| [(n, 0.0), (n, 0.3)])
        .collect();
    let per_config = COMMANDS / configs.len();
    let (mut saturated, mut total, mut worst, mut below) = (0, 0, 0.0f64, 0);
    for &(n, smoothing) in &configs {
        let vehicle = TiltRotorVehicle::regular(n, 0.25, 2.5e-5, 5e-7, 100.0, 500.0, 1.0).unwrap();
        // Clarabel solves any program the tangents give up on: at 1e-13 in both allocators,
        // so that only the tangent path's error is compared.
        let settings = TiltSettings {
            shortcut: false,
            tolerance: 1e-13,
            max_iter: 400,
            ..TiltSettings::default().with_smoothing(smoothing)
        };
        let (mut fast, mut reference) = with_and_without_active_set(&vehicle, settings);
        let mut draws: Vec<[f64; 2]> = (0..n).map(|_| [rng.unit(), rng.unit()]).collect();
        for k in 0..per_config {
            for d in draws.iter_mut() {
                for v in d.iter_mut() {
                    *v = (*v + 0.08 * (rng.unit() - 0.5)).clamp(0.0, 1.0);
                }
            }
            let mut u = vehicle.wrench(&inside(&vehicle, &draws, |_| 1.0));
            let producible = k % 3 != 0;
            if !producible {
                let gain = 1.2 + 1.8 * rng.unit();
                u.iter_mut().for_each(|x| *x *= gain);
            }
            // Each command from the upright previous command (the solvers' warm state carries
            // on): Clarabel's cone solves stop near 1e-9, and through the smoothing term its
            // error on one command would move the next one's optimum.
            let (mut a, mut b) = (TiltAllocation::new(n), TiltAllocation::new(n));
            fast.allocate_row_into(&u, &mut a).unwrap();
            reference.allocate_row_into(&u, &mut b).unwrap();
            let what = format!("n = {n}, λ = {smoothing}, command {k}: {u:?}");
            assert_eq!(a.status, b.status, "{what}");

            let quadratic: f64 = a.thrust.as_flattened().iter().map(|x| x * x).sum();
            // Both returned points lie in C (clipped to the true bounds), so neither cost is
            // below the optimum: the cut path may beat Clarabel (whose cone solves stop near
            // 1e-9 even when asked for 1e-13) but must not trail it by more than 1e-9.
            let rel = relative(a.cost, b.cost, (1.0 + smoothing) * quadratic);
            worst = worst.max(rel);
            if a.cost < b.cost {
                below += 1;
            }
            assert!(
                a.cost <= b.cost || rel <= 1e-9,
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
    println!(
        "largest relative cost difference {worst:.2e} ({below} below Clarabel's), \
         {saturated} of {total} saturated"
    );
    // The stream exercises both programs.
    assert!(
        saturated * 5 > total / 3 && saturated < total / 2,
        "{saturated} of {total} saturated"
    );
}

/// A rate-limited stream on the cone: each command's per-call bounds come from the previous
/// result through `rate_bounds`, so the starting polytope is rebuilt on every call and
/// most commands saturate (a speed or tilt step is cut short). Statuses agree with
/// Clarabel's, the cost at the returned point is Clarabel's or lower up to 1e-9, and no
/// bound is missed. Both allocators follow the cut path's results, so they see the same
/// bounds.
#[test]
fn cone_cuts_match_clarabel_on_rate_limited_streams() {
    let mut rng = Draws(0x5DEE_CE66_D1CE_4E5B);
    let (rate, tilt_rate, dt) = (2000.0, 4.0, 0.005);
    let rows = COMMANDS / 10;
    let mut saturated = 0;
    for n in [4usize, 6, 8] {
        let vehicle = TiltRotorVehicle::regular(n, 0.25, 2.5e-5, 5e-7, 100.0, 500.0, 1.0).unwrap();
        let settings = TiltSettings {
            tolerance: 1e-13,
            max_iter: 400,
            ..TiltSettings::default()
        };
        let (mut fast, mut reference) = with_and_without_active_set(&vehicle, settings);
        let limits = |f: fn(&tilt_qp::Rotor) -> [f64; 2], side: usize| -> Vec<f64> {
            vehicle.rotors().iter().map(|r| f(r)[side]).collect()
        };
        let speed_limits = |r: &tilt_qp::Rotor| [r.omega_min, r.omega_max];
        let tilt_limits = |r: &tilt_qp::Rotor| [-r.tilt_max, r.tilt_max];
        let mut draws: Vec<[f64; 2]> = (0..n).map(|_| [rng.unit(), rng.unit()]).collect();
        let mut previous = fast
            .allocate(&vehicle.wrench(&inside(&vehicle, &draws, |_| 1.0)))
            .unwrap();
        for k in 0..rows {
            for d in draws.iter_mut() {
                for v in d.iter_mut() {
                    *v = (*v + 0.3 * (rng.unit() - 0.5)).clamp(0.0, 1.0);
                }
            }
            let u = vehicle.wrench(&inside(&vehicle, &draws, |_| 1.0));
            let step = |x: &[f64], r: f64, f: fn(&tilt_qp::Rotor) -> [f64; 2]| {
                multirotor_alloc::rate_bounds(x, &vec![r; n], dt, &limits(f, 0), &limits(f, 1))
                    .unwrap()
            };
            let (speed, tilt) = (
                step(&previous.omega, rate, speed_limits),
                step(&previous.tilt, tilt_rate, tilt_limits),
            );
            let (s, t) = (speed.as_bounds(), tilt.as_bounds());
            let bounds: Vec<tilt_qp::RotorBounds> = (0..n)
                .map(|i| tilt_qp::RotorBounds {
                    speed: [s.lower[i], s.upper[i]],
                    tilt: [t.lower[i], t.upper[i]],
                })
                .collect();
            let a = fast.allocate_within(&u, Some(&bounds)).unwrap();
            let b = reference.allocate_within(&u, Some(&bounds)).unwrap();
            let what = format!("n = {n}, command {k}: {u:?}");
            assert_eq!(a.status, b.status, "{what}");
            let quadratic: f64 = a.thrust.as_flattened().iter().map(|x| x * x).sum();
            let rel = relative(a.cost, b.cost, quadratic);
            assert!(
                a.cost <= b.cost || rel <= 1e-9,
                "{what}: cost {} against Clarabel's {}",
                a.cost,
                b.cost
            );
            assert_eq!(a.violations, 0, "{what}");
            saturated += usize::from(a.status == TiltStatus::Saturated);
            previous = a;
        }
    }
    // The limits acted on most commands.
    assert!(saturated > rows, "{saturated} of {} saturated", 3 * rows);
}
