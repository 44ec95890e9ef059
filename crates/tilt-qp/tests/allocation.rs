//! The vehicle model and the allocators on the paper's hexacopter and other layouts.

use proptest::prelude::*;
use tilt_qp::{
    Rotor, ThrustSet, TiltAllocate, TiltAllocation, TiltAllocator, TiltError, TiltPseudoInverse,
    TiltRelaxed, TiltRotorVehicle, TiltSettings, TiltStatus,
};

fn paper() -> TiltRotorVehicle {
    TiltRotorVehicle::nery_bezerra_santos().unwrap()
}

/// A thrust vector inside every rotor's convex set `C_i` with `facets` chords (`usize::MAX`
/// for the cone), from unit-interval draws.
fn inside(vehicle: &TiltRotorVehicle, draws: &[(f64, f64)], facets: usize) -> Vec<f64> {
    vehicle
        .rotors()
        .iter()
        .zip(draws)
        .flat_map(|(r, &(a, b))| {
            let tilt = (2.0 * a - 1.0) * r.tilt_max;
            // Magnitudes from f_z = f_min up to the chords' distance from the origin.
            let f_lo = r.thrust_min() / tilt.cos();
            let f_hi = r.thrust_max() * (r.tilt_max / facets as f64).cos();
            let f = f_lo + b * (f_hi - f_lo).max(0.0);
            [-f * tilt.sin(), f * tilt.cos()]
        })
        .collect()
}

#[test]
fn gamma_matches_hand_derivation() {
    let (arm, kf, kt) = (0.3, 2e-5, 4e-7);
    let v = TiltRotorVehicle::regular(4, arm, kf, kt, 100.0, 500.0, 1.0).unwrap();
    let g = v.effectiveness();
    let k = kt / kf;
    // Rotor 1 on +x: x_r = -x_b, z_r = z_b, y_r = -y_b; spin +1.
    let fy: Vec<f64> = (0..6).map(|r| g[(r, 0)]).collect();
    let fz: Vec<f64> = (0..6).map(|r| g[(r, 1)]).collect();
    let expect_fy = [0.0, -1.0, 0.0, 0.0, -k, -arm];
    let expect_fz = [0.0, 0.0, 1.0, 0.0, -arm, k];
    for r in 0..6 {
        assert!((fy[r] - expect_fy[r]).abs() < 1e-15, "f_y column {fy:?}");
        assert!((fz[r] - expect_fz[r]).abs() < 1e-15, "f_z column {fz:?}");
    }
    // Rotor 2 on +y, spin -1: x_r = -y_b, y_r = z × x_r = +x_b.
    let expect_fy2 = [1.0, 0.0, 0.0, -k, 0.0, -arm];
    let expect_fz2 = [0.0, 0.0, 1.0, arm, 0.0, -k];
    for r in 0..6 {
        assert!((g[(r, 2)] - expect_fy2[r]).abs() < 1e-15);
        assert!((g[(r, 3)] - expect_fz2[r]).abs() < 1e-15);
    }
    // A tilted thrust: F = f (−sin ε y_r + cos ε z_r), τ = p × F + spin k F.
    for tilt in [0.0, 0.4, -0.9] {
        let f = 3.0;
        let mut x = vec![0.0; 8];
        x[0] = -f * f64::sin(tilt);
        x[1] = f * f64::cos(tilt);
        let w = v.wrench(&x);
        let force = [0.0, f * f64::sin(tilt), f * f64::cos(tilt)];
        let torque = [
            k * force[0],
            -arm * force[2] + k * force[1],
            arm * force[1] + k * force[2],
        ];
        for r in 0..3 {
            assert!(
                (w[r] - force[r]).abs() < 1e-14 && (w[r + 3] - torque[r]).abs() < 1e-14,
                "{w:?}"
            );
        }
    }
}

