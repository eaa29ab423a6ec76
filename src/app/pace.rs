//! Frame pacing: the window presents at most one frame per refresh of its display, on a steady
//! beat, as a swap that waits for the display (vsync) would: an animation's frames, and those
//! that input asks for one after another (a drag). A frame after a pause goes at once.
//!
//! A GPU's driver does that in the swap already. A software renderer's swap does not wait
//! (llvmpipe on X11, a virtual display): unpaced, frames would follow one another as fast as
//! it draws them, most of them never shown, each taking both cores from the build worker's
//! compile (a save would show later) and from the rest of the laptop, and each swap falling
//! wherever its frame happened to end.
//!
//! Paced, the loop sleeps until an animation's frame is due, draws it, hands it to the
//! rasteriser (a flush) and holds it until its beat, then presents it. The frame is due a
//! *lead* before its beat, so that it shows what is newest (the keys, a program a save just
//! built) and is still rasterised in time. The lead follows the frames: a frame whose swap still had work left at
//! its beat (it was late) lengthens the lead by that much at once, and each frame that made
//! its beat shortens it a little, so that frames slowed by a compile beside them still make
//! their beats, and the lead comes back once they are quick again.
//!
//! `RELIEF_PACE`: `auto` (the default) paces a software renderer at the display's refresh;
//! `on` paces whatever the renderer; `N` paces at N frames a second; `off` never paces, as for
//! measuring what a frame costs (docs/performance.md).

use std::time::{Duration, Instant};

/// The display's rate when the window's monitor does not say (Xvfb reports 0 Hz).
const FALLBACK_HZ: f64 = 60.0;
/// A frame due within this much is drawn at once: the event loop's timer wakes to the
/// millisecond, and waiting for less would only spin.
const EARLY: Duration = Duration::from_millis(1);
/// A swap that takes longer than this after the beat had rasterising left to do.
const SWAP_DONE: Duration = Duration::from_micros(1500);
/// How much each frame that made its beat takes off the lead: a slow return, so that late
/// frames stay rare while the frames' time holds.
const LEAD_STEP: Duration = Duration::from_micros(20);
const MIN_LEAD: Duration = Duration::from_millis(1);

/// How the window paces its frames, from `RELIEF_PACE`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Setting {
    /// At the display's refresh when the renderer is software (the default).
    Auto,
    /// At the display's refresh, whatever the renderer.
    On,
    /// Never.
    Off,
    /// This many frames a second, whatever the renderer.
    Rate(f64),
}

/// A `RELIEF_PACE` that names no setting: its text.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("RELIEF_PACE={0:?} is not `auto`, `on`, `off` or a rate from 1 to 1000 frames a second; using `auto`")]
pub struct BadPace(pub String);

impl Setting {
    /// The setting named by `value` (`RELIEF_PACE`'s text), or what is wrong with it.
    pub fn parse(value: Option<&str>) -> Result<Setting, BadPace> {
        match value.map(str::trim) {
            None | Some("" | "auto") => Ok(Setting::Auto),
            Some("on") => Ok(Setting::On),
            Some("off") => Ok(Setting::Off),
            Some(text) => match text.parse::<f64>() {
                Ok(hz) if hz.is_finite() && (1.0..=1000.0).contains(&hz) => Ok(Setting::Rate(hz)),
                _ => Err(BadPace(text.to_string())),
            },
        }
    }

    /// `RELIEF_PACE` read from the environment; a bad value is said on `err`.
    pub fn from_env(err: &mut dyn std::io::Write) -> Setting {
        let value = std::env::var("RELIEF_PACE").ok();
        Setting::parse(value.as_deref()).unwrap_or_else(|line| {
            let _ = writeln!(err, "relief: {line}");
            Setting::Auto
        })
    }
}

/// Whether the renderer named `renderer` (GL_RENDERER) draws on the CPU, where a swap does not
/// wait for the display.
pub(super) fn is_software(renderer: &str) -> bool {
    [
        "llvmpipe",
        "softpipe",
        "software rasterizer",
        "swiftshader",
        "software renderer",
    ]
    .iter()
    .any(|name| renderer.to_ascii_lowercase().contains(name))
}

