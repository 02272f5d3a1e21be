//! URL per view: the location hash names the view and what it shows, so a trial or a
//! model's latent space can be linked (`#/trial/12`, `#/latent/quick`, `#/jobs`).

/// What the page has selected: one dataset throw or one stored trial. Every view shows
/// the same selection (the 3D scene plays it, the plots draw it, the latent and
/// landing views highlight it) and the location hash keeps it.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum Selection {
    #[default]
    None,
    Throw {
        dataset: String,
        index: i64,
    },
    Trial(i64),
}

impl Selection {
    /// The trial's id, if a trial is selected.
    pub fn trial(&self) -> Option<i64> {
        match self {
            Selection::Trial(id) => Some(*id),
            _ => None,
        }
    }

    /// Short words for captions ("trial 12", "throw 5 of browser").
    pub fn describe(&self) -> String {
        match self {
            Selection::None => "nothing selected".into(),
            Selection::Throw { dataset, index } => format!("throw {index} of {dataset}"),
            Selection::Trial(id) => format!("trial {id}"),
        }
    }

    fn query(&self) -> String {
        match self {
            Selection::None => String::new(),
            Selection::Throw { dataset, index } => format!("?throw={}/{index}", encode(dataset)),
            Selection::Trial(id) => format!("?trial={id}"),
        }
    }

    fn parse_query(q: &str) -> Selection {
        let (key, value) = q.split_once('=').unwrap_or((q, ""));
        match key {
            "trial" => value
                .parse()
                .map(Selection::Trial)
                .unwrap_or(Selection::None),
            "throw" => match value.rsplit_once('/') {
                Some((ds, i)) if !ds.is_empty() => i
                    .parse()
                    .map(|index| Selection::Throw {
                        dataset: decode(ds),
                        index,
                    })
                    .unwrap_or(Selection::None),
                _ => Selection::None,
            },
            _ => Selection::None,
        }
    }
}

/// Every view of the page and its argument.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum View {
    /// The 3D scene.
    #[default]
    Scene,
    Latent {
        model: Option<String>,
    },
    Plots,
    Landings,
    Jobs,
    Browser,
    Reports,
}

/// A place on the page: the view shown and the selection.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Route {
    pub view: View,
    pub selection: Selection,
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
    pub fn new(view: View, selection: Selection) -> Route {
        Route { view, selection }
    }

    /// Parses a location hash (with or without the leading `#`):
    /// `#/VIEW[/MODEL][?trial=ID | ?throw=DATASET/INDEX]`, and the short forms of the
    /// 3D scene `#/trial/ID` and `#/throw/DATASET/INDEX`. Unknown or malformed hashes
    /// give the default view; a malformed selection gives none.
    pub fn parse(hash: &str) -> Route {
        let h = hash.trim_start_matches('#').trim_start_matches('/');
        let (path, query) = h.split_once('?').unwrap_or((h, ""));
        let parts: Vec<&str> = path.split('/').filter(|s| !s.is_empty()).collect();
        let id = |i: usize| parts.get(i).and_then(|s| s.parse::<i64>().ok());
        let name = |i: usize| parts.get(i).map(|s| decode(s));
        let mut selection = Selection::parse_query(query);
        let view = match parts.first().copied() {
            Some("trial") => {
                if let Some(t) = id(1) {
                    selection = Selection::Trial(t);
                }
                View::Scene
            }
            Some("throw") => match (name(1), id(2)) {
                (Some(dataset), Some(index)) => {
                    selection = Selection::Throw { dataset, index };
                    View::Scene
                }
                _ => View::Scene,
            },
            Some("scene") => View::Scene,
            Some("latent") => View::Latent { model: name(1) },
            Some("plots") => {
                if let Some(t) = id(1) {
                    selection = Selection::Trial(t);
                }
                View::Plots
            }
            Some("landings") => View::Landings,
            Some("jobs") => View::Jobs,
            Some("browser") => View::Browser,
            Some("reports") => View::Reports,
            _ => View::Scene,
        };
        Route { view, selection }
    }

    /// The hash for this route (the inverse of `parse`).
    pub fn hash(&self) -> String {
        let q = self.selection.query();
        match (&self.view, &self.selection) {
            (View::Scene, Selection::Trial(t)) => format!("#/trial/{t}"),
            (View::Scene, Selection::Throw { dataset, index }) => {
                format!("#/throw/{}/{index}", encode(dataset))
            }
            (View::Scene, Selection::None) => "#/scene".into(),
            (View::Latent { model: Some(m) }, _) => format!("#/latent/{}{q}", encode(m)),
            (View::Latent { model: None }, _) => format!("#/latent{q}"),
            (v, _) => format!("#/{}{q}", v.name()),
        }
    }

    /// The navigation entry (first element of `VIEWS`) this route belongs to.
    pub fn view(&self) -> &'static str {
        self.view.name()
    }
}

