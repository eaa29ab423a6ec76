//! Vertex data on the GPU: one VAO + VBO (+ optional index buffer) per mesh.

use super::{Context, Gpu, UploadError};
use glow::HasContext;
use std::rc::Rc;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Primitive {
    Lines,
    Triangles,
    /// Tessellation patches of 4 vertices.
    Patches4,
}

pub struct Mesh {
    gl: Rc<Context>,
    vao: glow::VertexArray,
    vbo: glow::Buffer,
    ebo: Option<glow::Buffer>,
    count: i32,
    primitive: Primitive,
}

impl Mesh {
    /// `vertices` is interleaved; `layout` lists each attribute's float count, in location
    /// order. With `indices`, `count` is the number of indices.
    pub fn new(
        gpu: &Gpu,
        primitive: Primitive,
        vertices: &[f32],
        layout: &[i32],
        indices: Option<&[u32]>,
    ) -> Result<Mesh, UploadError> {
        let gl = gpu.gl.clone();
        let stride: i32 = layout.iter().sum();
        // SAFETY: buffer creation and upload from slices that outlive the calls.
        unsafe {
            let vao = gl.create_vertex_array()?;
            gl.bind_vertex_array(Some(vao));
            let vbo = gl.create_buffer()?;
            gl.bind_buffer(glow::ARRAY_BUFFER, Some(vbo));
            gl.buffer_data_u8_slice(
                glow::ARRAY_BUFFER,
                bytemuck::cast_slice(vertices),
                glow::STATIC_DRAW,
            );
            let mut offset = 0;
            for (loc, size) in layout.iter().enumerate() {
                gl.enable_vertex_attrib_array(loc as u32);
                gl.vertex_attrib_pointer_f32(
                    loc as u32,
                    *size,
                    glow::FLOAT,
                    false,
                    stride * 4,
                    offset * 4,
                );
                offset += size;
            }
            let (ebo, count) = match indices {
                Some(idx) => {
                    let ebo = gl.create_buffer()?;
                    gl.bind_buffer(glow::ELEMENT_ARRAY_BUFFER, Some(ebo));
                    gl.buffer_data_u8_slice(
                        glow::ELEMENT_ARRAY_BUFFER,
                        bytemuck::cast_slice(idx),
                        glow::STATIC_DRAW,
                    );
                    (Some(ebo), idx.len() as i32)
                }
                None => (None, vertices.len() as i32 / stride.max(1)),
            };
            gl.bind_vertex_array(None);
            Ok(Mesh {
                gl,
                vao,
                vbo,
                ebo,
                count,
                primitive,
            })
        }
    }

    /// Draws the whole mesh with the bound program.
    pub fn draw(&self) {
        self.draw_instanced(1);
    }

    /// Draws the whole mesh `instances` times (the shaders tell them apart by
    /// `gl_InstanceID`).
    pub fn draw_instanced(&self, instances: u32) {
        let instances = instances.max(1) as i32;
        // SAFETY: drawing our own VAO; counts match what was uploaded.
        unsafe {
            self.gl.bind_vertex_array(Some(self.vao));
            let mode = match self.primitive {
                Primitive::Lines => glow::LINES,
                Primitive::Triangles => glow::TRIANGLES,
                Primitive::Patches4 => {
                    self.gl.patch_parameter_i32(glow::PATCH_VERTICES, 4);
                    glow::PATCHES
                }
            };
            match (self.ebo, instances) {
                (Some(_), 1) => self
                    .gl
                    .draw_elements(mode, self.count, glow::UNSIGNED_INT, 0),
                (Some(_), n) => {
                    self.gl
                        .draw_elements_instanced(mode, self.count, glow::UNSIGNED_INT, 0, n)
                }
                (None, 1) => self.gl.draw_arrays(mode, 0, self.count),
                (None, n) => self.gl.draw_arrays_instanced(mode, 0, self.count, n),
            }
        }
    }
}

impl Drop for Mesh {
    fn drop(&mut self) {
        // SAFETY: deleting our own objects while the context is current.
        unsafe {
            self.gl.delete_vertex_array(self.vao);
            self.gl.delete_buffer(self.vbo);
            if let Some(ebo) = self.ebo {
                self.gl.delete_buffer(ebo);
            }
        }
    }
}
