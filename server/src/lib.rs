//! The `dammp` binary's adapters: the command line, the HTTP API, background jobs and
//! the paper's reproduction, over the application layer ([`dammp_app`]), the domain
//! ([`dammp_core`]), the networks ([`dammp_learn`]) and the store ([`dammp_store`]).

pub mod api;
pub mod cli;
pub mod jobs;
pub mod reproduce;

/// The crate shared with the page (robot model, scene, parameterizations, vocabulary),
/// for dependents that build on the server alone (the fuzz targets).
pub use dammp_shared as shared;
