//! CPU-side geometry of the scene: the patch, the box, the axes, the light sphere.
//! Plain vertex arrays (position + colour or normal), uploaded by the renderer.

/// The patch corners (±1, ±1) in the order the evaluation stage interpolates them.
pub const PATCH: [f32; 8] = [-1.0, -1.0, 1.0, -1.0, 1.0, 1.0, -1.0, 1.0];

const WHITE: [f32; 3] = [1.0, 1.0, 1.0];

fn push(out: &mut Vec<f32>, p: [f32; 3], c: [f32; 3]) {
    out.extend_from_slice(&p);
    out.extend_from_slice(&c);
}

/// The 12 edges of the box [−2, 2]³ as white lines.
pub fn box_lines() -> Vec<f32> {
    let mut out = Vec::new();
    for axis in 0..3 {
        for &a in &[-2.0f32, 2.0] {
            for &b in &[-2.0f32, 2.0] {
                let mut p = [0.0; 3];
                let mut q = [0.0; 3];
                let (i, j) = ((axis + 1) % 3, (axis + 2) % 3);
                p[axis] = -2.0;
                q[axis] = 2.0;
                p[i] = a;
                q[i] = a;
                p[j] = b;
                q[j] = b;
                push(&mut out, p, WHITE);
                push(&mut out, q, WHITE);
            }
        }
    }
    out
}

/// Axes of length 1: x red, y green, z blue.
pub fn axes_lines() -> Vec<f32> {
    let mut out = Vec::new();
    for axis in 0..3 {
        let mut tip = [0.0; 3];
        tip[axis] = 1.0;
        let mut color = [0.0; 3];
        color[axis] = 1.0;
        push(&mut out, [0.0; 3], color);
        push(&mut out, tip, color);
    }
    out
}

/// A line from the origin to (1, 1, 1); scaled by 2·position it shows a directional light.
pub fn unit_ray() -> Vec<f32> {
    let mut out = Vec::new();
    push(&mut out, [0.0; 3], WHITE);
    push(&mut out, [1.0; 3], WHITE);
    out
}

/// A unit sphere as indexed triangles; the second attribute is the normal.
pub fn sphere(stacks: u32, slices: u32) -> (Vec<f32>, Vec<u32>) {
    let mut vertices = Vec::new();
    for i in 0..=stacks {
        let phi = std::f32::consts::PI * i as f32 / stacks as f32;
        for j in 0..=slices {
            let theta = std::f32::consts::TAU * j as f32 / slices as f32;
            let n = [phi.sin() * theta.cos(), phi.sin() * theta.sin(), phi.cos()];
            push(&mut vertices, n, n);
        }
    }
    let mut indices = Vec::new();
    let row = slices + 1;
    for i in 0..stacks {
        for j in 0..slices {
            let a = i * row + j;
            let b = a + row;
            indices.extend_from_slice(&[a, b, a + 1, a + 1, b, b + 1]);
        }
    }
    (vertices, indices)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_has_twelve_edges_on_its_faces() {
        let b = box_lines();
        assert_eq!(b.len(), 12 * 2 * 6);
        for v in b.chunks(6) {
            assert_eq!(v[..3].iter().filter(|c| c.abs() == 2.0).count(), 3);
        }
    }

    #[test]
    fn sphere_vertices_are_on_the_unit_sphere() {
        let (v, i) = sphere(8, 12);
        assert!(v
            .chunks(6)
            .all(|p| ((p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt() - 1.0).abs() < 1e-5));
        assert!(i.iter().all(|&k| (k as usize) < v.len() / 6));
        assert_eq!(i.len(), 8 * 12 * 6);
    }
}
