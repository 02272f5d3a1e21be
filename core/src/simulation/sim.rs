//! The `sim` backend: the throw played in rapier3d at the control rate.
//!
//! The arm is a multibody built from the URDF (`sim_arm`): its joints are driven by
//! force-based spring-damper motors towards the planned (q, q̇) of the next control
//! step, each capped at the joint's URDF effort limit (the control gap). The ring is a
//! dynamic torus of capsules fixed to the TCP body in the grasp until step L; then the
//! fixed joint is removed and both prismatic fingers are driven open at the finger
//! speed limit, so the ring leaves through contact with the finger pads (the contact
//! gap). The ring is held as a fixed link of the arm's multibody; when it is let go
//! it starts with the grasp point's velocity at the arm's (q, q̇) of that moment
//! (rapier's stored velocity of a multibody link lags the motion by part of a step,
//! about 0.1 m/s at the centripetal accelerations of a throw). The arm goes on through the settle and brake tail; after its last sample it
//! holds the final pose.
//!
//! The ring's gravity and air drag are applied by this module around each rapier step
//! (drag h/2 + gravity kick h/2, step, gravity kick h/2 + drag h/2; see `ring`), so
//! free flight is exact for a parabola and drag follows the damping law exactly.
//!
//! Every contact and solver parameter comes from `assets/config/sim.toml`
//! ([`SimConfig`]); nothing is random, so a call is deterministic (the seed is only
//! recorded).

use ::nalgebra::Vector3;
use dammp_shared::{task, JointTrajectory, JointVector, Robot, SceneConfig, DOF};
use rapier3d::prelude::*;
use serde::Serialize;

use super::sim_config::SimConfig;
use super::Backend;

use super::kinematic::{flight_config, ring_state_in_grasp};
use super::ring::{find_landing, DragLaw, RingState};
use super::sim_arm::{
    add_arm, add_environment, add_peg, add_ring, empty_world, grasp, pose_from_rapier, ring_groups,
    vec_from_rapier, vec_to_rapier, ArmHandles, RingHandles,
};
use super::{
    finish, to_array, Drag, Execution, ExecutionBackend, ExecutionParts, ReleaseState,
    SimulationError, ThrowRequest,
};

/// Departures from the nominal model for one call (the `reality` backend's gaps;
/// nominal for `sim`).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Gaps {
    /// The joint trajectory the arm's drives actually follow (the `reality` servo
    /// model, [`super::servo`]); `None`: the planned one.
    pub drive: Option<JointTrajectory>,
    pub joint_viscous_friction_n_m_s: f64,
    /// Control steps between step L and the fingers starting to open.
    pub release_delay_steps: usize,
    pub finger_friction: f64,
    pub air: DragLaw,
    /// How long the flight goes on being simulated after the crossing of the peg-top
    /// plane (a camera filming it), s.
    pub film_after_crossing_s: f64,
}

impl Gaps {
    pub fn nominal(config: &SimConfig, drag: Drag) -> Self {
        Self {
            drive: None,
            joint_viscous_friction_n_m_s: config.motor.joint_viscous_friction_n_m_s,
            release_delay_steps: 0,
            finger_friction: config.contact.finger_friction,
            air: match drag {
                Drag::Off => DragLaw::NONE,
                Drag::On => DragLaw::damping(config.air.drag_d),
            },
            film_after_crossing_s: 0.0,
        }
    }
}

/// Counters of one simulated throw.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct SimStats {
    /// rapier steps taken (control steps).
    pub steps: usize,
}

/// rapier3d execution.
#[derive(Debug, Clone)]
pub struct SimBackend {
    pub(crate) scene: SceneConfig,
    pub(crate) robot: Robot,
    pub(crate) config: SimConfig,
}

impl SimBackend {
    /// The backend for a loaded set-up, with `sim.toml` from its assets directory.
    pub fn from_setup(setup: &crate::config::Setup) -> Result<Self, super::SimConfigError> {
        let config = SimConfig::load(&setup.assets_dir)?;
        Ok(Self::new(setup.scene.clone(), setup.robot.clone(), config))
    }