#[test]
fn rank_and_parameters_are_checked() {
    assert!(matches!(
        TiltRotorVehicle::regular(2, 0.25, 2.5e-5, 5e-7, 100.0, 500.0, 1.0),
        Err(TiltError::RankDeficient { .. })
    ));
    // Without tilt a planar layout cannot push sideways.
    assert!(matches!(
        TiltRotorVehicle::regular(6, 0.25, 2.5e-5, 5e-7, 100.0, 500.0, 0.0).map(|_| ()),
        Ok(())
    ));
    assert!(TiltRotorVehicle::regular(6, f64::NAN, 2.5e-5, 5e-7, 100.0, 500.0, 1.0).is_err());
    assert!(TiltRotorVehicle::regular(6, 0.25, 2.5e-5, 5e-7, 600.0, 500.0, 1.0).is_err());
    assert!(TiltRotorVehicle::regular(6, 0.25, 2.5e-5, 5e-7, 100.0, 500.0, 1.6).is_err());
    let mut rotor = paper().rotors()[0].clone();
    rotor.orientation[0][0] = 2.0;
    assert!(TiltRotorVehicle::new(vec![rotor; 6]).is_err());
    let bad = TiltSettings::default().with_thrust_set(ThrustSet::Polytope { facets: 0 });
    assert!(TiltAllocator::new(paper(), bad).is_err());
    assert!(TiltAllocator::new(
        paper(),
        TiltSettings::default().with_rotor_weights(vec![1.0; 5])
    )
    .is_err());
    let mut qp = TiltAllocator::new(paper(), TiltSettings::default()).unwrap();
    assert!(matches!(
        qp.allocate(&[0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0]),
        Err(TiltError::NonFiniteInput { component: 1, .. })
    ));
}

/// The property of `producible_commands_are_solved`: the wrench of a thrust vector inside
/// `C` (from `draws`) is solved exactly, within every bound; `Err` says how it failed.
fn producible_is_solved(draws: &[(f64, f64)], set: ThrustSet) -> Result<(), String> {
    let vehicle = paper();
    let facets = match set {
        ThrustSet::Polytope { facets } => facets,
        ThrustSet::Soc => usize::MAX,
    };
    let u = vehicle.wrench(&inside(&vehicle, draws, facets));
    let mut qp = TiltAllocator::new(vehicle, TiltSettings::default().with_thrust_set(set)).unwrap();
    let r = qp.allocate(&u).unwrap();
    if (r.status, r.violations) != (TiltStatus::Solved, 0) {
        return Err(format!("{:?} with {} violations", r.status, r.violations));
    }
    let scale = u.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    if r.achieved
        .iter()
        .zip(&u)
        .any(|(a, b)| (a - b).abs() > 1e-7 * scale)
    {
        return Err(format!("{:?} vs {:?}", r.achieved, u));
    }
    Ok(())
}

/// The case proptest once recorded in `allocation.proptest-regressions` (a file it never
/// replayed: the deterministic config writes and reads none): five rotors at the corner of
/// a one-chord polytope (full tilt, least thrust), one inside.
#[test]
fn regression_corner_rotors_on_a_one_chord_polytope_are_solved() {
    let draws = [
        (0.0, 0.0),
        (0.0, 0.0),
        (0.0, 0.0),
        (0.0, 0.0),
        (0.5653242906715875, 0.48957952656991904),
        (0.0, 0.0),
    ];
    assert_eq!(
        producible_is_solved(&draws, ThrustSet::Polytope { facets: 1 }),
        Ok(())
    );
}

fn sets() -> impl Strategy<Value = ThrustSet> {
    prop_oneof![
        Just(ThrustSet::Soc),
        (1usize..32).prop_map(|facets| ThrustSet::Polytope { facets })
    ]
}

