//! Asynchronous readback for recordings: a ring of pixel-pack buffers. Reading frame N into
//! one buffer returns frame N-1 from the other, so the copy out of GL overlaps the next
//! frame's drawing instead of stalling it.

use super::{Context, Framebuffer, FramebufferProblem, Gpu, GpuError};
use glow::HasContext;
use std::rc::Rc;

/// Bottom-up RGBA8 rows of one frame (flip with [`super::framebuffer::flip_rows`]).
pub type RawFrame = Vec<u8>;

pub struct PackRing {
    gl: Rc<Context>,
    buffers: Vec<glow::Buffer>,
    /// Whether each buffer holds a read that was not taken yet, in start order.
    pending: std::collections::VecDeque<usize>,
    next: usize,
    bytes: usize,
    size: (u32, u32),
}

impl PackRing {
    pub fn new(gpu: &Gpu, width: u32, height: u32, depth: usize) -> Result<PackRing, GpuError> {
        let gl = gpu.gl.clone();
        let bytes = width as usize * height as usize * 4;
        let mut buffers = Vec::new();
        for _ in 0..depth.max(1) {
            // SAFETY: a buffer we own, sized for one RGBA8 frame.
            unsafe {
                let b = gl.create_buffer().map_err(GpuError::Context)?;
                gl.bind_buffer(glow::PIXEL_PACK_BUFFER, Some(b));
                gl.buffer_data_size(glow::PIXEL_PACK_BUFFER, bytes as i32, glow::STREAM_READ);
                buffers.push(b);
            }
        }
        // SAFETY: unbinding.
        unsafe { gl.bind_buffer(glow::PIXEL_PACK_BUFFER, None) };
        Ok(PackRing {
            gl,
            buffers,
            pending: Default::default(),
            next: 0,
            bytes,
            size: (width, height),
        })
    }

    /// Starts reading `fb`'s colour; returns the oldest finished frame when the ring is full.
    pub fn read(&mut self, fb: &Framebuffer) -> Result<Option<RawFrame>, GpuError> {
        let taken = if self.pending.len() == self.buffers.len() {
            self.take()?
        } else {
            None
        };
        let (w, h) = self.size.min(fb.size());
        let b = self.buffers[self.next];
        // SAFETY: the pack buffer holds w*h*4 bytes; PACK_ALIGNMENT 1; offset 0.
        unsafe {
            self.gl
                .bind_framebuffer(glow::READ_FRAMEBUFFER, Some(fb.raw()));
            self.gl.bind_buffer(glow::PIXEL_PACK_BUFFER, Some(b));
            self.gl.pixel_store_i32(glow::PACK_ALIGNMENT, 1);
            self.gl.read_pixels(
                0,
                0,
                w as i32,
                h as i32,
                glow::RGBA,
                glow::UNSIGNED_BYTE,
                glow::PixelPackData::BufferOffset(0),
            );
            self.gl.bind_buffer(glow::PIXEL_PACK_BUFFER, None);
            self.gl.bind_framebuffer(glow::READ_FRAMEBUFFER, None);
        }
        self.pending.push_back(self.next);
        self.next = (self.next + 1) % self.buffers.len();
        Ok(taken)
    }

    /// The oldest frame still in the ring, if any (call until None at the end). A buffer the
    /// driver cannot map is an error, never a black frame.
    pub fn take(&mut self) -> Result<Option<RawFrame>, GpuError> {
        let Some(i) = self.pending.pop_front() else {
            return Ok(None);
        };
        let mut out = vec![0u8; self.bytes];
        let mut mapped = false;
        // SAFETY: mapping our buffer for reading exactly its size, then unmapping it.
        unsafe {
            self.gl
                .bind_buffer(glow::PIXEL_PACK_BUFFER, Some(self.buffers[i]));
            let ptr = self.gl.map_buffer_range(
                glow::PIXEL_PACK_BUFFER,
                0,
                self.bytes as i32,
                glow::MAP_READ_BIT,
            );
            if !ptr.is_null() {
                std::ptr::copy_nonoverlapping(ptr, out.as_mut_ptr(), self.bytes);
                self.gl.unmap_buffer(glow::PIXEL_PACK_BUFFER);
                mapped = true;
            }
            self.gl.bind_buffer(glow::PIXEL_PACK_BUFFER, None);
        }
        if !mapped {
            let (width, height) = self.size;
            return Err(GpuError::Framebuffer {
                width,
                height,
                reason: FramebufferProblem::Unmapped,
            });
        }
        Ok(Some(out))
    }
}

impl Drop for PackRing {
    fn drop(&mut self) {
        // SAFETY: deleting our own buffers while the context is current.
        unsafe {
            for b in &self.buffers {
                self.gl.delete_buffer(*b);
            }
        }
    }
}
