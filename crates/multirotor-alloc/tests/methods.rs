//! Every general method against what its definition promises, on every preset.
#![allow(clippy::unwrap_used, clippy::indexing_slicing)]

use multirotor_alloc::{
    allocate_batch, rate_bounds, Airmode, Allocate, Allocation, BatchOutput, Bounds, Frame,
    Multirotor, PriorityMixer, PseudoInverse, SequentialDesaturation,
};

/// A small deterministic generator (xorshift64*), uniform in [0, 1).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn between(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
}

fn preset(frame: Frame, omega_min: f64) -> Multirotor {
    Multirotor::preset(frame, 0.25, 1e-5, 2e-7, omega_min, 900.0).unwrap()
}

fn methods(veh: &Multirotor) -> Vec<(&'static str, Box<dyn Allocate>)> {
    vec![
        ("pinv", Box::new(PseudoInverse::new(veh))),
        (
            "sd-disabled",
            Box::new(SequentialDesaturation::new(veh, Airmode::Disabled)),
        ),
        (
            "sd-rp",
            Box::new(SequentialDesaturation::new(veh, Airmode::RollPitch)),
        ),
        (
            "sd-rpy",
            Box::new(SequentialDesaturation::new(veh, Airmode::RollPitchYaw)),
        ),
        (
            "priority",
            Box::new(PriorityMixer::new(veh, 0.2, 0.5).unwrap()),
        ),
    ]
}

/// A command made by `u` within `mid ± half·span`: producible, and (for small `half`)
/// inside every method's unsaturated region.
fn central_command(veh: &Multirotor, rng: &mut Rng, half: f64) -> [f64; 4] {
    let u: Vec<f64> = veh
        .lower()
        .iter()
        .zip(veh.upper())
        .map(|(lo, hi)| {
            let (mid, span) = (0.5 * (lo + hi), hi - lo);
            mid + span * rng.between(-half, half)
        })
        .collect();
    veh.wrench(&u)
}

fn assert_exact(name: &str, v: &[f64; 4], out: &Allocation, reach: &[f64; 4]) {
    for i in 0..4 {
        assert!(
            (out.achieved[i] - v[i]).abs() <= 1e-9 * reach[i],
            "{name}: axis {i}: {:?} vs {v:?}",
            out.achieved
        );
    }
    assert!(!out.saturated, "{name}");
}

#[test]
fn central_commands_are_produced_exactly_by_every_method() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    for frame in Frame::ALL {
        let veh = preset(frame, 100.0);
        for (name, mut method) in methods(&veh) {
            let mut out = Allocation::default();
            for _ in 0..200 {
                let v = central_command(&veh, &mut rng, 0.05);
                method.allocate(v, None, &mut out).unwrap();
                assert_exact(&format!("{frame:?} {name}"), &v, &out, &veh.reach());
            }
        }
    }
}

#[test]
fn every_output_lies_within_the_bounds_in_force() {
    let mut rng = Rng(42);
    for frame in Frame::ALL {
        let veh = preset(frame, 100.0);
        let reach = veh.reach();
        for (name, mut method) in methods(&veh) {
            let mut out = Allocation::default();
            let mut previous: Vec<f64> = veh.lower().to_vec();
            for _ in 0..300 {
                let v = [
                    rng.between(-0.2, 1.2) * reach[0],
                    rng.between(-0.6, 0.6) * reach[1],
                    rng.between(-0.6, 0.6) * reach[2],
                    rng.between(-0.6, 0.6) * reach[3],
                ];
                // Rate limits: a tenth of the range per call.
                let rate: Vec<f64> = veh
                    .lower()
                    .iter()
                    .zip(veh.upper())
                    .map(|(lo, hi)| (hi - lo) * 10.0)
                    .collect();
                let b = rate_bounds(&previous, &rate, 0.01, veh.lower(), veh.upper()).unwrap();
                method.allocate(v, Some(b.as_bounds()), &mut out).unwrap();
                let bounds = b.as_bounds();
                for (j, x) in out.u().iter().enumerate() {
                    assert!(
                        bounds.lower[j] <= *x && *x <= bounds.upper[j],
                        "{frame:?} {name}: u[{j}] = {x} outside [{}, {}]",
                        bounds.lower[j],
                        bounds.upper[j]
                    );
                }
                assert!(out.achieved.iter().all(|x| x.is_finite()));
                previous = out.u().to_vec();
            }
        }
    }
}

#[test]
fn a_failed_quad_rotor_loses_yaw_keeps_thrust_and_torque_for_every_method() {
    // ω_min = 0: zero torque on three rotors needs one of them stopped.
    let veh = preset(Frame::QuadX, 0.0);
    let hover = [0.3 * veh.reach()[0], 0.0, 0.0, 0.0];
    for (name, mut method) in methods(&veh) {
        method.set_effectiveness(&[1.0, 1.0, 1.0, 0.0]).unwrap();
        assert_eq!(method.vehicle().lost_axes(), [false, false, false, true]);
        let mut out = Allocation::default();
        method.allocate(hover, None, &mut out).unwrap();
        assert_eq!(out.lost_axes, [false, false, false, true], "{name}");
        let r = method.vehicle().reach();
        for i in 0..3 {
            assert!(
                (out.achieved[i] - hover[i]).abs() <= 1e-9 * r[i],
                "{name}: axis {i}: {:?}",
                out.achieved
            );
        }
        // The stopped rotor and the failed one: no output blew up.
        assert!(out.u().iter().all(|x| x.is_finite()));
    }
}

