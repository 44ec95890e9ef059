//! ArduPilot's multicopter mixer, with physical inputs.
//!
//! Followed: ArduPilot `libraries/AP_Motors/AP_MotorsMatrix.cpp`,
//! `AP_MotorsMatrix::output_armed_stabilizing` (roll and pitch first, yaw limited to the room
//! left at the best throttle but never below the yaw headroom, everything scaled into the
//! output range, throttle adjusted last) and `normalise_rpy_factors` (roll, pitch and yaw
//! factors scaled to a largest magnitude of 0.5, throttle factors to a largest value of 1).
//! Left out: battery/altitude compensation (gain 1), feed-forward inputs, thrust boost and
//! motor-loss detection, the spool states and the thrust linearisation.
//!
//! **Physical ↔ ArduPilot.** As for [`crate::SequentialDesaturation`], the output is the
//! thrust fraction `t = (u − lower)/D ∈ [0, 1]`, `D = diag(upper − lower)`, and `B = A D`.
//! The factors are the rows of `B` normalised as `normalise_rpy_factors` does (throttle `T`
//! row, roll `L`, pitch `M`, yaw `N`), `F = [f_T, f_L, f_M, f_N]` (`n × 4`); the inputs
//! `c = [throttle, roll, pitch, yaw]` are `G⁻¹ (v − A lower)` with `G = B F`, so an
//! unsaturated command is reproduced exactly. Per-call bounds are honoured by clipping
//! (ArduPilot's law has one output range, `[0, 1]`).

use crate::allocate::Law;
use crate::error::MultirotorError;
use crate::method::{Kind, Method, Setting, Spec};
use crate::rank::inverse_of;
use crate::vehicle::{Multirotor, MAX_ROTORS};

type Column = [f64; MAX_ROTORS];

/// ArduPilot's `output_armed_stabilizing` on a [`Multirotor`].
#[derive(Debug, Clone)]
pub struct PriorityMixer {
    nominal: Multirotor,
    vehicle: Multirotor,
    yaw_headroom: f64,
    throttle_avg_max: f64,
    /// Factors `[throttle, roll, pitch, yaw]`, one column each.
    factors: [Column; 4],
    /// `c = inputs · (v − offset)`: row per ArduPilot input, column per axis T, L, M, N.
    inputs: [[f64; 4]; 4],
    offset: [f64; 4],
    span: Column,
    /// The magnitude every non-zero yaw factor shares exactly (symmetric frames), else 0.
    yaw_common: f64,
}

fn unit(name: &'static str, value: f64) -> Result<f64, MultirotorError> {
    if (0.0..=1.0).contains(&value) {
        Ok(value)
    } else {
        Err(MultirotorError::invalid(name, None, value, "within [0, 1]"))
    }
}

impl PriorityMixer {
    /// The mixer for `vehicle`: `yaw_headroom` is ArduPilot's `MOT_YAW_HEADROOM` as a
    /// fraction (its PWM value × 0.001; 0.2 by default), `throttle_avg_max` its
    /// `_throttle_avg_max` (0.5), both in `[0, 1]`.
    pub fn new(
        vehicle: &Multirotor,
        yaw_headroom: f64,
        throttle_avg_max: f64,
    ) -> Result<Self, MultirotorError> {
        let span: Column =
            core::array::from_fn(|j| match (vehicle.lower().get(j), vehicle.upper().get(j)) {
                (Some(lo), Some(hi)) => hi - lo,
                _ => 0.0,
            });
        let mut mixer = Self {
            nominal: *vehicle,
            vehicle: *vehicle,
            yaw_headroom: unit("yaw_headroom", yaw_headroom)?,
            throttle_avg_max: unit("throttle_avg_max", throttle_avg_max)?,
            factors: [[0.0; MAX_ROTORS]; 4],
            inputs: [[0.0; 4]; 4],
            offset: [0.0; 4],
            span,
            yaw_common: 0.0,
        };
        mixer.fit(vehicle);
        Ok(mixer)
    }

