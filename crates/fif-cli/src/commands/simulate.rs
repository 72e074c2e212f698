//! `fif simulate`: seeded landmark and pose files.

use std::path::PathBuf;

use clap::Subcommand;

use super::Ctx;
use crate::args::{checked_box, count_in, parse_vec3};
use crate::output::open_output;
use crate::util::{CliResult, shown};

/// Most points one `simulate` call writes.
pub const MAX_SIMULATED: u64 = 1_000_000_000;
/// Memory per simulated landmark: the point and its CSV text.
const LANDMARK_BYTES: usize = 24 + 80;
/// Memory per simulated pose: the pose and its CSV text.
const POSE_BYTES: usize = 96 + 180;

/// `fif simulate`.
#[derive(Subcommand, Debug)]
pub enum SimulateCommand {
    /// Landmarks uniform in a box (default: the paper's 1000 in 10x10x5 m).
    Landmarks {
        /// How many (1 ..= 1e9, within the memory budget).
        #[arg(long, default_value_t = 1000, value_parser = count_in(1, MAX_SIMULATED))]
        n: usize,
        /// Seed.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Box minimum.
        #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true, default_value = "-5,-5,-2.5")]
        min: [f64; 3],
        /// Box maximum.
        #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true, default_value = "5,5,2.5")]
        max: [f64; 3],
        /// Output CSV (`-`: standard output).
        #[arg(long)]
        out: PathBuf,
    },
    /// Poses uniform in a box with uniform random rotations (default box: 0.8x the paper's field).
    Poses {
        /// How many (1 ..= 1e9, within the memory budget).
        #[arg(long, default_value_t = 200, value_parser = count_in(1, MAX_SIMULATED))]
        n: usize,
        /// Seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Box minimum.
        #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true, default_value = "-3.6,-3.6,-1.6")]
        min: [f64; 3],
        /// Box maximum.
        #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true, default_value = "3.6,3.6,1.6")]
        max: [f64; 3],
        /// Output CSV (`-`: standard output).
        #[arg(long)]
        out: PathBuf,
    },
}

/// Runs `fif simulate`.
pub fn run(c: SimulateCommand, ctx: Ctx) -> CliResult<()> {
    let budget = Some(ctx.budget);
    let (what, n, seed, min, max, out) = match &c {
        SimulateCommand::Landmarks {
            n,
            seed,
            min,
            max,
            out,
        } => ("landmarks", *n, *seed, *min, *max, out),
        SimulateCommand::Poses {
            n,
            seed,
            min,
            max,
            out,
        } => ("poses", *n, *seed, *min, *max, out),
    };
    checked_box(min, max)?;
    let each = if what == "landmarks" {
        LANDMARK_BYTES
    } else {
        POSE_BYTES
    };
    fif_core::limits::check_bytes(&format!("--n {n} {what}"), n, each, budget)
        .map_err(|e| e.to_string())?;
    let file = open_output(out, &[])?;
    // The simulators write through fif-sim's CSV writers (atomic, full precision); the output was
    // opened above only to fail before the work when its folder is missing.
    drop(file);
    if what == "landmarks" {
        fif_sim::write_landmarks(out, &fif_sim::uniform_box(n, min, max, seed))
    } else {
        fif_sim::write_poses(out, &fif_sim::random_poses(n, min, max, seed))
    }
    .map_err(|e| e.to_string())?;
    crate::output::say(
        out,
        &format!("wrote {n} {what} (seed {seed}) -> {}", shown(out)),
    )?;
    Ok(())
}
