//! The Host and Origin guard against DNS rebinding and cross-site requests.
//!
//! A web page the operator opens elsewhere can point its own name at 127.0.0.1 and
//! then talk to this server as a same-origin page. Its requests still carry that name
//! in `Host`, so every request whose `Host` is neither a loopback name or address nor
//! one of the `--allowed-host` names is refused with 403, on every route. A POST that
//! carries `Origin` (browsers send it on every cross-origin request and on most
//! same-origin POSTs) is refused unless the origin's host passes the same test.
//! Requests without `Host` are not from a browser (browsers always send it) and pass.

use std::net::IpAddr;

use axum::extract::{Request, State};
use axum::http::{header, Method, StatusCode};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};

use super::{ApiError, SharedState};

/// Which host names the server answers to besides loopback.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct HostPolicy {
    /// Lower-case names or addresses, without port.
    allowed: Vec<String>,
    /// `--allowed-host '*'`: any host (behind a proxy that checks it).
    any: bool,
}

impl HostPolicy {
    /// A policy from `--allowed-host` values: names or IP addresses (a port, if given,
    /// is ignored), or `*` for any host.
    pub fn new(names: &[String]) -> Result<Self, String> {
        let mut policy = Self::default();
        for raw in names {
            let name = raw.trim();
            if name == "*" {
                policy.any = true;
                continue;
            }
            let host = host_of_authority(name)
                .filter(|h| valid_name(h))
                .ok_or_else(|| {
                    format!(
                        "--allowed-host {raw:?} is not a host name or IP address (e.g. \
                         lab-server.example.org or 192.0.2.7)"
                    )
                })?;
            if !policy.allowed.contains(&host) {
                policy.allowed.push(host);
            }
        }
        Ok(policy)
    }

    /// Adds the address the server listens on when it is a specific one (not loopback,
    /// not 0.0.0.0 or ::), so that a server bound to its LAN address answers to it.
    pub fn with_listen_address(mut self, ip: IpAddr) -> Self {
        if !ip.is_loopback() && !ip.is_unspecified() {
            let host = ip.to_string();
            if !self.allowed.contains(&host) {
                self.allowed.push(host);
            }
        }
        self
    }

    /// Whether a request naming `host` (without port, lower case) is answered.
    pub fn allows(&self, host: &str) -> bool {
        self.any || is_loopback_host(host) || self.allowed.iter().any(|a| a == host)
    }

    /// The names besides loopback, for messages.
    pub fn names(&self) -> Vec<String> {
        if self.any {
            return vec!["*".into()];
        }
        self.allowed.clone()
    }
}

/// Letters, digits, '-', '.', and ':' inside an IPv6 address.
fn valid_name(h: &str) -> bool {
    !h.is_empty()
        && (h.parse::<IpAddr>().is_ok()
            || h.chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '.'))
}

/// The host of `authority` (`name`, `name:port`, `[v6]`, `[v6]:port`, `v4:port`), lower
/// case, without a trailing dot.
pub fn host_of_authority(authority: &str) -> Option<String> {
    let a = authority.trim();
    if a.is_empty() || a.contains('@') || a.contains('/') {
        return None;
    }
    let host = if let Some(rest) = a.strip_prefix('[') {
        let (inside, after) = rest.split_once(']')?;
        if !(after.is_empty() || after.strip_prefix(':').is_some_and(valid_port)) {
            return None;
        }
        inside.parse::<std::net::Ipv6Addr>().ok()?;
        inside.to_string()
    } else if a.matches(':').count() > 1 {
        // A bare IPv6 address (not valid in Host, accepted in --allowed-host).
        a.parse::<std::net::Ipv6Addr>().ok()?;
        a.to_string()
    } else {
        match a.split_once(':') {
            Some((h, port)) if valid_port(port) => h.to_string(),
            Some(_) => return None,
            None => a.to_string(),
        }
    };
    let host = host.trim_end_matches('.').to_ascii_lowercase();
    (!host.is_empty()).then_some(host)
}

fn valid_port(p: &str) -> bool {
    !p.is_empty() && p.len() <= 5 && p.chars().all(|c| c.is_ascii_digit())
}

/// `localhost`, a `.localhost` name (browsers resolve both to loopback themselves), or
/// a loopback address (127.0.0.0/8, ::1, and ::ffff:127.x.y.z).
pub fn is_loopback_host(host: &str) -> bool {
    if host == "localhost" || host.ends_with(".localhost") {
        return true;
    }
    match host.parse::<IpAddr>() {
        Ok(IpAddr::V4(v4)) => v4.is_loopback(),
        Ok(IpAddr::V6(v6)) => {
            v6.is_loopback() || v6.to_ipv4_mapped().is_some_and(|v4| v4.is_loopback())
        }
        Err(_) => false,
    }
}

/// The host of an `Origin` value (`scheme://host[:port]`); `None` for `null` or a
/// malformed origin.
pub fn host_of_origin(origin: &str) -> Option<String> {
    let (scheme, rest) = origin.trim().split_once("://")?;
    if !(scheme.eq_ignore_ascii_case("http") || scheme.eq_ignore_ascii_case("https")) {
        return None;
    }
    host_of_authority(rest)
}

