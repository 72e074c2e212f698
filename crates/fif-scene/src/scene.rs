//! Scenes of axis-aligned boxes with a small BVH for ray casting, plus procedural builders.

use crate::geometry::{Aabb, Vec3, face_axes};
use crate::texture::Texture;
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

/// Identifier of one face of one box: `box_index * 6 + face`, with
/// `face = 2 * axis + (1 if the face is the box's max face else 0)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct SurfaceId(pub u32);

impl SurfaceId {
    /// Surface id of face `(axis, positive_face)` of box `box_index`.
    pub fn new(box_index: usize, axis: usize, positive_face: bool) -> Self {
        SurfaceId((box_index * 6 + 2 * axis + positive_face as usize) as u32)
    }

    /// Index of the box this face belongs to.
    pub fn box_index(self) -> usize {
        self.0 as usize / 6
    }
}

/// A ray hit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Ray parameter of the hit: the point is `origin + t * dir` (so `t` is in units of `|dir|`).
    pub t: f64,
    /// Hit point (world).
    pub point: Vec3,
    /// Outward unit normal of the hit face (world, axis aligned).
    pub normal: Vec3,
    /// Hit surface.
    pub surface: SurfaceId,
    /// First surface coordinate (metres from the box's min corner along the face's first axis).
    pub u: f64,
    /// Second surface coordinate (metres along the face's second axis).
    pub v: f64,
}

#[derive(Clone, Copy, Debug)]
struct BvhNode {
    bounds: Aabb,
    /// Leaf: first index into `order`; inner: index of the left child (right = left + 1).
    first: u32,
    /// Number of boxes for a leaf, 0 for an inner node.
    count: u32,
}

/// A static scene of solid axis-aligned boxes, each face with its own texture.
#[derive(Clone, Debug)]
pub struct Scene {
    boxes: Vec<Aabb>,
    surfaces: Vec<Texture>,
    interior: Option<Aabb>,
    nodes: Vec<BvhNode>,
    order: Vec<u32>,
}

/// Incremental scene construction; [`SceneBuilder::build`] freezes it and builds the BVH.
#[derive(Clone, Debug, Default)]
pub struct SceneBuilder {
    boxes: Vec<Aabb>,
    surfaces: Vec<Texture>,
    interior: Option<Aabb>,
}

impl SceneBuilder {
    /// Empty builder.
    pub fn new() -> Self {
        Self::default()
    }

    /// Add a box with one texture per face, ordered by face index
    /// (`-x, +x, -y, +y, -z, +z`). Returns the box index.
    pub fn add_box(&mut self, aabb: Aabb, faces: [Texture; 6]) -> usize {
        self.boxes.push(aabb);
        self.surfaces.extend_from_slice(&faces);
        self.boxes.len() - 1
    }

    /// Add a box whose faces all get independent textures derived from `seed`
    /// (rich, or plain when `plain`).
    pub fn add_textured_box(&mut self, aabb: Aabb, seed: u64, plain: bool) -> usize {
        let faces = std::array::from_fn(|i| {
            let s = crate::texture::mix64(seed ^ (i as u64 + 1).wrapping_mul(0x9E37_79B9));
            if plain {
                Texture::plain(s)
            } else {
                Texture::rich(s)
            }
        });
        self.add_box(aabb, faces)
    }

    /// Record the free interior (room) volume, reported by [`Scene::interior`].
    pub fn set_interior(&mut self, interior: Aabb) {
        self.interior = Some(interior);
    }

    /// Freeze the scene and build its bounding-volume hierarchy.
    pub fn build(self) -> Scene {
        let mut scene = Scene {
            boxes: self.boxes,
            surfaces: self.surfaces,
            interior: self.interior,
            nodes: Vec::new(),
            order: Vec::new(),
        };
        scene.build_bvh();
        scene
    }
}

const LEAF_SIZE: usize = 4;

impl Scene {
    fn build_bvh(&mut self) {
        self.order = (0..self.boxes.len() as u32).collect();
        self.nodes.clear();
        if self.boxes.is_empty() {
            return;
        }
        self.nodes.push(BvhNode {
            bounds: self.boxes[0],
            first: 0,
            count: 0,
        });
        let n = self.order.len();
        self.subdivide(0, 0, n);
    }

