//! The token this tab signed in with, kept in `sessionStorage`: what every request
//! sends ([`super::http`]) and what the sign-in form sets ([`super::session`]).

use super::dom;

/// The `sessionStorage` key of the token.
const KEY: &str = "dammp-token";

fn storage() -> Option<web_sys::Storage> {
    dom::window().session_storage().ok().flatten()
}

/// The token this tab signed in with.
pub fn token() -> Option<String> {
    storage()
        .and_then(|s| s.get_item(KEY).ok().flatten())
        .filter(|t| !t.is_empty())
}

pub fn set_token(t: &str) {
    if let Some(s) = storage() {
        let _ = s.set_item(KEY, t);
    }
}

pub fn forget_token() {
    if let Some(s) = storage() {
        let _ = s.remove_item(KEY);
    }
}
