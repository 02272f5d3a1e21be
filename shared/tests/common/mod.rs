//! Loading the project's A1 description for tests.

#![allow(dead_code)]

use dammp_shared::{JointVector, Robot};
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use rand::Rng;

pub const A1_URDF: &str = include_str!("../../../assets/robots/a1/a1.urdf");

pub fn a1() -> Robot {
    let base = Isometry3::from_parts(
        Translation3::new(0.0, 0.0, 0.75),
        UnitQuaternion::identity(),
    );
    Robot::from_urdf_str(A1_URDF, "tcp", base).expect("the project's URDF loads")
}

pub fn random_q(robot: &Robot, rng: &mut impl Rng) -> JointVector {
    let (lo, hi) = robot.position_limits();
    std::array::from_fn(|i| rng.random_range(lo[i]..=hi[i]))
}
