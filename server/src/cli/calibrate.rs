//! `dammp calibrate-reality`: the `reality` stand-in's calibration figures, measured
//! with motion-planning throws only ([`dammp_core::reality_calibration`]): the bias and the
//! spreads of ten plans to one target, and Table I's baselines on `reality`.

use std::path::PathBuf;

use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde_json::json;

use super::output::{parse_seeds, AppError, Report};
use dammp_app::ErrorKind;
use dammp_app::PlannerParts;
use dammp_core::reality_calibration::{self as cal, SpreadConfig, PAPER_REAL, RANGES};
use dammp_core::simulation::RealityBackend;

#[derive(Debug, Args)]
pub struct CalibrateArgs {
    /// A reality config to measure instead of the assets' `config/reality.toml`.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Target distance of the spreads, m.
    #[arg(long, default_value_t = 1.8)]
    pub r: f64,
    /// Plans to the target per plan seed, each executed once.
    #[arg(long, default_value_t = 10)]
    pub plans: usize,
    /// Executions of each plan seed's first plan.
    #[arg(long, default_value_t = 10)]
    pub repeats: usize,
    /// Seeds of the plans (their attempt streams) and executions, comma-separated.
    #[arg(long, default_value = "1,2,3")]
    pub seed: String,
    /// Seeds of the baselines' Table I protocol (empty: skip the baselines).
    #[arg(long, default_value = "1,2,3")]
    pub seeds: String,
    /// Targets per seed of the baselines.
    #[arg(long, default_value_t = 10)]
    pub targets: usize,
}

pub fn run(as_json: bool, args: CalibrateArgs) -> Result<Report, AppError> {
    let (lo, hi) = dammp_shared::vocab::PLAN_RANGE_M;
    if !(args.r.is_finite() && (lo..=hi).contains(&args.r)) {
        return Err(AppError::invalid(format!(
            "--r must be in the planning range {lo}..={hi} m"
        )));
    }
    if !(2..=1000).contains(&args.plans) || !(2..=1000).contains(&args.repeats) {
        return Err(AppError::invalid(
            "--plans and --repeats must be in 2..=1000",
        ));
    }
    if !(1..=1000).contains(&args.targets) {
        return Err(AppError::invalid("--targets must be in 1..=1000"));
    }
    // An empty list skips the baselines.
    let seeds = if args.seeds.trim().is_empty() {
        Vec::new()
    } else {
        parse_seeds(&args.seeds)?
    };
    let plan_seeds = parse_seeds(&args.seed)
        .map_err(|_| AppError::invalid(format!("--seed: not a list of seeds: `{}`", args.seed)))?;
    let distinct: std::collections::BTreeSet<u64> = plan_seeds.iter().copied().collect();
    if distinct.len() != plan_seeds.len() || plan_seeds.len() > 100 {
        return Err(AppError::invalid(
            "--seed must list at most 100 distinct plan seeds",
        ));
    }
    let parts = PlannerParts::load()?;
    let (setup, sim) = (&parts.setup, &parts.sim);
    let planner = parts.default_planner()?;
    let path = args
        .config
        .clone()
        .unwrap_or_else(|| setup.assets_dir.join("config/reality.toml"));
    let reality = RealityBackend::load_file(sim.clone(), &path)
        .map_err(|e| AppError::from_source(ErrorKind::Config, e))?;

    let total = (args.plans + args.repeats) * plan_seeds.len() + seeds.len() * args.targets;
    let bar = ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::stderr());
    if as_json {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    bar.set_style(
        ProgressStyle::with_template("calibrate {bar:30} {pos}/{len} throws  eta {eta}")
            .expect("valid template"),
    );
    let config = SpreadConfig {
        r_m: args.r,
        plans: args.plans,
        repeats: args.repeats,
        seeds: plan_seeds,
    };
    let spreads = cal::spreads(setup, &planner, &reality, config, &mut || bar.inc(1))
        .map_err(|e| AppError::new(ErrorKind::Execution, e))?;
    let baselines = if seeds.is_empty() {
        None
    } else {
        Some(
            cal::baselines(setup, &planner, &reality, &seeds, args.targets, &mut || {
                bar.inc(1)
            })
            .map_err(|e| AppError::new(ErrorKind::Execution, e))?,
        )
    };
    bar.finish_and_clear();

    let mut text = format!(
        "reality config version {} ({} plans to r = {} m of plan seeds {}, each seed's first \
         repeated {} times)\n",
        reality.version(),
        spreads.config.total_plans(),
        args.r,
        args.seed,
        args.repeats
    );
    if spreads.no_plan + spreads.not_seen > 0 {
        text += &format!(
            "  skipped: {} plans not found, {} landings the camera did not see\n",
            spreads.no_plan, spreads.not_seen
        );
    }
    let row = |name: &str, v: f64, r: cal::Range| {
        format!(
            "  {name:<22} {:>6.1} cm   target {:.0}-{:.0} cm  {}\n",
            v * 100.0,
            r.min * 100.0,
            r.max * 100.0,
            if r.contains(v) { "ok" } else { "OUT OF RANGE" }
        )
    };
    text += &row("bias", spreads.bias_m, RANGES.bias_m);
    text += &row(
        "spread across plans",
        spreads.plan_spread_m,
        RANGES.plan_spread_m,
    );
    text += &row(
        "same plan repeated",
        spreads.repeat_spread_m,
        RANGES.repeat_spread_m,
    );
    if let Some(b) = &baselines {
        text += &format!(
            "Table I baselines on reality ({} targets; 95 % Wilson intervals; paper's real arm \
             in brackets):\n",
            b.targets
        );
        let names = [
            "planning (1 attempt)",
            "planning (2 attempts)",
            "residual correction",
        ];
        for ((name, ours), paper) in names.iter().zip(b.rates()).zip(PAPER_REAL.rates()) {
            text += &format!("  {name:<22} {}  [{}]\n", ours.label(), paper.label());
        }
    }
    Ok(Report {
        json: json!({
            "version": reality.version(),
            "spreads": spreads,
            "ranges": RANGES,
            "in_range": spreads.in_range(),
            "baselines": baselines,
            "baseline_rates": baselines.as_ref().map(|b| {
                let [planning, planning2, residual] = b.rates();
                json!({"planning": planning, "planning2": planning2, "residual": residual})
            }),
            "baseline_seeds": seeds,
            "paper_real": PAPER_REAL,
        }),
        text,
    })
}
