//! Kinodynamic planning of the throw motion (the paper's section III-B): DIMT steering,
//! DIMT-RRT in (q, q̇) space and bounded-acceleration shortcut smoothing.

mod steering;

pub use steering::{
    steer, sync_time, DimtTrajectory, JointProfile, JointState, OneDofTiming, Segment, SteerError,
    SteerProblem,
};
