//! The token file of a shared server (`dammp serve --tokens FILE`): users, each with a
//! role and the SHA-256 of its token, and the job quotas per role. TOML, or JSON when
//! the file name ends in `.json`:
//!
//! ```toml
//! heavy_jobs_at_once = 1        # heavy jobs queued or running on the server, all users
//!
//! [[users]]
//! name = "ann"
//! role = "researcher"           # viewer, operator, researcher or admin
//! token_sha256 = "9f86d0…"      # `dammp add-user` writes it
//!
//! [quotas.researcher]
//! jobs = 2                      # jobs queued or running per user
//! heavy_jobs = 1
//! ```
//!
//! Only hashes are stored: a token is shown once, when `dammp add-user` makes it. Tokens
//! are random 256-bit values, so a plain SHA-256 (no salt, no stretching) is enough to
//! make a leaked file useless for logging in.

use std::collections::BTreeMap;
use std::path::Path;

use dammp_shared::vocab::{check_name, Role};
use rand::RngCore;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

/// Jobs one user may have queued or running at once.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Quota {
    /// Jobs of any kind.
    pub jobs: usize,
    /// Heavy jobs ([`dammp_shared::jobs::JobSpec::is_heavy`]).
    pub heavy_jobs: usize,
}

impl Quota {
    /// Defaults: viewers start no jobs, an operator one (an adaptation of a model to
    /// its throws, the one job an operator may start), a researcher two (one heavy), an
    /// admin four (one heavy).
    pub fn default_for(role: Role) -> Quota {
        match role {
            Role::Viewer => Quota {
                jobs: 0,
                heavy_jobs: 0,
            },
            Role::Operator => Quota {
                jobs: 1,
                heavy_jobs: 0,
            },
            Role::Researcher => Quota {
                jobs: 2,
                heavy_jobs: 1,
            },
            Role::Admin => Quota {
                jobs: 4,
                heavy_jobs: 1,
            },
        }
    }
}

/// One user of the file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UserEntry {
    pub name: String,
    pub role: Role,
    /// Lower-case hex SHA-256 of the token.
    pub token_sha256: String,
}

/// The file's content.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TokenFile {
    /// Heavy jobs queued or running at once on the whole server.
    #[serde(default = "default_heavy_at_once")]
    pub heavy_jobs_at_once: usize,
    #[serde(default)]
    pub users: Vec<UserEntry>,
    /// Per role name, overriding [`Quota::default_for`].
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub quotas: BTreeMap<String, Quota>,
}

fn default_heavy_at_once() -> usize {
    1
}

impl Default for TokenFile {
    fn default() -> Self {
        TokenFile {
            heavy_jobs_at_once: default_heavy_at_once(),
            users: Vec::new(),
            quotas: BTreeMap::new(),
        }
    }
}

/// The SHA-256 of a token, as 32 bytes.
pub fn digest(token: &str) -> [u8; 32] {
    Sha256::digest(token.as_bytes()).into()
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// 32 bytes from lower-case hex, or None.
pub fn unhex(text: &str) -> Option<[u8; 32]> {
    if text.len() != 64 || !text.bytes().all(|c| c.is_ascii_hexdigit()) {
        return None;
    }
    let mut out = [0u8; 32];
    for (i, o) in out.iter_mut().enumerate() {
        *o = u8::from_str_radix(&text[2 * i..2 * i + 2], 16).ok()?;
    }
    Some(out)
}

/// A fresh token: `dammp_` and 256 random bits in hex (the thread's generator, seeded
/// from the operating system).
pub fn new_token() -> String {
    let mut bytes = [0u8; 32];
    rand::rng().fill_bytes(&mut bytes);
    format!("dammp_{}", hex(&bytes))
}

fn is_json(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("json"))
}

