//! The per-phase profile of the paper's field builds on one thread (`just bench-core` runs it
//! after the benches): 1000 landmarks uniform in 10 x 10 x 5 m, the field over 9 x 9 x 4 m at
//! 0.5 m (3249 lattice points), every landmark admitted. Prints us per lattice point of each
//! phase of the positional factor ([`fif_core::factor::Phase`]).
//!
//! `cargo run --release -p fif-core --example build_profile`

use fif_core::factor::{FactorKind, Phase};
use fif_core::field::profile_build;
use fif_core::visibility::QuadraticVisibility;
use fif_core::{AllLandmarks, GpVisibility, Lattice, Point3, VisibilityModel};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut r = StdRng::seed_from_u64(0);
    let landmarks: Vec<Point3> = (0..1000)
        .map(|_| {
            Point3::new(
                r.random_range(-5.0..5.0),
                r.random_range(-5.0..5.0),
                r.random_range(-2.5..2.5),
            )
        })
        .collect();
    let lattice = Lattice::new([-4.5, -4.5, -2.0], [4.5, 4.5, 2.0], 0.5)?;
    let maps: [(&str, VisibilityModel, FactorKind); 6] = [
        (
            "Q-I-0.5",
            QuadraticVisibility::new(std::f64::consts::FRAC_PI_4, 0.5)?.into(),
            FactorKind::Information,
        ),
        (
            "G-I-30",
            GpVisibility::shipped(30)?.into(),
            FactorKind::Information,
        ),
        (
            "G-I-70",
            GpVisibility::shipped(70)?.into(),
            FactorKind::Information,
        ),
        (
            "G-I-150",
            GpVisibility::shipped(150)?.into(),
            FactorKind::Information,
        ),
        (
            "G-T-70",
            GpVisibility::shipped(70)?.into(),
            FactorKind::Trace,
        ),
        (
            "G-T-150",
            GpVisibility::shipped(150)?.into(),
            FactorKind::Trace,
        ),
    ];
    print!("{:<8}", "map");
    for p in Phase::ALL {
        print!(" {:>9}", p.name());
    }
    println!(" {:>9}   (us per lattice point, one thread)", "sum");
    for (name, model, kind) in &maps {
        let p = profile_build(model, *kind, &lattice, &landmarks, &AllLandmarks, 1.0)?;
        let us = |s: f64| s * 1e6 / p.points as f64;
        print!("{name:<8}");
        for ph in Phase::ALL {
            print!(" {:>9.2}", us(p.of(ph)));
        }
        println!(" {:>9.2}", us(p.total()));
    }
    Ok(())
}