    pub fn new(scene: SceneConfig, robot: Robot, config: SimConfig) -> Self {
        Self {
            scene,
            robot,
            config,
        }
    }

    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// Runs one throw with explicit gaps; returns the parts and counters.
    pub(crate) fn run(
        &self,
        request: &ThrowRequest,
        gaps: &Gaps,
    ) -> Result<(RunOutput, SimStats), SimulationError> {
        request.check(&self.scene)?;
        Run::new(self, request, gaps).go()
    }
}

impl SimBackend {
    /// [`ExecutionBackend::execute`] plus the step counters.
    pub fn execute_with_stats(
        &self,
        request: &ThrowRequest,
        seed: u64,
        drag: Drag,
    ) -> Result<(Execution, SimStats), SimulationError> {
        let gaps = Gaps::nominal(&self.config, drag);
        let (out, stats) = self.run(request, &gaps)?;
        let parts = out.into_parts(Backend::Sim, seed, drag);
        Ok((finish(&self.scene, parts, request), stats))
    }
}

impl ExecutionBackend for SimBackend {
    fn name(&self) -> &'static str {
        "sim"
    }

    fn execute(
        &self,
        request: &ThrowRequest,
        seed: u64,
        drag: Drag,
    ) -> Result<Execution, SimulationError> {
        self.execute_with_stats(request, seed, drag).map(|(e, _)| e)
    }
}

/// What a simulated throw produced.
pub(crate) struct RunOutput {
    pub executed: JointTrajectory,
    pub flight_path: Vec<[f64; 3]>,
    /// The ring's axis (its plane's normal) at each point of the flight path.
    pub ring_axes: Vec<[f64; 3]>,
    pub release: ReleaseState,
    pub landing: super::Landing,
}

impl RunOutput {
    pub fn into_parts(self, backend: Backend, seed: u64, drag: Drag) -> ExecutionParts {
        ExecutionParts {
            backend,
            seed,
            drag,
            executed: self.executed,
            flight_path: self.flight_path,
            release: self.release,
            landing: self.landing,
        }
    }
}

/// The state of one simulated throw.
struct Run<'a> {
    backend: &'a SimBackend,
    request: &'a ThrowRequest,
    gaps: &'a Gaps,
    world: PhysicsWorld,
    arm: ArmHandles,
    ring: RingHandles,
    grasp: Option<MultibodyJointHandle>,
}

impl<'a> Run<'a> {
    fn new(backend: &'a SimBackend, request: &'a ThrowRequest, gaps: &'a Gaps) -> Self {
        let (scene, config) = (&backend.scene, &backend.config);
        let q0 = request.trajectory.q[0];
        let mut world = empty_world(scene, config);
        add_environment(&mut world, scene, config);
        add_peg(&mut world, scene, config, request.target);
        let arm = add_arm(&mut world, &backend.robot, config, &q0);
        set_configuration(&mut world, &arm, &q0);
        if let Some((mb, _)) = world.multibody_joints.get_mut(arm.arm[0]) {
            mb.damping_mut()
                .fill(gaps.joint_viscous_friction_n_m_s as f32);
        }
        for &c in &arm.finger_colliders {
            world.colliders[c].set_friction(gaps.finger_friction as f32);
        }
        let tcp_body = pose_from_rapier(world.bodies[arm.tcp_body].position());
        let world_from_ring =
            tcp_body * arm.body_from_tcp * task::tcp_from_ring(scene.ring.grasp_offset_m);
        let ring = add_ring(&mut world, scene, config, &world_from_ring, true);
        let grasp = grasp(&mut world, scene, &arm, &ring);
        Self {
            backend,
            request,
            gaps,
            world,
            arm,
            ring,
            grasp,
        }
    }

