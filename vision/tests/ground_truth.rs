//! The detector on rendered frames whose truth is known: the workbench camera, the
//! scene's ring and peg, clutter on the floor, sensor noise and blur.

use dammp_vision::accuracy::{flights, placements, single_frame, tracks};
use dammp_vision::detect::{detect_frame, Plane};
use dammp_vision::landing::{landing_from_frames, FrameInput, LandingRequest};
use dammp_vision::render::{render, Look, RingPose, Scene};
use dammp_vision::{Camera, Geometry};
use nalgebra::{Point3, Vector2};

fn g() -> Geometry {
    Geometry::default()
}

fn resting(x: f64, y: f64) -> Point3<f64> {
    Point3::new(x, y, g().tube_radius_m)
}

fn scene(ring: Option<Point3<f64>>, peg: Option<(f64, f64)>, clutter: u64) -> Scene {
    Scene {
        ring: ring.map(RingPose::flat),
        disc: None,
        peg: peg.map(|(x, y)| Vector2::new(x, y)),
        clutter: Some(clutter),
    }
}

/// Renders and detects in single-frame mode on the floor plane.
fn detect(s: &Scene, look: &Look) -> dammp_vision::FrameDetection {
    let cam = Camera::workbench();
    let f = render(&cam, s, &g(), look);
    detect_frame(&cam, &f.rgb, &g(), Plane::Known(g().tube_radius_m))
}

fn horizontal_error(found: &Point3<f64>, truth: &Point3<f64>) -> f64 {
    (found.x - truth.x).hypot(found.y - truth.y)
}

#[test]
fn a_free_ring_and_the_peg_are_found_where_they_are() {
    for (i, (x, y)) in [(1.1, 0.2), (1.9, -0.6), (2.3, 0.9)]
        .into_iter()
        .enumerate()
    {
        let ring = resting(x, y);
        let peg = (x + 0.25, y - 0.1);
        let d = detect(
            &scene(Some(ring), Some(peg), i as u64),
            &Look {
                seed: i as u64,
                ..Look::default()
            },
        );
        let r = d.ring.unwrap_or_else(|| panic!("{:?}", d.reason));
        let e = horizontal_error(&r.centre, &ring);
        assert!(e < 0.003, "ring at ({x}, {y}): error {e}");
        assert!(
            r.sigma_m > 0.0 && r.sigma_m < 0.005 && e < 5.0 * r.sigma_m,
            "{} vs {e}",
            r.sigma_m
        );
        assert!(r.confidence > 0.8, "{}", r.confidence);
        // The back-projected conic's centre is the circle's; the ellipses' centre is
        // a fraction of a millimetre off at this camera.
        assert!(r.ellipse_centre_offset_m > 0.0 && r.ellipse_centre_offset_m < 0.002);
        let p = d.peg.expect("peg");
        let pe = (p.xy - Vector2::new(peg.0, peg.1)).norm();
        assert!(pe < 0.008, "peg error {pe}");
    }
}

#[test]
fn a_ringer_and_a_peg_hiding_part_of_the_band() {
    // The peg through the hole, off the centre.
    let ring = resting(1.6, 0.3);
    let d = detect(&scene(Some(ring), Some((1.63, 0.28)), 5), &Look::default());
    let r = d.ring.unwrap_or_else(|| panic!("{:?}", d.reason));
    assert!(horizontal_error(&r.centre, &ring) < 0.003);
    assert!(d.peg.is_some());
    // The peg standing on the band, between the ring and the camera: it hides part of
    // both edges and joins them into one contour.
    let ring = resting(2.0, -0.5);
    let towards_camera = (Vector2::new(1.2, 0.0) - Vector2::new(2.0, -0.5)).normalize() * 0.075;
    let peg = (2.0 + towards_camera.x, -0.5 + towards_camera.y);
    let d = detect(&scene(Some(ring), Some(peg), 6), &Look::default());
    let r = d.ring.unwrap_or_else(|| panic!("{:?}", d.reason));
    assert!(horizontal_error(&r.centre, &ring) < 0.003);
}

#[test]
fn a_ring_half_out_of_the_frame_is_found_with_less_confidence() {
    let cam = Camera::workbench();
    // The floor point seen at the frame's left edge, mid-height.
    let n = cam.normalized(0.0, 480.0);
    let edge = cam.on_plane(n, g().tube_radius_m).unwrap();
    let ring = resting(edge.x, edge.y);
    let d = detect(&scene(Some(ring), None, 7), &Look::default());
    let r = d.ring.unwrap_or_else(|| panic!("{:?}", d.reason));
    assert!(horizontal_error(&r.centre, &ring) < 0.01, "{:?}", r.centre);
    assert!(r.confidence < 0.75, "{}", r.confidence);
}

