//! The planning pipeline's stability filter on the `sim` backend: the motion is
//! executed twice without drag, the second time with every joint target offset by a
//! small seeded amount, and both landings are returned.

use dammp_shared::{JointTrajectory, JointVector, DOF};

use super::{Drag, ExecutionBackend, SimBackend, ThrowRequest};
use crate::planning::StabilityCheck;

/// The `sim` backend is the pipeline's [`StabilityCheck`]: a [`crate::planning::Planner`]
/// borrows it directly.
impl StabilityCheck for SimBackend {
    fn landings(
        &self,
        motion: &JointTrajectory,
        release_step: usize,
        target: [f64; 2],
        perturbation: &JointVector,
    ) -> Result<[[f64; 2]; 2], String> {
        let nominal = ThrowRequest {
            trajectory: motion.clone(),
            release_step,
            target,
        };
        let mut shifted = motion.clone();
        for q in &mut shifted.q {
            for j in 0..DOF {
                q[j] += perturbation[j];
            }
        }
        let perturbed = ThrowRequest {
            trajectory: shifted,
            ..nominal.clone()
        };
        let a = self
            .execute(&nominal, 0, Drag::PLANNING)
            .map_err(|e| e.to_string())?;
        let b = self
            .execute(&perturbed, 1, Drag::PLANNING)
            .map_err(|e| e.to_string())?;
        Ok([a.landing.xy, b.landing.xy])
    }
}
