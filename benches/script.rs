//! Script costs: how fast an endless loop is stopped by the operation limit, and what one
//! CPU evaluation of a surface costs. `cargo bench --bench script`.

use relief::script::Script;
use std::time::Instant;

fn main() {
    let mut stops = Vec::new();
    for _ in 0..9 {
        let t = Instant::now();
        let e = Script::load("loop.rhai", "let i = 0;\nloop { i += 1; }").expect_err("stopped");
        stops.push(t.elapsed().as_secs_f64() * 1e3);
        assert!(e.message.contains("an endless loop?"));
    }
    stops.sort_by(f64::total_cmp);
    println!(
        "endless loop stopped after {:.1} ms (median of 9; goal <= 100 ms)",
        stops[4]
    );

    let s = Script::load("s.rhai", include_str!("../scripts/surfaces.rhai")).expect("surfaces");
    let t = Instant::now();
    let n = 20_000;
    let mut sum = 0.0;
    for k in 0..n {
        sum += s.eval(5, (k % 100) as f64 / 25.0 - 2.0, 0.3).expect("eval");
    }
    println!(
        "CPU evaluation of sombrero: {:.1} us per call ({n} calls, checksum {sum:.3})",
        t.elapsed().as_secs_f64() * 1e6 / n as f64
    );
}
