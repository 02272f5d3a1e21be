//! The storage interface's behaviour, written once against `dyn Storage` and checked on
//! both stores: the SQLite file of a fresh data directory, and, when
//! `DAMMP_TEST_POSTGRES` holds the URL of a PostgreSQL role that may create databases,
//! a fresh database on that server (created for the test and dropped after it). Without
//! the variable the PostgreSQL half of each check says it is skipped and passes.

use std::collections::HashSet;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Barrier;

use serde_json::json;

use dammp_shared::api::{Attempt, JobProgress, LossPoint, TrialDetail};
use dammp_shared::jobs::JobSpec;
use dammp_shared::outputs::{AutoencoderTrained, StageOutput};
use dammp_shared::planning::{PlanStats, ThrowState};
use dammp_shared::training::{AutoencoderMetrics, FlowMetrics};
use dammp_shared::vocab::{Backend, Drag, Method};
use dammp_store::prelude::*;
use dammp_store::{
    EpochRow, FlowRecord, JobStatus, ModelRecord, NewThrowTrial, PgStore, StorageFault, StoreError,
    StoredThrow, StoredTrial, ThrowTrialFilter,
};

/// The environment variable naming the PostgreSQL test server.
const POSTGRES_ENV: &str = "DAMMP_TEST_POSTGRES";

/// A fresh, empty store for one check, removed when dropped.
enum Fresh {
    /// A data directory of its own (its SQLite file is created on first open).
    Sqlite(tempfile::TempDir),
    /// A database of its own on the test server (its schema is created on first
    /// connect).
    Postgres {
        /// The test server's URL, for creating and dropping the database.
        admin: String,
        /// The new database's URL.
        url: String,
        name: String,
    },
}

impl Fresh {
    fn sqlite() -> Self {
        Fresh::Sqlite(tempfile::tempdir().expect("a temporary directory"))
    }

    /// A new database on the test server, or `None` (saying so) when none is given.
    fn postgres() -> Option<Self> {
        let admin = match std::env::var(POSTGRES_ENV) {
            Ok(url) if !url.trim().is_empty() => url,
            _ => {
                eprintln!("skipped: {POSTGRES_ENV} is not set");
                return None;
            }
        };
        static NEXT: AtomicUsize = AtomicUsize::new(0);
        let name = format!(
            "dammp_test_{}_{}",
            std::process::id(),
            NEXT.fetch_add(1, Ordering::Relaxed)
        );
        let mut client = postgres::Client::connect(&admin, postgres::NoTls)
            .unwrap_or_else(|e| panic!("{POSTGRES_ENV} names a server that does not answer: {e}"));
        // Separate statements: neither may run inside a transaction block.
        for sql in [
            format!("DROP DATABASE IF EXISTS {name} WITH (FORCE)"),
            format!("CREATE DATABASE {name}"),
        ] {
            client
                .batch_execute(&sql)
                .unwrap_or_else(|e| panic!("cannot create the test database {name}: {e:?}"));
        }
        let url = with_database(&admin, &name);
        Some(Fresh::Postgres { admin, url, name })
    }

    /// A new handle on the store.
    fn open(&self) -> Box<dyn Storage> {
        match self {
            Fresh::Sqlite(dir) => dammp_store::open(dir.path()).expect("the SQLite store opens"),
            Fresh::Postgres { url, .. } => {
                Box::new(PgStore::connect(url).expect("the PostgreSQL store connects"))
            }
        }
    }

    fn is_postgres(&self) -> bool {
        matches!(self, Fresh::Postgres { .. })
    }
}

impl Drop for Fresh {
    fn drop(&mut self) {
        let Fresh::Postgres { admin, name, .. } = self else {
            return;
        };
        let dropped = postgres::Client::connect(admin, postgres::NoTls).and_then(|mut c| {
            c.batch_execute(&format!("DROP DATABASE IF EXISTS {name} WITH (FORCE)"))
        });
        if let Err(e) = dropped {
            eprintln!("could not drop the test database {name}: {e}");
        }
    }
}

/// `url` naming the database `name` instead of its own (credentials and query
/// parameters kept; a `key=value` string gets a `dbname` that overrides its own).
fn with_database(url: &str, name: &str) -> String {
    let Some(scheme_end) = url.find("://").map(|i| i + 3) else {
        return format!("{url} dbname={name}");
    };
    let (base, query) = match url.split_once('?') {
        Some((b, q)) => (b, format!("?{q}")),
        None => (url, String::new()),
    };
    let authority_end = base[scheme_end..]
        .find('/')
        .map_or(base.len(), |i| scheme_end + i);
    format!("{}/{name}{query}", &base[..authority_end])
}

/// Runs each check on a fresh SQLite store and on a fresh PostgreSQL database.
macro_rules! on_both_stores {
    ($($check:ident),+ $(,)?) => {
        mod on_sqlite {
            $(
                #[test]
                fn $check() {
                    let db = super::Fresh::sqlite();
                    super::$check(&mut *db.open(), &db);
                }
            )+
        }
        mod on_postgres {
            $(
                #[test]
                fn $check() {
                    if let Some(db) = super::Fresh::postgres() {
                        super::$check(&mut *db.open(), &db);
                    }
                }
            )+
        }
    };
}

on_both_stores!(
    a_store_reports_its_health_and_a_second_handle_sees_its_rows,
    datasets_round_trip_resume_and_refuse_other_settings,
    throw_pages_filter_by_target_distance,
    trial_sets_keep_their_trials_and_gaps,
    models_flows_and_loss_curves_resume_and_replace,
    copies_are_independent_and_deletes_cascade,
    latent_projections_are_stored_and_replaced,
    jobs_go_through_their_lifecycle_and_are_interrupted,
    throw_trials_filter_page_and_take_a_measured_landing,
    overlapping_concurrent_throw_batches_store_their_union_once,
);

// ---------------------------------------------------------------------------------
// Records the checks store.

