//! What relief writes to its stderr in a window test (the file `Window::open_env` sends it
//! to): the lines so far, counts of a text, and bounded waits for a line or for some state of
//! the lines (a count, an order), which the window tests use instead of sleeping.

use super::x11::{Window, STEP_TIMEOUT};
use std::time::{Duration, Instant};

impl Window {
    pub fn stderr(&self) -> String {
        let text = std::fs::read_to_string(&self.stderr_path).unwrap_or_default();
        if text.is_empty() {
            String::new()
        } else {
            format!("\nrelief's stderr:\n{text}")
        }
    }

    /// How many times relief's stderr says `what` so far.
    pub fn logged(&self, what: &str) -> usize {
        std::fs::read_to_string(&self.stderr_path)
            .unwrap_or_default()
            .matches(what)
            .count()
    }

    /// relief's stderr so far, whole lines only: its unbuffered stderr writes a line in pieces.
    pub fn lines(&self) -> Vec<String> {
        let text = std::fs::read_to_string(&self.stderr_path).unwrap_or_default();
        let whole = text.rfind('\n').map_or("", |end| &text[..end]);
        whole.lines().map(str::to_string).collect()
    }

    /// Waits (up to `timeout`) until `ready` holds for relief's stderr lines so far, and
    /// returns them: for an event that is a count of lines, or lines in some order.
    pub fn wait_lines(
        &self,
        what: &str,
        timeout: Duration,
        ready: impl Fn(&[String]) -> bool,
    ) -> Vec<String> {
        let start = Instant::now();
        loop {
            let lines = self.lines();
            if ready(&lines) {
                eprintln!("e2e: stderr {what} after {:.2?}", start.elapsed());
                return lines;
            }
            if start.elapsed() > timeout {
                panic!(
                    "relief's stderr has no {what} within {timeout:?}{}",
                    self.stderr()
                );
            }
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    /// Waits until relief's stderr has a line where `matches` holds, and returns that line.
    pub fn wait_stderr(&self, what: &str, matches: impl Fn(&str) -> bool) -> String {
        self.wait_stderr_within(what, STEP_TIMEOUT, matches)
    }

    /// [`Window::wait_stderr`] for a line that may take longer than a step (a compile that
    /// is slow on purpose, on a loaded machine).
    pub fn wait_stderr_within(
        &self,
        what: &str,
        timeout: Duration,
        matches: impl Fn(&str) -> bool,
    ) -> String {
        let start = Instant::now();
        loop {
            let text = std::fs::read_to_string(&self.stderr_path).unwrap_or_default();
            // Whole lines only: relief's unbuffered stderr writes a line in pieces.
            let whole = text.rfind('\n').map_or("", |end| &text[..end]);
            if let Some(line) = whole.lines().find(|l| matches(l)) {
                eprintln!("e2e: stderr {what}: {line:?} after {:.2?}", start.elapsed());
                return line.to_string();
            }
            if start.elapsed() > timeout {
                panic!(
                    "relief's stderr has no line {what} within {timeout:?}{}",
                    self.stderr()
                );
            }
            std::thread::sleep(Duration::from_millis(20));
        }
    }
}
