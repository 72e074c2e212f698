//! `fif render`: RGB and depth PNGs of a procedural scene at the poses of a pose file.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;

use crate::args::count_in;
use crate::util::{CliResult, load_camera, progress, shown};

/// Largest supersampling factor (n x n samples per pixel).
pub const MAX_SUPERSAMPLE: u64 = 8;

/// Bytes a rendered pixel holds at once: RGB8 and f32 depth, then the 16-bit depth image and
/// the PNG encoders' buffers while the view is written.
pub const RENDER_BYTES_PER_PIXEL: usize = 12;

/// `fif render` arguments.
#[derive(Args, Debug)]
pub struct RenderArgs {
    /// Scene: `warehouse` or `room`.
    #[arg(long, default_value = "warehouse")]
    pub scene: String,
    /// Scene seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Pose CSV (header `tx,ty,tz,qw,qx,qy,qz`, T_wc).
    #[arg(long)]
    pub poses: PathBuf,
    /// Camera JSON (default 320,320,320,240,640x480).
    #[arg(long)]
    pub camera: Option<PathBuf>,
    /// Supersampling factor (n x n samples per pixel), 1 ..= 8.
    #[arg(long, default_value_t = 1, value_parser = count_in(1, MAX_SUPERSAMPLE))]
    pub supersample: usize,
    /// Output folder: `NNNNNN.png` (RGB) and `NNNNNN_depth.png` (16-bit, millimetres) per pose.
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs `fif render`.
pub fn run(a: RenderArgs, ctx: super::Ctx) -> CliResult<()> {
    let scene = match a.scene.as_str() {
        "warehouse" => fif_scene::Scene::warehouse(a.seed),
        "room" => fif_scene::Scene::room(a.seed),
        other => return Err(format!("--scene {other}: expected warehouse or room")),
    };
    let camera = load_camera(a.camera.as_deref())?;
    let (w, h) = fif_render::image_size(&camera).map_err(|e| e.to_string())?;
    // One view at a time: RGB (3 bytes a pixel) and depth (4) as rendered, and the 16-bit depth
    // image and the encoders' rows while it is written: refused before the first ray is cast.
    fif_core::limits::check_bytes(
        &format!("a {w}x{h} image (camera width x height)"),
        (w as usize).saturating_mul(h as usize),
        RENDER_BYTES_PER_PIXEL,
        Some(ctx.budget),
    )
    .map_err(|e| e.to_string())?;
    let poses = fif_sim::read_poses(&a.poses).map_err(|e| e.to_string())?;
    std::fs::create_dir_all(&a.out).map_err(|e| format!("{}: {e}", shown(&a.out)))?;
    let options = fif_render::RenderOptions {
        supersample: a.supersample as u32,
        ..Default::default()
    };
    let pb = progress(poses.len() as u64, "rendering");
    let t0 = Instant::now();
    for (i, p) in poses.iter().enumerate() {
        let img = fif_render::render(&scene, &camera, p, &options).map_err(|e| e.to_string())?;
        fif_render::write_png(a.out.join(format!("{i:06}.png")), &img)
            .map_err(|e| format!("{}: {e}", shown(&a.out)))?;
        fif_render::write_depth_png(a.out.join(format!("{i:06}_depth.png")), &img, 65.0)
            .map_err(|e| format!("{}: {e}", shown(&a.out)))?;
        pb.inc(1);
    }
    pb.finish_and_clear();
    crate::output::print_line(&format!(
        "rendered {} views of {} (seed {}) at {}x{} in {:.2} s ({:.0} ms per view) -> {}",
        poses.len(),
        a.scene,
        a.seed,
        camera.width,
        camera.height,
        t0.elapsed().as_secs_f64(),
        t0.elapsed().as_secs_f64() * 1e3 / poses.len().max(1) as f64,
        shown(&a.out)
    ))?;
    Ok(())
}