    fn subdivide(&mut self, node: usize, start: usize, end: usize) {
        let idx = &self.order[start..end];
        let mut bounds = self.boxes[idx[0] as usize];
        for &i in idx {
            bounds = bounds.union(&self.boxes[i as usize]);
        }
        self.nodes[node].bounds = bounds;
        if end - start <= LEAF_SIZE {
            self.nodes[node].first = start as u32;
            self.nodes[node].count = (end - start) as u32;
            return;
        }
        // Median split along the largest extent of the box centres.
        let (mut cmin, mut cmax) = (Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY));
        for &i in idx {
            let c = self.boxes[i as usize].center();
            cmin = cmin.inf(&c);
            cmax = cmax.sup(&c);
        }
        let axis = (cmax - cmin).imax();
        let mid = (end - start) / 2;
        let boxes = &self.boxes;
        self.order[start..end].select_nth_unstable_by(mid, |&a, &b| {
            boxes[a as usize].center()[axis].total_cmp(&boxes[b as usize].center()[axis])
        });
        let left = self.nodes.len();
        self.nodes.push(BvhNode {
            bounds,
            first: 0,
            count: 0,
        });
        self.nodes.push(BvhNode {
            bounds,
            first: 0,
            count: 0,
        });
        self.nodes[node].first = left as u32;
        self.subdivide(left, start, start + mid);
        self.subdivide(left + 1, start + mid, end);
    }

    /// All boxes (flat, contiguous; index = box index).
    pub fn boxes(&self) -> &[Aabb] {
        &self.boxes
    }

    /// Texture of a surface.
    pub fn texture(&self, surface: SurfaceId) -> &Texture {
        &self.surfaces[surface.0 as usize]
    }

    /// Albedo (linear RGB in `[0, 1]`) of `surface` at surface coordinates `(u, v)` metres.
    pub fn albedo(&self, surface: SurfaceId, u: f64, v: f64) -> [f32; 3] {
        self.texture(surface).albedo(u, v)
    }

    /// Bounding box of all geometry (`None` for an empty scene).
    pub fn bounds(&self) -> Option<Aabb> {
        self.nodes.first().map(|n| n.bounds)
    }

    /// The free interior volume the procedural builder enclosed (walls are outside it).
    pub fn interior(&self) -> Option<Aabb> {
        self.interior
    }

    /// Closest hit of the ray `origin + t * dir` with `t in (t_min, t_max)`; `dir` need not be
    /// normalised (`t` is measured in units of `|dir|`). Boxes containing `origin` are ignored.
    pub fn cast_ray(&self, origin: &Vec3, dir: &Vec3, t_min: f64, t_max: f64) -> Option<Hit> {
        if self.nodes.is_empty() {
            return None;
        }
        let inv = dir.map(|d| 1.0 / d);
        let mut best_t = t_max;
        let mut best: Option<(usize, usize, bool)> = None;
        let mut stack = [0u32; 64];
        let mut sp = 0usize;
        self.nodes[0]
            .bounds
            .slab_interval(origin, &inv, t_min, best_t)?;
        stack[sp] = 0;
        sp += 1;
        while sp > 0 {
            sp -= 1;
            let node = &self.nodes[stack[sp] as usize];
            if node.count > 0 {
                let s = node.first as usize;
                for &bi in &self.order[s..s + node.count as usize] {
                    let bi = bi as usize;
                    if let Some(e) = self.boxes[bi].ray_entry(origin, dir, &inv, t_min, best_t)
                        && e.t < best_t
                    {
                        best_t = e.t;
                        best = Some((bi, e.axis, e.positive_face));
                    }
                }
            } else {
                let l = node.first as usize;
                let tl = self.nodes[l]
                    .bounds
                    .slab_interval(origin, &inv, t_min, best_t);
                let tr = self.nodes[l + 1]
                    .bounds
                    .slab_interval(origin, &inv, t_min, best_t);
                match (tl, tr) {
                    (Some(a), Some(b)) => {
                        // Push the farther child first so the nearer one is visited first.
                        let (near, far) = if a.0 <= b.0 { (l, l + 1) } else { (l + 1, l) };
                        stack[sp] = far as u32;
                        stack[sp + 1] = near as u32;
                        sp += 2;
                    }
                    (Some(_), None) => {
                        stack[sp] = l as u32;
                        sp += 1;
                    }
                    (None, Some(_)) => {
                        stack[sp] = (l + 1) as u32;
                        sp += 1;
                    }
                    (None, None) => {}
                }
            }
        }
        let (bi, axis, pos) = best?;
        let b = &self.boxes[bi];
        let mut point = origin + dir * best_t;
        // Snap the hit coordinate onto the face plane exactly.
        point[axis] = if pos { b.max[axis] } else { b.min[axis] };
        let mut normal = Vec3::zeros();
        normal[axis] = if pos { 1.0 } else { -1.0 };
        let (ua, va) = face_axes(axis);
        Some(Hit {
            t: best_t,
            point,
            normal,
            surface: SurfaceId::new(bi, axis, pos),
            u: point[ua] - b.min[ua],
            v: point[va] - b.min[va],
        })
    }

    /// Signed distance from `p` to the nearest obstacle (negative inside a box).
    pub fn signed_distance(&self, p: &Vec3) -> f64 {
        self.signed_distance_gradient(p).0
    }

    /// Signed distance to the nearest obstacle and its analytic gradient (the gradient of the
    /// closest box's exact SDF). Returns `(f64::INFINITY, 0)` for an empty scene.
    pub fn signed_distance_gradient(&self, p: &Vec3) -> (f64, Vec3) {
        let mut best = (f64::INFINITY, Vec3::zeros());
        for b in &self.boxes {
            let r = b.signed_distance_gradient(p);
            if r.0 < best.0 {
                best = r;
            }
        }
        best
    }

    /// A small room, interior `[0, 6] x [0, 5] x [0, 3]` m (z up), enclosed by 0.2 m slabs
    /// (floor, ceiling, four walls), with 3 to 5 textured boxes on the floor. The `x = 6` wall is
    /// plain (feature-poor: views of it alone must fail to localize); every other surface is
    /// textured. Deterministic in `seed`.
    pub fn room(seed: u64) -> Scene {
        let mut rng = StdRng::seed_from_u64(seed);
        let mut b = SceneBuilder::new();
        let (lx, ly, lz, th) = (6.0, 5.0, 3.0, 0.2);
        add_shell(
            &mut b,
            &mut rng,
            [lx, ly, lz],
            th,
            1.0e9,
            PLAIN_END_WALL_ONLY,
        );
        let n = rng.random_range(3..6);
        for _ in 0..n {
            let sx = rng.random_range(0.3..1.0);
            let sy = rng.random_range(0.3..1.0);
            let sz = rng.random_range(0.3..1.5);
            let x = rng.random_range(0.5..lx - 0.5 - sx);
            let y = rng.random_range(0.5..ly - 0.5 - sy);
            let s = rng.random::<u64>();
            b.add_textured_box(Aabb::new([x, y, 0.0], [x + sx, y + sy, sz]), s, false);
        }
        b.set_interior(Aabb::new([0.0; 3], [lx, ly, lz]));
        b.build()
    }

    /// A warehouse, interior `[0, 50] x [0, 30] x [0, 9]` m (z up), enclosed by 0.3 m slabs.
    ///
    /// Walls are split into ~5 m segments with independent textures; about a third of them
    /// (and always the whole `x = 50` end wall) are plain, feature-poor. Four rows of shelving
    /// run along x in `y in [4, 18]` (uprights, four plank levels, random cargo boxes, random
    /// gaps between units); the region `y > 19` is a mostly open area with a few pallets.
    /// Deterministic in `seed`.
    pub fn warehouse(seed: u64) -> Scene {
        let mut rng = StdRng::seed_from_u64(seed);
        let mut b = SceneBuilder::new();
        let (lx, ly, lz) = (50.0, 30.0, 9.0);
        add_shell(&mut b, &mut rng, [lx, ly, lz], 0.3, 5.0, 0.33);
        // Shelving rows.
        for row in 0..4 {
            let y0 = 4.0 + row as f64 * 4.0;
            let depth = 1.0;
            let height = rng.random_range(5.0..6.0);
            let mut x: f64 = 6.0;
            while x < 42.0 {
                let len: f64 = rng.random_range(3.0..4.5);
                if rng.random::<f64>() < 0.15 {
                    x += len; // gap (cross aisle)
                    continue;
                }
                let x1 = (x + len).min(44.0);
                let post = 0.1;
                for &px in &[x, x1 - post] {
                    b.add_textured_box(
                        Aabb::new([px, y0, 0.0], [px + post, y0 + depth, height]),
                        rng.random(),
                        false,
                    );
                }
                for lvl in 0..4 {
                    let z = 0.15 + lvl as f64 * (height - 0.3) / 3.0;
                    b.add_textured_box(
                        Aabb::new([x + post, y0, z], [x1 - post, y0 + depth, z + 0.08]),
                        rng.random(),
                        false,
                    );
                    if lvl == 3 {
                        break;
                    }
                    // Cargo on this level.
                    let mut cx = x + post + rng.random_range(0.05..0.5);
                    while cx < x1 - post - 0.4 {
                        let w: f64 = rng.random_range(0.3..1.2);
                        let w = w.min(x1 - post - cx);
                        if rng.random::<f64>() < 0.7 {
                            let d: f64 = rng.random_range(0.4..depth);
                            let h = rng.random_range(0.2..1.0);
                            b.add_textured_box(
                                Aabb::new(
                                    [cx, y0 + 0.5 * (depth - d), z + 0.08],
                                    [cx + w, y0 + 0.5 * (depth + d), z + 0.08 + h],
                                ),
                                rng.random(),
                                false,
                            );
                        }
                        cx += w + rng.random_range(0.1..0.6);
                    }
                }
                x = x1 + rng.random_range(0.0..0.3);
            }
        }
        // Open area with a few pallets / crates.
        for _ in 0..rng.random_range(4..9) {
            let sx = rng.random_range(0.8..2.0);
            let sy = rng.random_range(0.8..2.0);
            let sz = rng.random_range(0.3..1.8);
            let x = rng.random_range(3.0..lx - 3.0 - sx);
            let y = rng.random_range(21.0..ly - 2.0 - sy);
            b.add_textured_box(
                Aabb::new([x, y, 0.0], [x + sx, y + sy, sz]),
                rng.random(),
                false,
            );
        }
        b.set_interior(Aabb::new([0.0; 3], [lx, ly, lz]));
        b.build()
    }
}