    /// Factors, `G⁻¹` and the offset for `veh`.
    fn fit(&mut self, veh: &Multirotor) {
        let n = veh.n();
        let b: [Column; 4] = veh.effectiveness().map(|row| {
            core::array::from_fn(|j| {
                row.get(j).copied().unwrap_or(0.0) * self.span.get(j).copied().unwrap_or(0.0)
            })
        });
        // normalise_rpy_factors: throttle to max 1 (and ≥ 0), the others to max |f| = 0.5.
        let mut factors = b;
        for (axis, f) in factors.iter_mut().enumerate() {
            let active = f.iter_mut().take(n);
            if axis == 0 {
                let max = active.fold(0.0f64, |m, x| m.max(x.max(0.0)));
                if max > 0.0 {
                    f.iter_mut().for_each(|x| *x = (*x / max).max(0.0));
                }
            } else {
                let max = active.fold(0.0f64, |m, x| m.max(x.abs()));
                if max > 0.0 {
                    f.iter_mut().for_each(|x| *x *= 0.5 / max);
                }
            }
        }
        // G = B F (4 × 4, axis × input); its prioritised inverse maps a wrench to inputs.
        let mut g = [[0.0; MAX_ROTORS]; 4];
        for (g_row, b_row) in g.iter_mut().zip(&b) {
            for (slot, f) in g_row.iter_mut().zip(&factors) {
                *slot = b_row.iter().zip(f).take(n).map(|(x, y)| x * y).sum();
            }
        }
        let inverse = inverse_of(&g, 4).gains;
        for (row, gains) in self.inputs.iter_mut().zip(&inverse) {
            *row = *gains;
        }
        let [_, _, _, yaw_factors] = &factors;
        let mut yaw = yaw_factors
            .iter()
            .take(n)
            .filter(|y| **y != 0.0)
            .map(|y| y.abs());
        let first = yaw.next().unwrap_or(0.0);
        self.yaw_common = if yaw.all(|m| m == first) { first } else { 0.0 };
        self.factors = factors;
        self.offset = veh.wrench(veh.lower());
    }

    /// ArduPilot's inputs `[throttle, roll, pitch, yaw]` for a physical command.
    pub fn inputs(&self, command: &[f64; 4]) -> [f64; 4] {
        let w: [f64; 4] = core::array::from_fn(|i| {
            command.get(i).copied().unwrap_or(0.0) - self.offset.get(i).copied().unwrap_or(0.0)
        });
        self.inputs
            .map(|row| row.iter().zip(&w).map(|(a, b)| a * b).sum())
    }

    /// The factors of ArduPilot input `i` (0 throttle, 1 roll, 2 pitch, 3 yaw), length `n`.
    pub fn factors(&self, i: usize) -> &[f64] {
        self.factors
            .get(i)
            .and_then(|f| f.get(..self.vehicle.n()))
            .unwrap_or(&[])
    }

    /// `output_armed_stabilizing`: thrust fractions `t` (first `n` used) for ArduPilot inputs
    /// `[throttle, roll, pitch, yaw]`.
    pub fn mix(&self, inputs: &[f64; 4]) -> Column {
        let n = self.vehicle.n();
        let [throttle_in, roll, pitch, mut yaw] = *inputs;
        let [tf, rf, pf, yf] = &self.factors;
        let throttle_max = 1.0;
        let throttle = throttle_in.max(0.0).min(throttle_max);
        let avg_max = self.throttle_avg_max.max(throttle).min(throttle_max);
        let mut best_rpy = avg_max.min(0.5);

        // Roll and pitch, and the yaw that fits around them at the best throttle: the least
        // room / |y| over the rotors with a yaw factor y. With one |y| for all of them
        // (rounding is monotone) that is the least room divided once: the same value.
        let mut out = [0.0; MAX_ROTORS];
        let mut yaw_allowed = 1.0f64;
        let mut least_room = f64::INFINITY;
        for (((o, &r), &p), &y) in out.iter_mut().zip(rf).zip(pf).zip(yf).take(n) {
            *o = roll * r + pitch * p;
            let at_best = best_rpy + *o;
            let room = if yaw * y > 0.0 {
                1.0 - at_best
            } else {
                at_best
            };
            if y == 0.0 {
                continue;
            }
            if self.yaw_common > 0.0 {
                least_room = least_room.min(room.max(0.0));
            } else {
                yaw_allowed = yaw_allowed.min(room.max(0.0) / y.abs());
            }
        }
        if self.yaw_common > 0.0 {
            yaw_allowed = yaw_allowed.min(least_room / self.yaw_common);
        }
        yaw_allowed = yaw_allowed.max(self.yaw_headroom);
        yaw = yaw.max(-yaw_allowed).min(yaw_allowed);

        let (mut low, mut high) = (1.0f64, -1.0f64);
        for (o, &y) in out.iter_mut().zip(yf).take(n) {
            *o += yaw * y;
            low = low.min(*o);
            high = high.max(*o);
        }
        // Scale roll, pitch and yaw into the output range.
        let mut scale = 1.0f64;
        if high - low > 1.0 {
            scale = 1.0 / (high - low);
        }
        if avg_max + low < 0.0 {
            scale = scale.min(-avg_max / low);
        }
        high *= scale;
        low *= scale;
        best_rpy = -low;
        // Throttle as close to the input as the outputs allow.
        let mut adjust = throttle - best_rpy;
        if scale < 1.0 || adjust < 0.0 {
            adjust = 0.0;
        } else if adjust > 1.0 - (best_rpy + high) {
            adjust = 1.0 - (best_rpy + high);
        }
        let collective = best_rpy + adjust;
        for (o, &t) in out.iter_mut().zip(tf).take(n) {
            *o = collective * t + scale * *o;
        }
        out
    }
}

