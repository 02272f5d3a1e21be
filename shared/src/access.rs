//! Who may call which route of the HTTP API: the one table the server enforces and the
//! page reads to hide what a caller's role may not do.
//!
//! Roles are ordered (viewer < operator < researcher < admin, [`Role`]); a route needs
//! at least one role, or none. A route that is not in the table and changes state needs
//! `admin`, so a route added without a rule is closed rather than open.

use crate::vocab::{AuthMode, Role};

/// What a request needs before its handler runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Need {
    /// Anyone, also without a token: the web bundle, health, the session, the OpenAPI
    /// document.
    Open,
    /// A caller with at least this role. For job control (cancel, resume) the handler
    /// also checks that a researcher owns the job.
    Role(Role),
}

/// Reads anyone may make: what a page or a script needs before it has a token.
pub const OPEN_READS: &[&str] = &["/api/health", "/api/session", "/api/openapi.json"];

/// Whether a path of the API matches a pattern with `{param}` segments.
pub fn matches(pattern: &str, path: &str) -> bool {
    let mut p = pattern.split('/');
    let mut q = path.split('/');
    loop {
        match (p.next(), q.next()) {
            (None, None) => return true,
            (Some(a), Some(b)) if a.starts_with('{') && a.ends_with('}') => {
                if b.is_empty() {
                    return false;
                }
            }
            (Some(a), Some(b)) if a == b => {}
            _ => return false,
        }
    }
}

/// Routes that change state, with the least role each needs. Job control needs a
/// researcher who owns the job, or an admin (checked by the handler).
pub const CHANGES: &[(&str, &str, Role)] = &[
    ("POST", "/api/throws", Role::Operator),
    ("POST", "/api/execute", Role::Operator),
    ("POST", "/api/trials/{id}/landing", Role::Operator),
    ("POST", "/api/trials/{id}/landing/frames", Role::Operator),
    ("POST", "/api/models/{name}/adapt", Role::Operator),
    ("POST", "/api/jobs", Role::Researcher),
    ("POST", "/api/jobs/{id}/cancel", Role::Operator),
    ("POST", "/api/jobs/{id}/resume", Role::Operator),
    ("DELETE", "/api/trials/{id}", Role::Admin),
];

/// What a request of `method` on `path` needs under `mode`.
pub fn need(mode: AuthMode, method: &str, path: &str) -> Need {
    let reads = matches!(method, "GET" | "HEAD" | "OPTIONS");
    if mode == AuthMode::None {
        return Need::Open;
    }
    if reads {
        // Reads are open with one token (as before users existed), and open for the
        // page itself and the few routes a caller needs before it has a token.
        let api = path == "/api" || path.starts_with("/api/");
        return if mode == AuthMode::Token || !api || OPEN_READS.contains(&path) {
            Need::Open
        } else {
            Need::Role(Role::Viewer)
        };
    }
    CHANGES
        .iter()
        .find(|(m, pattern, _)| *m == method && matches(pattern, path))
        .map_or(Need::Role(Role::Admin), |(_, _, role)| Need::Role(*role))
}

/// Whether `role` may cancel or resume a job that `owner` started: an admin any job,
/// anyone from operator up their own (an operator starts adaptations only).
pub fn may_control_job(role: Role, caller: &str, owner: Option<&str>) -> bool {
    role.at_least(Role::Admin) || (role.at_least(Role::Operator) && owner == Some(caller))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn patterns_match_whole_segments() {
        assert!(matches("/api/jobs/{id}/cancel", "/api/jobs/7/cancel"));
        assert!(!matches("/api/jobs/{id}/cancel", "/api/jobs//cancel"));
        assert!(!matches("/api/jobs/{id}/cancel", "/api/jobs/7/cancel/x"));
        assert!(!matches("/api/jobs", "/api/jobs/7"));
        assert!(matches("/api/jobs", "/api/jobs"));
    }

    #[test]
    fn roles_are_ordered_and_unknown_changes_need_admin() {
        assert!(Role::Admin.at_least(Role::Viewer));
        assert!(!Role::Operator.at_least(Role::Researcher));
        assert_eq!(
            need(AuthMode::Users, "POST", "/api/throws"),
            Need::Role(Role::Operator)
        );
        assert_eq!(
            need(AuthMode::Users, "POST", "/api/something-new"),
            Need::Role(Role::Admin)
        );
        assert_eq!(
            need(AuthMode::Users, "PUT", "/api/jobs"),
            Need::Role(Role::Admin)
        );
        assert_eq!(
            need(AuthMode::Users, "GET", "/api/trials"),
            Need::Role(Role::Viewer)
        );
        assert_eq!(need(AuthMode::Users, "GET", "/api/health"), Need::Open);
        assert_eq!(need(AuthMode::Users, "GET", "/index.html"), Need::Open);
        assert_eq!(need(AuthMode::Token, "GET", "/api/trials"), Need::Open);
        assert_eq!(need(AuthMode::None, "POST", "/api/jobs"), Need::Open);
    }

    #[test]
    fn job_control_needs_the_owner_or_an_admin() {
        assert!(may_control_job(Role::Researcher, "ann", Some("ann")));
        assert!(!may_control_job(Role::Researcher, "ann", Some("bob")));
        assert!(!may_control_job(Role::Researcher, "ann", None));
        assert!(may_control_job(Role::Operator, "ann", Some("ann")));
        assert!(!may_control_job(Role::Viewer, "ann", Some("ann")));
        assert!(!may_control_job(Role::Operator, "ann", Some("bob")));
        assert!(may_control_job(Role::Admin, "ann", Some("bob")));
    }
}
