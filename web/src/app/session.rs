//! Who the page acts for: the token kept for this tab (`sessionStorage`, or `?token=`
//! in the address once), the sign-in form when the server needs a token, the user and
//! role in the header, and the controls a role may not use hidden
//! (`data-role="operator"` and the like in the page's HTML, from the server's table in
//! [`dammp_shared::access`]).

use std::cell::RefCell;

use dammp_shared::access::may_control_job;
use dammp_shared::api::Session;
use dammp_shared::vocab::{AuthMode, Role};
use wasm_bindgen::JsCast;

use super::dom;
use super::http;
use super::token::{forget_token, set_token, token};

thread_local! {
    static SESSION: RefCell<Session> = RefCell::new(Session::default());
}

/// A `?token=...` in the address (a link a server prints) becomes the tab's token.
fn adopt_url_token() {
    let search = dom::window().location().search().unwrap_or_default();
    if let Some(t) = search
        .trim_start_matches('?')
        .split('&')
        .find_map(|kv| kv.strip_prefix("token="))
        .map(crate::route::decode)
    {
        set_token(&t);
    }
}

/// Whether the caller may do what `needed` may. With one server token and none given,
/// the page shows everything and the server's answer says what a POST needs.
pub fn may(needed: Role) -> bool {
    SESSION.with(|s| {
        let s = s.borrow();
        match (s.auth, s.role) {
            (AuthMode::None, _) | (AuthMode::Token, None) => true,
            (_, Some(r)) => r.at_least(needed),
            (AuthMode::Users, None) => false,
        }
    })
}

/// Whether the caller may cancel or resume a job `owner` started.
pub fn may_control(owner: Option<&str>) -> bool {
    SESSION.with(|s| {
        let s = s.borrow();
        match (s.auth, s.role, s.user.as_deref()) {
            (AuthMode::None, _, _) | (AuthMode::Token, None, _) => true,
            (_, Some(r), Some(u)) => may_control_job(r, u, owner),
            _ => false,
        }
    })
}

/// Hides every element whose `data-role` the caller's role does not reach.
fn apply_roles() {
    dom::each("[data-role]", |e| {
        let needed = e
            .get_attribute("data-role")
            .and_then(|r| r.parse::<Role>().ok())
            .unwrap_or(Role::Admin);
        if let Ok(h) = e.dyn_into::<web_sys::HtmlElement>() {
            h.set_hidden(!may(needed));
        }
    });
}

/// The header's sign-in button opens the form (once the form is set up).
fn ask_for_token_later() {
    dom::on(&dom::by_id("signin-open"), "click", |_: web_sys::Event| {
        dom::by_id("signin").set_hidden(false);
    });
    dom::on(
        &dom::by_id("signin-cancel"),
        "click",
        |_: web_sys::Event| {
            dom::by_id("signin").set_hidden(true);
        },
    );
    ask_for_token("", true);
    dom::by_id("signin").set_hidden(true);
}

/// Loads the page again without a `?token=` in the address (it would come back).
fn restart() {
    let loc = dom::window().location();
    if loc.search().unwrap_or_default().contains("token=") {
        let _ = loc.set_search("");
    } else {
        let _ = loc.reload();
    }
}

/// Shows the sign-in form; its button keeps the token for the tab and reloads. A form
/// the page can do without (one server token, for changes only) can be closed.
fn ask_for_token(why: &str, closable: bool) {
    dom::by_id("signin").set_hidden(false);
    dom::by_id("signin-cancel").set_hidden(!closable);
    dom::set_text("signin-error", why);
    dom::status("sign in with your token", false);
    dom::on(&dom::by_id("signin-btn"), "click", |_: web_sys::Event| {
        let t = dom::input("signin-token").value().trim().to_string();
        if t.is_empty() {
            dom::set_text("signin-error", "paste the token your admin gave you");
            return;
        }
        set_token(&t);
        restart();
    });
}

/// Learns who the page acts for before anything else loads; false when the page must
/// wait for a token (the sign-in form is shown).
pub async fn sign_in() -> Result<bool, String> {
    adopt_url_token();
    let session: Session = match http::get_with_status("/api/session").await {
        Ok(s) => s,
        Err((401, _)) => {
            forget_token();
            ask_for_token("that token is not known to this server", false);
            return Ok(false);
        }
        Err((_, e)) => return Err(e),
    };
    if session.token_needed {
        ask_for_token("", false);
        return Ok(false);
    }
    let who = match (&session.user, session.role) {
        (Some(u), Some(r)) if session.auth != AuthMode::None => format!("{u} · {r}"),
        _ if session.auth == AuthMode::Token => "token for changes".to_string(),
        _ => "local".to_string(),
    };
    dom::set_text("session", &who);
    let auth = session.auth;
    SESSION.with(|s| *s.borrow_mut() = session);
    apply_roles();
    let signed_in = token().is_some();
    dom::by_id("signout-btn").set_hidden(!signed_in);
    // One server token: the page works for reads without it, and offers to sign in
    // for what changes state.
    let offer = auth == AuthMode::Token && !signed_in;
    dom::by_id("signin-open").set_hidden(!offer);
    if offer {
        ask_for_token_later();
    }
    dom::on(&dom::by_id("signout-btn"), "click", |_: web_sys::Event| {
        forget_token();
        restart();
    });
    Ok(true)
}
