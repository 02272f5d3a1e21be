use dammp_shared::robot::LinkShape;
use nalgebra::Point3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::*;

fn setup() -> Setup {
    Setup::load_default().expect("assets load")
}

fn model(s: &Setup) -> CollisionModel {
    CollisionModel::new(s, &CollisionConfig::default()).unwrap()
}

/// The scene with the arm 0.2 m above the floor and the table moved far away, so the
/// arm can reach the floor and the floor is the only obstacle in reach.
fn floor_only_setup() -> Setup {
    let mut s = low_table_setup();
    s.scene.table.center_xy_m = [10.0, 10.0];
    s
}

/// The scene with a low, small table, so the arm can reach the floor.
fn low_table_setup() -> Setup {
    let mut s = setup();
    s.scene.table.height_m = 0.2;
    s.scene.table.size_xy_m = [0.2, 0.2];
    s.scene.robot.base_xyz_m[2] = 0.2;
    s.robot.world_from_base.translation.vector.z = 0.2;
    s
}

/// Points filling a URDF primitive (link-shape frame), on a polar / Cartesian grid.
fn primitive_points(p: &Primitive) -> Vec<Point3<f64>> {
    let mut pts = Vec::new();
    match *p {
        Primitive::Cylinder { radius, length } => {
            for i in 0..=6 {
                for k in 0..24 {
                    for h in 0..=8 {
                        let (r, a) = (
                            radius * i as f64 / 6.0,
                            k as f64 * std::f64::consts::TAU / 24.0,
                        );
                        let z = length * (h as f64 / 8.0 - 0.5);
                        pts.push(Point3::new(r * a.cos(), r * a.sin(), z));
                    }
                }
            }
        }
        Primitive::Box { size } => {
            for i in 0..=6 {
                for j in 0..=6 {
                    for k in 0..=6 {
                        let f = |n: i32, s: f64| s * (n as f64 / 6.0 - 0.5);
                        pts.push(Point3::new(f(i, size[0]), f(j, size[1]), f(k, size[2])));
                    }
                }
            }
        }
        _ => unreachable!("the A1 model has cylinders and boxes only"),
    }
    pts
}

fn inside_primitive(p: &Primitive, x: &Point3<f64>) -> bool {
    match *p {
        Primitive::Cylinder { radius, length } => {
            x.x.hypot(x.y) < radius && x.z.abs() < length / 2.0
        }
        Primitive::Box { size } => (0..3).all(|i| x[i].abs() < size[i] / 2.0),
        _ => unreachable!(),
    }
}

/// World points of a body by name: URDF primitives sampled, or the ring torus sampled
/// within 3 mm of its centre circle (inside the capsule approximation, whose chords
/// stray at most 1.4 mm from the circle).
fn body_points(s: &Setup, links: &[Isometry3<f64>], name: &str) -> Vec<Point3<f64>> {
    if name == RING_BODY {
        let world_from_ring = links[s.robot.tcp_link] * tcp_from_ring(s.scene.ring.grasp_offset_m);
        let mut pts = Vec::new();
        for k in 0..96 {
            let a = k as f64 * std::f64::consts::TAU / 96.0;
            for (dr, dz) in [
                (0.0, 0.0),
                (0.003, 0.0),
                (-0.003, 0.0),
                (0.0, 0.003),
                (0.0, -0.003),
            ] {
                let r = s.scene.ring.radius_m + dr;
                pts.push(world_from_ring * Point3::new(r * a.cos(), r * a.sin(), dz));
            }
        }
        return pts;
    }
    let li = s.robot.link_index(name).unwrap();
    s.robot.links[li]
        .collision
        .iter()
        .flat_map(|ls: &LinkShape| {
            primitive_points(&ls.primitive)
                .into_iter()
                .map(move |p| links[li] * ls.link_from_shape * p)
        })
        .collect()
}

fn inside_body(s: &Setup, links: &[Isometry3<f64>], name: &str, x: &Point3<f64>) -> bool {
    let li = s.robot.link_index(name).unwrap();
    s.robot.links[li].collision.iter().any(|ls| {
        let local = (links[li] * ls.link_from_shape).inverse() * x;
        inside_primitive(&ls.primitive, &local)
    })
}

fn inside_table(s: &Setup, x: &Point3<f64>) -> bool {
    let t = &s.scene.table;
    (x.x - t.center_xy_m[0]).abs() < t.size_xy_m[0] / 2.0
        && (x.y - t.center_xy_m[1]).abs() < t.size_xy_m[1] / 2.0
        && x.z < t.height_m
        && x.z > 0.0
}

