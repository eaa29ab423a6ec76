//! Off-screen render targets and readback (rows come bottom-up from GL; we flip them).

use super::{Context, Gpu, GpuError};
use glow::HasContext;
use image::{Rgba32FImage, RgbaImage};
use std::rc::Rc;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PixelFormat {
    /// 8-bit colour, for PNG shots.
    Rgba8,
    /// 32-bit float, for position/normal outputs.
    Rgba32F,
}

pub struct Framebuffer {
    gl: Rc<Context>,
    fbo: glow::Framebuffer,
    color: glow::Renderbuffer,
    depth: glow::Renderbuffer,
    width: u32,
    height: u32,
    format: PixelFormat,
}

/// The largest off-screen target we accept, whatever the driver allows.
pub const MAX_SIZE: u32 = 16384;

impl Framebuffer {
    pub fn new(
        gpu: &Gpu,
        width: u32,
        height: u32,
        format: PixelFormat,
    ) -> Result<Framebuffer, GpuError> {
        let fail = |reason: String| GpuError::Framebuffer {
            width,
            height,
            reason,
        };
        if width == 0 || height == 0 || width > MAX_SIZE || height > MAX_SIZE {
            return Err(fail(format!("each side must be within 1..={MAX_SIZE}")));
        }
        let gl = gpu.gl.clone();
        // SAFETY: creating and attaching objects we own. Until they are all made, an error
        // deletes what was made; from then on the Framebuffer owns them and its Drop does.
        unsafe {
            let max = gl.get_parameter_i32(glow::MAX_RENDERBUFFER_SIZE).max(0) as u32;
            if width > max || height > max {
                return Err(fail(format!(
                    "the driver allows at most {max} pixels a side"
                )));
            }
            let fbo = gl.create_framebuffer().map_err(fail)?;
            let color = match gl.create_renderbuffer() {
                Ok(color) => color,
                Err(e) => {
                    gl.delete_framebuffer(fbo);
                    return Err(fail(e));
                }
            };
            let depth = match gl.create_renderbuffer() {
                Ok(depth) => depth,
                Err(e) => {
                    gl.delete_renderbuffer(color);
                    gl.delete_framebuffer(fbo);
                    return Err(fail(e));
                }
            };
            let fb = Framebuffer {
                gl,
                fbo,
                color,
                depth,
                width,
                height,
                format,
            };
            let gl = &fb.gl;
            let internal = match format {
                PixelFormat::Rgba8 => glow::RGBA8,
                PixelFormat::Rgba32F => glow::RGBA32F,
            };
            gl.bind_framebuffer(glow::FRAMEBUFFER, Some(fbo));
            gl.bind_renderbuffer(glow::RENDERBUFFER, Some(color));
            gl.renderbuffer_storage(glow::RENDERBUFFER, internal, width as i32, height as i32);
            gl.framebuffer_renderbuffer(
                glow::FRAMEBUFFER,
                glow::COLOR_ATTACHMENT0,
                glow::RENDERBUFFER,
                Some(color),
            );
            gl.bind_renderbuffer(glow::RENDERBUFFER, Some(depth));
            gl.renderbuffer_storage(
                glow::RENDERBUFFER,
                glow::DEPTH_COMPONENT24,
                width as i32,
                height as i32,
            );
            gl.framebuffer_renderbuffer(
                glow::FRAMEBUFFER,
                glow::DEPTH_ATTACHMENT,
                glow::RENDERBUFFER,
                Some(depth),
            );
            let status = gl.check_framebuffer_status(glow::FRAMEBUFFER);
            gl.bind_framebuffer(glow::FRAMEBUFFER, None);
            if status != glow::FRAMEBUFFER_COMPLETE {
                // `fb` drops here and deletes its objects.
                return Err(fail(format!(
                    "incomplete (status 0x{status:x}); out of memory?"
                )));
            }
            Ok(fb)
        }
    }

    pub fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    pub fn format(&self) -> PixelFormat {
        self.format
    }

    pub(crate) fn raw(&self) -> glow::Framebuffer {
        self.fbo
    }

    fn read(&self, format: u32, ty: u32, bytes_per_pixel: usize) -> Vec<u8> {
        let (w, h) = (self.width as usize, self.height as usize);
        let mut data = vec![0u8; w * h * bytes_per_pixel];
        // SAFETY: the buffer is exactly w*h*bpp bytes and PACK_ALIGNMENT is 1.
        unsafe {
            self.gl
                .bind_framebuffer(glow::READ_FRAMEBUFFER, Some(self.fbo));
            self.gl.pixel_store_i32(glow::PACK_ALIGNMENT, 1);
            self.gl.read_pixels(
                0,
                0,
                w as i32,
                h as i32,
                format,
                ty,
                glow::PixelPackData::Slice(Some(&mut data)),
            );
            self.gl.bind_framebuffer(glow::READ_FRAMEBUFFER, None);
        }
        flip_rows(&mut data, w * bytes_per_pixel);
        data
    }

    /// The colour attachment as 8-bit RGBA, top row first.
    pub fn read_rgba8(&self) -> RgbaImage {
        let data = self.read(glow::RGBA, glow::UNSIGNED_BYTE, 4);
        RgbaImage::from_raw(self.width, self.height, data).expect("buffer sized to the image")
    }

    /// The colour attachment as float RGBA, top row first.
    pub fn read_rgba32f(&self) -> Rgba32FImage {
        let data = self.read(glow::RGBA, glow::FLOAT, 16);
        let floats: Vec<f32> = data
            .chunks_exact(4)
            .map(|b| f32::from_ne_bytes([b[0], b[1], b[2], b[3]]))
            .collect();
        Rgba32FImage::from_raw(self.width, self.height, floats).expect("buffer sized to the image")
    }
}

pub fn flip_rows(data: &mut [u8], row: usize) {
    let rows = data.len() / row.max(1);
    for i in 0..rows / 2 {
        let (top, bottom) = data.split_at_mut((rows - 1 - i) * row);
        top[i * row..(i + 1) * row].swap_with_slice(&mut bottom[..row]);
    }
}

impl Drop for Framebuffer {
    fn drop(&mut self) {
        // SAFETY: deleting our own objects while the context is current.
        unsafe {
            self.gl.delete_framebuffer(self.fbo);
            self.gl.delete_renderbuffer(self.color);
            self.gl.delete_renderbuffer(self.depth);
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn flip_rows_reverses_row_order() {
        let mut d = vec![1, 1, 2, 2, 3, 3];
        super::flip_rows(&mut d, 2);
        assert_eq!(d, vec![3, 3, 2, 2, 1, 1]);
        let mut d = vec![1, 2, 3, 4];
        super::flip_rows(&mut d, 2);
        assert_eq!(d, vec![3, 4, 1, 2]);
    }
}
