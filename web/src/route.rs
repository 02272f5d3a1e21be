//! URL per view: the location hash names the view and what it shows, so a trial or a
//! model's latent space can be linked (`#/trial/12`, `#/latent/quick`, `#/jobs`).

/// Every view of the page and its argument.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Route {
    /// The 3D scene, empty or with a stored trial.
    Scene {
        trial: Option<i64>,
    },
    /// A dataset throw opened in the 3D view.
    DatasetThrow {
        dataset: String,
        index: i64,
    },
    Latent {
        model: Option<String>,
    },
    Plots {
        trial: Option<i64>,
    },
    Landings,
    Jobs,
    Browser,
    Reports,
}

impl Default for Route {
    fn default() -> Self {
        Route::Scene { trial: None }
    }
}

/// Names of the views in the navigation bar order with their hash prefix.
pub const VIEWS: [(&str, &str); 7] = [
    ("scene", "3D scene"),
    ("latent", "Latent space"),
    ("plots", "Trajectories"),
    ("landings", "Landings"),
    ("jobs", "Jobs"),
    ("browser", "Datasets & trials"),
    ("reports", "Reports"),
];

impl Route {
    /// Parses a location hash (with or without the leading `#`). Unknown or malformed
    /// hashes give the default view.
    pub fn parse(hash: &str) -> Route {
        let h = hash.trim_start_matches('#').trim_start_matches('/');
        let parts: Vec<&str> = h.split('/').filter(|s| !s.is_empty()).collect();
        let id = |i: usize| parts.get(i).and_then(|s| s.parse::<i64>().ok());
        let name = |i: usize| parts.get(i).map(|s| decode(s));
        match parts.first().copied() {
            Some("trial") | Some("scene") => Route::Scene { trial: id(1) },
            Some("throw") => match (name(1), id(2)) {
                (Some(dataset), Some(index)) => Route::DatasetThrow { dataset, index },
                _ => Route::default(),
            },
            Some("latent") => Route::Latent { model: name(1) },
            Some("plots") => Route::Plots { trial: id(1) },
            Some("landings") => Route::Landings,
            Some("jobs") => Route::Jobs,
            Some("browser") => Route::Browser,
            Some("reports") => Route::Reports,
            _ => Route::default(),
        }
    }

    /// The hash for this route (the inverse of `parse`).
    pub fn hash(&self) -> String {
        match self {
            Route::Scene { trial: Some(t) } => format!("#/trial/{t}"),
            Route::Scene { trial: None } => "#/scene".into(),
            Route::DatasetThrow { dataset, index } => {
                format!("#/throw/{}/{index}", encode(dataset))
            }
            Route::Latent { model: Some(m) } => format!("#/latent/{}", encode(m)),
            Route::Latent { model: None } => "#/latent".into(),
            Route::Plots { trial: Some(t) } => format!("#/plots/{t}"),
            Route::Plots { trial: None } => "#/plots".into(),
            Route::Landings => "#/landings".into(),
            Route::Jobs => "#/jobs".into(),
            Route::Browser => "#/browser".into(),
            Route::Reports => "#/reports".into(),
        }
    }

    /// The navigation entry (first element of `VIEWS`) this route belongs to.
    pub fn view(&self) -> &'static str {
        match self {
            Route::Scene { .. } | Route::DatasetThrow { .. } => "scene",
            Route::Latent { .. } => "latent",
            Route::Plots { .. } => "plots",
            Route::Landings => "landings",
            Route::Jobs => "jobs",
            Route::Browser => "browser",
            Route::Reports => "reports",
        }
    }
}

/// Percent-encodes everything but unreserved characters (names may hold spaces).
pub fn encode(s: &str) -> String {
    let mut out = String::new();
    for b in s.bytes() {
        if b.is_ascii_alphanumeric() || b"-_.~".contains(&b) {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

/// Decodes `%XX` escapes; malformed escapes are kept as they are.
pub fn decode(s: &str) -> String {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' && i + 2 < b.len() {
            let hex = |c: u8| (c as char).to_digit(16);
            if let (Some(h), Some(l)) = (hex(b[i + 1]), hex(b[i + 2])) {
                out.push((h * 16 + l) as u8);
                i += 3;
                continue;
            }
        }
        out.push(b[i]);
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_route_round_trips_through_its_hash() {
        let routes = [
            Route::Scene { trial: None },
            Route::Scene { trial: Some(12) },
            Route::DatasetThrow {
                dataset: "my set".into(),
                index: 7,
            },
            Route::Latent {
                model: Some("quick/α".into()),
            },
            Route::Latent { model: None },
            Route::Plots { trial: Some(3) },
            Route::Plots { trial: None },
            Route::Landings,
            Route::Jobs,
            Route::Browser,
            Route::Reports,
        ];
        for r in routes {
            assert_eq!(Route::parse(&r.hash()), r, "{}", r.hash());
        }
    }

    #[test]
    fn malformed_hashes_fall_back_to_the_scene() {
        assert_eq!(Route::parse(""), Route::default());
        assert_eq!(Route::parse("#/nonsense/1"), Route::default());
        assert_eq!(Route::parse("#/trial/abc"), Route::Scene { trial: None });
        assert_eq!(Route::parse("#/throw/x"), Route::default());
        assert_eq!(decode("a%2"), "a%2");
        assert_eq!(decode("%41%zz"), "A%zz");
    }
}
