//! The recording pipeline: draw → pixel-pack ring (asynchronous readback) → a writer thread
//! that flips, encodes and writes each frame (numbered PNGs, or raw frames piped to ffmpeg).
//! Drawing frame N, reading back frame N-1 and encoding frame N-2 overlap.

use crate::caption::CaptionPainter;
use crate::gpu::framebuffer::flip_rows;
use crate::gpu::readback::{PackRing, RawFrame};
use crate::gpu::{Framebuffer, Gpu, PixelFormat, Target};
use crate::render::{Output, Renderer};
use crate::scene::Scene;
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
pub fn clear_frames(dir: &Path) -> Result<usize, String> {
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
            std::fs::remove_file(e.path())
                .map_err(|err| format!("{}: {err}", e.path().display()))?;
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
pub fn encode_png(rgba: &[u8], width: u32, height: u32, out: impl Write) -> Result<(), String> {
    use image::codecs::png::{CompressionType, FilterType, PngEncoder};
    use image::ImageEncoder;
    PngEncoder::new_with_quality(out, CompressionType::Fast, FilterType::Sub)
        .write_image(rgba, width, height, image::ExtendedColorType::Rgba8)
        .map_err(|e| e.to_string())
}

/// The writer thread and the channel that feeds it.
pub struct Writer {
    tx: Option<SyncSender<RawFrame>>,
    handle: Option<JoinHandle<Result<usize, String>>>,
}

impl Writer {
    pub fn new(sink: Sink, width: u32, height: u32, fps: f64) -> Result<Writer, String> {
        let (tx, rx) = sync_channel::<RawFrame>(QUEUE);
        let row = width as usize * 4;
        let handle = match sink {
            Sink::Pngs(dir) => {
                std::fs::create_dir_all(&dir)
                    .map_err(|e| format!("{}: cannot create the folder: {e}", dir.display()))?;
                std::thread::spawn(move || -> Result<usize, String> {
                    let mut count = 0;
                    for mut frame in rx {
                        flip_rows(&mut frame, row);
                        let path = frame_path(&dir, count);
                        let file = std::fs::File::create(&path)
                            .map_err(|e| format!("{}: {e}", path.display()))?;
                        encode_png(&frame, width, height, std::io::BufWriter::new(file))
                            .map_err(|e| format!("{}: {e}", path.display()))?;
                        count += 1;
                    }
                    Ok(count)
                })
            }
            Sink::Video(path) => {
                let mut child = ffmpeg(&path, width, height, fps)?;
                let mut stdin = child.stdin.take().ok_or("ffmpeg: no stdin")?;
                // Drained on its own thread: a chatty ffmpeg must not block on a full pipe
                // while relief blocks writing frames to it.
                let said = child.stderr.take().map(|mut err| {
                    std::thread::spawn(move || {
                        let mut text = String::new();
                        let _ = std::io::Read::read_to_string(&mut err, &mut text);
                        text
                    })
                });
                std::thread::spawn(move || -> Result<usize, String> {
                    let mut count = 0;
                    let mut failed = None;
                    for mut frame in rx {
                        flip_rows(&mut frame, row);
                        if let Err(e) = stdin.write_all(&frame) {
                            failed = Some(e.to_string());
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
    pub fn push(&mut self, frame: RawFrame) -> Result<(), String> {
        let sent = self
            .tx
            .as_ref()
            .map(|tx| tx.send(frame).is_ok())
            .unwrap_or(false);
        if sent {
            return Ok(());
        }
        // The writer stopped: its error says why.
        Err(self
            .finish()
            .err()
            .unwrap_or_else(|| "the frame writer stopped".into()))
    }

    /// Waits for every queued frame to be written; returns how many were.
    pub fn finish(&mut self) -> Result<usize, String> {
        self.tx = None;
        match self.handle.take() {
            Some(h) => h
                .join()
                .unwrap_or_else(|_| Err("the frame writer failed".into())),
            None => Err("the frame writer already stopped".into()),
        }
    }
}

fn ffmpeg(path: &Path, width: u32, height: u32, fps: f64) -> Result<Child, String> {
    let shown = path.display();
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
    cmd.spawn().map_err(|e| {
        if e.kind() == std::io::ErrorKind::NotFound {
            format!("-o {shown}: a video needs ffmpeg, which is not installed (apt-get install ffmpeg); or give -o DIR for numbered PNGs")
        } else {
            format!("-o {shown}: cannot start ffmpeg: {e}")
        }
    })
}

fn finish_ffmpeg(
    mut child: Child,
    path: &Path,
    failed: Option<String>,
    said: &str,
) -> Result<(), String> {
    let status = child.wait().map_err(|e| format!("ffmpeg: {e}"))?;
    if status.success() && failed.is_none() {
        return Ok(());
    }
    let first = said.lines().find(|l| !l.trim().is_empty()).unwrap_or("");
    Err(format!(
        "{}: ffmpeg failed ({}){}{}",
        path.display(),
        status,
        if first.is_empty() { "" } else { ": " },
        first
    ))
}

/// Draws frames (scene + captions) into one off-screen target and streams them to a writer.
pub struct Recorder {
    ring: PackRing,
    fb: Framebuffer,
    captions: CaptionPainter,
    writer: Writer,
    pub frames: usize,
}

impl Recorder {
    pub fn new(gpu: &Gpu, width: u32, height: u32, writer: Writer) -> Result<Recorder, String> {
        Ok(Recorder {
            ring: PackRing::new(gpu, width, height, 2).map_err(|e| e.to_string())?,
            fb: Framebuffer::new(gpu, width, height, PixelFormat::Rgba8)
                .map_err(|e| e.to_string())?,
            captions: CaptionPainter::new(gpu)?,
            writer,
            frames: 0,
        })
    }

    /// Draws `scene` (which must be the recorder's size) with `captions` and queues it.
    pub fn frame(
        &mut self,
        gpu: &Gpu,
        renderer: &Renderer,
        scene: &Scene,
        captions: &[&str],
    ) -> Result<(), String> {
        renderer.draw(gpu, scene, &Target::Offscreen(&self.fb), Output::Color);
        let (w, h) = self.fb.size();
        self.captions.paint(w, h, scene.scale, captions);
        self.frames += 1;
        match self.ring.read(&self.fb) {
            Some(done) => self.writer.push(done),
            None => Ok(()),
        }
    }

    pub fn size(&self) -> (u32, u32) {
        self.fb.size()
    }

    /// The painter that burns captions into the frames (stills use it too).
    pub fn captions(&mut self) -> &mut CaptionPainter {
        &mut self.captions
    }

    /// Drains the ring and the writer; returns how many frames were written.
    pub fn finish(mut self) -> Result<usize, String> {
        while let Some(done) = self.ring.take() {
            self.writer.push(done)?;
        }
        self.writer.finish()
    }
}

/// What [`record_timeline`] needs besides the frames' destination.
pub struct Take<'a> {
    pub offscreen: &'a super::Offscreen,
    pub scripts: &'a crate::script::ScriptSet,
    pub textures: &'a [crate::textures::TextureImage],
    pub fps: f64,
    /// How many frames; None: until the timeline ends (closures may extend it as it plays),
    /// at most [`MAX_UNTIL_END`] seconds of it.
    pub frames: Option<usize>,
    /// Where `screenshot(name)` stills go (`<dir>/<name>.png`).
    pub stills: PathBuf,
}

/// The longest a timeline may play when `record` runs it to its end.
pub const MAX_UNTIL_END: f64 = 3600.0;

/// The number of frames for `duration` seconds at `fps`: both ends included.
pub fn frame_count(duration: f64, fps: f64) -> usize {
    (duration * fps + 1e-6).floor() as usize + 1
}

/// How a recording went.
#[derive(Debug, Default)]
pub struct Recorded {
    pub frames: usize,
    /// Seconds of timeline recorded.
    pub seconds: f64,
    /// Events that failed and asserts that did not hold (each was also reported).
    pub errors: usize,
}

/// Plays the timeline with a fixed timestep (frame i at i/fps) and records every frame.
/// `progress` sees (frames done, frames expected); `report` each failure or error. Each
/// `screenshot(name)` is taken as its event fires, before later events of the same frame.
pub fn record_timeline(
    take: &Take,
    mut scene: Scene,
    writer: Writer,
    progress: &mut dyn FnMut(usize, usize),
    report: &mut dyn FnMut(crate::script::player::Cue),
) -> Result<Recorded, String> {
    use crate::script::player::{Cue, Player};
    let gpu = take.offscreen.gpu();
    let renderer = &take.offscreen.renderer;
    let (w, h) = scene.viewport;
    let mut recorder = Recorder::new(gpu, w, h, writer)?;
    let mut player = Player::new(take.scripts);
    let mut host = super::host::RenderHost::new(gpu, renderer, take.scripts, take.textures);
    let mut failed: Option<String> = None;
    let mut errors = 0;
    let mut i = 0;
    loop {
        let expected = take
            .frames
            .unwrap_or_else(|| frame_count(player.end(), take.fps));
        let done = match take.frames {
            Some(n) => i >= n,
            None => i >= expected && player.finished(),
        };
        if done {
            break;
        }
        let t = i as f64 / take.fps;
        if take.frames.is_none() && t > MAX_UNTIL_END {
            return Err(format!(
                "the timeline is still going after {MAX_UNTIL_END} s (does a closure keep scheduling itself?); give --duration SECONDS"
            ));
        }
        let going = player.advance_each(
            take.scripts,
            &mut scene,
            t,
            Some(&mut host),
            &mut |now, captions, cue| match cue {
                Cue::Screenshot { name, .. } => {
                    // The recorder's caption painter serves the stills too.
                    let saved =
                        super::render_captioned(gpu, renderer, now, recorder.captions(), captions)
                            .map_err(|e| e.to_string())
                            .and_then(|img| {
                                std::fs::create_dir_all(&take.stills)
                                    .map_err(|e| format!("{}: {e}", take.stills.display()))?;
                                let path = take.stills.join(format!("{name}.png"));
                                img.save(&path)
                                    .map_err(|e| format!("{}: {e}", path.display()))
                            });
                    if let Err(e) = saved {
                        failed = Some(e);
                        return false;
                    }
                    true
                }
                // q stops the recording: nothing after it runs.
                Cue::Effect(crate::scene::Effect::Quit) => false,
                Cue::Failure(_) | Cue::Error(_) => {
                    errors += 1;
                    report(cue);
                    true
                }
                Cue::Effect(_) => true,
            },
        );
        if let Some(e) = failed {
            return Err(e);
        }
        if !going {
            break;
        }
        recorder.frame(gpu, renderer, &scene, &player.captions())?;
        i += 1;
        progress(i, expected.max(i));
    }
    let frames = recorder.finish()?;
    Ok(Recorded {
        frames,
        seconds: frames.saturating_sub(1) as f64 / take.fps,
        errors,
    })
}
