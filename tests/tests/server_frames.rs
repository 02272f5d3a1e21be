//! The camera step over HTTP: a trial's landing measured from uploaded frames
//! (`POST /api/trials/{id}/landing/frames`, multipart), stored with its uncertainty,
//! the frames kept and served back with what was found in them; refusals that store
//! nothing.

use dammp_tests::server::{Answer, Server};
use dammp_vision::accuracy::flights;
use dammp_vision::image::{DynamicImage, ImageFormat, RgbImage};
use dammp_vision::render::{render, Look, Renderer, RingPose, Scene};
use dammp_vision::{Camera, Geometry};
use nalgebra::{Point3, Vector2};
use serde_json::{json, Value};

const BOUNDARY: &str = "dammp-frames-boundary-7f3a";

/// One multipart part: a name, and bytes with a file name or a text value.
enum Part {
    Text(&'static str, String),
    File(&'static str, Vec<u8>),
}

fn multipart(parts: &[Part]) -> Vec<u8> {
    let mut body = Vec::new();
    for (k, p) in parts.iter().enumerate() {
        body.extend_from_slice(format!("--{BOUNDARY}\r\n").as_bytes());
        match p {
            Part::Text(name, value) => {
                body.extend_from_slice(
                    format!("Content-Disposition: form-data; name=\"{name}\"\r\n\r\n{value}\r\n")
                        .as_bytes(),
                );
            }
            Part::File(name, bytes) => {
                body.extend_from_slice(
                    format!(
                        "Content-Disposition: form-data; name=\"{name}\"; filename=\"{name}-{k}.png\"\r\n\
                         Content-Type: image/png\r\n\r\n"
                    )
                    .as_bytes(),
                );
                body.extend_from_slice(bytes);
                body.extend_from_slice(b"\r\n");
            }
        }
    }
    body.extend_from_slice(format!("--{BOUNDARY}--\r\n").as_bytes());
    body
}

fn upload(s: &Server, id: i64, parts: &[Part]) -> Answer {
    s.post_typed(
        &format!("/api/trials/{id}/landing/frames"),
        &format!("multipart/form-data; boundary={BOUNDARY}"),
        &multipart(parts),
    )
}

fn png(img: DynamicImage) -> Vec<u8> {
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, ImageFormat::Png).unwrap();
    out.into_inner()
}

fn camera_json(cam: &Camera) -> String {
    serde_json::to_string(&cam.to_file()).unwrap()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

#[test]
fn a_landing_from_frames_is_stored_with_its_uncertainty_and_its_frames_are_served() {
    let dir = tempfile::tempdir().unwrap();
    let s = Server::start(dir.path(), &[]);
    let thrown = s.post(
        "/api/throws",
        &json!({"r": 1.8, "method": "planning", "backend": "kinematic", "seed": 2}),
    );
    assert_eq!(thrown.status, 201, "{}", thrown.text());
    let trial = thrown.json();
    let id = trial["id"].as_i64().unwrap();
    let target = [f(&trial["target"][0]), f(&trial["target"][1])];
    let (cam, g) = (Camera::workbench(), Geometry::default());

    // One frame of the ring resting on the floor 4 cm from the peg.
    let ring = Point3::new(target[0] + 0.04, target[1] - 0.01, g.tube_radius_m);
    let scene = Scene {
        ring: Some(RingPose::flat(ring)),
        disc: None,
        peg: Some(Vector2::new(target[0], target[1])),
        clutter: Some(3),
    };
    let frame = png(DynamicImage::ImageRgb8(
        render(&cam, &scene, &g, &Look::default()).rgb,
    ));
    let a = upload(
        &s,
        id,
        &[
            Part::Text("camera", camera_json(&cam)),
            Part::File("frame", frame.clone()),
            Part::Text("plane_z", "0.005".into()),
        ],
    );
    assert_eq!(a.status, 200, "{}", a.text());
    let v = a.json();
    let d = &v["detection"];
    assert_eq!(d["mode"], "plane");
    assert_eq!(
        (d["width"].as_u64(), d["height"].as_u64()),
        (Some(1280), Some(960))
    );
    let r = &d["ring"];
    let err = (f(&r["x"]) - ring.x).hypot(f(&r["y"]) - ring.y);
    assert!(err < 0.003, "detected {r}, truth {ring:?}");
    let peg = (f(&d["target"][0]) - target[0]).hypot(f(&d["target"][1]) - target[1]);
    assert!(peg < 0.008, "peg {d}");
    let sigma = f(&r["sigma_m"]);
    assert!(sigma > 0.0 && sigma < 0.01, "{r}");
    let measured = &v["trial"];
    assert_eq!(measured["id"], id);
    assert!((f(&measured["measured_error_m"]) - (0.04f64).hypot(0.01)).abs() < 0.004);
    assert_eq!(measured["measured_success"], true);
    // The trial carries it, with its uncertainty.
    let stored = s.get(&format!("/api/trials/{id}")).json();
    assert_eq!(stored["measured_landing"][0], r["x"]);
    assert_eq!(stored["measured_sigma_m"], r["sigma_m"]);
    // The frames are kept: the detection with its overlays, and the frame itself.
    let kept = s.get(&format!("/api/trials/{id}/frames"));
    assert_eq!(kept.status, 200, "{}", kept.text());
    let kept = kept.json();
    assert_eq!(kept["frames"].as_array().unwrap().len(), 1);
    let seen = &kept["frames"][0]["ring"];
    assert!(f(&seen["outer"]["a"]) > f(&seen["inner"]["a"]), "{seen}");
    assert!(kept["frames"][0]["peg_top_px"].is_array(), "{kept}");
    let img = s.get(&format!("/api/trials/{id}/frames/0.png"));
    assert_eq!((img.status, img.content_type.as_str()), (200, "image/png"));
    let back = dammp_vision::image::load_from_memory(&img.body).unwrap();
    assert_eq!((back.width(), back.height()), (1280, 960));
    assert_eq!(s.get(&format!("/api/trials/{id}/frames/1.png")).status, 404);
    assert_eq!(s.get(&format!("/api/trials/{id}/frames/x.jpg")).status, 400);

    // A flight: 12 frames at 60 fps with depth, far more than the API's usual 2 MB.
    let fl = &flights(5, 1, 12, 60.0, &g)[0];
    let renderer = Renderer::new(
        &cam,
        &Scene {
            ring: None,
            disc: None,
            peg: Some(fl.peg),
            clutter: Some(fl.seed),
        },
        &g,
        &Look::default(),
    );
    let mut parts = vec![
        Part::Text("camera", camera_json(&cam)),
        Part::Text("fps", "60".into()),
    ];
    for (k, pose) in fl.poses.iter().enumerate() {
        let fr = renderer.frame(Some(*pose), 100 + k as u64);
        parts.push(Part::File(
            "depth",
            png(DynamicImage::ImageLuma16(fr.depth_png(1280, 960, 0.001))),
        ));
        parts.push(Part::File("frame", png(DynamicImage::ImageRgb8(fr.rgb))));
    }
    assert!(multipart(&parts).len() > 4 * 1024 * 1024);
    let a = upload(&s, id, &parts);
    assert_eq!(a.status, 200, "{}", a.text());
    let d = &a.json()["detection"];
    assert_eq!(
        (d["mode"].as_str(), d["with_depth"].as_bool()),
        (Some("track"), Some(true))
    );
    let r = &d["ring"];
    let err = (f(&r["x"]) - fl.crossing.x).hypot(f(&r["y"]) - fl.crossing.y);
    assert!(err < 0.01, "crossing {r}, truth {:?}", fl.crossing);
    assert!(d["track_px"].as_array().unwrap().len() >= 12, "{d}");
    let kept = s.get(&format!("/api/trials/{id}/frames")).json();
    assert_eq!(
        kept["frames"].as_array().unwrap().len(),
        12,
        "the new frames replace the old"
    );
    assert_eq!(
        s.get(&format!("/api/trials/{id}/frames/11.png")).status,
        200
    );
    let landing_now = s.get(&format!("/api/trials/{id}")).json()["measured_landing"].clone();

    // A frame without a ring: 422 with the reason, nothing stored, the frames kept.
    let empty = Scene {
        ring: None,
        ..scene.clone()
    };
    let bare = png(DynamicImage::ImageRgb8(
        render(&cam, &empty, &g, &Look::default()).rgb,
    ));
    let a = upload(
        &s,
        id,
        &[
            Part::Text("camera", camera_json(&cam)),
            Part::File("frame", bare.clone()),
            Part::Text("plane_z", "0.005".into()),
        ],
    );
    assert_eq!(a.status, 422, "{}", a.text());
    assert_eq!(a.json()["error"]["kind"], "not_detected");
    assert!(a.json()["error"]["message"]
        .as_str()
        .unwrap()
        .contains("nothing stored"));
    assert_eq!(
        s.get(&format!("/api/trials/{id}")).json()["measured_landing"],
        landing_now
    );
    assert_eq!(
        s.get(&format!("/api/trials/{id}/frames")).json()["frames"]
            .as_array()
            .unwrap()
            .len(),
        12
    );

    // Bad input: 400 with the reason (or 404), nothing stored.
    let small = png(DynamicImage::ImageRgb8(RgbImage::new(640, 480)));
    for (parts, status, says) in [
        (
            vec![
                Part::File("frame", frame.clone()),
                Part::Text("plane_z", "0.005".into()),
            ],
            400,
            "camera",
        ),
        (
            vec![
                Part::Text("camera", camera_json(&cam)),
                Part::File("frame", small),
                Part::Text("plane_z", "0.005".into()),
            ],
            400,
            "1280x960",
        ),
        (
            vec![
                Part::Text("camera", camera_json(&cam)),
                Part::File("frame", frame.clone()),
            ],
            400,
            "plane",
        ),
        (
            vec![
                Part::Text("camera", "{\"width\": 3}".into()),
                Part::File("frame", frame.clone()),
                Part::Text("plane_z", "0.005".into()),
            ],
            400,
            "camera",
        ),
        (
            vec![
                Part::Text("camera", camera_json(&cam)),
                Part::File("frame", frame.clone()),
                Part::Text("plane_z", "low".into()),
            ],
            400,
            "plane_z",
        ),
        (
            vec![
                Part::Text("camera", camera_json(&cam)),
                Part::File("frame", b"not an image".to_vec()),
                Part::Text("plane_z", "0.005".into()),
            ],
            400,
            "image",
        ),
        (
            vec![
                Part::Text("camera", camera_json(&cam)),
                Part::Text("colour", "red".into()),
            ],
            400,
            "unknown field",
        ),
    ] {
        let a = upload(&s, id, &parts);
        assert_eq!(a.status, status, "{}", a.text());
        let message = a.json()["error"]["message"].as_str().unwrap().to_string();
        assert!(message.contains(says), "{says}: {message}");
    }
    assert_eq!(
        s.get(&format!("/api/trials/{id}")).json()["measured_landing"],
        landing_now
    );
    let a = upload(
        &s,
        id + 1000,
        &[
            Part::Text("camera", camera_json(&cam)),
            Part::File("frame", frame),
            Part::Text("plane_z", "0.005".into()),
        ],
    );
    assert_eq!(a.status, 404, "{}", a.text());
    assert_eq!(
        s.get(&format!("/api/trials/{}/frames", id + 1000)).status,
        404
    );

    // A typed-in landing replaces the camera's and has no uncertainty.
    let typed = s.post(
        &format!("/api/trials/{id}/landing"),
        &json!({"x": 1.8, "y": 0.0}),
    );
    assert_eq!(typed.status, 200, "{}", typed.text());
    assert!(s.get(&format!("/api/trials/{id}")).json()["measured_sigma_m"].is_null());
    // A deleted trial takes its frames with it.
    assert_eq!(s.delete(&format!("/api/trials/{id}")).status, 204);
    assert!(!dir.path().join(format!("frames/trial-{id}")).exists());
}
