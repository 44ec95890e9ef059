//! Prioritized: what follows from its definition (the independent LP oracle is in
//! `tests/test_compare.py`): bounds kept, thrust the clamp of `T̂`, `(L, M)` along
//! `(L̂, M̂)` with `λ ∈ [0, 1]`, every command the pseudo-inverse produces produced, and no
//! method produces more of `(L̂, M̂)` at the optimal thrust than it does.
#![allow(clippy::unwrap_used, clippy::indexing_slicing)]

use multirotor_alloc::{
    Allocate, Allocation, Bounds, Frame, Multirotor, Prioritized, PseudoInverse, Wls,
};
use proptest::prelude::*;
use wca_core::Hexacopter;

fn vehicles() -> Vec<Multirotor> {
    let mut out: Vec<Multirotor> = [Frame::QuadX, Frame::HexX, Frame::OctoX]
        .iter()
        .map(|&f| Multirotor::preset(f, 0.25, 1e-5, 2e-7, 100.0, 900.0).unwrap())
        .collect();
    out.push(Multirotor::from_hexacopter(&Hexacopter::ducard_hua_2023()));
    out
}

/// A command scaled to the vehicle: thrust in `[-0.2, 1.2]` of its range, torques up to
/// 1.5 of it (so about half are not producible).
fn command(veh: &Multirotor, f: [f64; 4]) -> [f64; 4] {
    let r = veh.reach();
    [
        f[0] * 1.4 * r[0] - 0.2 * r[0],
        f[1] * r[1],
        f[2] * r[2],
        f[3] * r[3],
    ]
}

fn thrust_range(veh: &Multirotor, lo: &[f64], hi: &[f64]) -> (f64, f64) {
    veh.row(0)
        .iter()
        .zip(lo.iter().zip(hi))
        .fold((0.0, 0.0), |(a, b), (c, (l, h))| {
            (a + (c * l).min(c * h), b + (c * l).max(c * h))
        })
}

fn check_definition(veh: &Multirotor, v: [f64; 4], lo: &[f64], hi: &[f64], out: &Allocation) {
    let r = veh.reach();
    for ((u, l), h) in out.u().iter().zip(lo).zip(hi) {
        assert!(l <= u && u <= h, "{u} outside [{l}, {h}]");
    }
    let (t_lo, t_hi) = thrust_range(veh, lo, hi);
    let t_star = v[0].clamp(t_lo, t_hi);
    assert!(
        (out.achieved[0] - t_star).abs() <= 1e-6 * r[0],
        "{v:?}: T {} vs {t_star}",
        out.achieved[0]
    );
    // (L, M) = λ (L̂, M̂), λ ∈ [0, 1]: in scaled units, cross product 0 and 0 ≤ dot ≤ |v̂|².
    let (l, m) = (out.achieved[1] / r[1], out.achieved[2] / r[2]);
    let (lh, mh) = (v[1] / r[1], v[2] / r[2]);
    let norm2 = lh * lh + mh * mh;
    assert!(
        (l * mh - m * lh).abs() <= 1e-6 * norm2.sqrt().max(1e-3),
        "{v:?}: ({l}, {m}) off ({lh}, {mh})"
    );
    let dot = l * lh + m * mh;
    assert!(
        dot >= -1e-6 && dot <= norm2 * (1.0 + 1e-6) + 1e-9,
        "{v:?}: λ out of [0, 1]"
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(60))]

    #[test]
    fn the_stages_hold_their_definitions(k in 0usize..4, f in prop::array::uniform4(-1.0..1.0f64)) {
        let veh = vehicles()[k];
        let f = [f[0].abs(), f[1], f[2], f[3]];
        let v = command(&veh, f);
        let mut p = Prioritized::new(&veh).unwrap();
        let mut out = Allocation::default();
        p.allocate(v, None, &mut out).unwrap();
        check_definition(&veh, v, veh.lower(), veh.upper(), &out);

        // Whatever the pseudo-inverse produces exactly, the programs produce too.
        let mut pinv = PseudoInverse::new(&veh);
        let mut reference = Allocation::default();
        pinv.allocate(v, None, &mut reference).unwrap();
        let outcome = p.solve_programs(&v, veh.lower(), veh.upper()).unwrap();
        if !reference.saturated {
            // Polished to rounding, so the flags (at 1e-9 of the reach) say produced.
            let w = veh.wrench(&outcome.u);
            for i in 0..4 {
                prop_assert!((w[i] - v[i]).abs() <= 1e-12 * veh.reach()[i], "{v:?}: axis {i}: {w:?}");
            }
        }
        // A thrust in range is met to rounding, whatever else is limited.
        let (t_lo, t_hi) = thrust_range(&veh, veh.lower(), veh.upper());
        if v[0] > t_lo && v[0] < t_hi {
            prop_assert!(!out.thrust_limited, "{v:?}: {:?}", out.achieved);
        }
    }

    #[test]
    fn per_call_bounds_are_honoured(f in prop::array::uniform4(-1.0..1.0f64), cut in 0.3..0.9f64) {
        let veh = vehicles()[1];
        let v = command(&veh, [f[0].abs(), f[1], f[2], f[3]]);
        let lo: Vec<f64> = veh.lower().to_vec();
        let hi: Vec<f64> = veh.upper().iter().zip(&lo).map(|(h, l)| l + cut * (h - l)).collect();
        let mut p = Prioritized::new(&veh).unwrap();
        let mut out = Allocation::default();
        p.allocate(v, Some(Bounds { lower: &lo, upper: &hi }), &mut out).unwrap();
        check_definition(&veh, v, &lo, &hi, &out);
    }
}

