//! Property tests of the allocators on the Table 1 vehicle and on random vehicles.

use proptest::prelude::*;
use wca_core::{edge_weights, Allocator, Cca, Hexacopter, Wca, WcaMode, WeightedInverse};

const SQRT3: f64 = 1.732_050_807_568_877_2;

fn table1() -> Hexacopter {
    Hexacopter::ducard_hua_2023()
}

/// Commands from tiny to absurd, any sign, so every branch of the method is exercised.
fn wild() -> impl Strategy<Value = f64> {
    prop_oneof![
        -100.0..100.0f64,
        -1.0..1.0f64,
        (-300.0..300.0f64).prop_map(|x: f64| x.signum() * 10f64.powf(x.abs())),
        Just(0.0),
        Just(f64::MAX),
        Just(f64::MIN),
        Just(f64::MIN_POSITIVE),
    ]
}

fn command() -> impl Strategy<Value = [f64; 4]> {
    [wild(), wild(), wild(), wild()]
}

fn modes() -> impl Strategy<Value = WcaMode> {
    prop_oneof![Just(WcaMode::Interpolated), Just(WcaMode::Edge)]
}

fn rel_close(a: f64, b: f64, rel: f64, scale: f64) -> bool {
    (a - b).abs() <= rel * scale.max(1e-300)
}