fn throw(i: usize) -> StoredThrow {
    StoredThrow {
        index: i,
        target: [1.5 + i as f64 * 0.01, -0.25],
        steps: 200 + i,
        params: (0..193).map(|k| k as f64 * 0.5 + i as f64 / 3.0).collect(),
        throw_state: ThrowState {
            target_xy: [1.5 + i as f64 * 0.01, -0.25],
            angle_rad: 0.1,
            ring_position: [0.3, -0.5, 1.0],
            ring_velocity: [3.0, 1.2, 0.0],
            spin_rad_per_s: 6.0,
            q_release: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6],
            qd_release: [1.0, 0.0, 0.0, 0.0, 0.0, 1.0 / 7.0],
        },
        stats: PlanStats {
            rejected: [("ik".to_string(), 2), ("collision".to_string(), i as u64)].into(),
            candidates: 10 + i as u64,
            ..PlanStats::default()
        },
        stable: i.is_multiple_of(2),
    }
}

/// A throw aimed at distance `r` along the x axis.
fn throw_at(i: usize, r: f64) -> StoredThrow {
    StoredThrow {
        target: [r, 0.0],
        ..throw(i)
    }
}

fn trial(index: usize) -> StoredTrial {
    StoredTrial {
        index,
        backend: "sim".into(),
        seed: u64::MAX - index as u64,
        drag: "on".into(),
        target: [1.8, 0.1],
        landing: [1.75, -0.02],
        error_m: 0.0539,
        success: index.is_multiple_of(2),
        steps: 210 + index,
        params: (0..193).map(|i| i as f64 * 0.5 - 1.0 / 3.0).collect(),
        candidates_drawn: index + 1,
        candidates_refused: index,
        predicted: (index == 1).then_some([1.79, 0.01]),
    }
}

fn model(name: &str) -> ModelRecord {
    ModelRecord {
        name: name.into(),
        created_at: String::new(),
        dataset: "d".into(),
        seed: 1,
        config: json!({"latent": 8, "preset": "small"}),
        normalization: json!({"mean": [0.5, 0.25]}),
        metrics: None,
        status: String::new(),
        dir: format!("models/{name}"),
    }
}

fn flow(model: &str, trials: &str, seed: u64) -> FlowRecord {
    FlowRecord {
        model: model.into(),
        trials: trials.into(),
        seed,
        config: json!({"layers": 4}),
        normalization: json!({"latent": [0.0, 1.0]}),
        metrics: None,
        status: String::new(),
    }
}

fn epoch(epoch: usize, train_loss: f64, val_loss: Option<f64>) -> EpochRow {
    EpochRow {
        epoch,
        train_loss,
        val_loss,
        seconds: 0.125,
    }
}

fn plan_job(n: usize) -> JobSpec {
    serde_json::from_value(json!({"kind": "plan", "params": {"dataset": "d", "n": n}}))
        .expect("a plan job")
}

fn throw_trial(method: Method, backend: Backend, seed: u64) -> NewThrowTrial {
    NewThrowTrial {
        method,
        backend,
        drag: Drag::On,
        seed,
        model: (method == Method::Dammp).then(|| "m".to_string()),
        target: [1.8, 0.6],
        landing: [1.75, 0.61],
        error_m: 0.051,
        success: false,
        candidates_refused: 2,
        attempts: vec![Attempt {
            aim: [1.8, 0.6],
            landing: [1.75, 0.61],
            error_m: 0.051,
            backend_seed: seed,
            ..Attempt::default()
        }],
        detail: TrialDetail {
            flight_path: vec![[0.0, 0.0, 1.0], [0.5, 0.1, 0.75]],
            refusals: vec!["too close to the table".into()],
            ..TrialDetail::default()
        },
        made_by: (backend == Backend::Sim).then(|| "ann".to_string()),
    }
}

/// Whether `s` is a UTC time as both stores write it: `2026-01-02T03:04:05Z`, or with
/// milliseconds `2026-01-02T03:04:05.678Z`.
fn is_stamp(s: &str, millis: bool) -> bool {
    let shape = if millis {
        "dddd-dd-ddTdd:dd:dd.dddZ"
    } else {
        "dddd-dd-ddTdd:dd:ddZ"
    };
    s.len() == shape.len()
        && s.chars().zip(shape.chars()).all(|(c, k)| match k {
            'd' => c.is_ascii_digit(),
            _ => c == k,
        })
}

fn indices(throws: &[StoredThrow]) -> Vec<usize> {
    throws.iter().map(|t| t.index).collect()
}

// ---------------------------------------------------------------------------------
// The checks.

fn a_store_reports_its_health_and_a_second_handle_sees_its_rows(
    store: &mut dyn Storage,
    db: &Fresh,
) {
    assert!(!store.read_only());
    store.quick_check().unwrap();
    assert!(store.reusable());
    let location = store.location();
    match db {
        Fresh::Sqlite(_) => assert!(location.ends_with(dammp_store::DB_FILE), "{location}"),
        Fresh::Postgres { url, name, .. } => {
            assert!(location.ends_with(name.as_str()), "{location}");
            if let Some(password) = password_of(url) {
                assert!(!location.contains(password), "{location}");
                assert!(location.contains(":***@"), "{location}");
            }
        }
    }
    store
        .create_or_resume_dataset("d", &json!({"n": 3}), 3)
        .unwrap();
    let again = db.open();
    assert_eq!(again.datasets().unwrap().len(), 1);
    assert_eq!(again.dataset("d").unwrap().target_count, 3);
    assert!(again.reusable());
}

/// The password of a `postgres://user:password@host/db` URL.
fn password_of(url: &str) -> Option<&str> {
    let rest = url.split_once("://")?.1;
    let authority = rest.split('/').next()?;
    let user_part = authority.rsplit_once('@')?.0;
    user_part.split_once(':').map(|(_, p)| p)
}

