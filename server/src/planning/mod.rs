//! Throw planning (the paper's section III-B): goal-manifold sampling of release
//! states, quick rejection of infeasible ones, and the collision model every stage
//! checks against.

mod collision;
mod goal_manifold;
mod quick_reject;

pub use collision::{
    CollisionConfig, CollisionError, CollisionModel, ExcludedPair, ExclusionReason, RING_BODY,
};
pub use goal_manifold::{
    Aim, CandidateRejection, GoalManifold, GoalManifoldConfig, GoalManifoldError, SamplingStats,
    ThrowState, FILTER_ORDER,
};
pub use quick_reject::{quick_reject, QuickRejectConfig, Rejection};