/// A fixed seed, so every run tests the same cases (CI stays deterministic).
fn deterministic(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        rng_seed: proptest::test_runner::RngSeed::Fixed(20231212),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(deterministic(4000))]

    /// Eq. (20) is a right inverse of `A` for every admissible weight triple.
    #[test]
    fn weighted_inverse_is_a_right_inverse(a in 0.0..1.0f64, frac in 0.0..1.0f64, v in [-50.0..50.0f64, -5.0..5.0, -5.0..5.0, -1.0..1.0]) {
        let b = (1.0 - a) * frac;
        let inverse = WeightedInverse::new(&table1());
        let produced = inverse.wrench(&inverse.omega_sq([a, b, 1.0 - a - b], v));
        for i in 0..4 {
            prop_assert!((produced[i] - v[i]).abs() <= 1e-11 * (1.0 + v[i].abs()), "{produced:?} vs {v:?}");
        }
    }

    /// WCA keeps every rotor within its limits before any clipping, for any finite command.
    #[test]
    fn wca_respects_limits_before_clipping(v in command(), yaw_reserve in 0.0..0.5f64, mode in modes()) {
        let hexa = table1();
        let wca = Wca::new(hexa, yaw_reserve, mode).unwrap();
        let plan = wca.plan(v);
        let raw = WeightedInverse::new(&hexa).omega_sq(plan.weights, plan.command);
        let (lo, hi) = hexa.omega_sq_bounds();
        for x in raw {
            prop_assert!(x >= lo * (1.0 - 1e-12) && x <= hi * (1.0 + 1e-12), "Ω = {raw:?} for {v:?}");
        }
        let r = wca.allocate(v).unwrap();
        for w in r.omega {
            prop_assert!(w >= hexa.omega_min() && w <= hexa.omega_max());
        }
        prop_assert!(r.achieved.iter().all(|x| x.is_finite()));
    }

    /// Thrust comes first: the produced thrust is the clamped request; the torque direction
    /// is kept; yaw is limited to the reserve.
    #[test]
    fn wca_thrust_first_direction_kept(v in command(), yaw_reserve in 0.0..0.5f64, mode in modes()) {
        let hexa = table1();
        let wca = Wca::new(hexa, yaw_reserve, mode).unwrap();
        let env = *wca.envelope();
        let r = wca.allocate(v).unwrap();
        let thrust = v[0].clamp(env.thrust_min(), env.thrust_max());
        prop_assert!(rel_close(r.achieved[0], thrust, 1e-12, thrust));
        prop_assert!((r.achieved[3] - v[3].clamp(-yaw_reserve, yaw_reserve)).abs() <= 1e-12);
        let (l, m) = (r.achieved[1], r.achieved[2]);
        let scale = v[1].abs().max(v[2].abs());
        if scale > 0.0 {
            let (ul, um) = (v[1] / scale, v[2] / scale);
            // Relative to the torque produced, with a floor for the rounding of `A Ω`.
            let tol = 1e-9 * l.abs().max(m.abs()) + 1e-12;
            prop_assert!((l * um - m * ul).abs() <= tol, "direction changed: {v:?} -> {:?}", r.achieved);
            prop_assert!(l * ul + m * um >= -tol);
        }
    }

    /// Inside the WCA-reachable set the request is produced exactly.
    #[test]
    fn wca_exact_inside(thrust_frac in 0.0..1.0f64, angle in 0.0..6.3f64, radius in 0.0..1.0f64, yaw_frac in -1.0..1.0f64, yaw_reserve in 0.0..0.5f64, mode in modes()) {
        let hexa = table1();
        let wca = Wca::new(hexa, yaw_reserve, mode).unwrap();
        let env = *wca.envelope();
        let t = env.thrust_min() + thrust_frac * (env.thrust_max() - env.thrust_min());
        let reach = wca_core::reachable(&hexa, t, yaw_reserve).unwrap();
        // A point of the hexagon: radius times the boundary point in this direction.
        let (dl, dm) = (angle.cos(), angle.sin());
        let norm = (2.0 * dm.abs() / reach.wca_m_max / 2.0 * 1.0).max((SQRT3 * dl.abs() + dm.abs()) / (SQRT3 * reach.wca_l_max));
        let k = if norm > 0.0 { radius / norm } else { 0.0 };
        let v = [t, dl * k, dm * k, yaw_frac * yaw_reserve];
        let r = wca.allocate(v).unwrap();
        let size = reach.wca_l_max.max(1e-9);
        prop_assert!(rel_close(r.achieved[0], t, 1e-9, t));
        prop_assert!(rel_close(r.achieved[1], v[1], 1e-9, size), "{v:?} -> {:?}", r.achieved);
        prop_assert!(rel_close(r.achieved[2], v[2], 1e-9, size), "{v:?} -> {:?}", r.achieved);
        prop_assert!((r.achieved[3] - v[3]).abs() <= 1e-9 * (1.0 + yaw_reserve));
    }

    /// CCA never leaves the speed range, however wild the command.
    #[test]
    fn cca_respects_limits(v in command()) {
        let hexa = table1();
        let r = Cca::new(hexa).allocate(v).unwrap();
        for w in r.omega {
            prop_assert!(w >= hexa.omega_min() && w <= hexa.omega_max());
        }
        prop_assert_eq!(r.weights, [1.0 / 3.0; 3]);
    }

    /// The edge weights satisfy constraints (51) for every point of the WCA hexagon's edge,
    /// every thrust range, on random vehicles.
    #[test]
    fn edge_weights_are_feasible(ratio in 1.01..40.0f64, thrust_frac in 0.0..1.0f64, angle in 0.0..6.3f64) {
        let (t_min, t_max) = (1.0, ratio);
        let t = t_min + thrust_frac * (t_max - t_min);
        let (e, big_e) = (t_min / (3.0 * t), t_max / (3.0 * t));
        let alpha = (1.0 - 3.0 * e).min(big_e - e).min(3.0 * big_e - 1.0);
        let (dl, dm) = (angle.cos(), angle.sin());
        let k = 1.5 * alpha / (2.0 * dm.abs()).max(SQRT3 * dl.abs() + dm.abs());
        let (l, m) = (dl * k, dm * k);
        let [a, b, c] = edge_weights(l, m, e, big_e);
        let slack = |w: f64| 3.0 * (w - e).min(big_e - w);
        let tol = 1e-12;
        prop_assert!((a + b + c - 1.0).abs() < 1e-14);
        prop_assert!(2.0 * m.abs() <= slack(a) + tol, "a={a} at ({l},{m}) e={e} E={big_e}");
        prop_assert!((SQRT3 * l - m).abs() <= slack(b) + tol, "b={b} at ({l},{m}) e={e} E={big_e}");
        prop_assert!((SQRT3 * l + m).abs() <= slack(c) + tol, "c={c} at ({l},{m}) e={e} E={big_e}");
    }
}

