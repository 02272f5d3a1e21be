//! What a job does: its kind and parameters ([`dammp_shared::jobs`], the body of
//! `POST /api/jobs`), validated before anything is stored, and the `dammp` command lines
//! that carry it out, one per stage.

pub use dammp_shared::jobs::Executor;
pub use dammp_shared::jobs::{
    AdaptParams, CollectParams, EvaluateParams, JobSpec, PipelineParams, PlanParams,
    ReproduceParams, TrainAeParams, TrainFmParams,
};
use dammp_shared::vocab::{self, Backend, Drag, EVALUATION_RANGE_M, PLAN_RANGE_M};

/// One stage of a job: a name and the `dammp` arguments after the global flags.
#[derive(Debug, Clone, PartialEq)]
pub struct Stage {
    pub name: &'static str,
    pub args: Vec<String>,
    /// Expected number of progress units (throws, trials or epochs) when known.
    pub total: Option<usize>,
}

fn check_count(what: &str, n: usize) -> Result<(), String> {
    if (1..=100_000).contains(&n) {
        Ok(())
    } else {
        Err(format!("{what} must be in 1..=100000 (got {n})"))
    }
}

fn check_epochs(e: Option<usize>) -> Result<(), String> {
    match e {
        Some(n) if !(1..=100_000).contains(&n) => {
            Err(format!("max_epochs must be in 1..=100000 (got {n})"))
        }
        _ => Ok(()),
    }
}

fn s(v: impl ToString) -> String {
    v.to_string()
}

/// What the server makes of a job request: its checks, and the command lines of its
/// stages.
pub trait JobPlan {
    /// Every check of the parameters, first failure reported.
    fn validate(&self) -> Result<(), String>;
    /// The stages, in order (on Slurm when the job says so).
    fn stages(&self) -> Vec<Stage> {
        self.stages_following(None)
    }
    /// The stages; a job on Slurm follows the array `attach` (one it had submitted
    /// before the server restarted) instead of submitting one.
    fn stages_following(&self, attach: Option<&str>) -> Vec<Stage>;
}

/// The stages as this server's own processes would run them.
trait LocalStages {
    fn local_stages(&self) -> Vec<Stage>;
}

/// The most tasks of a Slurm job's array.
pub const MAX_SLURM_TASKS: usize = 1000;

/// Checks where a job runs: `tasks` only with Slurm, and then in 1..=1000.
fn check_executor(spec: &JobSpec) -> Result<(), String> {
    match spec.executor() {
        (Executor::Local, None) => Ok(()),
        (Executor::Local, Some(_)) => Err("tasks needs \"executor\": \"slurm\"".into()),
        (Executor::Slurm, Some(n)) if (1..=MAX_SLURM_TASKS).contains(&n) => Ok(()),
        (Executor::Slurm, _) => Err(format!(
            "\"executor\": \"slurm\" needs tasks in 1..={MAX_SLURM_TASKS}"
        )),
    }
}

/// A stage that runs on Slurm: `dammp slurm <stage's command> ... --tasks N --wait`,
/// following the array to its end (`--attach JOB` when a restarted server follows an
/// array it had submitted).
fn on_slurm(stage: Stage, tasks: usize, attach: Option<&str>) -> Stage {
    let mut args = vec![s("slurm")];
    args.extend(stage.args);
    args.extend([s("--tasks"), s(tasks), s("--wait")]);
    if let Some(job) = attach {
        args.extend([s("--attach"), s(job)]);
    }
    Stage {
        name: "slurm",
        args,
        total: stage.total,
    }
}

