//! `dammp detect-landing` through the binary: frames and a camera written as files the
//! way a lab's camera would give them, one JSON object out, exit codes for bad input.

use std::path::Path;

use dammp_tests::dammp;
use dammp_vision::accuracy::flights;
use dammp_vision::render::{render, Look, Renderer, RingPose, Scene};
use dammp_vision::{Camera, Geometry};
use nalgebra::{Point3, Vector2};

/// Runs a command line that must fail; answers what it printed.
fn refused(args: &[&str]) -> String {
    let run = dammp().json().args(args).run();
    assert_ne!(run.code, 0, "{args:?} succeeded: {}", run.stdout);
    format!("{} {}", run.stdout, run.stderr)
}

fn write_camera(dir: &Path, cam: &Camera) -> String {
    let path = dir.join("camera.json");
    std::fs::write(&path, serde_json::to_string_pretty(&cam.to_file()).unwrap()).unwrap();
    path.to_str().unwrap().to_string()
}

#[test]
fn a_resting_ring_and_the_peg_from_one_frame() {
    let dir = tempfile::tempdir().unwrap();
    let (cam, g) = (Camera::workbench(), Geometry::default());
    let ring = Point3::new(1.72, -0.31, g.tube_radius_m);
    let scene = Scene {
        ring: Some(RingPose::flat(ring)),
        disc: None,
        peg: Some(Vector2::new(1.75, -0.3)),
        clutter: Some(4),
    };
    let frame = dir.path().join("frame.png");
    render(&cam, &scene, &g, &Look::default())
        .rgb
        .save(&frame)
        .unwrap();
    let camera = write_camera(dir.path(), &cam);
    let frame = frame.to_str().unwrap();
    let on_plane = |z: &str| {
        dammp()
            .json()
            .args(&[
                "detect-landing",
                "--image",
                frame,
                "--camera",
                &camera,
                "--plane-z",
                z,
            ])
            .run()
    };
    let v = on_plane("0.005").success().json();
    let r = &v["ring"];
    let err = (r["x"].as_f64().unwrap() - ring.x).hypot(r["y"].as_f64().unwrap() - ring.y);
    assert!(err < 0.003, "{v}");
    assert!(
        r["sigma_m"].as_f64().unwrap() > 0.0 && r["confidence"].as_f64().unwrap() > 0.8,
        "{v}"
    );
    assert!((r["z"].as_f64().unwrap() - 0.005).abs() < 1e-12);
    let t = &v["target"];
    assert!(
        (t["x"].as_f64().unwrap() - 1.75).hypot(t["y"].as_f64().unwrap() + 0.3) < 0.008,
        "{v}"
    );
    assert!(v.get("reason").is_none(), "{v}");

    // The same frame with a plane 0.4 m up: no ring, a reason, exit code 0.
    let run = on_plane("0.4");
    assert_eq!(run.code, 0, "{}", run.stderr);
    let v = run.json();
    assert!(
        v["ring"].is_null() && v["reason"].as_str().unwrap().contains("wrong plane height"),
        "{v}"
    );

    // Bad input: a camera whose rotation is not one, a frame of another size, no plane.
    let mut bad = cam.to_file();
    if let dammp_vision::camera::PoseMatrix::Rows(rows) = &mut bad.world_from_camera {
        rows[1][1] = 2.0;
    }
    let bad_path = dir.path().join("bad.json");
    std::fs::write(&bad_path, serde_json::to_string(&bad).unwrap()).unwrap();
    let said = refused(&[
        "detect-landing",
        "--image",
        frame,
        "--camera",
        bad_path.to_str().unwrap(),
        "--plane-z",
        "0",
    ]);
    assert!(said.contains("orthonormal"), "{said}");
    let small = dir.path().join("small.png");
    dammp_vision::image::RgbImage::new(640, 480)
        .save(&small)
        .unwrap();
    let said = refused(&[
        "detect-landing",
        "--image",
        small.to_str().unwrap(),
        "--camera",
        &camera,
        "--plane-z",
        "0",
    ]);
    assert!(said.contains("1280x960"), "{said}");
    refused(&["detect-landing", "--image", frame, "--camera", &camera]);
}

#[test]
fn a_flight_from_frames_and_depth() {
    let dir = tempfile::tempdir().unwrap();
    let (cam, g) = (Camera::workbench(), Geometry::default());
    let f = &flights(31, 1, 12, 60.0, &g)[0];
    let renderer = Renderer::new(
        &cam,
        &Scene {
            ring: None,
            disc: None,
            peg: Some(f.peg),
            clutter: Some(f.seed),
        },
        &g,
        &Look::default(),
    );
    let camera = write_camera(dir.path(), &cam);
    let mut args: Vec<String> = vec![
        "detect-landing".into(),
        "--camera".into(),
        camera,
        "--fps".into(),
        "60".into(),
    ];
    for (k, pose) in f.poses.iter().enumerate() {
        let fr = renderer.frame(Some(*pose), k as u64);
        let (c, d) = (
            dir.path().join(format!("c{k:02}.png")),
            dir.path().join(format!("d{k:02}.png")),
        );
        fr.rgb.save(&c).unwrap();
        fr.depth_png(cam.width, cam.height, 0.001).save(&d).unwrap();
        args.extend([
            "--image".into(),
            c.to_str().unwrap().into(),
            "--depth".into(),
            d.to_str().unwrap().into(),
        ]);
    }
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let v = dammp().json().args(&args).run().success().json();
    let r = &v["ring"];
    let err =
        (r["x"].as_f64().unwrap() - f.crossing.x).hypot(r["y"].as_f64().unwrap() - f.crossing.y);
    assert!(err < 0.01, "{v} vs {:?}", f.crossing);
    assert_eq!(v["mode"], "track");
    assert!((r["z"].as_f64().unwrap() - g.peg_height_m).abs() < 1e-12);
    // A colour frame given as depth is refused.
    let first = args.iter().position(|a| *a == "--depth").unwrap() + 1;
    let mut wrong = args.clone();
    wrong[first] = args[first - 2];
    let said = refused(&wrong);
    assert!(said.contains("16-bit"), "{said}");
}
