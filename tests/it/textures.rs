//! Part 2 of the lab: texture displacement and colour (E7–E11) and stereo (E12), headless.

use crate::common;

use common::*;
use image::RgbaImage;
use relief::render::Output;
use relief::scene::Stereo;
use relief::textures::{self, TextureImage};
use relief::workspace::Workspace;
use std::path::PathBuf;

/// A view from higher up, where the texture relief is easy to see.
const VIEW: &[&str] = &["camera_phi=45", "z_scale=4"];

fn repo_textures() -> Vec<TextureImage> {
    let ws = Workspace::open(env!("CARGO_MANIFEST_DIR")).unwrap();
    let (good, bad) = ws.load_textures();
    assert!(bad.is_empty(), "{bad:?}");
    good
}

#[test]
fn nine_textures_ship_in_cycle_order() {
    let names: Vec<String> = repo_textures().iter().map(|t| t.name.clone()).collect();
    assert_eq!(names.len(), 9);
    let mut sorted = names.clone();
    sorted.sort();
    assert_eq!(names, sorted);
    assert!(names[8].ends_with("09-relief-color.png"));
}

#[test]
fn texture_displacement_matches_the_cpu_bilinear_sample() {
    let o = offscreen();
    let images = repo_textures();
    for (index, image) in images.iter().enumerate() {
        for k in [1.0f32, 2.5] {
            let sets = [
                format!("displace_texture={}", index + 1),
                format!("z_scale={k}"),
                "camera_phi=40".into(),
            ];
            let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
            // The exact per-pixel sample: a bilinear texture has kinks at texel edges, so the
            // drawn chords are held to the goldens, the sampling to the CPU here.
            let pos = floats(&o, &scene(600, 400, "", &sets), Output::SurfacePosition);
            let (mut covered, mut worst) = (0usize, 0f32);
            for p in pos.pixels().filter(|p| p[3] > 0.0) {
                covered += 1;
                worst = worst.max((p[2] - image.displacement(k, p[0], p[1]).unwrap()).abs());
            }
            assert!(
                covered > 600 * 400 / 5,
                "texture {}: {covered} covered",
                index + 1
            );
            assert!(
                worst < 1e-3,
                "texture {} k={k}: |z - k(r+g+b)/30| reaches {worst}",
                index + 1
            );
        }
    }
}

#[test]
fn z_off_keeps_the_surface_flat_but_the_normals_vary() {
    let o = offscreen();
    for keys in ["t t t t t z", "f f f z"] {
        let s = scene(600, 400, keys, &["camera_phi=40"]);
        let pos = floats(&o, &s, Output::Position);
        let nor = floats(&o, &s, Output::Normal);
        let covered: Vec<usize> = (0..pos.len() / 4)
            .filter(|i| pos.as_raw()[4 * i + 3] > 0.0)
            .collect();
        assert!(covered.len() > 10_000, "{keys}: the square is drawn");
        assert!(
            covered.iter().all(|i| pos.as_raw()[4 * i + 2] == 0.0),
            "{keys}: z = 0 everywhere"
        );
        let tilted = covered
            .iter()
            .filter(|i| nor.as_raw()[4 * *i + 2] > -0.999)
            .count();
        assert!(
            tilted > covered.len() / 4,
            "{keys}: normals still follow the relief ({tilted} tilted)"
        );
    }
}

fn channel_mismatch(a: &RgbaImage, b: &RgbaImage, channels: &[usize]) -> usize {
    a.pixels()
        .zip(b.pixels())
        .filter(|(p, q)| {
            channels
                .iter()
                .any(|&c| (p[c] as i32 - q[c] as i32).abs() > 2)
        })
        .count()
}

#[test]
fn anaglyph_is_the_left_eye_in_red_and_the_right_eye_in_cyan() {
    let o = offscreen();
    let mut s = scene(900, 600, "e e e e e", VIEW);
    s.stereo = Stereo::Anaglyph;
    let anaglyph = color(&o, &s);
    s.stereo = Stereo::Left;
    let left = color(&o, &s);
    s.stereo = Stereo::Right;
    let right = color(&o, &s);
    s.stereo = Stereo::Mono;
    let mono = color(&o, &s);
    let n = (900 * 600) as usize;
    assert!(
        channel_mismatch(&anaglyph, &left, &[0]) < n / 1000,
        "red is the left eye"
    );
    assert!(
        channel_mismatch(&anaglyph, &right, &[1, 2]) < n / 1000,
        "green and blue are the right eye"
    );
    // And the eyes really differ from each other and from mono (the test is not vacuous).
    assert!(
        channel_mismatch(&left, &right, &[0, 1, 2]) > n / 50,
        "the eyes see different images"
    );
    assert!(channel_mismatch(&left, &mono, &[0, 1, 2]) > n / 100);
}

/// Mean absolute difference over the colour channels, in 8-bit levels.
fn mean_abs_diff(a: &RgbaImage, b: &RgbaImage) -> f64 {
    let total: f64 = a
        .pixels()
        .zip(b.pixels())
        .map(|(p, q)| {
            (0..3)
                .map(|c| (p[c] as f64 - q[c] as f64).abs())
                .sum::<f64>()
                / 3.0
        })
        .sum();
    total / (a.width() * a.height()) as f64
}

