//! Code both the server and the browser need: the robot model and its kinematics, the
//! task geometry, the scene configuration, the trajectory parameterizations and the
//! task's vocabulary (backends, drag, methods, presets, ranges, names) and the HTTP
//! API's bodies.
//!
//! This crate builds for native targets and for `wasm32-unknown-unknown`: it uses no
//! threads, no filesystem and no clock.

pub mod access;
pub mod api;
pub mod calendar;
pub mod datasets;
pub mod events;
pub mod exchange;
pub mod jobs;
pub mod metrics;
pub mod outputs;
pub mod planning;
pub mod reproduce;
pub mod robot;
pub mod scene;
pub mod sightings;
pub mod stats;
pub mod target;
pub mod task;
pub mod training;
pub mod trajectory;
pub mod vmp;
pub mod vocab;
pub mod waypoints;

pub use robot::{JointVector, Robot, RobotError, DOF};
pub use scene::SceneConfig;
pub use trajectory::JointTrajectory;
pub use vmp::{Basis, VmpParams, PARAM_LEN};
