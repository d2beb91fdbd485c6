//! The state-space model `Ss`:
//!
//! $$ \dot x = A x + B u,\quad y = C x + D u $$
//! (or $x_{k+1} = A x_k + B u_k$ for a discrete system with sample time `ts`),
//! with named input and output signals.
//!
//! Invariant: the four matrices always fit (`A` is n×n, `B` n×m, `C` p×n, `D` p×m) and there
//! are exactly `m` input names and `p` output names. Every constructor checks this, so code
//! holding an `Ss` never re-checks it.

use crate::error::{Result, SsError};
use faer::{Mat, MatRef};

/// Time domain of a model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Time {
    /// Continuous time (Laplace variable `s`).
    Continuous,
    /// Discrete time with sample time `ts` seconds (variable `z`).
    Discrete {
        /// Sample time in seconds (finite, positive).
        ts: f64,
    },
}

impl Time {
    /// Returns an error unless `self` and `other` are the same time domain.
    pub fn check_same(self, other: Time) -> Result<Time> {
        match (self, other) {
            (Time::Continuous, Time::Continuous) => Ok(self),
            (Time::Discrete { ts: a }, Time::Discrete { ts: b })
                if (a - b).abs() <= crate::tol::SAMPLE_TIME_MATCH * a.abs().max(b.abs()) =>
            {
                Ok(self)
            }
            _ => Err(SsError::TimeDomainMismatch {
                left: self.to_string(),
                right: other.to_string(),
            }),
        }
    }

    /// `true` for a discrete-time domain.
    pub fn is_discrete(self) -> bool {
        matches!(self, Time::Discrete { .. })
    }
}

impl std::fmt::Display for Time {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Time::Continuous => write!(f, "continuous-time"),
            Time::Discrete { ts } => write!(f, "discrete-time (ts = {ts})"),
        }
    }
}

/// A linear time-invariant model in state-space form with named signals.
#[derive(Debug, Clone, PartialEq)]
pub struct Ss {
    a: Mat<f64>,
    b: Mat<f64>,
    c: Mat<f64>,
    d: Mat<f64>,
    time: Time,
    inputs: Vec<String>,
    outputs: Vec<String>,
}

fn shape(m: MatRef<'_, f64>) -> String {
    format!("{}×{}", m.nrows(), m.ncols())
}

/// Default signal names `prefix1, prefix2, …`.
pub(crate) fn default_names(prefix: &str, n: usize) -> Vec<String> {
    (1..=n).map(|i| format!("{prefix}{i}")).collect()
}

impl Ss {
    /// A continuous-time model from its four matrices. Inputs are named `u1, u2, …` and
    /// outputs `y1, y2, …`.
    ///
    /// # Errors
    /// [`SsError::Dimension`] when the sizes do not fit, e.g. "B has 3 rows but A is 2×2".
    pub fn new(a: Mat<f64>, b: Mat<f64>, c: Mat<f64>, d: Mat<f64>) -> Result<Ss> {
        Self::with_time(a, b, c, d, Time::Continuous)
    }

    /// A discrete-time model with sample time `ts`.
    ///
    /// # Errors
    /// As [`Ss::new`], plus [`SsError::BadSampleTime`] unless `ts` is finite and positive.
    pub fn new_discrete(a: Mat<f64>, b: Mat<f64>, c: Mat<f64>, d: Mat<f64>, ts: f64) -> Result<Ss> {
        Self::with_time(a, b, c, d, Time::Discrete { ts })
    }

    /// A model in the given time domain.
    ///
    /// # Errors
    /// As [`Ss::new`] and [`Ss::new_discrete`].
    pub fn with_time(a: Mat<f64>, b: Mat<f64>, c: Mat<f64>, d: Mat<f64>, time: Time) -> Result<Ss> {
        if let Time::Discrete { ts } = time
            && !(ts.is_finite() && ts > 0.0)
        {
            return Err(SsError::BadSampleTime(ts));
        }
        let n = a.nrows();
        if a.ncols() != n {
            return Err(SsError::Dimension(format!(
                "A must be square but is {}",
                shape(a.as_ref())
            )));
        }
        if b.nrows() != n {
            return Err(SsError::Dimension(format!("B has {} rows but A is {n}×{n}", b.nrows())));
        }
        if c.ncols() != n {
            return Err(SsError::Dimension(format!(
                "C has {} columns but A is {n}×{n}",
                c.ncols()
            )));
        }
        if d.nrows() != c.nrows() || d.ncols() != b.ncols() {
            return Err(SsError::Dimension(format!(
                "D is {} but C is {} and B is {} (D must be {}×{})",
                shape(d.as_ref()),
                shape(c.as_ref()),
                shape(b.as_ref()),
                c.nrows(),
                b.ncols()
            )));
        }
        for (what, m) in [("A", &a), ("B", &b), ("C", &c), ("D", &d)] {
            linalg::error::check_finite(what, m.as_ref())?;
        }
        let inputs = default_names("u", b.ncols());
        let outputs = default_names("y", c.nrows());
        Ok(Ss { a, b, c, d, time, inputs, outputs })
    }

