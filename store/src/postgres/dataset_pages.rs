//! Pages of a dataset's throws in PostgreSQL, filtered by target distance.

use ::postgres::fallible_iterator::FallibleIterator;

use super::{big, blocking, PgStore};
use crate::dataset_pages::ParamRow;
use crate::prelude::{DatasetPageStore, DatasetStore};
use crate::{decode_f64s, StoreError, ThrowSummary};

impl DatasetPageStore for PgStore {
    fn throw_page(
        &self,
        name: &str,
        offset: usize,
        limit: usize,
        r_min: Option<f64>,
        r_max: Option<f64>,
    ) -> Result<(usize, Vec<ThrowSummary>), StoreError> {
        blocking(|| {
            self.dataset(name)?;
            let lo = r_min.map_or(-1.0, |r| r * r);
            let hi = r_max.map_or(f64::MAX, |r| r * r);
            let cond =
                "dataset = $1 AND target_x * target_x + target_y * target_y BETWEEN $2 AND $3";
            let total: i64 = self
                .db()
                .query_one(
                    &format!("SELECT COUNT(*) FROM throws WHERE {cond}"),
                    &[&name, &lo, &hi],
                )?
                .try_get(0)?;
            let rows = self.db().query(
                &format!(
                    "SELECT idx, target_x, target_y, steps, stable FROM throws WHERE {cond}
                     ORDER BY idx LIMIT $4 OFFSET $5"
                ),
                &[&name, &lo, &hi, &big(limit), &big(offset)],
            )?;
            let page = rows
                .iter()
                .map(|r| {
                    let (x, y): (f64, f64) = (r.try_get(1)?, r.try_get(2)?);
                    Ok(ThrowSummary {
                        index: r.try_get::<_, i64>(0)? as usize,
                        target: [x, y],
                        r: x.hypot(y),
                        steps: r.try_get::<_, i64>(3)? as usize,
                        stable: r.try_get(4)?,
                    })
                })
                .collect::<Result<_, StoreError>>()?;
            Ok((total as usize, page))
        })
    }

    /// Rows stream from the server as they are decoded, so a large dataset is held
    /// once, as floats.
    fn all_params(&self, name: &str) -> Result<Vec<ParamRow>, StoreError> {
        blocking(|| {
            self.dataset(name)?;
            let mut db = self.db();
            let mut rows = db.query_raw(
                "SELECT idx, target_x, target_y, params FROM throws WHERE dataset = $1 ORDER BY idx",
                [name],
            )?;
            let mut out = Vec::new();
            while let Some(r) = rows.next()? {
                out.push((
                    r.try_get::<_, i64>(0)? as usize,
                    [r.try_get(1)?, r.try_get(2)?],
                    decode_f64s(r.try_get(3)?)?,
                ));
            }
            Ok(out)
        })
    }
}
