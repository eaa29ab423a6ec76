//! Off-screen render targets and readback (rows come bottom-up from GL; we flip them).

use super::{Context, FramebufferProblem, Gpu, GpuError};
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
        let fail = |reason| GpuError::Framebuffer {
            width,
            height,
            reason,
        };
        if width == 0 || height == 0 || width > MAX_SIZE || height > MAX_SIZE {
            return Err(fail(FramebufferProblem::Size));
        }
        let gl = gpu.gl.clone();
        // SAFETY: a query of the context's limits.
        let max = unsafe { gl.get_parameter_i32(glow::MAX_RENDERBUFFER_SIZE) }.max(0) as u32;
        if width > max || height > max {
            return Err(fail(FramebufferProblem::DriverMax(max)));
        }
        let fb = Framebuffer::create(gl, width, height, format)
            .map_err(|e| fail(FramebufferProblem::Driver(e)))?;
        let status = fb.attach_storage();
        if status != glow::FRAMEBUFFER_COMPLETE {
            // `fb` drops here and deletes its objects.
            return Err(fail(FramebufferProblem::Incomplete(status)));
        }
        Ok(fb)
    }

    /// The framebuffer and its two renderbuffers, without storage yet.
    fn create(
        gl: Rc<Context>,
        width: u32,
        height: u32,
        format: PixelFormat,
    ) -> Result<Framebuffer, String> {
        // SAFETY: creating objects we own. Until they are all made, an error deletes what
        // was made; from then on the Framebuffer owns them and its Drop does.
        unsafe {
            let fbo = gl.create_framebuffer()?;
            let color = match gl.create_renderbuffer() {
                Ok(color) => color,
                Err(e) => {
                    gl.delete_framebuffer(fbo);
                    return Err(e);
                }
            };
            let depth = match gl.create_renderbuffer() {
                Ok(depth) => depth,
                Err(e) => {
                    gl.delete_renderbuffer(color);
                    gl.delete_framebuffer(fbo);
                    return Err(e);
                }
            };
            Ok(Framebuffer {
                gl,
                fbo,
                color,
                depth,
                width,
                height,
                format,
            })
        }
    }

    /// Gives the colour and depth renderbuffers their storage and attaches them; the
    /// framebuffer's status then.
    fn attach_storage(&self) -> u32 {
        let (gl, width, height) = (&self.gl, self.width, self.height);
        let internal = match self.format {
            PixelFormat::Rgba8 => glow::RGBA8,
            PixelFormat::Rgba32F => glow::RGBA32F,
        };
        // SAFETY: binding and attaching objects this Framebuffer owns, on its context.
        unsafe {
            gl.bind_framebuffer(glow::FRAMEBUFFER, Some(self.fbo));
            gl.bind_renderbuffer(glow::RENDERBUFFER, Some(self.color));
            gl.renderbuffer_storage(glow::RENDERBUFFER, internal, width as i32, height as i32);
            gl.framebuffer_renderbuffer(
                glow::FRAMEBUFFER,
                glow::COLOR_ATTACHMENT0,
                glow::RENDERBUFFER,
                Some(self.color),
            );
            gl.bind_renderbuffer(glow::RENDERBUFFER, Some(self.depth));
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
                Some(self.depth),
            );
            let status = gl.check_framebuffer_status(glow::FRAMEBUFFER);
            gl.bind_framebuffer(glow::FRAMEBUFFER, None);
            status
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

    /// One pixel of the colour attachment, `x` from the left and `y` from the top, as
    /// `pixel` bytes of `format`/`ty` (a probe reads a few pixels, not the frame).
    fn read_pixel<const N: usize>(&self, x: u32, y: u32, format: u32, ty: u32) -> [u8; N] {
        let mut data = [0u8; N];
        let (x, y) = (x.min(self.width - 1), y.min(self.height - 1));
        // SAFETY: the buffer holds one pixel of N bytes and PACK_ALIGNMENT is 1.
        unsafe {
            self.gl
                .bind_framebuffer(glow::READ_FRAMEBUFFER, Some(self.fbo));
            self.gl.pixel_store_i32(glow::PACK_ALIGNMENT, 1);
            self.gl.read_pixels(
                x as i32,
                (self.height - 1 - y) as i32,
                1,
                1,
                format,
                ty,
                glow::PixelPackData::Slice(Some(&mut data)),
            );
            self.gl.bind_framebuffer(glow::READ_FRAMEBUFFER, None);
        }
        data
    }

    /// One pixel as 8-bit RGBA (`y` from the top).
    pub fn pixel_rgba8(&self, x: u32, y: u32) -> [u8; 4] {
        self.read_pixel::<4>(x, y, glow::RGBA, glow::UNSIGNED_BYTE)
    }

    /// One pixel as float RGBA (`y` from the top).
    pub fn pixel_rgba32f(&self, x: u32, y: u32) -> [f32; 4] {
        let b = self.read_pixel::<16>(x, y, glow::RGBA, glow::FLOAT);
        [0, 1, 2, 3]
            .map(|i| f32::from_ne_bytes([b[4 * i], b[4 * i + 1], b[4 * i + 2], b[4 * i + 3]]))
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

/// Draws `image` (top row first) over all of `target`, pixel for pixel: a texture of it
/// blitted into the target's framebuffer (the difference view, which is made on the CPU).
/// The image must have the target's size.
pub fn blit_image(gpu: &Gpu, image: &RgbaImage, target: &super::Target) -> Result<(), GpuError> {
    let (w, h) = target.size();
    let fail = |reason| GpuError::Framebuffer {
        width: w,
        height: h,
        reason,
    };
    if image.dimensions() != (w, h) {
        let (iw, ih) = image.dimensions();
        return Err(fail(FramebufferProblem::ImageSize(iw, ih, w, h)));
    }
    let mut rows = image.as_raw().clone();
    flip_rows(&mut rows, w as usize * 4);
    let gl = &gpu.gl;
    // SAFETY: the texture and the read framebuffer are ours and deleted before returning;
    // the pixel slice holds exactly w*h*4 bytes with UNPACK_ALIGNMENT 1; the draw framebuffer
    // is the target's (the window's default one, or an off-screen one we own).
    unsafe {
        let texture = gl
            .create_texture()
            .map_err(|e| fail(FramebufferProblem::Driver(e)))?;
        gl.bind_texture(glow::TEXTURE_2D, Some(texture));
        gl.pixel_store_i32(glow::UNPACK_ALIGNMENT, 1);
        gl.tex_image_2d(
            glow::TEXTURE_2D,
            0,
            glow::RGBA8 as i32,
            w as i32,
            h as i32,
            0,
            glow::RGBA,
            glow::UNSIGNED_BYTE,
            glow::PixelUnpackData::Slice(Some(&rows)),
        );
        gl.bind_texture(glow::TEXTURE_2D, None);
        let read = match gl.create_framebuffer() {
            Ok(f) => f,
            Err(e) => {
                gl.delete_texture(texture);
                return Err(fail(FramebufferProblem::Driver(e)));
            }
        };
        gl.bind_framebuffer(glow::READ_FRAMEBUFFER, Some(read));
        gl.framebuffer_texture_2d(
            glow::READ_FRAMEBUFFER,
            glow::COLOR_ATTACHMENT0,
            glow::TEXTURE_2D,
            Some(texture),
            0,
        );
        let draw = match target {
            super::Target::Window { .. } => None,
            super::Target::Offscreen(fb) => Some(fb.raw()),
        };
        gl.bind_framebuffer(glow::DRAW_FRAMEBUFFER, draw);
        let (w, h) = (w as i32, h as i32);
        gl.blit_framebuffer(
            0,
            0,
            w,
            h,
            0,
            0,
            w,
            h,
            glow::COLOR_BUFFER_BIT,
            glow::NEAREST,
        );
        gl.bind_framebuffer(glow::READ_FRAMEBUFFER, None);
        gl.delete_framebuffer(read);
        gl.delete_texture(texture);
    }
    gpu.bind_target(target);
    Ok(())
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
