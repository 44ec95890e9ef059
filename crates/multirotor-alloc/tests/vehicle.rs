//! Vehicles: presets against hand-derived columns, faults, lost axes.
#![allow(clippy::unwrap_used, clippy::indexing_slicing)]

use multirotor_alloc::{Frame, Multirotor};

const KF: f64 = 1e-5;
const KM: f64 = 2e-7;
const ARM: f64 = 0.25;

fn preset(frame: Frame) -> Multirotor {
    Multirotor::preset(frame, ARM, KF, KM, 100.0, 900.0).unwrap()
}

fn column(veh: &Multirotor, j: usize) -> [f64; 4] {
    [0, 1, 2, 3].map(|i| veh.row(i)[j])
}

fn close(a: [f64; 4], b: [f64; 4]) -> bool {
    a.iter().zip(&b).all(|(x, y)| (x - y).abs() <= 1e-15)
}

#[test]
fn presets_match_hand_derived_columns() {
    // Column = [kf, −kf y, kf x, s km]: a rotor on the right (y > 0) rolls left (−L), one in
    // front pitches up (+M), a counter-clockwise one yaws right (+N).
    let h = ARM / 2f64.sqrt();
    let q = preset(Frame::QuadX);
    assert!(close(column(&q, 0), [KF, -KF * h, KF * h, KM])); // front right, CCW
    assert!(close(column(&q, 1), [KF, KF * h, -KF * h, KM])); // rear left, CCW
    assert!(close(column(&q, 2), [KF, KF * h, KF * h, -KM])); // front left, CW
    assert!(close(column(&q, 3), [KF, -KF * h, -KF * h, -KM])); // rear right, CW
    let p = preset(Frame::QuadPlus);
    assert!(close(column(&p, 0), [KF, -KF * ARM, 0.0, KM])); // right
    assert!(close(column(&p, 2), [KF, 0.0, KF * ARM, -KM])); // front
    let hx = preset(Frame::HexX);
    assert!(close(column(&hx, 0), [KF, -KF * ARM, 0.0, -KM])); // right, CW
    let hp = preset(Frame::HexPlus);
    assert!(close(column(&hp, 0), [KF, 0.0, KF * ARM, -KM])); // front, CW
    let c = preset(Frame::CoaxialX8);
    // A coaxial pair: same place, opposite spins.
    assert!(close(column(&c, 0), [KF, -KF * h, KF * h, KM]));
    assert!(close(column(&c, 5), [KF, -KF * h, KF * h, -KM]));
}

#[test]
fn every_preset_is_balanced_and_full_rank() {
    for frame in Frame::ALL {
        let veh = preset(frame);
        let n = veh.n();
        assert_eq!(n, frame.rotors().len());
        for i in 1..4 {
            let sum: f64 = veh.row(i).iter().sum();
            assert!(sum.abs() < 1e-15, "{frame:?} row {i} sums to {sum}");
        }
        let ccw = veh.row(3).iter().filter(|&&x| x > 0.0).count();
        assert_eq!(2 * ccw, n, "{frame:?}");
        assert_eq!(veh.lost_axes(), [false; 4], "{frame:?}");
        assert!(veh.squared_speeds());
    }
}

#[test]
fn faults_scale_columns_and_lose_axes_only_when_structural() {
    let q = preset(Frame::QuadX);
    let half = q.with_effectiveness(&[1.0, 0.5, 1.0, 1.0]).unwrap();
    assert_eq!(column(&half, 1), column(&q, 1).map(|x| 0.5 * x));
    assert_eq!(half.lost_axes(), [false; 4]);
    for eta in [0.0, 1e-6] {
        let failed = q.with_effectiveness(&[1.0, 1.0, 1.0, eta]).unwrap();
        assert_eq!(failed.lost_axes(), [false, false, false, true], "eta {eta}");
    }
    let none = q.with_effectiveness(&[0.0; 4]).unwrap();
    assert_eq!(none.lost_axes(), [true; 4]);
    // Octo: two opposite rotors off still leaves full authority.
    let o = preset(Frame::OctoX);
    let two = o
        .with_effectiveness(&[0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0])
        .unwrap();
    assert_eq!(two.lost_axes(), [false; 4]);
}