#[test]
fn no_ring_a_solid_disc_and_a_wrong_plane_say_so() {
    let d = detect(&scene(None, Some((1.5, 0.0)), 8), &Look::default());
    assert!(d.ring.is_none());
    assert!(
        d.reason.as_deref().unwrap().starts_with("no ring"),
        "{:?}",
        d.reason
    );
    assert!(d.peg.is_some());

    let disc = Scene {
        disc: Some(resting(1.7, 0.2)),
        ..scene(None, None, 9)
    };
    let d = detect(&disc, &Look::default());
    assert!(d.ring.is_none(), "a disc is not a ring");
    assert!(
        d.reason.as_deref().unwrap().contains("solid disc"),
        "{:?}",
        d.reason
    );

    // The ring on the floor, detected as if it lay 0.4 m up.
    let cam = Camera::workbench();
    let f = render(
        &cam,
        &scene(Some(resting(1.8, 0.1)), None, 10),
        &g(),
        &Look::default(),
    );
    let d = detect_frame(&cam, &f.rgb, &g(), Plane::Known(0.4));
    assert!(d.ring.is_none());
    assert!(
        d.reason.as_deref().unwrap().contains("wrong plane height"),
        "{:?}",
        d.reason
    );
}

#[test]
fn heavy_noise_and_blur_cost_accuracy_but_not_the_ring() {
    let ring = resting(2.1, 0.4);
    let look = Look {
        noise: 14.0,
        blur_px: 1.4,
        ..Look::default()
    };
    let d = detect(&scene(Some(ring), Some((2.0, 0.45)), 11), &look);
    let r = d.ring.unwrap_or_else(|| panic!("{:?}", d.reason));
    assert!(horizontal_error(&r.centre, &ring) < 0.006);
}

#[test]
fn rendering_and_detection_are_deterministic() {
    let cam = Camera::workbench();
    let s = scene(Some(resting(1.4, -0.3)), Some((1.45, -0.3)), 12);
    let a = render(&cam, &s, &g(), &Look::default());
    let b = render(&cam, &s, &g(), &Look::default());
    assert_eq!(a.rgb.as_raw(), b.rgb.as_raw());
    let c = render(
        &cam,
        &s,
        &g(),
        &Look {
            seed: 99,
            ..Look::default()
        },
    );
    assert_ne!(a.rgb.as_raw(), c.rgb.as_raw(), "the noise follows the seed");
    let da = detect_frame(&cam, &a.rgb, &g(), Plane::Known(g().tube_radius_m));
    let db = detect_frame(&cam, &b.rgb, &g(), Plane::Known(g().tube_radius_m));
    assert_eq!(da, db);
}

#[test]
fn placements_over_the_target_area_in_single_frame_mode() {
    // The acceptance figure's run (100 placements) is `dammp bench detect`; here a
    // smaller draw of other seeds.
    let s = single_frame(
        &Camera::workbench(),
        &placements(7, 8, &g()),
        &g(),
        &Look::default(),
    );
    assert_eq!(s.found, 8, "{s:?}");
    assert!(s.median_m <= 0.005 && s.max_m <= 0.02, "{s:?}");
}

#[test]
fn flights_cross_the_peg_top_plane_where_the_track_says() {
    let fl = flights(8, 2, 15, 60.0, &g());
    for depth in [false, true] {
        let s = tracks(
            &Camera::workbench(),
            &fl,
            60.0,
            depth,
            &g(),
            &Look::default(),
        );
        assert_eq!(s.found, 2, "{s:?}");
        assert!(
            s.max_m <= 0.015 && s.median_m <= 0.01,
            "depth {depth}: {s:?}"
        );
    }
}

#[test]
fn bad_input_is_refused() {
    let cam = Camera::workbench();
    let small = image::RgbImage::new(640, 480);
    let req = |frames: Vec<image::RgbImage>, plane_z, fps| LandingRequest {
        camera: cam.clone(),
        frames: frames
            .into_iter()
            .map(|rgb| FrameInput { rgb, depth: None })
            .collect(),
        plane_z,
        fps,
        geometry: g(),
    };
    let e = landing_from_frames(&req(vec![small], Some(0.0), None))
        .unwrap_err()
        .to_string();
    assert!(e.contains("640x480") && e.contains("1280x960"), "{e}");
    let frame = image::RgbImage::new(1280, 960);
    let e = landing_from_frames(&req(vec![frame.clone()], None, None))
        .unwrap_err()
        .to_string();
    assert!(e.contains("--plane-z"), "{e}");
    let e = landing_from_frames(&req(
        vec![frame.clone(), frame.clone(), frame.clone()],
        Some(0.0),
        Some(60.0),
    ))
    .unwrap_err()
    .to_string();
    assert!(e.contains("single frame"), "{e}");
    let e = landing_from_frames(&req(
        vec![frame.clone(), frame.clone(), frame.clone()],
        None,
        None,
    ))
    .unwrap_err()
    .to_string();
    assert!(e.contains("--fps"), "{e}");
    // A black frame is good input with nothing in it.
    let l = landing_from_frames(&req(vec![frame], Some(0.005), None)).unwrap();
    assert!(l.ring.is_none() && l.target.is_none() && l.reason.is_some());
}