fn datasets_round_trip_resume_and_refuse_other_settings(store: &mut dyn Storage, db: &Fresh) {
    let settings = json!({"seed": 1, "r_min": 1.0, "r_max": 2.5});
    let info = store.create_or_resume_dataset("a", &settings, 3).unwrap();
    assert_eq!(
        (info.name.as_str(), info.target_count, info.stored),
        ("a", 3, 0)
    );
    assert_eq!(info.settings, settings);
    assert!(is_stamp(&info.created_at, false), "{}", info.created_at);

    store.insert_throws("a", &[throw(0), throw(2)]).unwrap();
    assert_eq!(store.stored_indices("a").unwrap(), HashSet::from([0, 2]));
    assert_eq!(store.throw("a", 2).unwrap(), throw(2));
    assert_eq!(store.throw("a", 0).unwrap(), throw(0));
    assert!(matches!(
        store.throw("a", 1),
        Err(StoreError::UnknownThrow { index: 1, .. })
    ));
    assert!(matches!(
        store.throw("zz", 0),
        Err(StoreError::UnknownDataset(_))
    ));

    // An index stored again keeps its first row; the rest of the batch is stored.
    let mut again = throw(2);
    again.steps = 999;
    again.params[0] = -1.0;
    store.insert_throws("a", &[throw(1), again]).unwrap();
    assert_eq!(store.dataset("a").unwrap().stored, 3);
    assert_eq!(store.throw("a", 2).unwrap(), throw(2));
    assert_eq!(store.throw("a", 1).unwrap(), throw(1));
    // Throws of a dataset that does not exist are refused, and a refused batch leaves
    // nothing behind.
    assert!(store.insert_throws("zz", &[throw(0)]).is_err());
    assert!(store.stored_indices("zz").unwrap().is_empty());
    assert_eq!(store.dataset("a").unwrap().stored, 3);

    // Pages in index order.
    assert_eq!(indices(&store.throws("a", 0, 10).unwrap()), vec![0, 1, 2]);
    assert_eq!(store.throws("a", 2, 10).unwrap(), vec![throw(2)]);
    assert_eq!(indices(&store.throws("a", 1, 1).unwrap()), vec![1]);
    assert_eq!(store.throws("a", 0, usize::MAX).unwrap().len(), 3);
    assert!(store.throws("a", 5, 10).unwrap().is_empty());
    assert!(matches!(
        store.throws("zz", 0, 10),
        Err(StoreError::UnknownDataset(_))
    ));

    // The summary adds up rejections, lengths and throughput.
    store.record_dataset_run("a", 2, 4.0, 2).unwrap();
    store.record_dataset_run("a", 1, 4.0, 1).unwrap();
    let s = store.dataset_summary("a").unwrap();
    assert_eq!(s.accepted, 3);
    assert_eq!(s.info.stored, 3);
    assert_eq!(s.rejected["ik"], 6);
    assert_eq!(s.rejected["collision"], 3);
    assert_eq!(s.throws_per_s, Some(3.0 / 8.0));
    assert_eq!((s.steps_min, s.steps_max), (Some(200), Some(202)));
    assert_eq!(s.steps_mean, Some(201.0));

    // A resume under the same settings keeps the rows and takes the new target count;
    // other settings are refused and change nothing.
    let resumed = store.create_or_resume_dataset("a", &settings, 5).unwrap();
    assert_eq!((resumed.target_count, resumed.stored), (5, 3));
    assert_eq!(resumed.created_at, info.created_at);
    assert!(matches!(
        store.create_or_resume_dataset("a", &json!({"seed": 2}), 3),
        Err(StoreError::SettingsMismatch { .. })
    ));
    assert_eq!(store.dataset("a").unwrap().target_count, 5);

    // Datasets list by name, in byte order (upper case first).
    store.create_or_resume_dataset("c", &json!({}), 1).unwrap();
    store.create_or_resume_dataset("B", &json!({}), 1).unwrap();
    let names: Vec<String> = store
        .datasets()
        .unwrap()
        .into_iter()
        .map(|d| d.name)
        .collect();
    assert_eq!(names, vec!["B", "a", "c"]);
    let empty = store.dataset_summary("c").unwrap();
    assert_eq!(empty.accepted, 0);
    assert!(empty.rejected.is_empty());
    assert_eq!(empty.throws_per_s, None);
    assert_eq!(
        (empty.steps_min, empty.steps_mean, empty.steps_max),
        (None, None, None)
    );
    assert!(matches!(
        store.dataset("zz"),
        Err(StoreError::UnknownDataset(_))
    ));
    assert!(matches!(
        store.dataset_summary("zz"),
        Err(StoreError::UnknownDataset(_))
    ));

    // Another handle reads the same rows.
    let other = db.open();
    assert_eq!(
        other.throws("a", 0, 10).unwrap(),
        vec![throw(0), throw(1), throw(2)]
    );
}

fn throw_pages_filter_by_target_distance(store: &mut dyn Storage, _db: &Fresh) {
    store.create_or_resume_dataset("p", &json!({}), 5).unwrap();
    let distances = [1.0, 1.5, 2.0, 2.5, 3.0];
    // Stored out of order: pages come back by index all the same.
    let rows: Vec<StoredThrow> = [4, 0, 3, 1, 2]
        .iter()
        .map(|&i| throw_at(i, distances[i]))
        .collect();
    store.insert_throws("p", &rows).unwrap();

    let (total, page) = store.throw_page("p", 0, 10, Some(1.5), Some(2.5)).unwrap();
    assert_eq!(total, 3);
    assert_eq!(
        page.iter().map(|t| t.index).collect::<Vec<_>>(),
        vec![1, 2, 3]
    );
    assert_eq!(page[0].target, [1.5, 0.0]);
    assert_eq!(page[0].r, 1.5);
    assert_eq!(page[0].steps, 201);
    assert_eq!(
        page.iter().map(|t| t.stable).collect::<Vec<_>>(),
        vec![false, true, false]
    );

    let (total, page) = store.throw_page("p", 1, 1, Some(1.5), Some(2.5)).unwrap();
    assert_eq!((total, page.len(), page[0].index), (3, 1, 2));
    let (total, page) = store.throw_page("p", 0, 10, None, None).unwrap();
    assert_eq!((total, page.len()), (5, 5));
    let (total, page) = store.throw_page("p", 0, 10, Some(2.1), None).unwrap();
    assert_eq!(
        (total, page.iter().map(|t| t.index).collect::<Vec<_>>()),
        (2, vec![3, 4])
    );
    let (total, page) = store.throw_page("p", 0, 10, None, Some(1.2)).unwrap();
    assert_eq!(
        (total, page.iter().map(|t| t.index).collect::<Vec<_>>()),
        (1, vec![0])
    );
    let (total, page) = store.throw_page("p", 9, 10, None, None).unwrap();
    assert_eq!((total, page.len()), (5, 0));
    assert!(matches!(
        store.throw_page("zz", 0, 10, None, None),
        Err(StoreError::UnknownDataset(_))
    ));

    let all = store.all_params("p").unwrap();
    assert_eq!(
        all.iter().map(|r| r.0).collect::<Vec<_>>(),
        vec![0, 1, 2, 3, 4]
    );
    assert_eq!(all[3].1, [2.5, 0.0]);
    assert_eq!(all[3].2, throw(3).params);
    assert!(matches!(
        store.all_params("zz"),
        Err(StoreError::UnknownDataset(_))
    ));
}

