//! A scene of geometries and its acceleration structure, in Embree's three steps: attach
//! geometry, commit, intersect. Triangles attached directly go into one tree; an instance
//! is a committed scene placed by a transform, met by moving the ray into its space, so
//! the objects a renderer repeats (`ObjectInstance`) share one tree. Committed scenes are
//! immutable and `Sync`: every thread traces the same one.

use std::mem::MaybeUninit;
use std::sync::Arc;

use chiaro_math::Matrix4;
use rayon::prelude::*;

use crate::bounds::Bounds;
use crate::build::{build, Tree};
use crate::grid::{Block, Grid, Shape};
use crate::node::{BoxRay, Child, Node, MAX_PRIMITIVES, WIDTH};
use crate::triangle::{Packet, TriangleHit, TriangleRay, LANES};

/// A ray from `org` along `dir` (of any length: `t` counts lengths of `dir`), meeting
/// surfaces between `tnear` and `tfar`, and the instances whose mask shares a bit with
/// its own (Embree's ray masks: one tree serves rays that see different sets of objects,
/// reflections and shadows).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    pub org: [f32; 3],
    pub dir: [f32; 3],
    pub tnear: f32,
    pub tfar: f32,
    pub mask: u32,
}

impl Ray {
    /// A ray meeting everything beyond its origin.
    pub fn new(org: [f32; 3], dir: [f32; 3]) -> Ray {
        Ray {
            org,
            dir,
            tnear: 0.0,
            tfar: f32::INFINITY,
            mask: u32::MAX,
        }
    }
}

/// The nearest surface a ray meets: the distance; on triangles, the barycentrics of the
/// triangle's second and third vertices, on a grid where the hit lies across it (0 to 1
/// along `u` and `v`); the geometry (by the id `attach` gave) and its triangle or grid
/// (by its place in the geometry's list); and the instance it was met through, when it
/// was.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    pub t: f32,
    pub u: f32,
    pub v: f32,
    pub geometry: u32,
    pub primitive: u32,
    pub instance: Option<u32>,
}

/// What a scene holds.
pub enum Geometry {
    /// Triangles by vertex index into `positions`.
    Triangles {
        positions: Vec<[f32; 3]>,
        triangles: Vec<[u32; 3]>,
    },
    /// Grids of quads among `positions` (`Grid`): what a renderer dices, met in a third
    /// of the memory of their triangles.
    Grids {
        positions: Vec<[f32; 3]>,
        grids: Vec<Grid>,
    },
    /// A committed scene placed by `world_from_object` (RenderMan's row-vector matrices),
    /// met by the rays whose mask shares a bit with `mask`.
    Instance {
        of: Arc<Accel>,
        world_from_object: Matrix4,
        mask: u32,
    },
}

/// Geometries waiting for `commit`.
#[derive(Default)]
pub struct Scene {
    geometries: Vec<Geometry>,
}

impl Scene {
    pub fn new() -> Scene {
        Scene::default()
    }

    /// Adds a geometry; the id is its place in the order of attaching.
    pub fn attach(&mut self, g: Geometry) -> u32 {
        self.geometries.push(g);
        (self.geometries.len() - 1) as u32
    }

    /// Builds the tree. Triangles whose vertex indices are out of range, or that are
    /// degenerate to a point, are left out; a grid reaching past its points, or an
    /// instance whose matrix has no inverse, too.
    pub fn commit(self) -> Accel {
        let mut triangles = Vec::new();
        let mut ids = Vec::new();
        let mut blocks = Vec::new();
        let mut shapes = Vec::new();
        let mut instances = Vec::new();
        for (g, geometry) in self.geometries.into_iter().enumerate() {
            match geometry {
                Geometry::Triangles {
                    positions,
                    triangles: tris,
                } => {
                    for (p, t) in tris.iter().enumerate() {
                        let v = t.map(|i| positions.get(i as usize).copied());
                        if let [Some(a), Some(b), Some(c)] = v {
                            triangles.push([a, b, c]);
                            ids.push((g as u32, p as u32));
                        }
                    }
                }
                Geometry::Grids { positions, grids } => {
                    // Cut side by side and numbered in order after: the commit lies on
                    // the frame's way to its first bucket.
                    let cut: Vec<Option<Vec<Block>>> = grids
                        .par_iter()
                        .map(|grid| Block::of(&positions, *grid, 0))
                        .collect();
                    for (index, (grid, more)) in grids.into_iter().zip(cut).enumerate() {
                        if let Some(mut more) = more {
                            let number = shapes.len() as u32;
                            more.iter_mut().for_each(|b| b.grid = number);
                            blocks.extend(more);
                            shapes.push(Shape {
                                geometry: g as u32,
                                index: index as u32,
                                nu: grid.nu,
                                nv: grid.nv,
                            });
                        }
                    }
                }
                Geometry::Instance {
                    of,
                    world_from_object,
                    mask,
                } => {
                    if let Some(object_from_world) = world_from_object.inverse() {
                        instances.push(Instance {
                            bounds: transform_bounds(&world_from_object, of.bounds()),
                            of,
                            object_from_world: affine(&object_from_world),
                            geometry: g as u32,
                            mask,
                        });
                    }
                }
            }
        }
        let alone = triangles.is_empty() && blocks.is_empty() && instances.len() == 1;
        Accel {
            triangles: Triangles::new(&triangles, &ids),
            blocks: Blocks::new(blocks, shapes),
            instances: Instances::new(instances),
            alone,
        }
    }
}

