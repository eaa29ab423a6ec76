//! GPU counters read without stalling: per frame, timestamps between the passes (surface,
//! decorations, overlay) and the number of primitives the surface's tessellation generated.
//!
//! Frames go into a ring of query slots; a slot is read only once the driver says its last
//! result is available, a frame or two later, so the CPU never waits for the GPU. A frame
//! that finds no free slot goes untimed. [`FrameQueries::wait`] is the blocking read for a
//! one-off frame (`relief shot --stats`).

use super::{Context, Gpu};
use glow::HasContext;
use std::cell::RefCell;
use std::rc::Rc;

/// A pass of a frame, as timed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pass {
    Surface,
    Deco,
    Overlay,
}

/// What the GPU did for one frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FrameStats {
    /// Triangles (or, in wireframe, the same triangles) the surface's tessellation generated,
    /// every eye included; counted before clipping.
    pub primitives: u64,
    pub surface_ms: f64,
    pub deco_ms: f64,
    pub overlay_ms: f64,
    /// First to last timestamp of the frame.
    pub frame_ms: f64,
}

#[derive(Default)]
struct Slot {
    /// Timestamp queries; `ends[i]` says which pass ended at stamp i + 1.
    stamps: Vec<glow::Query>,
    ends: Vec<Option<Pass>>,
    used: usize,
    prims: Vec<glow::Query>,
    prims_used: usize,
    pending: bool,
}

/// The ring, used through `&self` like the GL objects it holds: a frame is drawn through
/// `&Renderer`, which stamps its passes as it goes.
pub struct FrameQueries {
    ring: RefCell<Ring>,
}

struct Ring {
    gl: Rc<Context>,
    slots: Vec<Slot>,
    /// The slot the open frame records into (None: no frame open, or this one is untimed).
    open: Option<usize>,
    frame_open: bool,
    next: usize,
    latest: Option<FrameStats>,
}

/// How many frames may be in flight before one goes untimed.
const DEPTH: usize = 4;

impl FrameQueries {
    pub fn new(gpu: &Gpu) -> FrameQueries {
        FrameQueries {
            ring: RefCell::new(Ring {
                gl: gpu.gl.clone(),
                slots: (0..DEPTH).map(|_| Slot::default()).collect(),
                open: None,
                frame_open: false,
                next: 0,
                latest: None,
            }),
        }
    }

    /// The newest frame whose results have come back.
    pub fn latest(&self) -> Option<FrameStats> {
        self.ring.borrow().latest
    }

    /// Closes the open frame (if any) and starts the next: collects what has come back, then
    /// takes a free slot and stamps the frame's start.
    pub fn begin_frame(&self) {
        self.ring.borrow_mut().begin_frame();
    }

    /// Stamps the end of `pass` (None: the frame's start).
    pub fn stamp(&self, ended: Option<Pass>) {
        self.ring.borrow_mut().stamp(ended);
    }

    /// Counts the primitives of the draws until [`FrameQueries::end_primitives`].
    pub fn begin_primitives(&self) {
        self.ring.borrow_mut().begin_primitives();
    }

    pub fn end_primitives(&self) {
        self.ring.borrow_mut().end_primitives();
    }

    /// Closes the open frame and waits for its results (for one-off frames).
    pub fn wait(&self) -> Option<FrameStats> {
        self.ring.borrow_mut().wait()
    }
}

impl Ring {
    fn begin_frame(&mut self) {
        self.end_frame();
        self.collect(false);
        let free = (0..DEPTH)
            .map(|i| (self.next + i) % DEPTH)
            .find(|&i| !self.slots[i].pending);
        self.open = free;
        self.frame_open = true;
        if let Some(i) = free {
            self.next = (i + 1) % DEPTH;
            let slot = &mut self.slots[i];
            slot.used = 0;
            slot.prims_used = 0;
            slot.ends.clear();
            self.stamp(None);
        }
    }

    fn stamp(&mut self, ended: Option<Pass>) {
        let Some(i) = self.open else { return };
        let gl = &self.gl;
        let slot = &mut self.slots[i];
        if slot.used == slot.stamps.len() {
            // SAFETY: creating a query object on the current context.
            match unsafe { gl.create_query() } {
                Ok(q) => slot.stamps.push(q),
                Err(e) => {
                    log::warn!("no timer query: {e}");
                    self.open = None;
                    return;
                }
            }
        }
        // The flush ends llvmpipe's batch of binned work at the stamp. llvmpipe runs a
        // timestamp in its raster threads, tile by tile, so a stamp in the middle of a batch
        // gives the time of one tile, not of the pass, and a pass's raster time lands in the
        // next pass's span. Only frames with counters on (F1 once shown, --stats,
        // get("primitives")) pay for the flush.
        // SAFETY: a timestamp query we own.
        unsafe {
            gl.query_counter(slot.stamps[slot.used], glow::TIMESTAMP);
            gl.flush();
        }
        if slot.used > 0 {
            slot.ends.push(ended);
        }
        slot.used += 1;
    }

