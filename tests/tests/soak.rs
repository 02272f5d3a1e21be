//! A short, seeded soak of the real server (`dammp bench soak`, the long run's command
//! at a small size): 4 clients for 8 s mixing throws, reads, job starts and event
//! streams, after 50 event streams held open at once. Zero 5xx answers, zero lost
//! trials, open files and memory flat, and the open streams stall nothing.

use dammp_tests::run_dammp;
use serde_json::Value;

#[test]
fn a_short_soak_has_no_server_errors_no_lost_trials_and_flat_resources() {
    let (code, out) = run_dammp(&[
        "--json",
        "bench",
        "soak",
        "--clients",
        "4",
        "--seconds",
        "8",
        "--sse",
        "50",
        "--seed",
        "3",
    ]);
    let v: Value = out
        .lines()
        .rev()
        .find_map(|l| serde_json::from_str(l).ok())
        .unwrap_or_else(|| panic!("no JSON result: {out}"));
    assert_eq!(code, 0, "{v}");
    assert_eq!(v["passed"], true, "{v}");
    assert_eq!(v["server_errors"], 0, "{v}");
    assert_eq!(v["transport_errors"], 0, "{v}");
    assert_eq!(v["trials_lost"], 0, "{v}");
    assert!(v["trials_stored"].as_u64().unwrap() > 5, "{v}");
    for kind in ["throw", "read", "job", "events"] {
        assert!(
            v["by_kind"][kind]["requests"].as_u64().unwrap_or(0) > 0,
            "no {kind} requests: {v}"
        );
    }
    assert_eq!(v["event_streams"]["held_open"], 50, "{v}");
    assert_eq!(v["event_streams"]["streams_ended_after_cancel"], 50, "{v}");
}