impl JobPlan for JobSpec {
    fn validate(&self) -> Result<(), String> {
        check_executor(self)?;
        match self {
            JobSpec::Plan(p) => {
                vocab::check_name("dataset", &p.dataset)?;
                check_count("n", p.n)?;
                vocab::check_range(p.r_min, p.r_max)
            }
            JobSpec::TrainAe(p) => {
                vocab::check_name("dataset", &p.dataset)?;
                vocab::check_name("model", &p.model)?;
                check_epochs(p.max_epochs)
            }
            JobSpec::Collect(p) => {
                vocab::check_name("trials", &p.trials)?;
                check_count("n", p.n)?;
                vocab::check_range(p.r_min, p.r_max)
            }
            JobSpec::TrainFm(p) => {
                vocab::check_name("model", &p.model)?;
                vocab::check_name("trials", &p.trials)?;
                check_epochs(p.max_epochs)
            }
            JobSpec::Pipeline(p) => {
                vocab::check_name("dataset", &p.dataset)?;
                vocab::check_name("model", &p.model)?;
                vocab::check_name("trials", &p.trials)?;
                check_count("n", p.n)?;
                check_count("collect_n", p.collect_n)?;
                check_epochs(p.ae_max_epochs)?;
                check_epochs(p.fm_max_epochs)
            }
            JobSpec::Reproduce(p) => {
                if let Some(only) = &p.only {
                    vocab::ReproducePart::parse_list(Some(only))?;
                }
                check_epochs(p.flow_epochs)?;
                match p.max_train_rows {
                    Some(n) if !(1..=10_000_000).contains(&n) => {
                        Err(format!("max_train_rows must be in 1..=10000000 (got {n})"))
                    }
                    _ => Ok(()),
                }
            }
            JobSpec::Evaluate(p) => {
                vocab::check_name("model", &p.model)?;
                if let Some(tag) = &p.tag {
                    vocab::check_name("tag", tag)?;
                }
                if p.methods.is_empty() {
                    return Err("methods must name at least one method".into());
                }
                if !(1..=1000).contains(&p.n) {
                    return Err(format!("n must be in 1..=1000 (got {})", p.n));
                }
                if !(1..=20).contains(&p.seeds.len()) {
                    return Err(format!(
                        "seeds must list 1 to 20 seeds (got {})",
                        p.seeds.len()
                    ));
                }
                if !(1..=256).contains(&p.max_samples) {
                    return Err(format!(
                        "max_samples must be in 1..=256 (got {})",
                        p.max_samples
                    ));
                }
                vocab::check_range(p.r_min, p.r_max)
            }
            JobSpec::Adapt(p) => {
                vocab::check_name("model", &p.model)?;
                if let Some(t) = &p.trials {
                    vocab::check_name("trials", t)?;
                }
                if p.throws.is_empty() && p.trials.is_none() {
                    return Err("give the throws or a trial set to learn from".into());
                }
                if p.throws.len() > dammp_shared::jobs::MAX_ADAPT_THROWS {
                    return Err(format!(
                        "throws: at most {} at once (got {})",
                        dammp_shared::jobs::MAX_ADAPT_THROWS,
                        p.throws.len()
                    ));
                }
                if p.throws.iter().any(|&id| id < 1) {
                    return Err("throws: ids are positive numbers".into());
                }
                match p.epochs {
                    Some(n) if !(1..=100_000).contains(&n) => {
                        Err(format!("epochs must be in 1..=100000 (got {n})"))
                    }
                    _ => Ok(()),
                }
            }
        }
    }

    fn stages_following(&self, attach: Option<&str>) -> Vec<Stage> {
        let stages = self.local_stages();
        match self.executor() {
            (Executor::Slurm, Some(tasks)) => stages
                .into_iter()
                .map(|stage| on_slurm(stage, tasks, attach))
                .collect(),
            _ => stages,
        }
    }
}