/// Brute-force collision by point sampling: some sampled point of a moving body is
/// below the floor, inside the table or inside a body it is checked against.
fn brute_force_collides(s: &Setup, m: &CollisionModel, q: &JointVector) -> bool {
    let links = s.robot.fk_links(q, &[0.0, 0.0]);
    let names = m.body_names();
    for name in names.iter().filter(|n| **n != "base_link") {
        if body_points(s, &links, name)
            .iter()
            .any(|x| x.z < 0.0 || inside_table(s, x))
        {
            return true;
        }
    }
    m.checked_pairs().iter().any(|(a, b)| {
        let (pts, other) = if b == RING_BODY { (b, a) } else { (a, b) };
        body_points(s, &links, pts)
            .iter()
            .any(|x| inside_body(s, &links, other, x))
    })
}

#[test]
fn rest_and_hand_chosen_configurations_are_free() {
    let s = setup();
    let m = model(&s);
    for q in [
        [0.0; 6],
        [0.0, 1.0, -1.0, 0.0, 0.0, 0.0],
        [1.0, 1.2, -0.8, 0.5, 0.3, 0.2],
        [-1.2, 2.0, -1.5, 1.0, -0.5, 1.0],
    ] {
        assert_eq!(m.first_collision(&q), None, "{q:?}");
        assert!(!brute_force_collides(&s, &m, &q), "{q:?}");
    }
}

#[test]
fn ring_folded_into_the_table_is_a_collision_of_the_ring() {
    // Upper arm up, forearm hanging down: the TCP stays above the table top and the
    // held ring, 8.5 cm further along the approach axis, dips into it.
    let s = setup();
    let m = model(&s);
    let q = [0.0, 1.4, -0.2, 0.0, 0.0, 0.0];
    assert!(s.robot.fk_tcp(&q).translation.z > s.scene.table.height_m);
    let links = s.robot.fk_links(&q, &[0.0, 0.0]);
    assert!(body_points(&s, &links, RING_BODY)
        .iter()
        .any(|x| inside_table(&s, x)));
    assert_eq!(m.first_collision(&q), Some(("ring".into(), "table".into())));
    assert!(brute_force_collides(&s, &m, &q));
    // Without the ring the arm is clear of the table there.
    assert_eq!(m.first_collision_without_ring(&q), None);
}

#[test]
fn forearm_folded_down_hits_the_table() {
    let s = setup();
    let m = model(&s);
    // Upper arm up, forearm bent down past vertical towards the table.
    let q = [0.0, 1.2, 0.0, 0.0, 0.0, 0.0];
    let hit = m.first_collision(&q).expect("collides");
    assert_eq!(hit.1, "table", "{hit:?}");
    assert!(brute_force_collides(&s, &m, &q));
}

/// Lowest point of the URDF cylinders and boxes of every moving link and of the ring's
/// tube, computed in closed form: a cylinder of axis a (unit), half length h and radius
/// r reaches z_c - h |a_z| - r sqrt(1 - a_z^2); a box reaches z_c - sum_i s_i/2 |e_i,z|;
/// a torus of normal n reaches z_c - R sqrt(1 - n_z^2) - tube.
fn lowest_point_z(s: &Setup, q: &JointVector) -> f64 {
    let links = s.robot.fk_links(q, &[0.0, 0.0]);
    let mut lowest = f64::INFINITY;
    for (li, link) in s.robot.links.iter().enumerate().skip(1) {
        for ls in &link.collision {
            let pose = links[li] * ls.link_from_shape;
            let c = pose.translation.z;
            let z = match ls.primitive {
                Primitive::Cylinder { radius, length } => {
                    let az = (pose.rotation * Vector3::z()).z;
                    c - length / 2.0 * az.abs() - radius * (1.0 - az * az).max(0.0).sqrt()
                }
                Primitive::Box { size } => {
                    c - (0..3)
                        .map(|i| size[i] / 2.0 * (pose.rotation * Vector3::ith(i, 1.0)).z.abs())
                        .sum::<f64>()
                }
                _ => unreachable!(),
            };
            lowest = lowest.min(z);
        }
    }
    let ring = links[s.robot.tcp_link] * tcp_from_ring(s.scene.ring.grasp_offset_m);
    let rz = (0..16)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 16.0;
            let r = s.scene.ring.radius_m;
            (ring * Point3::new(r * a.cos(), r * a.sin(), 0.0)).z
        })
        .fold(f64::INFINITY, f64::min);
    lowest.min(rz - s.scene.ring.tube_radius_m)
}

#[test]
fn arm_pointing_down_hits_the_floor() {
    let s = low_table_setup();
    let m = model(&s);
    // Upper arm horizontal towards +x, forearm pointing down past the small table.
    let q = [0.0, std::f64::consts::PI, -1.5, 0.0, 0.0, 0.0];
    assert!(lowest_point_z(&s, &q) < 0.0, "{}", lowest_point_z(&s, &q));
    let hit = m.first_collision(&q).expect("collides");
    assert_eq!(hit.1, "floor", "{hit:?}");
    assert!(brute_force_collides(&s, &m, &q));
}

