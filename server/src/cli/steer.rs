//! `dammp steer`: DIMT steering of JSON lines from standard input, one JSON object per
//! line on standard output (with or without `--json`: the output is the data).
//!
//! Input line: `{"q0":[..],"v0":[..],"q1":[..],"v1":[..],"vmax":[..],"amax":[..]}`, any
//! number of joints. Output line:
//! `{"duration": T, "joints": [{"switch_times": [..], "accelerations": [..],
//! "durations": [..], "min_time": t, "infeasible_interval": [ta, tb] | null}, ..]}`,
//! where joint phase k runs with `accelerations[k]` for `durations[k]` seconds and
//! `switch_times` are the times (from the start) at which one phase ends and the next
//! begins. A bad line prints `{"error": {"kind": "invalid_input", "message": ..}}` and
//! the command exits with status 2 after the last line.

use std::io::{BufRead, Write};

use serde::Deserialize;
use serde_json::{json, Value};

use dammp_core::planning::{steer, DimtTrajectory, SteerProblem};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SteerLine {
    q0: Vec<f64>,
    v0: Vec<f64>,
    q1: Vec<f64>,
    v1: Vec<f64>,
    vmax: Vec<f64>,
    amax: Vec<f64>,
}

fn trajectory_json(p: &SteerProblem, traj: &DimtTrajectory) -> Value {
    let joints: Vec<Value> = traj
        .joints()
        .iter()
        .enumerate()
        .map(|(j, prof)| {
            let ends = prof.switch_times_s();
            let switches = &ends[..ends.len().saturating_sub(1)];
            let timing = p.joint_timing(j);
            json!({
                "switch_times": switches,
                "accelerations": prof.segments().iter().map(|s| s.acceleration).collect::<Vec<_>>(),
                "durations": prof.segments().iter().map(|s| s.duration_s).collect::<Vec<_>>(),
                "min_time": timing.min_time_s,
                "infeasible_interval": timing.infeasible_s.map(|(a, b)| vec![a, b]),
            })
        })
        .collect();
    json!({"duration": traj.duration_s(), "joints": joints})
}

/// Answers one input line.
fn answer(line: &str) -> Result<Value, String> {
    let input: SteerLine =
        serde_json::from_str(line).map_err(|e| format!("malformed line: {e}"))?;
    let p = SteerProblem {
        q0: &input.q0,
        v0: &input.v0,
        q1: &input.q1,
        v1: &input.v1,
        v_max: &input.vmax,
        a_max: &input.amax,
    };
    let traj = steer(&p).map_err(|e| e.to_string())?;
    Ok(trajectory_json(&p, &traj))
}

/// Reads problems from `input` until its end, writes one answer per non-empty line,
/// and returns the exit code (0, or 2 when any line was bad, 1 on an I/O error).
pub fn run(input: impl BufRead, mut output: impl Write) -> i32 {
    let mut bad_lines = 0usize;
    for line in input.lines() {
        let line = match line {
            Ok(l) => l,
            Err(e) => {
                let err = json!({"error": {"kind": "io", "message": e.to_string()}});
                let _ = writeln!(output, "{err}");
                return 1;
            }
        };
        if line.trim().is_empty() {
            continue;
        }
        let out = answer(&line).unwrap_or_else(|message| {
            bad_lines += 1;
            json!({"error": {"kind": "invalid_input", "message": message}})
        });
        if writeln!(output, "{out}").is_err() {
            return 1;
        }
    }
    if bad_lines > 0 {
        2
    } else {
        0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run_lines(text: &str) -> (i32, Vec<Value>) {
        let mut out = Vec::new();
        let code = run(text.as_bytes(), &mut out);
        let lines = String::from_utf8(out)
            .unwrap()
            .lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .collect();
        (code, lines)
    }

    #[test]
    fn answers_each_line_and_flags_bad_ones() {
        // Rest-to-rest 1 rad with a = 1, v_max = 10: bang-bang, T = 2 sqrt(1/1) = 2,
        // switching at 1 s from +1 to -1. Second joint stays: constant zero.
        let good = r#"{"q0":[0,0],"v0":[0,0],"q1":[1,0],"v1":[0,0],"vmax":[10,10],"amax":[1,1]}"#;
        let text = format!(
            "{good}\n\nnot json\n{}\n{}\n{good}\n",
            r#"{"q0":[0],"v0":[0,0],"q1":[1],"v1":[0],"vmax":[1],"amax":[1]}"#,
            r#"{"q0":[0],"v0":[2],"q1":[1],"v1":[0],"vmax":[1],"amax":[1]}"#,
        );
        let (code, lines) = run_lines(&text);
        assert_eq!(code, 2);
        assert_eq!(lines.len(), 5, "blank line skipped, one answer per line");
        for k in [0, 4] {
            let v = &lines[k];
            assert!((v["duration"].as_f64().unwrap() - 2.0).abs() < 1e-12);
            let j0 = &v["joints"][0];
            assert!((j0["switch_times"][0].as_f64().unwrap() - 1.0).abs() < 1e-12);
            assert_eq!(j0["accelerations"], json!([1.0, -1.0]));
            assert!(j0["infeasible_interval"].is_null());
            assert_eq!(v["joints"][1]["accelerations"], json!([0.0]));
        }
        for k in 1..=3 {
            assert_eq!(lines[k]["error"]["kind"], "invalid_input", "line {k}");
        }
        assert!(lines[2]["error"]["message"]
            .as_str()
            .unwrap()
            .contains("v0"));
        assert!(lines[3]["error"]["message"]
            .as_str()
            .unwrap()
            .contains("velocity limit"));
    }

    #[test]
    fn all_good_lines_exit_zero() {
        let line = r#"{"q0":[0],"v0":[1],"q1":[0],"v1":[1],"vmax":[5],"amax":[1]}"#;
        let (code, lines) = run_lines(line);
        assert_eq!(code, 0);
        // Already at the target: T = 0, though any other duration below 4 v / a = 4 s
        // is impossible (a loop), which the interval reports.
        assert_eq!(lines[0]["duration"], json!(0.0));
        assert_eq!(
            lines[0]["joints"][0]["infeasible_interval"],
            json!([0.0, 4.0])
        );
    }
}