impl LocalStages for JobSpec {
    fn local_stages(&self) -> Vec<Stage> {
        match self {
            JobSpec::Plan(p) => vec![plan_stage(p)],
            JobSpec::TrainAe(p) => vec![train_ae_stage(p)],
            JobSpec::Collect(p) => vec![collect_stage(p)],
            JobSpec::TrainFm(p) => vec![train_fm_stage(p)],
            JobSpec::Reproduce(p) => {
                let mut args = vec![s("reproduce"), s("--preset"), s(p.preset.name())];
                if let Some(o) = &p.only {
                    args.extend([s("--only"), o.clone()]);
                }
                if let Some(e) = p.flow_epochs {
                    args.extend([s("--flow-epochs"), s(e)]);
                }
                if let Some(m) = p.max_train_rows {
                    args.extend([s("--max-train-rows"), s(m)]);
                }
                vec![Stage {
                    name: "reproduce",
                    args,
                    total: None,
                }]
            }
            JobSpec::Evaluate(p) => vec![evaluate_stage(p)],
            JobSpec::Adapt(p) => {
                let mut args = vec![s("adapt"), s("--model"), p.model.clone()];
                if let Some(t) = &p.trials {
                    args.extend([s("--trials"), t.clone()]);
                }
                if !p.throws.is_empty() {
                    let ids: Vec<String> = p.throws.iter().map(s).collect();
                    args.extend([s("--throws"), ids.join(",")]);
                }
                if let Some(e) = p.epochs {
                    args.extend([s("--epochs"), s(e)]);
                }
                vec![Stage {
                    name: "adapt",
                    args,
                    total: p.epochs,
                }]
            }
            JobSpec::Pipeline(p) => vec![
                plan_stage(&PlanParams {
                    dataset: p.dataset.clone(),
                    n: p.n,
                    seed: p.seed,
                    r_min: PLAN_RANGE_M.0,
                    r_max: PLAN_RANGE_M.1,
                    executor: Executor::Local,
                    tasks: None,
                }),
                train_ae_stage(&TrainAeParams {
                    dataset: p.dataset.clone(),
                    model: p.model.clone(),
                    preset: p.preset,
                    seed: p.seed,
                    max_epochs: p.ae_max_epochs,
                }),
                collect_stage(&CollectParams {
                    trials: p.trials.clone(),
                    backend: Backend::Sim,
                    drag: Drag::EXECUTED,
                    n: p.collect_n,
                    r_min: EVALUATION_RANGE_M.0,
                    r_max: EVALUATION_RANGE_M.1,
                    seed: p.seed + 1,
                    executor: Executor::Local,
                    tasks: None,
                }),
                train_fm_stage(&TrainFmParams {
                    model: p.model.clone(),
                    trials: p.trials.clone(),
                    preset: p.preset,
                    seed: p.seed,
                    max_epochs: p.fm_max_epochs,
                }),
            ],
        }
    }
}

fn plan_stage(p: &PlanParams) -> Stage {
    Stage {
        name: "plan",
        args: vec![
            s("plan"),
            s("--dataset"),
            s(&p.dataset),
            s("--n"),
            s(p.n),
            s("--seed"),
            s(p.seed),
            s("--r-min"),
            s(p.r_min),
            s("--r-max"),
            s(p.r_max),
        ],
        total: Some(p.n),
    }
}

fn train_ae_stage(p: &TrainAeParams) -> Stage {
    let mut args = vec![
        s("train-ae"),
        s("--dataset"),
        s(&p.dataset),
        s("--model"),
        s(&p.model),
        s("--preset"),
        s(p.preset.name()),
        s("--seed"),
        s(p.seed),
    ];
    if let Some(e) = p.max_epochs {
        args.extend([s("--max-epochs"), s(e)]);
    }
    Stage {
        name: "train-ae",
        args,
        total: p.max_epochs,
    }
}

fn join<T: ToString>(items: impl IntoIterator<Item = T>) -> String {
    items
        .into_iter()
        .map(|i| i.to_string())
        .collect::<Vec<_>>()
        .join(",")
}

fn evaluate_stage(p: &EvaluateParams) -> Stage {
    let mut args = vec![
        s("evaluate"),
        s("--model"),
        s(&p.model),
        s("--backend"),
        s(p.backend),
        s("--methods"),
        join(p.methods.iter().map(|m| m.name())),
        s("--drag"),
        s(p.drag),
        s("--n"),
        s(p.n),
        s("--seeds"),
        join(&p.seeds),
        s("--r-min"),
        s(p.r_min),
        s("--r-max"),
        s(p.r_max),
        s("--max-samples"),
        s(p.max_samples),
    ];
    if let Some(tag) = &p.tag {
        args.extend([s("--tag"), tag.clone()]);
    }
    Stage {
        name: "evaluate",
        args,
        total: None,
    }
}