/// The triangles attached directly: their tree, whose leaves are runs of packets.
struct Triangles {
    tree: Tree,
    packets: Vec<Tagged>,
}

/// A packet with the geometry and triangle ids of its lanes (`u32::MAX` for an unused
/// lane), right after the packet's last vertex coordinates: the ids of the nearest hit
/// are read from memory beside what the test has just read, where a list of their own
/// cost a cache miss a ray (a tenth of the walk).
#[derive(Clone, Debug)]
#[repr(C, align(64))]
struct Tagged {
    packet: Packet,
    ids: [(u32, u32); LANES],
}

impl Triangles {
    fn new(triangles: &[[[f32; 3]; 3]], ids: &[(u32, u32)]) -> Triangles {
        let mut boxes: Vec<Bounds> = triangles.iter().map(|t| Bounds::of_points(t)).collect();
        boxes.truncate(MAX_PRIMITIVES / LANES);
        let mut tree = build(&boxes, LANES);
        let mut packets = Vec::with_capacity(tree.order.len() / 3 + 1);
        let order = std::mem::take(&mut tree.order);
        for node in &mut tree.nodes {
            node.map_leaves(|start, count| {
                let first = packets.len() as u32;
                let run = &order[start as usize..(start + count) as usize];
                for eight in run.chunks(LANES) {
                    let mut t = Tagged {
                        packet: Packet::EMPTY,
                        ids: [(u32::MAX, u32::MAX); LANES],
                    };
                    for (lane, &i) in eight.iter().enumerate() {
                        t.packet.set(lane, &triangles[i as usize]);
                        t.ids[lane] = ids[i as usize];
                    }
                    packets.push(t);
                }
                (first, packets.len() as u32 - first)
            });
        }
        Triangles { tree, packets }
    }
}

/// The grids' blocks: their tree, whose leaves are runs of blocks in the tree's order, and
/// the grids.
struct Blocks {
    tree: Tree,
    list: Vec<Block>,
    shapes: Vec<Shape>,
}

impl Blocks {
    fn new(mut list: Vec<Block>, shapes: Vec<Shape>) -> Blocks {
        let mut boxes: Vec<Bounds> = list.par_iter().map(Block::bounds).collect();
        boxes.truncate(MAX_PRIMITIVES);
        list.truncate(MAX_PRIMITIVES);
        let tree = build(&boxes, 1);
        // In the tree's order, so a leaf's blocks lie side by side.
        let list = tree
            .order
            .par_iter()
            .map(|&i| list[i as usize].clone())
            .collect();
        Blocks { tree, list, shapes }
    }
}

/// The instances: their tree, whose leaves are runs of its order.
struct Instances {
    tree: Tree,
    list: Vec<Instance>,
}

impl Instances {
    fn new(list: Vec<Instance>) -> Instances {
        let mut boxes: Vec<Bounds> = list.iter().map(|i| i.bounds).collect();
        boxes.truncate(MAX_PRIMITIVES);
        Instances {
            tree: build(&boxes, 1),
            list,
        }
    }
}

struct Instance {
    of: Arc<Accel>,
    bounds: Bounds,
    /// Rows of the 3×4 affine map `p ↦ p M` (row-vector, as RenderMan's matrices).
    object_from_world: [[f32; 3]; 4],
    geometry: u32,
    mask: u32,
}

impl Instance {
    /// The ray in the instance's space, meeting what lies nearer than `tfar`: its
    /// direction is moved unnormalised, so distances along it are the same there.
    fn local(&self, ray: &Ray, tfar: f32) -> Ray {
        let m = &self.object_from_world;
        Ray {
            org: apply(m, ray.org, true),
            dir: apply(m, ray.dir, false),
            tnear: ray.tnear,
            tfar,
            mask: ray.mask,
        }
    }
}

