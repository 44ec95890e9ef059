use core::fmt;

/// Everything that can go wrong, as values: the crate never panics on bad input.
#[derive(Debug, Clone, PartialEq)]
pub enum TiltError {
    /// A vehicle, rotor or allocator parameter is out of its domain.
    InvalidParameter {
        /// The parameter's name (with the rotor's index where it is per rotor).
        name: String,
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
    /// Clarabel refused the problem at set-up (a bug if it ever happens: the data is built
    /// here and checked).
    Setup(String),
}

impl TiltError {
    pub(crate) fn invalid(name: impl Into<String>, requirement: &'static str) -> Self {
        Self::InvalidParameter {
            name: name.into(),
            requirement,
        }
    }
}

impl fmt::Display for TiltError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::InvalidParameter { name, requirement } => {
                write!(f, "invalid parameter {name}: must be {requirement}")
            }
            Self::RankDeficient { rank } => write!(
                f,
                "the effectiveness matrix has rank {rank}, not 6: the rotor layout is not fully actuated"
            ),
            Self::NonFiniteInput { row, component } => {
                write!(f, "command row {row}, component {component} is not finite (NaN or inf)")
            }
            Self::Setup(msg) => write!(f, "solver set-up failed: {msg}"),
        }
    }
}

impl std::error::Error for TiltError {}
