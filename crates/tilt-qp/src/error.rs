use core::fmt;

/// Everything that can go wrong, as values: the crate never panics on bad input.
#[derive(Debug, Clone, PartialEq)]
pub enum TiltError {
    /// A vehicle, rotor or allocator parameter, or a quantity derived from them, is out of
    /// its domain.
    InvalidParameter {
        /// The parameter's or derived quantity's name (with the rotor's index where it is
        /// per rotor).
        name: String,
        /// The offending value: `{:?}` of a number, or a short description of a vector or
        /// matrix.
        value: String,
        /// What it must satisfy.
        requirement: &'static str,
    },
    /// `Γ` does not have rank 6: the layout is not fully actuated.
    RankDeficient {
        /// The numerical rank found.
        rank: usize,
    },
    /// A command holds NaN or an infinity.
    NonFiniteInput {
        /// Row of the batch (0 for a single command).
        row: usize,
        /// Component within the row.
        component: usize,
    },
    /// The SVD of `Γ` did not converge within its iteration limit (only a pathologically
    /// scaled layout could cause it).
    SvdNotConverged {
        /// The limit reached.
        iterations: usize,
    },
    /// Clarabel, or the pseudo-inverse, refused its data at set-up (a bug if it ever happens:
    /// the data is built here and checked).
    Setup(String),
}

impl TiltError {
    /// A parameter whose value prints with `{:?}` (numbers).
    pub(crate) fn invalid(
        name: impl Into<String>,
        value: impl fmt::Debug,
        requirement: &'static str,
    ) -> Self {
        Self::described(name, format!("{value:?}"), requirement)
    }

    /// A parameter whose value is described in words (vectors, matrices).
    pub(crate) fn described(
        name: impl Into<String>,
        value: impl Into<String>,
        requirement: &'static str,
    ) -> Self {
        Self::InvalidParameter {
            name: name.into(),
            value: value.into(),
            requirement,
        }
    }
}

impl fmt::Display for TiltError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::InvalidParameter {
                name,
                value,
                requirement,
            } => write!(f, "invalid parameter {name} = {value}: must be {requirement}"),
            Self::RankDeficient { rank } => write!(
                f,
                "the effectiveness matrix has rank {rank}, not 6: the rotor layout is not fully actuated"
            ),
            Self::NonFiniteInput { row, component } => {
                write!(f, "command row {row}, component {component} is not finite (NaN or inf)")
            }
            Self::SvdNotConverged { iterations } => write!(
                f,
                "the SVD of the effectiveness matrix did not converge within {iterations} iterations"
            ),
            Self::Setup(msg) => write!(f, "solver set-up failed: {msg}"),
        }
    }
}

impl std::error::Error for TiltError {}