/// A committed scene: trace rays through it from any thread.
pub struct Accel {
    triangles: Triangles,
    blocks: Blocks,
    instances: Instances,
    /// Whether the scene is one instance and nothing else: a ray, moved into its space,
    /// goes straight into its tree, as it would after walking this one's root and leaf (a
    /// tenth of the walk of `rays_hd`'s rays, a scene of one ray mask).
    alone: bool,
}

/// Traversal's stack entries kept in place (`Stack`).
const STACK: usize = 64;

/// A hit in the triangles' or the blocks' own tree: the packet or block and the lane stand
/// for the ids, looked up once the nearest is known.
#[derive(Clone, Copy)]
struct LeafHit {
    h: TriangleHit,
    item: u32,
    lane: u32,
}

impl Accel {
    /// The box around everything in the scene.
    pub fn bounds(&self) -> Bounds {
        let t = &self.triangles.tree.bounds;
        t.union(self.blocks.tree.bounds)
            .union(self.instances.tree.bounds)
    }

    /// The nearest hit along the ray, if any.
    pub fn intersect(&self, ray: &Ray) -> Option<Hit> {
        self.traverse(ray, false)
    }

    /// Whether anything lies on the ray between `tnear` and `tfar` (a shadow ray): the
    /// first hit found ends the search.
    pub fn occluded(&self, ray: &Ray) -> bool {
        self.traverse(ray, true).is_some()
    }

    /// The walk compiled for AVX2 and FMA where the processor has them (`cpu::avx2`):
    /// eight boxes a node in one vector, where the baseline takes two. On the benchmark's
    /// height field, half as many more coherent rays a second, a tenth more incoherent; the
    /// same hits.
    fn traverse(&self, ray: &Ray, any: bool) -> Option<Hit> {
        if self.alone {
            let inst = &self.instances.list[0];
            if inst.mask & ray.mask == 0 {
                return None;
            }
            return inst
                .of
                .traverse(&inst.local(ray, ray.tfar), any)
                .map(|h| Hit {
                    instance: Some(inst.geometry),
                    ..h
                });
        }
        #[cfg(target_arch = "x86_64")]
        if chiaro_math::cpu::avx2() {
            // SAFETY: the processor has the features `traverse_avx2` is compiled for.
            return unsafe { self.traverse_avx2(ray, any) };
        }
        self.traverse_plain(ray, any)
    }

