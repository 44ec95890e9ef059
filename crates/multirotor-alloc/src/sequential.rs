//! PX4's sequential desaturation, with physical inputs.
//!
//! Followed: PX4-Autopilot `src/modules/control_allocator/ControlAllocation/`
//! `ControlAllocationSequentialDesaturation.cpp` (Bapst, Küng: `mixAirmodeDisabled`,
//! `mixAirmodeRP`, `mixAirmodeRPY`, `mixYaw`, `desaturateActuators`,
//! `computeDesaturationGain`) and `ControlAllocationPseudoInverse.cpp`
//! (`updateControlAllocationMatrixScale`, `normalizeControlAllocationMatrix`), read in the
//! fork slamajakub/PX4-Autopilot. Differences: f64 instead of f32 (PX4's `FLT_EPSILON`
//! threshold kept), and a rank-deficient `A` is inverted on its producible axes
//! ([`crate::prioritized_inverse`]) where PX4's `geninv` inverts all of them.
//!
//! **Physical ↔ PX4.** With `D = diag(upper − lower)` and `v₀ = A lower` (what the vehicle
//! makes at its lower bounds), PX4's actuator is `a = (u − lower)/D ∈ [0, 1]` and its
//! effectiveness `B = A D` (a PX4 vehicle with `CT_i = (A D)_{T,i}`, `KM_i = N_i/T_i`); its
//! normalised setpoints are `roll = s_rp (L − L₀)`, `pitch = s_rp (M − M₀)`,
//! `yaw = s_y (N − N₀)`, `thrust_z = −s_t (T − T₀)` ([`SequentialDesaturation::px4_setpoint`]),
//! with PX4's scales `s` of the pseudo-inverse of `B` (multicopter configuration:
//! `normalize_rpy` on). The scales are computed once for the vehicle as built and kept when
//! a fault changes `A` (PX4 keeps them on a motor failure); the mix is recomputed.
//!
//! **Speed.** Per mix column the gain search's divisions are prepared once (`Divisor`):
//! on symmetric frames every used entry has one magnitude, and the search divides twice
//! instead of once per saturated rotor, with the same results bit for bit (tested against
//! PX4's loop).

use crate::allocate::Law;
use crate::error::MultirotorError;
use crate::method::{Kind, Method, Setting, Spec};
use crate::rank::inverse_of;
use crate::vehicle::{Multirotor, MAX_ROTORS};

/// PX4's `FLT_EPSILON` guard against dividing by a vanishing mix entry.
const FLT_EPSILON: f64 = f32::EPSILON as f64;
/// PX4 sets mix entries below this to zero after normalising.
const SMALL_ENTRY: f64 = 1e-3;
/// PX4's yaw margin: yaw may push the outputs 15 % of their range above the maximum before
/// thrust is reduced to make room (`mixYaw`).
pub const MINIMUM_YAW_MARGIN: f64 = 0.15;

/// PX4's `MC_AIRMODE`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Airmode {
    /// 0: thrust may only be reduced to desaturate.
    Disabled,
    /// 1: thrust may also be raised, for roll and pitch.
    RollPitch,
    /// 2: thrust may also be raised, for roll, pitch and yaw.
    RollPitchYaw,
}

impl Airmode {
    const NAMES: [&'static str; 3] = ["disabled", "roll-pitch", "roll-pitch-yaw"];

    /// The binding's name.
    pub const fn name(self) -> &'static str {
        match self {
            Airmode::Disabled => "disabled",
            Airmode::RollPitch => "roll-pitch",
            Airmode::RollPitchYaw => "roll-pitch-yaw",
        }
    }

    /// From the binding's name.
    pub fn from_name(name: &str) -> Result<Self, MultirotorError> {
        match name {
            "disabled" => Ok(Airmode::Disabled),
            "roll-pitch" => Ok(Airmode::RollPitch),
            "roll-pitch-yaw" => Ok(Airmode::RollPitchYaw),
            _ => Err(MultirotorError::UnknownOption {
                name: "airmode",
                expected: "\"disabled\", \"roll-pitch\" or \"roll-pitch-yaw\"",
            }),
        }
    }
}

/// Column indices of the mix, PX4's axes.
const FZ: usize = 0;
const ROLL: usize = 1;
const PITCH: usize = 2;
const YAW: usize = 3;

type Column = [f64; MAX_ROTORS];

