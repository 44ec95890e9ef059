//! The pseudo-inverse allocator and the rank-loss handling it shares with every method.
#![allow(clippy::unwrap_used, clippy::indexing_slicing)]

use multirotor_alloc::{
    allocate_batch, Allocate, Allocation, BatchOutput, Frame, Multirotor, PseudoInverse,
};
use wca_core::{Allocator, Cca, Hexacopter};

fn quad() -> Multirotor {
    Multirotor::preset(Frame::QuadX, 0.25, 1e-5, 2e-7, 100.0, 900.0).unwrap()
}

#[test]
fn on_the_hexacopter_it_is_cca() {
    let hexa = Hexacopter::ducard_hua_2023();
    let cca = Cca::new(hexa);
    let mut pinv = PseudoInverse::new(&Multirotor::from_hexacopter(&hexa));
    let mut out = Allocation::default();
    for v in [
        [27.47, 0.3, -0.2, 0.05],
        [60.0, 2.0, 1.0, 0.3],
        [5.0, -1.0, 0.0, -0.4],
    ] {
        pinv.allocate(v, None, &mut out).unwrap();
        let reference = cca.allocate(v).unwrap();
        for (a, b) in out.u().iter().zip(&reference.omega_sq) {
            assert!((a - b).abs() <= 1e-9 * b.abs(), "{a} vs {b}");
        }
        assert_eq!(out.saturated, reference.saturated, "{v:?}");
    }
}

#[test]
fn a_failed_quad_rotor_loses_yaw_only_and_keeps_thrust_exact() {
    // Zero roll and pitch torque on three rotors needs rotor 3 stopped: ω_min = 0 here.
    let quad = Multirotor::preset(Frame::QuadX, 0.25, 1e-5, 2e-7, 0.0, 900.0).unwrap();
    let veh = quad.with_effectiveness(&[1.0, 1.0, 1.0, 0.0]).unwrap();
    assert_eq!(veh.lost_axes(), [false, false, false, true]);
    let mut pinv = PseudoInverse::new(&veh);
    let hover = 0.5 * veh.reach()[0];
    let mut out = Allocation::default();
    pinv.allocate([hover, 0.0, 0.0, 0.1], None, &mut out)
        .unwrap();
    assert!((out.achieved[0] - hover).abs() <= 1e-12 * hover);
    assert!(out.yaw_limited && !out.thrust_limited);
    assert_eq!(out.lost_axes, [false, false, false, true]);
    // Gains bounded: no entry above a few times the healthy vehicle's largest.
    let healthy = PseudoInverse::new(&quad);
    let max = |p: &PseudoInverse| {
        p.inverse()
            .gains
            .iter()
            .flatten()
            .fold(0.0f64, |m, g| m.max(g.abs()))
    };
    assert!(
        max(&pinv) <= 4.0 * max(&healthy),
        "{} {}",
        max(&pinv),
        max(&healthy)
    );
}

#[test]
fn two_opposite_hexacopter_rotors_failed_lose_yaw() {
    let veh = Multirotor::from_hexacopter(&Hexacopter::ducard_hua_2023())
        .with_effectiveness(&[0.0, 1.0, 1.0, 0.0, 1.0, 1.0])
        .unwrap();
    assert_eq!(veh.lost_axes(), [false, false, false, true]);
}

#[test]
fn batch_rows_equal_single_calls() {
    let mut pinv = PseudoInverse::new(&quad());
    let t = quad().reach()[0];
    let commands = [
        [0.5 * t, 0.1, -0.2, 0.01],
        [0.9 * t, 1.0, 0.5, -0.05],
        [0.1 * t, 0.0, 0.0, 0.0],
    ];
    let mut u = [0.0; 12];
    let mut achieved = [[0.0; 4]; 3];
    let mut saturated = [false; 3];
    let out = BatchOutput {
        u: Some(&mut u),
        achieved: Some(&mut achieved),
        saturated: Some(&mut saturated),
        ..Default::default()
    };
    allocate_batch(&mut pinv, &commands, None, out).unwrap();
    let mut one = Allocation::default();
    for (r, v) in commands.iter().enumerate() {
        pinv.allocate(*v, None, &mut one).unwrap();
        assert_eq!(&u[4 * r..4 * r + 4], one.u());
        assert_eq!(achieved[r], one.achieved);
        assert_eq!(saturated[r], one.saturated);
    }
}

fn largest_gain(p: &PseudoInverse) -> f64 {
    p.inverse()
        .gains
        .iter()
        .flatten()
        .fold(0.0f64, |m, g| m.max(g.abs()))
}

#[test]
fn no_fault_multiplies_the_gains_by_more_than_ten() {
    // A plain pseudo-inverse of these vehicles reaches 100× at eta = 0.01 (docs).
    let quad = quad();
    let hexa = Multirotor::from_hexacopter(&Hexacopter::ducard_hua_2023());
    for (veh, weak) in [(quad, &[3][..]), (hexa, &[0, 3][..])] {
        let healthy = largest_gain(&PseudoInverse::new(&veh));
        for eta in [0.9, 0.5, 0.3, 0.2, 0.12, 0.1, 0.05, 0.01, 1e-6, 0.0] {
            let mut e = vec![1.0; veh.n()];
            for &j in weak {
                e[j] = eta;
            }
            let faulty = veh.with_effectiveness(&e).unwrap();
            let p = PseudoInverse::new(&faulty);
            let ratio = largest_gain(&p) / healthy;
            assert!(ratio <= 10.0, "eta {eta}: gains ×{ratio}");
            // Yaw is dropped exactly when its gain would have exceeded that.
            let lost = faulty.lost_axes();
            assert_eq!(lost[..3], [false; 3], "eta {eta}");
            assert_eq!(lost[3], eta < 0.11, "eta {eta}");
        }
    }
}