fn collect_stage(p: &CollectParams) -> Stage {
    let (backend, drag) = (p.backend, p.drag);
    Stage {
        name: "collect",
        args: vec![
            s("collect"),
            s("--trials"),
            s(&p.trials),
            s("--backend"),
            s(backend),
            s("--drag"),
            s(drag),
            s("--n"),
            s(p.n),
            s("--r-min"),
            s(p.r_min),
            s("--r-max"),
            s(p.r_max),
            s("--seed"),
            s(p.seed),
        ],
        total: Some(p.n),
    }
}

fn train_fm_stage(p: &TrainFmParams) -> Stage {
    let mut args = vec![
        s("train-fm"),
        s("--model"),
        s(&p.model),
        s("--trials"),
        s(&p.trials),
        s("--preset"),
        s(p.preset.name()),
        s("--seed"),
        s(p.seed),
    ];
    if let Some(e) = p.max_epochs {
        args.extend([s("--max-epochs"), s(e)]);
    }
    Stage {
        name: "train-fm",
        args,
        total: p.max_epochs,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn specs_parse_validate_and_round_trip() {
        let spec: JobSpec =
            serde_json::from_value(json!({"kind": "plan", "params": {"dataset": "d", "n": 20}}))
                .unwrap();
        spec.validate().unwrap();
        // A plan job plans the range `dammp plan` plans by default.
        assert_eq!(spec.params()["r_min"], PLAN_RANGE_M.0);
        assert_eq!(spec.params()["r_max"], PLAN_RANGE_M.1);
        let again = JobSpec::from_stored(spec.kind(), &spec.params()).unwrap();
        assert_eq!(again, spec);
        assert_eq!(
            spec.stages()[0].args[..3],
            [s("plan"), s("--dataset"), s("d")]
        );

        let bad = [
            json!({"kind": "plan", "params": {"dataset": "d", "n": 0}}),
            json!({"kind": "plan", "params": {"dataset": "../x", "n": 5}}),
            json!({"kind": "plan", "params": {"dataset": "d", "n": 5, "r_min": 2.5, "r_max": 1.0}}),
            json!({"kind": "train-ae", "params": {"dataset": "d", "model": "m", "max_epochs": 0}}),
        ];
        for b in bad {
            let spec: JobSpec = serde_json::from_value(b.clone()).unwrap();
            assert!(spec.validate().is_err(), "{b}");
        }
        assert!(serde_json::from_value::<JobSpec>(
            json!({"kind": "plan", "params": {"dataset": "d", "n": 5, "extra": 1}})
        )
        .is_err());
        assert!(serde_json::from_value::<JobSpec>(json!({"kind": "dance", "params": {}})).is_err());
        let pipeline = JobSpec::Pipeline(PipelineParams::default());
        pipeline.validate().unwrap();
        let names: Vec<_> = pipeline.stages().iter().map(|s| s.name).collect();
        assert_eq!(names, ["plan", "train-ae", "collect", "train-fm"]);
    }

    #[test]
    fn slurm_jobs_run_their_command_as_an_array_and_say_where_they_run() {
        let spec: JobSpec = serde_json::from_value(json!({"kind": "collect",
            "params": {"trials": "t", "backend": "sim", "n": 30, "executor": "slurm", "tasks": 6}}))
        .unwrap();
        spec.validate().unwrap();
        let stages = spec.stages();
        assert_eq!(stages.len(), 1);
        let args = &stages[0].args;
        assert_eq!(stages[0].name, "slurm");
        assert_eq!(args[..4], [s("slurm"), s("collect"), s("--trials"), s("t")]);
        assert_eq!(args[args.len() - 3..], [s("--tasks"), s("6"), s("--wait")]);
        // The executor is kept with the job and read back from the store's params.
        let again = JobSpec::from_stored(spec.kind(), &spec.params()).unwrap();
        assert_eq!(again, spec);
        assert_eq!(again.executor(), (Executor::Slurm, Some(6)));
        // A local job's params do not mention it.
        let local: JobSpec =
            serde_json::from_value(json!({"kind": "plan", "params": {"dataset": "d", "n": 5}}))
                .unwrap();
        assert!(
            local.params().get("executor").is_none(),
            "{}",
            local.params()
        );
        assert_eq!(local.stages()[0].args[0], "plan");
        for (params, says) in [
            (json!({"dataset": "d", "n": 5, "tasks": 2}), "tasks needs"),
            (
                json!({"dataset": "d", "n": 5, "executor": "slurm"}),
                "needs tasks",
            ),
            (
                json!({"dataset": "d", "n": 5, "executor": "slurm", "tasks": 1001}),
                "needs tasks",
            ),
        ] {
            let spec: JobSpec =
                serde_json::from_value(json!({"kind": "plan", "params": params})).unwrap();
            let e = spec.validate().unwrap_err();
            assert!(e.contains(says), "{e}");
        }
        // Only plan, collect and evaluate run on Slurm; elsewhere the key is unknown.
        assert!(serde_json::from_value::<JobSpec>(json!({"kind": "train-ae",
            "params": {"dataset": "d", "model": "m", "executor": "slurm"}}))
        .is_err());
        assert!(serde_json::from_value::<JobSpec>(json!({"kind": "plan",
            "params": {"dataset": "d", "n": 5, "executor": "kubernetes", "tasks": 2}}))
        .is_err());
    }

    #[test]
    fn reproduce_jobs_run_the_reproduce_command_with_their_options() {
        let spec: JobSpec = serde_json::from_value(json!({"kind": "reproduce",
            "params": {"preset": "paper", "only": "table1,table3", "flow_epochs": 500}}))
        .unwrap();
        spec.validate().unwrap();
        assert_eq!(spec.kind(), "reproduce");
        assert_eq!(
            spec.stages()[0].args,
            [
                "reproduce",
                "--preset",
                "paper",
                "--only",
                "table1,table3",
                "--flow-epochs",
                "500"
            ]
        );
        let default: JobSpec =
            serde_json::from_value(json!({"kind": "reproduce", "params": {}})).unwrap();
        assert_eq!(default.stages()[0].args, ["reproduce", "--preset", "quick"]);
        for bad in [
            json!({"only": "table1,tableX"}),
            json!({"flow_epochs": 0}),
            json!({"max_train_rows": 0}),
        ] {
            let spec: JobSpec =
                serde_json::from_value(json!({"kind": "reproduce", "params": bad})).unwrap();
            assert!(spec.validate().is_err(), "{bad}");
        }
    }

    #[test]
    fn evaluate_jobs_run_the_evaluate_command_with_their_options() {
        let spec: JobSpec = serde_json::from_value(json!({"kind": "evaluate",
            "params": {"model": "quick", "backend": "sim", "methods": ["planning", "residual"],
                       "n": 4, "seeds": [7, 8], "tag": "t1"}}))
        .unwrap();
        spec.validate().unwrap();
        assert_eq!(spec.kind(), "evaluate");
        assert_eq!(
            JobSpec::from_stored("evaluate", &spec.params()).unwrap(),
            spec
        );
        assert_eq!(
            spec.stages()[0].args,
            [
                "evaluate",
                "--model",
                "quick",
                "--backend",
                "sim",
                "--methods",
                "planning,residual",
                "--drag",
                "on",
                "--n",
                "4",
                "--seeds",
                "7,8",
                "--r-min",
                "1.5",
                "--r-max",
                "2",
                "--max-samples",
                "16",
                "--tag",
                "t1"
            ]
        );
        for bad in [
            json!({"model": "m", "backend": "sim", "methods": []}),
            json!({"model": "m", "backend": "sim", "n": 0}),
            json!({"model": "m", "backend": "sim", "seeds": []}),
            json!({"model": "m", "backend": "sim", "max_samples": 0}),
            json!({"model": "m", "backend": "sim", "tag": "../x"}),
            json!({"model": "m", "backend": "sim", "r_min": 2.5, "r_max": 1.0}),
        ] {
            let spec: JobSpec =
                serde_json::from_value(json!({"kind": "evaluate", "params": bad})).unwrap();
            assert!(spec.validate().is_err(), "{bad}");
        }
        for bad in [
            json!({"model": "m", "backend": "sim", "methods": ["guess"]}),
            json!({"model": "m"}),
        ] {
            assert!(
                serde_json::from_value::<JobSpec>(json!({"kind": "evaluate", "params": bad}))
                    .is_err(),
                "{bad}"
            );
        }
    }
}
