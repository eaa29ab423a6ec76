//! Writes the nine default textures into textures/ (or DIR): `cargo run --release --example
//! make_textures [DIR]`. The images come from `relief::texgen`, byte-for-byte reproducible.

use std::path::PathBuf;

fn main() {
    let dir = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("textures"));
    if let Err(e) = std::fs::create_dir_all(&dir) {
        eprintln!("{}: {e}", dir.display());
        std::process::exit(2);
    }
    for (stem, img) in relief::texgen::generate() {
        let path = dir.join(format!("{stem}.png"));
        if let Err(e) = img.save(&path) {
            eprintln!("{}: {e}", path.display());
            std::process::exit(2);
        }
        println!("wrote {}", path.display());
    }
}