impl Law for PriorityMixer {
    fn vehicle(&self) -> &Multirotor {
        &self.vehicle
    }
    fn nominal(&self) -> &Multirotor {
        &self.nominal
    }
    fn refit(&mut self, vehicle: Multirotor) -> Result<(), MultirotorError> {
        self.fit(&vehicle);
        self.vehicle = vehicle;
        Ok(())
    }
    fn solve(
        &mut self,
        command: &[f64; 4],
        _lower: &[f64],
        _upper: &[f64],
        u: &mut [f64],
    ) -> Result<(), MultirotorError> {
        let t = self.mix(&self.inputs(command));
        let base = self.vehicle.lower();
        for (((x, t), d), lo) in u.iter_mut().zip(&t).zip(&self.span).zip(base) {
            *x = lo + d * t;
        }
        Ok(())
    }
}

impl Method for PriorityMixer {
    const SETTINGS: &'static [Spec] = &[
        Spec {
            name: "yaw_headroom",
            kind: Kind::Real,
            default: Setting::Real(0.2),
        },
        Spec {
            name: "throttle_avg_max",
            kind: Kind::Real,
            default: Setting::Real(0.5),
        },
    ];
    fn build(vehicle: &Multirotor, settings: &[Setting]) -> Result<Self, MultirotorError> {
        match settings {
            [Setting::Real(yaw_headroom), Setting::Real(throttle_avg_max)] => {
                Self::new(vehicle, *yaw_headroom, *throttle_avg_max)
            }
            _ => Err(MultirotorError::UnknownOption {
                name: "PriorityMixer settings",
                expected: "two real numbers: yaw_headroom, throttle_avg_max",
            }),
        }
    }
    fn settings(&self) -> Vec<Setting> {
        vec![
            Setting::Real(self.yaw_headroom),
            Setting::Real(self.throttle_avg_max),
        ]
    }
}

#[cfg(test)]
#[allow(clippy::indexing_slicing, clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::Frame;

    proptest::proptest! {
        /// One division by the shared |yaw factor| gives the outputs of one division per
        /// rotor (ArduPilot's loop, `yaw_common = 0`) bit for bit.
        #[test]
        fn one_yaw_division_is_ardupilots_bit_for_bit(
            frame in 0usize..6,
            inputs in proptest::array::uniform4(-1.5f64..1.5),
        ) {
            let frames = [Frame::QuadX, Frame::QuadPlus, Frame::HexX, Frame::HexPlus, Frame::OctoX, Frame::CoaxialX8];
            let veh = Multirotor::preset(frames[frame], 0.25, 1e-5, 2e-7, 100.0, 900.0).unwrap();
            let fast = PriorityMixer::new(&veh, 0.2, 0.5).unwrap();
            proptest::prop_assert!(fast.yaw_common > 0.0);
            let plain = PriorityMixer { yaw_common: 0.0, ..fast.clone() };
            let (got, want) = (fast.mix(&inputs), plain.mix(&inputs));
            proptest::prop_assert_eq!(got.map(f64::to_bits), want.map(f64::to_bits));
        }
    }
}
