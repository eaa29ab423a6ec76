//! The file watcher: notify on whole directories (so editors' atomic saves are seen), a short
//! debounce, and one callback per burst with the paths that changed.
//!
//! Directories, not files, are watched: a vim or JetBrains save renames the old file away and
//! a watch on the file itself goes silent after the first save. Access and remove events are
//! dropped (a delete followed by a recreate reloads once, on the recreate). Whether a path
//! matters, and whether its content really changed, is the receiver's business.

use notify::{EventKind, RecommendedWatcher, RecursiveMode, Watcher as _};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// The debounce's times. relief's own are [`Debounce::EDITOR`]; a test that saves back to
/// back on purpose, one save per handled batch, leaves the rapid-fire rule out.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Debounce {
    /// Quiet time that closes a burst.
    pub quiet: Duration,
    /// The longest a burst is held, however busy: a burst that never goes quiet (a script
    /// saving in a loop) is still delivered this often.
    pub max_delay: Duration,
    /// Events this soon after the last delivery are a rapid-fire series (a formatter, a
    /// script): they wait for `burst_quiet` of quiet instead, so a hundred saves a second
    /// cost a handful of compiles, while a lone save still goes out after `quiet`.
    pub burst_window: Duration,
    pub burst_quiet: Duration,
}

impl Debounce {
    /// The window's. inotify delivers a save's events within a millisecond, so `quiet` only
    /// has to outlast one editor's multi-step save.
    pub const EDITOR: Debounce = Debounce {
        quiet: Duration::from_millis(8),
        max_delay: Duration::from_millis(150),
        burst_window: Duration::from_millis(100),
        burst_quiet: Duration::from_millis(40),
    };

    /// [`Debounce::EDITOR`] without the rapid-fire rule: every burst closes after its
    /// `quiet`.
    pub const NO_RAPID_FIRE: Debounce = Debounce {
        burst_window: Duration::ZERO,
        ..Debounce::EDITOR
    };
}

/// One delivered burst: the paths touched and when its first event arrived.
#[derive(Debug, Clone)]
pub struct Batch {
    pub paths: Vec<PathBuf>,
    pub first_event: Instant,
}

pub struct Watcher {
    watcher: RecommendedWatcher,
    pub dirs: Vec<PathBuf>,
}

#[derive(Debug, thiserror::Error)]
#[error("{path}: cannot watch: {reason}")]
pub struct WatchError {
    pub path: String,
    pub reason: String,
}

impl Watcher {
    /// Watches `dirs`, non-recursively except those also in `recursive` (their subfolders,
    /// also ones made later, are watched too); `sink` is called from a background thread
    /// with each batch of the paths for which `matters` is true, debounced with `debounce` (the
    /// other paths are dropped before the debounce, so they neither make a batch nor keep
    /// one open).
    pub fn start(
        dirs: Vec<PathBuf>,
        recursive: &[PathBuf],
        debounce: Debounce,
        matters: impl Fn(&Path) -> bool + Send + 'static,
        sink: impl Fn(Batch) + Send + 'static,
    ) -> Result<Watcher, WatchError> {
        let (tx, rx) = mpsc::channel::<(Instant, Vec<PathBuf>)>();
        let mut watcher =
            notify::recommended_watcher(move |res: notify::Result<notify::Event>| match res {
                Ok(event) => {
                    if !matches!(event.kind, EventKind::Access(_) | EventKind::Remove(_)) {
                        let paths: Vec<PathBuf> =
                            event.paths.into_iter().filter(|p| matters(p)).collect();
                        if !paths.is_empty() {
                            let _ = tx.send((Instant::now(), paths));
                        }
                    }
                }
                Err(e) => log::warn!("file watcher: {e}"),
            })
            .map_err(|e| WatchError {
                path: "<watcher>".into(),
                reason: e.to_string(),
            })?;
        for dir in &dirs {
            let mode = if recursive.contains(dir) {
                RecursiveMode::Recursive
            } else {
                RecursiveMode::NonRecursive
            };
            watch_dir(&mut watcher, dir, mode)?;
        }
        std::thread::Builder::new()
            .name("relief-watch".into())
            .spawn(move || debounce_loop(rx, debounce, sink))
            .map_err(|e| WatchError {
                path: "<watcher>".into(),
                reason: e.to_string(),
            })?;
        Ok(Watcher { watcher, dirs })
    }

    /// Watches `dir` too from now on (non-recursively), unless it already is.
    pub fn add(&mut self, dir: &Path) -> Result<(), WatchError> {
        if self.dirs.iter().any(|d| d == dir) {
            return Ok(());
        }
        watch_dir(&mut self.watcher, dir, RecursiveMode::NonRecursive)?;
        self.dirs.push(dir.to_path_buf());
        Ok(())
    }
}

fn watch_dir(
    watcher: &mut RecommendedWatcher,
    dir: &Path,
    mode: RecursiveMode,
) -> Result<(), WatchError> {
    watcher.watch(dir, mode).map_err(|e| WatchError {
        path: dir.display().to_string(),
        reason: e.to_string(),
    })
}

