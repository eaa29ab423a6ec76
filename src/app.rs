//! The window: a winit `ApplicationHandler` that turns events into [`Command`]s, applies them
//! to the [`Scene`] and draws with the shared [`Renderer`]. It holds no behaviour of its own.

use crate::capture::host::RenderHost;
use crate::capture::record::{Recorder, Sink, Writer};
use crate::capture::{self, Frame};
use crate::gpu::window::WindowGl;
use crate::gpu::Target;
use crate::live::{Live, Outcome};
use crate::overlay::{Figures, Overlay};
use crate::render::{Output, Renderer};
use crate::scene::{Command, Effect, Key, Scene};
use crate::script::player::{Cue, Player};
use crate::script::ScriptSet;
use crate::textures::TextureImage;
use crate::watch::{Batch, Watcher};
use crate::workspace::Workspace;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;
use winit::application::ApplicationHandler;
use winit::dpi::LogicalSize;
use winit::event::{ElementState, KeyEvent, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop, EventLoopProxy};
use winit::keyboard::{Key as WinitKey, KeyCode, NamedKey, PhysicalKey};
use winit::window::{Window, WindowId};

pub const TITLE: &str = "relief";

/// Maps a winit key event to a key of the table (numpad PLUS/MINUS included).
pub fn map_key(event: &KeyEvent) -> Option<Key> {
    if let PhysicalKey::Code(code) = event.physical_key {
        match code {
            KeyCode::NumpadAdd => return Some(Key::Plus),
            KeyCode::NumpadSubtract => return Some(Key::Minus),
            _ => {}
        }
    }
    match &event.logical_key {
        WinitKey::Named(named) => Some(match named {
            NamedKey::Home => Key::Home,
            NamedKey::ArrowUp => Key::Up,
            NamedKey::ArrowDown => Key::Down,
            NamedKey::ArrowLeft => Key::Left,
            NamedKey::ArrowRight => Key::Right,
            NamedKey::PageUp => Key::PageUp,
            NamedKey::PageDown => Key::PageDown,
            NamedKey::Space => Key::Space,
            NamedKey::Escape => Key::Escape,
            NamedKey::F1 => Key::F1,
            NamedKey::F9 => Key::F9,
            NamedKey::F12 => Key::F12,
            _ => return None,
        }),
        // '=' shares its key with '+' on most layouts.
        WinitKey::Character(s) if s.as_str() == "=" => Some(Key::Plus),
        WinitKey::Character(s) => Key::parse(s).ok().or_else(|| Key::parse_bindable(s)),
        _ => None,
    }
}

#[derive(Default)]
struct Mouse {
    /// In logical pixels (winit's device pixels over the scene's scale).
    position: Option<(f64, f64)>,
    left: bool,
    middle: bool,
    right: bool,
}

/// Events from other threads, delivered on the GL thread.
#[derive(Debug)]
pub enum UserEvent {
    /// The watcher saw files change.
    Files(Batch),
}

struct App {
    workspace: Workspace,
    scene: Scene,
    proxy: EventLoopProxy<UserEvent>,
    live: Option<Live>,
    watcher: Option<Watcher>,
    overlay: Option<Overlay>,
    renderer: Option<Renderer>,
    gl: Option<WindowGl>,
    fatal: Option<String>,
    mouse: Mouse,
    last_frame: Instant,
    shots: u32,
    /// Decoded textures, uploaded once the context exists.
    textures: Vec<TextureImage>,
    frame_ms: f64,
    /// The errors last printed to stderr, so each is printed once.
    reported: Vec<String>,
    /// The scripts' timeline, playing live (SPACE pauses it while it runs).
    player: Option<Player>,
    /// The script set the player was made from (a reload makes a new one).
    played: Option<Arc<ScriptSet>>,
    playing: bool,
    /// F9: the window's frames going to a folder, through the recording pipeline.
    recording: Option<(Recorder, PathBuf)>,
    recordings: u32,
}

