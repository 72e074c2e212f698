//! The warehouse of Sec. VI-B in two conditions ([`Condition`]):
//!
//! * `dense` — [`Scene::warehouse`], unchanged: every surface carries a high-contrast noise
//!   texture, four shelf rows with 3 m aisles. COLMAP keeps ~15k points in it and almost every
//!   view localizes.
//! * `paper-like` — [`Scene::warehouse_paper_like`]: materials like a real warehouse, so that
//!   the map is about as sparse as the paper's (3,470 / 1,445 landmarks): a concrete floor with
//!   faint low-contrast variation, a plain ceiling, plain painted walls with a few textured
//!   segments and posters, painted racks (blue uprights, orange beams) and cargo of low-contrast
//!   cardboard / shrink-wrap with printed labels, a share of it printed boxes; aisle signs on the
//!   row ends. Shading is the renderer's fixed light direction and per-face Lambert factor.
//!   The geometry is wider than the dense one so that the paper's 2 m robot radius fits: three
//!   shelf rows with 5 m aisles (5.5 m between the `y = 0` wall and the first row), a 5 m cross
//!   aisle through every row, 6 m passages at both row ends and an 11.5 m open area.
//!
//! Both are deterministic in their seed; the paper-like one also in its [`PaperLikeParams`],
//! whose defaults are the frozen, calibrated values (see their docs).

use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};

use crate::geometry::Aabb;
use crate::scene::{Scene, SceneBuilder};
use crate::texture::{Texture, mix64};

/// The warehouse's scene condition, picked by name (`dense`, `paper-like`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Condition {
    /// Today's warehouse ([`Scene::warehouse`]): dense high-contrast texture everywhere.
    #[default]
    Dense,
    /// Real-warehouse materials and wider aisles ([`Scene::warehouse_paper_like`] with
    /// [`PaperLikeParams::default`]).
    PaperLike,
}

impl Condition {
    /// Both conditions, in a fixed order.
    pub const ALL: [Condition; 2] = [Condition::Dense, Condition::PaperLike];

    /// Its name: `dense` or `paper-like`.
    pub fn name(self) -> &'static str {
        match self {
            Condition::Dense => "dense",
            Condition::PaperLike => "paper-like",
        }
    }

    /// The condition named `name`.
    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.name() == name)
    }
}

/// Interior of both warehouses (m): `[0, 50] x [0, 30] x [0, 9]`.
pub const WAREHOUSE_INTERIOR: [f64; 3] = [50.0, 30.0, 9.0];

/// Parameters of the paper-like warehouse. The defaults are frozen: they were calibrated on
/// the mapping alone, before any information-aware planner ran, so that COLMAP's map of
/// [`crate::survey::SurveyConfig::paper_like`] (seed 0) falls in the target fixed in issue 16
/// (r2-a20 2,500-5,000 points, r1-a30 30-60 % of it); changing them changes every paper-like
/// result. The calibration (`crates/fif-colmap/examples/paper_warehouse.rs`, pycolmap 4.2.1,
/// one thread, pairs within 8 m / 70 deg, 4096 SIFT features):
///
/// | try | change | views | r2-a20 | r1-a30 | ratio |
/// |-----|--------|-------|--------|--------|-------|
/// | 1 | first materials (printed cargo 0.15, labels 0.25, walls 0.15, 8 posters) | 326 | 1,644 | 1,049 | 0.64 |
/// | 2 | floor 0.12 / cargo 0.18 contrast (at 2.5 m / 0.6 m scales: no effect) | 326 | 1,642 | 1,048 | 0.64 |
/// | 3 | floor stains 0.4 m, cardboard mottling 25-3 cm; printed 0.25, labels 0.3 | 326 | 2,029 | 1,278 | 0.63 |
/// | 4 | texture off the walls (0.06, 5 posters), onto cargo (printed 0.45, labels 0.5) | 325 | 1,816 | 925 | 0.51 |
/// | 5 | printed 0.75, labels 0.6, fill 0.85 | 322 | 2,645 | 1,492 | 0.56 |
/// | 6 | floor 0.2, cargo 0.3, labels 0.8, printed 0.9; pallet loads printed 0.2 | 322 | 2,129 | 947 | 0.45 |
/// | 7 | 8-12 pallets, printed 0.45; a view every 1.2 m (frozen) | 403 | 3,831 | 1,812 | 0.47 |
///
/// Walls seen from 2.5-3 m keep ~80 % of their points in r1-a30, the shelves' cargo ~40 %:
/// the ratio is set by where the texture sits, the count by how much cargo is printed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PaperLikeParams {
    /// The `y` of each shelf row's `-y` side (m); rows run along x.
    pub shelf_rows: Vec<f64>,
    /// Depth of a shelf row along y (m).
    pub shelf_depth: f64,
    /// Rows span `x` in this range (m).
    pub shelf_x: [f64; 2],
    /// A cross aisle through every row: no shelving in this x range (m).
    pub cross_aisle: [f64; 2],
    /// Shelf height range (m).
    pub shelf_height: [f64; 2],
    /// Probability that a cargo slot on a shelf level holds a box.
    pub cargo_fill: f64,
    /// Share of cargo boxes that are printed (the dense rich texture) instead of plain
    /// cardboard / shrink-wrap with labels.
    pub printed_cargo: f64,
    /// Amplitude of the cardboard / shrink-wrap variation (relative).
    pub cargo_contrast: f32,
    /// Probability of a printed label per 0.35 m cell of a cargo face.
    pub label_density: f32,
    /// Amplitude of the concrete floor's variation (relative).
    pub floor_contrast: f32,
    /// Share of ~5 m wall segments with a textured (rich) surface; the rest are plain paint.
    /// The `x = 50` end wall is always plain.
    pub textured_walls: f64,
    /// Posters / signs on the walls (rich, 1-2 m wide, 0.7-1.4 m tall).
    pub posters: usize,
    /// Pallets (stacks of cargo) in the open area.
    pub pallets: [usize; 2],
    /// Share of the open area's pallet loads that are printed (the rest are cardboard /
    /// shrink-wrap with labels).
    pub printed_pallets: f64,
}

