//! The floor under `relief shot` (`cargo bench --bench shot --features bench`): the least a
//! tessellated screenshot takes, as a bare program would do it. One program of four small
//! stages (benches/shot/), one patch at level 40, one draw into a framebuffer, read back.
//! The bench runs it in a process of its own, beside `relief shot`, and compares wall times.
//! Built only with the `bench` feature.

use super::baseline::compile;
use super::BenchError;
use crate::gpu::{Framebuffer, Gpu, Mesh, PixelFormat, Primitive, Stage, Target};
use glow::HasContext;
use image::RgbaImage;

/// Draws the prototype's frame at `size` with the four stages' `sources`, and reads it back.
pub fn frame(
    gpu: &Gpu,
    sources: &[(Stage, String)],
    size: (u32, u32),
) -> Result<RgbaImage, BenchError> {
    let gl = &*gpu.gl;
    let program = compile(gl, sources)?;
    let fb = Framebuffer::new(gpu, size.0, size.1, PixelFormat::Rgba8)?;
    gpu.bind_target(&Target::Offscreen(&fb));
    let corners: [f32; 8] = [-1.0, -1.0, 1.0, -1.0, 1.0, 1.0, -1.0, 1.0];
    let patch = Mesh::new(gpu, Primitive::Patches4, &corners, &[2], None)?;
    // SAFETY: the program was linked here on the current context, and is deleted before
    // returning.
    unsafe {
        gl.use_program(Some(program));
        let aspect = size.0 as f32 / size.1 as f32;
        gl.uniform_1_f32(gl.get_uniform_location(program, "uAspect").as_ref(), aspect);
        gl.enable(glow::DEPTH_TEST);
        gl.clear_color(0.2, 0.2, 0.2, 1.0);
        gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
    }
    patch.draw();
    let image = fb.read_rgba8();
    // SAFETY: as above.
    unsafe { gl.delete_program(program) };
    Ok(image)
}
