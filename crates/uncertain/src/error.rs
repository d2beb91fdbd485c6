//! The error type of the `uncertain` crate.

use dscale::DscaleError;
use mu::MuError;
use statespace::SsError;

/// Everything that can go wrong when building or analysing uncertain models.
///
/// Bad input comes back as an error; analysis outcomes (a margin below one, a large bound gap)
/// are reported in the result structs.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum UncertainError {
    /// A state-space error from `statespace` (sizes, time domains, ill-posed loops, …).
    #[error(transparent)]
    Ss(#[from] SsError),
    /// A μ computation failed (`mu`).
    #[error(transparent)]
    Mu(#[from] MuError),
    /// A block-structure error from `dscale`.
    #[error(transparent)]
    Dscale(#[from] DscaleError),
    /// An atom's definition is invalid (non-finite nominal, empty or inverted range, …).
    #[error("uncertain atom `{name}`: {problem}")]
    BadAtom {
        /// The atom's name.
        name: String,
        /// What is wrong, in words.
        problem: String,
    },
    /// Two different atoms share one name (a name identifies one uncertainty).
    #[error("two different uncertain atoms are both named `{name}`: {first} and {second}")]
    AtomConflict {
        /// The shared name.
        name: String,
        /// The first definition, in words.
        first: String,
        /// The second definition, in words.
        second: String,
    },
    /// Sizes of the operands do not fit.
    #[error("{op}: {detail}")]
    Dimension {
        /// The operation.
        op: &'static str,
        /// The sizes that do not fit.
        detail: String,
    },
    /// A value given to `usubs` names no atom of the model.
    #[error("no uncertain atom named `{name}` in the model (its atoms are: {known})")]
    UnknownAtom {
        /// The name given.
        name: String,
        /// The model's atom names, comma separated.
        known: String,
    },
    /// A substituted value does not fit its atom (wrong kind or size, or not finite).
    #[error("value for atom `{name}`: {problem}")]
    BadValue {
        /// The atom's name.
        name: String,
        /// What is wrong, in words.
        problem: String,
    },
    /// The nominal closed loop (Δ = 0) of a robust-analysis problem is not stable, so the
    /// stability margin is zero by definition.
    #[error(
        "the nominal system (all uncertainty at zero) is not stable: pole {pole_re} + {pole_im}i"
    )]
    NominallyUnstable {
        /// Real part of the least stable nominal pole.
        pole_re: f64,
        /// Imaginary part of that pole.
        pole_im: f64,
    },
    /// An invalid option or argument (e.g. a non-positive count).
    #[error("{0}")]
    InvalidArgument(String),
}

/// Result alias of the crate.
pub type Result<T> = std::result::Result<T, UncertainError>;
