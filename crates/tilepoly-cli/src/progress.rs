//! The progress line on standard error (`docs/cli.md`, "Progress"): what the
//! run is doing and for how long, drawn only when standard error is a terminal
//! and the run has taken more than a second; cleared when the run ends.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::borrow::Cow;
use std::io::IsTerminal;
use std::sync::{Arc, Mutex};
use std::time::Duration;

/// How long a run goes before its progress line appears (ms), unless
/// `TILEPOLY_PROGRESS_AFTER_MS` says otherwise.
const AFTER_MS: u64 = 1000;

/// A run's progress line. Dropping it clears the line.
pub struct Progress {
    bar: ProgressBar,
    /// Set when the run ends, so that a late timer does not draw the line.
    done: Arc<Mutex<bool>>,
}

impl Progress {
    /// Starts the timer; nothing is drawn unless standard error is a terminal.
    pub fn start() -> Progress {
        let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::hidden());
        if let Ok(style) = ProgressStyle::with_template("tilepoly: {spinner} {msg} ({elapsed})") {
            bar.set_style(style);
        }
        let done = Arc::new(Mutex::new(false));
        if std::io::stderr().is_terminal() {
            let after = std::env::var("TILEPOLY_PROGRESS_AFTER_MS")
                .ok()
                .and_then(|v| v.parse().ok())
                .unwrap_or(AFTER_MS);
            let (bar, done) = (bar.clone(), done.clone());
            std::thread::spawn(move || {
                std::thread::sleep(Duration::from_millis(after));
                let done = done.lock().unwrap_or_else(|e| e.into_inner());
                if !*done {
                    bar.set_draw_target(ProgressDrawTarget::stderr());
                    bar.enable_steady_tick(Duration::from_millis(100));
                }
            });
        }
        Progress { bar, done }
    }

    /// What the run is doing now.
    pub fn stage(&self, what: impl Into<Cow<'static, str>>) {
        self.bar.set_message(what);
    }

    /// Prints a line on standard error without tearing the progress line.
    pub fn eprintln(&self, line: &str) {
        self.bar.suspend(|| eprintln!("{line}"));
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        *self.done.lock().unwrap_or_else(|e| e.into_inner()) = true;
        self.bar.finish_and_clear();
    }
}
