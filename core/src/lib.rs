//! The throwing domain of the DA-MMP workbench: what a throw is and how it is planned,
//! checked, simulated and generated, with no storage, command line or HTTP.
//!
//! Layers, bottom up: `config` and `kinematics`; `safety`; `planning`; `simulation`
//! (and `protocol`, the evaluation's fixed targets); `motion`, `landing_model`,
//! `generator` and `reality_calibration` on top.

pub mod config;
pub mod generator;
pub mod kinematics;
pub mod landing_model;
pub mod motion;
pub mod planning;
pub mod protocol;
pub mod reality_calibration;
pub mod safety;
pub mod simulation;
