//! Forward kinematics of the links that carry collision bodies, without allocation
//! per link: the joint tree is walked in a precomputed parent-first order, fingers at
//! their closed value 0.

use dammp_shared::robot::JointKind;
use dammp_shared::{JointVector, Robot};
use nalgebra::Isometry3;

/// One step of the walk: the pose of `link` is the pose of `parent` times the joint's
/// transform at its value.
#[derive(Debug, Clone)]
struct Step {
    link: usize,
    parent: usize,
    joint: usize,
    /// Index into q for arm joints; None for fixed joints and the closed fingers.
    arm_index: Option<usize>,
}

/// The walk over a robot's joint tree.
#[derive(Debug, Clone)]
pub(super) struct LinkChain {
    robot: Robot,
    root: usize,
    steps: Vec<Step>,
}

impl LinkChain {
    pub(super) fn new(robot: &Robot) -> Self {
        let n = robot.links.len();
        let root = (0..n)
            .find(|&l| robot.links[l].parent_joint.is_none())
            .unwrap_or(0);
        let mut placed = vec![false; n];
        placed[root] = true;
        let mut steps = Vec::with_capacity(n);
        // Parent-first order: repeat until every reachable link is placed.
        let mut progress = true;
        while progress {
            progress = false;
            for (ji, j) in robot.joints.iter().enumerate() {
                if placed[j.parent_link] && !placed[j.child_link] {
                    placed[j.child_link] = true;
                    progress = true;
                    steps.push(Step {
                        link: j.child_link,
                        parent: j.parent_link,
                        joint: ji,
                        arm_index: robot.arm_joints.iter().position(|&a| a == ji),
                    });
                }
            }
        }
        Self {
            robot: robot.clone(),
            root,
            steps,
        }
    }

    /// World pose of every link (URDF order) at arm configuration `q`.
    pub(super) fn poses(&self, q: &JointVector) -> Vec<Isometry3<f64>> {
        let mut poses = vec![Isometry3::identity(); self.robot.links.len()];
        poses[self.root] = self.robot.world_from_base;
        for s in &self.steps {
            let joint = &self.robot.joints[s.joint];
            let value = match (joint.kind, s.arm_index) {
                (JointKind::Fixed, _) | (_, None) => 0.0,
                (_, Some(i)) => q[i],
            };
            poses[s.link] = poses[s.parent] * joint.transform(value);
        }
        poses
    }
}

#[cfg(test)]
mod tests {
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::*;
    use crate::config::Setup;

    #[test]
    fn matches_the_robot_model() {
        let setup = Setup::load_default().unwrap();
        let chain = LinkChain::new(&setup.robot);
        let (lo, hi) = setup.robot.position_limits();
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        for _ in 0..100 {
            let q: JointVector = std::array::from_fn(|i| rng.random_range(lo[i]..hi[i]));
            let expected = setup.robot.fk_links(&q, &[0.0, 0.0]);
            for (a, b) in chain.poses(&q).iter().zip(&expected) {
                assert!((a.translation.vector - b.translation.vector).norm() < 1e-12);
                assert!(a.rotation.angle_to(&b.rotation) < 1e-12);
            }
        }
    }
}
