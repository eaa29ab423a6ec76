//! The course's displacement functions Fct(x, y) evaluated on the CPU.
//!
//! These are the reference that the GPU's `shaders/functions.glsl` is tested against
//! (EXR positions and normals). Index 0 is the flat surface.

/// Names shown in the overlay and printed by `--print-state`.
pub const NAMES: [&str; 7] = [
    "flat",
    "saddle",
    "xy-cos-sin",
    "gaussian-dipole",
    "ripples",
    "exp-sines",
    "sombrero",
];

pub const COUNT: usize = NAMES.len();

/// Fct_i(x, y), exactly as the course lists them (the surfaces of scripts/surfaces.rhai).
pub fn eval(index: usize, x: f32, y: f32) -> f32 {
    match index {
        1 => 0.5 * (x * x - y * y),
        2 => x * y * x.cos() * y.sin(),
        3 => 4.0 * x * y / (x * x + y * y).exp(),
        4 => 0.4 * (3.0 * x).sin() * (6.0 * y).cos(),
        5 => 0.2 * ((5.0 * y).sin() * (2.0 * x).sin()).exp() * (y.sin() * (5.0 * x).sin()).exp(),
        6 => {
            let t = x * x + y * y;
            (1.0 - 5.0 * t) * (-t).exp()
        }
        _ => 0.0,
    }
}

/// The analytic gradient (∂F/∂x, ∂F/∂y), computed in f64 to serve as ground truth.
pub fn gradient(index: usize, x: f32, y: f32) -> (f64, f64) {
    let (x, y) = (x as f64, y as f64);
    match index {
        1 => (x, -y),
        2 => (
            y * y.sin() * (x.cos() - x * x.sin()),
            x * x.cos() * (y.sin() + y * y.cos()),
        ),
        3 => {
            let e = (-(x * x + y * y)).exp();
            (
                4.0 * y * e * (1.0 - 2.0 * x * x),
                4.0 * x * e * (1.0 - 2.0 * y * y),
            )
        }
        4 => (
            1.2 * (3.0 * x).cos() * (6.0 * y).cos(),
            -2.4 * (3.0 * x).sin() * (6.0 * y).sin(),
        ),
        5 => {
            let f =
                0.2 * ((5.0 * y).sin() * (2.0 * x).sin()).exp() * (y.sin() * (5.0 * x).sin()).exp();
            let dx = 2.0 * (5.0 * y).sin() * (2.0 * x).cos() + 5.0 * y.sin() * (5.0 * x).cos();
            let dy = 5.0 * (5.0 * y).cos() * (2.0 * x).sin() + y.cos() * (5.0 * x).sin();
            (f * dx, f * dy)
        }
        6 => {
            // d/dt[(1 − 5t)e^{−t}] = (5t − 6)e^{−t}; dt/dx = 2x.
            let t = x * x + y * y;
            let d = (5.0 * t - 6.0) * (-t).exp();
            (d * 2.0 * x, d * 2.0 * y)
        }
        _ => (0.0, 0.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gradients_match_finite_differences() {
        let h = 1e-3f32;
        for i in 0..COUNT {
            for &(x, y) in &[(0.3f32, -0.7f32), (1.5, 1.2), (-1.9, 0.4), (0.0, 0.0)] {
                let (gx, gy) = gradient(i, x, y);
                let nx = (eval(i, x + h, y) - eval(i, x - h, y)) as f64 / (2.0 * h as f64);
                let ny = (eval(i, x, y + h) - eval(i, x, y - h)) as f64 / (2.0 * h as f64);
                let tol = 2e-2 * (1.0 + gx.abs().max(gy.abs()));
                assert!(
                    (gx - nx).abs() < tol && (gy - ny).abs() < tol,
                    "f{i} at ({x},{y})"
                );
            }
        }
    }

    #[test]
    fn values_match_the_spec() {
        assert_eq!(eval(0, 1.0, 1.0), 0.0);
        assert_eq!(eval(1, 2.0, 1.0), 1.5);
        assert!((eval(6, 0.0, 0.0) - 1.0).abs() < 1e-6);
        assert!((eval(3, 1.0, 1.0) - 4.0 / 2f32.exp()).abs() < 1e-6);
    }
}