/// PX4's `ControlAllocationSequentialDesaturation` on a [`Multirotor`].
#[derive(Debug, Clone)]
pub struct SequentialDesaturation {
    nominal: Multirotor,
    vehicle: Multirotor,
    airmode: Airmode,
    /// `[s_t, s_rp, s_rp, s_y]`: normalised setpoint = scale × physical, axes T, L, M, N.
    scale: [f64; 4],
    /// Normalised mix columns `[thrust_z, roll, pitch, yaw]`.
    mix: [Column; 4],
    /// `A lower`.
    offset: [f64; 4],
    /// `upper − lower` of the vehicle.
    span: Column,
    /// `1/span` (0 where the span is 0: that rotor is fixed at its bound).
    inv_span: Column,
    /// How the gain search divides by each mix column.
    divisors: [Divisor; 4],
}

/// How `computeDesaturationGain` divides by one mix column, found once per mix: the same
/// quotients `(limit − a)/d`, with fewer divisions and no branch per rotor.
#[derive(Debug, Clone, Copy)]
struct Divisor {
    /// Per rotor: the entry where PX4 uses it (`|d| ≥ FLT_EPSILON`), else 1 (its numerator
    /// is then 0).
    safe: Column,
    /// Per rotor: the sign (±1) of a used entry, 0 for an unused one.
    sign: Column,
    /// The magnitude every used entry shares exactly (symmetric frames), else 0.
    common: f64,
}

impl Divisor {
    fn of(column: &Column, n: usize) -> Self {
        let used = |d: f64| d.abs() >= FLT_EPSILON;
        let mut magnitudes = column.iter().take(n).filter(|d| used(**d)).map(|d| d.abs());
        let first = magnitudes.next().unwrap_or(0.0);
        Self {
            safe: column.map(|d| if used(d) { d } else { 1.0 }),
            sign: column.map(|d| if used(d) { d.signum() } else { 0.0 }),
            common: if magnitudes.all(|m| m == first) {
                first
            } else {
                0.0
            },
        }
    }
}

fn divisors(mix: &[Column; 4], n: usize) -> [Divisor; 4] {
    mix.each_ref().map(|c| Divisor::of(c, n))
}

/// `B = A D` of a vehicle.
fn scaled(veh: &Multirotor, span: &Column) -> [Column; 4] {
    veh.effectiveness().map(|row| {
        core::array::from_fn(|j| {
            row.get(j).copied().unwrap_or(0.0) * span.get(j).copied().unwrap_or(0.0)
        })
    })
}

/// The pseudo-inverse columns of `B` in PX4's axes `[thrust_z, roll, pitch, yaw]`.
fn raw_mix(veh: &Multirotor, span: &Column) -> [Column; 4] {
    let p = inverse_of(&scaled(veh, span), veh.n()).gains;
    let column = |axis: usize, sign: f64| -> Column {
        core::array::from_fn(|j| sign * p.get(j).and_then(|g| g.get(axis)).copied().unwrap_or(0.0))
    };
    // thrust_z = −T.
    [
        column(0, -1.0),
        column(1, 1.0),
        column(2, 1.0),
        column(3, 1.0),
    ]
}

fn norm_sq(c: &Column) -> f64 {
    c.iter().map(|x| x * x).sum()
}

/// PX4's `updateControlAllocationMatrixScale` with `normalize_rpy` (multicopters), as
/// `[s_t, s_rp, s_rp, s_y]`; a scale of 0 means "not normalised".
fn px4_scale(mix: &[Column; 4], n: usize) -> [f64; 4] {
    let rp = (norm_sq(&mix[ROLL]).max(norm_sq(&mix[PITCH])) / (n as f64 / 2.0)).sqrt();
    let yaw = mix[YAW]
        .iter()
        .take(n)
        .fold(f64::NEG_INFINITY, |m, &x| m.max(x));
    // Thrust: mean norm of the per-rotor thrust vector (here |thrust_z|) over non-zero ones.
    let (sum, count) = mix[FZ].iter().take(n).fold((0.0, 0usize), |(s, c), x| {
        (s + x.abs(), c + usize::from(x.abs() > FLT_EPSILON))
    });
    let thrust = if count > 0 { sum / count as f64 } else { 1.0 };
    [thrust, rp, rp, yaw]
}

