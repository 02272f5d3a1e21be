//! The application layer between the domain modules and their adapters (the command
//! line, the HTTP API, the jobs): what those adapters share. Today: the one error type,
//! [`AppError`] with its [`ErrorKind`], that every adapter matches exhaustively.

mod error;

pub use error::{AppError, ErrorKind};
