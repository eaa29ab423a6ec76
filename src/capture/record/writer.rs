//! The writer thread of the recording pipeline: it flips, encodes and writes each frame the
//! GL thread read back (numbered PNGs, or raw frames piped to ffmpeg), while the GL thread
//! draws the next ones.

use super::RecordError;
use crate::gpu::framebuffer::flip_rows;
use crate::gpu::readback::RawFrame;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc::{sync_channel, SyncSender};
use std::thread::JoinHandle;

/// Frames in flight between the GL thread and the writer.
const QUEUE: usize = 3;

/// Where frames go.
pub enum Sink {
    /// `DIR/frame_00000.png`, ...
    Pngs(PathBuf),
    /// A video file through ffmpeg (raw RGBA on its stdin).
    Video(PathBuf),
}

/// A path's extension in lower case ("" when it has none).
fn extension(path: &Path) -> String {
    path.extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default()
}

impl Sink {
    /// `.mp4`, `.webm`, `.mkv`, `.mov` and `.gif` are videos; anything else is a folder.
    pub fn for_output(path: &Path) -> Sink {
        match extension(path).as_str() {
            "mp4" | "webm" | "mkv" | "mov" | "gif" => Sink::Video(path.to_path_buf()),
            _ => Sink::Pngs(path.to_path_buf()),
        }
    }
}

/// Removes the `frame_NNNNN.png` files an earlier recording left in `dir` (nothing else);
/// returns how many there were.
pub fn clear_frames(dir: &Path) -> Result<usize, RecordError> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Ok(0);
    };
    let mut n = 0;
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().to_string();
        let digits = name
            .strip_prefix("frame_")
            .and_then(|r| r.strip_suffix(".png"));
        if digits.is_some_and(|d| d.len() == 5 && d.chars().all(|c| c.is_ascii_digit())) {
            std::fs::remove_file(e.path()).map_err(|source| RecordError::File {
                path: e.path(),
                source,
            })?;
            n += 1;
        }
    }
    Ok(n)
}

/// The PNG file of frame `i` in a recording folder.
pub fn frame_path(dir: &Path, i: usize) -> PathBuf {
    dir.join(format!("frame_{i:05}.png"))
}

/// Encodes one frame as PNG: fast deflate, one filter, the same bytes for the same pixels.
pub fn encode_png(
    rgba: &[u8],
    width: u32,
    height: u32,
    out: impl Write,
) -> Result<(), image::ImageError> {
    use image::codecs::png::{CompressionType, FilterType, PngEncoder};
    use image::ImageEncoder;
    PngEncoder::new_with_quality(out, CompressionType::Fast, FilterType::Sub).write_image(
        rgba,
        width,
        height,
        image::ExtendedColorType::Rgba8,
    )
}

/// The writer thread and the channel that feeds it.
pub struct Writer {
    tx: Option<SyncSender<RawFrame>>,
    handle: Option<JoinHandle<Result<usize, RecordError>>>,
}