    fn go(mut self) -> Result<(RunOutput, SimStats), SimulationError> {
        let scene = &self.backend.scene;
        let traj = &self.request.trajectory;
        let n = traj.len();
        let open_at = self.request.release_step + self.gaps.release_delay_steps;
        let flight = flight_config(scene, 1);
        let max_steps = open_at + (self.backend.config.air.max_flight_s / flight.dt_s) as usize;
        let mut executed = JointTrajectory::with_capacity(traj.rate_hz, n);
        executed.push(traj.q[0], traj.qd[0]);
        let mut path = Vec::new();
        let mut axes = Vec::new();
        let mut crossed_at: Option<usize> = None;
        let film_steps = (self.gaps.film_after_crossing_s / flight.dt_s).ceil() as usize;
        let mut release = None;
        let mut steps = 0;
        let driven = self.gaps.drive.as_ref().unwrap_or(traj);
        for k in 0..max_steps {
            let (q_t, qd_t) = setpoint(driven, k);
            self.command_arm(&q_t, &qd_t);
            if k == open_at {
                self.open_gripper();
                let ring = self.ring_state();
                path.push(to_array(&ring.position));
                axes.push(self.ring_axis());
                release = Some(ReleaseState {
                    position_m: to_array(&ring.position),
                    velocity_m_per_s: to_array(&ring.velocity),
                    angular_velocity_rad_per_s: to_array(&ring.angular_velocity),
                    time_s: k as f64 * flight.dt_s,
                });
            }
            self.step_with_air();
            steps += 1;
            let (q, qd) = self.joint_state();
            if !(q.iter().chain(&qd).all(|v| v.is_finite())) {
                return Err(SimulationError::Diverged {
                    step: k + 1,
                    what: "joint state".into(),
                });
            }
            if k + 1 < n {
                executed.push(q, qd);
            }
            if k >= open_at {
                path.push(to_array(&self.ring_state().position));
                axes.push(self.ring_axis());
                if crossed_at.is_none() && landed(&path, &flight) {
                    crossed_at = Some(path.len());
                }
                // Without a camera the flight ends at the crossing (or on the floor);
                // a camera films it a little longer.
                let done = if film_steps == 0 {
                    landed(&path, &flight)
                } else {
                    crossed_at.is_some_and(|c| path.len() >= c + film_steps)
                        || path.last().is_some_and(|p| p[2] < flight.floor_contact_z_m)
                };
                if k + 1 >= n && done {
                    break;
                }
            }
        }
        let landing = find_landing(
            &path,
            flight.dt_s,
            flight.plane_z_m,
            flight.floor_contact_z_m,
        )
        .ok_or(SimulationError::NoLanding {
            flight_s: self.backend.config.air.max_flight_s,
        })?;
        let release = release.ok_or(SimulationError::Diverged {
            step: steps,
            what: "the gripper never opened".into(),
        })?;
        Ok((
            RunOutput {
                executed,
                flight_path: path,
                ring_axes: axes,
                release,
                landing,
            },
            SimStats { steps },
        ))
    }

    fn command_arm(&mut self, q: &JointVector, qd: &JointVector) {
        let m = &self.backend.config.motor;
        for i in 0..DOF {
            let kp = m.stiffness_n_m_per_rad[i];
            let kd = m.damping_n_m_s_per_rad[i];
            if let Some((mb, id)) = self.world.multibody_joints.get_mut(self.arm.arm[i]) {
                if let Some(link) = mb.link_mut(id) {
                    link.joint.data.set_motor(
                        JointAxis::AngX,
                        q[i] as f32,
                        qd[i] as f32,
                        kp as f32,
                        kd as f32,
                    );
                }
            }
        }
    }

