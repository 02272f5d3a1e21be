//! The DA-MMP workbench behind the `dammp` binary.
//!
//! Domain modules (kinematics, and with later stages planning, simulation and
//! learning) never import the command-line, HTTP or job layers.

pub mod cli;
pub mod config;
pub mod kinematics;
pub mod simulation;