    /// The walk for processors without AVX2, a function of its own: inlined, its frame
    /// and saved registers made every `traverse` (twice a ray through a lone instance) pay
    /// for it.
    #[inline(never)]
    fn traverse_plain(&self, ray: &Ray, any: bool) -> Option<Hit> {
        self.walk_all::<false>(ray, any)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn traverse_avx2(&self, ray: &Ray, any: bool) -> Option<Hit> {
        self.walk_all::<true>(ray, any)
    }

    /// The triangles' tree, the blocks' and the instances' beyond what those found; with
    /// `any`, the first hit found. `WIDE` only tells the two compiled copies apart.
    #[inline(always)]
    fn walk_all<const WIDE: bool>(&self, ray: &Ray, any: bool) -> Option<Hit> {
        let mut tfar = ray.tfar;
        let boxes = BoxRay::new(ray.org, ray.dir, ray.tnear);
        let tris = TriangleRay::new(ray.org, ray.dir);
        let t = &self.triangles;
        let mut near = None;
        if !t.packets.is_empty() {
            near = walk::<WIDE, _>(&t.tree, &boxes, &mut tfar, any, |p, reach| {
                let packet = &t.packets[p as usize].packet;
                let (lane, h) = tris.hit_packet::<WIDE>(packet, ray.tnear, reach)?;
                Some(LeafHit {
                    h,
                    item: p,
                    lane: lane as u32,
                })
            })
            .map(|l| {
                let (geometry, primitive) = t.packets[l.item as usize].ids[l.lane as usize];
                Hit {
                    t: l.h.t,
                    u: l.h.u,
                    v: l.h.v,
                    geometry,
                    primitive,
                    instance: None,
                }
            });
        }
        if any && near.is_some() {
            return near;
        }
        let b = &self.blocks;
        if !b.list.is_empty() {
            let met = walk::<WIDE, _>(&b.tree, &boxes, &mut tfar, any, |i, reach| {
                let (lane, h) = b.list[i as usize].hit::<WIDE>(&tris, ray.tnear, reach)?;
                Some(LeafHit {
                    h,
                    item: i,
                    lane: lane as u32,
                })
            });
            if let Some(l) = met {
                let block = &b.list[l.item as usize];
                let shape = &b.shapes[block.grid as usize];
                let (u, v) = block.across(shape, l.lane as usize, &l.h);
                near = Some(Hit {
                    t: l.h.t,
                    u,
                    v,
                    geometry: shape.geometry,
                    primitive: shape.index,
                    instance: None,
                });
                if any {
                    return near;
                }
            }
        }
        if self.instances.list.is_empty() {
            return near;
        }
        let list = &self.instances.list;
        let order = &self.instances.tree.order;
        let beyond = walk::<WIDE, _>(&self.instances.tree, &boxes, &mut tfar, any, |i, reach| {
            let inst = &list[order[i as usize] as usize];
            if inst.mask & ray.mask == 0 {
                return None;
            }
            inst.of.traverse(&inst.local(ray, reach), any).map(|h| Hit {
                instance: Some(inst.geometry),
                ..h
            })
        });
        beyond.or(near)
    }
}

/// What a leaf's item gives: a hit at some distance.
trait Distance: Copy {
    fn t(&self) -> f32;
}

impl Distance for LeafHit {
    fn t(&self) -> f32 {
        self.h.t
    }
}

impl Distance for Hit {
    fn t(&self) -> f32 {
        self.t
    }
}

/// Walks a tree nearest child first; `leaf(item, tfar)` gives the hit of one item of a leaf
/// nearer than `tfar`, and each hit narrows `tfar`. Returns the nearest hit, or with `any`
/// the first found.
///
/// As Embree walks: a node's children met are found as bits of a mask, and the nearest is
/// visited next without going through the stack; a ray mostly meets one or two children
/// of a node, so most nodes push nothing or one entry. The word of the child visited next
/// is all the loop carries (an `Option` of it went through memory between nodes).
#[inline(always)]
fn walk<const WIDE: bool, H: Distance>(
    tree: &Tree,
    boxes: &BoxRay,
    tfar: &mut f32,
    any: bool,
    mut leaf: impl FnMut(u32, f32) -> Option<H>,
) -> Option<H> {
    let mut best = None;
    let mut entries = MaybeUninit::uninit();
    let mut stack = Stack::new(&mut entries);
    // The root is node 0.
    let mut word = 0u32;
    loop {
        match Child::decode(word) {
            Child::Leaf { start, count } => {
                for item in start..start + count {
                    if let Some(hit) = leaf(item, *tfar) {
                        *tfar = hit.t();
                        best = Some(hit);
                        if any {
                            return best;
                        }
                    }
                }
            }
            Child::Node(n) => {
                let node = &tree.nodes[n as usize];
                let (enter, mut mask) = boxes.enter_for::<WIDE>(node, *tfar);
                if mask != 0 {
                    let first = mask.trailing_zeros() as usize;
                    mask &= mask - 1;
                    if mask == 0 {
                        word = node.child[first];
                        continue;
                    }
                    let second = mask.trailing_zeros() as usize;
                    mask &= mask - 1;
                    let (near, far) = if enter[second] <= enter[first] {
                        (second, first)
                    } else {
                        (first, second)
                    };
                    if mask == 0 {
                        stack.push((node.child[far], enter[far]));
                        word = node.child[near];
                        continue;
                    }
                    word = nearest_last(node, &enter, [far, near], mask, &mut stack);
                    continue;
                }
            }
        }
        // Nothing nearer below this child: on with the nearest entry still ahead of `tfar`.
        match stack.pop(*tfar) {
            Some(next) => word = next,
            None => return best,
        }
    }
}

/// Three or more children met: all but the nearest go on the stack farthest first, so the
/// nearer come off it first; returns the nearest's word. `two` are the first two met,
/// farther first; `mask` the others.
#[inline(always)]
fn nearest_last(
    node: &Node,
    enter: &[f32; WIDTH],
    two: [usize; 2],
    mut mask: u32,
    stack: &mut Stack<'_>,
) -> u32 {
    let mut met: [(u32, f32); WIDTH] = [(0, 0.0); WIDTH];
    met[0] = (node.child[two[0]], enter[two[0]]);
    met[1] = (node.child[two[1]], enter[two[1]]);
    let mut count = 2;
    while mask != 0 {
        let i = mask.trailing_zeros() as usize;
        mask &= mask - 1;
        let t = enter[i];
        let mut at = count;
        while at > 0 && met[at - 1].1 < t {
            met[at] = met[at - 1];
            at -= 1;
        }
        met[at] = (node.child[i], t);
        count += 1;
    }
    for &entry in &met[..count - 1] {
        stack.push(entry);
    }
    met[count - 1].0
}

/// Child words put aside by the walk and the distance their box is entered at: `STACK` in
/// place, a deeper walk (a tree far from balanced) going on in a `Vec`. The entries start
/// unwritten, and apart from the rest: beside the count, the compiler zeroed them with it,
/// a `memset` call a walk (a twentieth of a coherent ray's instructions).
struct Stack<'a> {
    entries: &'a mut MaybeUninit<[(u32, f32); STACK]>,
    top: usize,
    deeper: Vec<(u32, f32)>,
}

