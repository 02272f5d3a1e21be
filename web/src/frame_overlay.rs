//! What the camera step found, drawn over a trial's frame: the ring's two edges as the
//! detector fitted them, the ring's centre, the peg's top and a flight's fitted track,
//! as SVG in the frame's own pixel coordinates (a `viewBox` of the frame's size laid
//! over the image).

use dammp_shared::sightings::{EllipsePx, FramesDetection};

/// The frame to show first: the last one the ring was seen in (a flight's frames end
/// at the crossing), or the first.
pub fn first_frame(d: &FramesDetection) -> usize {
    d.frames.iter().rposition(|f| f.ring.is_some()).unwrap_or(0)
}

fn ellipse(e: &EllipsePx, class: &str) -> String {
    format!(
        "<ellipse class=\"{class}\" cx=\"{:.2}\" cy=\"{:.2}\" rx=\"{:.2}\" ry=\"{:.2}\" \
         transform=\"rotate({:.3} {:.2} {:.2})\"/>",
        e.cx,
        e.cy,
        e.a,
        e.b,
        e.angle.to_degrees(),
        e.cx,
        e.cy
    )
}

fn cross(p: [f64; 2], size: f64, class: &str) -> String {
    format!(
        "<path class=\"{class}\" d=\"M{:.2} {:.2}H{:.2}M{:.2} {:.2}V{:.2}\"/>",
        p[0] - size,
        p[1],
        p[0] + size,
        p[0],
        p[1] - size,
        p[1] + size
    )
}

/// The overlay of frame `k` as an SVG document's inner markup with its `viewBox`
/// (`None` when there is no such frame).
pub fn overlay_svg(d: &FramesDetection, k: usize) -> Option<(String, String)> {
    let frame = d.frames.get(k)?;
    let scale = (d.width.max(d.height) as f64 / 640.0).max(1.0);
    let mut svg = String::new();
    if d.track_px.len() >= 2 {
        let points: Vec<String> = d
            .track_px
            .iter()
            .map(|p| format!("{:.2},{:.2}", p[0], p[1]))
            .collect();
        svg.push_str(&format!(
            "<polyline class=\"track\" points=\"{}\"/>",
            points.join(" ")
        ));
    }
    // The ring's centre in every other frame, faint: the path the track was fitted to.
    for (j, f) in d.frames.iter().enumerate() {
        if let (true, Some(r)) = (j != k, &f.ring) {
            svg.push_str(&format!(
                "<circle class=\"seen\" cx=\"{:.2}\" cy=\"{:.2}\" r=\"{:.2}\"/>",
                r.centre_px[0],
                r.centre_px[1],
                1.5 * scale
            ));
        }
    }
    if let Some(r) = &frame.ring {
        svg.push_str(&ellipse(&r.outer, "edge outer"));
        svg.push_str(&ellipse(&r.inner, "edge inner"));
        svg.push_str(&cross(r.centre_px, 4.0 * scale, "centre"));
    }
    if let Some(p) = frame.peg_top_px {
        svg.push_str(&format!(
            "<circle class=\"peg\" cx=\"{:.2}\" cy=\"{:.2}\" r=\"{:.2}\"/>",
            p[0],
            p[1],
            5.0 * scale
        ));
    }
    Some((format!("0 0 {} {}", d.width, d.height), svg))
}

