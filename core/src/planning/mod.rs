//! Throw planning (the paper's section III-B): goal-manifold sampling of release
//! states, quick rejection of infeasible ones (every stage checks against
//! [`crate::collision`]), DIMT steering, DIMT-RRT in (q, q̇) space and bounded-acceleration shortcut
//! smoothing.
//!
//! Layers: [`steering`](steer) knows only the double integrator; [`JointLimits`],
//! [`ConfigurationValidity`] and [`EdgeChecker`] say what a motion must satisfy;
//! [`plan_dimt_rrt`] and [`shortcut`] build and shorten [`PiecewiseTrajectory`]s from
//! steering pieces. Collision checking comes in through [`ConfigurationValidity`],
//! implemented by [`crate::collision::CollisionModel`].

mod goal_manifold;
mod path;
mod pipeline;
mod quick_reject;
mod rrt;
mod sampling_stats;
mod shortcut;
mod steering;
mod validity;

pub use goal_manifold::{
    Aim, CandidateRejection, GoalManifold, GoalManifoldConfig, GoalManifoldError, ThrowState,
};
pub use path::PiecewiseTrajectory;
pub use pipeline::{
    resample_to_release, with_tail, PipelineConfig, PipelineError, PlanStats, PlannedThrow,
    Planner, StabilityCheck, StabilityConfig, StageSeconds, TargetRange,
};
pub use quick_reject::{quick_reject, QuickRejectConfig, Rejection};
pub use rrt::{plan_dimt_rrt, JointSpaceState, RrtConfig, RrtError, RrtSolution, RrtStats};
pub use sampling_stats::{SamplingStats, FILTER_ORDER};
pub use shortcut::{shortcut, ShortcutConfig, ShortcutError, ShortcutStats};
pub use steering::{
    steer, sync_time, DimtTrajectory, JointProfile, JointState, OneDofTiming, Segment, SteerError,
    SteerProblem,
};
pub use validity::{
    ConfigurationValidity, EdgeChecker, EdgeRejection, FreeSpace, JointLimits, LimitsError,
};
