//! Job forms from the API's schema: the OpenAPI document's `JobSpec` names every job
//! kind and the schema of its parameters (types, choices, bounds, descriptions); the
//! defaults come from the shared job types themselves (an example request parsed by
//! `dammp_shared::jobs::JobSpec`, which fills every default the server would). A form's
//! values turn back into the `POST /api/jobs` body, with a message per field that is
//! missing or malformed.

use serde_json::{json, Map, Value};

/// The input a parameter needs.
#[derive(Debug, Clone, PartialEq)]
pub enum FieldKind {
    Text,
    Integer {
        min: Option<f64>,
        max: Option<f64>,
    },
    Number {
        min: Option<f64>,
        max: Option<f64>,
    },
    Boolean,
    /// One of these names.
    Choice(Vec<String>),
    /// A comma-separated list of integers.
    Integers,
    /// Some of these names (comma-separated).
    Choices(Vec<String>),
}

#[derive(Debug, Clone, PartialEq)]
pub struct Field {
    pub name: String,
    pub doc: String,
    pub kind: FieldKind,
    pub required: bool,
    /// May be left empty (null: the server's choice).
    pub nullable: bool,
    /// The default as the form shows it ("" for none).
    pub default: String,
}

#[derive(Debug, Clone, PartialEq)]
pub struct JobForm {
    pub kind: String,
    pub doc: String,
    pub fields: Vec<Field>,
}

/// Values for the required parameters of each kind (a request the page offers to start
/// from); every other default comes from the shared job types.
pub fn example(kind: &str) -> Value {
    match kind {
        "plan" => json!({"dataset": "default", "n": 20}),
        "train-ae" => json!({"dataset": "default", "model": "default"}),
        "collect" => json!({"trials": "default", "backend": "sim", "n": 20}),
        "train-fm" => json!({"model": "default", "trials": "default"}),
        "evaluate" => json!({"model": "default", "backend": "sim"}),
        _ => json!({}),
    }
}

/// Every parameter of `kind` with its default filled in, as the server would parse it.
pub fn defaults(kind: &str) -> Option<Map<String, Value>> {
    let spec: dammp_shared::jobs::JobSpec =
        serde_json::from_value(json!({"kind": kind, "params": example(kind)})).ok()?;
    match serde_json::to_value(spec).ok()? {
        Value::Object(mut o) => match o.remove("params") {
            Some(Value::Object(p)) => Some(p),
            _ => None,
        },
        _ => None,
    }
}

fn resolve<'a>(doc: &'a Value, schema: &'a Value) -> &'a Value {
    let reference = schema["$ref"].as_str().or_else(|| {
        schema["allOf"]
            .as_array()
            .and_then(|a| a.iter().find_map(|s| s["$ref"].as_str()))
    });
    match reference.and_then(|r| r.strip_prefix("#/components/schemas/")) {
        Some(name) => &doc["components"]["schemas"][name],
        None => schema,
    }
}

/// The schema's types (`type` may be a name or a list with "null").
fn types(schema: &Value) -> (Vec<String>, bool) {
    let mut t: Vec<String> = match &schema["type"] {
        Value::String(s) => vec![s.clone()],
        Value::Array(a) => a
            .iter()
            .filter_map(|v| v.as_str().map(String::from))
            .collect(),
        _ => Vec::new(),
    };
    let mut nullable = t.iter().any(|s| s == "null") || schema["nullable"] == json!(true);
    t.retain(|s| s != "null");
    // oneOf [{null}, {...}] is how an Option of a named type reads.
    if let Some(alts) = schema["oneOf"].as_array() {
        nullable |= alts.iter().any(|a| a["type"] == json!("null"));
    }
    (t, nullable)
}

fn names(schema: &Value) -> Option<Vec<String>> {
    schema["enum"].as_array().map(|a| {
        a.iter()
            .filter_map(|v| v.as_str().map(String::from))
            .collect()
    })
}

