//! `dammp serve`: the HTTP server with the web app (see [`crate::api`]).
//!
//! On a data directory that has never run a job and has no trained model, the server
//! queues the quick pipeline (plan -> train-ae -> collect -> train-fm) as a visible
//! job, so DA-MMP throws become available a few minutes after the first start;
//! motion-planning throws work at once.

use dammp_store::DataHome;
use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::Arc;

use clap::Args;
use serde_json::json;

use super::output::{print_line, AppError, Report};
use crate::api::{app, AppState};
use crate::jobs::spec::PipelineParams;
use crate::jobs::{JobManager, JobSpec, Submitter};
use dammp_app::ErrorKind;
use dammp_app::ThrowService;
use dammp_store::StorageFault;

/// An on/off flag value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Switch {
    On,
    Off,
}

#[derive(Debug, Args)]
pub struct ServeArgs {
    /// Address to listen on (loopback by default; port 0 picks a free one).
    #[arg(long, default_value = "127.0.0.1:8080")]
    pub addr: SocketAddr,
    /// Bearer token required for every POST (also from DAMMP_TOKEN); its holder is the
    /// user `admin`.
    #[arg(long, env = "DAMMP_TOKEN", hide_env_values = true)]
    pub token: Option<String>,
    /// Token file of users with roles (viewer, operator, researcher, admin) and job
    /// quotas (also from DAMMP_TOKENS; `dammp add-user` writes it). Every API request
    /// but health, session and the OpenAPI document then needs a user's token.
    #[arg(long, env = "DAMMP_TOKENS")]
    pub tokens: Option<PathBuf>,
    /// CPU priority of the jobs' processes (`nice` 0-19; 0 runs them beside the server
    /// as equals).
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u8).range(0..=19))]
    pub job_nice: u8,
    /// A host name (or address) the server answers to besides loopback, as browsers
    /// send it in `Host` (repeatable; `*` answers to any host, for a proxy that checks
    /// it). Requests naming any other host are refused (DNS-rebinding guard).
    #[arg(long = "allowed-host", value_name = "NAME")]
    pub allowed_hosts: Vec<String>,
    /// Queue the quick pipeline on a fresh data directory.
    #[arg(long, value_enum, default_value = "on")]
    pub bootstrap: Switch,
    /// Jobs that run at once (each uses every core).
    #[arg(long, default_value_t = 1)]
    pub workers: usize,
    /// Directory of the web bundle (default: `web` in the assets directory).
    #[arg(long)]
    pub web_dir: Option<PathBuf>,
}

fn bootstrap(jobs: &Arc<JobManager>, data: &DataHome) -> Result<(), AppError> {
    let store = dammp_store::open(data)?;
    let trained = store
        .newest_model_with_flow()
        .map_err(|e| AppError::from_source(ErrorKind::Store, e))?
        .is_some();
    let ran_before = jobs
        .has_any()
        .map_err(|e| AppError::from_source(ErrorKind::Store, e))?;
    if !trained && !ran_before {
        let job = jobs
            .submit(
                JobSpec::Pipeline(PipelineParams::default()),
                &Submitter::server(),
            )
            .map_err(|e| AppError::from_source(ErrorKind::Jobs, e))?;
        tracing::info!(
            job = job.id,
            "fresh data directory: queued the quick pipeline"
        );
    }
    Ok(())
}

