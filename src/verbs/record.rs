//! `relief record`: a script's timeline played headless with a fixed timestep, to numbered
//! PNGs or a video, with a progress bar; the loop is the session's
//! ([`crate::session::Session::record`]).

use super::{
    failed, open_workspace, refused_lines, say, scene_from, textures, usage, Failure, SceneOptions,
};
use crate::capture::record::{self, Sink, Writer};
use crate::session::record::{Recorded, Take};
use crate::session::{Canvas, Session};
use std::io::Write;
use std::path::{Path, PathBuf};

pub struct RecordOptions {
    /// The workspace folder.
    pub root: PathBuf,
    /// The script whose timeline plays.
    pub script: PathBuf,
    /// A folder for frame_00000.png, ... or a video file (.mp4, .webm, .mkv, .mov, .gif).
    pub output: PathBuf,
    pub fps: f64,
    /// Seconds to record; None: until the timeline ends.
    pub duration: Option<f64>,
    /// Frame size; None: the script's size(), else 900x600.
    pub size: Option<(u32, u32)>,
    pub scene: SceneOptions,
}

pub fn record(options: &RecordOptions, err: &mut dyn Write) -> Result<(), Failure> {
    let (workspace, scripts) = open_workspace(&options.root, Some(options.script.clone()))?;
    say(err, scripts.warnings());
    let (images, skipped) = textures(&workspace);
    say(err, skipped);
    let size = options.size.or(scripts.size()).unwrap_or((900, 600));
    let mut session = Session::new(scripts.clone(), Default::default());
    let player = session.player();
    if options.duration.is_none() && !(player.has_timeline() && player.end() > 0.0) {
        return Err(usage(format!(
            "{}: the script's timeline is empty (no at/wait/tween/camera_path/caption); give --duration SECONDS",
            options.script.display()
        )));
    }
    let end = player.end();
    let sink = Sink::for_output(&options.output);
    let stills = stills_dir(&sink, err)?;
    session.scene = scene_from(&options.scene, size, images.len(), &scripts)?;
    let (canvas, refused) = Canvas::headless(&workspace, images).map_err(usage)?;
    say(err, refused_lines(&refused));
    session.attach(canvas);
    let fps = options.fps;
    let frames = options.duration.map(|d| record::frame_count(d, fps));
    let writer = Writer::new(sink, size.0, size.1, fps)?;
    let bar = progress_bar(frames.unwrap_or_else(|| record::frame_count(end, fps)));
    let take = Take {
        fps,
        frames,
        stills,
    };
    let started = std::time::Instant::now();
    let recorded = session.record(
        &take,
        writer,
        &mut |done, expected| {
            bar.set_length(expected as u64);
            bar.set_position(done as u64);
        },
        // Each line once: the session leaves out the ones it has reported.
        &mut |e| bar.suspend(|| say(err, [e])),
    )?;
    bar.finish_and_clear();
    if !recorded.chapters.is_empty() {
        let chapters = &recorded.chapters;
        match Sink::for_output(&options.output) {
            Sink::Video(path) => {
                let end = recorded.frames as f64 / fps;
                record::chapters::into_video(&path, chapters, end)?;
            }
            Sink::Pngs(dir) => record::chapters::into_folder(&dir, chapters, fps)?,
        }
    }
    summary(
        options,
        size,
        &recorded,
        started.elapsed().as_secs_f64(),
        err,
    )
}

/// Where the timeline's stills go: the frames' folder (emptied of an earlier recording's
/// frames), or the video's.
fn stills_dir(sink: &Sink, err: &mut dyn Write) -> Result<PathBuf, Failure> {
    match sink {
        Sink::Pngs(dir) => {
            // Frames of an earlier, longer recording would pass for this one's.
            let old = record::clear_frames(dir)?;
            if old > 0 {
                let _ = writeln!(err, "relief: replacing {old} frames in {}", dir.display());
            }
            Ok(dir.clone())
        }
        Sink::Video(path) => Ok(path.parent().map(Path::to_path_buf).unwrap_or_default()),
    }
}

/// The progress bar on stderr, for `frames` frames to begin with.
fn progress_bar(frames: usize) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(frames as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "relief record {bar:40} {pos}/{len} frames  {per_sec}  eta {eta}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar
}

/// The line saying what was recorded in `seconds`; a failure when the timeline had errors.
fn summary(
    options: &RecordOptions,
    size: (u32, u32),
    recorded: &Recorded,
    seconds: f64,
    err: &mut dyn Write,
) -> Result<(), Failure> {
    let _ = writeln!(
        err,
        "relief: recorded {} frames ({}x{}, {} fps, {:.2} s of timeline) to {} in {:.1} s ({:.1} frames/s)",
        recorded.frames,
        size.0,
        size.1,
        options.fps,
        recorded.seconds,
        options.output.display(),
        seconds,
        recorded.frames as f64 / seconds.max(1e-9)
    );
    if recorded.errors > 0 {
        // The frames are written; a CI job still learns that the timeline did not hold.
        return Err(failed(format!(
            "record: {} timeline error(s) or failed assert(s), reported above",
            recorded.errors
        )));
    }
    Ok(())
}
