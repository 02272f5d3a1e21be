//! How long work reports while it runs: progress bars on the terminal, or one JSON
//! object per line on standard output (`--json`; the job runner reads these lines as a
//! job's progress and losses).

use dammp_shared::events::ProgressEvent;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Where the progress of a command goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Progress {
    /// Bars on standard error, nothing on standard output.
    Terminal,
    /// Events as JSON lines on standard output, no bars.
    JsonLines,
}

impl Progress {
    /// The progress of a command run with or without `--json`.
    pub fn for_json(as_json: bool) -> Self {
        if as_json {
            Progress::JsonLines
        } else {
            Progress::Terminal
        }
    }

    pub fn is_json(self) -> bool {
        self == Progress::JsonLines
    }

    /// A bar of `len` steps drawn with `template` (indicatif's syntax), hidden with
    /// JSON lines.
    pub fn bar(self, len: usize, template: &str) -> ProgressBar {
        let bar = ProgressBar::with_draw_target(Some(len as u64), ProgressDrawTarget::stderr());
        if self.is_json() {
            bar.set_draw_target(ProgressDrawTarget::hidden());
        }
        bar.set_style(ProgressStyle::with_template(template).expect("valid template"));
        bar
    }

    /// One event (`{"event": ...}`), written only with JSON lines.
    pub fn event(self, event: ProgressEvent) {
        if self.is_json() {
            write_line(serde_json::to_string(&event).expect("plain data"));
        }
    }

    /// A stage starting: an event `{"event": "stage", "message": what}` with JSON
    /// lines, `PREFIX: what` on standard error otherwise.
    pub fn stage(self, prefix: &str, what: &str) {
        if self.is_json() {
            let event = ProgressEvent::Stage {
                message: what.to_string(),
            };
            write_line(serde_json::to_string(&event).expect("plain data"));
        } else {
            use std::io::Write;
            let _ = writeln!(std::io::stderr(), "{prefix}: {what}");
        }
    }
}

/// Writes one line to standard output. A reader that went away (`dammp ... | head`)
/// is not an error of the command: the line is dropped.
pub fn write_line(line: impl std::fmt::Display) {
    use std::io::Write;
    let _ = writeln!(std::io::stdout().lock(), "{line}");
}