#[test]
fn double_is_each_eye_squeezed_into_half_the_width() {
    let o = offscreen();
    let mut s = scene(900, 600, "e e e e e e e e e", VIEW);
    s.stereo = Stereo::Double;
    let double = color(&o, &s);
    for (stereo, x0) in [(Stereo::Left, 0), (Stereo::Right, 450)] {
        s.stereo = stereo;
        let eye = color(&o, &s);
        // Squeeze: average each pair of columns.
        let squeezed = RgbaImage::from_fn(450, 600, |x, y| {
            let (a, b) = (eye.get_pixel(2 * x, y), eye.get_pixel(2 * x + 1, y));
            image::Rgba([0, 1, 2, 3].map(|c| ((a[c] as u16 + b[c] as u16) / 2) as u8))
        });
        let half = image::imageops::crop_imm(&double, x0, 0, 450, 600).to_image();
        let diff = mean_abs_diff(&half, &squeezed);
        assert!(
            diff < 4.0,
            "{stereo:?} half differs from the squeezed eye by {diff:.2} levels on average"
        );
        let other = image::imageops::crop_imm(&double, 450 - x0, 0, 450, 600).to_image();
        let wrong = mean_abs_diff(&other, &squeezed);
        assert!(
            wrong > diff * 1.5,
            "{stereo:?}: the other half is a different eye ({wrong:.2} vs {diff:.2})"
        );
    }
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("relief-tex-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A PNG whose header claims 16384×16384 (1 GiB of RGBA) but carries almost no data.
fn huge_png_header() -> Vec<u8> {
    let mut png = b"\x89PNG\r\n\x1a\n".to_vec();
    let mut ihdr = b"IHDR".to_vec();
    ihdr.extend_from_slice(&16384u32.to_be_bytes());
    ihdr.extend_from_slice(&16384u32.to_be_bytes());
    ihdr.extend_from_slice(&[8, 6, 0, 0, 0]);
    png.extend_from_slice(&13u32.to_be_bytes());
    let crc = crc32(&ihdr);
    png.extend_from_slice(&ihdr);
    png.extend_from_slice(&crc.to_be_bytes());
    png
}

fn crc32(data: &[u8]) -> u32 {
    let mut crc = 0xffff_ffffu32;
    for &b in data {
        crc ^= b as u32;
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xedb8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

/// A workspace with the nine good textures and five bad files among them.
fn workspace_with_bad_textures() -> PathBuf {
    let dir = temp("bad");
    Workspace::init(&dir).unwrap();
    let t = dir.join("textures");
    let good = std::fs::read(t.join("05-rock.png")).unwrap();
    std::fs::write(t.join("03a-empty.png"), b"").unwrap();
    std::fs::write(t.join("04a-truncated.png"), &good[..good.len() / 3]).unwrap();
    std::fs::write(t.join("06a-notes.png"), b"this is not an image\n").unwrap();
    std::fs::write(t.join("07a-huge.png"), huge_png_header()).unwrap();
    #[cfg(unix)]
    std::os::unix::fs::symlink(dir.join("nowhere.png"), t.join("08a-missing.png")).unwrap();
    dir
}

#[test]
fn bad_texture_files_are_named_and_skipped() {
    let dir = workspace_with_bad_textures();
    let ws = Workspace::open(&dir).unwrap();
    let (good, bad) = ws.load_textures();
    assert_eq!(good.len(), 9, "the good textures all load");
    let messages: Vec<String> = bad.iter().map(|e| e.to_string()).collect();
    for (file, reason) in [
        ("03a-empty.png", "empty"),
        ("04a-truncated.png", "cannot decode"),
        ("06a-notes.png", "not an image"),
        ("07a-huge.png", "too large"),
        ("08a-missing.png", "No such file"),
    ] {
        assert!(
            messages
                .iter()
                .any(|m| m.contains(file) && m.contains(reason)),
            "{file}: {reason} in {messages:#?}"
        );
    }
    assert_eq!(bad.len(), 5);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn shot_runs_on_with_the_good_textures() {
    let dir = workspace_with_bad_textures();
    let out = dir.join("shot.png");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_relief"))
        .args(["shot", "--root"])
        .arg(&dir)
        .arg("-o")
        .arg(&out)
        .args(["--keys", "e e e e e e e e e", "--print-state"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert_eq!(err.lines().count(), 5, "one line per bad file:\n{err}");
    assert!(!err.contains("panicked"));
    assert!(String::from_utf8_lossy(&o.stdout).contains("displace_texture=9"));
    assert!(out.exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn any_format_and_depth_loads() {
    let dir = temp("formats");
    let grey = image::GrayImage::from_fn(8, 8, |x, _| image::Luma([(x * 32) as u8]));
    grey.save(dir.join("a-grey.png")).unwrap();
    let rgb = image::RgbImage::from_pixel(8, 8, image::Rgb([200, 100, 50]));
    rgb.save(dir.join("b-rgb.jpg")).unwrap();
    let rgba = RgbaImage::from_pixel(8, 8, image::Rgba([10, 20, 30, 40]));
    rgba.save(dir.join("c-rgba.bmp")).unwrap();
    let deep =
        image::ImageBuffer::<image::Luma<u16>, _>::from_pixel(8, 8, image::Luma([0x8000u16]));
    deep.save(dir.join("d-grey16.png")).unwrap();
    let (good, bad) = textures::load_all(Some(&dir));
    assert!(bad.is_empty(), "{bad:?}");
    assert_eq!(good.len(), 4);
    let s = good[3].sample(0.5, 0.5).unwrap();
    assert!(
        (s[0] - 0x8000 as f32 / 65535.0).abs() < 1e-6,
        "16-bit precision kept: {s:?}"
    );
    assert!(
        (good[1].sample(0.5, 0.5).unwrap()[0] - 200.0 / 255.0).abs() < 0.02,
        "JPEG colour"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