impl TokenFile {
    /// Reads and checks a token file: unique valid names, well-formed hashes.
    pub fn load(path: &Path) -> Result<TokenFile, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read the token file {}: {e}", path.display()))?;
        let file: TokenFile = if is_json(path) {
            serde_json::from_str(&text).map_err(|e| e.to_string())
        } else {
            toml::from_str(&text).map_err(|e| e.to_string())
        }
        .map_err(|e| format!("the token file {} is not valid: {e}", path.display()))?;
        file.check()
            .map_err(|e| format!("the token file {}: {e}", path.display()))?;
        Ok(file)
    }

    fn check(&self) -> Result<(), String> {
        let mut seen = std::collections::HashSet::new();
        for u in &self.users {
            check_name("user name", &u.name)?;
            if !seen.insert(u.name.as_str()) {
                return Err(format!("user {:?} is listed twice", u.name));
            }
            if unhex(&u.token_sha256).is_none() {
                return Err(format!(
                    "user {:?}: token_sha256 must be 64 hex digits (the SHA-256 of the token)",
                    u.name
                ));
            }
        }
        for role in self.quotas.keys() {
            role.parse::<Role>().map_err(|e| format!("quotas: {e}"))?;
        }
        let mut hashes = std::collections::HashSet::new();
        for u in &self.users {
            if !hashes.insert(u.token_sha256.to_ascii_lowercase()) {
                return Err(format!(
                    "user {:?} shares its token with another user",
                    u.name
                ));
            }
        }
        Ok(())
    }

    /// The quota of a role.
    pub fn quota(&self, role: Role) -> Quota {
        self.quotas
            .get(role.name())
            .copied()
            .unwrap_or_else(|| Quota::default_for(role))
    }

    /// Adds a user (or gives an existing one a new role and token) and answers the
    /// token, which is not stored anywhere.
    pub fn add_user(&mut self, name: &str, role: Role) -> Result<String, String> {
        check_name("user name", name)?;
        let token = new_token();
        let entry = UserEntry {
            name: name.to_string(),
            role,
            token_sha256: hex(&digest(&token)),
        };
        match self.users.iter_mut().find(|u| u.name == name) {
            Some(u) => *u = entry,
            None => self.users.push(entry),
        }
        Ok(token)
    }

    /// Writes the file (TOML, or JSON for `.json`) through a temporary file and a
    /// rename, readable by its owner only.
    pub fn save(&self, path: &Path) -> Result<(), String> {
        let text = if is_json(path) {
            serde_json::to_string_pretty(self).map_err(|e| e.to_string())?
        } else {
            let body = toml::to_string_pretty(self).map_err(|e| e.to_string())?;
            format!(
                "# Users of `dammp serve --tokens` (SHA-256 of each token, never the token) and\n\
                 # job quotas per role ([quotas.researcher] jobs = 2, heavy_jobs = 1).\n\
                 # `dammp add-user` adds a user and prints its token once.\n\n{body}"
            )
        };
        let tmp = path.with_extension("tmp");
        std::fs::write(&tmp, text).map_err(|e| format!("cannot write {}: {e}", tmp.display()))?;
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let _ = std::fs::set_permissions(&tmp, std::fs::Permissions::from_mode(0o600));
        }
        std::fs::rename(&tmp, path).map_err(|e| format!("cannot write {}: {e}", path.display()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sha256_matches_the_standard_vector() {
        // FIPS 180-2, appendix B.1.
        assert_eq!(
            hex(&digest("abc")),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
        assert_eq!(unhex(&hex(&digest("abc"))), Some(digest("abc")));
        assert_eq!(unhex("zz"), None);
    }

    #[test]
    fn add_save_load_round_trips_in_both_formats() {
        let dir = tempfile::tempdir().unwrap();
        for name in ["tokens.toml", "tokens.json"] {
            let path = dir.path().join(name);
            let mut file = TokenFile::default();
            let t1 = file.add_user("ann", Role::Researcher).unwrap();
            let t2 = file.add_user("bob", Role::Viewer).unwrap();
            assert_ne!(t1, t2);
            assert!(t1.starts_with("dammp_") && t1.len() == 70);
            file.save(&path).unwrap();
            let text = std::fs::read_to_string(&path).unwrap();
            assert!(!text.contains(&t1), "the token itself is never written");
            let back = TokenFile::load(&path).unwrap();
            assert_eq!(back, file);
            assert_eq!(
                back.quota(Role::Researcher),
                Quota::default_for(Role::Researcher)
            );
            assert_eq!(unhex(&back.users[0].token_sha256), Some(digest(&t1)));
        }
    }

    #[test]
    fn bad_files_are_refused_with_the_reason() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.toml");
        let h = "a".repeat(64);
        for (text, needle) in [
            (format!("[[users]]\nname = \"ann\"\nrole = \"boss\"\ntoken_sha256 = \"{h}\"\n"), "boss"),
            ("[[users]]\nname = \"ann\"\nrole = \"admin\"\ntoken_sha256 = \"12\"\n".to_string(), "64 hex"),
            (format!("[[users]]\nname = \"ann\"\nrole = \"admin\"\ntoken_sha256 = \"{h}\"\n[[users]]\nname = \"ann\"\nrole = \"viewer\"\ntoken_sha256 = \"{}\"\n", "b".repeat(64)), "twice"),
            (format!("[[users]]\nname = \"ann\"\nrole = \"admin\"\ntoken_sha256 = \"{h}\"\n[[users]]\nname = \"bob\"\nrole = \"viewer\"\ntoken_sha256 = \"{h}\"\n"), "shares"),
            ("colour = 1\n".to_string(), "colour"),
            ("[quotas.boss]\njobs = 1\nheavy_jobs = 0\n".to_string(), "boss"),
        ] {
            std::fs::write(&path, &text).unwrap();
            let e = TokenFile::load(&path).unwrap_err();
            assert!(e.contains(needle), "{e} should name {needle}");
        }
    }
}