/// A fixed seed, so every run tests the same cases (CI stays deterministic). No failure
/// file is written or read: a case that ever fails becomes a named test (`regression_…`).
fn deterministic(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        rng_seed: proptest::test_runner::RngSeed::Fixed(20231212),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(deterministic(300))]

    /// Producible commands are produced exactly, within every bound.
    #[test]
    fn producible_commands_are_solved(draws in prop::collection::vec((0.0..1.0f64, 0.0..1.0f64), 6), set in sets()) {
        prop_assert_eq!(producible_is_solved(&draws, set), Ok(()));
    }

    /// Any command, producible or not, gives speeds and tilts within bounds and a status.
    #[test]
    fn any_command_respects_bounds(u in prop::array::uniform6(prop_oneof![-50.0..50.0f64, -1e6..1e6f64, -1e-6..1e-6f64]), set in sets()) {
        let vehicle = paper();
        let mut allocators: Vec<Box<dyn TiltAllocate>> = vec![
            Box::new(TiltAllocator::new(vehicle.clone(), TiltSettings::default().with_thrust_set(set)).unwrap()),
            Box::new(TiltRelaxed::new(vehicle.clone(), TiltSettings::default().with_thrust_set(set)).unwrap()),
            Box::new(TiltPseudoInverse::new(vehicle.clone())),
        ];
        for a in allocators.iter_mut() {
            let r = a.allocate(&u).unwrap();
            for (rotor, (&w, &e)) in vehicle.rotors().iter().zip(r.omega.iter().zip(&r.tilt)) {
                prop_assert!(w >= rotor.omega_min && w <= rotor.omega_max);
                prop_assert!(e.abs() <= rotor.tilt_max);
            }
            prop_assert!(r.achieved.iter().all(|x| x.is_finite()));
        }
    }
}

#[test]
fn several_layouts_and_per_rotor_limits() {
    for n in [4, 6, 8] {
        let v = TiltRotorVehicle::regular(n, 0.25, 2.5e-5, 5e-7, 100.0, 500.0, 1.0).unwrap();
        let draws: Vec<(f64, f64)> = (0..n)
            .map(|i| ((i as f64 * 0.37) % 1.0, (i as f64 * 0.61) % 1.0))
            .collect();
        let u = v.wrench(&inside(&v, &draws, usize::MAX));
        let r = TiltAllocator::new(v, TiltSettings::default())
            .unwrap()
            .allocate(&u)
            .unwrap();
        assert_eq!(r.status, TiltStatus::Solved, "n = {n}");
    }
    // Irregular: five rotors at uneven azimuths and heights, each with its own limits.
    let rotors: Vec<Rotor> = [0.0f64, 1.1, 2.0, 3.5, 4.9]
        .iter()
        .enumerate()
        .map(|(i, &psi)| {
            let position = [0.2 * psi.cos(), 0.3 * psi.sin(), 0.02 * i as f64];
            Rotor {
                position,
                orientation: Rotor::radial_orientation(position).unwrap(),
                spin: if i % 2 == 0 { 1.0 } else { -1.0 },
                kf: 2e-5 + 1e-6 * i as f64,
                kt: 4e-7,
                omega_min: 80.0 + 10.0 * i as f64,
                omega_max: 450.0 + 20.0 * i as f64,
                tilt_max: 0.6 + 0.1 * i as f64,
            }
        })
        .collect();
    let v = TiltRotorVehicle::new(rotors).unwrap();
    let draws = [(0.2, 0.3), (0.7, 0.9), (0.5, 0.1), (0.9, 0.5), (0.1, 0.6)];
    let u = v.wrench(&inside(&v, &draws, usize::MAX));
    let r = TiltAllocator::new(v.clone(), TiltSettings::default())
        .unwrap()
        .allocate(&u)
        .unwrap();
    assert_eq!(r.status, TiltStatus::Solved);
    for (rotor, w) in v.rotors().iter().zip(&r.omega) {
        assert!(*w >= rotor.omega_min && *w <= rotor.omega_max);
    }
}