fn trial_sets_keep_their_trials_and_gaps(store: &mut dyn Storage, _db: &Fresh) {
    let settings = json!({"backend": "sim", "n": 4});
    let info = store.create_or_resume_trials("t", &settings, 4).unwrap();
    assert_eq!((info.target_count, info.stored), (4, 0));
    assert!(is_stamp(&info.created_at, false), "{}", info.created_at);
    store.insert_trials("t", &[trial(0), trial(1)]).unwrap();
    assert_eq!(
        store.trials("t").unwrap().unwrap(),
        vec![trial(0), trial(1)]
    );
    assert_eq!(store.trial_indices("t").unwrap(), HashSet::from([0, 1]));
    assert!(store.trials("missing").unwrap().is_none());
    assert!(store.trial_set("missing").unwrap().is_none());
    assert!(store.trial_indices("missing").unwrap().is_empty());

    // An index stored again keeps its first trial; a set that does not exist takes
    // no trials.
    let mut again = trial(1);
    again.landing = [0.0, 0.0];
    again.predicted = None;
    store.insert_trials("t", &[trial(2), again]).unwrap();
    assert_eq!(store.trial_indices("t").unwrap(), HashSet::from([0, 1, 2]));
    assert_eq!(store.trials("t").unwrap().unwrap()[1], trial(1));
    assert!(store.insert_trials("missing", &[trial(0)]).is_err());

    // Resume: same settings take the new target count, others are refused.
    assert!(matches!(
        store.create_or_resume_trials("t", &json!({"backend": "reality"}), 4),
        Err(StoreError::SettingsMismatch { .. })
    ));
    let resumed = store.create_or_resume_trials("t", &settings, 6).unwrap();
    assert_eq!((resumed.target_count, resumed.stored), (6, 3));
    assert_eq!(resumed.created_at, info.created_at);
    store.insert_trials("t", &[trial(3), trial(2)]).unwrap();
    assert_eq!(
        store.trials("t").unwrap().unwrap(),
        (0..4).map(trial).collect::<Vec<_>>()
    );

    // Gaps: attempts without a throw, by index; recording one again replaces its
    // reason.
    store.record_trial_gap("t", 5, "no plan").unwrap();
    store.record_trial_gap("t", 4, "unsafe").unwrap();
    store
        .record_trial_gap("t", 5, "every candidate refused")
        .unwrap();
    assert_eq!(
        store.trial_gaps("t").unwrap(),
        vec![
            (4, "unsafe".to_string()),
            (5, "every candidate refused".to_string())
        ]
    );
    assert!(store.trial_gaps("missing").unwrap().is_empty());
    assert!(store.record_trial_gap("missing", 0, "no plan").is_err());

    // Prefixes match case-sensitively; names come in byte order.
    for name in ["t2", "u", "T"] {
        store.create_or_resume_trials(name, &json!({}), 1).unwrap();
    }
    assert_eq!(store.trial_sets_with_prefix("t").unwrap(), vec!["t", "t2"]);
    assert_eq!(
        store.trial_sets_with_prefix("").unwrap(),
        vec!["T", "t", "t2", "u"]
    );
    assert!(store.trial_sets_with_prefix("v").unwrap().is_empty());

    // Deleting a set takes its trials and gaps with it, and only its own.
    store.insert_trials("t2", &[trial(0)]).unwrap();
    store.record_trial_gap("t2", 1, "no plan").unwrap();
    store.delete_trial_set("t").unwrap();
    store.delete_trial_set("missing").unwrap();
    assert!(store.trial_set("t").unwrap().is_none());
    assert!(store.trials("t").unwrap().is_none());
    assert!(store.trial_gaps("t").unwrap().is_empty());
    // A set created again under the old name starts empty.
    store.create_or_resume_trials("t", &settings, 4).unwrap();
    assert!(store.trials("t").unwrap().unwrap().is_empty());
    assert!(store.trial_gaps("t").unwrap().is_empty());
    assert_eq!(store.trials("t2").unwrap().unwrap(), vec![trial(0)]);
    assert_eq!(store.trial_gaps("t2").unwrap().len(), 1);
}

