//! The bridge that runs a script's closure against the GL thread: the closure runs on a
//! helper thread while the caller's (GL) thread answers its `probe` and `height` requests
//! through a [`Host`].

use super::api::CallState;
use super::sandbox::{innermost, message, position_error};
use super::{Called, Script, ScriptError};
use crate::scene::Scene;
use rhai::{Dynamic, FnPtr, Position};
use std::sync::mpsc::{Receiver, Sender};

/// What is on screen at one pixel, as `probe(px, py)` returns it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Probe {
    /// Whether the surface covers the pixel (false: background or a decoration).
    pub hit: bool,
    /// What was drawn there: the tessellated, clipped geometry (`--aov position`).
    pub position: [f32; 3],
    /// The evaluation stage's normal, interpolated (`--aov normal`).
    pub normal: [f32; 3],
    /// The exact surface at the pixel's (x, y) (`--aov surface-position`, `surface-normal`).
    pub surface_position: [f32; 3],
    pub surface_normal: [f32; 3],
    /// The texture coordinates at the drawn point (`--aov texcoord`).
    pub texcoord: [f32; 2],
    pub color: [f32; 3],
}

/// Why the host could not answer: its own error (the renderer's layer, which the scripts
/// may not name), kept as it is; the call's error line is made from it.
pub type HostError = Box<dyn std::error::Error + Send + Sync>;

/// The renderer side of `probe` and `height`: it runs on the GL thread while a closure
/// runs on another, and answers for the scene as the closure has changed it so far.
pub trait Host {
    /// World position, normal and colour at pixel (px, py), counted from the top left.
    fn probe(&mut self, scene: &Scene, px: f64, py: f64) -> Result<Probe, HostError>;
    /// The CPU evaluation of the displayed height z at world (x, y).
    fn height(&mut self, scene: &Scene, x: f64, y: f64) -> Result<f64, HostError>;
    /// The GPU's counters for a frame of `scene`, by the names `get()` reads them
    /// ([`COUNTERS`]).
    fn counters(&mut self, scene: &Scene) -> Result<Vec<(&'static str, f64)>, HostError>;
    /// Texture `t` (from 1) sampled as GL_LINEAR samples its level 0 at (u, v): rgb.
    fn texel(&mut self, t: usize, u: f64, v: f64) -> Result<[f32; 3], HostError>;
}

/// What `get(name)` reads from the renderer instead of the scene: the counters of a frame
/// drawn for the closure's scene (the same names `relief shot --stats` prints).
pub const COUNTERS: [&str; 4] = [
    "primitives",
    "gpu_surface_ms",
    "gpu_deco_ms",
    "gpu_frame_ms",
];

pub(crate) enum Request {
    Probe(Scene, f64, f64),
    Height(Scene, f64, f64),
    Counters(Scene),
    /// A colour texture's bilinear sample at level 0: texture (from 1), u, v.
    Texel(usize, f64, f64),
    /// The closure returned.
    Done,
}

pub(crate) enum Reply {
    Probe(Result<Probe, HostError>),
    Height(Result<f64, HostError>),
    Counters(Result<Vec<(&'static str, f64)>, HostError>),
    Texel(Result<[f32; 3], HostError>),
}

/// The channel pair a closure thread talks to the host through.
pub(crate) struct Link {
    pub requests: Sender<Request>,
    pub replies: Receiver<Reply>,
}

impl Script {
    /// Calls a closure of this script on `scene`, all or nothing. With a `host`, the closure
    /// runs on a helper thread while this (the GL) thread answers its `probe`/`height` calls.
    pub fn call(
        &self,
        f: &FnPtr,
        scene: &mut Scene,
        host: Option<&mut dyn Host>,
    ) -> Result<Called, ScriptError> {
        let run = || {
            f.call::<Dynamic>(&self.engine, &self.ast, ())
                .map_err(|e| position_error(&self.file, innermost(&e).position(), message(&e)))
        };
        let session = CallState {
            scene: scene.clone(),
            effects: Vec::new(),
            actions: Vec::new(),
            asserts: 0,
            link: None,
        };
        let result = match host {
            None => {
                self.open(session);
                run()
            }
            Some(host) => self.run_hosted(session, host, run),
        };
        let finished = self.slot.lock().ok().and_then(|mut s| s.take());
        let _ = result?;
        Ok(match finished {
            Some(session) => {
                *scene = session.scene;
                Called {
                    effects: session.effects,
                    actions: session.actions,
                    asserts: session.asserts,
                }
            }
            None => Called::default(),
        })
    }

    /// `run` on a helper thread, its calls to the host answered on this one.
    fn run_hosted<R: Send>(
        &self,
        mut session: CallState,
        host: &mut dyn Host,
        run: impl FnOnce() -> Result<R, ScriptError> + Send,
    ) -> Result<R, ScriptError> {
        let (requests, served) = std::sync::mpsc::channel();
        let (answer, replies) = std::sync::mpsc::channel();
        session.link = Some(Link {
            requests: requests.clone(),
            replies,
        });
        self.open(session);
        std::thread::scope(|threads| {
            let worker = threads.spawn(move || {
                // Done is sent however the closure ends, so this thread never waits
                // on a worker that is gone.
                struct Finish(std::sync::mpsc::Sender<Request>);
                impl Drop for Finish {
                    fn drop(&mut self) {
                        let _ = self.0.send(Request::Done);
                    }
                }
                let _finish = Finish(requests);
                run()
            });
            serve(host, &served, &answer);
            worker.join().unwrap_or_else(|_| {
                Err(position_error(
                    &self.file,
                    Position::NONE,
                    "the script thread failed".into(),
                ))
            })
        })
    }

    fn open(&self, session: CallState) {
        if let Ok(mut slot) = self.slot.lock() {
            *slot = Some(session);
        }
    }
}

/// Answers the closure thread's requests from `host` until it is done or gone.
fn serve(host: &mut dyn Host, served: &Receiver<Request>, answer: &Sender<Reply>) {
    while let Ok(request) = served.recv() {
        let reply = match request {
            Request::Probe(scene, px, py) => Reply::Probe(host.probe(&scene, px, py)),
            Request::Height(scene, x, y) => Reply::Height(host.height(&scene, x, y)),
            Request::Counters(scene) => Reply::Counters(host.counters(&scene)),
            Request::Texel(t, u, v) => Reply::Texel(host.texel(t, u, v)),
            Request::Done => break,
        };
        if answer.send(reply).is_err() {
            break;
        }
    }
}