/// A plain-wall probability that makes only the always-plain `x = l[0]` wall plain.
const PLAIN_END_WALL_ONLY: f64 = 1e-300;

/// Floor, ceiling and walls around `[0, l]` with slab thickness `th`; walls are split into
/// segments of about `seg` metres, each plain with probability `plain_p`. The `x = l[0]` wall
/// is always plain when `plain_p > 0`.
fn add_shell(b: &mut SceneBuilder, rng: &mut StdRng, l: [f64; 3], th: f64, seg: f64, plain_p: f64) {
    let [lx, ly, lz] = l;
    b.add_textured_box(
        Aabb::new([-th, -th, -th], [lx + th, ly + th, 0.0]),
        rng.random(),
        false,
    );
    b.add_textured_box(
        Aabb::new([-th, -th, lz], [lx + th, ly + th, lz + th]),
        rng.random(),
        false,
    );
    // Walls: (axis of the normal, plane coordinate of the slab's min, length along the wall).
    let walls = [(1usize, -th, lx), (1, ly, lx), (0, -th, ly), (0, lx, ly)];
    for (wi, &(axis, c, len)) in walls.iter().enumerate() {
        let n = (len / seg).round().max(1.0) as usize;
        let step = len / n as f64;
        for k in 0..n {
            let (a0, a1) = (k as f64 * step, (k + 1) as f64 * step);
            let plain = plain_p > 0.0 && (wi == 3 || rng.random::<f64>() < plain_p);
            let aabb = if axis == 1 {
                Aabb::new([a0, c, 0.0], [a1, c + th, lz])
            } else {
                Aabb::new([c, a0, 0.0], [c + th, a1, lz])
            };
            b.add_textured_box(aabb, rng.random(), plain);
        }
    }
}