fn field_kind(doc: &Value, schema: &Value) -> (FieldKind, bool) {
    let (t, mut nullable) = types(schema);
    let mut s = resolve(doc, schema);
    if let Some(alts) = schema["oneOf"].as_array() {
        if let Some(inner) = alts.iter().find(|a| a["type"] != json!("null")) {
            s = resolve(doc, inner);
        }
    }
    let (inner_t, inner_null) = types(s);
    nullable |= inner_null;
    let t = if t.is_empty() { inner_t } else { t };
    if let Some(n) = names(s) {
        return (FieldKind::Choice(n), nullable);
    }
    let bound = |k: &str| schema[k].as_f64().or(s[k].as_f64());
    let kind = match t.first().map(String::as_str) {
        Some("integer") => FieldKind::Integer {
            min: bound("minimum"),
            max: bound("maximum"),
        },
        Some("number") => FieldKind::Number {
            min: bound("minimum"),
            max: bound("maximum"),
        },
        Some("boolean") => FieldKind::Boolean,
        Some("array") => {
            let items = resolve(doc, &s["items"]);
            match names(items) {
                Some(n) => FieldKind::Choices(n),
                None => FieldKind::Integers,
            }
        }
        _ => FieldKind::Text,
    };
    (kind, nullable)
}

fn shown(v: &Value) -> String {
    match v {
        Value::Null => String::new(),
        Value::String(s) => s.clone(),
        Value::Array(a) => a.iter().map(shown).collect::<Vec<_>>().join(","),
        other => other.to_string(),
    }
}

/// The forms of every job kind in the OpenAPI document's `JobSpec`.
pub fn forms(doc: &Value) -> Vec<JobForm> {
    let spec = &doc["components"]["schemas"]["JobSpec"];
    let Some(variants) = spec["oneOf"].as_array() else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for v in variants {
        let v = resolve(doc, v);
        let kind_schema = &v["properties"]["kind"];
        let Some(kind) = names(kind_schema)
            .and_then(|n| n.into_iter().next())
            .or_else(|| kind_schema["const"].as_str().map(String::from))
        else {
            continue;
        };
        let params = resolve(doc, &v["properties"]["params"]);
        let required: Vec<&str> = params["required"]
            .as_array()
            .map(|a| a.iter().filter_map(|s| s.as_str()).collect())
            .unwrap_or_default();
        let defaults = defaults(&kind).unwrap_or_default();
        let mut fields = Vec::new();
        if let Some(props) = params["properties"].as_object() {
            for (name, schema) in props {
                let (kind, nullable) = field_kind(doc, schema);
                fields.push(Field {
                    name: name.clone(),
                    doc: schema["description"].as_str().unwrap_or("").to_string(),
                    kind,
                    required: required.contains(&name.as_str()),
                    nullable,
                    default: defaults.get(name).map(shown).unwrap_or_default(),
                });
            }
        }
        // Required fields first, then the rest by name with each `_min` before its
        // `_max`.
        fields.sort_by_key(|f| {
            (
                !f.required,
                f.name.replace("_min", "_0").replace("_max", "_1"),
            )
        });
        out.push(JobForm {
            kind,
            doc: v["description"]
                .as_str()
                .or(params["description"].as_str())
                .unwrap_or("")
                .to_string(),
            fields,
        });
    }
    out
}

/// A field's problem, for the message beside it.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldError {
    pub field: String,
    pub message: String,
}

fn parse_number(f: &Field, text: &str, integer: bool) -> Result<Value, String> {
    let v: f64 = text
        .parse()
        .map_err(|_| format!("`{text}` is not a number"))?;
    if !v.is_finite() {
        return Err("must be a finite number".into());
    }
    if integer && v.fract() != 0.0 {
        return Err(format!("`{text}` is not a whole number"));
    }
    let (min, max) = match &f.kind {
        FieldKind::Integer { min, max } | FieldKind::Number { min, max } => (*min, *max),
        _ => (None, None),
    };
    if let Some(m) = min.filter(|m| v < *m) {
        return Err(format!("must be at least {m}"));
    }
    if let Some(m) = max.filter(|m| v > *m) {
        return Err(format!("must be at most {m}"));
    }
    Ok(if integer { json!(v as i64) } else { json!(v) })
}

