//! What a method declares so that bindings can build it generically: its name, its settings
//! (name, kind, default) and a constructor from them. A binding then needs no code of its
//! own per method.

use crate::allocate::Law;
use crate::error::MultirotorError;
use crate::vehicle::{Multirotor, MAX_ROTORS};

/// The kind of a setting, which the binding reads and validates its type by.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kind {
    /// A real number.
    Real,
    /// A non-negative integer up to `u32::MAX`.
    Integer,
    /// One of the listed names.
    Name(&'static [&'static str]),
    /// Up to `MAX_ROTORS` real numbers (the method checks the length).
    Vector,
}

/// A setting's value (or `Unset` for an optional one not given).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Setting {
    /// Not given (allowed only where the default is `Unset`).
    Unset,
    /// A real number.
    Real(f64),
    /// An integer.
    Integer(u32),
    /// A name among the kind's.
    Name(&'static str),
    /// `len` real numbers.
    Vector {
        /// The values, `len` used.
        values: [f64; MAX_ROTORS],
        /// How many.
        len: usize,
    },
}

impl Setting {
    /// A vector setting from a slice (`None` if longer than `MAX_ROTORS`).
    pub fn vector(values: &[f64]) -> Option<Self> {
        let mut v = [0.0; MAX_ROTORS];
        if values.len() > MAX_ROTORS {
            return None;
        }
        v.iter_mut().zip(values).for_each(|(d, s)| *d = *s);
        Some(Self::Vector {
            values: v,
            len: values.len(),
        })
    }
}

/// One setting of a method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spec {
    /// Its keyword.
    pub name: &'static str,
    /// Its kind.
    pub kind: Kind,
    /// Its default (`Unset`: optional, absent by default).
    pub default: Setting,
}

/// An allocation method buildable from its settings.
pub trait Method: Law + Sized {
    /// The settings, in constructor order.
    const SETTINGS: &'static [Spec];
    /// Builds the method for `vehicle` from `settings` (one per [`Self::SETTINGS`], in order,
    /// of the declared kinds); checks their domains.
    fn build(vehicle: &Multirotor, settings: &[Setting]) -> Result<Self, MultirotorError>;
    /// The settings it was built with (for pickling and `repr`), in order.
    fn settings(&self) -> Vec<Setting>;
}
