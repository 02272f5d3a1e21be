//! Health, the robot description and the scene.

use axum::extract::State;
use axum::{Extension, Json};
use dammp_shared::api::{Health, JointInfo, Pose, RobotDescription, Scene, Session};
use dammp_shared::vocab::AuthMode;

use super::auth::Caller;
use super::SharedState;
use dammp_shared::vocab::THROW_RANGE_M;

/// Server status.
#[utoipa::path(get, path = "/api/health", tag = "meta",
    responses((status = 200, body = Health)))]
pub async fn health(State(state): State<SharedState>) -> Json<Health> {
    Json(Health {
        status: "ok".into(),
        version: env!("CARGO_PKG_VERSION").into(),
        token_required: state.access.mode() != dammp_shared::vocab::AuthMode::None,
        throw_range_m: [THROW_RANGE_M.0, THROW_RANGE_M.1],
        success_radius_m: dammp_shared::api::wire_round(
            state.thrower.setup().scene.success_radius_m(),
        ),
    })
}

/// How the server knows its callers and who this caller is (by its bearer token): the
/// page asks for a token when `token_needed`, and hides what the role may not do.
#[utoipa::path(get, path = "/api/session", tag = "meta",
    responses((status = 200, body = Session), (status = 401, body = super::error::ErrorBody)))]
pub async fn session(
    State(state): State<SharedState>,
    caller: Option<Extension<Caller>>,
) -> Json<Session> {
    let mode = state.access.mode();
    let caller = caller.map(|Extension(c)| c);
    Json(Session {
        auth: mode,
        token_needed: mode == AuthMode::Users && caller.is_none(),
        user: caller.as_ref().map(|c| c.name.clone()),
        role: caller.map(|c| c.role),
    })
}

/// The robot: URDF text (for FK in the browser), tool link, base pose, joint limits.
#[utoipa::path(get, path = "/api/robot", tag = "meta",
    responses((status = 200, body = RobotDescription)))]
pub async fn robot(State(state): State<SharedState>) -> Json<RobotDescription> {
    let setup = state.thrower.setup();
    let robot = &setup.robot;
    let (lo, hi) = robot.position_limits();
    let vel = robot.velocity_limits();
    let eff = robot.effort_limits();
    let acc = setup.scene.robot.acceleration_limits;
    let joints: Vec<JointInfo> = (0..6)
        .map(|i| JointInfo {
            name: robot.arm_joint(i).name.clone(),
            lower: lo[i],
            upper: hi[i],
            velocity: vel[i],
            acceleration: acc[i],
            effort: eff[i],
        })
        .collect();
    let urdf =
        std::fs::read_to_string(setup.assets_dir.join(&setup.scene.robot.urdf)).unwrap_or_default();
    let t = robot.world_from_base.translation.vector;
    let q = robot.world_from_base.rotation.coords;
    Json(RobotDescription {
        urdf,
        tcp_link: setup.scene.robot.tcp_link.clone(),
        world_from_base: Pose {
            translation: [t.x, t.y, t.z],
            rotation_xyzw: [q.x, q.y, q.z, q.w],
        },
        joints,
    })
}

/// The scene constants exactly as `assets/config/scene.toml` holds them (robot, table,
/// ring, peg, world, control); the throwable range and success radius are in
/// `/api/health`.
#[utoipa::path(get, path = "/api/scene", tag = "meta",
    responses((status = 200, body = Scene)))]
pub async fn scene(State(state): State<SharedState>) -> Json<Scene> {
    Json(state.thrower.setup().scene.clone())
}
