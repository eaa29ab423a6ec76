//! The window's input: winit keys mapped to the key table, key presses through the session
//! (a script's binding, else the table; SPACE holds a running timeline, PAGEDOWN and PAGEUP
//! go to steps while the window presents, app/present.rs), and the mouse turned into the
//! scene's commands in logical pixels.

use super::{say, App};
use crate::scene::{Command, Key};
use std::io::Write;
use std::time::Instant;
use winit::event::{ElementState, KeyEvent, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::ActiveEventLoop;
use winit::keyboard::{Key as WinitKey, KeyCode, NamedKey, PhysicalKey};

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
            NamedKey::F2 => Key::F2,
            NamedKey::F3 => Key::F3,
            NamedKey::F9 => Key::F9,
            NamedKey::F11 => Key::F11,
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
pub(super) struct Mouse {
    /// In logical pixels (winit's device pixels over the scene's scale).
    position: Option<(f64, f64)>,
    left: bool,
    middle: bool,
    right: bool,
}

impl App {
    /// Presses that winit makes up on focus-in (keys already held) are not the user's.
    pub(super) fn keyboard(
        &mut self,
        event_loop: &ActiveEventLoop,
        event: &KeyEvent,
        synthetic: bool,
    ) {
        if synthetic || event.state != ElementState::Pressed {
            return;
        }
        if let Some(key) = map_key(event) {
            // A held PAGEDOWN moves a light on and on, but goes one step only.
            let repeats = key.repeats() && self.remote(key).is_none();
            if !event.repeat || repeats {
                self.key(event_loop, key);
            }
        }
    }

    /// A key press: a script binding when one exists, else the key table.
    fn key(&mut self, event_loop: &ActiveEventLoop, key: Key) {
        if key == Key::Space && self.session.running() {
            // While a timeline plays, SPACE pauses and resumes it (and the scene clock).
            let playing = self.session.toggle_playing();
            let p = self.session.player();
            say!(
                self,
                "relief: timeline {} at {:.2} s of {:.2} s",
                if playing { "resumed" } else { "paused" },
                p.now(),
                p.end()
            );
            self.last_frame = Instant::now();
            self.redraw();
            return;
        }
        if let Some(step) = self.remote(key) {
            return self.effect(event_loop, step);
        }
        let bound = self.session.scene.bindings.contains(&key);
        match self.session.press(key) {
            Ok(effects) => {
                for e in effects {
                    self.effect(event_loop, e);
                }
                if let (true, Some(live)) = (bound, &mut self.live) {
                    live.status.script_errors.clear();
                }
            }
            Err(e) => {
                say!(self, "{e}");
                if let Some(live) = &mut self.live {
                    live.status.script_errors = vec![e.to_string()];
                }
            }
        }
        self.redraw();
    }

    /// What happens to a mouse event before the scene sees it; true when it ends there
    /// (the overlay used it: a slider is being dragged).
    pub(super) fn overlay_took(&mut self, event: &WindowEvent, consumed: bool) -> bool {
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
            self.set_button(*button, false);
        }
        if consumed && mouse {
            // The camera and lights stay put.
            if let WindowEvent::CursorMoved { position, .. } = event {
                let scale = self.session.scene.scale as f64;
                self.mouse.position = Some((position.x / scale, position.y / scale));
            }
            self.redraw();
            return true;
        }
        if let (WindowEvent::CursorMoved { .. }, Some(o)) = (event, &self.overlay) {
            // egui decides what the pointer is over from the last frame: keep it current.
            if o.hud {
                self.redraw();
            }
        }
        false
    }

    fn set_button(&mut self, button: MouseButton, pressed: bool) {
        match button {
            MouseButton::Left => self.mouse.left = pressed,
            MouseButton::Middle => self.mouse.middle = pressed,
            MouseButton::Right => self.mouse.right = pressed,
            _ => {}
        }
    }

    /// Drags orbit the camera (left) or move the selected light (middle: depth, right: under
    /// the cursor); the wheel steps facteurZ. winit gives device pixels; the scene's mouse
    /// commands take logical ones.
    pub(super) fn mouse_event(&mut self, event_loop: &ActiveEventLoop, event: &WindowEvent) {
        let scale = self.session.scene.scale as f64;
        match *event {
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
                self.set_button(button, pressed);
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
            _ => {}
        }
    }
}
