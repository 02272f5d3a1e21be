//! Paging through a dataset's throws with a filter on target distance, for browsers
//! of large datasets (the whole dataset is never loaded).

use rusqlite::params;

use super::prelude::DatasetStore;
use super::{decode_f64s, Store, StoreError};

pub use dammp_shared::api::ThrowSummary;

/// One throw of a dataset: index, target [x, y] and parameter vector.
pub type ParamRow = (usize, [f64; 2], Vec<f64>);

/// Pages of a dataset's throws for browsers of large datasets.
pub trait DatasetPageStore {
    /// Throws whose target distance lies in [r_min, r_max] (either bound optional), in
    /// index order, and the number that match in all.
    fn throw_page(
        &self,
        name: &str,
        offset: usize,
        limit: usize,
        r_min: Option<f64>,
        r_max: Option<f64>,
    ) -> Result<(usize, Vec<ThrowSummary>), StoreError>;

    /// Every throw's index, target and parameter vector, in index order (for exports
    /// and latent projections; 90 000 throws are about 140 MB as f64).
    fn all_params(&self, name: &str) -> Result<Vec<ParamRow>, StoreError>;
}

impl DatasetPageStore for Store {
    fn throw_page(
        &self,
        name: &str,
        offset: usize,
        limit: usize,
        r_min: Option<f64>,
        r_max: Option<f64>,
    ) -> Result<(usize, Vec<ThrowSummary>), StoreError> {
        self.dataset(name)?;
        let lo = r_min.map_or(-1.0, |r| r * r);
        let hi = r_max.map_or(f64::MAX, |r| r * r);
        let cond = "dataset = ?1 AND target_x * target_x + target_y * target_y BETWEEN ?2 AND ?3";
        let total: i64 = self.conn().query_row(
            &format!("SELECT COUNT(*) FROM throws WHERE {cond}"),
            params![name, lo, hi],
            |r| r.get(0),
        )?;
        let mut stmt = self.conn().prepare(&format!(
            "SELECT idx, target_x, target_y, steps, stable FROM throws WHERE {cond}
             ORDER BY idx LIMIT ?4 OFFSET ?5"
        ))?;
        let rows = stmt.query_map(params![name, lo, hi, limit as i64, offset as i64], |r| {
            let (x, y): (f64, f64) = (r.get(1)?, r.get(2)?);
            Ok(ThrowSummary {
                index: r.get::<_, i64>(0)? as usize,
                target: [x, y],
                r: x.hypot(y),
                steps: r.get::<_, i64>(3)? as usize,
                stable: r.get(4)?,
            })
        })?;
        Ok((total as usize, rows.collect::<rusqlite::Result<_>>()?))
    }

    fn all_params(&self, name: &str) -> Result<Vec<ParamRow>, StoreError> {
        self.dataset(name)?;
        let mut stmt = self.conn().prepare(
            "SELECT idx, target_x, target_y, params FROM throws WHERE dataset = ?1 ORDER BY idx",
        )?;
        let rows = stmt.query_map(params![name], |r| {
            Ok((
                r.get::<_, i64>(0)? as usize,
                [r.get::<_, f64>(1)?, r.get::<_, f64>(2)?],
                r.get::<_, Vec<u8>>(3)?,
            ))
        })?;
        let mut out = Vec::new();
        for row in rows {
            let (i, t, blob) = row?;
            out.push((i, t, decode_f64s(&blob)?));
        }
        Ok(out)
    }
}
