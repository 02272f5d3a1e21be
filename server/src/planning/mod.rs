//! Throw planning (the paper's section III-B): goal-manifold sampling of release
//! states, quick rejection of infeasible ones, and the collision model every stage
//! checks against.

mod collision;
mod collision_fk;
mod goal_manifold;
mod quick_reject;
mod sampling_stats;

pub use collision::{
    CollisionConfig, CollisionError, CollisionModel, ExcludedPair, ExclusionReason, RING_BODY,
};
pub use goal_manifold::{
    Aim, CandidateRejection, GoalManifold, GoalManifoldConfig, GoalManifoldError, ThrowState,
};
pub use quick_reject::{quick_reject, QuickRejectConfig, Rejection};
pub use sampling_stats::{SamplingStats, FILTER_ORDER};
