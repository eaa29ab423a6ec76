//! What each cycle saves: good and broken fragment shaders (each good one in a colour of its
//! own), good and broken scripts, textures, written the way editors write.

use super::*;

pub(crate) type Rgb = [u8; 3];

/// A good fragment shader: the surface in one flat colour `c`, through an include.
pub(crate) fn frag(c: Rgb) -> String {
    format!(
        "#version 410 core\n#include \"soak_tint.glsl\"\nout vec4 fragColor;\nvoid main() {{\n    fragColor = vec4(vec3({}, {}, {}) / 255.0 * tint(), 1.0);\n}}\n",
        c[0], c[1], c[2]
    )
}

pub(crate) const TINT: &str = "vec3 tint() {\n    return vec3(1.0);\n}\n";

/// A distinct colour per cycle (distinct from the starting one too).
pub(crate) fn colour(cycle: usize) -> Rgb {
    [(cycle % 256) as u8, 40 + (cycle / 256) as u8 * 50, 201]
}

/// The three ways a shader save breaks, in turn.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Broken {
    /// An undeclared identifier: a compile error at line 5, column 22 of surface.frag.
    Compile,
    /// An include of a file that does not exist: a preprocessor error at line 2.
    Include,
    /// A function declared but never defined: every stage compiles, the link fails.
    Link,
}

pub(crate) fn broken_frag(kind: Broken, c: Rgb) -> String {
    let good = frag(c);
    match kind {
        Broken::Compile => good.replace("fragColor = vec4(", "fragColor = vec4(oops + "),
        Broken::Include => good.replace("soak_tint.glsl", "soak_tnit.glsl"),
        Broken::Link => good
            .replace("out vec4", "vec3 soakUndefined();\nout vec4")
            .replace("* tint()", "* tint() * soakUndefined()"),
    }
}

/// Good script save `k`: one extra surface after the course's six (so the displayed one,
/// and the frame, stay), whose formula, and so the generated GLSL, changes every time.
pub(crate) fn good_script(k: usize) -> String {
    format!("// soak save {k}\nsurface(\"soak\", |x, y| {k}.0 * 0.001 * x * y);\n")
}

/// Broken script saves, in turn: (source, line, col, part of the message).
pub(crate) fn broken_script(k: usize) -> (String, usize, usize, &'static str) {
    match k % 3 {
        0 => (
            format!("// soak save {k}\nsurface(\"soak\", |x, y| {{\n    let s = x;\n    s.len()\n}});\n"),
            4,
            6,
            "can't be translated to GLSL",
        ),
        1 => (
            format!("// soak save {k}\nsurface(\"soak\", |x, y| x +* y);\n"),
            2,
            0,
            "",
        ),
        _ => (
            format!("// soak save {k}\nsurface(\"soak\", |x, y| x);\nthrow \"soak {k}\";\n"),
            3,
            1,
            "error: soak",
        ),
    }
}

/// A 16×16 texture in one colour, PNG-encoded.
pub(crate) fn png(c: Rgb) -> Vec<u8> {
    let img = image::RgbImage::from_pixel(16, 16, image::Rgb(c));
    let mut bytes = std::io::Cursor::new(Vec::new());
    img.write_to(&mut bytes, image::ImageFormat::Png).unwrap();
    bytes.into_inner()
}

/// How a file is saved: in place, or written beside the workspace and renamed over (the
/// two families of editor saves; tests/it/reload/ covers each editor's exact steps).
pub(crate) fn save(dir: &Path, target: &Path, bytes: &[u8], cycle: usize) {
    if cycle % 2 == 0 {
        std::fs::write(target, bytes).unwrap();
    } else {
        let tmp = dir.join(".soak-save.tmp");
        std::fs::write(&tmp, bytes).unwrap();
        std::fs::rename(&tmp, target).unwrap();
    }
}
