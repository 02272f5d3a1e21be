//! What the requests of the application layer share: the command-line parser of a
//! vocabulary type (with the `cli` feature the requests derive clap's `Args`, so the
//! command line parses straight into them) and the name rule with the wording of a flag.

#[cfg(feature = "cli")]
use clap::builder::{PossibleValuesParser, TypedValueParser};
#[cfg(feature = "cli")]
use dammp_shared::vocab::Vocabulary;

use super::AppError;

/// The command-line parser of a vocabulary type ([`dammp_shared::vocab`]): its names
/// as the possible values (listed by `--help`), parsed into the type.
#[cfg(feature = "cli")]
pub fn vocab<T>() -> impl TypedValueParser<Value = T>
where
    T: Vocabulary + Send + Sync,
{
    PossibleValuesParser::new(T::names())
        .map(|name| T::from_name(&name).expect("a possible value is a name"))
}

/// Model, dataset and trial-set names become file and directory names: 1-64 of
/// [A-Za-z0-9_.-], not starting with a dot. `what` names the flag in the error.
pub fn check_name(what: &str, name: &str) -> Result<(), AppError> {
    dammp_shared::vocab::check_name(what, name)
        .map_err(|e| AppError::invalid(format!("--{what}: {e}")))
}