/// Opens the window and runs until it is closed. Returns an error line on failure.
pub fn run(workspace: Workspace, scene: Scene, textures: Vec<TextureImage>) -> Result<(), String> {
    let event_loop = EventLoop::<UserEvent>::with_user_event()
        .build()
        .map_err(|e| {
            // winit prefixes its OS errors with a source location; users need only the reason.
            let text = e.to_string();
            let reason = match text.rsplit_once(".rs:") {
                Some((_, rest)) => rest.split_once(": ").map_or(rest, |(_, m)| m).to_string(),
                None => text,
            };
            format!("cannot open a window: {reason} (`relief shot` renders without one)")
        })?;
    event_loop.set_control_flow(ControlFlow::Wait);
    let mut app = App {
        workspace,
        scene,
        proxy: event_loop.create_proxy(),
        live: None,
        watcher: None,
        overlay: None,
        renderer: None,
        gl: None,
        fatal: None,
        mouse: Mouse::default(),
        last_frame: Instant::now(),
        shots: 0,
        textures,
        frame_ms: 0.0,
        reported: Vec::new(),
        player: None,
        played: None,
        playing: true,
        recording: None,
        recordings: 0,
    };
    event_loop
        .run_app(&mut app)
        .map_err(|e| format!("window event loop: {e}"))?;
    match app.fatal {
        Some(message) => Err(message),
        None => Ok(()),
    }
}

impl App {
    fn window(&self) -> Option<&Window> {
        self.gl.as_ref().map(|g| g.window())
    }

    fn redraw(&self) {
        if let Some(w) = self.window() {
            w.request_redraw();
        }
    }

    /// A key press: a script binding when one exists, else the key table.
    fn key(&mut self, event_loop: &ActiveEventLoop, key: Key) {
        if key == Key::Space && self.player.as_ref().is_some_and(|p| !p.finished()) {
            // While a timeline plays, SPACE pauses and resumes it (and the scene clock).
            self.playing = !self.playing;
            if let Some(p) = &self.player {
                eprintln!(
                    "relief: timeline {} at {:.2} s of {:.2} s",
                    if self.playing { "resumed" } else { "paused" },
                    p.now(),
                    p.end()
                );
            }
            self.last_frame = Instant::now();
            self.redraw();
            return;
        }
        let scripts = self.workspace.scripts().cloned();
        match scripts {
            Some(set) if self.scene.bindings.contains(&key) => {
                match set.press(key, &mut self.scene) {
                    Ok(effects) => {
                        for e in effects {
                            self.effect(event_loop, e);
                        }
                        if let Some(live) = &mut self.live {
                            live.status.script_errors.clear();
                        }
                    }
                    Err(e) => {
                        eprintln!("{e}");
                        if let Some(live) = &mut self.live {
                            live.status.script_errors = vec![e.to_string()];
                        }
                    }
                }
            }
            _ => self.command(event_loop, Command::Key(key)),
        }
        self.redraw();
    }

