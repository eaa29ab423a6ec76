//! A recording's chapters: one per presenter's step (docs/scripting.md, "Presenting"). A
//! video gets them as its container's chapters (`ffprobe -show_chapters` lists them), written
//! by a second ffmpeg pass that copies the streams; numbered PNGs get a `chapters.txt` beside
//! them, a line per step: its start, its first frame and its title.

use super::RecordError;
use std::path::Path;
use std::process::{Command, Stdio};

/// A step's chapter: its title and when it begins, in seconds of the recording.
#[derive(Clone, Debug, PartialEq)]
pub struct Chapter {
    pub title: String,
    pub start: f64,
}

/// `chapters` into the video `path`, each to the next one's start (the last to `end`).
pub fn into_video(path: &Path, chapters: &[Chapter], end: f64) -> Result<(), RecordError> {
    let meta = path.with_extension("chapters.ffmeta");
    let file_error = |p: &Path, source| RecordError::File {
        path: p.to_path_buf(),
        source,
    };
    std::fs::write(&meta, ffmetadata(chapters, end)).map_err(|e| file_error(&meta, e))?;
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("mp4");
    let with = path.with_extension(format!("chapters.{ext}"));
    let out = Command::new(std::env::var_os("RELIEF_FFMPEG").unwrap_or_else(|| "ffmpeg".into()))
        .args(["-hide_banner", "-loglevel", "error", "-y", "-i"])
        .arg(path)
        .arg("-i")
        .arg(&meta)
        .args([
            "-map",
            "0",
            "-map_metadata",
            "1",
            "-map_chapters",
            "1",
            "-codec",
            "copy",
        ])
        .arg(&with)
        .stdin(Stdio::null())
        .output()
        .map_err(|source| RecordError::FfmpegStart {
            path: path.to_path_buf(),
            source,
        });
    let _ = std::fs::remove_file(&meta);
    let out = out?;
    if !out.status.success() {
        let _ = std::fs::remove_file(&with);
        let said = String::from_utf8_lossy(&out.stderr);
        return Err(RecordError::Ffmpeg {
            path: path.to_path_buf(),
            status: out.status,
            said: said.lines().next().unwrap_or_default().to_string(),
        });
    }
    std::fs::rename(&with, path).map_err(|e| file_error(path, e))
}

/// ffmpeg's metadata file of `chapters`, in milliseconds.
fn ffmetadata(chapters: &[Chapter], end: f64) -> String {
    let mut text = String::from(";FFMETADATA1\n");
    for (i, c) in chapters.iter().enumerate() {
        let stop = chapters.get(i + 1).map_or(end, |n| n.start).max(c.start);
        text.push_str(&format!(
            "[CHAPTER]\nTIMEBASE=1/1000\nSTART={}\nEND={}\ntitle={}\n",
            (c.start * 1000.0).round() as u64,
            (stop * 1000.0).round() as u64,
            escaped(&c.title)
        ));
    }
    text
}

/// A value as ffmetadata reads it: `=`, `;`, `#`, `\` and line ends escaped.
fn escaped(value: &str) -> String {
    let mut out = String::with_capacity(value.len());
    for c in value.chars() {
        if matches!(c, '=' | ';' | '#' | '\\' | '\n') {
            out.push('\\');
        }
        out.push(c);
    }
    out
}

/// `chapters.txt` in the frames' folder `dir`: `START FRAME TITLE` a line, the start as
/// hh:mm:ss.mmm and the first frame that shows the step.
pub fn into_folder(dir: &Path, chapters: &[Chapter], fps: f64) -> Result<(), RecordError> {
    let mut text = String::new();
    for c in chapters {
        let frame = (c.start * fps - 1e-6).ceil().max(0.0) as usize;
        let ms = (c.start * 1000.0).round() as u64;
        text.push_str(&format!(
            "{:02}:{:02}:{:02}.{:03} {} {}\n",
            ms / 3_600_000,
            ms / 60_000 % 60,
            ms / 1000 % 60,
            ms % 1000,
            super::frame_path(Path::new(""), frame).display(),
            c.title.replace('\n', " ")
        ));
    }
    let path = dir.join("chapters.txt");
    std::fs::write(&path, text).map_err(|source| RecordError::File { path, source })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_chapter_runs_to_the_next_and_titles_are_escaped() {
        let chapters = [
            Chapter {
                title: "Flat; a=b".into(),
                start: 0.0,
            },
            Chapter {
                title: "Lit".into(),
                start: 1.5,
            },
        ];
        assert_eq!(
            ffmetadata(&chapters, 4.0),
            ";FFMETADATA1\n[CHAPTER]\nTIMEBASE=1/1000\nSTART=0\nEND=1500\ntitle=Flat\\; a\\=b\n[CHAPTER]\nTIMEBASE=1/1000\nSTART=1500\nEND=4000\ntitle=Lit\n"
        );
    }
}
