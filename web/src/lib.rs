//! Browser frontend of the workbench (wasm32 + wgpu). It depends on `dammp-shared`
//! only, never on the server crate.
//!
//! For now it exposes the scene data the renderer will draw: link poses for a joint
//! configuration, computed with the shared forward kinematics.

use dammp_shared::{JointVector, Robot};

/// World positions of every link origin for `q`, in URDF link order (what the 3D view
/// draws as the arm's skeleton).
pub fn link_positions(robot: &Robot, q: &JointVector) -> Vec<[f64; 3]> {
    robot
        .fk_links(q, &[])
        .iter()
        .map(|p| {
            let t = p.translation.vector;
            [t.x, t.y, t.z]
        })
        .collect()
}
