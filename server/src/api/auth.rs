//! Who is calling, and whether it may: the bearer token of a request resolved to a user
//! and role, and the route table of [`dammp_shared::access`] applied before any handler
//! runs.
//!
//! Three modes ([`AuthMode`]): no token (every caller is `local`, an admin), one token
//! (`--token`: every POST needs it, its holder is `admin`, reads are open) and a token
//! file of users (`--tokens`: every API request but health, session and the OpenAPI
//! document names its user). Tokens are compared as SHA-256 digests in constant time
//! and never logged or answered.

use axum::extract::{Request, State};
use axum::http::{header, StatusCode};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use dammp_shared::access::{self, Need};
use dammp_shared::vocab::{AuthMode, Role};
use utoipa::openapi::security::{HttpAuthScheme, HttpBuilder, SecurityScheme};
use utoipa::Modify;

use super::tokens::{digest, unhex, TokenFile};
use super::{ApiError, SharedState};
use crate::jobs::Limits;

/// The caller of a request, as handlers see it (a request extension).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Caller {
    pub name: String,
    pub role: Role,
}

struct User {
    name: String,
    role: Role,
    digest: [u8; 32],
}

/// How the server knows its callers and what they may start.
pub struct AccessPolicy {
    mode: AuthMode,
    users: Vec<User>,
    file: TokenFile,
}

/// Compares in time independent of where the bytes differ.
fn same(a: &[u8; 32], b: &[u8; 32]) -> bool {
    a.iter().zip(b).fold(0u8, |acc, (x, y)| acc | (x ^ y)) == 0
}

/// A token that is given but matches no user.
pub struct WrongToken;

impl AccessPolicy {
    /// No token: a loopback workbench for one user.
    pub fn open() -> Self {
        AccessPolicy {
            mode: AuthMode::None,
            users: Vec::new(),
            file: TokenFile::default(),
        }
    }

    /// From `--token` and `--tokens`: the one token is an admin called `admin`; with a
    /// file, its users too, and reads need a token.
    pub fn new(token: Option<&str>, file: Option<TokenFile>) -> Result<Self, String> {
        let mut users = Vec::new();
        let mode = match (&file, token) {
            (Some(_), _) => AuthMode::Users,
            (None, Some(_)) => AuthMode::Token,
            (None, None) => return Ok(Self::open()),
        };
        let file = file.unwrap_or_default();
        for u in &file.users {
            users.push(User {
                name: u.name.clone(),
                role: u.role,
                digest: unhex(&u.token_sha256.to_ascii_lowercase())
                    .ok_or_else(|| format!("user {:?}: bad token_sha256", u.name))?,
            });
        }
        if let Some(t) = token {
            if users.iter().any(|u| u.name == "admin") {
                return Err("the token file has a user `admin`, which --token also names".into());
            }
            users.push(User {
                name: "admin".into(),
                role: Role::Admin,
                digest: digest(t),
            });
        }
        Ok(AccessPolicy { mode, users, file })
    }

    pub fn mode(&self) -> AuthMode {
        self.mode
    }

    /// The user a bearer token names: None without a token, an error for a token that
    /// matches nobody. Every user's digest is compared, matched or not.
    pub fn resolve(&self, bearer: Option<&str>) -> Result<Option<Caller>, WrongToken> {
        if self.mode == AuthMode::None {
            return Ok(Some(Caller {
                name: "local".into(),
                role: Role::Admin,
            }));
        }
        let Some(given) = bearer else {
            return Ok(None);
        };
        let d = digest(given);
        let mut found = None;
        for u in &self.users {
            if same(&u.digest, &d) {
                found = Some(Caller {
                    name: u.name.clone(),
                    role: u.role,
                });
            }
        }
        found.map(Some).ok_or(WrongToken)
    }

    /// Limits on the jobs a caller of `role` may start: None without a token file.
    pub fn limits(&self, role: Role) -> Option<Limits> {
        (self.mode == AuthMode::Users).then(|| {
            let q = self.file.quota(role);
            Limits {
                jobs: q.jobs,
                heavy_jobs: q.heavy_jobs,
                heavy_at_once: self.file.heavy_jobs_at_once,
            }
        })
    }
}

