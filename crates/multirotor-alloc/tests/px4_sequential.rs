//! PX4's own unit tests of `ControlAllocationSequentialDesaturation`
//! (PX4-Autopilot `src/modules/control_allocator/ControlAllocation/`
//! `ControlAllocationSequentialDesaturationTest.cpp`), in physical units.
//!
//! **Conversion.** PX4's test quad has rotors at `(±1, ±1)` m with `CT = 1` and
//! `KM = ±0.05`, actuators in `[0, 1]`, and builds its allocator without updating the
//! normalisation scale, so its mix is the plain pseudo-inverse of its effectiveness: its
//! setpoints are already physical, in the units of that effectiveness. Our vehicle is that
//! one (`A` columns `[1, −y, x, km]`, `u = a ∈ [0, 1]`), and the conversion is
//! `T = −thrust_z`, `L = roll`, `M = pitch`, `N = yaw`. Our allocator normalises as PX4
//! does in flight, which changes only its internal units: the outputs must be PX4's. PX4's
//! tolerance, 1e-4, is kept. The tests with `set_disable_thrust_reduction` are not
//! included: the PX4 source read here has no such option.
#![allow(clippy::unwrap_used, clippy::indexing_slicing)]

use multirotor_alloc::{
    Airmode, Allocate, Allocation, Multirotor, SequentialDesaturation, MINIMUM_YAW_MARGIN,
};

fn px4_test_quad() -> Multirotor {
    // (x, y, km) per rotor, PX4's make_quad_geometry.
    let rotors = [
        (1.0, 1.0, 0.05),
        (-1.0, -1.0, 0.05),
        (1.0, -1.0, -0.05),
        (-1.0, 1.0, -0.05),
    ];
    let t = rotors.map(|_| 1.0);
    let l = rotors.map(|(_, y, _)| -y);
    let m = rotors.map(|(x, _, _)| x);
    let n = rotors.map(|(_, _, km)| km);
    Multirotor::new([&t, &l, &m, &n], &[0.0; 4], &[1.0; 4]).unwrap()
}

/// PX4 setpoints (roll, pitch, yaw, thrust_z) → actuators, airmode disabled.
fn allocate(roll: f64, pitch: f64, yaw: f64, thrust_z: f64) -> [f64; 4] {
    let mut sd = SequentialDesaturation::new(&px4_test_quad(), Airmode::Disabled);
    let mut out = Allocation::default();
    sd.allocate([-thrust_z, roll, pitch, yaw], None, &mut out)
        .unwrap();
    [out.u[0], out.u[1], out.u[2], out.u[3]]
}

fn similar(got: [f64; 4], expected: [f64; 4]) {
    for (g, e) in got.iter().zip(&expected) {
        assert!((g - e).abs() <= 1e-4, "got {got:?}, expected {expected:?}");
    }
}

#[test]
fn airmode_disabled_only_yaw() {
    similar(allocate(0.0, 0.0, 1.0, 0.0), [0.0; 4]);
}

#[test]
fn airmode_disabled_thrust_z() {
    similar(allocate(0.0, 0.0, 0.0, -0.75), [0.75 / 4.0; 4]);
}

#[test]
fn airmode_disabled_thrust_and_yaw() {
    let (t, d) = (0.75 / 4.0, 0.02 * 5.0);
    similar(
        allocate(0.0, 0.0, 0.02, -0.75),
        [t + d, t + d, t - d, t - d],
    );
}

#[test]
fn airmode_disabled_thrust_and_saturated_yaw() {
    similar(
        allocate(0.0, 0.0, 0.25, -0.75),
        [0.75 / 2.0, 0.75 / 2.0, 0.0, 0.0],
    );
}

#[test]
fn airmode_disabled_thrust_and_pitch() {
    let (t, d) = (0.75 / 4.0, 0.1 / 4.0);
    similar(allocate(0.0, 0.1, 0.0, -0.75), [t + d, t - d, t + d, t - d]);
}

#[test]
fn airmode_disabled_reduced_thrust_and_yaw() {
    let desired = 0.8;
    let diff = 1.0 + MINIMUM_YAW_MARGIN - desired;
    let high = desired + diff - MINIMUM_YAW_MARGIN;
    let low = desired - diff - MINIMUM_YAW_MARGIN;
    similar(
        allocate(0.0, 0.0, 1.0, -desired * 4.0),
        [high, high, low, low],
    );
}

#[test]
fn airmode_disabled_reduced_thrust_and_pitch() {
    let (thrust_z, pitch) = (-0.75 * 4.0, 2.0);
    let overage = -thrust_z / 4.0 + pitch / 4.0 - 1.0;
    assert!(overage > 0.0);
    let high = -thrust_z / 4.0 + pitch / 4.0 - overage;
    let low = -thrust_z / 4.0 - pitch / 4.0 - overage;
    similar(allocate(0.0, pitch, 0.0, thrust_z), [high, low, high, low]);
}

#[test]
fn the_normalised_setpoints_map_back_to_the_physical_command() {
    // Unsaturated: PX4's output is the pseudo-inverse, so A u returns the command exactly,
    // whatever the normalisation.
    let veh = px4_test_quad();
    for airmode in [Airmode::Disabled, Airmode::RollPitch, Airmode::RollPitchYaw] {
        let mut sd = SequentialDesaturation::new(&veh, airmode);
        let mut out = Allocation::default();
        let v = [2.0, 0.1, -0.2, 0.01];
        sd.allocate(v, None, &mut out).unwrap();
        for (a, b) in out.achieved.iter().zip(&v) {
            assert!((a - b).abs() < 1e-12, "{airmode:?}: {:?}", out.achieved);
        }
        assert!(!out.saturated);
        let sp = sd.px4_setpoint(&v);
        assert!(sp[0] < 0.0, "thrust_z is negative for upward thrust");
    }
}
