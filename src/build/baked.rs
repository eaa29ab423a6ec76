//! Which colour surface program a window frame draws with: the general one, or a baked
//! variant with the scene's state built in ([`BakedFlags`]), made once a state has held, and
//! made first of all by a save (ARCHITECTURE.md, "Contexts and threads").

use super::background::Background;
use crate::gpu::{Gpu, Program};
use crate::render::{BakedFlags, Sources};
use std::collections::HashMap;
use std::rc::Rc;
use std::sync::Arc;

/// Window frames draw with a colour surface program that has the scene's flags built in
/// ([`BakedFlags`]) once the same flags have held for [`HOLD_FRAMES`] frames: a key press
/// keeps the general program meanwhile, so it does not wait for a compile, and off-screen
/// frames (shot, record, test) always use the general one. A save building in the
/// background builds the variant of the state the window draws first ([`Baked::drawn`]):
/// that is what the next frame draws, and it comes back sooner than the general program, so
/// it goes on screen at once ([`Baked::early`]) and stays when the rest of the save
/// goes live ([`Baked::renew`]). None as a program: that variant failed to link (the
/// general program draws the same picture, only slower).
#[derive(Default)]
pub(super) struct Baked {
    last: Option<BakedFlags>,
    held: u32,
    built: HashMap<BakedFlags, Option<Rc<Program>>>,
    /// Asked of the background builds, not back yet.
    asked: Vec<BakedFlags>,
    /// The variant of the save still building, made from its sources.
    early: Option<(BakedFlags, Option<Rc<Program>>)>,
}

const HOLD_FRAMES: u32 = 30;

impl Baked {
    /// The variant for `key` (made from `general`, the general program's sources), once
    /// `key` has been asked for on [`HOLD_FRAMES`] frames in a row; None before, or if it
    /// failed to link. With `builds`, the variant is built in the background (not while a
    /// save builds, whose sources it would not have) and comes back through
    /// [`Baked::insert`]. `now`: linked here on the first frame that asks, without
    /// waiting for the state to hold and without the background builds.
    pub(super) fn get(
        &mut self,
        gpu: &Gpu,
        key: BakedFlags,
        general: &Sources,
        builds: Option<&mut Background>,
        now: bool,
    ) -> Option<Rc<Program>> {
        if self.last == Some(key) {
            self.held = self.held.saturating_add(1);
        } else {
            self.last = Some(key);
            self.held = 1;
        }
        if let Some((_, program)) = self.early.as_ref().filter(|(k, _)| *k == key) {
            return program.clone();
        }
        if let Some(program) = self.built.get(&key) {
            return program.clone();
        }
        if self.held < HOLD_FRAMES && !now {
            return None;
        }
        if let Some(builds) = builds.filter(|_| !now) {
            if !builds.busy() && !self.asked.contains(&key) {
                self.asked.push(key);
                if let Err(e) = builds.variant(key, Arc::new(key.apply(general))) {
                    log::info!("no baked variant for {key:?}: {e}");
                }
            }
            return None;
        }
        let program = match key.apply(general).link(gpu) {
            Ok(p) => {
                log::debug!("baked variant {key:?} linked");
                Some(Rc::new(p))
            }
            Err(e) => {
                log::info!("no baked variant for {key:?}: {e}");
                None
            }
        };
        self.built.insert(key, program.clone());
        program
    }

    /// The last frame drew no shaded colour surface (the heat view): no state is held.
    pub(super) fn not_drawn(&mut self) {
        self.last = None;
        self.held = 0;
    }

    /// The state the last window frame drew: what a save builds first, held or not (the
    /// save compiles anyway, and the variant comes back sooner than the general program).
    pub(super) fn drawn(&self) -> Option<BakedFlags> {
        self.last
    }

    /// How many variants are linked.
    pub(super) fn linked(&self) -> usize {
        self.built.values().filter(|p| p.is_some()).count()
    }

    /// A variant back from the background builds (None: it failed to link).
    pub(super) fn insert(&mut self, key: BakedFlags, program: Option<Rc<Program>>) {
        self.asked.retain(|k| *k != key);
        self.built.insert(key, program);
    }

    /// The variant the save still building made first, drawn for its state from now on.
    pub(super) fn early(&mut self, key: BakedFlags, program: Option<Rc<Program>>) {
        self.early = Some((key, program));
    }

    /// The save building is dropped (superseded, failed, or its sources saved back): so is
    /// its variant.
    pub(super) fn drop_early(&mut self) {
        self.early = None;
    }

    /// A new general program is live: the variants of the old one are stale and made again
    /// once a state holds again, except the one its save made first.
    pub(super) fn renew(&mut self) {
        let early = self.early.take();
        *self = Baked {
            built: early.into_iter().collect(),
            ..Baked::default()
        };
    }
}