impl View {
    pub fn name(&self) -> &'static str {
        match self {
            View::Scene => "scene",
            View::Latent { .. } => "latent",
            View::Plots => "plots",
            View::Landings => "landings",
            View::Jobs => "jobs",
            View::Browser => "browser",
            View::Reports => "reports",
        }
    }

    /// The view named `name` (a `VIEWS` entry) without arguments.
    pub fn named(name: &str) -> Option<View> {
        Some(match name {
            "scene" => View::Scene,
            "latent" => View::Latent { model: None },
            "plots" => View::Plots,
            "landings" => View::Landings,
            "jobs" => View::Jobs,
            "browser" => View::Browser,
            "reports" => View::Reports,
            _ => return None,
        })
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

    fn throw(ds: &str, i: i64) -> Selection {
        Selection::Throw {
            dataset: ds.into(),
            index: i,
        }
    }

    #[test]
    fn every_route_round_trips_through_its_hash() {
        let views = [
            View::Scene,
            View::Latent {
                model: Some("quick/α".into()),
            },
            View::Latent { model: None },
            View::Plots,
            View::Landings,
            View::Jobs,
            View::Browser,
            View::Reports,
        ];
        let selections = [Selection::None, Selection::Trial(12), throw("my set/2", 7)];
        for v in &views {
            for s in &selections {
                let r = Route::new(v.clone(), s.clone());
                assert_eq!(Route::parse(&r.hash()), r, "{}", r.hash());
            }
        }
        for (name, _) in VIEWS {
            assert_eq!(View::named(name).unwrap().name(), name);
        }
    }

    #[test]
    fn short_forms_and_selections_parse() {
        assert_eq!(
            Route::parse("#/trial/12"),
            Route::new(View::Scene, Selection::Trial(12))
        );
        assert_eq!(
            Route::parse("#/throw/a%20b/3"),
            Route::new(View::Scene, throw("a b", 3))
        );
        assert_eq!(
            Route::parse("#/plots/4"),
            Route::new(View::Plots, Selection::Trial(4))
        );
        assert_eq!(
            Route::parse("#/landings?trial=9"),
            Route::new(View::Landings, Selection::Trial(9))
        );
        assert_eq!(
            Route::parse("#/latent/m?throw=ds/5").selection,
            throw("ds", 5)
        );
        assert_eq!(
            Route::new(View::Scene, Selection::Trial(3)).hash(),
            "#/trial/3"
        );
    }

    #[test]
    fn malformed_hashes_fall_back_to_the_scene() {
        assert_eq!(Route::parse(""), Route::default());
        assert_eq!(Route::parse("#/nonsense/1"), Route::default());
        assert_eq!(Route::parse("#/trial/abc"), Route::default());
        assert_eq!(Route::parse("#/throw/x"), Route::default());
        assert_eq!(Route::parse("#/jobs?trial=x").selection, Selection::None);
        assert_eq!(Route::parse("#/jobs?throw=/4").selection, Selection::None);
        assert_eq!(Route::parse("#/jobs?what=4").selection, Selection::None);
        assert_eq!(decode("a%2"), "a%2");
        assert_eq!(decode("%41%zz"), "A%zz");
    }
}
