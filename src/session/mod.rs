//! One timeline session: the scene, the scripts' [`Player`] and the [`Canvas`] that draws
//! them. The window, `relief shot`, `relief record` and `relief test` each drive a
//! [`Session`]: it steps the player, applies its cues to the scene, answers the scripts'
//! probes, follows reloads, and makes every frame with the same captions at the same scale.
//! A mode supplies only where frames go (the window's surface, a PNG, the recorder, a golden
//! comparison) and where input comes from (ARCHITECTURE.md, "One session").

pub mod canvas;
pub mod cues;
mod error;
pub mod record;
mod steps;

pub use canvas::Canvas;
pub use cues::{FrameError, Frames, Moment, Played, StepBegun};
pub use error::SessionError;
pub use steps::{StepEntry, StepError, StepTarget};

/// The file F12 saves its `n`th frame as (from 1): `relief-001.png`, in the window's
/// workspace and in `relief test`'s output folder alike.
pub fn f12_name(n: usize) -> String {
    format!("relief-{n:03}.png")
}

use crate::gpu::Target;
use crate::live::{Live, Outcome};
use crate::scene::{Command, Effect, Key, Scene};
use crate::script::player::Player;
use crate::script::{ScriptError, ScriptSet};
use crate::watch::Batch;
use crate::workspace::Workspace;
use image::RgbaImage;
use std::collections::HashSet;
use std::sync::Arc;

pub struct Session {
    /// What the player, the keys and the mouse change.
    pub scene: Scene,
    /// The scripts the player was made from.
    scripts: Arc<ScriptSet>,
    player: Player,
    /// False while the window's SPACE holds the timeline.
    playing: bool,
    /// None until there is a context (the window's comes with its first resume), or never
    /// (`relief shot --print-state`: probes then say they need a renderer).
    canvas: Option<Canvas>,
    /// F12's frames so far (the timeline's and the window's key alike).
    shots: usize,
    /// The script errors reported so far, so that each line is reported once.
    reported: HashSet<String>,
    /// The scene as the session began: going to a step plays from it again.
    start: Scene,
    /// How the play stops at steps: a presenting session (the window) waits at a hold; going
    /// to a step stops at that one.
    stops: steps::Stops,
}

impl Session {
    /// `scene` with the timeline of `scripts` at time 0, and nothing to draw with yet.
    pub fn new(scripts: Arc<ScriptSet>, scene: Scene) -> Session {
        Session {
            start: scene.clone(),
            scene,
            player: Player::new(&scripts),
            scripts,
            playing: true,
            canvas: None,
            shots: 0,
            reported: HashSet::new(),
            stops: steps::Stops::default(),
        }
    }

    /// The session drawing with `canvas`.
    pub fn with_canvas(mut self, canvas: Canvas) -> Session {
        self.attach(canvas);
        self
    }

    pub fn attach(&mut self, canvas: Canvas) {
        self.canvas = Some(canvas);
    }

    pub fn canvas(&self) -> Option<&Canvas> {
        self.canvas.as_ref()
    }

    pub fn canvas_mut(&mut self) -> Option<&mut Canvas> {
        self.canvas.as_mut()
    }

    /// Ends the session, handing its canvas back (the test runner keeps one for every script).
    pub fn into_canvas(self) -> Option<Canvas> {
        self.canvas
    }

    pub fn scripts(&self) -> &Arc<ScriptSet> {
        &self.scripts
    }

    /// The timeline's clock: now, end, finished, asserts run.
    pub fn player(&self) -> &Player {
        &self.player
    }

    /// The captions on screen now, oldest first.
    pub fn captions(&self) -> Vec<&str> {
        self.player.captions()
    }

    /// Whether the scripts have a timeline that has not ended yet.
    pub fn running(&self) -> bool {
        self.player.has_timeline() && !self.player.finished()
    }

    /// False while the timeline is held (the window's SPACE).
    pub fn playing(&self) -> bool {
        self.playing
    }

