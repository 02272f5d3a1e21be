//! `dammp train-ae`, `dammp train-fm` and `dammp adapt`: the trainings of
//! [`dammp_app::training`] and [`dammp_app::adaptation`] with their reports.

use dammp_store::DataHome;

use serde_json::{json, Value};

use super::output::{AppError, Report};
use dammp_app::adaptation::{self, AdaptRequest};
use dammp_app::training::{self, TrainAeRequest, TrainFmRequest};
use dammp_app::Progress;
use dammp_shared::outputs::{AutoencoderTrained, FlowTrained};

/// The command's last line: the typed output with `"event": "done"`.
fn done_json<T: serde::Serialize>(output: &T) -> Value {
    let mut json = serde_json::to_value(output).expect("plain data");
    json["event"] = json!("done");
    json
}

/// `dammp train-ae`.
pub fn train_ae(data: &DataHome, as_json: bool, args: TrainAeRequest) -> Result<Report, AppError> {
    let t = training::train_ae(data, Progress::for_json(as_json), &args)?;
    let (m, h) = (&t.metrics, t.metrics.held_out.unwrap_or_default());
    Ok(Report {
        text: format!(
            "model {} ({}): {} epochs ({} this run, {:.1} s), best epoch {}; held-out ({} rows) normalized RMSE {:.4}, LRE {:.2} %",
            t.model, t.status(), m.epochs, t.epochs_run, m.seconds_this_run, m.best_epoch,
            h.rows, h.rmse_normalized, h.lre_percent
        ),
        json: done_json(&AutoencoderTrained {
            model: t.model.clone(),
            status: t.status().into(),
            metrics: t.metrics.clone(),
        }),
    })
}

/// `dammp train-fm`.
pub fn train_fm(data: &DataHome, as_json: bool, args: TrainFmRequest) -> Result<Report, AppError> {
    let t = training::train_fm(data, Progress::for_json(as_json), &args)?;
    let m = &t.metrics;
    Ok(Report {
        text: format!(
            "flow of model {} on trials {} ({}): {} epochs ({} this run, {:.1} s), loss {:.4} (mean of the last 50 epochs){}",
            t.model, args.trials, t.status(), m.epochs, t.epochs_run, m.seconds_this_run,
            m.final_loss_mean_last_50.unwrap_or(f64::NAN),
            m.landing_model.map_or(String::new(), |fit| format!(
                "; landing model on the trials (leave-one-out RMS): distance {:.1} cm, sideways {:.1} cm (drag-free prediction {:.1} cm)",
                100.0 * fit.loo_radial_rms_m, 100.0 * fit.loo_lateral_rms_m, 100.0 * fit.ballistic_radial_rms_m))
        ),
        json: done_json(&FlowTrained {
            model: t.model.clone(),
            status: t.status().into(),
            metrics: t.metrics.clone(),
        }),
    })
}

/// `dammp adapt`.
pub fn adapt(data: &DataHome, as_json: bool, args: AdaptRequest) -> Result<Report, AppError> {
    let a = adaptation::adapt(data, Progress::for_json(as_json), &args)?;
    let fit = a.landing_model;
    let mut text = format!(
        "model {} ({}): {} trials added, {} in `{}` (landings {:.2}-{:.2} m); {} fine-tuning epochs this run, {:.1} s",
        a.model, a.status, a.added, a.trials, a.trial_set, a.landing_range_m.0, a.landing_range_m.1,
        a.epochs_run, a.seconds
    );
    if let Some(fit) = fit {
        text.push_str(&format!(
            "; landing model (leave-one-out RMS): distance {:.1} cm, sideways {:.1} cm",
            100.0 * fit.loo_radial_rms_m,
            100.0 * fit.loo_lateral_rms_m
        ));
    }
    // Skipped trials grouped by reason, the first few sources named.
    let mut reasons: Vec<(&str, Vec<&str>)> = Vec::new();
    for s in &a.skipped {
        match reasons.iter_mut().find(|(r, _)| *r == s.reason) {
            Some((_, sources)) => sources.push(&s.source),
            None => reasons.push((&s.reason, vec![&s.source])),
        }
    }
    for (reason, sources) in reasons {
        let more = sources.len().saturating_sub(3);
        let named = sources[..sources.len().min(3)].join(", ");
        text.push_str(&format!(
            "\n  skipped {} ({named}{}): {reason}",
            sources.len(),
            if more > 0 {
                format!(" and {more} more")
            } else {
                String::new()
            }
        ));
    }
    Ok(Report {
        text,
        json: done_json(&a),
    })
}