/// When the window's next animation frame is presented.
pub(super) struct Pacer {
    setting: Setting,
    /// The renderer draws on the CPU ([`is_software`]).
    software: bool,
    /// The display's refresh, in millihertz, when its monitor says.
    refresh_mhz: Option<u32>,
    /// The last frame's beat: when it was to be presented.
    beat: Option<Instant>,
    /// How long before its beat a frame is due ([`Pacer::want`]).
    lead: Option<Duration>,
    /// When the next frame is due, held back until then.
    due: Option<Instant>,
    /// The last frame drawn was held for its beat (it was not late).
    held: bool,
    /// An F9 recording's rate, which the window keeps while it records, whatever the setting.
    recording: Option<f64>,
}

impl Pacer {
    pub fn new(setting: Setting) -> Pacer {
        Pacer {
            setting,
            software: false,
            refresh_mhz: None,
            beat: None,
            lead: None,
            due: None,
            held: false,
            recording: None,
        }
    }

    /// The context's renderer (GL_RENDERER).
    pub fn set_renderer(&mut self, renderer: &str) {
        self.software = is_software(renderer);
    }

    /// The refresh of the window's monitor (`None` or 0: unknown).
    pub fn set_refresh(&mut self, millihertz: Option<u32>) {
        self.refresh_mhz = millihertz.filter(|&m| m > 0);
    }

    /// An F9 recording at `hz` starts, or (`None`) stops.
    pub fn record_at(&mut self, hz: Option<f64>) {
        self.recording = hz;
    }

    /// The beats a second, or `None` when unpaced.
    pub fn rate(&self) -> Option<f64> {
        match (self.recording, self.setting) {
            (Some(hz), _) => Some(hz),
            (None, Setting::Off) => None,
            (None, Setting::Auto) if !self.software => None,
            (None, Setting::Auto | Setting::On) => {
                Some(self.refresh_mhz.map_or(FALLBACK_HZ, |m| m as f64 / 1e3))
            }
            (None, Setting::Rate(hz)) => Some(hz),
        }
    }

    /// The time from one beat to the next, or `None` when unpaced.
    pub fn period(&self) -> Option<Duration> {
        self.rate().map(|hz| Duration::from_secs_f64(1.0 / hz))
    }

    /// What the pacer does, and why, for the log.
    pub fn describe(&self) -> String {
        let why = match self.setting {
            Setting::Auto if self.software => {
                "the software renderer's swap does not wait for the display"
            }
            Setting::Auto => "the driver's swap waits for the display",
            _ => "RELIEF_PACE",
        };
        match self.rate() {
            Some(hz) => format!("animation paced to {hz:.0} Hz ({why})"),
            None => format!("animation not paced ({why})"),
        }
    }

    /// How long before its beat a frame is due: half a refresh to begin with.
    pub fn lead(&self) -> Option<Duration> {
        let period = self.period()?;
        Some(self.lead.unwrap_or(period / 2).clamp(MIN_LEAD, period))
    }

    /// A frame begins (whatever asked for it): a frame held back is no longer due.
    pub fn began(&mut self) {
        self.due = None;
    }

    /// The animation wants its next frame, at `now`: true to draw it at once; otherwise it is
    /// due at [`Pacer::due`], a lead before the next beat.
    pub fn want(&mut self, now: Instant) -> bool {
        let (Some(period), Some(lead), Some(beat)) = (self.period(), self.lead(), self.beat) else {
            return true;
        };
        let due = beat + (period - lead);
        if due <= now + EARLY {
            return true;
        }
        self.due = Some(due);
        false
    }

    /// When the frame held back is due, if one is.
    pub fn due(&self) -> Option<Instant> {
        self.due
    }

    /// Whether the frame held back is due at `now` (it is then no longer held).
    pub fn take_due(&mut self, now: Instant) -> bool {
        match self.due {
            Some(due) if due <= now + EARLY => {
                self.due = None;
                true
            }
            _ => false,
        }
    }

    /// A frame is drawn and flushed at `now`: how long to hold it before
    /// presenting it, on the beat after the last one. A frame that missed its beat is
    /// presented at once and the beat starts again from it; if it was late by less than a
    /// refresh, the lead grows by what it missed by (more is the animation starting again).
    pub fn hold(&mut self, now: Instant) -> Option<Duration> {
        let period = self.period()?;
        let next = self.beat.map(|b| b + period);
        self.held = next.is_some_and(|n| n > now);
        match next {
            Some(next) if next > now => {
                self.beat = Some(next);
                Some(next - now)
            }
            missed => {
                let late = missed.map(|n| now - n).filter(|&l| l < period);
                if let (Some(late), Some(lead)) = (late, self.lead()) {
                    self.lead = Some(lead + late);
                }
                self.beat = Some(now);
                None
            }
        }
    }