/// The parameters object of a form's values (`values` by field name, as typed); empty
/// optional fields are left out so the server applies its default.
pub fn params(form: &JobForm, values: &[(String, String)]) -> Result<Value, Vec<FieldError>> {
    let mut out = Map::new();
    let mut errors = Vec::new();
    for f in &form.fields {
        let text = values
            .iter()
            .find(|(n, _)| *n == f.name)
            .map(|(_, v)| v.trim())
            .unwrap_or("");
        if text.is_empty() {
            if f.required {
                errors.push(FieldError {
                    field: f.name.clone(),
                    message: "required".into(),
                });
            }
            continue;
        }
        let parsed = match &f.kind {
            FieldKind::Text => Ok(json!(text)),
            FieldKind::Integer { .. } => parse_number(f, text, true),
            FieldKind::Number { .. } => parse_number(f, text, false),
            FieldKind::Boolean => match text {
                "true" => Ok(json!(true)),
                "false" => Ok(json!(false)),
                _ => Err("true or false".into()),
            },
            FieldKind::Choice(names) => {
                if names.iter().any(|n| n == text) {
                    Ok(json!(text))
                } else {
                    Err(format!("one of {}", names.join(", ")))
                }
            }
            FieldKind::Integers => text
                .split(',')
                .map(|s| {
                    s.trim()
                        .parse::<u64>()
                        .map_err(|_| format!("`{}` is not a whole number", s.trim()))
                })
                .collect::<Result<Vec<_>, _>>()
                .map(|v| json!(v)),
            FieldKind::Choices(names) => text
                .split(',')
                .map(|s| {
                    let s = s.trim();
                    if names.iter().any(|n| n == s) {
                        Ok(s.to_string())
                    } else {
                        Err(format!("`{s}` is not one of {}", names.join(", ")))
                    }
                })
                .collect::<Result<Vec<_>, _>>()
                .map(|v| json!(v)),
        };
        match parsed {
            Ok(v) => {
                out.insert(f.name.clone(), v);
            }
            Err(message) => errors.push(FieldError {
                field: f.name.clone(),
                message,
            }),
        }
    }
    if errors.is_empty() {
        Ok(Value::Object(out))
    } else {
        Err(errors)
    }
}