fn models_flows_and_loss_curves_resume_and_replace(store: &mut dyn Storage, _db: &Fresh) {
    let stored = store.create_or_resume_model(&model("m")).unwrap();
    assert_eq!(stored.status, "training");
    assert_eq!(stored.metrics, None);
    assert_eq!(
        (stored.dataset.as_str(), stored.seed, stored.dir.as_str()),
        ("d", 1, "models/m")
    );
    assert_eq!(stored.config, model("m").config);
    assert!(is_stamp(&stored.created_at, false), "{}", stored.created_at);
    assert!(store.model("missing").unwrap().is_none());

    // A resume returns the stored record; another dataset, seed or configuration is
    // refused (the normalization is not compared).
    let mut renormalized = model("m");
    renormalized.normalization = json!({"mean": [9.0]});
    assert_eq!(store.create_or_resume_model(&renormalized).unwrap(), stored);
    for change in [
        ModelRecord {
            seed: 2,
            ..model("m")
        },
        ModelRecord {
            dataset: "other".into(),
            ..model("m")
        },
        ModelRecord {
            config: json!({"latent": 16}),
            ..model("m")
        },
    ] {
        assert!(matches!(
            store.create_or_resume_model(&change),
            Err(StoreError::SettingsMismatch { .. })
        ));
    }

    let metrics = AutoencoderMetrics {
        epochs: 7,
        best_epoch: 5,
        best_val_loss: Some(0.25),
        stopped_early: true,
        seconds_this_run: 1.5,
        ..AutoencoderMetrics::default()
    };
    store.finish_model("m", &metrics).unwrap();
    let ready = store.model("m").unwrap().unwrap();
    assert_eq!(ready.status, "ready");
    assert_eq!(ready.metrics, Some(metrics));

    // A flow: new, resumed as is, finished, adapted, then replaced by another.
    let (f, resumed) = store.create_or_resume_flow(&flow("m", "t", 2)).unwrap();
    assert!(!resumed);
    assert_eq!(
        (f.status.as_str(), f.trials.as_str(), f.seed),
        ("training", "t", 2)
    );
    assert_eq!(f.metrics, None);
    assert!(store.flow("missing").unwrap().is_none());
    assert!(store
        .create_or_resume_flow(&flow("missing", "t", 2))
        .is_err());
    assert_eq!(store.newest_model_with_flow().unwrap(), None);

    store
        .record_epochs("m", "flow", &[epoch(1, 2.0, None), epoch(2, 1.0, None)])
        .unwrap();
    store
        .record_epochs(
            "m",
            "autoencoder",
            &[epoch(1, 1.0, Some(1.5)), epoch(2, 0.5, None)],
        )
        .unwrap();
    // Epochs replayed after a resume replace the stored ones.
    store
        .record_epochs(
            "m",
            "autoencoder",
            &[epoch(2, 0.25, Some(0.3)), epoch(3, 0.125, Some(0.2))],
        )
        .unwrap();
    assert_eq!(
        store.loss_curve("m", "autoencoder").unwrap(),
        vec![
            epoch(1, 1.0, Some(1.5)),
            epoch(2, 0.25, Some(0.3)),
            epoch(3, 0.125, Some(0.2))
        ]
    );
    assert!(store.loss_curve("m", "other").unwrap().is_empty());
    assert!(store.loss_curve("missing", "flow").unwrap().is_empty());
    assert!(store
        .record_epochs("missing", "flow", &[epoch(1, 1.0, None)])
        .is_err());

    let (again, resumed) = store.create_or_resume_flow(&flow("m", "t", 2)).unwrap();
    assert!(resumed);
    assert_eq!(again, f);
    assert_eq!(store.loss_curve("m", "flow").unwrap().len(), 2);

    let flow_metrics = FlowMetrics {
        epochs: 2,
        final_loss_mean_last_50: Some(1.5),
        trials: 40,
        ..FlowMetrics::default()
    };
    store.finish_flow("m", &flow_metrics).unwrap();
    let done = store.flow("m").unwrap().unwrap();
    assert_eq!(done.status, "ready");
    assert_eq!(done.metrics, Some(flow_metrics.clone()));
    assert_eq!(
        store.newest_model_with_flow().unwrap().as_deref(),
        Some("m")
    );

    let adapted = FlowMetrics {
        trials: 60,
        ..flow_metrics
    };
    assert!(store.update_flow("m", "t+new", &adapted).unwrap());
    assert!(!store.update_flow("missing", "t", &adapted).unwrap());
    let done = store.flow("m").unwrap().unwrap();
    assert_eq!(
        (done.trials.as_str(), done.status.as_str()),
        ("t+new", "ready")
    );
    assert_eq!(done.metrics, Some(adapted));

    // Other trials, seed or configuration replace the flow and its loss curve (the
    // autoencoder's curve stays).
    let (replaced, resumed) = store.create_or_resume_flow(&flow("m", "t", 3)).unwrap();
    assert!(!resumed);
    assert_eq!((replaced.status.as_str(), replaced.seed), ("training", 3));
    assert_eq!(replaced.metrics, None);
    assert!(store.loss_curve("m", "flow").unwrap().is_empty());
    assert_eq!(store.loss_curve("m", "autoencoder").unwrap().len(), 3);
    assert_eq!(store.newest_model_with_flow().unwrap(), None);

    // The newest model with a ready flow; names newest first (by name within one
    // second).
    store.create_or_resume_model(&model("m2")).unwrap();
    store.create_or_resume_flow(&flow("m2", "t", 1)).unwrap();
    store.finish_flow("m2", &FlowMetrics::default()).unwrap();
    store.finish_flow("m", &FlowMetrics::default()).unwrap();
    assert_eq!(
        store.newest_model_with_flow().unwrap().as_deref(),
        Some("m2")
    );
    store.create_or_resume_model(&model("a")).unwrap();
    let names = store.model_names().unwrap();
    assert_eq!(
        names.iter().cloned().collect::<HashSet<_>>(),
        HashSet::from(["m".to_string(), "m2".to_string(), "a".to_string()])
    );
    let keys: Vec<(String, String)> = names
        .iter()
        .map(|n| (store.model(n).unwrap().unwrap().created_at, n.clone()))
        .collect();
    let mut expected = keys.clone();
    expected.sort_by(|a, b| b.0.cmp(&a.0).then(a.1.cmp(&b.1)));
    assert_eq!(keys, expected);
}

fn copies_are_independent_and_deletes_cascade(store: &mut dyn Storage, _db: &Fresh) {
    store.create_or_resume_model(&model("m")).unwrap();
    store
        .finish_model(
            "m",
            &AutoencoderMetrics {
                epochs: 3,
                ..AutoencoderMetrics::default()
            },
        )
        .unwrap();
    store.create_or_resume_flow(&flow("m", "t", 2)).unwrap();
    store
        .record_epochs("m", "autoencoder", &[epoch(1, 1.0, None)])
        .unwrap();
    store
        .put_latent_projection("m", "d", &json!({"x": [0.5], "y": [0.25]}))
        .unwrap();

    // A copy has everything but the name and directory of the original, and none of
    // its flow, curves or projections.
    let copy = store.copy_model("m", "m2", "models/m2").unwrap();
    let orig = store.model("m").unwrap().unwrap();
    assert_eq!((copy.name.as_str(), copy.dir.as_str()), ("m2", "models/m2"));
    assert_eq!(
        (
            &copy.dataset,
            copy.seed,
            &copy.config,
            &copy.normalization,
            &copy.metrics,
            &copy.status
        ),
        (
            &orig.dataset,
            orig.seed,
            &orig.config,
            &orig.normalization,
            &orig.metrics,
            &orig.status
        )
    );
    assert_eq!(copy.status, "ready");
    assert!(is_stamp(&copy.created_at, false), "{}", copy.created_at);
    assert!(store.flow("m2").unwrap().is_none());
    assert!(store.loss_curve("m2", "autoencoder").unwrap().is_empty());
    assert!(store.latent_projection("m2", "d").unwrap().is_none());
    assert!(matches!(
        store.copy_model("missing", "m3", "models/m3"),
        Err(StoreError::Corrupt(_))
    ));
    assert!(store.model("m3").unwrap().is_none());
    assert!(
        store.copy_model("m", "m2", "models/m2").is_err(),
        "name taken"
    );

    // Deleting a model takes its flow, curves and projections; the copy stays.
    assert!(store.delete_model("m").unwrap());
    assert!(!store.delete_model("m").unwrap());
    assert!(store.model("m").unwrap().is_none());
    assert!(store.flow("m").unwrap().is_none());
    assert!(store.latent_projection("m", "d").unwrap().is_none());
    assert!(store.model("m2").unwrap().is_some());
    assert!(!store.model_names().unwrap().contains(&"m".to_string()));
    // A model registered again under the name starts with nothing of the old one's.
    store.create_or_resume_model(&model("m")).unwrap();
    assert!(store.flow("m").unwrap().is_none());
    assert!(store.loss_curve("m", "autoencoder").unwrap().is_empty());
    assert!(store.latent_projection("m", "d").unwrap().is_none());
    assert_eq!(store.model("m").unwrap().unwrap().status, "training");
}

