//! The digital pilot: estimator, control selector and neuromuscular stage flying engagements against targets.
//!
//! This crate is being built; see its issue. It declares its purpose only.
#![deny(missing_docs)]
