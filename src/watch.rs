//! The file watcher: notify on whole directories (so editors' atomic saves are seen), a short
//! debounce, and one callback per burst with the paths that changed.
//!
//! Directories, not files, are watched: a vim or JetBrains save renames the old file away and
//! a watch on the file itself goes silent after the first save. Access and remove events are
//! dropped (a delete followed by a recreate reloads once, on the recreate). Whether a path
//! matters, and whether its content really changed, is the receiver's business.

use notify::{EventKind, RecommendedWatcher, RecursiveMode, Watcher as _};
use std::collections::BTreeSet;
use std::path::PathBuf;
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// Quiet time that closes a burst. inotify delivers a save's events within a millisecond, so
/// this only has to outlast one editor's multi-step save.
pub const DEBOUNCE: Duration = Duration::from_millis(8);
/// A burst that never goes quiet (a script saving in a loop) is still delivered this often.
pub const MAX_DELAY: Duration = Duration::from_millis(150);
/// Saves that come back within this time of the last delivery are a rapid-fire series
/// (a formatter, a script): they wait for [`BURST_QUIET`] instead, so a hundred saves a
/// second cost a handful of compiles, while a lone save still goes out after [`DEBOUNCE`].
pub const BURST_WINDOW: Duration = Duration::from_millis(100);
pub const BURST_QUIET: Duration = Duration::from_millis(40);

/// One delivered burst: the paths touched and when its first event arrived.
#[derive(Debug, Clone)]
pub struct Batch {
    pub paths: Vec<PathBuf>,
    pub first_event: Instant,
}

pub struct Watcher {
    _watcher: RecommendedWatcher,
    pub dirs: Vec<PathBuf>,
}

#[derive(Debug, thiserror::Error)]
#[error("{path}: cannot watch: {reason}")]
pub struct WatchError {
    pub path: String,
    pub reason: String,
}

impl Watcher {
    /// Watches `dirs` (non-recursively); `sink` is called from a background thread with
    /// each debounced batch.
    pub fn start(
        dirs: Vec<PathBuf>,
        debounce: Duration,
        sink: impl Fn(Batch) + Send + 'static,
    ) -> Result<Watcher, WatchError> {
        let (tx, rx) = mpsc::channel::<(Instant, Vec<PathBuf>)>();
        let mut watcher =
            notify::recommended_watcher(move |res: notify::Result<notify::Event>| match res {
                Ok(event) => {
                    if !matches!(event.kind, EventKind::Access(_) | EventKind::Remove(_)) {
                        let _ = tx.send((Instant::now(), event.paths));
                    }
                }
                Err(e) => log::warn!("file watcher: {e}"),
            })
            .map_err(|e| WatchError {
                path: "<watcher>".into(),
                reason: e.to_string(),
            })?;
        for dir in &dirs {
            watcher
                .watch(dir, RecursiveMode::NonRecursive)
                .map_err(|e| WatchError {
                    path: dir.display().to_string(),
                    reason: e.to_string(),
                })?;
        }
        std::thread::Builder::new()
            .name("relief-watch".into())
            .spawn(move || debounce_loop(rx, debounce, sink))
            .map_err(|e| WatchError {
                path: "<watcher>".into(),
                reason: e.to_string(),
            })?;
        Ok(Watcher {
            _watcher: watcher,
            dirs,
        })
    }
}

/// Collects events until `quiet` passes without one (or MAX_DELAY since the first), then
/// delivers them as one batch. Ends when the watcher is dropped.
fn debounce_loop(
    rx: mpsc::Receiver<(Instant, Vec<PathBuf>)>,
    debounce: Duration,
    sink: impl Fn(Batch),
) {
    let mut last_delivery: Option<Instant> = None;
    while let Ok((first_event, paths)) = rx.recv() {
        let rapid = last_delivery.is_some_and(|t| first_event.duration_since(t) < BURST_WINDOW);
        let quiet = if rapid {
            BURST_QUIET.max(debounce)
        } else {
            debounce
        };
        let mut set: BTreeSet<PathBuf> = paths.into_iter().collect();
        loop {
            let waited = first_event.elapsed();
            if waited >= MAX_DELAY {
                break;
            }
            match rx.recv_timeout(quiet.min(MAX_DELAY - waited)) {
                Ok((_, more)) => set.extend(more),
                Err(mpsc::RecvTimeoutError::Timeout) => break,
                Err(mpsc::RecvTimeoutError::Disconnected) => {
                    sink(Batch {
                        paths: set.into_iter().collect(),
                        first_event,
                    });
                    return;
                }
            }
        }
        sink(Batch {
            paths: set.into_iter().collect(),
            first_event,
        });
        last_delivery = Some(Instant::now());
    }
}
