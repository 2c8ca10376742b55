//! # airlight-bench
//!
//! Run time against error for every evaluator of `airlight-core`, over fixed
//! query categories drawn from a fixed seed ([`queries`]). The suite checks
//! before it times (house style, item 12): the `reference` evaluator that
//! gives every query its true value is first held to the mpmath data
//! ([`mpmath`]); then each point of each evaluator's sweep is run once on
//! every query of a category for its error, and a method whose answer is
//! wrong beyond its claimed error is reported as such ([`sweep::Stats::failing`]),
//! and only then timed. [`report`] writes the Markdown, JSON and PNG output
//! and the targets; [`stage`] renders whole images.

pub mod mpmath;
pub mod plot;
pub mod queries;
pub mod report;
pub mod stage;
pub mod sweep;