    fn open_gripper(&mut self) {
        if let Some(h) = self.grasp.take() {
            // rapier's rigid-body velocity of a multibody link lags the generalized
            // velocity the link moves with by part of a step; the free ring starts
            // with the grasp point's velocity at the arm's current (q, q̇).
            let (q, qd) = self.joint_state();
            let state = ring_state_in_grasp(&self.backend.robot, &self.backend.scene, &q, &qd);
            self.world.remove_multibody_joint(h);
            let collider = self.world.bodies[self.ring.body].colliders()[0];
            self.world.colliders[collider].set_collision_groups(ring_groups(false));
            let body = &mut self.world.bodies[self.ring.body];
            body.set_gravity_scale(0.0, true);
            body.set_linvel(vec_to_rapier(&state.velocity), true);
            body.set_angvel(vec_to_rapier(&state.angular_velocity), true);
        }
        let f = &self.backend.config.finger;
        let mut handles = Vec::new();
        for (i, (parent, finger, joint)) in self.arm.finger_prismatic.iter().enumerate() {
            self.world.remove_multibody_joint(self.arm.fingers[i]);
            let mut joint = *joint;
            joint.set_motor(
                JointAxis::LinX,
                0.0,
                f.open_speed_m_per_s as f32,
                0.0,
                f.damping_n_s_per_m as f32,
            );
            handles.extend(self.world.insert_multibody_joint(*parent, *finger, joint));
        }
        self.arm.fingers = handles;
    }

    /// One rapier step with the ring's gravity and drag split around it.
    fn step_with_air(&mut self) {
        if self.grasp.is_some() {
            self.world.step();
            return;
        }
        let dt = self.backend.scene.dt();
        let g = self.backend.scene.world.gravity_m_per_s2;
        let kick = Vector3::new(0.0, 0.0, -g * dt * 0.5);
        let law = self.gaps.air;
        let body = &mut self.world.bodies[self.ring.body];
        let v = law.decay_linear(vec_from_rapier(body.linvel()), dt * 0.5) + kick;
        let w = law.decay_angular(vec_from_rapier(body.angvel()), dt * 0.5);
        body.set_linvel(vec_to_rapier(&v), true);
        body.set_angvel(vec_to_rapier(&w), true);
        self.world.step();
        let body = &mut self.world.bodies[self.ring.body];
        let v = law.decay_linear(vec_from_rapier(body.linvel()) + kick, dt * 0.5);
        let w = law.decay_angular(vec_from_rapier(body.angvel()), dt * 0.5);
        body.set_linvel(vec_to_rapier(&v), true);
        body.set_angvel(vec_to_rapier(&w), true);
    }

    fn ring_state(&self) -> RingState {
        let body = &self.world.bodies[self.ring.body];
        RingState {
            position: vec_from_rapier(body.translation()),
            velocity: vec_from_rapier(body.linvel()),
            angular_velocity: vec_from_rapier(body.angvel()),
        }
    }

    /// The ring's axis in the world: its body's z.
    fn ring_axis(&self) -> [f64; 3] {
        let body = &self.world.bodies[self.ring.body];
        let z = pose_from_rapier(body.position()) * ::nalgebra::Vector3::z();
        [z.x, z.y, z.z]
    }

    fn joint_state(&self) -> (JointVector, JointVector) {
        joint_state(&self.world, &self.arm)
    }
}

/// The motor setpoint of the step k -> k + 1: the planned position at step k and the
/// secant velocity to step k + 1. rapier's motor compares its target position with
/// the position at the start of the step and drives the velocity over the step, so
/// this pair reproduces the planned positions exactly when tracking is perfect
/// (targeting q[k + 1] instead would lead the plan by one step). After the last
/// sample the arm holds its final pose.
fn setpoint(traj: &JointTrajectory, k: usize) -> (JointVector, JointVector) {
    let n = traj.len();
    if k + 1 < n {
        let v = std::array::from_fn(|j| (traj.q[k + 1][j] - traj.q[k][j]) * traj.rate_hz);
        (traj.q[k], v)
    } else {
        (traj.q[n - 1], [0.0; DOF])
    }
}