    /// A static gain `y = D u` (no states).
    pub fn gain(d: Mat<f64>) -> Ss {
        let (p, m) = (d.nrows(), d.ncols());
        Ss {
            a: Mat::zeros(0, 0),
            b: Mat::zeros(0, m),
            c: Mat::zeros(p, 0),
            d,
            time: Time::Continuous,
            inputs: default_names("u", m),
            outputs: default_names("y", p),
        }
    }

    /// Renames the inputs.
    ///
    /// # Errors
    /// [`SsError::Dimension`] when the number of names is not the number of inputs.
    pub fn with_input_names<S: Into<String>>(
        mut self,
        names: impl IntoIterator<Item = S>,
    ) -> Result<Ss> {
        let names: Vec<String> = names.into_iter().map(Into::into).collect();
        if names.len() != self.ninputs() {
            return Err(SsError::Dimension(format!(
                "{} input names given for a system with {} inputs",
                names.len(),
                self.ninputs()
            )));
        }
        self.inputs = names;
        Ok(self)
    }

    /// Renames the outputs.
    ///
    /// # Errors
    /// [`SsError::Dimension`] when the number of names is not the number of outputs.
    pub fn with_output_names<S: Into<String>>(
        mut self,
        names: impl IntoIterator<Item = S>,
    ) -> Result<Ss> {
        let names: Vec<String> = names.into_iter().map(Into::into).collect();
        if names.len() != self.noutputs() {
            return Err(SsError::Dimension(format!(
                "{} output names given for a system with {} outputs",
                names.len(),
                self.noutputs()
            )));
        }
        self.outputs = names;
        Ok(self)
    }

    /// The same matrices in another time domain (no conversion: see `c2d`/`d2c` for that).
    ///
    /// # Errors
    /// [`SsError::BadSampleTime`] for a bad discrete sample time.
    pub fn with_time_domain(mut self, time: Time) -> Result<Ss> {
        if let Time::Discrete { ts } = time
            && !(ts.is_finite() && ts > 0.0)
        {
            return Err(SsError::BadSampleTime(ts));
        }
        self.time = time;
        Ok(self)
    }

    /// State matrix `A` (n×n).
    pub fn a(&self) -> MatRef<'_, f64> {
        self.a.as_ref()
    }
    /// Input matrix `B` (n×m).
    pub fn b(&self) -> MatRef<'_, f64> {
        self.b.as_ref()
    }
    /// Output matrix `C` (p×n).
    pub fn c(&self) -> MatRef<'_, f64> {
        self.c.as_ref()
    }
    /// Feedthrough matrix `D` (p×m).
    pub fn d(&self) -> MatRef<'_, f64> {
        self.d.as_ref()
    }
    /// Time domain.
    pub fn time(&self) -> Time {
        self.time
    }
    /// Number of states `n`.
    pub fn nstates(&self) -> usize {
        self.a.nrows()
    }
    /// Number of inputs `m`.
    pub fn ninputs(&self) -> usize {
        self.b.ncols()
    }
    /// Number of outputs `p`.
    pub fn noutputs(&self) -> usize {
        self.c.nrows()
    }
    /// Input signal names.
    pub fn input_names(&self) -> &[String] {
        &self.inputs
    }
    /// Output signal names.
    pub fn output_names(&self) -> &[String] {
        &self.outputs
    }
    /// Consumes the model and returns `(A, B, C, D)`.
    pub fn into_matrices(self) -> (Mat<f64>, Mat<f64>, Mat<f64>, Mat<f64>) {
        (self.a, self.b, self.c, self.d)
    }

    /// Rebuilds a model with the given matrices, keeping the time domain and, where the
    /// counts still match, the signal names of `self`. Used by algebra that changes only
    /// the realization.
    ///
    /// # Errors
    /// As [`Ss::new`].
    pub fn rebuild(&self, a: Mat<f64>, b: Mat<f64>, c: Mat<f64>, d: Mat<f64>) -> Result<Ss> {
        let mut s = Ss::with_time(a, b, c, d, self.time)?;
        if s.ninputs() == self.ninputs() {
            s.inputs = self.inputs.clone();
        }
        if s.noutputs() == self.noutputs() {
            s.outputs = self.outputs.clone();
        }
        Ok(s)
    }
}