impl Writer {
    pub fn new(sink: Sink, width: u32, height: u32, fps: f64) -> Result<Writer, RecordError> {
        let (tx, rx) = sync_channel::<RawFrame>(QUEUE);
        let row = width as usize * 4;
        let handle = match sink {
            Sink::Pngs(dir) => {
                std::fs::create_dir_all(&dir).map_err(|source| RecordError::Folder {
                    path: dir.clone(),
                    source,
                })?;
                std::thread::spawn(move || -> Result<usize, RecordError> {
                    let mut count = 0;
                    for mut frame in rx {
                        flip_rows(&mut frame, row);
                        let path = frame_path(&dir, count);
                        let file = match std::fs::File::create(&path) {
                            Ok(file) => file,
                            Err(source) => return Err(RecordError::File { path, source }),
                        };
                        let encoded =
                            encode_png(&frame, width, height, std::io::BufWriter::new(file));
                        if let Err(source) = encoded {
                            return Err(RecordError::Encode { path, source });
                        }
                        count += 1;
                    }
                    Ok(count)
                })
            }
            Sink::Video(path) => {
                let mut child = ffmpeg(&path, width, height, fps)?;
                let mut stdin = child.stdin.take().ok_or(RecordError::NoStdin)?;
                // Drained on its own thread: a chatty ffmpeg must not block on a full pipe
                // while relief blocks writing frames to it.
                let said = child.stderr.take().map(|mut err| {
                    std::thread::spawn(move || {
                        let mut text = String::new();
                        let _ = std::io::Read::read_to_string(&mut err, &mut text);
                        text
                    })
                });
                std::thread::spawn(move || -> Result<usize, RecordError> {
                    let mut count = 0;
                    let mut failed = false;
                    for mut frame in rx {
                        flip_rows(&mut frame, row);
                        if stdin.write_all(&frame).is_err() {
                            // ffmpeg stopped reading: its exit status and stderr say why.
                            failed = true;
                            break;
                        }
                        count += 1;
                    }
                    drop(stdin);
                    let said = said.and_then(|h| h.join().ok()).unwrap_or_default();
                    finish_ffmpeg(child, &path, failed, &said)?;
                    Ok(count)
                })
            }
        };
        Ok(Writer {
            tx: Some(tx),
            handle: Some(handle),
        })
    }

    /// Queues a bottom-up frame; blocks while the writer is QUEUE frames behind.
    pub fn push(&mut self, frame: RawFrame) -> Result<(), RecordError> {
        let sent = self
            .tx
            .as_ref()
            .map(|tx| tx.send(frame).is_ok())
            .unwrap_or(false);
        if sent {
            return Ok(());
        }
        // The writer stopped: its error says why.
        Err(self.finish().err().unwrap_or(RecordError::Stopped))
    }

    /// Waits for every queued frame to be written; returns how many were.
    pub fn finish(&mut self) -> Result<usize, RecordError> {
        self.tx = None;
        match self.handle.take() {
            Some(h) => h.join().unwrap_or(Err(RecordError::Panicked)),
            None => Err(RecordError::AlreadyStopped),
        }
    }
}

fn ffmpeg(path: &Path, width: u32, height: u32, fps: f64) -> Result<Child, RecordError> {
    let codec: &[&str] = match extension(path).as_str() {
        "webm" => &["-c:v", "libvpx-vp9", "-b:v", "0", "-crf", "32"],
        "gif" => &[],
        _ => &["-c:v", "libx264", "-pix_fmt", "yuv420p", "-crf", "18"],
    };
    let size = format!("{width}x{height}");
    let rate = format!("{fps}");
    let mut cmd =
        Command::new(std::env::var_os("RELIEF_FFMPEG").unwrap_or_else(|| "ffmpeg".into()));
    cmd.args([
        "-hide_banner",
        "-loglevel",
        "error",
        "-y",
        "-f",
        "rawvideo",
        "-pix_fmt",
        "rgba",
    ])
    .args(["-s", &size, "-framerate", &rate, "-i", "-"])
    // Even sides, as yuv420p needs.
    .args(["-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2"])
    .args(codec)
    .arg(path)
    .stdin(Stdio::piped())
    .stdout(Stdio::null())
    .stderr(Stdio::piped());
    let path = path.to_path_buf();
    cmd.spawn().map_err(|source| {
        if source.kind() == std::io::ErrorKind::NotFound {
            RecordError::NoFfmpeg { path }
        } else {
            RecordError::FfmpegStart { path, source }
        }
    })
}

fn finish_ffmpeg(
    mut child: Child,
    path: &Path,
    failed: bool,
    said: &str,
) -> Result<(), RecordError> {
    let status = child.wait().map_err(RecordError::FfmpegWait)?;
    if status.success() && !failed {
        return Ok(());
    }
    let first = said.lines().find(|l| !l.trim().is_empty()).unwrap_or("");
    Err(RecordError::Ffmpeg {
        path: path.to_path_buf(),
        status,
        said: first.to_string(),
    })
}
