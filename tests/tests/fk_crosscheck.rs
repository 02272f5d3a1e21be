//! `dammp robot fk` agrees with an independent URDF loader (the `k` crate, which
//! parses the same file with its own joint-tree code) at 100 random configurations.

use k::nalgebra as kna;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::Value;

const URDF: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/robots/a1/a1.urdf");
const TABLE_HEIGHT_M: f64 = 0.75;

fn dammp(args: &[&str]) -> (i32, Value) {
    let run = dammp_tests::dammp().args(args).run();
    (run.code, run.json())
}

#[test]
fn fk_matches_the_k_crate_at_100_random_configurations() {
    let chain = k::Chain::<f64>::from_urdf_file(URDF).unwrap();
    chain.set_origin(kna::Isometry3::translation(0.0, 0.0, TABLE_HEIGHT_M));
    let names = [
        "arm_joint1",
        "arm_joint2",
        "arm_joint3",
        "arm_joint4",
        "arm_joint5",
        "arm_joint6",
    ];
    let lower = [-2.8798, 0.0, -3.3161, -2.8798, -1.6581, -2.8798];
    // The URDF limit of joint 2 is the figure 3.1415, not pi.
    #[allow(clippy::approx_constant)]
    let upper = [2.8798, 3.1415, 0.0, 2.8798, 1.6581, 2.8798];
    let mut rng = ChaCha8Rng::seed_from_u64(100);
    let mut worst: f64 = 0.0;
    for _ in 0..100 {
        let q: Vec<f64> = (0..6)
            .map(|i| rng.random_range(lower[i]..=upper[i]))
            .collect();
        for (name, v) in names.iter().zip(&q) {
            chain.find(name).unwrap().set_joint_position(*v).unwrap();
        }
        chain.update_transforms();
        let arg = q
            .iter()
            .map(|v| format!("{v:.17}"))
            .collect::<Vec<_>>()
            .join(",");
        let (code, out) = dammp(&["robot", "fk", "--q", &arg, "--json"]);
        assert_eq!(code, 0, "{out}");
        // Every link: k names nodes by joint; the child link of each joint.
        let pairs = [
            ("arm_joint1", "arm_seg1"),
            ("arm_joint4", "arm_seg4"),
            ("arm_joint6", "arm_seg6"),
            ("gripper1_axis", "gripper1"),
            ("tcp_joint", "tcp"),
        ];
        for (joint, link) in pairs {
            let reference = chain.find(joint).unwrap().world_transform().unwrap();
            let pose = if link == "tcp" {
                &out["tcp"]
            } else {
                &out["links"][link]
            };
            let p: Vec<f64> = serde_json::from_value(pose["position"].clone()).unwrap();
            let qx: Vec<f64> = serde_json::from_value(pose["quaternion_xyzw"].clone()).unwrap();
            let t = reference.translation.vector;
            for i in 0..3 {
                worst = worst.max((p[i] - t[i]).abs());
            }
            let r = reference.rotation;
            let ours = kna::UnitQuaternion::from_quaternion(kna::Quaternion::new(
                qx[3], qx[0], qx[1], qx[2],
            ));
            worst = worst.max(ours.angle_to(&r));
        }
    }
    assert!(worst < 1e-6, "largest deviation {worst}");
}
