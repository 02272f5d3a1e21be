//! `dammp add-user`: writes a user with a role into a token file for
//! `dammp serve --tokens FILE` and prints the user's new token, the only time it is
//! shown (the file keeps its SHA-256).

use std::path::PathBuf;

use clap::Args;
use dammp_shared::vocab::Role;
use serde_json::json;

use super::output::{AppError, Report};
use crate::api::tokens::TokenFile;
use dammp_app::request::vocab;

#[derive(Debug, Args)]
pub struct AddUserArgs {
    /// The token file (TOML, or JSON when it ends in `.json`); made when missing.
    #[arg(long)]
    pub tokens: PathBuf,
    /// User name (letters, digits, `-`, `_`, `.`).
    #[arg(long)]
    pub name: String,
    /// viewer, operator, researcher or admin.
    #[arg(long, value_parser = vocab::<Role>())]
    pub role: Role,
}

pub fn add_user(args: AddUserArgs) -> Result<Report, AppError> {
    let mut file = if args.tokens.exists() {
        TokenFile::load(&args.tokens).map_err(AppError::invalid)?
    } else {
        TokenFile::default()
    };
    let replaced = file.users.iter().any(|u| u.name == args.name);
    let token = file
        .add_user(&args.name, args.role)
        .map_err(AppError::invalid)?;
    file.save(&args.tokens).map_err(AppError::invalid)?;
    Ok(Report {
        json: json!({
            "user": args.name,
            "role": args.role,
            "token": token,
            "replaced": replaced,
            "tokens": args.tokens,
        }),
        text: format!(
            "{} {} ({}) in {}; its token, shown only now:\n{token}",
            if replaced { "gave" } else { "added" },
            args.name,
            args.role,
            args.tokens.display()
        ),
    })
}
