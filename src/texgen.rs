//! The deterministic generator of the nine default textures (`textures/*.png`).
//!
//! `cargo run --release --example make_textures` writes them; a unit test checks that the
//! committed PNGs are exactly what this code makes. Heights read as (r + g + b)/3, so the
//! grey textures displace by their brightness.

use image::{Rgb, RgbImage};

/// Side of every generated texture, in pixels.
pub const SIZE: u32 = 256;

/// A small integer hash → [0, 1): deterministic noise without a random-number crate.
fn hash(x: i32, y: i32, seed: u32) -> f32 {
    let mut h = (x as u32).wrapping_mul(0x8da6_b343)
        ^ (y as u32).wrapping_mul(0xd816_3841)
        ^ seed.wrapping_mul(0xcb1a_b31f);
    h ^= h >> 13;
    h = h.wrapping_mul(0x5bd1_e995);
    h ^= h >> 15;
    (h & 0xff_ffff) as f32 / 16_777_216.0
}

fn smooth(t: f32) -> f32 {
    t * t * (3.0 - 2.0 * t)
}

/// Value noise on a lattice of period `period` cells (tiles seamlessly).
fn value_noise(x: f32, y: f32, period: i32, seed: u32) -> f32 {
    let (xi, yi) = (x.floor() as i32, y.floor() as i32);
    let (fx, fy) = (smooth(x - x.floor()), smooth(y - y.floor()));
    let h = |i: i32, j: i32| hash(i.rem_euclid(period), j.rem_euclid(period), seed);
    let a = h(xi, yi) + (h(xi + 1, yi) - h(xi, yi)) * fx;
    let b = h(xi, yi + 1) + (h(xi + 1, yi + 1) - h(xi, yi + 1)) * fx;
    a + (b - a) * fy
}

/// Fractal Brownian motion in [0, 1], `octaves` octaves starting at `base` cells.
fn fbm(u: f32, v: f32, base: i32, octaves: u32, seed: u32) -> f32 {
    let (mut sum, mut amp, mut norm) = (0.0, 1.0, 0.0);
    for o in 0..octaves {
        let cells = base << o;
        sum += amp * value_noise(u * cells as f32, v * cells as f32, cells, seed + o);
        norm += amp;
        amp *= 0.5;
    }
    sum / norm
}

