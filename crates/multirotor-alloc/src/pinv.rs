//! The pseudo-inverse allocator: `u = A⁺ v`, then clipping (the classical allocator, CCA,
//! for any vehicle; eq. 9 of Ducard & Hua 2023 for the hexacopter).

use crate::allocate::Law;
use crate::error::MultirotorError;
use crate::method::{Method, Setting, Spec};
use crate::rank::{prioritized_inverse, PrioritizedInverse};
use crate::vehicle::Multirotor;

/// `u = A⁺ v` clipped to the bounds. On a rank-deficient `A` the axes it cannot produce are
/// dropped ([`prioritized_inverse`]): the others are then exact before clipping and the
/// gains stay bounded, instead of inverting a near-singular matrix.
#[derive(Debug, Clone)]
pub struct PseudoInverse {
    nominal: Multirotor,
    vehicle: Multirotor,
    inverse: PrioritizedInverse,
}

impl PseudoInverse {
    /// The allocator for `vehicle`.
    pub fn new(vehicle: &Multirotor) -> Self {
        Self {
            nominal: *vehicle,
            vehicle: *vehicle,
            inverse: prioritized_inverse(vehicle),
        }
    }

    /// The gains `P` (`u = P v`, row per rotor).
    pub fn inverse(&self) -> &PrioritizedInverse {
        &self.inverse
    }
}

impl Law for PseudoInverse {
    fn vehicle(&self) -> &Multirotor {
        &self.vehicle
    }
    fn nominal(&self) -> &Multirotor {
        &self.nominal
    }
    fn refit(&mut self, vehicle: Multirotor) -> Result<(), MultirotorError> {
        self.inverse = prioritized_inverse(&vehicle);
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
        for (x, gains) in u.iter_mut().zip(&self.inverse.gains) {
            *x = gains.iter().zip(command).map(|(g, v)| g * v).sum();
        }
        Ok(())
    }
}

impl Method for PseudoInverse {
    const SETTINGS: &'static [Spec] = &[];
    fn build(vehicle: &Multirotor, _settings: &[Setting]) -> Result<Self, MultirotorError> {
        Ok(Self::new(vehicle))
    }
    fn settings(&self) -> Vec<Setting> {
        Vec::new()
    }
}
