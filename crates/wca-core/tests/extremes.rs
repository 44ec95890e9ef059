//! Extreme vehicles and commands: a vehicle is refused at construction, or every command
//! gives finite speeds within its limits; and the cases proptest once shrank to.

use proptest::prelude::*;
use wca_core::{Allocator, Cca, Hexacopter, Wca, WcaMode};

fn deterministic(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        rng_seed: proptest::test_runner::RngSeed::Fixed(20261213),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// Magnitudes from subnormal to the largest float.
fn magnitude() -> impl Strategy<Value = f64> {
    prop_oneof![
        (-323.0..308.0f64).prop_map(|e| 10f64.powf(e)),
        Just(f64::MIN_POSITIVE),
        Just(5e-324),
        Just(f64::MAX),
    ]
}

fn wild() -> impl Strategy<Value = f64> {
    prop_oneof![
        -100.0..100.0f64,
        magnitude(),
        magnitude().prop_map(|x| -x),
        Just(0.0),
    ]
}

fn check(allocator: &impl Allocator, hexa: &Hexacopter, v: [f64; 4]) -> Result<(), TestCaseError> {
    let r = allocator.allocate(v).unwrap();
    for (w, w2) in r.omega.iter().zip(r.omega_sq) {
        prop_assert!(
            *w >= hexa.omega_min() && *w <= hexa.omega_max(),
            "ω = {:?} outside [{}, {}] for {v:?} on {hexa:?}",
            r.omega,
            hexa.omega_min(),
            hexa.omega_max()
        );
        prop_assert!(w2.is_finite());
    }
    prop_assert!(
        r.achieved.iter().chain(&r.weights).all(|x| x.is_finite()),
        "{r:?} for {v:?} on {hexa:?}"
    );
    Ok(())
}

proptest! {
    #![proptest_config(deterministic(3000))]

    /// Any parameters: refused, or WCA (any yaw reserve it accepts) and CCA give finite
    /// speeds within the limits for any finite command.
    #[test]
    fn extreme_vehicles_are_refused_or_well_behaved(
        mu in magnitude(), kappa in magnitude(), arm in magnitude(), omega_min in magnitude(),
        ratio in 1.0..1e6f64, reserve in 0.0..1.0f64, edge in any::<bool>(),
        commands in proptest::collection::vec([wild(), wild(), wild(), wild()], 8),
    ) {
        let Ok(hexa) = Hexacopter::new(mu, kappa, arm, omega_min, omega_min * ratio) else {
            return Ok(());
        };
        let mode = if edge { WcaMode::Edge } else { WcaMode::Interpolated };
        let wca = Wca::new(hexa, reserve * hexa.yaw_torque_max(), mode);
        for v in commands {
            check(&Cca::new(hexa), &hexa, v)?;
            if let Ok(wca) = &wca {
                check(wca, &hexa, v)?;
            }
        }
    }
}

/// The vehicles the hardening issue found giving `omega = inf` or NaN weights are refused,
/// each naming the derived quantity.
#[test]
fn vehicles_whose_derived_values_overflow_are_refused() {
    let table1 = Hexacopter::ducard_hua_2023();
    let (mu, kappa, arm) = (table1.mu(), table1.kappa(), table1.arm());
    let cases = [
        (Hexacopter::new(mu, kappa, arm, 1e155, 1e156), "omega_min²"),
        (Hexacopter::new(mu, kappa, arm, 1e-200, 800.0), "omega_min²"),
        (Hexacopter::new(5e-324, kappa, arm, 200.0, 800.0), "mu"),
    ];
    for (result, name) in cases {
        match result {
            Err(wca_core::AllocError::InvalidParameter { name: got, .. }) => assert_eq!(got, name),
            other => panic!("expected {name} to be refused, got {other:?}"),
        }
    }
}

/// Recorded by proptest (`wca_thrust_first_direction_kept`): a roll torque of f64::MAX with
/// a yaw request far beyond the reserve, at zero thrust. Thrust is clamped first (to T̄_min,
/// where α = 0 and no torque is reachable), yaw limited to the reserve, and the torque
/// is not reversed (the property's floor of 1e-12 N·m for the rounding of `A Ω`).
#[test]
fn largest_roll_torque_with_a_large_yaw_request() {
    let hexa = Hexacopter::ducard_hua_2023();
    let yaw_reserve = 0.407_502_465_759_507_05;
    let wca = Wca::new(hexa, yaw_reserve, WcaMode::Interpolated).unwrap();
    let v = [0.0, f64::MAX, 0.0, -60.759_714_429_141_59];
    let r = wca.allocate(v).unwrap();
    let env = *wca.envelope();
    assert!((r.achieved[0] - env.thrust_min()).abs() <= 1e-12 * env.thrust_min());
    assert!((r.achieved[3] + yaw_reserve).abs() <= 1e-12);
    let (l, m) = (r.achieved[1], r.achieved[2]);
    let tol = 1e-9 * l.abs().max(m.abs()) + 1e-12;
    assert!(l >= -tol && m.abs() <= tol, "{:?}", r.achieved);
    assert!(r.saturated);
    check(&wca, &hexa, v).unwrap();
}