fn refused(message: String) -> Response {
    ApiError::new(StatusCode::FORBIDDEN, "forbidden_host", message).into_response()
}

/// The middleware: refuses a foreign `Host` on every request and a foreign `Origin`
/// on every request that may change state.
pub async fn check_host(State(state): State<SharedState>, req: Request, next: Next) -> Response {
    match check(&state.hosts, &req) {
        Ok(()) => next.run(req).await,
        Err(refusal) => super::error::refuse(req, refusal).await,
    }
}

/// Whether `policy` answers `req`, or the refusal.
fn check(policy: &HostPolicy, req: &Request) -> Result<(), Response> {
    let host = req
        .headers()
        .get(header::HOST)
        .map(|v| v.to_str().unwrap_or("\u{fffd}").to_string())
        .or_else(|| req.uri().authority().map(|a| a.to_string()));
    if let Some(raw) = host {
        match host_of_authority(&raw) {
            Some(h) if policy.allows(&h) => {}
            _ => {
                return Err(refused(format!(
                    "this server does not answer to the host {:?}: it answers to loopback \
                     names and addresses and to `--allowed-host` names ({})",
                    raw.chars().take(100).collect::<String>(),
                    names_for_message(policy)
                )))
            }
        }
    }
    let reads = matches!(*req.method(), Method::GET | Method::HEAD | Method::OPTIONS);
    if !reads {
        if let Some(origin) = req.headers().get(header::ORIGIN) {
            let text = origin.to_str().unwrap_or("\u{fffd}");
            match host_of_origin(text) {
                Some(h) if policy.allows(&h) => {}
                _ => {
                    return Err(refused(format!(
                        "requests from the origin {:?} may not change state here: it is \
                         neither loopback nor an `--allowed-host` name ({})",
                        text.chars().take(100).collect::<String>(),
                        names_for_message(policy)
                    )))
                }
            }
        }
    }
    Ok(())
}

fn names_for_message(policy: &HostPolicy) -> String {
    let names = policy.names();
    if names.is_empty() {
        "none given".into()
    } else {
        names.join(", ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn authorities_parse_to_their_host() {
        for (a, want) in [
            ("127.0.0.1:8080", Some("127.0.0.1")),
            ("LocalHost", Some("localhost")),
            ("localhost.:80", Some("localhost")),
            ("[::1]:8080", Some("::1")),
            ("[::1]", Some("::1")),
            ("::1", Some("::1")),
            ("lab.example.org:443", Some("lab.example.org")),
            ("evil.example:8080", Some("evil.example")),
            ("", None),
            ("a:b", None),
            ("[::1]x", None),
            ("[nonsense]:80", None),
            ("user@127.0.0.1", None),
            ("127.0.0.1:99999999", None),
        ] {
            assert_eq!(host_of_authority(a).as_deref(), want, "{a:?}");
        }
    }

    #[test]
    fn loopback_names_and_addresses_pass_and_others_need_to_be_allowed() {
        let p = HostPolicy::default();
        for h in [
            "localhost",
            "app.localhost",
            "127.0.0.1",
            "127.3.4.5",
            "::1",
            "::ffff:127.0.0.1",
        ] {
            assert!(p.allows(h), "{h}");
        }
        for h in [
            "evil.example",
            "localhost.evil.example",
            "10.0.0.2",
            "0.0.0.0",
            "::",
            "::ffff:10.0.0.1",
        ] {
            assert!(!p.allows(h), "{h}");
        }
        let p = HostPolicy::new(&["Lab.Example.org:8080".into(), "192.0.2.7".into()]).unwrap();
        assert!(p.allows("lab.example.org") && p.allows("192.0.2.7") && p.allows("localhost"));
        assert!(!p.allows("evil.example"));
        assert!(HostPolicy::new(&["*".into()])
            .unwrap()
            .allows("evil.example"));
        for bad in ["", "http://x", "a b", "x/y", "a:b"] {
            assert!(HostPolicy::new(&[bad.into()]).is_err(), "{bad:?}");
        }
    }

    #[test]
    fn a_specific_listen_address_is_allowed_and_a_wildcard_is_not() {
        let p = HostPolicy::default().with_listen_address("192.0.2.9".parse().unwrap());
        assert!(p.allows("192.0.2.9"));
        let p = HostPolicy::default().with_listen_address("0.0.0.0".parse().unwrap());
        assert!(!p.allows("0.0.0.0"));
    }

    #[test]
    fn origins_parse_to_their_host() {
        assert_eq!(
            host_of_origin("http://127.0.0.1:8080").as_deref(),
            Some("127.0.0.1")
        );
        assert_eq!(
            host_of_origin("https://Lab.example").as_deref(),
            Some("lab.example")
        );
        assert_eq!(host_of_origin("null"), None);
        assert_eq!(host_of_origin("file://"), None);
        assert_eq!(host_of_origin("chrome-extension://abc"), None);
    }
}