/// Collects events until `debounce.quiet` passes without one (or `max_delay` since the
/// first), then delivers them as one batch. Ends when the watcher is dropped.
fn debounce_loop(
    rx: mpsc::Receiver<(Instant, Vec<PathBuf>)>,
    debounce: Debounce,
    sink: impl Fn(Batch),
) {
    let mut last_delivery: Option<Instant> = None;
    while let Ok((first_event, paths)) = rx.recv() {
        let rapid =
            last_delivery.is_some_and(|t| first_event.duration_since(t) < debounce.burst_window);
        let quiet = if rapid {
            debounce.burst_quiet.max(debounce.quiet)
        } else {
            debounce.quiet
        };
        let mut set: BTreeSet<PathBuf> = paths.into_iter().collect();
        loop {
            let waited = first_event.elapsed();
            if waited >= debounce.max_delay {
                break;
            }
            match rx.recv_timeout(quiet.min(debounce.max_delay - waited)) {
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

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicU32, Ordering};
    use std::sync::{Arc, Mutex};

    /// What an FSEvents stream (macOS) does to a burst of saves: `Save` writes the next
    /// version of the file, `Event` delivers one event for the saves since the last one
    /// (coalesced), and `Wait` is time passing: the stream's latency, or the gap between saves.
    #[derive(Clone, Copy)]
    enum Step {
        Save,
        Event,
        Wait(u64),
    }

    /// Runs `steps` through the debouncer with a sink that reads the file's version when a
    /// batch arrives (as [`crate::live::Live`] re-reads files and compares content hashes);
    /// returns the version each batch saw and the final version.
    fn play(steps: &[Step], debounce: Debounce) -> (Vec<u32>, u32) {
        let version = Arc::new(AtomicU32::new(0));
        let seen = Arc::new(Mutex::new(Vec::new()));
        let (tx, rx) = mpsc::channel();
        let sink = {
            let (version, seen) = (version.clone(), seen.clone());
            move |b: Batch| {
                assert_eq!(b.paths, vec![PathBuf::from("shaders/surface.frag")]);
                seen.lock().unwrap().push(version.load(Ordering::SeqCst));
            }
        };
        let debouncer = std::thread::spawn(move || debounce_loop(rx, debounce, sink));
        for step in steps {
            match *step {
                Step::Save => {
                    version.fetch_add(1, Ordering::SeqCst);
                }
                Step::Event => {
                    let paths = vec![PathBuf::from("shaders/surface.frag")];
                    tx.send((Instant::now(), paths)).unwrap();
                }
                Step::Wait(ms) => std::thread::sleep(Duration::from_millis(ms)),
            }
        }
        // The stream ends; the debouncer flushes what it holds and stops.
        drop(tx);
        debouncer.join().unwrap();
        let seen = seen.lock().unwrap().clone();
        (seen, version.load(Ordering::SeqCst))
    }

    #[test]
    fn late_coalesced_events_still_end_on_the_last_save() {
        use Step::{Event, Save, Wait};
        let scenarios: Vec<(&str, Vec<Step>)> = vec![
            // NoDefer: the first save's event at once; two more saves once the debouncer has
            // delivered it, coalesced into one event that comes 30 ms late.
            (
                "late after a delivery",
                vec![Save, Event, Wait(20), Save, Wait(2), Save, Wait(30), Event],
            ),
            // The late event lands in the rapid-fire window and waits `burst_quiet`.
            (
                "in the rapid window",
                vec![
                    Save,
                    Event,
                    Wait(20),
                    Save,
                    Event,
                    Wait(5),
                    Save,
                    Wait(60),
                    Event,
                ],
            ),
            // The last save's event was coalesced into the one before: the earlier event is
            // the last one, and it arrives after the save.
            ("coalesced ahead", vec![Save, Wait(3), Save, Event]),
            // Saves for longer than `max_delay`, events in pairs, then the last one late.
            (
                "long storm",
                (0..40)
                    .flat_map(|_| [Save, Wait(2), Save, Wait(3), Event])
                    .chain([Wait(2), Save, Wait(50), Event])
                    .collect(),
            ),
        ];
        for (what, steps) in scenarios {
            let (seen, last) = play(&steps, Debounce::EDITOR);
            assert_eq!(
                seen.last(),
                Some(&last),
                "{what}: the last batch reads the last save (batches saw {seen:?})"
            );
        }
    }

    #[test]
    fn a_save_soon_after_a_delivery_waits_for_the_burst_quiet_unless_the_rule_is_off() {
        use Step::{Event, Save, Wait};
        // A lone save is delivered after `quiet`; two more saves 20 ms apart come right
        // after it. The window's rule holds the first of them for `burst_quiet`, which the
        // second comes within: one batch for both. Without the rule, 20 ms is far over
        // `quiet`: a batch each.
        let steps = [Save, Event, Wait(20), Save, Event, Wait(20), Save, Event];
        let (editor, _) = play(&steps, Debounce::EDITOR);
        assert_eq!(editor, vec![1, 3], "Debounce::EDITOR");
        let (off, _) = play(&steps, Debounce::NO_RAPID_FIRE);
        assert_eq!(off, vec![1, 2, 3], "Debounce::NO_RAPID_FIRE");
    }
}