fn latent_projections_are_stored_and_replaced(store: &mut dyn Storage, _db: &Fresh) {
    store.create_or_resume_model(&model("m")).unwrap();
    assert!(store.latent_projection("m", "d").unwrap().is_none());
    let first = json!({"x": [0.1, 0.2, -3.5], "y": [1e-7, 2.0, 1.0 / 3.0], "axes": "pca"});
    store.put_latent_projection("m", "d", &first).unwrap();
    assert_eq!(store.latent_projection("m", "d").unwrap(), Some(first));
    let second = json!({"x": [1.0], "y": [2.0]});
    store.put_latent_projection("m", "d", &second).unwrap();
    store
        .put_latent_projection("m", "d2", &json!({"x": [], "y": []}))
        .unwrap();
    assert_eq!(store.latent_projection("m", "d").unwrap(), Some(second));
    assert_eq!(
        store.latent_projection("m", "d2").unwrap(),
        Some(json!({"x": [], "y": []}))
    );
    assert!(store.latent_projection("other", "d").unwrap().is_none());
    // A projection belongs to a model that exists.
    assert!(store
        .put_latent_projection("missing", "d", &json!({}))
        .is_err());
}

fn jobs_go_through_their_lifecycle_and_are_interrupted(store: &mut dyn Storage, _db: &Fresh) {
    let job = store.insert_job(&plan_job(5), "ann", true).unwrap();
    assert_eq!(job.status, JobStatus::Queued);
    assert_eq!(job.spec, plan_job(5));
    assert_eq!(job.owner.as_deref(), Some("ann"));
    assert!(job.heavy);
    assert!(is_stamp(&job.created_at, true), "{}", job.created_at);
    assert_eq!(
        (&job.started_at, &job.finished_at, &job.error),
        (&None, &None, &None)
    );
    assert_eq!(job.progress, JobProgress::default());
    assert!(job.losses.is_empty());
    assert!(job.result.is_none());
    let other = store.insert_job(&plan_job(9), "bob", false).unwrap();
    assert!(other.id > job.id);
    assert!(!other.heavy);
    assert_eq!(store.job(job.id).unwrap().unwrap(), job);
    assert!(store.job(other.id + 1000).unwrap().is_none());

    let active: Vec<i64> = store.active_jobs().unwrap().iter().map(|j| j.id).collect();
    assert_eq!(active, vec![job.id, other.id]);
    let newest: Vec<i64> = store.jobs(10).unwrap().iter().map(|j| j.id).collect();
    assert_eq!(newest, vec![other.id, job.id]);
    assert_eq!(store.jobs(1).unwrap()[0].id, other.id);
    assert_eq!(store.jobs(usize::MAX).unwrap().len(), 2);

    store
        .set_job_status(job.id, JobStatus::Running, None)
        .unwrap();
    let progress = JobProgress {
        stage: Some("plan".into()),
        done: 2,
        total: Some(5),
        fraction: 0.4,
        ..JobProgress::default()
    };
    let losses = [LossPoint {
        stage: Some("autoencoder".into()),
        epoch: 1,
        train_loss: 0.5,
        val_loss: Some(0.75),
    }];
    store.set_job_progress(job.id, &progress, &losses).unwrap();
    let running = store.job(job.id).unwrap().unwrap();
    assert_eq!(running.status, JobStatus::Running);
    assert!(is_stamp(running.started_at.as_deref().unwrap(), true));
    assert_eq!(running.finished_at, None);
    assert_eq!(running.progress, progress);
    assert_eq!(running.losses, losses.to_vec());

    // A final status stamps the finish and keeps the error; queued again clears both.
    store
        .set_job_status(other.id, JobStatus::Failed, Some("boom"))
        .unwrap();
    let failed = store.job(other.id).unwrap().unwrap();
    assert_eq!(failed.status, JobStatus::Failed);
    assert_eq!(failed.error.as_deref(), Some("boom"));
    assert!(is_stamp(failed.finished_at.as_deref().unwrap(), true));
    assert_eq!(store.active_jobs().unwrap().len(), 1);
    store
        .set_job_status(other.id, JobStatus::Queued, None)
        .unwrap();
    let requeued = store.job(other.id).unwrap().unwrap();
    assert_eq!(
        (requeued.status, &requeued.error, &requeued.finished_at),
        (JobStatus::Queued, &None, &None)
    );

    let result = vec![StageOutput::TrainAe(AutoencoderTrained {
        model: "m".into(),
        status: "ready".into(),
        metrics: AutoencoderMetrics {
            epochs: 4,
            ..AutoencoderMetrics::default()
        },
    })];
    store.set_job_result(job.id, &result).unwrap();
    assert_eq!(store.job(job.id).unwrap().unwrap().result, Some(result));

    // A server start marks what was queued or running as interrupted.
    assert_eq!(store.interrupt_unfinished_jobs().unwrap(), 2);
    for id in [job.id, other.id] {
        let j = store.job(id).unwrap().unwrap();
        assert_eq!(j.status, JobStatus::Interrupted);
        assert!(is_stamp(j.finished_at.as_deref().unwrap(), true));
    }
    assert!(store.active_jobs().unwrap().is_empty());
    assert_eq!(store.interrupt_unfinished_jobs().unwrap(), 0);
    assert_eq!(store.jobs(10).unwrap().len(), 2);
}