impl<'a> Stack<'a> {
    #[inline(always)]
    fn new(entries: &'a mut MaybeUninit<[(u32, f32); STACK]>) -> Stack<'a> {
        Stack {
            entries,
            top: 0,
            deeper: Vec::new(),
        }
    }

    #[inline(always)]
    fn push(&mut self, entry: (u32, f32)) {
        if self.top == STACK {
            // The full array's entries are nearer than any pushed later but popped after:
            // spilled, they keep the order the walk wants.
            // SAFETY: the entries below `top` (all of them) were written by `push`.
            self.deeper
                .extend_from_slice(unsafe { self.entries.assume_init_ref() });
            self.top = 0;
        }
        // SAFETY: `top` is below `STACK` here.
        unsafe {
            self.entries
                .as_mut_ptr()
                .cast::<(u32, f32)>()
                .add(self.top)
                .write(entry)
        };
        self.top += 1;
    }

    /// The last word pushed whose box is entered no farther than `tfar` (those beyond are
    /// dropped), if any.
    #[inline(always)]
    fn pop(&mut self, tfar: f32) -> Option<u32> {
        loop {
            let (word, t) = if self.top > 0 {
                self.top -= 1;
                // SAFETY: `top` is below `STACK`, and the entries below it were written by
                // `push`.
                unsafe {
                    self.entries
                        .as_ptr()
                        .cast::<(u32, f32)>()
                        .add(self.top)
                        .read()
                }
            } else {
                self.deeper.pop()?
            };
            if t <= tfar {
                return Some(word);
            }
        }
    }
}

/// `p M` for a point (`w` 1) or a direction (`w` 0).
fn apply(m: &[[f32; 3]; 4], p: [f32; 3], point: bool) -> [f32; 3] {
    std::array::from_fn(|j| {
        let r = p[0] * m[0][j] + p[1] * m[1][j] + p[2] * m[2][j];
        if point {
            r + m[3][j]
        } else {
            r
        }
    })
}

fn affine(m: &Matrix4) -> [[f32; 3]; 4] {
    std::array::from_fn(|i| std::array::from_fn(|j| m.m[i][j] as f32))
}

/// The box around a box's eight corners moved by `m`.
fn transform_bounds(m: &Matrix4, b: Bounds) -> Bounds {
    if b.is_empty() {
        return b;
    }
    let a = affine(m);
    (0..8).fold(Bounds::EMPTY, |out, c| {
        let p = std::array::from_fn(|k| if c >> k & 1 == 0 { b.min[k] } else { b.max[k] });
        out.with_point(apply(&a, p, true))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Grid;

    /// A small deterministic generator.
    struct Numbers(u64);

    impl Numbers {
        fn next(&mut self) -> f32 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 40) as f32 / (1u64 << 24) as f32
        }

        fn point(&mut self, scale: f32) -> [f32; 3] {
            std::array::from_fn(|_| (self.next() * 2.0 - 1.0) * scale)
        }
    }

    fn soup(g: &mut Numbers, n: usize) -> (Vec<[f32; 3]>, Vec<[u32; 3]>) {
        let mut positions = Vec::new();
        let mut triangles = Vec::new();
        for i in 0..n as u32 {
            let c = g.point(4.0);
            for _ in 0..3 {
                let d = g.point(0.4);
                positions.push([c[0] + d[0], c[1] + d[1], c[2] + d[2]]);
            }
            triangles.push([3 * i, 3 * i + 1, 3 * i + 2]);
        }
        (positions, triangles)
    }

    /// A scene of these triangles and nothing else, committed.
    fn triangles_only(positions: &[[f32; 3]], triangles: &[[u32; 3]]) -> Accel {
        let mut scene = Scene::new();
        scene.attach(Geometry::Triangles {
            positions: positions.to_vec(),
            triangles: triangles.to_vec(),
        });
        scene.commit()
    }

    /// The nearest hit by testing every triangle.
    fn brute(positions: &[[f32; 3]], triangles: &[[u32; 3]], ray: &Ray) -> Option<(f32, u32)> {
        let r = TriangleRay::new(ray.org, ray.dir);
        let mut best: Option<(f32, u32)> = None;
        for (i, t) in triangles.iter().enumerate() {
            let tri = t.map(|k| positions[k as usize]);
            let tfar = best.map_or(ray.tfar, |b| b.0);
            if let Some(h) = r.hit(&tri, ray.tnear, tfar) {
                best = Some((h.t, i as u32));
            }
        }
        best
    }

    /// A triangle as `Grid` numbers it, with its grid, quad and grid size.
    type Placed = ([u32; 3], (u32, u32, u32, u32));

    /// Two crumpled grids, of odd and even sizes, among one list of points, and their
    /// triangles.
    fn crumpled(g: &mut Numbers) -> (Vec<[f32; 3]>, Vec<Grid>, Vec<Placed>) {
        let mut positions = Vec::new();
        let mut grids = Vec::new();
        let mut triangles = Vec::new();
        for (index, (nu, nv)) in [(7u32, 5u32), (4, 6)].into_iter().enumerate() {
            let first = positions.len() as u32;
            for j in 0..=nv {
                for i in 0..=nu {
                    let d = g.point(0.3);
                    positions.push([i as f32 + d[0], j as f32 + d[1], d[2] + 2.0 * index as f32]);
                }
            }
            for j in 0..nv {
                for i in 0..nu {
                    let k = first + j * (nu + 1) + i;
                    let place = (index as u32, j * nu + i, nu, nv);
                    triangles.push(([k, k + 1, k + nu + 2], place));
                    triangles.push(([k, k + nu + 2, k + nu + 1], place));
                }
            }
            grids.push(Grid { first, nu, nv });
        }
        (positions, grids, triangles)
    }

    #[test]
    fn a_grid_is_met_where_its_triangles_are() {
        let mut g = Numbers(0x51ED_2701);
        let (positions, grids, triangles) = crumpled(&mut g);
        let mut scene = Scene::new();
        scene.attach(Geometry::Triangles {
            positions: Vec::new(),
            triangles: Vec::new(),
        });
        scene.attach(Geometry::Grids {
            positions: positions.clone(),
            grids,
        });
        let accel = scene.commit();
        let only: Vec<[u32; 3]> = triangles.iter().map(|t| t.0).collect();
        let mut hits = 0;
        for _ in 0..3000 {
            let o = g.point(1.0);
            let ray = Ray::new(
                [o[0] * 4.0 + 3.5, o[1] * 3.0 + 3.0, 8.0],
                [g.point(0.3)[0], g.point(0.3)[1], -1.0],
            );
            let want = brute(&positions, &only, &ray);
            let got = accel.intersect(&ray);
            assert_eq!(accel.occluded(&ray), want.is_some());
            let (Some(h), Some((t, tri))) = (got, want) else {
                assert_eq!(got.is_some(), want.is_some());
                continue;
            };
            hits += 1;
            let ([a, b, c], (grid, cell, nu, nv)) = triangles[tri as usize];
            assert_eq!((h.t, h.geometry, h.primitive), (t, 1, grid));
            // The grid's (u, v) is the hit point's place: `(s, t)` across its quad, whose
            // first triangle's corners are (0, 0), (1, 0), (1, 1), the second's (0, 0),
            // (1, 1), (0, 1); there it is where the ray is at `t`.
            let s = h.u * nu as f32 - (cell % nu) as f32;
            let r = h.v * nv as f32 - (cell / nu) as f32;
            let [a, b, c] = [a, b, c].map(|i| positions[i as usize]);
            let p: [f32; 3] = std::array::from_fn(|k| {
                if tri % 2 == 0 {
                    a[k] + s * (b[k] - a[k]) + r * (c[k] - b[k])
                } else {
                    a[k] + r * (c[k] - a[k]) + s * (b[k] - c[k])
                }
            });
            let at: [f32; 3] = std::array::from_fn(|k| ray.org[k] + t * ray.dir[k]);
            for k in 0..3 {
                assert!((p[k] - at[k]).abs() < 1e-3, "{p:?} {at:?}");
            }
        }
        assert!(hits > 1000, "{hits}");
    }

    #[test]
    fn the_nearest_hit_is_the_one_testing_every_triangle_finds() {
        let mut g = Numbers(0x2545_F491_4F6C_DD1D);
        let (positions, triangles) = soup(&mut g, 2000);
        let mut scene = Scene::new();
        let id = scene.attach(Geometry::Triangles {
            positions: positions.clone(),
            triangles: triangles.clone(),
        });
        let accel = scene.commit();
        let mut hits = 0;
        for _ in 0..2000 {
            let ray = Ray::new(g.point(6.0), g.point(1.0));
            let want = brute(&positions, &triangles, &ray);
            let got = accel.intersect(&ray);
            assert_eq!(got.map(|h| (h.t, h.primitive)), want);
            assert_eq!(accel.occluded(&ray), want.is_some());
            if let Some(h) = got {
                assert_eq!((h.geometry, h.instance), (id, None));
                hits += 1;
            }
        }
        assert!(hits > 200, "a test that sees few hits tests little: {hits}");
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn both_compiled_walks_find_the_same_hits() {
        if !chiaro_math::cpu::avx2() {
            return;
        }
        let mut g = Numbers(0x9E37_79B9_7F4A_7C15);
        let (positions, triangles) = soup(&mut g, 3000);
        let mut scene = Scene::new();
        scene.attach(Geometry::Triangles {
            positions,
            triangles,
        });
        let accel = scene.commit();
        for _ in 0..3000 {
            let ray = Ray::new(g.point(6.0), g.point(1.0));
            for any in [false, true] {
                // SAFETY: `avx2()` found the features.
                let wide = unsafe { accel.traverse_avx2(&ray, any) };
                assert_eq!(wide, accel.walk_all::<false>(&ray, any));
            }
        }
    }

    #[test]
    fn an_instance_in_place_is_hit_as_its_triangles_are() {
        let mut g = Numbers(7);
        let (positions, triangles) = soup(&mut g, 500);
        let mut world = Scene::new();
        let id = world.attach(Geometry::Instance {
            of: Arc::new(triangles_only(&positions, &triangles)),
            world_from_object: Matrix4::IDENTITY,
            mask: 1,
        });
        let accel = world.commit();
        for _ in 0..500 {
            let ray = Ray::new(g.point(6.0), g.point(1.0));
            let want = brute(&positions, &triangles, &ray);
            let got = accel.intersect(&ray);
            assert_eq!(got.map(|h| (h.t, h.primitive)), want);
            assert!(got.is_none_or(|h| h.instance == Some(id)));
            assert_eq!(accel.occluded(&ray), want.is_some());
        }
    }

    #[test]
    fn a_shadow_ray_stops_short_of_what_lies_beyond_tfar() {
        let mut scene = Scene::new();
        scene.attach(Geometry::Triangles {
            positions: vec![[-1.0, -1.0, 5.0], [1.0, -1.0, 5.0], [0.0, 1.0, 5.0]],
            triangles: vec![[0, 1, 2]],
        });
        let accel = scene.commit();
        let mut ray = Ray::new([0.0, 0.0, 0.0], [0.0, 0.0, 1.0]);
        assert!(accel.occluded(&ray));
        ray.tfar = 4.9;
        assert!(!accel.occluded(&ray));
        assert!(accel.intersect(&ray).is_none());
    }

    #[test]
    fn an_instance_is_hit_where_its_transform_puts_it() {
        let mut g = Numbers(99);
        let (positions, triangles) = soup(&mut g, 300);
        let object = Arc::new(triangles_only(&positions, &triangles));
        let m = Matrix4::scale(2.0, 2.0, 2.0) * Matrix4::translate(10.0, 0.0, 0.0);
        let moved: Vec<[f32; 3]> = positions
            .iter()
            .map(|p| {
                let q = m.transform_point(chiaro_math::Point3::new(p[0], p[1], p[2]));
                [q.x, q.y, q.z]
            })
            .collect();
        // Alone in its scene (the ray goes straight into its tree) and beside another.
        for alone in [true, false] {
            let mut world = Scene::new();
            let a = world.attach(Geometry::Instance {
                of: Arc::clone(&object),
                world_from_object: m,
                mask: 1,
            });
            if !alone {
                world.attach(Geometry::Instance {
                    of: Arc::clone(&object),
                    world_from_object: Matrix4::translate(-30.0, 0.0, 0.0),
                    mask: 1,
                });
            }
            let accel = world.commit();
            assert_eq!(accel.alone, alone);
            aimed_at_moved(&mut g, &accel, (&moved, &triangles), a);
        }
    }

    /// Rays from around the moved triangles towards points inside their box meet what a
    /// test of every triangle meets, through instance `a`.
    fn aimed_at_moved(
        g: &mut Numbers,
        accel: &Accel,
        (moved, triangles): (&[[f32; 3]], &[[u32; 3]]),
        a: u32,
    ) {
        let mut hits = 0;
        for _ in 0..1000 {
            // From around the moved object towards a point inside its box.
            let (o, aim) = (g.point(12.0), g.point(8.0));
            let ray = Ray::new(
                [o[0] + 10.0, o[1], o[2]],
                [aim[0] - o[0], aim[1] - o[1], aim[2] - o[2]],
            );
            let want = brute(moved, triangles, &ray);
            let got = accel.intersect(&ray);
            match (got, want) {
                (Some(h), Some((t, p))) => {
                    assert!((h.t - t).abs() <= 1e-4 * t.max(1.0), "{} vs {t}", h.t);
                    assert_eq!((h.primitive, h.instance), (p, Some(a)));
                    hits += 1;
                }
                (None, None) => {}
                other => panic!("{other:?}"),
            }
        }
        assert!(hits > 50, "{hits}");
    }

    #[test]
    fn a_ray_passes_the_instances_its_mask_does_not_name() {
        let mut object = Scene::new();
        object.attach(Geometry::Triangles {
            positions: vec![[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [0.0, 1.0, 0.0]],
            triangles: vec![[0, 1, 2]],
        });
        let object = Arc::new(object.commit());
        let mut world = Scene::new();
        for (z, mask) in [(2.0, 0b01), (4.0, 0b10)] {
            world.attach(Geometry::Instance {
                of: Arc::clone(&object),
                world_from_object: Matrix4::translate(0.0, 0.0, z),
                mask,
            });
        }
        let accel = world.commit();
        let along = |mask| Ray {
            mask,
            ..Ray::new([0.0, 0.0, 0.0], [0.0, 0.0, 1.0])
        };
        let t = |mask| accel.intersect(&along(mask)).map(|h| (h.t, h.instance));
        assert_eq!(t(0b11), Some((2.0, Some(0))));
        assert_eq!(t(0b10), Some((4.0, Some(1))));
        assert_eq!(t(0b100), None);
        assert!(!accel.occluded(&along(0b100)));
    }

    #[test]
    fn a_walk_deeper_than_its_stack_still_visits_every_leaf() {
        // A chain of nodes each holding the next and `WIDTH - 1` one-item leaves farther
        // along the ray: the leaves wait while the walk goes down, and outgrow the fixed
        // stack many times over.
        let depth = 3 * STACK;
        let unit = Bounds::of_points(&[[-1.0; 3], [1.0; 3]]);
        let farther = Bounds::of_points(&[[-1.0, -1.0, 3.0], [1.0, 1.0, 4.0]]);
        let mut nodes = Vec::new();
        let mut item = 0;
        for n in 0..depth as u32 {
            let mut node = Node::EMPTY;
            node.set(0, unit, Child::Node(n + 1));
            for slot in 1..WIDTH {
                node.set(
                    slot,
                    farther,
                    Child::Leaf {
                        start: item,
                        count: 1,
                    },
                );
                item += 1;
            }
            nodes.push(node);
        }
        let mut last = Node::EMPTY;
        last.set(
            0,
            unit,
            Child::Leaf {
                start: item,
                count: 1,
            },
        );
        nodes.push(last);
        let tree = Tree {
            nodes,
            order: Vec::new(),
            bounds: unit,
        };
        let boxes = BoxRay::new([0.0, 0.0, -5.0], [0.0, 0.0, 1.0], 0.0);
        let mut seen = vec![0; item as usize + 1];
        let mut tfar = f32::INFINITY;
        let none: Option<Hit> = walk::<false, _>(&tree, &boxes, &mut tfar, false, |i, _| {
            seen[i as usize] += 1;
            None
        });
        assert!(none.is_none());
        assert!(seen.iter().all(|&n| n == 1), "{seen:?}");
    }

    #[test]
    fn bad_indices_and_empty_scenes_give_no_hits() {
        let mut scene = Scene::new();
        scene.attach(Geometry::Triangles {
            positions: vec![[0.0; 3], [1.0, 0.0, 0.0]],
            triangles: vec![[0, 1, 7]],
        });
        let accel = scene.commit();
        assert!(accel
            .intersect(&Ray::new([0.2, 0.0, 1.0], [0.0, 0.0, -1.0]))
            .is_none());
        let empty = Scene::new().commit();
        assert!(empty
            .intersect(&Ray::new([0.0; 3], [0.0, 0.0, 1.0]))
            .is_none());
        assert!(!empty.occluded(&Ray::new([0.0; 3], [0.0, 0.0, 1.0])));
    }
}
