//! The application layer between the domain ([`dammp_core`]), the networks
//! ([`dammp_learn`]) and the store ([`dammp_store`]) below, and the `dammp` binary's
//! adapters (the command line, the HTTP API, the jobs, reproduce) above: what those
//! adapters share.
//! - [`AppError`] with its [`ErrorKind`], the one error type every adapter matches
//!   exhaustively;
//! - the throw service ([`ThrowService`], [`PlannerParts`]): the loaded scene, robot,
//!   collision model, backends and planner, and the one way a motion is planned,
//!   generated, checked and executed;
//! - stored throws ([`throwing`]): one throw by a method, stored as a trial;
//! - stored models ([`models`]) and the trainings' settings ([`settings`]);
//! - the commands' work with typed requests and results: [`dataset`] (plan),
//!   [`training`] (train-ae, train-fm), [`collection`] (collect), [`evaluation`]
//!   (evaluate), [`reconstruction`] (eval-ae); how long work reports ([`Progress`]);
//!   one share of indexed work ([`shard`]).
//!   With the `cli` feature (the binary's) the requests derive clap's `Args`, so the
//!   command line parses straight into them;
//!   the jobs run the same commands as child processes, and reproduce builds the
//!   requests itself.

pub mod adaptation;
pub mod collection;
pub mod dataset;
mod error;
pub mod evaluation;
pub mod models;
mod progress;
pub mod reconstruction;
pub mod request;
mod service;
pub mod settings;
pub mod shard;
pub mod throwing;
pub mod training;

pub use error::{AppError, ErrorKind};
pub use progress::{write_line, Progress};
pub use service::{build_backend, Motion, MotionSource, PlannerParts, ThrowService, MAX_SAMPLES};
pub use throwing::{ThrowOutcome, ThrowSpec, Thrown};