#[test]
fn unproducible_command_saturates_and_the_pseudo_inverse_violates() {
    let vehicle = paper();
    let u = [0.0, 0.0, 200.0, 0.0, 0.0, 0.0]; // far beyond 6 k_f ω_max² = 37.5 N
    let r = TiltAllocator::new(vehicle.clone(), TiltSettings::default())
        .unwrap()
        .allocate(&u)
        .unwrap();
    assert_eq!(r.status, TiltStatus::Saturated);
    assert!(
        r.achieved[2] > 37.0 && r.achieved[2] <= 37.5 + 1e-9,
        "{:?}",
        r.achieved
    );
    let p = TiltPseudoInverse::new(vehicle).allocate(&u).unwrap();
    assert_eq!(p.status, TiltStatus::Saturated);
    assert!(p.violations >= 6);
}

#[test]
fn smoothing_pulls_towards_the_previous_solution() {
    let vehicle = paper();
    let hover = [0.0, 0.0, 0.5 * 9.81, 0.0, 0.0, 0.0];
    let push = [1.0, 0.0, 0.5 * 9.81, 0.0, 0.0, 0.0];
    let mut plain = TiltAllocator::new(vehicle.clone(), TiltSettings::default()).unwrap();
    let mut smooth =
        TiltAllocator::new(vehicle, TiltSettings::default().with_smoothing(10.0)).unwrap();
    let start = smooth.allocate(&hover).unwrap();
    let (a, b) = (
        plain.allocate(&push).unwrap(),
        smooth.allocate(&push).unwrap(),
    );
    assert_eq!(b.status, TiltStatus::Solved);
    let dist = |r: &tilt_qp::TiltAllocation| {
        r.thrust
            .iter()
            .zip(&start.thrust)
            .map(|(x, y)| (x[0] - y[0]).powi(2) + (x[1] - y[1]).powi(2))
            .sum::<f64>()
    };
    assert!(dist(&b) <= dist(&a) + 1e-12, "{} > {}", dist(&b), dist(&a));
}

/// The closed-form shortcut returns the program's optimum whenever it is taken: the same
/// point and cost as the interior-point solution to the accuracy the latter reaches in `x`
/// (about the square root of its 1e-8 gap tolerance).
#[test]
fn shortcut_equals_the_program() {
    let vehicle = paper();
    let mut taken = 0;
    for (smoothing, weights) in [(0.0, vec![]), (2.0, vec![1.0, 2.0, 1.0, 3.0, 1.0, 1.0])] {
        let settings = TiltSettings::default()
            .with_smoothing(smoothing)
            .with_rotor_weights(weights);
        let mut fast = TiltAllocator::new(vehicle.clone(), settings.clone()).unwrap();
        let mut slow = TiltAllocator::new(
            vehicle.clone(),
            TiltSettings {
                shortcut: false,
                ..settings
            },
        )
        .unwrap();
        for k in 0..200 {
            let draws: Vec<(f64, f64)> = (0..6)
                .map(|i| {
                    (
                        ((k * 7 + i * 3) % 17) as f64 / 17.0,
                        ((k * 5 + i) % 13) as f64 / 13.0,
                    )
                })
                .collect();
            let u = vehicle.wrench(&inside(&vehicle, &draws, usize::MAX));
            let (a, b) = (fast.allocate(&u).unwrap(), slow.allocate(&u).unwrap());
            assert_eq!(a.status, b.status);
            taken += usize::from(a.iterations == 0);
            for (x, y) in a.thrust.iter().flatten().zip(b.thrust.iter().flatten()) {
                assert!(
                    (x - y).abs() <= 1e-4 * (1.0 + y.abs()),
                    "{:?} vs {:?}",
                    a.thrust,
                    b.thrust
                );
            }
            // Exact in `Γ x = u`, where the interior point is only within its tolerance
            // (which also lets its cost dip below the true optimum's by ~1e-7).
            for (got, want) in a.achieved.iter().zip(&u) {
                assert!((got - want).abs() <= 1e-9 * (1.0 + want.abs()));
            }
            assert!((a.cost - b.cost).abs() <= 1e-6 * (1.0 + b.cost.abs()));
        }
    }
    assert!(taken > 0, "the shortcut was never taken");
}