/// Whether the path has crossed the landing plane going down or touched the floor.
fn landed(path: &[[f64; 3]], flight: &super::FlightConfig) -> bool {
    let n = path.len();
    n >= 2
        && ((path[n - 2][2] >= flight.plane_z_m && path[n - 1][2] < flight.plane_z_m)
            || path[n - 1][2] < flight.floor_contact_z_m)
}

/// Arm joint positions and velocities of the multibody.
pub(crate) fn joint_state(world: &PhysicsWorld, arm: &ArmHandles) -> (JointVector, JointVector) {
    let mut q = [0.0; DOF];
    let mut qd = [0.0; DOF];
    for i in 0..DOF {
        if let Some((mb, id)) = world.multibody_joints.get(arm.arm[i]) {
            if let Some(link) = mb.link(id) {
                q[i] = link.joint.coords()[3] as f64;
                qd[i] = mb.joint_velocity(link)[0] as f64;
            }
        }
    }
    (q, qd)
}

/// Puts the arm joints at `q` (at rest) and moves the link bodies there.
pub(crate) fn set_configuration(world: &mut PhysicsWorld, arm: &ArmHandles, q: &JointVector) {
    let Some((mb, _)) = world.multibody_joints.get(arm.arm[0]) else {
        return;
    };
    let mut disp = vec![0.0f32; mb.ndofs()];
    for i in 0..DOF {
        if let Some((mb, id)) = world.multibody_joints.get(arm.arm[i]) {
            if let Some(link) = mb.link(id) {
                disp[link.assembly_id()] = q[i] as f32 - link.joint.coords()[3];
            }
        }
    }
    if let Some((mb, _)) = world.multibody_joints.get_mut(arm.arm[0]) {
        mb.apply_displacements(&disp);
        mb.forward_kinematics(&world.bodies, true);
        mb.update_rigid_bodies(&mut world.bodies, true);
    }
}

/// Flies the ring alone (no arm) in rapier from `start`, ring normal up, with the
/// given air law, until it crosses the peg-top plane going down. Returns the centre
/// positions at every control step, starting with `start`.
pub fn fly_ring_only(
    scene: &SceneConfig,
    config: &SimConfig,
    start: &RingState,
    law: &DragLaw,
) -> Vec<[f64; 3]> {
    let mut world = empty_world(scene, config);
    add_environment(&mut world, scene, config);
    let pose =
        ::nalgebra::Isometry3::translation(start.position.x, start.position.y, start.position.z);
    let ring = add_ring(&mut world, scene, config, &pose, false);
    let body = &mut world.bodies[ring.body];
    body.set_linvel(vec_to_rapier(&start.velocity), true);
    body.set_angvel(vec_to_rapier(&start.angular_velocity), true);
    let flight = flight_config(scene, 1);
    let dt = flight.dt_s;
    let g = flight.gravity_m_per_s2;
    let kick = Vector3::new(0.0, 0.0, -g * dt * 0.5);
    let mut path = vec![to_array(&start.position)];
    for _ in 0..(config.air.max_flight_s / dt) as usize {
        let body = &mut world.bodies[ring.body];
        let v = law.decay_linear(vec_from_rapier(body.linvel()), dt * 0.5) + kick;
        let w = law.decay_angular(vec_from_rapier(body.angvel()), dt * 0.5);
        body.set_linvel(vec_to_rapier(&v), true);
        body.set_angvel(vec_to_rapier(&w), true);
        world.step();
        let body = &mut world.bodies[ring.body];
        let v = law.decay_linear(vec_from_rapier(body.linvel()) + kick, dt * 0.5);
        let w = law.decay_angular(vec_from_rapier(body.angvel()), dt * 0.5);
        body.set_linvel(vec_to_rapier(&v), true);
        body.set_angvel(vec_to_rapier(&w), true);
        path.push(to_array(&vec_from_rapier(
            world.bodies[ring.body].translation(),
        )));
        if landed(&path, &flight) {
            break;
        }
    }
    path
}
