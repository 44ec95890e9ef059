//! The ablation `ClampedCca`: CCA behind WCA's thrust clamp and yaw limit.

use proptest::prelude::*;
use wca_core::{AllocError, Allocator, BatchOutput, ClampedCca, Hexacopter, Wca, WcaMode};

const SQRT3: f64 = 1.732_050_807_568_877_2;

fn deterministic(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        rng_seed: proptest::test_runner::RngSeed::Fixed(20231212),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

fn wild() -> impl Strategy<Value = f64> {
    prop_oneof![
        -100.0..100.0f64,
        (-300.0..300.0f64).prop_map(|x: f64| x.signum() * 10f64.powf(x.abs())),
        Just(0.0),
        Just(f64::MAX),
        Just(f64::MIN),
    ]
}

proptest! {
    #![proptest_config(deterministic(3000))]

    /// Inside the CCA hexagon (of the clamped thrust) WCA's Approach-2 weights are exactly
    /// 1/3, so the ablation is WCA: same speeds and wrench, whatever the thrust and yaw
    /// requested (both clamp them alike).
    #[test]
    fn equals_wca_inside_the_cca_hexagon(
        thrust_frac in -0.2..1.2f64,
        angle in 0.0..6.3f64,
        radius in 0.0..0.999f64,
        yaw_frac in -3.0..3.0f64,
        reserve_frac in 0.0..0.9f64,
    ) {
        let hexa = Hexacopter::ducard_hua_2023();
        let yaw_reserve = reserve_frac * hexa.yaw_torque_max();
        let wca = Wca::new(hexa, yaw_reserve, WcaMode::Interpolated).unwrap();
        let clamped = ClampedCca::new(hexa, yaw_reserve).unwrap();
        let env = *wca.envelope();
        let t = env.thrust_min() + thrust_frac * (env.thrust_max() - env.thrust_min());
        let produced_t = t.max(env.thrust_min()).min(env.thrust_max());
        let reach = wca_core::reachable(&hexa, produced_t, yaw_reserve).unwrap();
        let (dl, dm) = (angle.cos(), angle.sin());
        // The CCA hexagon's gauge in (L, M): 1 on its boundary.
        let gauge = (dm.abs() / reach.cca_m_max).max((SQRT3 * dl.abs() + dm.abs()) / (SQRT3 * reach.cca_l_max));
        let k = if gauge.is_finite() && gauge > 0.0 { radius / gauge } else { 0.0 };
        let v = [t, dl * k, dm * k, yaw_frac * yaw_reserve];
        let (a, b) = (wca.allocate(v).unwrap(), clamped.allocate(v).unwrap());
        prop_assert_eq!(a.weights, [1.0 / 3.0; 3]);
        for (x, y) in a.omega.iter().zip(b.omega) {
            prop_assert!((x - y).abs() <= 1e-12 * x, "{v:?}: {:?} vs {:?}", a.omega, b.omega);
        }
        for (x, y) in a.achieved.iter().zip(b.achieved) {
            prop_assert!((x - y).abs() <= 1e-12 * (1.0 + produced_t), "{v:?}");
        }
        prop_assert_eq!(a.saturated, b.saturated);
    }

    /// Anywhere else the rotor limits hold, the weights stay 1/3, the wrench is finite, and a
    /// clamped thrust or limited yaw is reported.
    #[test]
    fn bounds_hold_for_any_command(v in [wild(), wild(), wild(), wild()], reserve_frac in 0.0..0.9f64) {
        let hexa = Hexacopter::ducard_hua_2023();
        let yaw_reserve = reserve_frac * hexa.yaw_torque_max();
        let clamped = ClampedCca::new(hexa, yaw_reserve).unwrap();
        let r = clamped.allocate(v).unwrap();
        for w in r.omega {
            prop_assert!(w >= hexa.omega_min() && w <= hexa.omega_max(), "{v:?}: {:?}", r.omega);
        }
        prop_assert!(r.achieved.iter().all(|x| x.is_finite()));
        prop_assert_eq!(r.weights, [1.0 / 3.0; 3]);
        let env = clamped.envelope();
        if v[0] < env.thrust_min() || v[0] > env.thrust_max() || v[3].abs() > env.yaw_max() {
            prop_assert!(r.saturated);
        }
    }
}

#[test]
fn batches_equal_single_calls() {
    let hexa = Hexacopter::ducard_hua_2023();
    let clamped = ClampedCca::new(hexa, 0.05).unwrap();
    let commands: Vec<[f64; 4]> = (0..37)
        .map(|i| {
            let x = f64::from(i);
            [
                5.0 + 2.0 * x,
                (0.7 * x).sin() * 3.0,
                (0.3 * x).cos() * 2.0,
                0.02 * x - 0.3,
            ]
        })
        .collect();
    let k = commands.len();
    let (mut omega, mut omega_sq) = (vec![[0.0; 6]; k], vec![[0.0; 6]; k]);
    let (mut achieved, mut weights) = (vec![[0.0; 4]; k], vec![[0.0; 3]; k]);
    let mut flags = [
        vec![false; k],
        vec![false; k],
        vec![false; k],
        vec![false; k],
    ];
    let [thrust, torque, yaw, saturated] = &mut flags;
    let out = BatchOutput::all(
        &mut omega,
        &mut omega_sq,
        &mut achieved,
        &mut weights,
        [thrust, torque, yaw, saturated],
    );
    clamped.allocate_batch(&commands, out).unwrap();
    for (i, v) in commands.iter().enumerate() {
        let r = clamped.allocate(*v).unwrap();
        let row_flags = flags.each_ref().map(|f| f[i]);
        assert_eq!(
            (r.omega, r.omega_sq, r.achieved, r.weights),
            (omega[i], omega_sq[i], achieved[i], weights[i]),
            "row {i}"
        );
        assert_eq!(
            [
                r.thrust_limited,
                r.torque_limited,
                r.yaw_limited,
                r.saturated
            ],
            row_flags,
            "row {i}"
        );
    }
}

#[test]
fn yaw_reserve_is_validated_as_for_wca() {
    let hexa = Hexacopter::ducard_hua_2023();
    for bad in [-0.1, f64::NAN, f64::INFINITY, hexa.yaw_torque_max()] {
        let a = ClampedCca::new(hexa, bad).map(|_| ());
        let b = Wca::new(hexa, bad, WcaMode::Interpolated).map(|_| ());
        assert!(a.is_err(), "{bad}");
        assert_eq!(format!("{a:?}"), format!("{b:?}"));
    }
    assert!(matches!(
        ClampedCca::new(hexa, -1.0),
        Err(AllocError::InvalidParameter {
            name: "yaw_reserve",
            ..
        })
    ));
}
