//! The throwing domain of the DA-MMP workbench: what a throw is and how it is planned,
//! checked, simulated and generated, with no storage, command line or HTTP.
//!
//! Layers, bottom up: `config` and `kinematics`; `collision`; `safety`; `planning`; `simulation`
//! (and `protocol`, the evaluation's fixed targets); `execution` (the safety check in front of
//! every backend); `motion`, `landing_model`, `generator` and `reality_calibration` on top.

pub mod collision;
pub mod config;
pub mod execution;
pub mod generator;
pub mod kinematics;
pub mod landing_model;
pub mod motion;
pub mod planning;
pub mod protocol;
pub mod reality_calibration;
pub mod safety;
pub mod simulation;