fn bearer(req: &Request) -> Option<&str> {
    req.headers()
        .get(header::AUTHORIZATION)
        .and_then(|v| v.to_str().ok())
        .and_then(|v| v.strip_prefix("Bearer "))
}

fn unauthorized(message: &str) -> Response {
    ApiError::new(StatusCode::UNAUTHORIZED, "unauthorized", message).into_response()
}

/// The access check of every request: resolves the caller, answers 401 without a
/// valid token where one is needed and 403 where the role is too low, and hands the
/// caller to the handler.
pub async fn authorize(State(state): State<SharedState>, mut req: Request, next: Next) -> Response {
    match check(&state, &req) {
        Ok(caller) => {
            if let Some(c) = caller {
                req.extensions_mut().insert(c);
            }
            next.run(req).await
        }
        Err(refusal) => super::error::refuse(req, refusal).await,
    }
}

/// The caller of a request, or the refusal to answer.
fn check(state: &SharedState, req: &Request) -> Result<Option<Caller>, Response> {
    let policy = &state.access;
    let need = access::need(policy.mode(), req.method().as_str(), req.uri().path());
    let caller = match policy.resolve(bearer(req)) {
        Ok(c) => c,
        Err(WrongToken) => {
            return Err(unauthorized(
                "the bearer token matches no user of this server",
            ))
        }
    };
    if let Need::Role(needed) = need {
        match &caller {
            None => {
                return Err(unauthorized(match policy.mode() {
                    AuthMode::Users => {
                        "this server requires `Authorization: Bearer <token>`; ask its admin for a token"
                    }
                    _ => "this server requires `Authorization: Bearer <token>` for requests that change state",
                }))
            }
            Some(c) if !c.role.at_least(needed) => {
                return Err(ApiError::new(
                    StatusCode::FORBIDDEN,
                    "forbidden",
                    format!(
                        "{} is {} {}; {} {} needs the role {needed} or above",
                        c.name,
                        article(c.role),
                        c.role,
                        req.method(),
                        req.uri().path()
                    ),
                )
                .into_response())
            }
            Some(_) => {}
        }
    }
    Ok(caller)
}

fn article(role: Role) -> &'static str {
    match role {
        Role::Admin | Role::Operator => "an",
        Role::Viewer | Role::Researcher => "a",
    }
}

/// Declares the bearer scheme in the OpenAPI document.
pub struct BearerScheme;

impl Modify for BearerScheme {
    fn modify(&self, openapi: &mut utoipa::openapi::OpenApi) {
        let components = openapi.components.get_or_insert_with(Default::default);
        components.add_security_scheme(
            "bearer",
            SecurityScheme::Http(HttpBuilder::new().scheme(HttpAuthScheme::Bearer).build()),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tokens_resolve_to_their_users_and_nothing_else() {
        let mut file = TokenFile::default();
        let ann = file.add_user("ann", Role::Operator).unwrap();
        let policy = AccessPolicy::new(Some("the-admin-token"), Some(file)).unwrap();
        assert_eq!(policy.mode(), AuthMode::Users);
        let c = policy.resolve(Some(&ann)).ok().flatten().unwrap();
        assert_eq!((c.name.as_str(), c.role), ("ann", Role::Operator));
        let a = policy
            .resolve(Some("the-admin-token"))
            .ok()
            .flatten()
            .unwrap();
        assert_eq!((a.name.as_str(), a.role), ("admin", Role::Admin));
        assert!(policy.resolve(Some("guess")).is_err());
        assert!(matches!(policy.resolve(None), Ok(None)));
        let open = AccessPolicy::open();
        assert_eq!(open.resolve(None).ok().flatten().unwrap().role, Role::Admin);
        assert!(open.limits(Role::Admin).is_none());
        assert_eq!(policy.limits(Role::Operator).unwrap().jobs, 1);
        assert_eq!(policy.limits(Role::Viewer).unwrap().jobs, 0);
    }
}