/// One line on what frame `k` shows and what the frames measured.
pub fn caption(d: &FramesDetection, k: usize) -> String {
    let n = d.frames.len();
    let seen = match d.frames.get(k) {
        Some(f) if f.ring.is_some() => "ring found".to_string(),
        Some(f) => format!("no ring: {}", f.reason.as_deref().unwrap_or("not found")),
        None => String::new(),
    };
    let landing = match &d.ring {
        Some(r) => format!(
            "landing ({:.3}, {:.3}) m ± {:.1} mm, confidence {:.2}",
            r.x,
            r.y,
            r.sigma_m * 1e3,
            r.confidence
        ),
        None => format!(
            "no landing: {}",
            d.reason.as_deref().unwrap_or("the ring was not found")
        ),
    };
    format!(
        "frame {} of {n} · {seen} · {} mode, ring in {} of {n}{} · {landing}",
        k + 1,
        d.mode,
        d.frames_with_ring,
        if d.with_depth { ", with depth" } else { "" }
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use dammp_shared::sightings::{DetectedRing, FrameSighting, RingInFrame};

    fn detection() -> FramesDetection {
        let ring = |cx: f64| RingInFrame {
            inner: EllipsePx {
                cx,
                cy: 300.0,
                a: 25.0,
                b: 20.0,
                angle: std::f64::consts::FRAC_PI_2,
            },
            outer: EllipsePx {
                cx,
                cy: 300.0,
                a: 29.0,
                b: 23.0,
                angle: std::f64::consts::FRAC_PI_2,
            },
            centre_px: [cx, 301.0],
            centre: [1.7, 0.0, 0.3],
            confidence: 0.9,
        };
        FramesDetection {
            width: 1280,
            height: 960,
            mode: "track".into(),
            fps: Some(60.0),
            ring: Some(DetectedRing {
                x: 1.712,
                y: -0.004,
                z: 0.1,
                sigma_m: 0.0021,
                confidence: 0.88,
            }),
            frames_with_ring: 2,
            frames: vec![
                FrameSighting {
                    ring: Some(ring(600.0)),
                    peg_top_px: Some([640.0, 480.0]),
                    reason: None,
                },
                FrameSighting {
                    ring: Some(ring(620.0)),
                    peg_top_px: Some([640.0, 480.0]),
                    reason: None,
                },
                FrameSighting {
                    ring: None,
                    peg_top_px: None,
                    reason: Some("no ring-coloured pixels".into()),
                },
            ],
            track_px: vec![[600.0, 301.0], [620.0, 305.0], [630.0, 320.0]],
            ..FramesDetection::default()
        }
    }

    #[test]
    fn the_first_frame_shown_is_the_last_with_a_ring() {
        assert_eq!(first_frame(&detection()), 1);
        assert_eq!(first_frame(&FramesDetection::default()), 0);
    }

    #[test]
    fn a_frames_overlay_draws_its_edges_centre_peg_and_the_track() {
        let d = detection();
        let (view_box, svg) = overlay_svg(&d, 1).unwrap();
        assert_eq!(view_box, "0 0 1280 960");
        assert_eq!(svg.matches("<ellipse").count(), 2, "{svg}");
        assert!(svg.contains("cx=\"620.00\"") && svg.contains("rotate(90.000 620.00 300.00)"));
        assert!(svg.contains("class=\"edge outer\"") && svg.contains("rx=\"29.00\""));
        assert!(svg.contains("class=\"peg\" cx=\"640.00\""));
        assert!(svg.contains("points=\"600.00,301.00 620.00,305.00 630.00,320.00\""));
        // The other frame's centre, faint; not this frame's own.
        assert_eq!(svg.matches("class=\"seen\"").count(), 1);
        // A frame without a ring has no edges; a frame that does not exist, no overlay.
        let (_, bare) = overlay_svg(&d, 2).unwrap();
        assert!(!bare.contains("<ellipse") && bare.contains("polyline"));
        assert!(overlay_svg(&d, 3).is_none());
    }

    #[test]
    fn the_caption_says_what_the_frame_and_the_frames_show() {
        let d = detection();
        let c = caption(&d, 2);
        assert!(
            c.starts_with("frame 3 of 3 · no ring: no ring-coloured pixels"),
            "{c}"
        );
        assert!(c.contains("landing (1.712, -0.004) m ± 2.1 mm"), "{c}");
        let none = FramesDetection {
            ring: None,
            reason: Some("seen in 1 of 3 frames".into()),
            ..d
        };
        assert!(caption(&none, 0).contains("no landing: seen in 1 of 3 frames"));
    }
}
