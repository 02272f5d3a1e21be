//! Kinodynamic planning of the throw motion (the paper's section III-B): DIMT steering,
//! DIMT-RRT in (q, q̇) space and bounded-acceleration shortcut smoothing.
//!
//! Layers: [`steering`](steer) knows only the double integrator; [`JointLimits`],
//! [`ConfigurationValidity`] and [`EdgeChecker`] say what a motion must satisfy;
//! [`plan_dimt_rrt`] and [`shortcut`] build and shorten [`PiecewiseTrajectory`]s from
//! steering pieces. Collision checking comes in through [`ConfigurationValidity`].

mod path;
mod rrt;
mod shortcut;
mod steering;
mod validity;

pub use path::PiecewiseTrajectory;
pub use rrt::{plan_dimt_rrt, JointSpaceState, RrtConfig, RrtError, RrtSolution, RrtStats};
pub use shortcut::{shortcut, ShortcutConfig, ShortcutError, ShortcutStats};
pub use steering::{
    steer, sync_time, DimtTrajectory, JointProfile, JointState, OneDofTiming, Segment, SteerError,
    SteerProblem,
};
pub use validity::{
    ConfigurationValidity, EdgeChecker, EdgeRejection, FreeSpace, JointLimits, LimitsError,
};
