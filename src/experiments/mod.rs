//! The thesis experiments the command line runs, as plain functions that
//! return serialisable summaries.

pub mod drop;
pub mod heel_drop;
pub mod reference_grf;