impl Default for PaperLikeParams {
    fn default() -> Self {
        Self {
            shelf_rows: vec![5.5, 11.5, 17.5],
            shelf_depth: 1.0,
            shelf_x: [6.0, 44.0],
            cross_aisle: [23.0, 28.0],
            shelf_height: [5.0, 6.0],
            cargo_fill: 0.85,
            printed_cargo: 0.9,
            cargo_contrast: 0.30,
            label_density: 0.8,
            floor_contrast: 0.20,
            textured_walls: 0.06,
            posters: 5,
            pallets: [8, 12],
            printed_pallets: 0.45,
        }
    }
}

impl PaperLikeParams {
    /// The free lanes along x (their centre `y`, m): the corridor between the `y = 0` wall and
    /// the first row, the aisles between rows, and two lanes across the open area (at a third
    /// and two thirds of it).
    pub fn lanes(&self) -> Vec<f64> {
        let mut rows = self.shelf_rows.clone();
        rows.sort_by(f64::total_cmp);
        let mut lanes = Vec::new();
        let mut lo = 0.0;
        for &y in &rows {
            lanes.push(0.5 * (lo + y));
            lo = y + self.shelf_depth;
        }
        let hi = WAREHOUSE_INTERIOR[1];
        lanes.push(lo + (hi - lo) / 3.0);
        lanes.push(lo + 2.0 * (hi - lo) / 3.0);
        lanes
    }

    /// The largest robot radius the aisles admit: half the narrowest lane's width (m).
    pub fn max_aisle_radius(&self) -> f64 {
        let mut rows = self.shelf_rows.clone();
        rows.sort_by(f64::total_cmp);
        let mut lo = 0.0;
        let mut w = f64::INFINITY;
        for &y in &rows {
            w = w.min(y - lo);
            lo = y + self.shelf_depth;
        }
        0.5 * w
    }
}

const WALL_PAINT: [[f32; 3]; 3] = [[0.78, 0.78, 0.76], [0.72, 0.74, 0.76], [0.80, 0.77, 0.70]];
const UPRIGHT_BLUE: [f32; 3] = [0.16, 0.30, 0.55];
const BEAM_ORANGE: [f32; 3] = [0.85, 0.42, 0.10];

impl Scene {
    /// The warehouse in `condition` (seeded): [`Scene::warehouse`] for
    /// [`Condition::Dense`], [`Scene::warehouse_paper_like`] with the frozen
    /// [`PaperLikeParams::default`] for [`Condition::PaperLike`].
    pub fn warehouse_with(seed: u64, condition: Condition) -> Scene {
        match condition {
            Condition::Dense => Scene::warehouse(seed),
            Condition::PaperLike => Scene::warehouse_paper_like(seed, &PaperLikeParams::default()),
        }
    }

