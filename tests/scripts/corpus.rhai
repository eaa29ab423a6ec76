// Differential corpus for the Rhai -> GLSL translator (tests/script.rs). Each surface uses
// some of: let, assignment, compound assignment, if/else (statement and expression), for
// loops, helper functions, comparisons and logic, and the math built-ins.

fn sq(v) { v * v }
fn bump(v) { if v > 0.0 { sq(v) } else { 0.0 } }
fn ring(x, y, r) { exp(-sq(sqrt(x * x + y * y) - r) * 8.0) }

surface("trig", |x, y| sin(x) * cos(y) + tan(x * 0.3) - asin(y / 4) + acos(x / 4) * 0.1);
surface("atans", |x, y| atan(x) + atan(y, x + 3) * 0.5 + atan2(y, 2.5) * 0.25);
surface("hyperbolic", |x, y| sinh(x * 0.5) * 0.2 + cosh(y * 0.4) * 0.3 - tanh(x * y));
surface("exp-logs", |x, y| exp(-x * x) + ln(x * x + 1) * 0.3 - log(y * y + 1) * 0.5);
surface("roots-abs", |x, y| sqrt(abs(x * y)) * sign(x - y) * 0.5);
surface("rounding", |x, y| floor(x * 2) * 0.1 + ceil(y * 2) * 0.1 + fract(x * y) * 0.2);
surface("min-max-clamp", |x, y| clamp(max(x, y) - min(x, y) * 0.5, -1, 1.5));
surface("mix-step", |x, y| mix(x, y, 0.3) * step(0.0, x) + smoothstep(-1, 1, y) * 0.5);
surface("powers", |x, y| pow(abs(x), 1.5) * 0.3 - pow(abs(y) + 0.5, 0.7) * 0.2 + x ** 2 * 0.05);
surface("constants", |x, y| sin(PI * x / 2) * 0.5 + E * 0.1 - time);
surface("let-assign", |x, y| {
    let a = x * 0.5;
    let b = y;
    a += b * 0.25;
    b *= 0.5;
    b -= 0.1;
    a /= 1.5;
    a + b
});
surface("if-statement", |x, y| {
    let z = 0.0;
    if x > 0.5 && y < 0.0 { z = x - y; } else if x < -0.5 || !(y < 1.0) { z = -x * 0.5; } else { z = x * y; }
    z * 0.5
});
surface("if-expression", |x, y| {
    let z = if x * y > 0 { sq(x) * 0.25 } else { -sq(y) * 0.25 };
    z + if y > x { 0.1 } else { -0.1 }
});
surface("loops", |x, y| {
    let s = 0.0;
    for i in 0..5 { s += sin(x * i + y) / (i + 1); }
    for k in -2..=2 { s += bump(y - k * 0.5) * 0.1; }
    s * 0.5
});
surface("helpers", |x, y| ring(x, y, 1.0) - ring(x, y, 1.6) * 0.5);
surface("integer-division", |x, y| x * (1 / 2) + y * (3 / 4) + (7 / 2) * 0.1);
surface("comparisons", |x, y| {
    let z = 0.0;
    if x == y { z = 1.0; }
    if x != 0.0 && x >= -1 && x <= 1 { z += 0.5; }
    z
});

// More combinations: nested helpers, loops with branches, logic, built-ins in compositions.
fn smin(a, b, k) { let h = clamp(0.5 + 0.5 * (b - a) / k, 0, 1); mix(b, a, h) - k * h * (1 - h) }
fn wave(v, f) { sin(v * f) / f }
fn tri(v) { abs(fract(v) - 0.5) * 2 }

surface("smooth-min", |x, y| smin(x * x * 0.3, y * y * 0.3 - 0.5, 0.4));
surface("octaves", |x, y| {
    let s = 0.0;
    let f = 1.0;
    for i in 0..6 { s += wave(x + y * 0.3, f) * 0.5; f *= 2.0; }
    s
});
surface("triangle-waves", |x, y| tri(x) * tri(y) - 0.25);
surface("checker", |x, y| if (floor(x) + floor(y)) % 2 == 0 { 0.3 } else { -0.3 });
surface("rings", |x, y| sin(sqrt(x * x + y * y) * 6) * 0.2 * exp(-(x * x + y * y) * 0.3));
surface("cone", |x, y| 1.5 - sqrt(x * x + y * y));
surface("step-terraces", |x, y| floor((x * x + y * y) * 2) * 0.1);
surface("polar", |x, y| {
    let r = sqrt(x * x + y * y);
    let a = atan(y, x);
    0.3 * cos(5 * a) * smoothstep(0.2, 1.5, r)
});
surface("logic-mask", |x, y| if (x > 0 || y > 0) && !(x > 1 && y > 1) { 0.5 } else { -0.2 });
surface("nested-if", |x, y| {
    if x < -1 { -0.5 } else if x < 0 { if y > 0 { 0.2 } else { -0.2 } } else if x < 1 { x * y } else { 0.5 }
});
surface("accumulate", |x, y| {
    let z = 0.0;
    for i in 1..=4 {
        if i % 2 == 0 { z -= sin(x * i) / i; } else { z += cos(y * i) / i; }
    }
    z * 0.4
});
surface("power-ops", |x, y| (abs(x) + 0.1) ** 0.5 - (abs(y) + 0.1) ** 1.5 * 0.2);
surface("exp-decay", |x, y| exp(-abs(x)) * cos(y * 3) * 0.5);
surface("sign-field", |x, y| sign(sin(x * 2) * cos(y * 2)) * 0.2);
surface("time-wave", |x, y| sin(x * 2 + time) * 0.3 + y * 0.05);
surface("max-of-three", |x, y| max(max(sin(x), cos(y)), x * y * 0.2) - 0.5);
surface("deep-let", |x, y| {
    let a = x + y;
    let b = a * a;
    let c = b - x;
    let d = c / (1 + b);
    let e = if d > 0 { d } else { -d };
    e * 0.8
});

// Params: uniforms on the GPU, values on the CPU (the test sets both to the defaults).
param("amp", 0.7, 0, 2);
param("freq", 2.5, 1, 8);
surface("params", |x, y| amp * sin(freq * x) * cos(y));