#[test]
fn floor_margin_matches_the_closed_form_clearance() {
    let s = floor_only_setup();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let plain = model(&s);
    let (lo, hi) = s.robot.position_limits();
    let mut tested = 0;
    while tested < 20 {
        let q: JointVector = std::array::from_fn(|i| rng.random_range(lo[i]..hi[i]));
        let clearance = lowest_point_z(&s, &q);
        if plain.config_collides(&q) || !(0.01..0.3).contains(&clearance) {
            continue;
        }
        // f32 shapes: allow 1e-5 m either side.
        for (margin, expect) in [(clearance - 1e-4, false), (clearance + 1e-4, true)] {
            let cfg = CollisionConfig {
                environment_margin_m: margin,
                ..CollisionConfig::default()
            };
            let m = CollisionModel::new(&s, &cfg).unwrap();
            let hit = m.first_collision(&q);
            if expect {
                assert_eq!(hit.expect("collides with the margin").1, "floor");
            } else {
                assert_eq!(hit, None, "q {q:?} clearance {clearance} margin {margin}");
            }
        }
        tested += 1;
    }
}

#[test]
fn agrees_with_brute_force_point_sampling() {
    let s = setup();
    let m = model(&s);
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let (lo, hi) = s.robot.position_limits();
    let (mut both, mut model_only, mut free) = (0, 0, 0);
    for _ in 0..400 {
        let q: JointVector = std::array::from_fn(|i| rng.random_range(lo[i]..hi[i]));
        let brute = brute_force_collides(&s, &m, &q);
        let exact = m.config_collides(&q);
        // Sampled points lie inside the true shapes: a brute-force hit is a collision.
        assert!(!brute || exact, "missed collision at {q:?}");
        match (brute, exact) {
            (true, true) => both += 1,
            (false, true) => model_only += 1,
            _ => free += 1,
        }
    }
    println!("collisions found by both {both}, by the model only {model_only}, free {free}");
    // Point sampling misses only grazing contacts between grid points.
    assert!(model_only * 10 <= both, "{model_only} vs {both}");
    assert!(both > 20 && free > 20);
}

#[test]
fn exclusions_are_the_documented_ones() {
    let s = setup();
    let m = model(&s);
    let mut got: Vec<(String, String, ExclusionReason)> = m
        .excluded_pairs()
        .iter()
        .map(|e| (e.a.clone(), e.b.clone(), e.reason))
        .collect();
    got.sort();
    use ExclusionReason::*;
    let mut want: Vec<(String, String, ExclusionReason)> = [
        ("arm_seg1", "arm_seg2", ParentChild),
        ("arm_seg2", "arm_seg3", ParentChild),
        ("arm_seg3", "arm_seg4", ParentChild),
        ("arm_seg4", "arm_seg5", ParentChild),
        ("arm_seg5", "arm_seg6", ParentChild),
        ("arm_seg5", "ring", Unreachable),
        ("arm_seg6", "gripper1", ParentChild),
        ("arm_seg6", "gripper2", ParentChild),
        ("arm_seg6", "ring", Rigid),
        ("base_link", "arm_seg1", ParentChild),
        ("gripper1", "gripper2", Rigid),
        ("gripper1", "ring", Rigid),
        ("gripper2", "ring", Rigid),
    ]
    .into_iter()
    .map(|(a, b, r)| (a.to_string(), b.to_string(), r))
    .collect();
    want.sort();
    assert_eq!(got, want);
    // Every pair is either checked or excluded: 10 bodies, 45 pairs.
    assert_eq!(m.checked_pairs().len() + m.excluded_pairs().len(), 45);
}

#[test]
fn self_collisions_of_the_ring_are_found_and_confirmed() {
    let s = setup();
    let m = model(&s);
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let (lo, hi) = s.robot.position_limits();
    let (mut found, mut confirmed) = (0, 0);
    for _ in 0..3000 {
        let q: JointVector = std::array::from_fn(|i| rng.random_range(lo[i]..hi[i]));
        let Some((a, b)) = m.first_collision(&q) else {
            continue;
        };
        if b == RING_BODY && a != "table" && a != "floor" {
            found += 1;
            confirmed += usize::from(brute_force_collides(&s, &m, &q));
        }
    }
    println!("ring self collisions {found}, confirmed by point sampling {confirmed}");
    assert!(found >= 3, "{found}");
    assert!(confirmed * 2 >= found, "{confirmed} of {found}");
}

#[test]
fn bad_config_is_refused() {
    let s = setup();
    let bad = CollisionConfig {
        environment_margin_m: f64::NAN,
        ..CollisionConfig::default()
    };
    assert!(matches!(
        CollisionModel::new(&s, &bad),
        Err(CollisionError::BadMargin { .. })
    ));
    let bad = CollisionConfig {
        ring_capsules: 2,
        ..CollisionConfig::default()
    };
    assert_eq!(
        CollisionModel::new(&s, &bad).err(),
        Some(CollisionError::TooFewRingCapsules { count: 2 })
    );
    let m = model(&s);
    assert!(m.config_collides(&[f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0]));
}