#[test]
fn no_method_gets_more_roll_pitch_along_the_command_at_the_optimal_thrust() {
    // Stage 2 is a maximum: any other method whose thrust is the optimal one and whose
    // (L, M) is along (L̂, M̂) has λ no larger.
    for veh in vehicles() {
        let mut p = Prioritized::new(&veh).unwrap();
        let mut pinv = PseudoInverse::new(&veh);
        let mut wls = Wls::new(
            &veh,
            [100.0, 10.0, 10.0, 1.0],
            &vec![1.0; veh.n()],
            None,
            None,
            100,
        )
        .unwrap();
        let r = veh.reach();
        for s in [0.2, 0.5, 0.9, 1.3] {
            let v = [0.5 * r[0], s * r[1], -0.5 * s * r[2], 0.0];
            let mut best = Allocation::default();
            p.allocate(v, None, &mut best).unwrap();
            let lambda = best.achieved[1] / v[1];
            for other in [&mut pinv as &mut dyn Allocate, &mut wls] {
                let mut out = Allocation::default();
                other.allocate(v, None, &mut out).unwrap();
                let along =
                    (out.achieved[1] * v[2] - out.achieved[2] * v[1]).abs() <= 1e-9 * r[1] * r[2];
                if along && (out.achieved[0] - v[0]).abs() <= 1e-9 * r[0] {
                    assert!(out.achieved[1] / v[1] <= lambda + 1e-6, "{v:?}");
                }
            }
        }
    }
}

#[test]
fn a_failed_rotor_takes_the_closest_torque_and_keeps_thrust() {
    // One quadrotor rotor failed and ω_min > 0: (0, 0) roll/pitch torque is out of reach
    // at any thrust, so no λ is feasible and stage 2 takes the closest (L, M).
    let quad = Multirotor::preset(Frame::QuadX, 0.25, 1e-5, 2e-7, 100.0, 900.0).unwrap();
    let mut p = Prioritized::new(&quad).unwrap();
    p.set_effectiveness(&[1.0, 1.0, 1.0, 0.0]).unwrap();
    let veh = *p.vehicle();
    let v = [0.4 * veh.reach()[0], 0.0, 0.0, 0.0];
    let mut out = Allocation::default();
    p.allocate(v, None, &mut out).unwrap();
    assert!((out.achieved[0] - v[0]).abs() <= 1e-6 * veh.reach()[0]);
    let outcome = p.last_outcome().unwrap();
    assert!(outcome.fallback, "{outcome:?}");
    assert!(out
        .u()
        .iter()
        .zip(veh.lower())
        .zip(veh.upper())
        .all(|((u, l), h)| l <= u && u <= h));
}

#[test]
fn zero_roll_pitch_command_is_produced_when_attainable() {
    let veh = vehicles()[1];
    let r = veh.reach();
    let mut p = Prioritized::new(&veh).unwrap();
    let mut out = Allocation::default();
    // Full yaw demand at hover: not producible, yaw reduced, T and (L, M) = 0 kept.
    let v = [0.5 * r[0], 0.0, 0.0, 0.9 * r[3]];
    p.allocate(v, None, &mut out).unwrap();
    assert!((out.achieved[0] - v[0]).abs() <= 1e-6 * r[0]);
    assert!(out.achieved[1].abs() <= 1e-6 * r[1] && out.achieved[2].abs() <= 1e-6 * r[2]);
    assert!(out.yaw_limited && out.achieved[3] > 0.0 && out.achieved[3] < v[3]);
}
