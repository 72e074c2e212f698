//! Render a 640x480 warehouse view, print the time, and write `warehouse.png` /
//! `warehouse_depth.png` into the folder given as the first argument (default: current).
#![allow(clippy::unwrap_used)]

use fif_render::{PinholeCamera, RenderOptions, look_at, render, write_depth_png, write_png};
use fif_scene::{Scene, Vec3};

fn main() {
    let dir = std::path::PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| ".".into()));
    if let Err(e) = std::fs::create_dir_all(&dir) {
        eprintln!("error: {}: {e}", dir.display());
        std::process::exit(2);
    }
    let scene = Scene::warehouse(7);
    let pose = look_at(
        Vec3::new(2.0, 2.0, 1.6),
        Vec3::new(30.0, 12.0, 2.0),
        Vec3::z(),
    );
    let cam = PinholeCamera::default();
    let opts = RenderOptions::default();
    let _ = render(&scene, &cam, &pose, &opts).unwrap();
    let t = std::time::Instant::now();
    let img = render(&scene, &cam, &pose, &opts).unwrap();
    println!(
        "render 640x480: {:.1} ms ({} boxes)",
        t.elapsed().as_secs_f64() * 1e3,
        scene.boxes().len()
    );
    write_png(dir.join("warehouse.png"), &img).unwrap();
    write_depth_png(dir.join("warehouse_depth.png"), &img, 60.0).unwrap();
}
