//! DIMT-RRT on toy scenes whose obstacles come in through the validity closure.

use rand::SeedableRng;

use super::*;
use crate::planning::validity::FreeSpace;

fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

fn state(q: &[f64], v: &[f64]) -> JointSpaceState {
    JointSpaceState {
        q: q.to_vec(),
        v: v.to_vec(),
    }
}

/// A 2-D plane, |q| <= 1.5, v_max 1.5, a_max 1. Start at the origin at rest, goal at the
/// origin moving at (1, 0): the direct steering winds back along the x axis and turns
/// around at x = -v²/(2a) = -0.5, where a disk of radius 0.1 sits.
struct DiskScene {
    limits: JointLimits,
    start: JointSpaceState,
    goal: JointSpaceState,
}

const DISK: [f64; 2] = [-0.5, 0.0];

fn outside_disk(radius: f64) -> impl Fn(&[f64]) -> bool {
    move |q: &[f64]| (q[0] - DISK[0]).hypot(q[1] - DISK[1]) > radius
}

fn disk_scene() -> DiskScene {
    DiskScene {
        limits: JointLimits::new(vec![-1.5; 2], vec![1.5; 2], vec![1.5; 2], vec![1.0; 2]).unwrap(),
        start: state(&[0.0, 0.0], &[0.0, 0.0]),
        goal: state(&[0.0, 0.0], &[1.0, 0.0]),
    }
}

/// Asserts that a trajectory runs exactly from `start` to `goal` within every limit and
/// satisfies `valid` at 1 ms samples.
fn assert_solution(
    traj: &PiecewiseTrajectory,
    start: &JointSpaceState,
    goal: &JointSpaceState,
    limits: &JointLimits,
    valid: &dyn Fn(&[f64]) -> bool,
) {
    let (q0, v0) = traj.start_state().unwrap();
    let (q1, v1) = traj.end_state().unwrap();
    assert_eq!((q0, v0), (start.q.clone(), start.v.clone()));
    assert_eq!((q1, v1), (goal.q.clone(), goal.v.clone()));
    for j in 0..limits.dof() {
        let (lo, hi) = traj.position_range(j);
        assert!(
            lo >= limits.q_min()[j] && hi <= limits.q_max()[j],
            "joint {j} range"
        );
        assert!(traj.max_speed(j) <= limits.v_max()[j] * (1.0 + 1e-7));
        assert!(traj.max_acceleration(j) <= limits.a_max()[j] * (1.0 + 1e-7));
    }
    // Continuity: the pieces meet exactly.
    for w in traj.pieces().windows(2) {
        assert_eq!(w[0].end_state(), w[1].start_state());
    }
    let n = (traj.duration_s() * 1000.0).ceil() as usize;
    for k in 0..=n {
        let (q, _) = traj.state_at(traj.duration_s() * k as f64 / n as f64);
        assert!(valid(&q), "invalid configuration {q:?} at sample {k}");
    }
}

#[test]
fn direct_steering_collides_and_the_rrt_goes_around() {
    let scene = disk_scene();
    let planner_check = outside_disk(0.12); // inflated: 1/30 s sampling leaves a margin
    let truth = outside_disk(0.1);
    let direct = scene
        .limits
        .steer(&scene.start.q, &scene.start.v, &scene.goal.q, &scene.goal.v)
        .unwrap();
    let checker = EdgeChecker {
        limits: &scene.limits,
        validity: &truth,
        collision_dt_s: 1.0 / 30.0,
    };
    assert_eq!(checker.check(&direct), Err(EdgeRejection::Invalid));
    let config = RrtConfig::default();
    let mut solved = 0;
    for seed in 0..10 {
        let result = plan_dimt_rrt(
            &scene.start,
            &scene.goal,
            &scene.limits,
            &planner_check,
            &config,
            &mut rng(seed),
        );
        if let Ok(sol) = result {
            solved += 1;
            assert!(!sol.stats.direct && sol.stats.samples_used <= 80);
            assert!(sol.trajectory.duration_s() > direct.duration_s());
            assert_solution(
                &sol.trajectory,
                &scene.start,
                &scene.goal,
                &scene.limits,
                &truth,
            );
        }
    }
    assert_eq!(solved, 10, "solved {solved} of 10 seeds");
}

#[test]
fn free_space_is_the_direct_steering() {
    let scene = disk_scene();
    let sol = plan_dimt_rrt(
        &scene.start,
        &scene.goal,
        &scene.limits,
        &FreeSpace,
        &RrtConfig::default(),
        &mut rng(1),
    )
    .unwrap();
    assert!(sol.stats.direct);
    assert_eq!(sol.stats.samples_used, 1);
    // Turnaround at -0.5 then up to 1: T = 2 (sqrt(2)/2) + 1 from the bang-bang
    // formula vp = v1 / sqrt(2), T = (2 vp + v1) / a.
    let expected = 2f64.sqrt() + 1.0;
    assert!((sol.trajectory.duration_s() - expected).abs() < 1e-12);
}

