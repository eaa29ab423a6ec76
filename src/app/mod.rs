//! The window: a winit `ApplicationHandler` around a [`Session`]. It supplies what only a
//! window has: input (keys and mouse turned into [`Command`]s, `input`), the surface the
//! session draws each frame into (`frame`), the overlay's panels, live reload from the
//! watcher with its reports (`reload`), F9 recording (`recording`) and F12's file names
//! (`shots`). Stepping the timeline, its cues, captions, probes and every frame's pixels
//! are the session's, as in `relief shot`, `record` and `test` (ARCHITECTURE.md, "One
//! session").

mod checks;
mod frame;
mod input;
mod pace;
mod present;
mod recording;
mod reload;
mod shots;

pub use input::map_key;

use crate::capture::record::Recorder;
use crate::gpu::window::WindowGl;
use crate::gpu::GpuError;
use crate::live::Live;
use crate::overlay::Overlay;
use crate::render::{fitting, Kind, RenderError, Renderer};
use crate::scene::{Command, Effect};
use crate::session::{Canvas, Played, Session};
use crate::textures::TextureImage;
use crate::watch::{Batch, Debounce, Watcher};
use crate::workspace::Workspace;
use input::Mouse;
use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;
use winit::application::ApplicationHandler;
use winit::dpi::LogicalSize;
use winit::event::{StartCause, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop, EventLoopProxy};
use winit::window::{Window, WindowId};

pub const TITLE: &str = "relief";

/// Events from other threads, delivered on the GL thread.
#[derive(Debug)]
pub enum UserEvent {
    /// The watcher saw files change.
    Files(Batch),
    /// The checklist's worker has news.
    Checklist,
    /// A program building in the background is ready.
    Built,
}

struct App {
    /// The scripts' errors at start-up, reported once the window is up.
    startup_script_errors: Vec<String>,
    workspace: Workspace,
    /// The scene, its timeline and (once the context exists) the canvas.
    session: Session,
    proxy: EventLoopProxy<UserEvent>,
    live: Option<Live>,
    watcher: Option<Watcher>,
    overlay: Option<Overlay>,
    gl: Option<WindowGl>,
    fatal: Option<AppError>,
    mouse: Mouse,
    last_frame: Instant,
    /// Decoded textures, handed to the session's canvas once the context exists.
    textures: Vec<TextureImage>,
    /// What the HUD shows of time (app/frame.rs).
    frame_times: frame::FrameTimes,
    /// When the next frame is presented, and an animation's next is due (app/pace.rs).
    pace: pace::Pacer,
    /// The errors last printed to stderr, so each is printed once.
    reported: Vec<String>,
    /// F9: the window's frames going to a folder, through the recording pipeline.
    recording: Option<(Recorder, PathBuf)>,
    recordings: u32,
    /// F2's checks, from the first F2 on.
    checklist: Option<crate::checklist::Checklist>,
    /// The textures changed since the checks last ran (their worker then decodes them again).
    checks_textures: bool,
    /// F11: full screen, with the panels that were shown before it (app/present.rs).
    full_screen: Option<crate::overlay::Shown>,
    /// Where the window's lines for a person go (saves, recordings, errors): the binary's
    /// stderr.
    err: Box<dyn Write>,
}

/// Writes a line on the window's `err` (the arguments of `writeln!`).
macro_rules! say {
    ($app:expr, $($arg:tt)*) => {{
        let _ = writeln!($app.err, $($arg)*);
    }};
}
pub(crate) use say;

