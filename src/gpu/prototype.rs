//! The floor under `relief shot` (`cargo bench --bench shot --features bench`): the least a
//! tessellated screenshot takes, as a bare program would do it. One program of four small
//! stages (benches/shot/), one patch at level 40, one draw into a framebuffer, read back.
//! The bench runs it in a process of its own, beside `relief shot`, and compares wall times.
//! Built only with the `bench` feature.

use super::baseline::compile;
use super::{Framebuffer, Gpu, PixelFormat, Stage, Target};
use glow::HasContext;
use image::RgbaImage;

/// Draws the prototype's frame at `size` with the four stages' `sources`, and reads it back.
pub fn frame(
    gpu: &Gpu,
    sources: &[(Stage, String)],
    size: (u32, u32),
) -> Result<RgbaImage, String> {
    let gl = &*gpu.gl;
    let program = compile(gl, sources)?;
    let fb =
        Framebuffer::new(gpu, size.0, size.1, PixelFormat::Rgba8).map_err(|e| e.to_string())?;
    gpu.bind_target(&Target::Offscreen(&fb));
    let corners: [f32; 8] = [-1.0, -1.0, 1.0, -1.0, 1.0, 1.0, -1.0, 1.0];
    // SAFETY: objects created here on the current context, used and deleted before returning.
    unsafe {
        gl.use_program(Some(program));
        let aspect = size.0 as f32 / size.1 as f32;
        gl.uniform_1_f32(gl.get_uniform_location(program, "uAspect").as_ref(), aspect);
        let vao = gl.create_vertex_array()?;
        gl.bind_vertex_array(Some(vao));
        let vbo = gl.create_buffer()?;
        gl.bind_buffer(glow::ARRAY_BUFFER, Some(vbo));
        gl.buffer_data_u8_slice(
            glow::ARRAY_BUFFER,
            bytemuck::cast_slice(&corners),
            glow::STATIC_DRAW,
        );
        gl.enable_vertex_attrib_array(0);
        gl.vertex_attrib_pointer_f32(0, 2, glow::FLOAT, false, 8, 0);
        gl.patch_parameter_i32(glow::PATCH_VERTICES, 4);
        gl.enable(glow::DEPTH_TEST);
        gl.clear_color(0.2, 0.2, 0.2, 1.0);
        gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
        gl.draw_arrays(glow::PATCHES, 0, 4);
        let image = fb.read_rgba8();
        gl.delete_buffer(vbo);
        gl.delete_vertex_array(vao);
        gl.delete_program(program);
        Ok(image)
    }
}