#[test]
fn same_seed_same_path() {
    let scene = disk_scene();
    let check = outside_disk(0.12);
    let run = |seed| {
        plan_dimt_rrt(
            &scene.start,
            &scene.goal,
            &scene.limits,
            &check,
            &RrtConfig::default(),
            &mut rng(seed),
        )
        .map(|s| (s.trajectory, s.stats.samples_used))
    };
    assert_eq!(run(3), run(3));
}

#[test]
fn six_joint_ball_obstacle_on_the_direct_path() {
    // A1-like limits; the obstacle is a ball in joint space (radius 0.05 rad; the
    // planner sees 0.09, which covers what a 1/30 s chord at up to 4 rad/s can cut) around the wind-up point of the direct steering, the sample
    // farthest from the release configuration. (Near the goal every path has to run
    // along the release velocity, so an obstacle there would leave no way in.)
    let limits = JointLimits::new(
        vec![-2.8, -0.2, -3.0, -2.9, -1.6, -2.9],
        vec![2.8, 3.1, 0.1, 2.9, 1.6, 2.9],
        vec![3.0, 3.0, 3.0, 6.0, 6.0, 6.0],
        vec![12.5, 12.5, 12.5, 15.0, 15.0, 15.0],
    )
    .unwrap();
    let q = [0.3, 1.2, -1.0, 0.4, 0.2, -0.3];
    let start = state(&q, &[0.0; 6]);
    let goal = state(&q, &[2.5, -1.0, 0.8, 4.0, 0.5, -0.6]);
    let direct = limits.steer(&q, &start.v, &q, &goal.v).unwrap();
    let distance = |t: f64| {
        let (x, _) = direct.state_at(t);
        x.iter().zip(&q).map(|(a, b)| (a - b).powi(2)).sum::<f64>()
    };
    let t_far = (0..=1000)
        .map(|k| direct.duration_s() * k as f64 / 1000.0)
        .max_by(|a, b| distance(*a).total_cmp(&distance(*b)))
        .unwrap();
    let (centre, _) = direct.state_at(t_far);
    let ball = |radius: f64| {
        let c = centre.clone();
        move |x: &[f64]| {
            x.iter().zip(&c).map(|(a, b)| (a - b).powi(2)).sum::<f64>() > radius * radius
        }
    };
    let truth = ball(0.05);
    let checker = EdgeChecker {
        limits: &limits,
        validity: &truth,
        collision_dt_s: 1.0 / 30.0,
    };
    assert_eq!(checker.check(&direct), Err(EdgeRejection::Invalid));
    let planner_check = ball(0.09);
    let mut solved = 0;
    for seed in 0..10 {
        let r = plan_dimt_rrt(
            &start,
            &goal,
            &limits,
            &planner_check,
            &RrtConfig::default(),
            &mut rng(seed),
        );
        if let Ok(sol) = r {
            solved += 1;
            assert_solution(&sol.trajectory, &start, &goal, &limits, &truth);
        }
    }
    assert_eq!(solved, 10, "solved {solved} of 10 seeds");
}

#[test]
fn bad_input_is_refused() {
    let scene = disk_scene();
    let cfg = RrtConfig::default();
    let plan = |start: &JointSpaceState, goal: &JointSpaceState, cfg: &RrtConfig| {
        plan_dimt_rrt(
            start,
            goal,
            &scene.limits,
            &outside_disk(0.1),
            cfg,
            &mut rng(0),
        )
    };
    let short = state(&[0.0], &[0.0]);
    assert!(matches!(
        plan(&short, &scene.goal, &cfg),
        Err(RrtError::Dimension { what: "start", .. })
    ));
    let fast = state(&[0.0, 0.0], &[2.0, 0.0]);
    assert!(matches!(
        plan(&scene.start, &fast, &cfg),
        Err(RrtError::OutsideLimits { what: "goal" })
    ));
    let inside = state(&DISK, &[0.0, 0.0]);
    assert!(matches!(
        plan(&inside, &scene.goal, &cfg),
        Err(RrtError::InvalidConfiguration { what: "start" })
    ));
    let no_samples = RrtConfig {
        max_samples: 0,
        ..cfg.clone()
    };
    assert!(matches!(
        plan(&scene.start, &scene.goal, &no_samples),
        Err(RrtError::Config {
            field: "max_samples",
            ..
        })
    ));
}

#[test]
fn a_walled_in_goal_reports_no_path_with_statistics() {
    // Everything with x < -0.05 is blocked: no wind-up is possible, so no path.
    let scene = disk_scene();
    let wall = |q: &[f64]| q[0] > -0.05;
    match plan_dimt_rrt(
        &scene.start,
        &scene.goal,
        &scene.limits,
        &wall,
        &RrtConfig::default(),
        &mut rng(0),
    ) {
        Err(RrtError::NoPath { stats }) => {
            assert_eq!(stats.samples_used, 80);
            assert!(stats.forward_nodes >= 1 && stats.backward_nodes >= 1);
        }
        other => panic!("expected NoPath, got {other:?}"),
    }
}