    /// The paper-like warehouse (see the [module docs](crate::warehouse)), interior
    /// `[0, 50] x [0, 30] x [0, 9]` m, enclosed by 0.3 m slabs. Deterministic in
    /// `(seed, params)`.
    pub fn warehouse_paper_like(seed: u64, params: &PaperLikeParams) -> Scene {
        let p = params;
        let mut rng = StdRng::seed_from_u64(mix64(seed ^ 0x9A9E_111C));
        let mut b = SceneBuilder::new();
        let [lx, ly, lz] = WAREHOUSE_INTERIOR;
        let th = 0.3;
        // Floor (concrete on its top face), ceiling (plain light grey).
        let floor_tex = Texture::concrete(rng.random(), [0.52, 0.52, 0.50], p.floor_contrast);
        let plain = |rng: &mut StdRng, c: [f32; 3]| Texture::plain_colour(rng.random(), c);
        let floor_faces = std::array::from_fn(|f| {
            if f == 5 {
                floor_tex
            } else {
                Texture::plain_colour(f as u64, [0.5; 3])
            }
        });
        b.add_box(
            Aabb::new([-th, -th, -th], [lx + th, ly + th, 0.0]),
            floor_faces,
        );
        let ceiling = plain(&mut rng, [0.82, 0.82, 0.80]);
        b.add_box(
            Aabb::new([-th, -th, lz], [lx + th, ly + th, lz + th]),
            [ceiling; 6],
        );
        // Walls in ~5 m segments: plain paint, some textured; the x = 50 end wall is plain.
        let walls = [(1usize, -th, lx), (1, ly, lx), (0, -th, ly), (0, lx, ly)];
        let paint = WALL_PAINT[(rng.random::<u64>() % 3) as usize];
        for (wi, &(axis, c, len)) in walls.iter().enumerate() {
            let n = (len / 5.0).round().max(1.0) as usize;
            let step = len / n as f64;
            for k in 0..n {
                let (a0, a1) = (k as f64 * step, (k + 1) as f64 * step);
                let textured = wi != 3 && rng.random::<f64>() < p.textured_walls;
                let tex = if textured {
                    Texture::rich(rng.random())
                } else {
                    plain(&mut rng, paint)
                };
                let aabb = if axis == 1 {
                    Aabb::new([a0, c, 0.0], [a1, c + th, lz])
                } else {
                    Aabb::new([c, a0, 0.0], [c + th, a1, lz])
                };
                b.add_box(aabb, [tex; 6]);
            }
        }
        // Posters on the walls' inner faces (3 cm deep boards, rich print).
        for _ in 0..p.posters {
            let w: f64 = rng.random_range(1.0..2.0);
            let h: f64 = rng.random_range(0.7..1.4);
            let z0: f64 = rng.random_range(1.5..3.5);
            let wall = rng.random_range(0..3usize); // not the plain x = 50 end wall
            let d = 0.03;
            let aabb = match wall {
                0 => {
                    let x = rng.random_range(1.0..lx - 1.0 - w);
                    Aabb::new([x, 0.0, z0], [x + w, d, z0 + h])
                }
                1 => {
                    let x = rng.random_range(1.0..lx - 1.0 - w);
                    Aabb::new([x, ly - d, z0], [x + w, ly, z0 + h])
                }
                _ => {
                    let y = rng.random_range(1.0..ly - 1.0 - w);
                    Aabb::new([0.0, y, z0], [d, y + w, z0 + h])
                }
            };
            b.add_box(aabb, [Texture::rich(rng.random()); 6]);
        }
        // Shelf rows.
        for &y0 in &p.shelf_rows {
            let depth = p.shelf_depth;
            let height = rng.random_range(p.shelf_height[0]..p.shelf_height[1]);
            for (xa, xb) in [
                (p.shelf_x[0], p.cross_aisle[0]),
                (p.cross_aisle[1], p.shelf_x[1]),
            ] {
                add_shelf_run(&mut b, &mut rng, p, xa, xb, y0, depth, height);
                // Aisle signs on both end faces of the run (0.9 x 0.6 m at 3 m).
                for (x, dx) in [(xa, -0.02), (xb, 0.02)] {
                    let (x0, x1) = if dx < 0.0 { (x + dx, x) } else { (x, x + dx) };
                    let yc = y0 + 0.5 * depth;
                    b.add_box(
                        Aabb::new([x0, yc - 0.45, 2.7], [x1, yc + 0.45, 3.3]),
                        [Texture::rich(rng.random()); 6],
                    );
                }
            }
        }
        // Open area: pallets with stacked cargo.
        let open_lo = p
            .shelf_rows
            .iter()
            .fold(0.0f64, |m, &y| m.max(y + p.shelf_depth))
            + 2.5;
        let n = rng.random_range(p.pallets[0]..=p.pallets[1]);
        for _ in 0..n {
            let sx = rng.random_range(1.0..1.6);
            let sy = rng.random_range(1.0..1.4);
            let x = rng.random_range(3.0..lx - 3.0 - sx);
            let y = rng.random_range(open_lo..ly - 2.0 - sy);
            let pallet = plain(&mut rng, [0.55, 0.45, 0.32]);
            b.add_box(Aabb::new([x, y, 0.0], [x + sx, y + sy, 0.15]), [pallet; 6]);
            let layers = rng.random_range(1..4);
            let mut z = 0.15;
            for _ in 0..layers {
                let h = rng.random_range(0.3..0.6);
                let faces = cargo_faces(&mut rng, p, p.printed_pallets);
                b.add_box(
                    Aabb::new(
                        [x + 0.05, y + 0.05, z],
                        [x + sx - 0.05, y + sy - 0.05, z + h],
                    ),
                    faces,
                );
                z += h;
            }
        }
        b.set_interior(Aabb::new([0.0; 3], [lx, ly, lz]));
        b.build()
    }
}

