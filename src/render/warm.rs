//! The warm-up draw: one small frame with a program just linked, so that the driver compiles
//! its code for a draw (llvmpipe does so on the first draw, and keeps the result in its disk
//! cache, where the window's first draw finds it) where the program was linked, a build
//! worker (`build`), rather than in the window's next frame.

use super::surface::{self, EyeFrame, SurfaceInputs};
use super::{geometry, Output};
use crate::gpu::framebuffer::{Framebuffer, PixelFormat};
use crate::gpu::texture::Texture;
use crate::gpu::{Gpu, Mesh, Primitive, Program, Target};
use crate::scene::camera::{self, Eye};
use crate::scene::{Command, Scene, View};

/// The warm-up draw's size (at most the pbuffer's, in `gpu::window`).
const SIDE: u32 = 64;

/// Draws the default scene's surface with `program` (a surface program: colour, numeric
/// output or, with `heat`, the heat view's) into a small target of `output`'s format.
pub fn warm_up(gpu: &Gpu, program: &Program, output: Output, heat: bool) {
    let format = match output {
        Output::Color => PixelFormat::Rgba8,
        _ => PixelFormat::Rgba32F,
    };
    let (Ok(fb), Ok(patch), Ok(placeholder)) = (
        Framebuffer::new(gpu, SIDE, SIDE, format),
        Mesh::new(gpu, Primitive::Patches4, &geometry::PATCH, &[2], None),
        Texture::placeholder(gpu),
    ) else {
        return;
    };
    let mut scene = Scene::default();
    scene.apply(Command::Resize {
        width: SIDE,
        height: SIDE,
    });
    if heat {
        scene.view = View::Heat;
    }
    // Colour goes where the window's frames go, in its formats: the context's own surface
    // (a pbuffer of the window's config, see `gpu::window`), if it has one.
    let target = match (output, gpu.has_default_framebuffer()) {
        (Output::Color, true) => Target::Window {
            width: SIDE,
            height: SIDE,
        },
        _ => Target::Offscreen(&fb),
    };
    gpu.bind_target(&target);
    gpu.frame_state();
    gpu.clear([0.0; 4]);
    let (lw, lh) = scene.logical_size(SIDE, SIDE);
    let eye = EyeFrame {
        view: scene.view(),
        proj: camera::projection(lw, lh, Eye::Mono),
        viewport: (SIDE, SIDE),
        target: (SIDE, SIDE),
    };
    let inputs = SurfaceInputs {
        patch: &patch,
        displace_map: None,
        color_map: None,
        placeholder: &placeholder,
    };
    surface::draw_surface(gpu, program, &scene, &eye, output, &inputs);
}