/// The field a server's error message names (its first word that is a field of the
/// form), so the message can sit beside it.
pub fn field_named_in(form: &JobForm, message: &str) -> Option<String> {
    let words: Vec<&str> = message
        .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .filter(|w| !w.is_empty())
        .collect();
    words
        .iter()
        .find(|w| form.fields.iter().any(|f| f.name == **w))
        .map(|w| w.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The shape utoipa writes for `JobSpec` (adjacently tagged enum) and its types.
    fn doc() -> Value {
        json!({"components": {"schemas": {
            "Backend": {"type": "string", "enum": ["kinematic", "sim", "reality"]},
            "Method": {"type": "string", "enum": ["planning", "dammp"]},
            "PlanParams": {"type": "object", "required": ["dataset", "n"], "properties": {
                "dataset": {"type": "string"},
                "n": {"type": "integer", "minimum": 0, "description": "Throws to plan (1..=100000)."},
                "seed": {"type": "integer", "format": "int64", "minimum": 0},
                "r_min": {"type": "number", "format": "double"},
                "r_max": {"type": "number", "format": "double"}}},
            "EvaluateParams": {"type": "object", "required": ["model", "backend"], "properties": {
                "model": {"type": "string"},
                "backend": {"$ref": "#/components/schemas/Backend"},
                "methods": {"type": "array", "items": {"$ref": "#/components/schemas/Method"}},
                "seeds": {"type": "array", "items": {"type": "integer"}},
                "tag": {"type": ["string", "null"]}}},
            "JobSpec": {"oneOf": [
                {"type": "object", "description": "Plan a dataset of throws.", "required": ["kind", "params"], "properties": {
                    "kind": {"type": "string", "enum": ["plan"]},
                    "params": {"$ref": "#/components/schemas/PlanParams"}}},
                {"type": "object", "required": ["kind", "params"], "properties": {
                    "kind": {"type": "string", "enum": ["evaluate"]},
                    "params": {"$ref": "#/components/schemas/EvaluateParams"}}}
            ]}
        }}})
    }

    #[test]
    fn forms_list_every_kind_with_types_and_defaults() {
        let f = forms(&doc());
        assert_eq!(f.len(), 2);
        let plan = &f[0];
        assert_eq!(plan.kind, "plan");
        assert_eq!(plan.doc, "Plan a dataset of throws.");
        let order: Vec<&str> = plan.fields.iter().map(|f| f.name.as_str()).collect();
        assert_eq!(order, ["dataset", "n", "r_min", "r_max", "seed"]);
        let n = plan.fields.iter().find(|x| x.name == "n").unwrap();
        assert!(n.required);
        assert_eq!(n.default, "20");
        assert!(matches!(n.kind, FieldKind::Integer { min: Some(m), .. } if m == 0.0));
        let r_min = plan.fields.iter().find(|x| x.name == "r_min").unwrap();
        assert_eq!(r_min.default, "1.0");
        assert!(!r_min.required);
        let eval = &f[1];
        let backend = eval.fields.iter().find(|x| x.name == "backend").unwrap();
        assert_eq!(
            backend.kind,
            FieldKind::Choice(vec!["kinematic".into(), "sim".into(), "reality".into()])
        );
        let methods = eval.fields.iter().find(|x| x.name == "methods").unwrap();
        assert!(matches!(methods.kind, FieldKind::Choices(_)));
        assert!(methods.default.contains("dammp"), "{}", methods.default);
        let tag = eval.fields.iter().find(|x| x.name == "tag").unwrap();
        assert!(tag.nullable && tag.default.is_empty());
        assert_eq!(
            eval.fields.iter().find(|x| x.name == "seeds").unwrap().kind,
            FieldKind::Integers
        );
    }

    #[test]
    fn values_become_the_request_or_field_messages() {
        let f = forms(&doc());
        let plan = &f[0];
        let vals = |pairs: &[(&str, &str)]| -> Vec<(String, String)> {
            pairs
                .iter()
                .map(|(a, b)| (a.to_string(), b.to_string()))
                .collect()
        };
        let ok = params(
            plan,
            &vals(&[
                ("dataset", "d1"),
                ("n", "30"),
                ("r_min", "1.2"),
                ("seed", ""),
            ]),
        )
        .unwrap();
        assert_eq!(ok, json!({"dataset": "d1", "n": 30, "r_min": 1.2}));
        // The request parses as the server's type.
        let spec: dammp_shared::jobs::JobSpec =
            serde_json::from_value(json!({"kind": "plan", "params": ok})).unwrap();
        assert!(matches!(spec, dammp_shared::jobs::JobSpec::Plan(p) if p.n == 30));
        let bad = params(
            plan,
            &vals(&[("dataset", ""), ("n", "2.5"), ("r_max", "far")]),
        )
        .unwrap_err();
        let msg = |name: &str| {
            bad.iter()
                .find(|e| e.field == name)
                .map(|e| e.message.clone())
        };
        assert_eq!(msg("dataset").as_deref(), Some("required"));
        assert!(msg("n").unwrap().contains("whole number"));
        assert!(msg("r_max").unwrap().contains("not a number"));
        let neg = params(plan, &vals(&[("dataset", "d"), ("n", "-1")])).unwrap_err();
        assert!(neg[0].message.contains("at least 0"));
        let eval = &f[1];
        let e = params(
            eval,
            &vals(&[
                ("model", "m"),
                ("backend", "moon"),
                ("methods", "dammp, nope"),
                ("seeds", "0,1"),
            ]),
        )
        .unwrap_err();
        assert_eq!(e.len(), 2, "{e:?}");
        let good = params(
            eval,
            &vals(&[
                ("model", "m"),
                ("backend", "sim"),
                ("methods", "dammp,planning"),
                ("seeds", "0, 1"),
            ]),
        )
        .unwrap();
        assert_eq!(good["methods"], json!(["dammp", "planning"]));
        assert_eq!(good["seeds"], json!([0, 1]));
    }

    #[test]
    fn every_kind_has_defaults_from_the_shared_types() {
        for kind in [
            "plan",
            "train-ae",
            "collect",
            "train-fm",
            "pipeline",
            "reproduce",
            "evaluate",
        ] {
            assert!(defaults(kind).is_some(), "{kind}");
        }
        assert_eq!(defaults("collect").unwrap()["drag"], json!("on"));
        assert!(defaults("moon").is_none());
    }

    #[test]
    fn server_messages_find_their_field() {
        let f = forms(&doc());
        assert_eq!(
            field_named_in(&f[0], "n must be 1..=100000, got 0").as_deref(),
            Some("n")
        );
        assert_eq!(
            field_named_in(&f[0], "r_min 3.0 is above r_max").as_deref(),
            Some("r_min")
        );
        assert_eq!(field_named_in(&f[0], "something else"), None);
    }
}
