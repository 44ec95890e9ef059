//! The common frames, with the rotor numbering and spin directions of PX4's airframe
//! reference (its geometry files `src/lib/mixer/MultirotorMixer/geometries/*.toml`; see
//! `docs/conventions.md`, "General multirotor").

use core::f64::consts::FRAC_1_SQRT_2 as H;

use crate::error::MultirotorError;
use crate::vehicle::{Multirotor, MAX_ROTORS};

const S3: f64 = 0.866_025_403_784_438_6; // √3/2
const C8: f64 = 0.923_879_532_511_286_7; // cos 22.5°
const S8: f64 = 0.382_683_432_365_089_8; // sin 22.5°
const CCW: f64 = 1.0;
const CW: f64 = -1.0;

/// A common multirotor frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Frame {
    /// Quadrotor ×, PX4 `quad_x` (key `4x`).
    QuadX,
    /// Quadrotor +, PX4 `quad_plus` (`4+`).
    QuadPlus,
    /// Hexarotor ×, PX4 `hex_x` (`6x`).
    HexX,
    /// Hexarotor +, PX4 `hex_plus` (`6+`).
    HexPlus,
    /// Octorotor ×, PX4 `octa_x` (`8x`).
    OctoX,
    /// Coaxial X8 (octo coax), PX4 `octa_cox` (`8c`): rotors 1–4 on top, 5–8 below.
    CoaxialX8,
}

type Rotor = ([f64; 3], f64);

impl Frame {
    /// Every frame.
    pub const ALL: [Frame; 6] = [
        Frame::QuadX,
        Frame::QuadPlus,
        Frame::HexX,
        Frame::HexPlus,
        Frame::OctoX,
        Frame::CoaxialX8,
    ];

    /// The frame's name in the bindings (`"quad_x"`, …).
    pub const fn name(self) -> &'static str {
        match self {
            Frame::QuadX => "quad_x",
            Frame::QuadPlus => "quad_plus",
            Frame::HexX => "hex_x",
            Frame::HexPlus => "hex_plus",
            Frame::OctoX => "octo_x",
            Frame::CoaxialX8 => "coaxial_x8",
        }
    }

    /// Rotor positions (FRD, for a unit arm) and spins (`+1` counter-clockwise seen from
    /// above), in PX4's motor order.
    pub const fn rotors(self) -> &'static [Rotor] {
        match self {
            Frame::QuadX => &[
                ([H, H, 0.0], CCW),
                ([-H, -H, 0.0], CCW),
                ([H, -H, 0.0], CW),
                ([-H, H, 0.0], CW),
            ],
            Frame::QuadPlus => &[
                ([0.0, 1.0, 0.0], CCW),
                ([0.0, -1.0, 0.0], CCW),
                ([1.0, 0.0, 0.0], CW),
                ([-1.0, 0.0, 0.0], CW),
            ],
            Frame::HexX => &[
                ([0.0, 1.0, 0.0], CW),
                ([0.0, -1.0, 0.0], CCW),
                ([S3, -0.5, 0.0], CW),
                ([-S3, 0.5, 0.0], CCW),
                ([S3, 0.5, 0.0], CCW),
                ([-S3, -0.5, 0.0], CW),
            ],
            Frame::HexPlus => &[
                ([1.0, 0.0, 0.0], CW),
                ([-1.0, 0.0, 0.0], CCW),
                ([-0.5, -S3, 0.0], CW),
                ([0.5, S3, 0.0], CCW),
                ([0.5, -S3, 0.0], CCW),
                ([-0.5, S3, 0.0], CW),
            ],
            Frame::OctoX => &[
                ([C8, S8, 0.0], CW),
                ([-C8, -S8, 0.0], CW),
                ([S8, C8, 0.0], CCW),
                ([-C8, S8, 0.0], CCW),
                ([C8, -S8, 0.0], CCW),
                ([-S8, -C8, 0.0], CCW),
                ([S8, -C8, 0.0], CW),
                ([-S8, C8, 0.0], CW),
            ],
            // PX4 puts the top rotors 0.1 arm above the bottom ones; z does not enter `A`.
            Frame::CoaxialX8 => &[
                ([H, H, -0.1], CCW),
                ([H, -H, -0.1], CW),
                ([-H, -H, -0.1], CCW),
                ([-H, H, -0.1], CW),
                ([H, -H, 0.1], CCW),
                ([H, H, 0.1], CW),
                ([-H, H, 0.1], CCW),
                ([-H, -H, 0.1], CW),
            ],
        }
    }
}

impl Multirotor {
    /// A preset frame with arm length `arm` (m, centre to rotor axis) and identical rotors
    /// (see [`Multirotor::from_rotors`]).
    pub fn preset(
        frame: Frame,
        arm: f64,
        kf: f64,
        km: f64,
        omega_min: f64,
        omega_max: f64,
    ) -> Result<Self, MultirotorError> {
        if !(arm.is_finite() && arm > 0.0) {
            return Err(MultirotorError::invalid("arm", None, arm, "finite and > 0"));
        }
        let rotors = frame.rotors();
        let mut positions = [[0.0; 3]; MAX_ROTORS];
        let mut spins = [0.0; MAX_ROTORS];
        for ((p, s), (pos, spin)) in positions.iter_mut().zip(&mut spins).zip(rotors) {
            *p = pos.map(|x| x * arm);
            *s = *spin;
        }
        let n = rotors.len();
        Self::from_rotors(
            positions.get(..n).unwrap_or(&[]),
            spins.get(..n).unwrap_or(&[]),
            kf,
            km,
            omega_min,
            omega_max,
        )
    }
}