/// Six faces of one cargo box: printed (rich) with probability `printed_share`, otherwise
/// cardboard / shrink-wrap with labels (one colour, each face its own labels).
fn cargo_faces(rng: &mut StdRng, p: &PaperLikeParams, printed_share: f64) -> [Texture; 6] {
    let printed = rng.random::<f64>() < printed_share;
    let s: u64 = rng.random();
    std::array::from_fn(|f| {
        let sf = mix64(s ^ (f as u64 + 1).wrapping_mul(0x9E37_79B9));
        if printed {
            Texture::rich(sf)
        } else {
            let mut t = Texture::cargo(s, p.cargo_contrast, p.label_density);
            t.seed = sf; // same colour, other labels
            t
        }
    })
}

/// One run of pallet racking in `x in [xa, xb]`: units of 2.7-3.6 m with blue uprights, four
/// orange beam levels and cargo on the lower three.
#[allow(clippy::too_many_arguments)]
fn add_shelf_run(
    b: &mut SceneBuilder,
    rng: &mut StdRng,
    p: &PaperLikeParams,
    xa: f64,
    xb: f64,
    y0: f64,
    depth: f64,
    height: f64,
) {
    let post = 0.1;
    let mut x = xa;
    while x < xb - 1.0 {
        let len: f64 = rng.random_range(2.7..3.6);
        let x1 = (x + len).min(xb);
        let upright = Texture::plain_colour(rng.random(), UPRIGHT_BLUE);
        for &px in &[x, x1 - post] {
            b.add_box(
                Aabb::new([px, y0, 0.0], [px + post, y0 + depth, height]),
                [upright; 6],
            );
        }
        let beam = Texture::plain_colour(rng.random(), BEAM_ORANGE);
        for lvl in 0..4 {
            let z = 0.15 + lvl as f64 * (height - 0.3) / 3.0;
            b.add_box(
                Aabb::new([x + post, y0, z], [x1 - post, y0 + depth, z + 0.08]),
                [beam; 6],
            );
            if lvl == 3 {
                break;
            }
            let mut cx = x + post + rng.random_range(0.05..0.3);
            while cx < x1 - post - 0.4 {
                let w: f64 = rng.random_range(0.5..1.2);
                let w = w.min(x1 - post - cx);
                if rng.random::<f64>() < p.cargo_fill {
                    let d: f64 = rng.random_range(0.6..depth);
                    let h = rng.random_range(0.4..1.2);
                    let faces = cargo_faces(rng, p, p.printed_cargo);
                    b.add_box(
                        Aabb::new(
                            [cx, y0 + 0.5 * (depth - d), z + 0.08],
                            [cx + w, y0 + 0.5 * (depth + d), z + 0.08 + h],
                        ),
                        faces,
                    );
                }
                cx += w + rng.random_range(0.05..0.3);
            }
        }
        x = x1;
    }
}