#[test]
fn interpolated_is_cca_inside_the_cca_hexagon() {
    let hexa = table1();
    let wca = Wca::new(hexa, 0.0, WcaMode::Interpolated).unwrap();
    for t in [10.0, 20.0, 34.8, 50.0, 60.0] {
        let reach = wca_core::reachable(&hexa, t, 0.0).unwrap();
        for [l, m] in reach.cca_vertices() {
            for s in [0.0, 0.3, 0.999] {
                let r = wca.allocate([t, s * l, s * m, 0.0]).unwrap();
                assert_eq!(r.weights, [1.0 / 3.0; 3], "T={t} L={} M={}", s * l, s * m);
            }
        }
    }
}

#[test]
fn batch_equals_single_calls_and_rejects_non_finite_rows() {
    let wca = Wca::new(table1(), 0.05, WcaMode::Interpolated).unwrap();
    let commands = [
        [30.0, 1.0, -2.0, 0.01],
        [70.0, 9.0, 9.0, 9.0],
        [1.0, 0.0, 0.0, 0.0],
    ];
    let (mut o, mut osq, mut a, mut w, mut s) = (
        [[0.0; 6]; 3],
        [[0.0; 6]; 3],
        [[0.0; 4]; 3],
        [[0.0; 3]; 3],
        [false; 3],
    );
    let out = wca_core::BatchOutput {
        omega: Some(&mut o),
        omega_sq: Some(&mut osq),
        achieved: Some(&mut a),
        weights: Some(&mut w),
        saturated: Some(&mut s),
        ..Default::default()
    };
    wca.allocate_batch(&commands, out).unwrap();
    for (i, c) in commands.iter().enumerate() {
        let r = wca.allocate(*c).unwrap();
        assert_eq!(
            (o[i], a[i], w[i], s[i]),
            (r.omega, r.achieved, r.weights, r.saturated)
        );
    }
    let bad = [[30.0, 0.0, 0.0, 0.0], [30.0, f64::NAN, 0.0, 0.0]];
    let out = wca_core::BatchOutput {
        omega: Some(&mut o[..2]),
        omega_sq: Some(&mut osq[..2]),
        achieved: Some(&mut a[..2]),
        weights: Some(&mut w[..2]),
        saturated: Some(&mut s[..2]),
        ..Default::default()
    };
    assert_eq!(
        wca.allocate_batch(&bad, out),
        Err(wca_core::AllocError::NonFiniteInput {
            row: 1,
            component: 1
        })
    );
}

#[test]
fn invalid_parameters_are_errors() {
    assert!(Hexacopter::new(f64::NAN, 1.0, 1.0, 1.0, 2.0).is_err());
    assert!(Hexacopter::new(1.0, -1.0, 1.0, 1.0, 2.0).is_err());
    assert!(Hexacopter::new(1.0, 1.0, 1.0, 2.0, 2.0).is_err());
    let hexa = table1();
    assert!(Wca::new(hexa, -0.1, WcaMode::Edge).is_err());
    assert!(matches!(
        Wca::new(hexa, hexa.yaw_torque_max(), WcaMode::Edge),
        Err(wca_core::AllocError::YawReserveTooLarge { .. })
    ));
    assert!(Wca::new(hexa, 0.999 * hexa.yaw_torque_max(), WcaMode::Edge).is_ok());
    assert!("fancy".parse::<WcaMode>().is_err());
}

type Outputs = (
    Vec<[f64; 6]>,
    Vec<[f64; 6]>,
    Vec<[f64; 4]>,
    Vec<[f64; 3]>,
    Vec<bool>,
);

fn outputs(k: usize) -> Outputs {
    (
        vec![[0.0; 6]; k],
        vec![[0.0; 6]; k],
        vec![[0.0; 4]; k],
        vec![[0.0; 3]; k],
        vec![false; k],
    )
}