    fn command(&mut self, event_loop: &ActiveEventLoop, command: Command) {
        let effect = self.scene.apply(command);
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
            Effect::Screenshot => self.screenshot(),
            Effect::Record => self.toggle_recording(),
        }
    }

    /// F9: starts recording the window's frames to `relief-rec-NNN/`, or stops and says where.
    fn toggle_recording(&mut self) {
        if let Some((recorder, dir)) = self.recording.take() {
            match recorder.finish() {
                Ok(n) => eprintln!("relief: recorded {n} frames to {}", dir.display()),
                Err(e) => eprintln!("relief: recording failed: {e}"),
            }
            return;
        }
        let Some(gl) = &self.gl else {
            return;
        };
        let (w, h) = self.scene.viewport;
        // The next folder that does not exist yet: earlier sessions' recordings stay whole.
        let dir = loop {
            self.recordings += 1;
            let dir = self
                .workspace
                .root()
                .join(format!("relief-rec-{:03}", self.recordings));
            if !dir.exists() {
                break dir;
            }
        };
        let started = Writer::new(Sink::Pngs(dir.clone()), w, h, 60.0)
            .and_then(|writer| Recorder::new(&gl.gpu, w, h, writer));
        match started {
            Ok(r) => {
                eprintln!("relief: recording to {} (F9 stops)", dir.display());
                self.recording = Some((r, dir));
                self.redraw();
            }
            Err(e) => eprintln!("relief: cannot record: {e}"),
        }
    }

    /// A new player when the scripts (re)loaded; it carries on from the old one's time.
    fn sync_player(&mut self) {
        let set = self.workspace.scripts().cloned();
        let same = match (&set, &self.played) {
            (Some(a), Some(b)) => Arc::ptr_eq(a, b),
            (None, None) => true,
            _ => false,
        };
        if same {
            return;
        }
        let was = self.player.as_ref().map(Player::now);
        self.player = set
            .as_ref()
            .map(|s| Player::new(s))
            .filter(Player::has_timeline);
        if let (Some(p), Some(t)) = (&mut self.player, was) {
            p.skip_to(t);
        }
        self.played = set;
    }

    /// What the timeline asked for during a frame.
    fn on_cues(&mut self, event_loop: &ActiveEventLoop, cues: Vec<Cue>) {
        for cue in cues {
            match cue {
                Cue::Screenshot { name, .. } => self.screenshot_named(&format!("{name}.png")),
                Cue::Effect(e) => self.effect(event_loop, e),
                Cue::Failure(e) | Cue::Error(e) => {
                    eprintln!("{e}");
                    if let Some(live) = &mut self.live {
                        live.status.script_errors = vec![e.to_string()];
                    }
                }
            }
        }
    }

    /// Key `v`: re-read everything now.
    fn reload(&mut self) {
        let (Some(gl), Some(renderer), Some(live)) = (&self.gl, &mut self.renderer, &mut self.live)
        else {
            return;
        };
        let outcome = live.force(&gl.gpu, renderer, &mut self.workspace);
        self.after_reload(outcome);
    }

    fn on_files(&mut self, batch: Batch) {
        let (Some(gl), Some(renderer), Some(live)) = (&self.gl, &mut self.renderer, &mut self.live)
        else {
            return;
        };
        let outcome = live.on_batch(&batch, &gl.gpu, renderer, &mut self.workspace);
        if outcome != Outcome::default() {
            log::info!(
                "reload {:.1} ms after the first file event",
                batch.first_event.elapsed().as_secs_f64() * 1e3
            );
            self.after_reload(outcome);
        }
    }

    /// Reports the reload on stderr (each error once) and in the title, and redraws.
    fn after_reload(&mut self, outcome: Outcome) {
        let (Some(gl), Some(renderer), Some(live)) = (&self.gl, &self.renderer, &self.live) else {
            return;
        };
        if outcome.textures_changed {
            self.scene
                .apply(Command::TextureCount(renderer.texture_count()));
        }
        // A good script reload: the f cycle, the params and the bound keys follow it.
        if let Some(names) = outcome.surfaces {
            self.scene.apply(Command::Surfaces(names));
        }
        if let Some(params) = outcome.params {
            self.scene.apply(Command::Params(params));
        }
        if let Some(keys) = outcome.bindings {
            self.scene.apply(Command::Bindings(keys));
        }
        let status = &live.status;
        let errors: Vec<String> = status
            .script_errors
            .iter()
            .chain(&status.shader_errors)
            .chain(&status.texture_errors)
            .cloned()
            .collect();
        if errors != self.reported {
            for e in errors.iter().filter(|e| !self.reported.contains(e)) {
                eprintln!("{e}");
            }
            if errors.is_empty() {
                eprintln!("relief: all good again");
            }
            self.reported = errors;
        }
        if let Some(crate::render::Refresh::Rebuilt { compile_ms }) = outcome.shaders {
            eprintln!("relief: shaders rebuilt in {compile_ms:.1} ms");
        }
        let title = match status
            .script_errors
            .first()
            .or(status.shader_errors.first())
        {
            Some(first) => format!("{TITLE} — error: {first}"),
            None => TITLE.to_string(),
        };
        gl.window().set_title(&title);
        gl.window().request_redraw();
    }

    /// F12: the current frame through the same off-screen path as `relief shot`.
    fn screenshot(&mut self) {
        // The next name not taken yet, so an earlier session's shots are not overwritten.
        let name = loop {
            self.shots += 1;
            let name = format!("relief-{:03}.png", self.shots);
            if !self.workspace.root().join(&name).exists() {
                break name;
            }
        };
        self.screenshot_named(&name);
    }

    fn screenshot_named(&mut self, file: &str) {
        let (Some(gl), Some(renderer)) = (&self.gl, &self.renderer) else {
            return;
        };
        save_frame(
            &gl.gpu,
            renderer,
            &self.scene,
            &self.workspace.root().join(file),
        );
    }

    fn draw(&mut self, event_loop: &ActiveEventLoop) {
        let now = Instant::now();
        let dt = now.duration_since(self.last_frame).as_secs_f64();
        self.last_frame = now;
        // Long stalls (a dragged window, a debugger) should not make the animation jump.
        let dt = dt.min(0.1);
        self.sync_player();
        let (Some(gl), Some(renderer)) = (&self.gl, &self.renderer) else {
            return;
        };
        let mut cues = Vec::new();
        match (&mut self.player, self.workspace.scripts()) {
            (Some(player), Some(set)) if !player.finished() => {
                if self.playing {
                    // The timeline drives the scene clock, as in `relief record`.
                    let mut host = RenderHost::new(&gl.gpu, renderer, set, &self.textures);
                    let t = player.now() + dt;
                    let root = self.workspace.root().to_path_buf();
                    let on_cue = &mut |now: &Scene, _: &[&str], cue: Cue| match cue {
                        // Taken as its event fires, before later events of this frame.
                        Cue::Screenshot { name, .. } => {
                            save_frame(&gl.gpu, renderer, now, &root.join(format!("{name}.png")));
                            true
                        }
                        other => {
                            cues.push(other);
                            true
                        }
                    };
                    player.advance_each(set, &mut self.scene, t, Some(&mut host), on_cue);
                }
            }
            _ => {
                self.scene.apply(Command::Advance(dt));
            }
        }
        let captions: Vec<String> = self
            .player
            .as_ref()
            .map(|p| p.captions().into_iter().map(String::from).collect())
            .unwrap_or_default();
        let captions: Vec<&str> = captions.iter().map(String::as_str).collect();
        let mut stop_recording = false;
        if let Some((recorder, _)) = &mut self.recording {
            if self.scene.viewport != recorder.size() {
                eprintln!("relief: the window changed size: recording stopped");
                stop_recording = true;
            } else if let Err(e) = recorder.frame(&gl.gpu, renderer, &self.scene, &captions) {
                eprintln!("relief: recording failed: {e}");
                stop_recording = true;
            }
        }
        let (width, height) = gl.size();
        renderer.draw(
            &gl.gpu,
            &self.scene,
            &Target::Window { width, height },
            Output::Color,
        );
        if let (Some(overlay), Some(live)) = (&mut self.overlay, &self.live) {
            let names = renderer.texture_names();
            let workspace = self.workspace.describe();
            let figures = Figures {
                status: &live.status,
                frame_ms: self.frame_ms,
                texture_names: &names,
                workspace: &workspace,
            };
            let painted = overlay.paint(
                gl.window(),
                (width, height),
                &self.scene,
                &figures,
                &captions,
            );
            if painted.repaint || !painted.changes.is_empty() {
                gl.window().request_redraw();
            }
            for (name, v) in painted.changes {
                if let Err(e) = self.scene.set(&name, crate::scene::props::Value::Float(v)) {
                    log::warn!("{e}");
                }
            }
        }
        // The frame time the HUD shows: drawing, before the wait for the swap.
        self.frame_ms = now.elapsed().as_secs_f64() * 1e3;
        if let Err(e) = gl.present() {
            log::warn!("{e}");
        }
        let timeline = self.playing && self.player.as_ref().is_some_and(|p| !p.finished());
        if !self.scene.paused || timeline || self.recording.is_some() {
            gl.window().request_redraw();
        }
        if stop_recording {
            self.toggle_recording();
        }
        self.on_cues(event_loop, cues);
    }
}

