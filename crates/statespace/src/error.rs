//! The error type of the `statespace` crate.

use linalg::LinalgError;

/// Everything that can go wrong when building, combining or analysing LTI models.
/// Messages carry sizes and signal names so the user sees what did not fit.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SsError {
    /// Matrix sizes do not fit together, e.g. "B has 3 rows but A is 2×2".
    #[error("{0}")]
    Dimension(String),
    /// Two systems with different time domains (continuous vs discrete, or different
    /// sample times) were combined.
    #[error("cannot combine a {left} system with a {right} system")]
    TimeDomainMismatch {
        /// Time domain of the left operand, in words.
        left: String,
        /// Time domain of the right operand, in words.
        right: String,
    },
    /// A sample time that is not finite and positive.
    #[error("sample time must be finite and positive, got {0}")]
    BadSampleTime(f64),
    /// A feedback or LFT interconnection whose algebraic loop `I − D₁D₂` is singular
    /// (the interconnection is not well posed).
    #[error("the interconnection is not well posed: {what} is singular")]
    IllPosed {
        /// Which matrix is singular (e.g. "I + D1·D2").
        what: String,
    },
    /// A system whose D matrix must be invertible (inverse) is not.
    #[error("{0}")]
    NotInvertible(String),
    /// A transfer function that is not proper (numerator degree above denominator degree)
    /// cannot be realised in state space.
    #[error(
        "transfer function {row},{col} is improper: numerator degree {num_degree} > denominator degree {den_degree}"
    )]
    Improper {
        /// Output index.
        row: usize,
        /// Input index.
        col: usize,
        /// Numerator degree.
        num_degree: usize,
        /// Denominator degree.
        den_degree: usize,
    },
    /// A denominator polynomial that is identically zero.
    #[error("transfer function {row},{col} has a zero denominator")]
    ZeroDenominator {
        /// Output index.
        row: usize,
        /// Input index.
        col: usize,
    },
    /// A signal name that no block provides or no input list contains.
    #[error("signal `{name}` {problem}")]
    Signal {
        /// The signal's name.
        name: String,
        /// What is wrong with it ("is never driven", "is driven by two blocks: …", …).
        problem: String,
    },
    /// An argument outside its allowed range (a negative time step, an empty grid, …).
    #[error("{0}")]
    InvalidArgument(String),
    /// The system has a pole at the evaluation point (DC gain at `s = 0` / `z = 1`, or a
    /// frequency-response grid point), so its value there is infinite.
    #[error("the system has a pole at {point}: its response there is infinite")]
    PoleAt {
        /// The point in words, e.g. "s = 0" or "ω = 2 rad/s (s = 2j)".
        point: String,
    },
    /// A discrete system has no continuous-time equivalent for the requested method (`d2c`),
    /// e.g. an eigenvalue of `A_d` on the closed negative real axis (zoh) or at `z = −1` (tustin).
    #[error("no continuous-time equivalent: {reason}")]
    NoContinuousEquivalent {
        /// Why, in words.
        reason: String,
    },
    /// A dense decomposition from faer (SVD, eigenvalues) reached its iteration limit.
    #[error("{what} did not converge")]
    NoConvergence {
        /// Which decomposition, e.g. "SVD of the staircase block (4×2)".
        what: String,
    },
    /// A linear-algebra kernel failed.
    #[error(transparent)]
    Linalg(#[from] LinalgError),
    /// A matrix-equation solver (Lyapunov/Gramian, Riccati) failed.
    #[error(transparent)]
    Riccati(#[from] riccati::RiccatiError),
}

/// Result alias of the crate.
pub type Result<T, E = SsError> = std::result::Result<T, E>;