    /// Holds or resumes the timeline (and with it the scene clock); returns whether it plays.
    pub fn toggle_playing(&mut self) -> bool {
        self.playing = !self.playing;
        self.playing
    }

    /// The window's clock: `dt` seconds pass. A timeline that runs and is not held plays on
    /// (it drives the scene clock, as in `relief record`); without one, or once it has
    /// ended, the scene's own animation runs.
    pub fn tick(&mut self, dt: f64, frames: &mut dyn Frames) -> Played {
        if self.stops.held {
            return Played::Reached;
        }
        if !self.running() {
            self.scene.apply(Command::Advance(dt));
        } else if self.playing {
            let t = self.player.now() + dt;
            return self.play(t, frames);
        }
        Played::Reached
    }

    /// Follows a script reload: a new player for `scripts` when they are not the ones playing,
    /// carrying on from the old one's time (their presses are not replayed).
    pub fn follow(&mut self, scripts: &Arc<ScriptSet>) {
        if Arc::ptr_eq(scripts, &self.scripts) {
            return;
        }
        let was = self.player.has_timeline().then(|| self.player.now());
        self.player = Player::new(scripts);
        if let Some(t) = was.filter(|_| self.player.has_timeline()) {
            self.player.skip_to(t);
        }
        self.scripts = scripts.clone();
        // New scripts: their errors are news again.
        self.reported.clear();
    }

    /// A key press: the scripts' binding for it when there is one, else the key table.
    pub fn press(&mut self, key: Key) -> Result<Vec<Effect>, ScriptError> {
        if self.scene.bindings.contains(&key) {
            self.scripts.press(key, &mut self.scene)
        } else {
            Ok(vec![self.scene.apply(Command::Key(key))])
        }
    }

    /// Re-reads the workspace through `live`: what `batch` names (the watcher), or all of it
    /// (key `v`). What a good reload changes reaches the scene as in every mode: the texture
    /// count (and the CPU copies `height()` samples), the `f` cycle, the params, the bound
    /// keys. Nothing happens before there is a canvas.
    pub fn reload(
        &mut self,
        live: &mut Live,
        workspace: &mut Workspace,
        batch: Option<&Batch>,
    ) -> Outcome {
        let Some(c) = &mut self.canvas else {
            return Outcome::default();
        };
        let outcome = match batch {
            Some(batch) => {
                live.on_batch(batch, &c.gpu, (&mut c.builder, &mut c.renderer), workspace)
            }
            None => live.force(&c.gpu, (&mut c.builder, &mut c.renderer), workspace),
        };
        if outcome.textures.is_some() || outcome.scripts.is_some() {
            c.reload_reference(workspace);
        }
        // The scene a step is played from again follows too.
        for scene in [&mut self.scene, &mut self.start] {
            if let Some(images) = &outcome.textures {
                scene.apply(Command::TextureCount(images.len()));
            }
            if let Some(set) = &outcome.scripts {
                scene.apply(Command::Surfaces(set.names.clone()));
                scene.apply(Command::Params(set.param_values()));
                scene.apply(Command::Bindings(set.bound_keys()));
            }
        }
        if let Some(images) = &outcome.textures {
            c.textures = images.clone();
        }
        outcome
    }

    /// Draws the scene now, captions included, into `target` (the window's surface).
    pub fn draw(&mut self, target: &Target) -> Result<(), SessionError> {
        let Session {
            scene,
            player,
            canvas,
            ..
        } = self;
        match canvas {
            Some(c) => c.draw(scene, &player.captions(), target),
            None => Err(SessionError::NoRenderer("nothing to draw with yet")),
        }
    }

    /// The frame of the scene now, captions included: F12, and `relief shot`.
    pub fn frame(&mut self) -> Result<RgbaImage, SessionError> {
        let Session {
            scene,
            player,
            canvas,
            ..
        } = self;
        match canvas {
            Some(c) => c.frame(scene, &player.captions()),
            None => Err(SessionError::NoRenderer("a frame needs a renderer")),
        }
    }
}