    fn begin_primitives(&mut self) {
        let Some(i) = self.open else { return };
        let gl = &self.gl;
        let slot = &mut self.slots[i];
        if slot.prims_used == slot.prims.len() {
            // SAFETY: creating a query object on the current context.
            match unsafe { gl.create_query() } {
                Ok(q) => slot.prims.push(q),
                Err(_) => return,
            }
        }
        // SAFETY: a query we own; no other PRIMITIVES_GENERATED query is active.
        unsafe { gl.begin_query(glow::PRIMITIVES_GENERATED, slot.prims[slot.prims_used]) };
        slot.prims_used += 1;
    }

    fn end_primitives(&mut self) {
        let Some(i) = self.open else { return };
        if self.slots[i].prims_used > 0 {
            // SAFETY: ends the query begun by begin_primitives.
            unsafe { self.gl.end_query(glow::PRIMITIVES_GENERATED) };
        }
    }

    /// Closes the open frame: its results come back later.
    fn end_frame(&mut self) {
        if self.frame_open {
            if let Some(i) = self.open {
                self.slots[i].pending = self.slots[i].used > 1;
            }
        }
        self.frame_open = false;
        self.open = None;
    }

    fn wait(&mut self) -> Option<FrameStats> {
        let waited = self.open;
        self.end_frame();
        self.collect(true);
        waited.and(self.latest)
    }

    /// Reads every pending slot whose results are there (all of them when `block`).
    fn collect(&mut self, block: bool) {
        // Oldest first, so `latest` ends on the newest frame.
        for k in 0..DEPTH {
            let i = (self.next + k) % DEPTH;
            if !self.slots[i].pending {
                continue;
            }
            let slot = &self.slots[i];
            let last = slot.stamps[slot.used - 1];
            // With `block` the driver waits for the results.
            let ready = block || query_u64(&self.gl, last, glow::QUERY_RESULT_AVAILABLE) != 0;
            if !ready {
                continue;
            }
            let read = |q| query_u64(&self.gl, q, glow::QUERY_RESULT);
            let times: Vec<u64> = slot.stamps[..slot.used].iter().map(|&q| read(q)).collect();
            let mut stats = FrameStats {
                primitives: slot.prims[..slot.prims_used].iter().map(|&q| read(q)).sum(),
                frame_ms: ms(times[slot.used - 1].saturating_sub(times[0])),
                ..FrameStats::default()
            };
            for (k, end) in slot.ends.iter().enumerate() {
                let span = ms(times[k + 1].saturating_sub(times[k]));
                match end {
                    Some(Pass::Surface) => stats.surface_ms += span,
                    Some(Pass::Deco) => stats.deco_ms += span,
                    Some(Pass::Overlay) => stats.overlay_ms += span,
                    None => {}
                }
            }
            self.latest = Some(stats);
            self.slots[i].pending = false;
        }
    }
}

/// glGetQueryObjectui64v (core since 3.3). glow 0.17's `get_query_parameter_u32/u64` call it
/// only when glGetQueryBufferObjectiv (4.5) is loaded, and the EXT variant otherwise, which a
/// 4.1 context (macOS) lacks. `get_query_parameter_u64_with_offset` checks the 3.3 function;
/// with no buffer bound to GL_QUERY_BUFFER, its "offset" is a client pointer, as the GL spec
/// says, so it writes straight into `value`.
fn query_u64(gl: &glow::Context, query: glow::Query, parameter: u32) -> u64 {
    let mut value = 0u64;
    // SAFETY: our own query; relief never binds a GL_QUERY_BUFFER, so the result goes to
    // `value`, which outlives the call.
    unsafe {
        gl.get_query_parameter_u64_with_offset(
            query,
            parameter,
            std::ptr::addr_of_mut!(value) as usize,
        )
    };
    value
}

fn ms(nanoseconds: u64) -> f64 {
    nanoseconds as f64 / 1e6
}

impl Drop for Ring {
    fn drop(&mut self) {
        for slot in &self.slots {
            for &q in slot.stamps.iter().chain(&slot.prims) {
                // SAFETY: deleting our own queries; the context is alive (we hold it).
                unsafe { self.gl.delete_query(q) };
            }
        }
    }
}
