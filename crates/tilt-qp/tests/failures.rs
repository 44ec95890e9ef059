//! Forced solver failures: every failure status keeps the previous command (within every
//! bound), reports a finite cost, and leaves the allocator working.

use tilt_qp::{
    TiltAllocate, TiltAllocation, TiltAllocator, TiltRelaxed, TiltRotorVehicle, TiltSettings,
    TiltStatus,
};

fn paper() -> TiltRotorVehicle {
    TiltRotorVehicle::nery_bezerra_santos().unwrap()
}

const HOVER: [f64; 6] = [0.0, 0.0, 4.9, 0.0, 0.0, 0.0];
/// Far beyond 6 k_f ω_max² = 37.5 N: only the fallback runs.
const BEYOND: [f64; 6] = [0.0, 0.0, 200.0, 0.0, 0.0, 0.0];

/// Every rotor at full tilt and least thrust: producible, but not by the closed form.
fn corner(vehicle: &TiltRotorVehicle) -> [f64; 6] {
    let x: Vec<f64> = vehicle
        .rotors()
        .iter()
        .flat_map(|r| {
            let f = r.thrust_min() / r.tilt_max.cos();
            [-f * r.tilt_max.sin(), f * r.tilt_max.cos()]
        })
        .collect();
    vehicle.wrench(&x)
}

/// What a failed solve must keep: speeds, tilts, thrusts and the wrench they make.
fn state(r: &TiltAllocation) -> (Vec<f64>, Vec<f64>, Vec<[f64; 2]>, [f64; 6]) {
    (
        r.omega.clone(),
        r.tilt.clone(),
        r.thrust.clone(),
        r.achieved,
    )
}

/// The fallback's objective `|W (Γ x − u)|² + ρ Σ w_i |f_i|² − |W u|²` at `r.thrust`,
/// without smoothing, computed independently of the crate.
fn fallback_objective(
    vehicle: &TiltRotorVehicle,
    settings: &TiltSettings,
    u: &[f64; 6],
    r: &TiltAllocation,
) -> f64 {
    let x = r.thrust.as_flattened();
    let residual: f64 = vehicle
        .wrench(x)
        .iter()
        .zip(u)
        .zip(&settings.wrench_weights)
        .map(|((a, u), w)| (w * (a - u)).powi(2) - (w * u).powi(2))
        .sum();
    residual + settings.regularization * x.iter().map(|v| v * v).sum::<f64>()
}

/// Settings that make every interior-point solve end with `status`. `NumericalError` is
/// forced by `λ = 1e300`: `P ≈ 2λ I` lies beyond what Clarabel's equilibration rescales, so
/// its steps break down at once (a gross failure, not a rounding accident). Clarabel alone
/// (`active_set: false`): the active set and the cone's cuts would solve these programs.
fn failing(status: TiltStatus) -> TiltSettings {
    let default = TiltSettings {
        active_set: false,
        ..TiltSettings::default()
    };
    match status {
        TiltStatus::MaxIterations => TiltSettings {
            max_iter: 1,
            ..default
        },
        TiltStatus::MaxTime => TiltSettings {
            time_limit: 1e-12,
            ..default
        },
        TiltStatus::NumericalError => default.with_smoothing(1e300),
        other => panic!("not a failure: {other:?}"),
    }
}

const FAILURES: [TiltStatus; 3] = [
    TiltStatus::MaxIterations,
    TiltStatus::MaxTime,
    TiltStatus::NumericalError,
];

/// The relaxed allocator fails on every command: it returns its start (upright at least
/// thrust) and keeps it, instead of an unconverged iterate.
#[test]
fn relaxed_failures_keep_the_previous_command() {
    let vehicle = paper();
    for expected in FAILURES {
        let settings = failing(expected);
        let mut relaxed = TiltRelaxed::new(vehicle.clone(), settings.clone()).unwrap();
        let first = relaxed.allocate(&HOVER).unwrap();
        assert_eq!(first.status, expected);
        for (rotor, (omega, tilt)) in vehicle
            .rotors()
            .iter()
            .zip(first.omega.iter().zip(&first.tilt))
        {
            assert_eq!((*omega, *tilt), (rotor.omega_min, 0.0), "{expected:?}");
        }
        for u in [BEYOND, corner(&vehicle), HOVER] {
            let next = relaxed.allocate(&u).unwrap();
            assert_eq!(next.status, expected);
            assert_eq!(state(&next), state(&first), "{expected:?}");
            assert!(!next.cost.is_nan(), "{expected:?}");
            if settings.smoothing == 0.0 {
                let want = fallback_objective(&vehicle, &settings, &u, &next);
                assert!(
                    (next.cost - want).abs() <= 1e-9 * (1.0 + want.abs()),
                    "{} vs {want}",
                    next.cost
                );
            }
        }
    }
}

/// The proposed allocator: the closed form solves hover without the solver; then a command
/// beyond reach (fallback only) and one that needs Problem 2 both fail and keep the hover
/// command; hover is solved again after.
#[test]
fn allocator_failures_keep_the_previous_command() {
    let vehicle = paper();
    for expected in FAILURES {
        let settings = failing(expected);
        let mut qp = TiltAllocator::new(vehicle.clone(), settings.clone()).unwrap();
        let hover = qp.allocate(&HOVER).unwrap();
        assert_eq!((hover.status, hover.iterations), (TiltStatus::Solved, 0));
        for u in [BEYOND, corner(&vehicle)] {
            let failed = qp.allocate(&u).unwrap();
            assert_eq!(failed.status, expected, "{u:?}");
            assert_eq!(state(&failed), state(&hover), "{expected:?}, {u:?}");
            assert!(!failed.cost.is_nan(), "{expected:?}");
            if settings.smoothing == 0.0 {
                let want = fallback_objective(&vehicle, &settings, &u, &failed);
                assert!(
                    (failed.cost - want).abs() <= 1e-9 * (1.0 + want.abs()),
                    "{} vs {want}",
                    failed.cost
                );
            }
        }
        let again = qp.allocate(&HOVER).unwrap();
        assert_eq!(again.status, TiltStatus::Solved);
        for (a, b) in again.achieved.iter().zip(&HOVER) {
            assert!((a - b).abs() < 1e-9, "{:?}", again.achieved);
        }
    }
}

/// Costs follow one definition per program: Problem 2's `xᵀ D x − 2λ x_prevᵀ x` at the
/// returned thrusts for producible commands, the fallback's for the others.
#[test]
fn the_cost_is_the_objective_of_the_program_that_ran() {
    let vehicle = paper();
    let settings = TiltSettings::default();
    for shortcut in [true, false] {
        let mut qp = TiltAllocator::new(
            vehicle.clone(),
            TiltSettings {
                shortcut,
                ..settings.clone()
            },
        )
        .unwrap();
        for u in [HOVER, corner(&vehicle)] {
            let r = qp.allocate(&u).unwrap();
            assert_eq!(r.status, TiltStatus::Solved);
            let want: f64 = r.thrust.as_flattened().iter().map(|x| x * x).sum();
            assert!(
                (r.cost - want).abs() <= 1e-12 * want,
                "{} vs {want}",
                r.cost
            );
        }
        let r = qp.allocate(&BEYOND).unwrap();
        assert_eq!(r.status, TiltStatus::Saturated);
        let want = fallback_objective(&vehicle, &settings, &BEYOND, &r);
        assert!(
            (r.cost - want).abs() <= 1e-9 * want.abs(),
            "{} vs {want}",
            r.cost
        );
    }
}