/// Saves `scene` as a PNG through the off-screen path of `relief shot`, and says where.
fn save_frame(gpu: &crate::gpu::Gpu, renderer: &Renderer, scene: &Scene, path: &std::path::Path) {
    let result = capture::render_frame(gpu, renderer, scene, Output::Color)
        .map_err(|e| e.to_string())
        .and_then(|frame: Frame| frame.save(path).map_err(|e| e.to_string()));
    match result {
        Ok(()) => eprintln!("relief: saved {}", path.display()),
        Err(e) => eprintln!("relief: screenshot failed: {e}"),
    }
}

impl ApplicationHandler<UserEvent> for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.gl.is_some() {
            return;
        }
        let attributes = Window::default_attributes()
            .with_title(TITLE)
            .with_inner_size(LogicalSize::new(900.0, 600.0));
        let gl = match WindowGl::new(event_loop, attributes) {
            Ok(gl) => gl,
            Err(e) => {
                self.fatal = Some(e.to_string());
                event_loop.exit();
                return;
            }
        };
        match Renderer::new(&gl.gpu, &self.workspace) {
            Ok(mut r) => {
                for e in r.set_textures(&gl.gpu, &self.textures) {
                    eprintln!("relief: {e} (skipped)");
                }
                self.scene.apply(Command::TextureCount(r.texture_count()));
                let live = Live::new(&self.workspace, &r);
                let proxy = self.proxy.clone();
                match live.watch(move |batch| {
                    let _ = proxy.send_event(UserEvent::Files(batch));
                }) {
                    Ok(w) => self.watcher = Some(w),
                    Err(e) => {
                        eprintln!("relief: {e}; saves will not reload by themselves (press v)")
                    }
                }
                self.live = Some(live);
                self.renderer = Some(r);
            }
            Err(e) => {
                self.fatal = Some(e.to_string());
                event_loop.exit();
                return;
            }
        }
        match Overlay::new(&gl.gpu, gl.window()) {
            Ok(o) => self.overlay = Some(o),
            Err(e) => eprintln!("relief: {e} (running without the overlay)"),
        }
        let (width, height) = gl.size();
        self.scene.apply(Command::Resize { width, height });
        self.scene
            .apply(Command::Scale(gl.window().scale_factor() as f32));
        self.gl = Some(gl);
        self.last_frame = Instant::now();
        self.redraw();
    }

    fn user_event(&mut self, _event_loop: &ActiveEventLoop, event: UserEvent) {
        match event {
            UserEvent::Files(batch) => self.on_files(batch),
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let consumed = match (&mut self.overlay, &self.gl) {
            (Some(overlay), Some(gl)) => overlay.on_event(gl.window(), &event),
            _ => false,
        };
        let mouse = matches!(
            event,
            WindowEvent::MouseInput { .. }
                | WindowEvent::CursorMoved { .. }
                | WindowEvent::MouseWheel { .. }
        );
        // A release always ends a drag, wherever it happens.
        if let WindowEvent::MouseInput {
            state: ElementState::Released,
            button,
            ..
        } = event
        {
            match button {
                MouseButton::Left => self.mouse.left = false,
                MouseButton::Middle => self.mouse.middle = false,
                MouseButton::Right => self.mouse.right = false,
                _ => {}
            }
        }
        // winit gives device pixels; the scene's mouse commands take logical ones.
        let scale = self.scene.scale as f64;
        if consumed && mouse {
            // A slider is being used: the camera and lights stay put.
            if let WindowEvent::CursorMoved { position, .. } = event {
                self.mouse.position = Some((position.x / scale, position.y / scale));
            }
            self.redraw();
            return;
        }
        if let (WindowEvent::CursorMoved { .. }, Some(o)) = (&event, &self.overlay) {
            // egui decides what the pointer is over from the last frame: keep it current.
            if o.hud {
                self.redraw();
            }
        }
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(size) => {
                if let Some(gl) = &self.gl {
                    gl.resize(size.width, size.height);
                }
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
            // Presses that winit makes up on focus-in (keys already held) are not the user's.
            WindowEvent::KeyboardInput {
                event,
                is_synthetic: false,
                ..
            } if event.state == ElementState::Pressed => {
                if let Some(key) = map_key(&event) {
                    if !event.repeat || key.repeats() {
                        self.key(event_loop, key);
                    }
                }
            }
            WindowEvent::CursorMoved { position, .. } => {
                let (x, y) = (position.x / scale, position.y / scale);
                if let Some((px, py)) = self.mouse.position {
                    let (dx, dy) = ((x - px) as f32, (y - py) as f32);
                    if self.mouse.left {
                        self.command(event_loop, Command::Orbit { dx, dy });
                    }
                    if self.mouse.middle {
                        self.command(event_loop, Command::LightDepth { dy });
                    }
                    if self.mouse.right {
                        let (x, y) = (x as f32, y as f32);
                        self.command(event_loop, Command::LightToCursor { x, y });
                    }
                }
                self.mouse.position = Some((x, y));
            }
            WindowEvent::MouseInput { state, button, .. } => {
                let pressed = state == ElementState::Pressed;
                match button {
                    MouseButton::Left => self.mouse.left = pressed,
                    MouseButton::Middle => self.mouse.middle = pressed,
                    MouseButton::Right => self.mouse.right = pressed,
                    _ => {}
                }
                if pressed && matches!(button, MouseButton::Middle | MouseButton::Right) {
                    if let Some((x, y)) = self.mouse.position {
                        let (x, y) = (x as f32, y as f32);
                        self.command(event_loop, Command::PickLight { x, y });
                        if button == MouseButton::Right {
                            self.command(event_loop, Command::LightToCursor { x, y });
                        }
                    }
                }
            }
            WindowEvent::MouseWheel { delta, .. } => {
                let notches = match delta {
                    MouseScrollDelta::LineDelta(_, y) => y,
                    MouseScrollDelta::PixelDelta(p) => (p.y / 50.0) as f32,
                };
                if notches != 0.0 {
                    self.command(event_loop, Command::Wheel(notches));
                }
            }
            WindowEvent::RedrawRequested => self.draw(event_loop),
            _ => {}
        }
    }

    fn exiting(&mut self, _event_loop: &ActiveEventLoop) {
        // A recording in progress is finished (its frames flushed); GL objects free themselves
        // whenever they drop, since each keeps the context alive.
        self.watcher = None;
        if self.recording.is_some() {
            self.toggle_recording();
        }
    }
}