pub fn run(data: &DataHome, as_json: bool, args: ServeArgs) -> Result<Report, AppError> {
    if args.workers == 0 || args.workers > 16 {
        return Err(AppError::invalid("--workers must be in 1..=16"));
    }
    if args.token.as_deref().is_some_and(|t| t.len() < 8) {
        return Err(AppError::invalid("--token must be at least 8 characters"));
    }
    let file = args
        .tokens
        .as_deref()
        .map(crate::api::tokens::TokenFile::load)
        .transpose()
        .map_err(AppError::invalid)?;
    let access = crate::api::auth::AccessPolicy::new(args.token.as_deref(), file)
        .map_err(AppError::invalid)?;
    let hosts = crate::api::host::HostPolicy::new(&args.allowed_hosts)
        .map_err(AppError::invalid)?
        .with_listen_address(args.addr.ip());
    let _ = tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env()
                .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("info")),
        )
        .with_writer(std::io::stderr)
        .try_init();
    let data = data
        .absolute()
        .map_err(|e| AppError::from_source(ErrorKind::Io, e))?;
    crate::api::error::hide_data_dir(data.dir());
    // A damaged database is refused before anything is served from it.
    dammp_store::open(&data)
        .and_then(|s| s.quick_check())
        .map_err(|e| match e.fault() {
            Some(StorageFault::Damaged) => AppError::new(
                ErrorKind::Fault(StorageFault::Damaged),
                format!(
                    "the store {} is damaged ({e}); restore it from a backup, or move it \
                     away to start with an empty database",
                    data.store().shown()
                ),
            ),
            _ => e.into(),
        })?;
    let thrower = Arc::new(ThrowService::new(&data)?);
    let web_dir = args
        .web_dir
        .unwrap_or_else(|| thrower.setup().assets_dir.join("web"));
    let exe = std::env::current_exe().map_err(|e| AppError::from_source(ErrorKind::Io, e))?;
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()
        .map_err(|e| AppError::from_source(ErrorKind::Io, e))?;
    runtime.block_on(async move {
        let jobs = JobManager::new(thrower.stores().clone(), exe, args.workers, args.job_nice)
            .map_err(|e| AppError::from_source(ErrorKind::Jobs, e))?;
        if args.bootstrap == Switch::On {
            bootstrap(&jobs, &data)?;
        }
        let cores = std::thread::available_parallelism().map_or(2, |n| n.get());
        let state = Arc::new(AppState {
            data_dir: data.dir().to_path_buf(),
            stores: thrower.stores().clone(),
            thrower,
            jobs,
            access,
            hosts,
            web_dir,
            throw_permits: Arc::new(tokio::sync::Semaphore::new(cores)),
        });
        let listener = tokio::net::TcpListener::bind(args.addr)
            .await
            .map_err(|e| {
                AppError::new(
                    ErrorKind::Io,
                    format!("cannot listen on {}: {e}", args.addr),
                )
            })?;
        let addr = listener
            .local_addr()
            .map_err(|e| AppError::from_source(ErrorKind::Io, e))?;
        let url = format!("http://{addr}");
        if as_json {
            print_line(json!({
                "event": "listening",
                "url": url,
                "data": data.dir(),
                "store": data.store().shown(),
            }));
        } else if data.is_local() {
            print_line(format!(
                "DA-MMP workbench on {url} (data in {})",
                data.display()
            ));
        } else {
            print_line(format!(
                "DA-MMP workbench on {url} (data in {}, records in {})",
                data.display(),
                data.store().shown()
            ));
        }
        tracing::info!(%url, "listening");
        axum::serve(listener, app(state))
            .with_graceful_shutdown(shutdown_signal())
            .await
            .map_err(|e| AppError::from_source(ErrorKind::Io, e))?;
        let interrupted = dammp_store::open(&data)
            .and_then(|s| s.interrupt_unfinished_jobs())
            .unwrap_or(0);
        Ok(Report {
            json: json!({"event": "stopped", "interrupted_jobs": interrupted}),
            text: format!("stopped ({interrupted} unfinished jobs marked interrupted)"),
        })
    })
}

async fn shutdown_signal() {
    let ctrl_c = async {
        let _ = tokio::signal::ctrl_c().await;
    };
    #[cfg(unix)]
    let term = async {
        if let Ok(mut s) = tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate())
        {
            s.recv().await;
        }
    };
    #[cfg(not(unix))]
    let term = std::future::pending::<()>();
    tokio::select! {
        _ = ctrl_c => {},
        _ = term => {},
    }
    tracing::info!("shutting down");
}
