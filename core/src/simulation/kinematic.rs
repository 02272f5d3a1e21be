//! The `kinematic` backend: the arm follows the trajectory exactly and the ring leaves
//! the grasp at step L with the exact velocity of its grasp point, then flies as a
//! point (no drag, or the damping rule dv/dt = -d v (1 + |v|) when drag is on).
//!
//! Release state: `world_from_ring = fk_tcp(q_L) * tcp_from_ring`, the TCP twist
//! (v_tcp, w) = J(q_L) q̇_L, and the ring centre's velocity
//! `v_ring = v_tcp + w x (p_ring - p_tcp)`, angular velocity w. A planned throw whose
//! release state was computed from the same grasp lands on its target to rounding.

use dammp_shared::{task, Robot, SceneConfig};

use super::ring::{find_landing, fly_point, DragLaw, FlightConfig, Landing, LandingKind};
use super::Backend;
use super::{
    finish, to_array, Drag, Execution, ExecutionBackend, ExecutionParts, ReleaseState, RingState,
    SimulationError, ThrowRequest,
};

/// Exact tracking, exact release.
#[derive(Debug, Clone)]
pub struct KinematicBackend {
    scene: SceneConfig,
    robot: Robot,
    /// The drag coefficient d used when drag is on (1/s and 1/m).
    drag_d: f64,
}

impl KinematicBackend {
    /// `drag_d`: d = 0.1, the simulator's.
    pub fn new(scene: SceneConfig, robot: Robot, drag_d: f64) -> Self {
        Self {
            scene,
            robot,
            drag_d,
        }
    }
}

/// The ring's state when the arm is at (q, q̇) with the ring in the fixed grasp.
pub fn ring_state_in_grasp(
    robot: &Robot,
    scene: &SceneConfig,
    q: &dammp_shared::JointVector,
    qd: &dammp_shared::JointVector,
) -> RingState {
    let world_from_tcp = robot.fk_tcp(q);
    let world_from_ring = world_from_tcp * task::tcp_from_ring(scene.ring.grasp_offset_m);
    let (v_tcp, w) = robot.tcp_twist(q, qd);
    let lever = world_from_ring.translation.vector - world_from_tcp.translation.vector;
    RingState {
        position: world_from_ring.translation.vector,
        velocity: v_tcp + w.cross(&lever),
        angular_velocity: w,
    }
}

/// Flight settings of a scene at the control rate.
pub(crate) fn flight_config(scene: &SceneConfig, substeps: usize) -> FlightConfig {
    FlightConfig {
        gravity_m_per_s2: scene.world.gravity_m_per_s2,
        dt_s: scene.dt(),
        substeps,
        max_flight_s: 5.0,
        plane_z_m: scene.peg.height_m,
        floor_contact_z_m: scene.ring.radius_m + scene.ring.tube_radius_m,
    }
}

impl ExecutionBackend for KinematicBackend {
    fn name(&self) -> &'static str {
        "kinematic"
    }

    fn execute(
        &self,
        request: &ThrowRequest,
        seed: u64,
        drag: Drag,
    ) -> Result<Execution, SimulationError> {
        request.check(&self.scene)?;
        let l = request.release_step;
        let t = &request.trajectory;
        let ring = ring_state_in_grasp(&self.robot, &self.scene, &t.q[l], &t.qd[l]);
        let law = match drag {
            Drag::Off => DragLaw::NONE,
            Drag::On => DragLaw::damping(self.drag_d),
        };
        // Ten substeps per control step keep the drag splitting error far below 1 mm.
        let config = flight_config(&self.scene, 10);
        let path = fly_point(&ring, &law, &config);
        let landing = match drag {
            Drag::Off => exact_landing(&ring, &self.scene),
            Drag::On => find_landing(
                &path,
                config.dt_s,
                config.plane_z_m,
                config.floor_contact_z_m,
            ),
        }
        .ok_or(SimulationError::NoLanding {
            flight_s: config.max_flight_s,
        })?;
        let parts = ExecutionParts {
            backend: Backend::Kinematic,
            seed,
            drag,
            executed: t.clone(),
            flight_path: path,
            release: ReleaseState {
                position_m: to_array(&ring.position),
                velocity_m_per_s: to_array(&ring.velocity),
                angular_velocity_rad_per_s: to_array(&ring.angular_velocity),
                time_s: l as f64 * self.scene.dt(),
            },
            landing,
        };
        Ok(finish(&self.scene, parts, request))
    }
}

/// The closed-form crossing of a drag-free flight.
fn exact_landing(ring: &RingState, scene: &SceneConfig) -> Option<Landing> {
    let g = scene.world.gravity_m_per_s2;
    let z = scene.peg.height_m;
    let xy = task::ballistic_crossing(ring.position, ring.velocity, z, g)?;
    // Time of the descending root of z0 + vz t - g t^2 / 2 = z.
    let vz = ring.velocity.z;
    let t = (vz + (vz * vz + 2.0 * g * (ring.position.z - z)).sqrt()) / g;
    Some(Landing {
        xy,
        kind: LandingKind::PegPlane,
        time_after_release_s: t,
    })
}