fn throw_trials_filter_page_and_take_a_measured_landing(store: &mut dyn Storage, _db: &Fresh) {
    let a = store
        .insert_throw_trial(&throw_trial(Method::Planning, Backend::Sim, 3))
        .unwrap();
    let b = store
        .insert_throw_trial(&throw_trial(Method::Dammp, Backend::Sim, u64::MAX))
        .unwrap();
    let c = store
        .insert_throw_trial(&throw_trial(Method::Dammp, Backend::Reality, 5))
        .unwrap();
    assert!(a < b && b < c);

    let (total, all) = store
        .throw_trials(&ThrowTrialFilter::default(), 0, 10)
        .unwrap();
    assert_eq!(total, 3);
    assert_eq!(all.iter().map(|t| t.id).collect::<Vec<_>>(), vec![c, b, a]);
    let dammp = ThrowTrialFilter {
        method: Some(Method::Dammp),
        backend: None,
    };
    let (n, page) = store.throw_trials(&dammp, 1, 1).unwrap();
    assert_eq!((n, page.len(), page[0].id), (2, 1, b));
    let sim = ThrowTrialFilter {
        method: None,
        backend: Some(Backend::Sim),
    };
    let (n, page) = store.throw_trials(&sim, 0, 10).unwrap();
    assert_eq!(
        (n, page.iter().map(|t| t.id).collect::<Vec<_>>()),
        (2, vec![b, a])
    );
    let both = ThrowTrialFilter {
        method: Some(Method::Dammp),
        backend: Some(Backend::Reality),
    };
    let (n, page) = store.throw_trials(&both, 0, 10).unwrap();
    assert_eq!(
        (n, page.iter().map(|t| t.id).collect::<Vec<_>>()),
        (1, vec![c])
    );
    let none = ThrowTrialFilter {
        method: Some(Method::Residual),
        backend: None,
    };
    assert_eq!(store.throw_trials(&none, 0, 10).unwrap(), (0, vec![]));
    let (n, page) = store
        .throw_trials(&ThrowTrialFilter::default(), 5, usize::MAX)
        .unwrap();
    assert_eq!((n, page.len()), (3, 0));

    // The summary and the detail read back as stored.
    let (rec, detail) = store.throw_trial(b).unwrap().unwrap();
    let sent = throw_trial(Method::Dammp, Backend::Sim, u64::MAX);
    assert_eq!(rec.id, b);
    assert!(is_stamp(&rec.created_at, true), "{}", rec.created_at);
    assert_eq!(
        (rec.method, rec.backend, rec.drag, rec.seed),
        (Method::Dammp, Backend::Sim, Drag::On, u64::MAX)
    );
    assert_eq!(rec.model.as_deref(), Some("m"));
    assert_eq!((rec.target, rec.landing), (sent.target, sent.landing));
    assert_eq!(rec.r, f64::hypot(1.8, 0.6));
    assert_eq!((rec.error_m, rec.success), (0.051, false));
    assert_eq!(rec.candidates_refused, 2);
    assert_eq!(rec.attempts, sent.attempts);
    assert_eq!(rec.made_by.as_deref(), Some("ann"));
    assert_eq!(rec.measured_landing, None);
    assert_eq!(detail, sent.detail);
    let (rec_c, _) = store.throw_trial(c).unwrap().unwrap();
    assert_eq!((rec_c.model.as_deref(), rec_c.made_by), (Some("m"), None));
    assert_eq!(store.throw_trial(a).unwrap().unwrap().0.model, None);

    assert!(store.set_measured_landing(a, [1.7, 0.02], None).unwrap());
    assert!(!store
        .set_measured_landing(c + 1000, [1.7, 0.02], None)
        .unwrap());
    let rec_a = store.throw_trial(a).unwrap().unwrap().0;
    assert_eq!(
        (rec_a.measured_landing, rec_a.measured_sigma_m),
        (Some([1.7, 0.02]), None)
    );
    // A camera's detection brings its uncertainty; a later typed-in landing clears it.
    assert!(store
        .set_measured_landing(a, [1.71, 0.03], Some(0.004))
        .unwrap());
    let rec_a = store.throw_trial(a).unwrap().unwrap().0;
    assert_eq!(
        (rec_a.measured_landing, rec_a.measured_sigma_m),
        (Some([1.71, 0.03]), Some(0.004))
    );
    assert!(store.set_measured_landing(a, [1.7, 0.02], None).unwrap());
    assert_eq!(
        store.throw_trial(a).unwrap().unwrap().0.measured_sigma_m,
        None
    );
    assert!(store.delete_throw_trial(c).unwrap());
    assert!(!store.delete_throw_trial(c).unwrap());
    assert!(store.throw_trial(c).unwrap().is_none());
    let (total, all) = store
        .throw_trials(&ThrowTrialFilter::default(), 0, 10)
        .unwrap();
    assert_eq!(
        (total, all.iter().map(|t| t.id).collect::<Vec<_>>()),
        (2, vec![b, a])
    );
    // Ids are not reused after a delete.
    let d = store
        .insert_throw_trial(&throw_trial(Method::Residual, Backend::Kinematic, 1))
        .unwrap();
    assert!(d > c);
}

/// Four writers, each with its own handle, store overlapping ranges of one dataset's
/// throws in batches that partly overlap each other's (as shards of one generator run
/// again do). Every batch succeeds, and the dataset ends with the union of the
/// ranges: every throw once, as written.
fn overlapping_concurrent_throw_batches_store_their_union_once(
    store: &mut dyn Storage,
    db: &Fresh,
) {
    const WRITERS: usize = 4;
    const SPAN: usize = 60;
    const STEP: usize = 25;
    const BATCH: usize = 10;
    store
        .create_or_resume_dataset("shared", &json!({"n": 135}), 135)
        .unwrap();
    let start = Barrier::new(WRITERS);
    std::thread::scope(|s| {
        for w in 0..WRITERS {
            let start = &start;
            s.spawn(move || {
                let mut mine = db.open();
                let range: Vec<StoredThrow> = (w * STEP..w * STEP + SPAN).map(throw).collect();
                start.wait();
                for batch in range.chunks(BATCH) {
                    mine.insert_throws("shared", batch)
                        .unwrap_or_else(|e| panic!("writer {w}: {e}"));
                }
                assert!(mine.reusable());
            });
        }
    });
    let union: HashSet<usize> = (0..(WRITERS - 1) * STEP + SPAN).collect();
    assert_eq!(store.stored_indices("shared").unwrap(), union);
    assert_eq!(store.dataset("shared").unwrap().stored, union.len());
    let all = store.throws("shared", 0, usize::MAX).unwrap();
    assert_eq!(all, (0..union.len()).map(throw).collect::<Vec<_>>());
}