/// The batch runs the law eight commands at a time; it must give exactly the single calls.
#[test]
fn lane_batches_equal_single_calls() {
    let hexa = table1();
    let mut rng = proptest::test_runner::TestRng::deterministic_rng(
        proptest::test_runner::RngAlgorithm::ChaCha,
    );
    let commands: Vec<[f64; 4]> = (0..1003)
        .map(|_| {
            core::array::from_fn(|j| {
                rng.random_range(-1.0..1.0) * [80.0, 8.0, 8.0, 0.5][j] + [30.0, 0.0, 0.0, 0.0][j]
            })
        })
        .collect();
    let wca = Wca::new(hexa, 0.05, WcaMode::Interpolated).unwrap();
    let cca = Cca::new(hexa);
    let (mut o, mut osq, mut a, mut w, mut s) = outputs(commands.len());
    let out = wca_core::BatchOutput {
        omega: Some(&mut o),
        omega_sq: Some(&mut osq),
        achieved: Some(&mut a),
        weights: Some(&mut w),
        saturated: Some(&mut s),
        ..Default::default()
    };
    wca.allocate_batch(&commands, out).unwrap();
    for (i, c) in commands.iter().enumerate() {
        let r = wca.allocate(*c).unwrap();
        assert_eq!(
            (o[i], osq[i], a[i], w[i], s[i]),
            (r.omega, r.omega_sq, r.achieved, r.weights, r.saturated),
            "row {i}"
        );
    }
    let (mut o, mut osq, mut a, mut w, mut s) = outputs(commands.len());
    let out = wca_core::BatchOutput {
        omega: Some(&mut o),
        omega_sq: Some(&mut osq),
        achieved: Some(&mut a),
        weights: Some(&mut w),
        saturated: Some(&mut s),
        ..Default::default()
    };
    cca.allocate_batch(&commands, out).unwrap();
    for (i, c) in commands.iter().enumerate() {
        let r = cca.allocate(*c).unwrap();
        assert_eq!(
            (o[i], a[i], s[i]),
            (r.omega, r.achieved, r.saturated),
            "row {i}"
        );
    }
}

#[cfg(feature = "rayon")]
#[test]
fn parallel_batches_equal_sequential_ones() {
    let wca = Wca::new(table1(), 0.05, WcaMode::Edge).unwrap();
    let commands: Vec<[f64; 4]> = (0..5000)
        .map(|i| {
            let x = i as f64;
            [
                20.0 + (x * 0.37).sin() * 30.0,
                (x * 0.11).cos() * 6.0,
                (x * 0.07).sin() * 6.0,
                (x * 0.5).cos() * 0.2,
            ]
        })
        .collect();
    let (mut o1, mut q1, mut a1, mut w1, mut s1) = outputs(commands.len());
    let (mut o2, mut q2, mut a2, mut w2, mut s2) = outputs(commands.len());
    wca.allocate_batch(
        &commands,
        wca_core::BatchOutput {
            omega: Some(&mut o1),
            omega_sq: Some(&mut q1),
            achieved: Some(&mut a1),
            weights: Some(&mut w1),
            saturated: Some(&mut s1),
            ..Default::default()
        },
    )
    .unwrap();
    wca_core::allocate_batch_parallel(
        &wca,
        &commands,
        wca_core::BatchOutput {
            omega: Some(&mut o2),
            omega_sq: Some(&mut q2),
            achieved: Some(&mut a2),
            weights: Some(&mut w2),
            saturated: Some(&mut s2),
            ..Default::default()
        },
        333,
    )
    .unwrap();
    assert_eq!((o1, a1, w1, s1), (o2, a2, w2, s2));
    let mut bad = commands.clone();
    bad[4321][2] = f64::INFINITY;
    let (mut o, mut q, mut a, mut w, mut s) = outputs(bad.len());
    let err = wca_core::allocate_batch_parallel(
        &wca,
        &bad,
        wca_core::BatchOutput {
            omega: Some(&mut o),
            omega_sq: Some(&mut q),
            achieved: Some(&mut a),
            weights: Some(&mut w),
            saturated: Some(&mut s),
            ..Default::default()
        },
        333,
    );
    assert_eq!(
        err,
        Err(wca_core::AllocError::NonFiniteInput {
            row: 4321,
            component: 2
        })
    );
}
