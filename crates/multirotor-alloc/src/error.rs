use core::fmt;

/// Everything that can go wrong, as values: the crate never panics on bad input.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MultirotorError {
    /// A vehicle, allocator or bound parameter is out of its domain.
    InvalidParameter {
        /// The parameter's name.
        name: &'static str,
        /// The rotor (or entry) index, for per-rotor parameters.
        index: Option<usize>,
        /// The value given.
        value: f64,
        /// What the value must satisfy.
        requirement: &'static str,
    },
    /// The rotor count is outside `4..=MAX_ROTORS`.
    RotorCount {
        /// The count given.
        n: usize,
    },
    /// A slice has the wrong length.
    LengthMismatch {
        /// What the slice is.
        name: &'static str,
        /// The length required.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// A command holds NaN or an infinity.
    NonFiniteInput {
        /// Row of the batch (0 for a single command).
        row: usize,
        /// Component within the row.
        component: usize,
    },
    /// A setting is not one of its allowed names.
    UnknownOption {
        /// The setting's name.
        name: &'static str,
        /// The allowed values.
        expected: &'static str,
    },
    /// A numerical solver failed on a command (a bug or a pathological vehicle).
    SolverFailed {
        /// The method.
        method: &'static str,
        /// Why.
        reason: &'static str,
    },
}

impl fmt::Display for MultirotorError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::InvalidParameter {
                name,
                index,
                value,
                requirement,
            } => {
                write!(f, "invalid parameter {name}")?;
                if let Some(i) = index {
                    write!(f, "[{i}]")?;
                }
                write!(f, " = {value}: must be {requirement}")
            }
            Self::RotorCount { n } => write!(
                f,
                "the vehicle has {n} rotors: between 4 and {} are supported",
                crate::MAX_ROTORS
            ),
            Self::LengthMismatch {
                name,
                expected,
                got,
            } => write!(f, "{name} has length {got}, expected {expected}"),
            Self::NonFiniteInput { row, component } => write!(
                f,
                "command row {row}, component {component} is not finite (NaN or inf)"
            ),
            Self::UnknownOption { name, expected } => {
                write!(f, "unknown {name}: expected {expected}")
            }
            Self::SolverFailed { method, reason } => write!(f, "{method} failed: {reason}"),
        }
    }
}

impl std::error::Error for MultirotorError {}

impl MultirotorError {
    pub(crate) fn invalid(
        name: &'static str,
        index: Option<usize>,
        value: f64,
        requirement: &'static str,
    ) -> Self {
        Self::InvalidParameter {
            name,
            index,
            value,
            requirement,
        }
    }
}
