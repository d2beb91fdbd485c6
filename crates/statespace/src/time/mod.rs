//! Time-domain tools: discretization (`c2d`/`d2c`), exact simulation (`lsim`, `step`,
//! `impulse`), test signals and step-response metrics.
//!
//! * [`discretize`] — [`c2d`] / [`d2c`] by zero-order hold, first-order hold or Tustin.
//! * [`lsim`](mod@lsim) — [`lsim()`], [`step`], [`impulse`], [`time_grid`]: exact for inputs linear
//!   (or constant) between samples, non-uniform grids allowed.
//! * [`signals`] — square, sine, sum of sines, sawtooth, triangle, pulses, sampled data.
//! * [`metrics`] — [`stepinfo`]: rise time, settling time, overshoot, peak.

pub mod discretize;
pub mod lsim;
pub mod metrics;
pub mod signals;

pub use discretize::{Discretization, c2d, d2c};
pub use lsim::{Hold, LsimOptions, TimeResponse, impulse, lsim, lsim_with, step, time_grid};
pub use metrics::{StepInfo, StepInfoOptions, stepinfo, stepinfo_response};
pub use signals::{Signal, input_matrix, linspace};