    /// The frame's swap took `swap`, from its beat on. For a frame held for its beat: longer
    /// than [`SWAP_DONE`], it was still being rasterised at the beat, and the lead grows by
    /// the difference; otherwise it shrinks by [`LEAD_STEP`].
    pub fn presented(&mut self, swap: Duration) {
        let (Some(lead), true) = (self.lead(), self.held) else {
            return;
        };
        self.lead = Some(if swap > SWAP_DONE {
            lead + (swap - SWAP_DONE)
        } else {
            lead.saturating_sub(LEAD_STEP)
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ms(n: u64) -> Duration {
        Duration::from_millis(n)
    }

    #[test]
    fn the_setting_is_read_from_its_text_and_a_bad_one_named() {
        assert_eq!(Setting::parse(None), Ok(Setting::Auto));
        assert_eq!(Setting::parse(Some("auto")), Ok(Setting::Auto));
        assert_eq!(Setting::parse(Some("on")), Ok(Setting::On));
        assert_eq!(Setting::parse(Some(" off ")), Ok(Setting::Off));
        assert_eq!(Setting::parse(Some("30")), Ok(Setting::Rate(30.0)));
        for bad in ["fast", "0", "-5", "inf", "1e9"] {
            let line = Setting::parse(Some(bad)).unwrap_err().to_string();
            assert!(line.contains(&format!("RELIEF_PACE={bad:?}")), "{line}");
        }
    }

    #[test]
    fn software_renderers_are_told_from_gpus() {
        assert!(is_software("llvmpipe (LLVM 15.0.6, 256 bits)"));
        assert!(is_software("softpipe"));
        assert!(is_software("Google SwiftShader"));
        assert!(is_software("Apple Software Renderer"));
        assert!(!is_software("Mesa Intel(R) UHD Graphics 620 (KBL GT2)"));
        assert!(!is_software("NVIDIA GeForce RTX 3060/PCIe/SSE2"));
        assert!(!is_software("Apple M1"));
    }

    #[test]
    fn frames_are_held_to_a_steady_beat_and_a_late_one_goes_at_once() {
        let t0 = Instant::now();
        let mut p = Pacer::new(Setting::On);
        p.set_refresh(Some(50_000));
        assert_eq!(p.period(), Some(ms(20)));
        // The animation's first frame goes at once, and sets the beat.
        assert!(p.want(t0));
        assert_eq!(p.hold(t0), None);
        // Drawn in 7 ms: held until 20 ms after the first, then 40.
        assert_eq!(p.hold(t0 + ms(7)), Some(ms(13)));
        assert_eq!(p.hold(t0 + ms(30)), Some(ms(10)));
        // The beat does not drift with when frames are drawn: the next is at 60 ms.
        assert_eq!(p.hold(t0 + ms(55)), Some(ms(5)));
        // A frame drawn after its beat (at 85 ms, the beat was 80) goes at once, and the beat
        // starts again from it.
        assert_eq!(p.hold(t0 + ms(85)), None);
        assert_eq!(p.hold(t0 + ms(90)), Some(ms(15)));
    }

    #[test]
    fn a_frame_is_due_a_lead_before_its_beat_and_the_lead_follows_late_frames() {
        let t0 = Instant::now();
        let mut p = Pacer::new(Setting::On);
        p.set_refresh(Some(50_000));
        // Half a refresh to begin with.
        assert_eq!(p.lead(), Some(ms(10)));
        assert_eq!(p.hold(t0), None);
        // The missed beat of the first frame of all does not count.
        assert_eq!(p.lead(), Some(ms(10)));
        // Nor its swap, which did all the rasterising.
        p.presented(ms(6));
        let lead = p.lead().unwrap();
        assert_eq!(lead, ms(10));
        // The next frame is due a lead before the beat at 20 ms.
        assert!(!p.want(t0 + ms(2)));
        assert_eq!(p.due(), Some(t0 + ms(20) - lead));
        assert!(!p.take_due(t0 + ms(5)));
        assert!(p.take_due(t0 + ms(20) - lead));
        assert_eq!(p.due(), None);
        // Held for its beat, its swap had no work left: the lead shrinks a little.
        assert_eq!(p.hold(t0 + ms(15)), Some(ms(5)));
        p.presented(Duration::from_micros(500));
        assert_eq!(p.lead(), Some(lead - LEAD_STEP));
        // The next one's swap still had 4 ms of work at its beat: the lead grows by that.
        let lead = p.lead().unwrap();
        assert_eq!(p.hold(t0 + ms(35)), Some(ms(5)));
        p.presented(ms(4));
        assert_eq!(p.lead(), Some(lead + ms(4) - SWAP_DONE));
        // A frame that comes 3 ms after its beat (60 ms) is presented at once, and the lead
        // grows by those 3 ms.
        let lead = p.lead().unwrap();
        assert_eq!(p.hold(t0 + ms(63)), None);
        assert_eq!(p.lead(), Some(lead + ms(3)));
        // A frame asked for by something else (a key) begins: nothing is held any more.
        assert!(!p.want(t0 + ms(64)));
        p.began();
        assert_eq!(p.due(), None);
        // Its swap, which did all the rasterising, does not count again.
        p.presented(ms(10));
        assert_eq!(p.lead(), Some(lead + ms(3)));
        // An animation starting again long after its last beat is not a late frame.
        let lead = p.lead().unwrap();
        assert_eq!(p.hold(t0 + ms(500)), None);
        assert_eq!(p.lead(), Some(lead));
        // Frames that make their beat bring it back, never under MIN_LEAD nor over a refresh.
        let mut at = t0 + ms(500);
        for _ in 0..10_000 {
            at += ms(20);
            assert!(p.hold(at - ms(1)).is_some());
            p.presented(Duration::ZERO);
        }
        assert_eq!(p.lead(), Some(MIN_LEAD));
        assert!(p.hold(at + ms(19)).is_some());
        p.presented(ms(500));
        assert_eq!(p.lead(), Some(ms(20)));
    }

    #[test]
    fn auto_paces_a_software_renderer_at_the_monitors_rate_or_sixty() {
        let t0 = Instant::now();
        let mut p = Pacer::new(Setting::Auto);
        // A GPU's swap waits for the display itself.
        p.set_renderer("NVIDIA GeForce RTX 3060/PCIe/SSE2");
        assert_eq!(p.period(), None);
        assert!(
            p.describe().starts_with("animation not paced"),
            "{}",
            p.describe()
        );
        assert_eq!(p.hold(t0), None);
        assert_eq!(p.hold(t0 + ms(1)), None);
        p.set_renderer("llvmpipe (LLVM 15.0.6, 256 bits)");
        p.set_refresh(Some(0));
        assert_eq!(p.period(), Some(Duration::from_secs_f64(1.0 / 60.0)));
        p.set_refresh(Some(144_000));
        assert_eq!(p.period(), Some(Duration::from_secs_f64(1.0 / 144.0)));
        assert!(
            p.describe().starts_with("animation paced to 144 Hz"),
            "{}",
            p.describe()
        );
        let mut rate = Pacer::new(Setting::Rate(10.0));
        rate.set_refresh(Some(144_000));
        assert_eq!(rate.period(), Some(ms(100)));
        let mut off = Pacer::new(Setting::Off);
        off.set_renderer("llvmpipe");
        assert_eq!(off.hold(t0), None);
        assert!(off.want(t0 + ms(1)));
        assert_eq!(off.hold(t0 + ms(1)), None);
        assert_eq!(off.due(), None);
    }

    #[test]
    fn a_recording_keeps_its_rate_whatever_the_setting() {
        for setting in [
            Setting::Off,
            Setting::Auto,
            Setting::On,
            Setting::Rate(144.0),
        ] {
            let mut p = Pacer::new(setting);
            p.set_renderer("NVIDIA GeForce RTX 3060/PCIe/SSE2");
            p.set_refresh(Some(144_000));
            let before = p.period();
            p.record_at(Some(50.0));
            assert_eq!(p.period(), Some(ms(20)), "{setting:?}");
            p.record_at(None);
            assert_eq!(p.period(), before, "{setting:?}");
        }
    }
}
