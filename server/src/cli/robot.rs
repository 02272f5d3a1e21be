//! `dammp robot info|fk|ik`.

use clap::Subcommand;
use dammp_shared::{JointVector, DOF};
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde_json::{json, Value};

use super::output::{parse_list, AppError, Report};
use dammp_app::ErrorKind;
use dammp_core::config::Setup;
use dammp_core::kinematics::{IkConfig, IkError, IkSolver};

#[derive(Debug, Subcommand)]
pub enum RobotCommand {
    /// Joints, limits, links and the tool frame.
    Info,
    /// Forward kinematics: world poses of the TCP and every link.
    Fk {
        /// Six joint angles in radians, comma-separated.
        #[arg(long, allow_hyphen_values = true)]
        q: String,
    },
    /// Inverse kinematics of a TCP pose in the world frame.
    Ik {
        /// x,y,z (m) and roll,pitch,yaw (rad, fixed axes: R = Rz(yaw) Ry(pitch) Rx(roll)).
        #[arg(long, allow_hyphen_values = true)]
        pose: String,
        /// Seed of the random restarts.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Optional first guess: six joint angles, comma-separated.
        #[arg(long, allow_hyphen_values = true)]
        initial: Option<String>,
    },
}

/// A pose as the API and CLI write it.
pub fn pose_json(pose: &Isometry3<f64>) -> Value {
    let t = pose.translation.vector;
    let q = pose.rotation.coords; // (i, j, k, w)
    let (r, p, y) = pose.rotation.euler_angles();
    json!({
        "position": [t.x, t.y, t.z],
        "quaternion_xyzw": [q.x, q.y, q.z, q.w],
        "rpy": [r, p, y],
    })
}

fn fmt_pose(pose: &Isometry3<f64>) -> String {
    let t = pose.translation.vector;
    let (r, p, y) = pose.rotation.euler_angles();
    format!(
        "xyz = [{:8.5}, {:8.5}, {:8.5}] m  rpy = [{:8.5}, {:8.5}, {:8.5}] rad",
        t.x, t.y, t.z, r, p, y
    )
}

pub fn run(command: RobotCommand) -> Result<Report, AppError> {
    let setup = Setup::load_default()?;
    match command {
        RobotCommand::Info => Ok(info(&setup)),
        RobotCommand::Fk { q } => {
            let q = parse_list(&q, DOF, "--q")?;
            fk(&setup, &std::array::from_fn(|i| q[i]))
        }
        RobotCommand::Ik {
            pose,
            seed,
            initial,
        } => {
            let p = parse_list(&pose, 6, "--pose")?;
            let target = Isometry3::from_parts(
                Translation3::new(p[0], p[1], p[2]),
                UnitQuaternion::from_euler_angles(p[3], p[4], p[5]),
            );
            let initial = initial
                .map(|s| parse_list(&s, DOF, "--initial"))
                .transpose()?
                .map(|v| -> JointVector { std::array::from_fn(|i| v[i]) });
            ik(&setup, &target, initial.as_ref(), seed)
        }
    }
}

fn info(setup: &Setup) -> Report {
    let robot = &setup.robot;
    let acc = setup.scene.robot.acceleration_limits;
    let joints: Vec<Value> = (0..DOF)
        .map(|i| {
            let j = robot.arm_joint(i);
            json!({
                "name": j.name,
                "lower": j.lower,
                "upper": j.upper,
                "velocity_limit": j.velocity_limit,
                "acceleration_limit": acc[i],
                "effort_limit": j.effort_limit,
            })
        })
        .collect();
    let fingers: Vec<Value> = robot
        .finger_joints
        .iter()
        .map(|&ji| {
            let j = &robot.joints[ji];
            json!({"name": j.name, "lower": j.lower, "upper": j.upper, "velocity_limit": j.velocity_limit})
        })
        .collect();
    let zero = robot.fk_tcp(&[0.0; DOF]);
    let json = json!({
        "name": robot.name,
        "urdf": setup.scene.robot.urdf,
        "base_xyz_m": setup.scene.robot.base_xyz_m,
        "joints": joints,
        "fingers": fingers,
        "links": robot.links.iter().map(|l| l.name.clone()).collect::<Vec<_>>(),
        "tcp": {"link": robot.links[robot.tcp_link].name, "pose_at_zero": pose_json(&zero)},
    });
    let mut text = format!("robot {} ({})\n", robot.name, setup.scene.robot.urdf);
    text += "joint          lower     upper   vel(rad/s) acc(rad/s2) effort(Nm)\n";
    for i in 0..DOF {
        let j = robot.arm_joint(i);
        text += &format!(
            "{:<12} {:8.4} {:8.4} {:10.3} {:10.2} {:10.1}\n",
            j.name, j.lower, j.upper, j.velocity_limit, acc[i], j.effort_limit
        );
    }
    for &ji in &robot.finger_joints {
        let j = &robot.joints[ji];
        text += &format!(
            "{:<12} {:8.4} {:8.4} {:10.3} (prismatic, m)\n",
            j.name, j.lower, j.upper, j.velocity_limit
        );
    }
    text += &format!(
        "tcp link `{}`; at q = 0: {}\n",
        robot.links[robot.tcp_link].name,
        fmt_pose(&zero)
    );
    Report { json, text }
}

fn fk(setup: &Setup, q: &JointVector) -> Result<Report, AppError> {
    let robot = &setup.robot;
    if !robot.within_limits(q, 1e-9) {
        let (lo, hi) = robot.position_limits();
        return Err(AppError::invalid(format!(
            "q outside the joint limits (lower {lo:?}, upper {hi:?})"
        )));
    }
    let tcp = robot.fk_tcp(q);
    let poses = robot.fk_links(q, &[]);
    let mut links = serde_json::Map::new();
    let mut text = format!("tcp: {}\n", fmt_pose(&tcp));
    for (link, pose) in robot.links.iter().zip(&poses) {
        links.insert(link.name.clone(), pose_json(pose));
        text += &format!("{:<10} {}\n", link.name, fmt_pose(pose));
    }
    Ok(Report {
        json: json!({"q": q, "tcp": pose_json(&tcp), "links": links}),
        text,
    })
}

fn ik(
    setup: &Setup,
    target: &Isometry3<f64>,
    initial: Option<&JointVector>,
    seed: u64,
) -> Result<Report, AppError> {
    let solver = IkSolver::new(&setup.robot, IkConfig::default());
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    match solver.solve(target, initial, &mut rng) {
        Ok(sol) => Ok(Report {
            json: json!({
                "q": sol.q,
                "position_error_m": sol.position_error_m,
                "rotation_error_rad": sol.rotation_error_rad,
                "starts": sol.starts,
            }),
            text: format!(
                "q = {:?}\nerror: {:.2e} m, {:.2e} rad ({} starts)",
                sol.q, sol.position_error_m, sol.rotation_error_rad, sol.starts
            ),
        }),
        Err(e @ IkError::NotFinite) => Err(AppError::invalid(e.to_string())),
        Err(e) => Err(AppError::from_source(ErrorKind::NoSolution, e)),
    }
}