// ---------------------------------------------------------------------------------
// PostgreSQL only.

/// Four processes' worth of connections opening one new database at once: every one
/// connects, the schema is created exactly once, and each handle works.
#[test]
fn concurrent_connects_to_a_new_postgres_database_migrate_once() {
    let Some(db) = Fresh::postgres() else {
        return;
    };
    let Fresh::Postgres { url, .. } = &db else {
        unreachable!()
    };
    const CONNECTS: usize = 4;
    let start = Barrier::new(CONNECTS);
    let stores: Vec<PgStore> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..CONNECTS)
            .map(|_| {
                let start = &start;
                s.spawn(move || {
                    start.wait();
                    PgStore::connect(url)
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| {
                h.join()
                    .unwrap()
                    .expect("every concurrent connect succeeds")
            })
            .collect()
    });
    let mut client = postgres::Client::connect(url, postgres::NoTls).unwrap();
    let versions: Vec<i64> = client
        .query("SELECT version FROM schema_version ORDER BY version", &[])
        .unwrap()
        .iter()
        .map(|r| r.get(0))
        .collect();
    assert_eq!(
        versions,
        (1..=dammp_store::postgres::SCHEMA_VERSION).collect::<Vec<_>>()
    );
    let tables: i64 = client
        .query_one(
            "SELECT COUNT(*) FROM pg_tables WHERE schemaname = current_schema()
               AND tablename IN ('datasets', 'throws', 'jobs', 'throw_trials', 'trial_gaps')",
            &[],
        )
        .unwrap()
        .get(0);
    assert_eq!(tables, 5);
    for (i, store) in stores.iter().enumerate() {
        store.quick_check().unwrap();
        store
            .create_or_resume_trials(&format!("t{i}"), &json!({}), 1)
            .unwrap();
    }
    assert_eq!(
        stores[0].trial_sets_with_prefix("t").unwrap(),
        vec!["t0", "t1", "t2", "t3"]
    );
    // Opening it again later changes nothing.
    drop(PgStore::connect(url).unwrap());
    let rows: i64 = client
        .query_one("SELECT COUNT(*) FROM schema_version", &[])
        .unwrap()
        .get(0);
    assert_eq!(rows, dammp_store::postgres::SCHEMA_VERSION);
}

/// A database left at another schema version fails the health check, naming both.
#[test]
fn a_postgres_database_of_another_schema_version_fails_the_check() {
    let Some(db) = Fresh::postgres() else {
        return;
    };
    let store = db.open();
    store.quick_check().unwrap();
    let Fresh::Postgres { url, .. } = &db else {
        unreachable!()
    };
    let mut client = postgres::Client::connect(url, postgres::NoTls).unwrap();
    client
        .execute(
            "INSERT INTO schema_version (version) VALUES ($1)",
            &[&(dammp_store::postgres::SCHEMA_VERSION + 1)],
        )
        .unwrap();
    let err = store.quick_check().unwrap_err().to_string();
    assert!(err.contains("schema version"), "{err}");
}

/// A refused row (throws of a dataset that does not exist) is no storage fault, and
/// its message is the server's.
#[test]
fn a_postgres_error_carries_the_servers_message() {
    let Some(db) = Fresh::postgres() else {
        return;
    };
    assert!(db.is_postgres());
    let mut store = db.open();
    let err = store.insert_throws("missing", &[throw(0)]).unwrap_err();
    assert!(matches!(err, StoreError::Postgres(_)), "{err:?}");
    assert_eq!(err.fault(), None);
    let text = err.to_string();
    assert!(
        text.contains("foreign key") && text.contains("23503"),
        "{text}"
    );
    assert!(
        store.reusable(),
        "a failed batch leaves no transaction open"
    );
    store.create_or_resume_dataset("d", &json!({}), 1).unwrap();
    store.insert_throws("d", &[throw(0)]).unwrap();
}

/// A server that refuses the connection is a busy store (nothing was stored, try
/// again), and the error says what happened. Needs no server.
#[test]
fn a_refused_postgres_connection_is_a_busy_store() {
    let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let port = listener.local_addr().unwrap().port();
    drop(listener);
    let err = PgStore::connect(&format!("postgres://u:secret@127.0.0.1:{port}/db"))
        .err()
        .expect("nothing listens there");
    assert_eq!(err.fault(), Some(StorageFault::Busy), "{err:?}");
    let text = err.to_string();
    assert!(text.to_lowercase().contains("refused"), "{text}");
    assert!(!text.contains("secret"), "{text}");
}

/// A malformed URL is the caller's error, not a storage fault.
#[test]
fn a_malformed_postgres_url_is_refused_before_connecting() {
    let err = PgStore::connect("postgres://u@h:notaport/db")
        .err()
        .expect("a bad port");
    assert_eq!(err.fault(), None, "{err:?}");
}

#[test]
fn a_test_url_names_its_own_database() {
    assert_eq!(
        with_database("postgres://u:p@127.0.0.1:5432/dammp", "t1"),
        "postgres://u:p@127.0.0.1:5432/t1"
    );
    assert_eq!(
        with_database("postgresql://u:p@h/dammp?sslmode=disable", "t2"),
        "postgresql://u:p@h/t2?sslmode=disable"
    );
    assert_eq!(with_database("postgres://h", "t3"), "postgres://h/t3");
    assert_eq!(
        with_database("host=h user=u", "t4"),
        "host=h user=u dbname=t4"
    );
    assert_eq!(password_of("postgres://u:p@h/db"), Some("p"));
    assert_eq!(password_of("postgres://u@h/db"), None);
}