/// PX4's `normalizeControlAllocationMatrix`: columns divided by their scale (where above
/// `FLT_EPSILON`), then entries below 1e-3 zeroed.
fn normalised(mut mix: [Column; 4], scale: &[f64; 4]) -> [Column; 4] {
    for (column, &s) in mix.iter_mut().zip(scale) {
        if s > FLT_EPSILON {
            column.iter_mut().for_each(|x| *x /= s);
        }
        column
            .iter_mut()
            .filter(|x| x.abs() < SMALL_ENTRY)
            .for_each(|x| *x = 0.0);
    }
    mix
}

impl SequentialDesaturation {
    /// The allocator for `vehicle` with PX4's `MC_AIRMODE`.
    pub fn new(vehicle: &Multirotor, airmode: Airmode) -> Self {
        let span: Column = core::array::from_fn(|j| {
            let (lo, hi) = (vehicle.lower().get(j), vehicle.upper().get(j));
            match (lo, hi) {
                (Some(lo), Some(hi)) => hi - lo,
                _ => 0.0,
            }
        });
        let raw = raw_mix(vehicle, &span);
        let scale = px4_scale(&raw, vehicle.n());
        let mix = normalised(raw, &scale);
        Self {
            nominal: *vehicle,
            vehicle: *vehicle,
            airmode,
            scale,
            divisors: divisors(&mix, vehicle.n()),
            mix,
            offset: vehicle.wrench(vehicle.lower()),
            inv_span: span.map(|d| if d > 0.0 { 1.0 / d } else { 0.0 }),
            span,
        }
    }

    /// The airmode.
    pub const fn airmode(&self) -> Airmode {
        self.airmode
    }

    /// PX4's normalised setpoints `[thrust_z, roll, pitch, yaw]` for a physical command
    /// `[T, L, M, N]` (module docs).
    pub fn px4_setpoint(&self, command: &[f64; 4]) -> [f64; 4] {
        let w: [f64; 4] = core::array::from_fn(|i| {
            command.get(i).copied().unwrap_or(0.0) - self.offset.get(i).copied().unwrap_or(0.0)
        });
        // A scale not above FLT_EPSILON leaves its column unnormalised (factor 1).
        let s = self.scale.map(|s| if s > FLT_EPSILON { s } else { 1.0 });
        [-s[0] * w[0], s[1] * w[1], s[2] * w[2], s[3] * w[3]]
    }

    /// The normalised mix column of PX4 axis `axis` (0 thrust_z, 1 roll, 2 pitch, 3 yaw).
    pub fn mix_column(&self, axis: usize) -> &[f64] {
        self.mix
            .get(axis)
            .and_then(|c| c.get(..self.vehicle.n()))
            .unwrap_or(&[])
    }
}

/// The actuator vector and its bounds in PX4's normalised units, for one call.
struct Px4<'a> {
    n: usize,
    a: Column,
    min: Column,
    max: Column,
    mix: &'a [Column; 4],
    divisors: &'a [Divisor; 4],
}

