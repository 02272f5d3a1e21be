//! `dammp bench store`: rows per second that N concurrent writers store into one
//! trial set of the store `--store` names (the data directory's SQLite file by
//! default, or a PostgreSQL database), each writer with its own connection, as the
//! shards of a Slurm array write. Rows are trials with a full 193-number parameter
//! vector; each writer stores every N-th row in transactions of `--batch` rows. The
//! sets are deleted at the end.

use std::time::Instant;

use clap::Args;
use serde_json::json;

use super::output::{AppError, Report};
use dammp_app::ErrorKind;
use dammp_store::{DataHome, StoredTrial};

#[derive(Debug, Args)]
pub struct BenchStoreArgs {
    /// Writer counts to time, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "1,2,4")]
    pub writers: Vec<usize>,
    /// Rows each round stores in all.
    #[arg(long, default_value_t = 2000)]
    pub rows: usize,
    /// Rows per transaction (1: as an evaluation stores its trials; 32: as planning
    /// stores its throws).
    #[arg(long, default_value_t = 1)]
    pub batch: usize,
}

fn row(i: usize) -> StoredTrial {
    StoredTrial {
        index: i,
        backend: "sim".into(),
        seed: i as u64,
        drag: "on".into(),
        target: [1.5 + (i % 100) as f64 * 0.01, 0.0],
        landing: [1.5, 0.01],
        error_m: 0.01,
        success: true,
        steps: 200,
        params: (0..193).map(|k| (k * i) as f64 * 1e-3).collect(),
        ..Default::default()
    }
}

/// One round: `writers` threads storing `rows` rows into set `name`; its wall time.
fn round(
    home: &DataHome,
    name: &str,
    writers: usize,
    args: &BenchStoreArgs,
) -> Result<f64, AppError> {
    let settings = json!({"bench": "store", "writers": writers});
    dammp_store::open(home)?.create_or_resume_trials(name, &settings, args.rows)?;
    // Connections are opened before the clock starts.
    let stores = (0..writers)
        .map(|_| dammp_store::open(home))
        .collect::<Result<Vec<_>, _>>()?;
    let start = Instant::now();
    std::thread::scope(|s| -> Result<(), AppError> {
        let handles: Vec<_> = stores
            .into_iter()
            .enumerate()
            .map(|(w, mut store)| {
                s.spawn(move || -> Result<(), AppError> {
                    let mine: Vec<StoredTrial> = (w..args.rows).step_by(writers).map(row).collect();
                    for chunk in mine.chunks(args.batch) {
                        store.insert_trials(name, chunk)?;
                    }
                    Ok(())
                })
            })
            .collect();
        for h in handles {
            h.join().expect("a writer thread")?;
        }
        Ok(())
    })?;
    let wall = start.elapsed().as_secs_f64();
    let stored = dammp_store::open(home)?.trial_indices(name)?.len();
    if stored != args.rows {
        return Err(AppError::new(
            ErrorKind::Bench,
            format!("{writers} writers stored {stored} of {} rows", args.rows),
        ));
    }
    Ok(wall)
}

pub fn run(home: &DataHome, args: BenchStoreArgs) -> Result<Report, AppError> {
    if args.rows == 0 || args.rows > 1_000_000 {
        return Err(AppError::invalid("--rows must be in 1..=1000000"));
    }
    if args.batch == 0 || args.batch > 10_000 {
        return Err(AppError::invalid("--batch must be in 1..=10000"));
    }
    if args.writers.is_empty() || args.writers.iter().any(|&w| w == 0 || w > 256) {
        return Err(AppError::invalid("--writers must list counts in 1..=256"));
    }
    let stamp = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_millis());
    let mut rows = Vec::new();
    let mut text = format!(
        "store {}: {} rows per round, {} per transaction\n{:>8} {:>9} {:>10}\n",
        home.store().shown(),
        args.rows,
        args.batch,
        "writers",
        "wall s",
        "rows/s"
    );
    for &w in &args.writers {
        let name = format!("bench-store-{stamp}-w{w}");
        let timed = round(home, &name, w, &args);
        let _ = dammp_store::open(home).map(|s| s.delete_trial_set(&name));
        let wall = timed?;
        let rate = args.rows as f64 / wall;
        text += &format!("{w:>8} {wall:>9.2} {rate:>10.0}\n");
        rows.push(json!({"writers": w, "wall_s": wall, "rows_per_s": rate}));
    }
    Ok(Report {
        json: json!({
            "store": home.store().shown(),
            "rows": args.rows,
            "batch": args.batch,
            "rounds": rows,
        }),
        text,
    })
}
