//! The committed report's `results.json` reads as [`ReproduceResults`] and writes back
//! as the same JSON: the types hold every figure the report has.

use dammp_shared::reproduce::ReproduceResults;
use serde_json::Value;

#[test]
fn the_committed_report_round_trips() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../docs/results/paper/results.json"
    );
    let text = std::fs::read_to_string(path).expect("the committed report");
    let original: Value = serde_json::from_str(&text).unwrap();
    let typed: ReproduceResults = serde_json::from_value(original.clone()).unwrap();
    assert!(typed.table1.is_some() && typed.table2.is_some() && typed.ablation.is_some());
    assert_eq!(serde_json::to_value(&typed).unwrap(), original);
    // Read part by part, the same.
    let lenient = ReproduceResults::from_value_lenient(&original);
    assert_eq!(lenient, typed);
}

#[test]
fn a_part_that_no_longer_reads_is_left_out_and_the_rest_kept() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../docs/results/paper/results.json"
    );
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    v["scatter"] = serde_json::json!({"r": "far"});
    let r = ReproduceResults::from_value_lenient(&v);
    assert!(r.scatter.is_none());
    assert!(r.table1.is_some() && r.table3.is_some());
    assert!(serde_json::from_value::<ReproduceResults>(v).is_err());
}
