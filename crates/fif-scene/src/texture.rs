//! Seeded, dense, non-repeating procedural textures.
//!
//! Every texture is a pure function of `(seed, u, v)` with `u, v` in metres on a face. The
//! "rich" kind combines hash-based multi-octave value noise (cells from 0.5 m down to ~0.8 cm)
//! with randomly placed discs and rectangles of contrasting colour at two scales. Because the
//! lattice hash takes the full 64-bit cell index, there is no period over any practical extent.
//! The "plain" kind is a constant colour with very low-amplitude noise (deliberately
//! feature-poor surfaces).
//!
//! The paper-like warehouse ([`crate::Condition::PaperLike`]) adds two kinds: "concrete"
//! (a floor of faint, low-contrast blotches and grain with saw-cut joints every 6 m) and
//! "cargo" (cardboard or shrink-wrap of low contrast carrying a few printed labels with bar
//! codes and text lines, the only high-contrast detail). Their contrast is the texture's
//! [`Texture::contrast`]; the rich and plain kinds ignore it, so the dense warehouse is
//! unchanged.

use serde::{Deserialize, Serialize};

/// Texture family.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum TextureKind {
    /// Dense, high-contrast texture (noise plus shapes).
    Rich,
    /// Nearly constant colour (amplitude ~1 %).
    Plain,
    /// Concrete floor: low-contrast blotches (2.5 m), stains (0.4 m) and grain (3 cm) of
    /// amplitude [`Texture::contrast`], dark saw-cut joints every 6 m.
    Concrete,
    /// Cargo: cardboard or shrink-wrap with mottling (25 cm to 3 cm) of amplitude
    /// [`Texture::contrast`] and printed labels (a label cell of 0.35 m holds a label with
    /// probability `accent2[0]`).
    Cargo,
}

/// A seeded procedural texture.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Texture {
    /// Seed of all hashes of this texture.
    pub seed: u64,
    /// Texture family.
    pub kind: TextureKind,
    /// Base colour (linear RGB in `[0, 1]`).
    pub base: [f32; 3],
    /// First accent colour used by shapes.
    pub accent: [f32; 3],
    /// Second accent colour used by shapes.
    pub accent2: [f32; 3],
    /// Relative amplitude of the low-contrast variation of [`TextureKind::Concrete`] and
    /// [`TextureKind::Cargo`] (e.g. 0.06 = +-6 %); ignored by the other kinds.
    #[serde(default = "unit_contrast")]
    pub contrast: f32,
}

fn unit_contrast() -> f32 {
    1.0
}

/// SplitMix64 finaliser: a good 64-bit integer mixer.
#[inline]
pub fn mix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Hash of an integer lattice point and a seed.
#[inline]
pub fn hash2(ix: i64, iy: i64, seed: u64) -> u64 {
    mix64(
        mix64(seed ^ (ix as u64).wrapping_mul(0xA24B_AED4_963E_E407))
            ^ (iy as u64).wrapping_mul(0x9FB2_1C65_1E98_DF25),
    )
}

