//! Health, the robot description and the scene.

use axum::extract::State;
use axum::Json;
use serde_json::{json, Value};

use super::SharedState;
use crate::throwing::THROW_RANGE_M;

/// Server status.
#[utoipa::path(get, path = "/api/health", tag = "meta",
    responses((status = 200, description = "`{status, version, token_required, throw_range_m, success_radius_m}`", body = Value)))]
pub async fn health(State(state): State<SharedState>) -> Json<Value> {
    Json(json!({
        "status": "ok",
        "version": env!("CARGO_PKG_VERSION"),
        "token_required": state.token.is_some(),
        "throw_range_m": [THROW_RANGE_M.0, THROW_RANGE_M.1],
        "success_radius_m": state.thrower.setup.scene.success_radius_m(),
    }))
}

/// The robot: URDF text (for FK in the browser), tool link, base pose, joint limits.
#[utoipa::path(get, path = "/api/robot", tag = "meta",
    responses((status = 200, description = "`{urdf, tcp_link, world_from_base, joints}`", body = Value)))]
pub async fn robot(State(state): State<SharedState>) -> Json<Value> {
    let setup = &state.thrower.setup;
    let robot = &setup.robot;
    let (lo, hi) = robot.position_limits();
    let vel = robot.velocity_limits();
    let eff = robot.effort_limits();
    let acc = setup.scene.robot.acceleration_limits;
    let joints: Vec<Value> = (0..6)
        .map(|i| {
            json!({"name": robot.arm_joint(i).name, "lower": lo[i], "upper": hi[i],
                   "velocity": vel[i], "acceleration": acc[i], "effort": eff[i]})
        })
        .collect();
    let urdf =
        std::fs::read_to_string(setup.assets_dir.join(&setup.scene.robot.urdf)).unwrap_or_default();
    let t = robot.world_from_base.translation.vector;
    let q = robot.world_from_base.rotation.coords;
    Json(json!({
        "urdf": urdf,
        "tcp_link": setup.scene.robot.tcp_link,
        "world_from_base": {"translation": [t.x, t.y, t.z], "rotation_xyzw": [q.x, q.y, q.z, q.w]},
        "joints": joints,
    }))
}

/// The scene constants exactly as `assets/config/scene.toml` holds them (robot, table,
/// ring, peg, world, control); the throwable range and success radius are in
/// `/api/health`.
#[utoipa::path(get, path = "/api/scene", tag = "meta",
    responses((status = 200, description = "The scene configuration", body = Value)))]
pub async fn scene(State(state): State<SharedState>) -> Json<Value> {
    Json(serde_json::to_value(&state.thrower.setup.scene).unwrap_or_else(|_| json!({})))
}