fn grey(v: f32) -> Rgb<u8> {
    let g = (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    Rgb([g, g, g])
}

fn make(f: impl Fn(f32, f32) -> Rgb<u8>) -> RgbImage {
    RgbImage::from_fn(SIZE, SIZE, |x, y| {
        f(
            (x as f32 + 0.5) / SIZE as f32,
            (y as f32 + 0.5) / SIZE as f32,
        )
    })
}

fn dome(radius: f32) -> RgbImage {
    make(|u, v| {
        let r = ((u - 0.5).hypot(v - 0.5) / radius).min(1.0);
        grey((1.0 - r * r).sqrt())
    })
}

fn diamonds() -> RgbImage {
    make(|u, v| {
        let (a, b) = ((u * 8.0).fract() - 0.5, (v * 8.0).fract() - 0.5);
        grey(if a.abs() + b.abs() < 0.35 { 1.0 } else { 0.0 })
    })
}

fn rock() -> RgbImage {
    make(|u, v| {
        let n = fbm(u, v, 4, 6, 11);
        // Ridged crests over a rolling base.
        let ridge = 1.0 - (2.0 * fbm(u, v, 8, 4, 23) - 1.0).abs();
        grey(0.65 * n + 0.35 * ridge * ridge)
    })
}

fn bricks() -> RgbImage {
    make(|u, v| {
        let rows = 8.0;
        let row = (v * rows).floor();
        let offset = if row as i32 % 2 == 0 { 0.0 } else { 0.5 };
        let bu = (u * 4.0 + offset).fract();
        let bv = (v * rows).fract();
        let mortar = !(0.04..=0.96).contains(&bu) || !(0.08..=0.92).contains(&bv);
        let grain = fbm(u, v, 16, 3, 5);
        if mortar {
            Rgb([70, 66, 62])
        } else {
            let tint = hash((u * 4.0 + offset).floor() as i32, row as i32, 7) * 0.25;
            let s = 0.75 + 0.25 * grain;
            Rgb([
                ((0.70 + tint) * 255.0 * s) as u8,
                ((0.32 + tint * 0.5) * 255.0 * s) as u8,
                (0.24 * 255.0 * s) as u8,
            ])
        }
    })
}

fn stones() -> RgbImage {
    // Voronoi cells on a jittered, tiling 6×6 grid; height falls off toward the cell edges.
    let cells = 6;
    let site = |i: i32, j: i32| {
        let (ii, jj) = (i.rem_euclid(cells), j.rem_euclid(cells));
        (
            i as f32 + 0.15 + 0.7 * hash(ii, jj, 31),
            j as f32 + 0.15 + 0.7 * hash(ii, jj, 37),
        )
    };
    make(|u, v| {
        let (x, y) = (u * cells as f32, v * cells as f32);
        let (cx, cy) = (x.floor() as i32, y.floor() as i32);
        let (mut d1, mut d2, mut id) = (f32::MAX, f32::MAX, (0, 0));
        for j in cy - 1..=cy + 1 {
            for i in cx - 1..=cx + 1 {
                let (sx, sy) = site(i, j);
                let d = (x - sx).hypot(y - sy);
                if d < d1 {
                    d2 = d1;
                    d1 = d;
                    id = (i.rem_euclid(cells), j.rem_euclid(cells));
                } else if d < d2 {
                    d2 = d;
                }
            }
        }
        let edge = ((d2 - d1) * 4.0).min(1.0);
        let shade = 0.55 + 0.35 * hash(id.0, id.1, 41) + 0.1 * fbm(u, v, 16, 2, 43);
        grey(edge.sqrt() * shade)
    })
}

fn diamond_plate() -> RgbImage {
    make(|u, v| {
        // Raised lozenges in two alternating orientations on brushed steel.
        let n = 6.0;
        let (cu, cv) = ((u * n).floor(), (v * n).floor());
        let (a, b) = ((u * n).fract() - 0.5, (v * n).fract() - 0.5);
        let flip = (cu + cv) as i32 % 2 == 0;
        let (p, q) = if flip { (a + b, a - b) } else { (a - b, a + b) };
        let bump = (1.0 - (p.abs() / 0.45).powi(2) - (q.abs() / 0.12).powi(2)).max(0.0);
        let brushed = 0.45 + 0.08 * fbm(u * 0.2, v * 8.0, 8, 3, 53);
        grey(brushed + 0.5 * bump.sqrt())
    })
}

fn colour_relief() -> RgbImage {
    // A terrain with hypsometric tints: water, sand, grass, forest, rock, snow, lit from NW.
    let height = |u: f32, v: f32| {
        let h = fbm(u, v, 3, 7, 61);
        let island = 1.0 - ((u - 0.5).hypot(v - 0.5) * 1.6).min(1.0);
        (h * 0.7 + island * 0.5).clamp(0.0, 1.0)
    };
    let stops: [(f32, [f32; 3]); 7] = [
        (0.00, [0.05, 0.12, 0.35]),
        (0.38, [0.15, 0.40, 0.70]),
        (0.42, [0.85, 0.80, 0.55]),
        (0.50, [0.30, 0.60, 0.20]),
        (0.65, [0.12, 0.40, 0.12]),
        (0.80, [0.50, 0.42, 0.35]),
        (0.92, [0.97, 0.97, 1.00]),
    ];
    make(|u, v| {
        let h = height(u, v);
        let mut c = stops[0].1;
        for w in stops.windows(2) {
            if h >= w[0].0 {
                let t = ((h - w[0].0) / (w[1].0 - w[0].0)).min(1.0);
                c = [0, 1, 2].map(|k| w[0].1[k] + (w[1].1[k] - w[0].1[k]) * t);
            }
        }
        let e = 1.0 / SIZE as f32;
        let (dx, dy) = (
            height(u + e, v) - height(u - e, v),
            height(u, v + e) - height(u, v - e),
        );
        let light = if h < 0.4 {
            1.0
        } else {
            (0.85 + 12.0 * (dy - dx)).clamp(0.45, 1.25)
        };
        Rgb(c.map(|k| ((k * light).clamp(0.0, 1.0) * 255.0) as u8))
    })
}

/// The nine textures with their file stems, in cycle order.
pub fn generate() -> Vec<(&'static str, RgbImage)> {
    vec![
        ("01-dome-small", dome(0.25)),
        ("02-dome-medium", dome(0.38)),
        ("03-dome-large", dome(0.5)),
        ("04-diamonds", diamonds()),
        ("05-rock", rock()),
        ("06-bricks", bricks()),
        ("07-stones", stones()),
        ("08-diamond-plate", diamond_plate()),
        ("09-relief-color", colour_relief()),
    ]
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_committed_textures_are_what_the_generator_makes() {
        for (stem, image) in super::generate() {
            let path = format!("{}/textures/{stem}.png", env!("CARGO_MANIFEST_DIR"));
            let committed = image::open(&path)
                .unwrap_or_else(|e| panic!("{path}: {e}"))
                .into_rgb8();
            assert!(
                committed == image,
                "{path} differs from the generator: run the make_textures example"
            );
        }
    }
}