/// Why the window could not open, or stopped.
#[derive(Debug, thiserror::Error)]
pub enum AppError {
    #[error(transparent)]
    Gpu(#[from] GpuError),
    /// winit's reason alone, without the source location it puts before its OS errors.
    #[error("cannot open a window: {reason} (`relief shot` renders without one)")]
    NoWindow { reason: String },
    #[error("window event loop: {0}")]
    EventLoop(#[source] winit::error::EventLoopError),
    /// The renderer could not be made on the window's context, even from the embedded
    /// shaders.
    #[error(transparent)]
    Render(#[from] RenderError),
}

/// Opens the window on `session` and runs until it is closed. `script_errors` are the
/// workspace's script errors at start-up (the session then plays the embedded defaults):
/// shown like a failed save's.
pub fn run(
    workspace: Workspace,
    session: Session,
    textures: Vec<TextureImage>,
    script_errors: Vec<String>,
    mut err: Box<dyn Write>,
) -> Result<(), AppError> {
    crate::gpu::window::require_main_thread()?;
    let event_loop = EventLoop::<UserEvent>::with_user_event()
        .build()
        .map_err(|e| {
            // winit prefixes its OS errors with a source location; users need only the reason.
            let text = e.to_string();
            let reason = match text.rsplit_once(".rs:") {
                Some((_, rest)) => rest.split_once(": ").map_or(rest, |(_, m)| m).to_string(),
                None => text,
            };
            AppError::NoWindow { reason }
        })?;
    event_loop.set_control_flow(ControlFlow::Wait);
    let mut app = App {
        workspace,
        session,
        proxy: event_loop.create_proxy(),
        live: None,
        watcher: None,
        overlay: None,
        gl: None,
        fatal: None,
        mouse: Mouse::default(),
        last_frame: Instant::now(),
        textures,
        frame_times: frame::FrameTimes::default(),
        pace: pace::Pacer::new(pace::Setting::from_env(&mut err)),
        reported: Vec::new(),
        recording: None,
        recordings: 0,
        startup_script_errors: script_errors,
        checklist: None,
        checks_textures: false,
        full_screen: None,
        err,
    };
    event_loop.run_app(&mut app).map_err(AppError::EventLoop)?;
    match app.fatal {
        Some(message) => Err(message),
        None => Ok(()),
    }
}

impl App {
    fn window(&self) -> Option<&Window> {
        self.gl.as_ref().map(|g| g.window())
    }

    /// The pacer follows the refresh of the monitor the window is on.
    fn follow_monitor(&mut self) {
        let refresh = self
            .window()
            .and_then(|w| w.current_monitor())
            .and_then(|m| m.refresh_rate_millihertz());
        self.pace.set_refresh(refresh);
    }

    fn redraw(&self) {
        if let Some(w) = self.window() {
            w.request_redraw();
        }
    }

    fn command(&mut self, event_loop: &ActiveEventLoop, command: Command) {
        let effect = self.session.scene.apply(command);
        self.effect(event_loop, effect);
        self.redraw();
    }

    fn effect(&mut self, event_loop: &ActiveEventLoop, effect: Effect) {
        match effect {
            Effect::None => {}
            Effect::Quit => event_loop.exit(),
            Effect::Reload => self.reload(),
            Effect::ToggleHud => {
                if let Some(o) = &mut self.overlay {
                    o.hud = !o.hud;
                }
            }
            Effect::ToggleChecklist => self.toggle_checklist(),
            Effect::Screenshot => self.screenshot(),
            Effect::Record => self.toggle_recording(),
            Effect::NextStep | Effect::PreviousStep | Effect::FirstStep => {
                self.go_to_step(event_loop, effect)
            }
            Effect::ToggleSteps => {
                if let Some(o) = &mut self.overlay {
                    o.steps = !o.steps;
                }
            }
            Effect::FullScreen => self.toggle_full_screen(),
        }
    }

    /// What the timeline asked of the window during a frame, besides its screenshots (saved
    /// as their events fired): q quits, v reloads, the panels and F9 follow, and the errors
    /// go to stderr and the error panel.
    fn after_timeline(
        &mut self,
        event_loop: &ActiveEventLoop,
        played: Played,
        effects: Vec<Effect>,
        errors: Vec<String>,
    ) {
        for e in effects {
            self.effect(event_loop, e);
        }
        if !errors.is_empty() {
            for e in &errors {
                say!(self, "{e}");
            }
            if let Some(live) = &mut self.live {
                live.status.script_errors = errors;
            }
        }
        match played {
            Played::Quit => event_loop.exit(),
            Played::Reload => self.reload(),
            Played::Held => self.say_step(),
            Played::Reached | Played::Stopped(_) => {}
        }
    }

    /// The context, the renderer and the watcher: made on the first resume.
    fn start(&mut self, event_loop: &ActiveEventLoop) -> Result<(), AppError> {
        let attributes = Window::default_attributes()
            .with_title(TITLE)
            .with_inner_size(LogicalSize::new(900.0, 600.0));
        let gl = WindowGl::new(event_loop, attributes)?;
        // Shaders that fail at start-up: the embedded defaults draw under the error until the
        // first good save (the watcher follows the workspace's files all the same).
        let (mut r, shader_errors) =
            match Renderer::new_for(&gl.gpu, &self.workspace, &Kind::WINDOW) {
                Ok(r) => (r, Vec::new()),
                Err(e @ (RenderError::Source(_) | RenderError::Program(_))) => {
                    let fallback = self.workspace.default_shaders();
                    let r = Renderer::new(&gl.gpu, &fallback)?;
                    (r, crate::panels::error_lines(&e.to_string()))
                }
                Err(e) => return Err(e.into()),
            };
        let (textures, refused) = fitting(&gl.gpu, std::mem::take(&mut self.textures));
        for e in refused {
            say!(self, "relief: {e} (skipped)");
        }
        r.set_textures(&gl.gpu, &textures);
        let scene = &mut self.session.scene;
        scene.apply(Command::TextureCount(textures.len()));
        let mut live = Live::new(&self.workspace, &r).linking_now(&Kind::WINDOW);
        live.status.shader_errors = shader_errors;
        live.status.script_errors = std::mem::take(&mut self.startup_script_errors);
        let proxy = self.proxy.clone();
        match live.watch(Debounce::EDITOR, move |batch| {
            let _ = proxy.send_event(UserEvent::Files(batch));
        }) {
            Ok(w) => self.watcher = Some(w),
            Err(e) => say!(
                self,
                "relief: {e}; saves will not reload by themselves (press v)"
            ),
        }
        self.live = Some(live);
        let mut canvas = Canvas::new(&gl.gpu, r, textures, &self.workspace);
        // Saves compile on a context of their own, unless the hitch bench asks not to; the
        // window keeps drawing meanwhile (app/reload.rs).
        if !crate::build::inline_for_bench() {
            let proxy = self.proxy.clone();
            canvas.builder.build_in_background(gl.sharer(), move || {
                let _ = proxy.send_event(UserEvent::Built);
            });
        }
        self.session.attach(canvas);
        match Overlay::new(&gl.gpu, gl.window()) {
            Ok(o) => self.overlay = Some(o),
            Err(e) => say!(self, "relief: {e} (running without the overlay)"),
        }
        let (width, height) = gl.size();
        let scene = &mut self.session.scene;
        scene.apply(Command::Resize { width, height });
        scene.apply(Command::Scale(gl.window().scale_factor() as f32));
        self.pace.set_renderer(&gl.gpu.info().renderer);
        self.gl = Some(gl);
        self.follow_monitor();
        log::info!("{}", self.pace.describe());
        self.last_frame = Instant::now();
        // Start-up errors go to stderr, the title and the overlay like a failed save's.
        self.after_reload(crate::live::Outcome::default());
        self.redraw();
        Ok(())
    }
}

impl ApplicationHandler<UserEvent> for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.gl.is_some() {
            return;
        }
        if let Err(e) = self.start(event_loop) {
            self.fatal = Some(e);
            event_loop.exit();
        }
    }

    fn user_event(&mut self, _event_loop: &ActiveEventLoop, event: UserEvent) {
        match event {
            UserEvent::Files(batch) => self.on_files(batch),
            UserEvent::Checklist => self.on_checklist(),
            UserEvent::Built => self.on_built(),
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let consumed = match (&mut self.overlay, &self.gl) {
            (Some(overlay), Some(gl)) => overlay.on_event(gl.window(), &event),
            _ => false,
        };
        if self.overlay_took(&event, consumed) {
            return;
        }
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Moved(_) => self.follow_monitor(),
            WindowEvent::Resized(size) => {
                if let Some(gl) = &self.gl {
                    gl.resize(size.width, size.height);
                }
                self.follow_monitor();
                let command = Command::Resize {
                    width: size.width,
                    height: size.height,
                };
                self.command(event_loop, command);
            }
            // A Retina screen, Windows display scaling, or the window moved to such a screen
            // (a Resized with the new device size follows).
            WindowEvent::ScaleFactorChanged { scale_factor, .. } => {
                self.command(event_loop, Command::Scale(scale_factor as f32));
            }
            WindowEvent::KeyboardInput {
                event,
                is_synthetic,
                ..
            } => self.keyboard(event_loop, &event, is_synthetic),
            WindowEvent::CursorMoved { .. }
            | WindowEvent::MouseInput { .. }
            | WindowEvent::MouseWheel { .. } => self.mouse_event(event_loop, &event),
            WindowEvent::RedrawRequested => self.draw(event_loop),
            _ => {}
        }
    }

    fn new_events(&mut self, _event_loop: &ActiveEventLoop, cause: StartCause) {
        if let StartCause::ResumeTimeReached { .. } = cause {
            self.on_build_tick();
        }
    }

    /// The loop wakes when the animation's next frame is due (app/pace.rs), and every 100 ms
    /// while a save builds: the HUD's compile time moves on, and a worker stuck in a
    /// superseded compile is replaced (build/background.rs).
    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        let now = Instant::now();
        if self.pace.take_due(now) {
            self.redraw();
        }
        let tick = self
            .building()
            .then(|| now + std::time::Duration::from_millis(100));
        let wake = tick.into_iter().chain(self.pace.due()).min();
        event_loop.set_control_flow(wake.map_or(ControlFlow::Wait, ControlFlow::WaitUntil));
    }

    fn exiting(&mut self, _event_loop: &ActiveEventLoop) {
        // A recording in progress is finished (its frames flushed); GL objects free themselves
        // whenever they drop, since each keeps the context alive.
        self.watcher = None;
        self.checklist = None;
        // An idle build worker is joined; one stuck in a compile is left to the process's end.
        if let Some(c) = self.session.canvas_mut() {
            c.builder.end(std::time::Duration::from_millis(300));
        }
        if self.recording.is_some() {
            self.toggle_recording();
        }
    }
}