#[test]
fn set_effectiveness_equals_building_on_the_faulty_vehicle() {
    let veh = preset(Frame::HexX, 100.0);
    let eta = [1.0, 0.5, 1.0, 1.0, 0.8, 1.0];
    let faulty = veh.with_effectiveness(&eta).unwrap();
    let mut rng = Rng(7);
    let mut a = PseudoInverse::new(&veh);
    a.set_effectiveness(&eta).unwrap();
    let mut b = PseudoInverse::new(&faulty);
    let (mut x, mut y) = (Allocation::default(), Allocation::default());
    for _ in 0..50 {
        let v = central_command(&faulty, &mut rng, 0.3);
        a.allocate(v, None, &mut x).unwrap();
        b.allocate(v, None, &mut y).unwrap();
        assert_eq!(x, y);
    }
    // A bad eta changes nothing.
    assert!(a
        .set_effectiveness(&[1.0, 2.0, 1.0, 1.0, 1.0, 1.0])
        .is_err());
    assert_eq!(a.vehicle(), &faulty);
}

#[test]
fn priority_mixer_keeps_roll_and_pitch_before_yaw() {
    let veh = preset(Frame::QuadX, 100.0);
    let mut pm = PriorityMixer::new(&veh, 0.0, 0.5).unwrap();
    let r = veh.reach();
    // Hover thrust, a large roll torque and a yaw torque that cannot both fit.
    let v = [0.5 * r[0], 0.3 * r[1], 0.0, 0.5 * r[3]];
    let mut out = Allocation::default();
    pm.allocate(v, None, &mut out).unwrap();
    assert!(!out.torque_limited, "{:?}", out.achieved);
    assert!(out.yaw_limited);
    assert!(out.achieved[3].abs() < v[3].abs() && out.achieved[3] * v[3] >= 0.0);
    // With a 0.2 headroom, yaw gets 0.2 even where roll leaves it less; when the sum then
    // overflows the range, roll and yaw are scaled together, so their ratio is 0.2 : roll.
    let mut pm = PriorityMixer::new(&veh, 0.2, 0.5).unwrap();
    let v = [0.5 * r[0], 0.45 * r[1], 0.0, 0.5 * r[3]];
    pm.allocate(v, None, &mut out).unwrap();
    let asked = pm.inputs(&v);
    let got = pm.inputs(&out.achieved);
    assert!(got[1] < asked[1], "roll scaled: {got:?} {asked:?}");
    let ratio = got[3] / got[1];
    assert!((ratio - 0.2 / asked[1]).abs() < 1e-9, "{ratio} {asked:?}");
}

#[test]
fn priority_mixer_outputs_stay_in_range_before_clipping() {
    let mut rng = Rng(3);
    for frame in Frame::ALL {
        let veh = preset(frame, 100.0);
        for headroom in [0.0, 0.2, 0.5] {
            let pm = PriorityMixer::new(&veh, headroom, 0.5).unwrap();
            for _ in 0..500 {
                let c = [
                    rng.between(-0.2, 1.2),
                    rng.between(-1.5, 1.5),
                    rng.between(-1.5, 1.5),
                    rng.between(-1.5, 1.5),
                ];
                let t = pm.mix(&c);
                for (j, x) in t.iter().take(veh.n()).enumerate() {
                    assert!(
                        (-1e-12..=1.0 + 1e-12).contains(x),
                        "{frame:?} {c:?}: t[{j}] = {x}"
                    );
                }
            }
        }
    }
}

#[test]
fn batches_equal_single_calls_for_every_method() {
    let veh = preset(Frame::OctoX, 100.0);
    let r = veh.reach();
    let mut rng = Rng(11);
    let commands: Vec<[f64; 4]> = (0..20)
        .map(|_| {
            [
                rng.between(0.0, 1.0) * r[0],
                rng.between(-0.3, 0.3) * r[1],
                rng.between(-0.3, 0.3) * r[2],
                rng.between(-0.3, 0.3) * r[3],
            ]
        })
        .collect();
    for (name, mut method) in methods(&veh) {
        let mut u = vec![0.0; 20 * 8];
        let mut yaw = vec![false; 20];
        let out = BatchOutput {
            u: Some(&mut u),
            yaw_limited: Some(&mut yaw),
            ..Default::default()
        };
        allocate_batch(method.as_mut(), &commands, None, out).unwrap();
        let mut one = Allocation::default();
        for (k, v) in commands.iter().enumerate() {
            method.allocate(*v, None, &mut one).unwrap();
            assert_eq!(&u[8 * k..8 * k + 8], one.u(), "{name}");
            assert_eq!(yaw[k], one.yaw_limited, "{name}");
        }
    }
}

#[test]
fn bad_bounds_are_refused_naming_the_entry_and_change_nothing() {
    let veh = preset(Frame::QuadX, 100.0);
    let mut pinv = PseudoInverse::new(&veh);
    let mut out = Allocation::default();
    let lower = [1e4, 1e4, 1e4, 1e4];
    let upper = [1e5, 1e3, 1e5, 1e5];
    let err = pinv
        .allocate(
            [1.0, 0.0, 0.0, 0.0],
            Some(Bounds {
                lower: &lower,
                upper: &upper,
            }),
            &mut out,
        )
        .unwrap_err();
    assert!(err.to_string().contains("upper[1]"), "{err}");
    assert_eq!(out, Allocation::default());
    let err = pinv
        .allocate([f64::NAN, 0.0, 0.0, 0.0], None, &mut out)
        .unwrap_err();
    assert!(err.to_string().contains("component 0"), "{err}");
}