impl Px4<'_> {
    /// `computeDesaturationGain`: `k_min + k_max` of `k = (limit − a)/d` over the rotors
    /// outside `[min, max]` (`limit` the bound crossed) and with `|d| ≥ FLT_EPSILON`, both
    /// starting at 0. The other rotors give a numerator of 0 instead of being skipped: 0
    /// changes neither extreme, and no rotor branches. When every used `|d|` is one `c`,
    /// `k = s (limit − a)/c` (`s` the sign of `d`, exact) and rounding is monotone, so the
    /// extremes are those of `s (limit − a)` divided once by `c`: the same values as PX4's.
    fn gain(&self, axis: usize, max: &Column) -> f64 {
        let Some(div) = self.divisors.get(axis) else {
            return 0.0;
        };
        let rows = self.a.iter().zip(self.min.iter().zip(max));
        let mut numerators = [0.0; MAX_ROTORS];
        let mut outside_any = false;
        let lanes = rows.zip(div.sign.iter().zip(&mut numerators)).take(self.n);
        for ((&a, (&lo, &hi)), (&s, x)) in lanes {
            // `&`, `|`: no short-circuit, so selects rather than branches.
            let below = a < lo;
            let outside = (s != 0.0) & (below | (a > hi));
            let limit = if below { lo } else { hi };
            *x = if outside { limit - a } else { 0.0 };
            outside_any |= outside;
        }
        if !outside_any {
            return 0.0;
        }
        let (mut k_min, mut k_max) = (0.0f64, 0.0f64);
        if div.common > 0.0 {
            for (x, &s) in numerators.iter().zip(&div.sign).take(self.n) {
                k_min = k_min.min(s * x);
                k_max = k_max.max(s * x);
            }
            return k_min / div.common + k_max / div.common;
        }
        for (x, &d) in numerators.iter().zip(&div.safe).take(self.n) {
            let k = x / d;
            k_min = k_min.min(k);
            k_max = k_max.max(k);
        }
        k_min + k_max
    }

    fn add(&mut self, gain: f64, vector: &Column) {
        self.a
            .iter_mut()
            .zip(vector)
            .take(self.n)
            .for_each(|(a, d)| *a += gain * d);
    }

    /// `desaturateActuators`: a full step, then half the remaining one.
    fn desaturate_within(&mut self, axis: usize, increase_only: bool, max: &Column) {
        let mix = self.mix;
        let Some(vector) = mix.get(axis) else {
            return;
        };
        let gain = self.gain(axis, max);
        // Nothing saturated (gain 0): both steps would add 0, so skip them.
        if gain == 0.0 || (increase_only && gain < 0.0) {
            return;
        }
        self.add(gain, vector);
        let gain = 0.5 * self.gain(axis, max);
        self.add(gain, vector);
    }

    fn desaturate(&mut self, axis: usize, increase_only: bool) {
        let max = self.max;
        self.desaturate_within(axis, increase_only, &max);
    }

    /// `mixYaw`: yaw added, desaturated against a maximum raised by the yaw margin, then
    /// thrust only reduced.
    fn mix_yaw(&mut self, yaw_sp: f64) {
        let mix = self.mix;
        if let Some(yaw) = mix.get(YAW) {
            self.add(yaw_sp, yaw);
        }
        let mut raised = self.max;
        for (hi, lo) in raised.iter_mut().zip(&self.min) {
            *hi += (*hi - lo) * MINIMUM_YAW_MARGIN;
        }
        self.desaturate_within(YAW, false, &raised);
        self.desaturate(FZ, true);
    }
}

impl Law for SequentialDesaturation {
    fn vehicle(&self) -> &Multirotor {
        &self.vehicle
    }
    fn nominal(&self) -> &Multirotor {
        &self.nominal
    }
    fn refit(&mut self, vehicle: Multirotor) -> Result<(), MultirotorError> {
        // PX4 on a motor failure: new pseudo-inverse, same normalisation scale.
        self.mix = normalised(raw_mix(&vehicle, &self.span), &self.scale);
        self.divisors = divisors(&self.mix, vehicle.n());
        self.offset = vehicle.wrench(vehicle.lower());
        self.vehicle = vehicle;
        Ok(())
    }
    fn solve(
        &mut self,
        command: &[f64; 4],
        lower: &[f64],
        upper: &[f64],
        u: &mut [f64],
    ) -> Result<(), MultirotorError> {
        let n = self.vehicle.n();
        let base = self.vehicle.lower();
        let mut px4 = Px4 {
            n,
            a: [0.0; MAX_ROTORS],
            min: [0.0; MAX_ROTORS],
            max: [0.0; MAX_ROTORS],
            mix: &self.mix,
            divisors: &self.divisors,
        };
        let limits = lower.iter().zip(upper).zip(base).zip(&self.inv_span);
        for ((((&lo, &hi), &b), &inv), (min, max)) in
            limits.zip(px4.min.iter_mut().zip(px4.max.iter_mut()))
        {
            *min = (lo - b) * inv;
            *max = (hi - b) * inv;
        }
        let [thrust_z, roll, pitch, yaw] = self.px4_setpoint(command);
        // Trim 0: a = mix (c − 0); yaw here only with yaw airmode.
        let yaw_now = if self.airmode == Airmode::RollPitchYaw {
            yaw
        } else {
            0.0
        };
        let [m_z, m_r, m_p, m_y] = &self.mix;
        let columns = m_z.iter().zip(m_r).zip(m_p.iter().zip(m_y));
        for (a, ((z, r), (p, y))) in px4.a.iter_mut().zip(columns).take(n) {
            *a = r * roll + p * pitch + z * thrust_z + y * yaw_now;
        }
        match self.airmode {
            Airmode::Disabled => {
                px4.desaturate(FZ, true);
                px4.desaturate(ROLL, false);
                px4.desaturate(PITCH, false);
                px4.mix_yaw(yaw);
            }
            Airmode::RollPitch => {
                px4.desaturate(FZ, false);
                px4.mix_yaw(yaw);
            }
            Airmode::RollPitchYaw => {
                px4.desaturate(FZ, false);
                px4.desaturate(YAW, false);
            }
        }
        // Back to u = lower + D a (the driver clips to the bounds, PX4's clipActuatorSetpoint).
        for (((x, a), d), b) in u.iter_mut().zip(&px4.a).zip(&self.span).zip(base) {
            *x = b + d * a;
        }
        Ok(())
    }
}

