// The course's six displacement functions, Fct(x, y) for (x, y) in [-2, 2]^2.
// relief translates each to GLSL and keeps it callable on the CPU.

fn saddle(x, y) { 0.5 * (x * x - y * y) }

fn xy_cos_sin(x, y) { x * y * cos(x) * sin(y) }

fn gaussian_dipole(x, y) { 4.0 * x * y / exp(x * x + y * y) }

fn ripples(x, y) { 0.4 * sin(3.0 * x) * cos(6.0 * y) }

fn exp_sines(x, y) { 0.2 * exp(sin(5.0 * y) * sin(2.0 * x)) * exp(sin(y) * sin(5.0 * x)) }

fn sombrero(x, y) {
    let t = x * x + y * y;
    (1.0 - 5.0 * t) * exp(-t)
}

surface("saddle", saddle);
surface("xy-cos-sin", xy_cos_sin);
surface("gaussian-dipole", gaussian_dipole);
surface("ripples", ripples);
surface("exp-sines", exp_sines);
surface("sombrero", sombrero);
