//! The one way a motion reaches an execution backend: the full safety check of
//! [`crate::safety::check_motion`] (sample rate, finite numbers, joint limits, collisions
//! with the held ring up to release), then the backend. Whatever produced the motion
//! (the planner, the generator, a stored parameter vector, an uploaded file), nothing
//! moves without passing it.
//!
//! [`second_aim`] is the other half of "a throw by a method": the aim of a two-attempt
//! method's second throw after a miss.

use dammp_shared::vocab::Method;

use crate::collision::CollisionModel;
use crate::config::Setup;
use crate::protocol::residual_aim;
use crate::safety::{check_motion, SafetyViolation};
use crate::simulation::{Drag, Execution, ExecutionBackend, SimulationError, ThrowRequest};

/// Why a motion was not executed, or failed on the backend.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ExecuteError {
    /// The safety check refused it; nothing was executed.
    #[error(transparent)]
    Unsafe(#[from] SafetyViolation),
    /// The backend could not play it.
    #[error(transparent)]
    Backend(#[from] SimulationError),
}

/// The safety check in front of every backend, for one setup and collision model.
#[derive(Clone, Copy)]
pub struct Executor<'a> {
    setup: &'a Setup,
    collision: &'a CollisionModel,
}

impl<'a> Executor<'a> {
    pub fn new(setup: &'a Setup, collision: &'a CollisionModel) -> Self {
        Self { setup, collision }
    }

    /// Checks `request` and, when it passes, plays it on `backend` with `seed` and `drag`.
    pub fn execute(
        &self,
        backend: &dyn ExecutionBackend,
        request: &ThrowRequest,
        seed: u64,
        drag: Drag,
    ) -> Result<Execution, ExecuteError> {
        self.check(request)?;
        Ok(backend.execute(request, seed, drag)?)
    }

    /// The check alone (a motion refused before anything else is done with it).
    fn check(&self, request: &ThrowRequest) -> Result<(), SafetyViolation> {
        check_motion(
            self.setup,
            self.collision,
            request.release_step,
            &request.trajectory,
        )
    }
}

/// The aim of `method`'s second attempt at `target` after a first one that missed and
/// landed at `landing`: the target again (`planning2`), the target moved against the
/// first error (`residual`), none for the one-attempt methods.
pub fn second_aim(method: Method, target: [f64; 2], landing: [f64; 2]) -> Option<[f64; 2]> {
    match method {
        Method::Planning2 => Some(target),
        Method::Residual => Some(residual_aim(target, landing)),
        Method::Planning | Method::Dammp => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::CollisionConfig;
    use crate::simulation::test_throws::build_throws;
    use crate::simulation::KinematicBackend;

    #[test]
    fn second_attempts_follow_each_method() {
        let (t, l) = ([1.8, 0.0], [1.7, 0.1]);
        assert_eq!(second_aim(Method::Planning2, t, l), Some(t));
        let aim = second_aim(Method::Residual, t, l).unwrap();
        assert!((aim[0] - 1.9).abs() < 1e-12 && (aim[1] + 0.1).abs() < 1e-12);
        assert_eq!(second_aim(Method::Planning, t, l), None);
        assert_eq!(second_aim(Method::Dammp, t, l), None);
        assert!(Method::ALL
            .iter()
            .all(|&m| second_aim(m, t, l).is_some() == (m.attempts() == 2)));
    }

    #[test]
    fn a_motion_outside_the_limits_is_refused_before_the_backend_runs() {
        let setup = Setup::load_default().expect("assets load");
        let collision = CollisionModel::new(&setup, &CollisionConfig::default()).unwrap();
        let backend = KinematicBackend::new(setup.scene.clone(), setup.robot.clone(), 0.0);
        let exec = Executor::new(&setup, &collision);
        let built = build_throws(&setup.robot, &setup.scene, 1.8, 1, 3)
            .pop()
            .expect("a built throw");
        let fine = exec.execute(&backend, &built.request, 0, Drag::Off);
        assert!(fine.is_ok(), "{fine:?}");
        let mut bad = built.request.clone();
        let upper = setup.robot.position_limits().1[1];
        bad.trajectory.q[5][1] = upper + 0.5;
        match exec.execute(&backend, &bad, 0, Drag::Off) {
            Err(ExecuteError::Unsafe(SafetyViolation::Position { step, joint, .. })) => {
                assert_eq!((step, joint), (5, 1))
            }
            other => panic!("expected a position violation, got {other:?}"),
        }
    }
}
