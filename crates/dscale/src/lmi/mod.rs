//! Complex Hermitian LMIs as real SDPs for clarabel.
//!
//! * [`svec`] — the real symmetric embedding of Hermitian matrices and clarabel's scaled
//!   upper-triangle vectorisation.
//! * [`builder`] — assembling `A z + s = b, s ∈ K` from linear matrix inequalities and solving
//!   with clarabel.

pub(crate) mod builder;
pub(crate) mod svec;