/// Commands up to `f64::MAX` saturate with finite results within every bound, and a finite
/// cost (±inf allowed only for the fallback's objective near `f64::MAX`, never NaN).
#[test]
fn huge_commands_saturate_with_finite_results() {
    let vehicle = paper();
    let big = f64::MAX;
    for u in [
        [1e300, 0.0, 0.0, 0.0, 0.0, 0.0],
        [big, -big, big, 1.0, big, 0.0],
        [1e20; 6],
        [0.0, 0.0, -1e30, 0.0, 0.0, 0.0],
    ] {
        let mut allocators: Vec<Box<dyn TiltAllocate>> = vec![
            Box::new(TiltAllocator::new(vehicle.clone(), TiltSettings::default()).unwrap()),
            Box::new(TiltRelaxed::new(vehicle.clone(), TiltSettings::default()).unwrap()),
            Box::new(TiltPseudoInverse::new(vehicle.clone())),
        ];
        for a in allocators.iter_mut() {
            let r = a.allocate(&u).unwrap();
            assert_eq!(r.status, TiltStatus::Saturated, "{u:?}");
            assert!(!r.cost.is_nan(), "{u:?}");
            assert!(r.achieved.iter().all(|x| x.is_finite()), "{u:?}");
            for (rotor, (&w, &e)) in vehicle.rotors().iter().zip(r.omega.iter().zip(&r.tilt)) {
                assert!(w >= rotor.omega_min && w <= rotor.omega_max && e.abs() <= rotor.tilt_max);
            }
        }
    }
}

/// A result of the wrong size is resized, never indexed out of bounds; absurd sizes are
/// capped before allocating.
#[test]
fn results_of_any_size_are_filled() {
    let mut qp = TiltAllocator::new(paper(), TiltSettings::default()).unwrap();
    for n in [0, 3, 9, usize::MAX] {
        let mut out = TiltAllocation::new(n);
        assert!(out.omega.len() <= tilt_qp::MAX_ROTORS);
        qp.allocate_into(&[0.0, 0.0, 4.9, 0.0, 0.0, 0.0], &mut out)
            .unwrap();
        assert_eq!(
            (out.omega.len(), out.tilt.len(), out.thrust.len()),
            (6, 6, 6)
        );
        assert_eq!(out.status, TiltStatus::Solved);
    }
}

#[test]
fn results_explain_which_limit_acted_and_reset_forgets() {
    let hover = [0.0, 0.0, 4.905, 0.0, 0.0, 0.0];
    let beyond = [0.0, 0.0, 200.0, 0.0, 0.0, 0.0];
    let settings = TiltSettings::default().with_smoothing(1.0);
    let mut qp = TiltAllocator::new(paper(), settings.clone()).unwrap();
    let r = qp.allocate(&hover).unwrap();
    assert!(!r.saturated && r.wrench_error < 1e-6);
    assert!(!r.speed_bound.iter().any(|&b| b) && !r.tilt_bound.iter().any(|&b| b));
    let r = qp.allocate(&beyond).unwrap();
    let flags = (
        r.thrust_limited,
        r.torque_limited,
        r.yaw_limited,
        r.saturated,
    );
    assert_eq!(flags, (true, false, false, true));
    assert!(r.speed_bound.iter().all(|&b| b));
    // |W (Γx − u)|: only f_z is missed, with weight 1.
    assert!((r.wrench_error - (200.0 - r.achieved[2])).abs() < 1e-9 * 200.0);
    qp.reset();
    let again = qp.allocate(&hover).unwrap();
    let fresh = TiltAllocator::new(paper(), settings)
        .unwrap()
        .allocate(&hover)
        .unwrap();
    assert_eq!(again, fresh);
}
