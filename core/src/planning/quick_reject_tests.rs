use super::*;
use crate::collision::CollisionConfig;

fn fixture() -> (Setup, CollisionModel) {
    let setup = Setup::load_default().unwrap();
    let collision = CollisionModel::new(&setup, &CollisionConfig::default()).unwrap();
    (setup, collision)
}

fn check(s: &Setup, m: &CollisionModel, q: JointVector, qd: JointVector) -> Result<(), Rejection> {
    quick_reject(s, m, &QuickRejectConfig::default(), &q, &qd)
}

const FREE_Q: JointVector = [0.0, 1.0, -1.0, 0.0, 0.0, 0.0];

#[test]
fn accepts_a_state_with_room_everywhere() {
    let (s, m) = fixture();
    // Wind-up 0.5^2 / (2 * 12.5) = 0.01 rad; tail 0.05 + 0.01 rad: far from every limit.
    assert_eq!(
        check(&s, &m, FREE_Q, [0.5, 0.0, 0.0, 0.5, 0.0, 0.0]),
        Ok(())
    );
    assert_eq!(check(&s, &m, FREE_Q, [0.0; 6]), Ok(()));
}

#[test]
fn refuses_velocity_above_the_limit() {
    let (s, m) = fixture();
    let r = check(&s, &m, FREE_Q, [0.0, 0.0, 0.0, 30.0, 0.0, 0.0]).unwrap_err();
    assert!(
        matches!(r, Rejection::VelocityLimit { joint: 3, .. }),
        "{r:?}"
    );
    assert_eq!(r.name(), "velocity_limit");
    let r = check(&s, &m, FREE_Q, [f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0]).unwrap_err();
    assert!(
        matches!(r, Rejection::VelocityLimit { joint: 0, .. }),
        "{r:?}"
    );
}

#[test]
fn refuses_a_release_outside_the_range() {
    let (s, m) = fixture();
    let mut q = FREE_Q;
    q[1] = -0.1; // joint 2 range is [0, 3.1415]
    let r = check(&s, &m, q, [0.0; 6]).unwrap_err();
    assert!(
        matches!(r, Rejection::PositionLimit { joint: 1, .. }),
        "{r:?}"
    );
    assert_eq!(r.name(), "position_limit");
}

#[test]
fn refuses_missing_wind_up_room() {
    let (s, m) = fixture();
    let mut q = FREE_Q;
    q[1] = 0.05; // 0.05 rad above joint 2's lower limit
                 // q̇ = +2 rad/s needs 2^2 / (2 * 12.5) = 0.16 rad behind q, below it.
    let r = check(&s, &m, q, [0.0, 2.0, 0.0, 0.0, 0.0, 0.0]).unwrap_err();
    match r {
        Rejection::WindUpRoom {
            joint,
            needed_rad,
            available_rad,
        } => {
            assert_eq!(joint, 1);
            assert!((needed_rad - 0.16).abs() < 1e-12);
            assert!((available_rad - 0.05).abs() < 1e-12);
        }
        other => panic!("{other:?}"),
    }
    // Just enough room passes this test (and the tail goes the other way).
    q[1] = 0.16 + 1e-6;
    assert_eq!(check(&s, &m, q, [0.0, 2.0, 0.0, 0.0, 0.0, 0.0]), Ok(()));
}

#[test]
fn refuses_a_tail_that_leaves_the_range_at_the_predicted_time() {
    let (s, m) = fixture();
    let mut q = FREE_Q;
    q[2] = -0.3; // joint 3 range is [-3.3161, 0]
                 // Settle: -0.3 + 2 t reaches -0.1 at t = 0.1 s. Brake at 12.5 rad/s^2:
                 // -0.1 + 2 tau - 6.25 tau^2 = 0 at tau = (2 - sqrt(1.5)) / 12.5 = 0.062020 s.
    let crossing = 0.1 + (2.0 - 1.5f64.sqrt()) / 12.5;
    let r = check(&s, &m, q, [0.0, 0.0, 2.0, 0.0, 0.0, 0.0]).unwrap_err();
    match r {
        Rejection::TailPositionLimit {
            joint,
            time_s,
            q_rad,
        } => {
            assert_eq!(joint, 2);
            assert!(
                time_s >= crossing && time_s < crossing + 1.0 / 240.0,
                "{time_s}"
            );
            assert!(q_rad > 0.0);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn refuses_a_tail_that_swings_into_the_table() {
    let (s, m) = fixture();
    // Raising joint 2 from 0 with the forearm folded tips the hand over towards the
    // table: q = [0, 1.5, 0, ...] puts the ring into it. Find the boundary by bisection.
    let at = |a: f64| [0.0, a, 0.0, 0.0, 0.0, 0.0];
    assert!(!m.config_collides(&at(0.5)) && m.config_collides(&at(1.5)));
    let (mut lo, mut hi) = (0.5, 1.5);
    for _ in 0..30 {
        let mid = 0.5 * (lo + hi);
        if m.config_collides(&at(mid)) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    // 0.05 rad before the boundary; 1 rad/s moves 0.1 + 0.04 rad after release.
    let q = at(lo - 0.05);
    assert!(!m.config_collides(&q));
    let r = check(&s, &m, q, [0.0, 1.0, 0.0, 0.0, 0.0, 0.0]).unwrap_err();
    match &r {
        Rejection::TailCollision { time_s, b, .. } => {
            assert_eq!(b, "table");
            // Reached at 0.05 s at the earliest, checked every 1/30 s.
            assert!(*time_s >= 0.05 && *time_s <= 0.14 + 1.0 / 30.0, "{time_s}");
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(r.name(), "tail_collision");
    // Moving away from the table instead is fine.
    assert_eq!(check(&s, &m, q, [0.0, -1.0, 0.0, 0.0, 0.0, 0.0]), Ok(()));
}

#[test]
fn reasons_serialize_with_their_names() {
    let r = Rejection::WindUpRoom {
        joint: 1,
        needed_rad: 0.2,
        available_rad: 0.1,
    };
    let v = serde_json::to_value(&r).unwrap();
    assert_eq!(v["reason"], "wind_up_room");
    assert_eq!(v["joint"], 1);
}
