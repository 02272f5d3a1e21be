//! Reports: the reproduce reports' markdown (tables of success rates and errors)
//! rendered as HTML.

use super::{dom, http};
use crate::api::ReportList;
use crate::markdown::{escape, to_html, utc_time};

pub fn refresh() {
    wasm_bindgen_futures::spawn_local(async {
        match http::get::<ReportList>("/api/reports").await {
            Ok(list) if list.reports.is_empty() => dom::set_html(
                "reports",
                "<p>No reports yet: run the pipeline and <code>dammp reproduce</code>.</p>",
            ),
            Ok(list) => {
                let html: String = list
                    .reports
                    .iter()
                    .map(|r| {
                        format!(
                            "<article><h2>{}</h2><small>written {}</small>{}</article>",
                            escape(&r.name),
                            utc_time(r.modified_unix_s),
                            to_html(&r.markdown)
                        )
                    })
                    .collect();
                dom::set_html("reports", &html);
            }
            Err(e) => dom::set_html("reports", &format!("<p class=\"error\">{}</p>", escape(&e))),
        }
    });
}
