//! Renders the reproduce report's markdown as HTML: headings, pipe tables and
//! paragraphs, which is all the report uses. Every text is HTML-escaped.

/// Escapes `&`, `<`, `>` and quotes.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn cells(line: &str) -> Vec<String> {
    let t = line.trim().trim_start_matches('|').trim_end_matches('|');
    t.split('|').map(|c| c.trim().to_string()).collect()
}

fn is_separator(line: &str) -> bool {
    let c = cells(line);
    !c.is_empty()
        && c.iter()
            .all(|c| !c.is_empty() && c.chars().all(|ch| matches!(ch, '-' | ':' | ' ')))
}

fn inline(s: &str) -> String {
    // `code` and **bold**, the two inline forms the report uses.
    let mut out = String::new();
    let esc = escape(s);
    let mut code = false;
    for (i, part) in esc.split('`').enumerate() {
        if i > 0 {
            out.push_str(if code { "</code>" } else { "<code>" });
            code = !code;
        }
        out.push_str(part);
    }
    let mut bold = String::new();
    for (i, part) in out.split("**").enumerate() {
        if i > 0 {
            bold.push_str(if i % 2 == 1 { "<b>" } else { "</b>" });
        }
        bold.push_str(part);
    }
    bold
}

fn table(rows: &[&str]) -> String {
    let mut html = String::from("<table class=\"report\"><thead><tr>");
    for c in cells(rows[0]) {
        html.push_str(&format!("<th>{}</th>", inline(&c)));
    }
    html.push_str("</tr></thead><tbody>");
    for r in &rows[2..] {
        html.push_str("<tr>");
        for c in cells(r) {
            html.push_str(&format!("<td>{}</td>", inline(&c)));
        }
        html.push_str("</tr>");
    }
    html.push_str("</tbody></table>");
    html
}

/// Converts the markdown to HTML.
pub fn to_html(md: &str) -> String {
    let lines: Vec<&str> = md.lines().collect();
    let mut html = String::new();
    let mut para: Vec<&str> = Vec::new();
    let flush = |para: &mut Vec<&str>, html: &mut String| {
        if !para.is_empty() {
            html.push_str(&format!("<p>{}</p>", inline(&para.join(" "))));
            para.clear();
        }
    };
    let mut i = 0;
    while i < lines.len() {
        let l = lines[i].trim_end();
        if l.trim_start().starts_with('|') && i + 1 < lines.len() && is_separator(lines[i + 1]) {
            flush(&mut para, &mut html);
            let start = i;
            i += 2;
            while i < lines.len() && lines[i].trim_start().starts_with('|') {
                i += 1;
            }
            html.push_str(&table(&lines[start..i]));
            continue;
        }
        let hashes = l.chars().take_while(|c| *c == '#').count();
        if (1..=6).contains(&hashes) && l[hashes..].starts_with(' ') {
            flush(&mut para, &mut html);
            html.push_str(&format!(
                "<h{n}>{}</h{n}>",
                inline(l[hashes..].trim()),
                n = hashes.min(6)
            ));
        } else if l.trim().is_empty() {
            flush(&mut para, &mut html);
        } else {
            para.push(l.trim());
        }
        i += 1;
    }
    flush(&mut para, &mut html);
    html
}

/// A Unix time as `YYYY-MM-DD HH:MM UTC`.
pub fn utc_time(unix_s: u64) -> String {
    let t = dammp_shared::calendar::UtcTime::from_unix(unix_s);
    format!(
        "{:04}-{:02}-{:02} {:02}:{:02} UTC",
        t.year, t.month, t.day, t.hour, t.minute
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unix_times_read_as_utc_dates() {
        assert_eq!(utc_time(0), "1970-01-01 00:00 UTC");
        // 2000-02-29 12:34 UTC (a leap day) and 2026-12-17 10:57 UTC.
        assert_eq!(utc_time(951_827_640), "2000-02-29 12:34 UTC");
        assert_eq!(utc_time(1_797_505_020), "2026-12-17 10:57 UTC");
    }

    #[test]
    fn tables_headings_and_paragraphs() {
        let md = "# Report\n\nSuccess rates of `dammp`:\n\n| method | rate |\n|---|--:|\n| dammp | 0.9 |\n| planning <x> | **1.0** |\n\nend";
        let h = to_html(md);
        assert_eq!(
            h,
            "<h1>Report</h1><p>Success rates of <code>dammp</code>:</p>\
             <table class=\"report\"><thead><tr><th>method</th><th>rate</th></tr></thead>\
             <tbody><tr><td>dammp</td><td>0.9</td></tr><tr><td>planning &lt;x&gt;</td><td><b>1.0</b></td></tr></tbody></table>\
             <p>end</p>"
        );
    }

    #[test]
    fn a_pipe_line_without_separator_is_text() {
        assert_eq!(to_html("| a | b |"), "<p>| a | b |</p>");
    }
}