#[inline]
fn unit(h: u64) -> f64 {
    (h >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// Value noise in `[0, 1]` on a unit lattice (smoothstep-interpolated lattice hashes).
#[inline]
pub fn value_noise(x: f64, y: f64, seed: u64) -> f64 {
    let fx = x.floor();
    let fy = y.floor();
    let (ix, iy) = (fx as i64, fy as i64);
    let tx = x - fx;
    let ty = y - fy;
    let sx = tx * tx * (3.0 - 2.0 * tx);
    let sy = ty * ty * (3.0 - 2.0 * ty);
    let a = unit(hash2(ix, iy, seed));
    let b = unit(hash2(ix + 1, iy, seed));
    let c = unit(hash2(ix, iy + 1, seed));
    let d = unit(hash2(ix + 1, iy + 1, seed));
    let ab = a + (b - a) * sx;
    let cd = c + (d - c) * sx;
    ab + (cd - ab) * sy
}

/// Multi-octave value noise in `[0, 1]`: `octaves` octaves, the first with cells of
/// `base_cell` metres, each next one with half the cell size and `gain` times the amplitude.
pub fn fbm(u: f64, v: f64, seed: u64, base_cell: f64, octaves: u32, gain: f64) -> f64 {
    let mut f = 1.0 / base_cell;
    let mut amp = 1.0;
    let mut sum = 0.0;
    let mut norm = 0.0;
    for o in 0..octaves {
        let s = mix64(seed.wrapping_add(o as u64 * 0x632B_E59B_D9B4_E019));
        // Per-octave offset decorrelates the lattices of successive octaves.
        sum += amp * value_noise(u * f + 0.37 * o as f64, v * f + 0.71 * o as f64, s);
        norm += amp;
        amp *= gain;
        f *= 2.0;
    }
    sum / norm
}

fn palette_colour(h: u64) -> [f32; 3] {
    let r = unit(mix64(h)) as f32;
    let g = unit(mix64(h ^ 1)) as f32;
    let b = unit(mix64(h ^ 2)) as f32;
    [0.15 + 0.8 * r, 0.15 + 0.8 * g, 0.15 + 0.8 * b]
}

/// One shape layer: the plane is cut into `cell`-sized cells; each cell holds, with
/// probability `density`, one disc or rectangle fully inside the cell. Returns the shape's
/// colour selector (0, 1 or 2) when `(u, v)` lies inside a shape.
#[inline]
fn shape_layer(u: f64, v: f64, seed: u64, cell: f64, density: f64) -> Option<u64> {
    let cx = (u / cell).floor();
    let cy = (v / cell).floor();
    let h = hash2(cx as i64, cy as i64, seed);
    if unit(h) >= density {
        return None;
    }
    let h2 = mix64(h);
    let h3 = mix64(h2);
    let r = (0.12 + 0.3 * unit(h2)) * cell; // half size
    let span = cell - 2.0 * r;
    let px = (cx * cell) + r + span * unit(h3);
    let py = (cy * cell) + r + span * unit(mix64(h3));
    let dx = u - px;
    let dy = v - py;
    let inside = if h2 & 1 == 0 {
        dx * dx + dy * dy <= r * r
    } else {
        let ry = r * (0.4 + 0.6 * unit(mix64(h3 ^ 7)));
        dx.abs() <= r && dy.abs() <= ry
    };
    inside.then_some((h3 >> 7) % 3)
}

impl Texture {
    /// Rich texture with colours derived from `seed`.
    pub fn rich(seed: u64) -> Self {
        let base = palette_colour(mix64(seed ^ 0x51));
        let mut accent = palette_colour(mix64(seed ^ 0x52));
        let mut accent2 = palette_colour(mix64(seed ^ 0x53));
        // Make sure accents contrast with the base colour.
        for (c, b) in accent.iter_mut().zip(base) {
            if (*c - b).abs() < 0.3 {
                *c = if b > 0.5 { b - 0.45 } else { b + 0.45 };
            }
        }
        for c in accent2.iter_mut() {
            *c = 1.0 - *c * 0.8;
        }
        Self {
            seed,
            kind: TextureKind::Rich,
            base,
            accent,
            accent2,
            contrast: 1.0,
        }
    }

    /// Plain (feature-poor) texture with a light colour derived from `seed`.
    pub fn plain(seed: u64) -> Self {
        let c = palette_colour(mix64(seed ^ 0x61));
        let base = [0.55 + 0.3 * c[0], 0.55 + 0.3 * c[1], 0.55 + 0.3 * c[2]];
        Self {
            seed,
            kind: TextureKind::Plain,
            base,
            accent: base,
            accent2: base,
            contrast: 1.0,
        }
    }

    /// Plain (feature-poor) texture of a given colour (painted metal, a plain wall): the
    /// [`TextureKind::Plain`] kind with base `base`.
    pub fn plain_colour(seed: u64, base: [f32; 3]) -> Self {
        Self {
            seed,
            kind: TextureKind::Plain,
            base,
            accent: base,
            accent2: base,
            contrast: 1.0,
        }
    }

    /// Concrete floor of grey `base` with variation amplitude `contrast` (see
    /// [`TextureKind::Concrete`]).
    pub fn concrete(seed: u64, base: [f32; 3], contrast: f32) -> Self {
        Self {
            seed,
            kind: TextureKind::Concrete,
            base,
            accent: base.map(|c| c * 0.8),
            accent2: base,
            contrast,
        }
    }

    /// Cargo: a cardboard, shrink-wrap or painted-crate colour chosen by `seed`, variation
    /// amplitude `contrast`, a printed label in a 0.35 m cell with probability `label_density`
    /// (see [`TextureKind::Cargo`]).
    pub fn cargo(seed: u64, contrast: f32, label_density: f32) -> Self {
        const PALETTE: [[f32; 3]; 6] = [
            [0.62, 0.47, 0.31], // cardboard
            [0.55, 0.41, 0.27], // darker cardboard
            [0.68, 0.54, 0.38], // light cardboard
            [0.80, 0.82, 0.84], // white shrink-wrap
            [0.32, 0.44, 0.62], // blue crate
            [0.48, 0.52, 0.40], // olive crate
        ];
        let h = mix64(seed ^ 0xC0);
        let mut base = PALETTE[(h % PALETTE.len() as u64) as usize];
        let tint = unit(mix64(h)) as f32;
        for c in base.iter_mut() {
            *c *= 0.9 + 0.2 * tint;
        }
        Self {
            seed,
            kind: TextureKind::Cargo,
            base,
            accent: [0.93, 0.93, 0.90], // label paper
            accent2: [label_density, 0.0, 0.0],
            contrast,
        }
    }

    /// Whether the surface is feature-poor by construction (plain, or a concrete floor).
    pub fn is_feature_poor(&self) -> bool {
        matches!(self.kind, TextureKind::Plain | TextureKind::Concrete)
    }

    /// Albedo (linear RGB in `[0, 1]`) at surface coordinates `(u, v)` in metres.
    ///
    /// Deterministic in `(self, u, v)`; detail down to ~1 cm for [`TextureKind::Rich`].
    pub fn albedo(&self, u: f64, v: f64) -> [f32; 3] {
        match self.kind {
            TextureKind::Plain => {
                let n = value_noise(u * 4.0, v * 4.0, self.seed) as f32 - 0.5;
                let k = 1.0 + 0.02 * n;
                [self.base[0] * k, self.base[1] * k, self.base[2] * k].map(|c| c.clamp(0.0, 1.0))
            }
            TextureKind::Rich => {
                let n = fbm(u, v, self.seed, 0.5, 7, 0.8) as f32;
                // Stretch the (centre-heavy) fBm distribution for contrast.
                let n = ((n - 0.5) * 2.2 + 0.5).clamp(0.0, 1.0);
                let fine = value_noise(u * 90.0, v * 90.0, self.seed ^ 0xF1) as f32;
                let sel = shape_layer(u, v, self.seed ^ 0xA1, 0.11, 0.55)
                    .or_else(|| shape_layer(u, v, self.seed ^ 0xB2, 0.45, 0.5));
                let (col, k) = match sel {
                    Some(0) => (self.accent, 0.85 + 0.3 * fine),
                    Some(1) => (self.accent2, 0.85 + 0.3 * fine),
                    Some(_) => ([0.08, 0.08, 0.1], 1.0 + 2.0 * fine),
                    None => (self.base, 0.3 + 1.2 * n),
                };
                [col[0] * k, col[1] * k, col[2] * k].map(|c| c.clamp(0.0, 1.0))
            }
            TextureKind::Concrete => {
                let blotch = fbm(u, v, self.seed, 2.5, 3, 0.5) as f32 - 0.5;
                let stain = fbm(u, v, self.seed ^ 0xC2, 0.4, 3, 0.6) as f32 - 0.5;
                let grain = value_noise(u * 30.0, v * 30.0, self.seed ^ 0xC1) as f32 - 0.5;
                let mut k = 1.0 + self.contrast * (1.0 * blotch + 1.2 * stain + 0.5 * grain);
                // Saw-cut joints: 1.5 cm dark lines every 6 m.
                let joint = |x: f64| (x.rem_euclid(6.0)) < 0.015;
                if joint(u) || joint(v) {
                    k *= 0.8;
                }
                self.base.map(|c| (c * k).clamp(0.0, 1.0))
            }
            TextureKind::Cargo => {
                if let Some(c) = label(u, v, self.seed ^ 0x1A, self.accent2[0] as f64) {
                    return c;
                }
                let n = fbm(u, v, self.seed, 0.25, 4, 0.6) as f32 - 0.5;
                let k = 1.0 + self.contrast * 2.0 * n;
                self.base.map(|c| (c * k).clamp(0.0, 1.0))
            }
        }
    }
}

/// A printed label layer (cells of 0.35 m, one label in a cell with probability `density`):
/// the label colour at `(u, v)` when the point lies on a label. A label is a white rectangle
/// (8-20 x 6-14 cm) with a bar code in its lower part and dark text lines above.
fn label(u: f64, v: f64, seed: u64, density: f64) -> Option<[f32; 3]> {
    const CELL: f64 = 0.35;
    let (cx, cy) = ((u / CELL).floor(), (v / CELL).floor());
    let h = hash2(cx as i64, cy as i64, seed);
    if unit(h) >= density {
        return None;
    }
    let h2 = mix64(h);
    let w = 0.08 + 0.12 * unit(h2);
    let ht = 0.06 + 0.08 * unit(mix64(h2 ^ 3));
    let x0 = cx * CELL + (CELL - w) * unit(mix64(h2 ^ 5));
    let y0 = cy * CELL + (CELL - ht) * unit(mix64(h2 ^ 9));
    let (lx, ly) = (u - x0, v - y0);
    if !(0.0..w).contains(&lx) || !(0.0..ht).contains(&ly) {
        return None;
    }
    let paper = [0.93, 0.93, 0.90];
    let ink = [0.08, 0.08, 0.09];
    let margin = 0.008;
    if lx < margin || lx > w - margin || ly < margin || ly > ht - margin {
        return Some(paper);
    }
    if ly < 0.45 * ht {
        // Bar code: bars of 2-6 mm.
        let bar = (lx / 0.004).floor() as i64;
        let dark = mix64(h2 ^ bar as u64) & 3 != 0;
        return Some(if dark && bar % 2 == 0 { ink } else { paper });
    }
    // Text lines: rows of 1 cm with 1.2 cm "words".
    let row = ((ly - 0.45 * ht) / 0.012).floor() as i64;
    let in_row = ((ly - 0.45 * ht) / 0.012).fract() < 0.6;
    let word = (lx / 0.012).floor() as i64;
    let inked = in_row && hash2(word, row, h2) & 7 < 5;
    Some(if inked { ink } else { paper })
}
