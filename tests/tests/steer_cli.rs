//! `dammp steer` end to end through the binary: JSON lines in, JSON lines out.

/// `dammp EXTRA steer` with `input` on standard input: exit code and output lines.
fn run(input: &str, extra: &[&str]) -> (i32, Vec<serde_json::Value>) {
    let run = dammp_tests::dammp()
        .args(extra)
        .args(&["steer"])
        .stdin(input)
        .run();
    (run.code, run.lines())
}

#[test]
fn steer_reads_lines_and_reports_bad_ones() {
    // Rest to rest over 10 rad with v_max = a_max = 1: bang-coast-bang,
    // T = d / v_max + v_max / a_max = 11 s, switching at 1 s and 10 s.
    let good = r#"{"q0":[0],"v0":[0],"q1":[10],"v1":[0],"vmax":[1],"amax":[1]}"#;
    let (code, lines) = run(&format!("{good}\n{{\"q0\":[0]}}\n"), &["--json"]);
    assert_eq!(code, 2);
    assert!((lines[0]["duration"].as_f64().unwrap() - 11.0).abs() < 1e-12);
    let switches = lines[0]["joints"][0]["switch_times"].as_array().unwrap();
    assert!((switches[0].as_f64().unwrap() - 1.0).abs() < 1e-12);
    assert!((switches[1].as_f64().unwrap() - 10.0).abs() < 1e-12);
    assert_eq!(lines[1]["error"]["kind"], "invalid_input");
    let (code, lines) = run(good, &[]);
    assert_eq!((code, lines.len()), (0, 1));
}
