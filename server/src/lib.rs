//! The DA-MMP workbench behind the `dammp` binary.
//!
//! Domain modules (kinematics, planning, simulation, safety, motion, learning,
//! landing_model, generator) never import the command-line, HTTP or job layers;
//! `store` holds plain records.

pub mod api;
pub mod app;
pub mod cli;
pub mod config;
pub mod generator;
pub mod jobs;
pub mod kinematics;
pub mod landing_model;
pub mod learning;
pub mod motion;
pub mod planning;
pub mod protocol;
pub mod reality_calibration;
pub mod reproduce;
pub mod safety;
pub mod simulation;
pub mod store;

/// The crate shared with the page (robot model, scene, parameterizations, vocabulary),
/// for dependents that build on the server alone (the fuzz targets).
pub use dammp_shared as shared;