impl Method for SequentialDesaturation {
    const SETTINGS: &'static [Spec] = &[Spec {
        name: "airmode",
        kind: Kind::Name(&Airmode::NAMES),
        default: Setting::Name("disabled"),
    }];
    fn build(vehicle: &Multirotor, settings: &[Setting]) -> Result<Self, MultirotorError> {
        let airmode = match settings.first() {
            Some(Setting::Name(name)) => Airmode::from_name(name)?,
            _ => {
                return Err(MultirotorError::UnknownOption {
                    name: "airmode",
                    expected: "a name: \"disabled\", \"roll-pitch\" or \"roll-pitch-yaw\"",
                })
            }
        };
        Ok(Self::new(vehicle, airmode))
    }
    fn settings(&self) -> Vec<Setting> {
        vec![Setting::Name(self.airmode.name())]
    }
}

#[cfg(test)]
#[allow(clippy::indexing_slicing, clippy::unwrap_used)]
mod tests {
    use super::*;

    /// PX4's `computeDesaturationGain` as written there: one division per saturated rotor.
    fn px4_gain(vector: &Column, a: &Column, min: &Column, max: &Column, n: usize) -> f64 {
        let (mut k_min, mut k_max) = (0.0f64, 0.0f64);
        for j in 0..n {
            if vector[j].abs() < FLT_EPSILON {
                continue;
            }
            let limit = if a[j] < min[j] {
                min[j]
            } else if a[j] > max[j] {
                max[j]
            } else {
                continue;
            };
            let k = (limit - a[j]) / vector[j];
            k_min = k_min.min(k);
            k_max = k_max.max(k);
        }
        k_min + k_max
    }

    proptest::proptest! {
        /// Both ways of dividing give PX4's gain bit for bit: a column of one magnitude
        /// (signs, unused entries and padding included) and a general one.
        #[test]
        fn the_gain_is_px4s_bit_for_bit(
            n in 4usize..=MAX_ROTORS,
            c in 1e-3f64..10.0,
            pattern in proptest::collection::vec(0u8..4, MAX_ROTORS),
            spread in proptest::collection::vec(0.5f64..2.0, MAX_ROTORS),
            a in proptest::collection::vec(-3.0f64..3.0, MAX_ROTORS),
            lo in proptest::collection::vec(-1.0f64..0.5, MAX_ROTORS),
            width in proptest::collection::vec(0.0f64..1.5, MAX_ROTORS),
        ) {
            // Entry per rotor: +c, −c, 0 or below FLT_EPSILON; zero past n.
            let common: Column = core::array::from_fn(|j| match (j < n, pattern[j]) {
                (false, _) => 0.0,
                (_, 0) => c,
                (_, 1) => -c,
                (_, 2) => 0.0,
                _ => 1e-9,
            });
            let general: Column = core::array::from_fn(|j| common[j] * spread[j]);
            let state: Column = core::array::from_fn(|j| if j < n { a[j] } else { 0.0 });
            let min: Column = core::array::from_fn(|j| if j < n { lo[j] } else { 0.0 });
            let max: Column = core::array::from_fn(|j| if j < n { lo[j] + width[j] } else { 0.0 });
            for column in [common, general] {
                let mix = [column; 4];
                let divisors = divisors(&mix, n);
                let px4 = Px4 { n, a: state, min, max, mix: &mix, divisors: &divisors };
                let want = px4_gain(&column, &state, &min, &max, n);
                proptest::prop_assert_eq!(px4.gain(0, &max).to_bits(), want.to_bits());
            }
            proptest::prop_assert!(divisors(&[common; 4], n)[0].common == c || pattern[..n].iter().all(|&p| p >= 2));
        }
    }
}
