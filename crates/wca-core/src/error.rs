use core::fmt;

/// Everything that can go wrong, as values: the crate never panics on bad input.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AllocError {
    /// A vehicle or allocator parameter is out of its domain.
    InvalidParameter {
        /// The parameter's name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What the value must satisfy.
        requirement: &'static str,
    },
    /// The yaw reserve leaves no thrust range (Section VI: `T̄_min < T̄_max` is needed).
    YawReserveTooLarge {
        /// The requested reserve `N_max` in N·m.
        yaw_reserve: f64,
        /// The largest yaw torque the vehicle can produce, eq. (8); the reserve must be below it.
        limit: f64,
    },
    /// The WCA mode is neither `"interpolated"` nor `"edge"`.
    UnknownMode,
    /// A command (or queried thrust) holds NaN or an infinity.
    NonFiniteInput {
        /// Row of the batch (0 for a single command).
        row: usize,
        /// Component within the row.
        component: usize,
    },
    /// A scalar input (such as the thrust queried by [`reachable`](crate::reachable)) is NaN
    /// or an infinity.
    NonFiniteValue {
        /// The input's name.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// A batch's input and output slices differ in length.
    LengthMismatch {
        /// Rows in the commands.
        expected: usize,
        /// Rows in the offending output.
        got: usize,
    },
}

impl fmt::Display for AllocError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::InvalidParameter {
                name,
                value,
                requirement,
            } => {
                write!(
                    f,
                    "invalid parameter {name} = {value}: must be {requirement}"
                )
            }
            Self::YawReserveTooLarge { yaw_reserve, limit } => write!(
                f,
                "yaw_reserve = {yaw_reserve} N·m leaves no thrust range: \
                 it must be below the vehicle's maximum yaw torque {limit} N·m"
            ),
            Self::UnknownMode => {
                write!(f, "unknown WCA mode: expected \"interpolated\" or \"edge\"")
            }
            Self::NonFiniteInput { row, component } => {
                write!(
                    f,
                    "command row {row}, component {component} is not finite (NaN or inf)"
                )
            }
            Self::NonFiniteValue { name, value } => {
                write!(f, "{name} = {value} is not finite")
            }
            Self::LengthMismatch { expected, got } => {
                write!(f, "batch output holds {got} rows, the commands {expected}")
            }
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for AllocError {}
