//! What rays meet: every primitive visible to rays or casting shadows, diced and displaced
//! as the hider dices it, in a `chiaro-bvh` tree (built in world space, `tree_space`) with the others the same
//! rays meet (one tree for each ray mask, each under an instance in the frame's tree),
//! built before the first bucket and kept for the frame. Each diced grid is remembered
//! with its piece, so a hit is known by the primitive's own parameters and shaded as a
//! tiny grid around them (`trace`).
//!
//! Rays see the parts of a primitive the camera does not (behind it, beside it): a piece is
//! diced at the rate its size and distance from the camera would give it on screen if the
//! camera turned to face it, `ShadingRate` pixels a micropolygon.

mod camera;
mod captured;
mod cone;
mod diffuse;
mod gather;
mod hemisphere;
mod indirect;
pub(crate) mod photons;
mod records;
pub(crate) mod sets;
pub(crate) mod sky;
mod trace;
mod uniform;
mod volumes;

pub(crate) use camera::Eye;
pub(crate) use cone::frame_around;
pub(crate) use indirect::Asked;
pub(crate) use sets::TraceSets;
pub(crate) use trace::Tracer;

use std::sync::atomic::AtomicUsize;
use std::sync::Arc;

use chiaro_bvh::{Accel, Geometry, Grid, Scene};
use chiaro_geom::Piece;
use chiaro_math::{Matrix4, Point3};
use chiaro_vm::Report;
use rayon::prelude::*;

use crate::camera::Camera;
use crate::reyes::{Hider, Primitive};
use crate::solids::Solids;

/// The most micropolygons along either direction of one primitive's piece for rays: a
/// floor running under the camera is diced finely where it is near, and this keeps its
/// nearest part from asking for millions.
const MOST: usize = 1024;

/// How many times coarser than the camera's micropolygons those rays meet are, along each
/// direction. A ray's hit is shaded on the true surface at the hit's parameters, at the
/// camera's rate (`RayGrid::step`), so the triangles only need to be where the surface is:
/// a sphere 200 pixels across is still diced 80 times around (its facets within a
/// thousandth of its radius), and 49 such mirror spheres dice to a sixty-fourth of the
/// triangles, which the tree is built and walked over faster.
const COARSER: usize = 8;

/// The most, in pixels where a piece is nearest the camera, that the facets rays meet may
/// stray from the surface they stand for (see `flat_enough`).
const FLATNESS: f32 = 0.25;

/// The most, for its length, that a facet's edge may stray from the surface whatever the
/// camera sees of it: a circle's arc of 18°, some twenty facets round (see `flat_enough`).
const SHAPE: f32 = 0.04;

/// The fewest facets along a direction at which the straying for their length is
/// measured: below, a closed curve's chord can vanish (a sphere's two facets meet at both
/// ends).
const SHAPE_FROM: usize = 4;

/// A grid rays meet: the piece it was diced from, its micropolygons across `u` and `v`,
/// and the parameter steps of a micropolygon at the camera's rate, the size of the grid a
/// hit on it is shaded on.
struct RayGrid {
    piece: Piece,
    nu: usize,
    nv: usize,
    step: (f32, f32),
}

/// A primitive as rays see it: its grids, by their places in its geometry in the tree.
struct RayObject {
    prim: usize,
    grids: Vec<RayGrid>,
}

/// A primitive's grids with their points in the trees' space, by the primitive's place.
type Gridded = (usize, Vec<(RayGrid, Vec<[f32; 3]>)>);

/// One piece's grids with their points in the trees' space, by its primitive's place, and what
/// its displacement shader reported and printed.
type Diced = (usize, Vec<(RayGrid, Vec<[f32; 3]>)>, Report, String);

/// A part of a piece diced and displaced as rays see it: small enough for a grid, its
/// micropolygons across `u` and `v`, and its camera-space points and oriented geometric
/// normals (3 planes each).
pub(crate) struct Part {
    pub piece: Piece,
    pub nu: usize,
    pub nv: usize,
    pub p: Vec<f32>,
    pub ng: Vec<f32>,
}

/// How finely a piece is diced for rays: `coarser` times coarser than the camera's rate
/// along each direction, but at least `least` micropolygons along each.
#[derive(Clone, Copy)]
pub(crate) struct Fineness {
    pub coarser: usize,
    pub least: usize,
}

/// What rays meet: see `COARSER`.
const FOR_RAYS: Fineness = Fineness {
    coarser: COARSER,
    least: 1,
};

/// A primitive's piece diced and displaced for rays in parts that fit `grid_size`, and
/// the parameter steps of a micropolygon at the camera's rate.
pub(crate) fn parts(
    prim: &Primitive<'_>,
    whole: &Piece,
    (hider, fineness): (&Hider<'_>, Fineness),
    grid_size: usize,
    frame: &mut dyn chiaro_vm::RendererServices,
    report: &mut Report,
) -> (Vec<Part>, (f32, f32)) {
    let m = &prim.object_to_camera;
    let (cu, cv, pixels) = rate(whole, m, hider.camera, prim.attributes.shading_rate);
    let step = (
        (whole.u[1] - whole.u[0]) / cu as f32,
        (whole.v[1] - whole.v[0]) / cv as f32,
    );
    let coarse = |c: usize, by: usize| c.div_ceil(by).max(fineness.least).clamp(1, MOST);
    // With `Attribute "trace" "displacements" 0`, rays meet the surface as modelled.
    let modelled;
    let prim = if prim.attributes.rays.displacements {
        prim
    } else {
        modelled = Primitive {
            displacement: None,
            ..*prim
        };
        &modelled
    };
    let displaced = prim.moves();
    let counts = if displaced {
        (coarse(cu, 1), coarse(cv, 1))
    } else if affine(whole) {
        (fineness.least, fineness.least)
    } else {
        let start = (coarse(cu, fineness.coarser), coarse(cv, fineness.coarser));
        flat_enough(whole, m, pixels, start, (coarse(cu, 1), coarse(cv, 1)))
    };
    let parts = fit(whole.clone(), counts, grid_size)
        .into_iter()
        .map(|(piece, nu, nv)| {
            let d = piece.dice(nu + 1, nv + 1);
            let (p, ng) = hider.displaced(prim, &d, frame, report);
            d.recycle();
            Part {
                piece,
                nu,
                nv,
                p,
                ng,
            }
        })
        .collect();
    (parts, step)
}

/// Whether a piece is a parallelogram (a bilinear patch whose corners pair off): its
/// points are an affine map of its parameters, so two triangles are all of it and a hit's
/// parameters on them are exact. A floor under the camera took 32 000 where it needs two.
fn affine(piece: &Piece) -> bool {
    let chiaro_geom::Surface::Bilinear {
        corners: [a, b, c, d],
    } = *piece.surface
    else {
        return false;
    };
    let twist = (a - b) + (d - c);
    let size = (b - a).length() + (c - a).length();
    twist.length() <= 1e-6 * size
}

/// The frame's geometry as rays see it: an instance of each primitive's tree.
pub(crate) struct RayScene {
    accel: Accel,
    /// What the frame's rays did, for its statistics.
    pub counts: RayCounts,
    /// By the instance id the tree gives a hit (one a set of primitives that the same rays
    /// meet), then by its geometry id.
    objects: Vec<Vec<RayObject>>,
    /// Whether some primitive shadows rays let through part of the light
    /// (`"transmission" "Os"` and an `Opacity` under 1): their walk then goes on past it.
    filtered: bool,
    /// Whether some primitive is trimmed (a NURBS patch by its trim curves, points to their
    /// discs), whose hits where its trim cuts it away are passed through
    /// (`RayScene::intersect`).
    trimmed: bool,
    /// The frame's solids, and by primitive the primitive solid (leaf) it is the surface
    /// of: a ray meets a solid where crossing its surface changes the solid's expression
    /// (`RayScene::settle`).
    solids: Arc<Solids>,
    leaves: Vec<Option<u32>>,
    /// By primitive, whether its hits are shaded a point each (`alone`).
    alone: Vec<bool>,
    /// By primitive, where every hit shades alike (`uniform`), what they give.
    uniform: Vec<Option<uniform::Answer>>,
    /// The groups rays may be cast into (`"subset"`).
    pub sets: TraceSets,
    /// The frame's irradiance caches.
    pub caches: crate::irradiance::Caches,
    /// The photon maps the frame reads.
    pub photons: crate::photons::Maps,
    /// Where the light of each environment map the frame's diffuse rays read is, by name.
    skies: std::sync::Mutex<std::collections::HashMap<String, Arc<Option<sky::Sampler>>>>,
}

/// Rays cast in a frame, counted once a call (not once a ray) by the calls that cast them.
#[derive(Default)]
pub(crate) struct RayCounts {
    pub traced: AtomicUsize,
    pub hits: AtomicUsize,
    pub shadow: AtomicUsize,
}

/// The ray mask of reflection and refraction rays (`trace`).
pub(crate) const TRACE: u32 = 1;

/// The ray mask of shadow rays (`transmission`).
pub(crate) const SHADOW: u32 = 2;

/// The ray mask of the camera's rays (`Hider "raytrace"`).
pub(crate) const CAMERA: u32 = 4;

/// The ray mask of diffuse rays (`occlusion`, `indirectdiffuse`).
pub(crate) const DIFFUSE: u32 = 8;

/// The ray mask of photons (`photons`), set only in a frame that sends them.
pub(crate) const PHOTON: u32 = 16;

/// Whether a shader calls the built-in `function`.
pub(crate) fn calls(instance: &chiaro_vm::Instance, function: &str) -> bool {
    instance
        .shader
        .program()
        .imports
        .iter()
        .any(|import| import.name == function)
}

/// Whether some shader of a primitive calls `occlusion()` or `indirectdiffuse()` that may
/// cast rays: one naming neither `"pointbased"` nor `"filename"` among its strings, whose
/// calls are then all point-based (`cloud`), reads no tree.
pub(crate) fn hemispheres_traced(prims: &[Primitive<'_>]) -> bool {
    any_shader(prims, |i| {
        (calls(i, "occlusion") || calls(i, "indirectdiffuse"))
            && !i.shader.program().constants.iter().any(|(_, v)| {
                matches!(v, chiaro_bytecode::Value::String(s) if s == "pointbased" || s == "filename")
            })
    })
}

/// Whether some shader of a primitive calls the built-in `function`.
pub(crate) fn called(prims: &[Primitive<'_>], function: &str) -> bool {
    any_shader(prims, |i| calls(i, function))
}

/// Whether `test` holds for some shader a primitive runs: its surface, displacement,
/// deformation, lights or atmosphere.
fn any_shader(prims: &[Primitive<'_>], test: impl Fn(&chiaro_vm::Instance) -> bool) -> bool {
    prims.iter().any(|p| {
        test(p.surface)
            || p.displacement.is_some_and(&test)
            || p.deformation.is_some_and(&test)
            || p.lights.iter().any(|l| test(&l.instance))
            || p.attributes.atmosphere.as_ref().is_some_and(&test)
    })
}

/// The built-ins that cast rays from the points they are called at, which leave them
/// uncast where no sample sees the point (`unseen`).
const CASTING: [&str; 7] = [
    "trace",
    "transmission",
    "visibility",
    "environment",
    "shadow",
    "occlusion",
    "indirectdiffuse",
];

/// Whether the shaders of a primitive's grids may cast rays from its points.
pub(crate) fn casts_rays(prim: &Primitive<'_>) -> bool {
    CASTING
        .iter()
        .any(|f| called(std::slice::from_ref(prim), f))
}

/// Whether a primitive's ray hits can be shaded a point each rather than with their
/// neighbours in `u` and `v` (a quarter of the shading): where no shader run on its grids
/// reads other points of the grid (`Shader::reads_neighbours`) and no displacement moves
/// its points (whose normals are then the differences of the moved points).
fn alone(prim: &Primitive<'_>) -> bool {
    let reads = |i: &chiaro_vm::Instance| i.shader.reads_neighbours();
    !(prim.moves()
        || reads(prim.surface)
        || prim.displacement.is_some_and(reads)
        || prim.deformation.is_some_and(reads)
        || prim.lights.iter().any(|l| reads(&l.instance))
        || prim.attributes.atmosphere.as_ref().is_some_and(reads))
}

/// The rays that meet a primitive; the camera's too when it casts them (`Hider
/// "raytrace"`), and photons in a frame that sends them.
fn mask(prim: &Primitive<'_>, (camera_rays, photons): (bool, bool)) -> u32 {
    let rays = prim.attributes.rays;
    let photon = photons && rays.photon.unwrap_or(rays.diffuse.unwrap_or(true));
    (if rays.trace { TRACE } else { 0 })
        | (if rays.transmission { SHADOW } else { 0 })
        | (if rays.diffuse.unwrap_or(rays.transmission) {
            DIFFUSE
        } else {
            0
        })
        | (if camera_rays && rays.camera {
            CAMERA
        } else {
            0
        })
        | (if photon { PHOTON } else { 0 })
}

/// Raster pixels per unit of camera space at depth 1 (perspective) or anywhere
/// (orthographic).
pub(crate) fn pixels_per_unit(camera: &Camera) -> f32 {
    let a = camera.to_raster(Point3::new(0.0, 0.0, 1.0));
    let b = camera.to_raster(Point3::new(1.0, 0.0, 1.0));
    (b.x - a.x).abs().max(f32::MIN_POSITIVE)
}

/// Micropolygons across `u` and `v` for a piece seen from the camera at `m`: the lengths
/// of its middle lines over its distance from the eye, in pixels, over a micropolygon's
/// side; and the pixels a unit of camera space spans where the piece is nearest.
fn rate(piece: &Piece, m: &Matrix4, camera: &Camera, shading_rate: f32) -> (usize, usize, f32) {
    let d = piece.dice(3, 3);
    let at = |i: usize| {
        let q = m.transform_point(Point3::new(d.p[i], d.p[9 + i], d.p[18 + i]));
        [q.x, q.y, q.z]
    };
    let points: Vec<[f32; 3]> = (0..9).map(at).collect();
    d.recycle();
    let apart = |a: usize, b: usize| {
        let (p, q) = (points[a], points[b]);
        ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
    };
    let along_u = apart(3, 4) + apart(4, 5);
    let along_v = apart(1, 4) + apart(4, 7);
    let scale = pixels_per_unit(camera);
    let side = shading_rate.max(1e-4).sqrt();
    let distance = if camera.perspective() {
        let nearest = points
            .iter()
            .map(|p| (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt())
            .fold(f32::INFINITY, f32::min);
        nearest
            .max(1e-3 * along_u.max(along_v))
            .max(camera.near.max(1e-6))
    } else {
        1.0
    };
    let count = |length: f32| {
        let n = (length / distance * scale / side).ceil();
        if n.is_finite() {
            (n as usize).clamp(1, MOST)
        } else {
            1
        }
    };
    (count(along_u), count(along_v), scale / distance)
}

/// Micropolygons along `u` and `v` for rays, from `start` (coarser than the camera's),
/// made finer along a direction whose facets stray from the surface by more than
/// `FLATNESS` pixels, up to `most` (the camera's own): a sphere two hundred pixels across
/// keeps its coarse facets, a disk thirty pixels across is not met as a square. The
/// straying is measured once, at `start`: on a smooth surface it falls as the square of
/// the facets' count, which says how many make it flat enough.
///
/// Whatever the camera's dicing, facets also keep to the surface's shape: each strays
/// from it by at most `SHAPE` of its length (a circle in some twenty facets), so a sphere a
/// pixel wide is still round to the rays that leave from beside it or that a mirror
/// brings near (it was two facets, which no ray met). That share falls as the count, and
/// is measured at four facets at least, where it does.
fn flat_enough(
    piece: &Piece,
    m: &Matrix4,
    pixels: f32,
    start: (usize, usize),
    most: (usize, usize),
) -> (usize, usize) {
    let measured = straying(piece, m, start);
    let shaped = (start.0.max(SHAPE_FROM), start.1.max(SHAPE_FROM));
    let on_screen = measured.off;
    let in_shape = if shaped == start {
        measured.share
    } else {
        straying(piece, m, shaped).share
    };
    let finer = |k: usize, e: f32, most: usize| {
        let over = e * pixels / FLATNESS;
        if over > 1.0 {
            ((k as f32 * over.sqrt()).ceil() as usize).clamp(k, most.max(k))
        } else {
            k
        }
    };
    let round = |k: usize, at: usize, share: f32| {
        let over = share / SHAPE;
        if over > 1.0 {
            ((at as f32 * over).ceil() as usize).clamp(k, MOST.max(k))
        } else {
            k
        }
    };
    (
        finer(start.0, on_screen.0, most.0).max(round(start.0, shaped.0, in_shape.0)),
        finer(start.1, on_screen.1, most.1).max(round(start.1, shaped.1, in_shape.1)),
    )
}

/// How far facets stray from the surface they stand for, along `u` and along `v`: in
/// camera space, and as a share of the facets' edges.
struct Straying {
    off: (f32, f32),
    share: (f32, f32),
}

/// How far the surface strays from facets `(ku, kv)` across a piece: the most an edge's
/// middle lies off its chord, along `u` and along `v`, and the most for its chord's
/// length. A facet whose edges are straight but whose middle lies off (a twisted patch)
/// counts along both.
fn straying(piece: &Piece, m: &Matrix4, (ku, kv): (usize, usize)) -> Straying {
    let (nu, nv) = (2 * ku + 1, 2 * kv + 1);
    let d = piece.dice(nu, nv);
    let n = nu * nv;
    let points: Vec<[f32; 3]> = (0..n)
        .map(|k| {
            let q = m.transform_point(Point3::new(d.p[k], d.p[n + k], d.p[2 * n + k]));
            [q.x, q.y, q.z]
        })
        .collect();
    d.recycle();
    let at = |i: usize, j: usize| points[j * nu + i];
    let length = |a: [f32; 3], b: [f32; 3]| {
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
    };
    // How far `p` lies from the mean of `ends`, and that for the span between the first
    // and last of them (none where they meet).
    let off = |p: [f32; 3], ends: &[[f32; 3]]| {
        let k = ends.len() as f32;
        let e: [f32; 3] =
            std::array::from_fn(|c| p[c] - ends.iter().map(|x| x[c]).sum::<f32>() / k);
        let e = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt();
        let span = length(ends[0], ends[ends.len() - 1]);
        (e, if span > 0.0 { e / span } else { 0.0 })
    };
    let most = |(a, b): (f32, f32), (c, d): (f32, f32)| (a.max(c), b.max(d));
    let (mut eu, mut ev, mut middle) = ((0.0f32, 0.0f32), (0.0f32, 0.0f32), (0.0f32, 0.0f32));
    for j in (0..nv).step_by(2) {
        for i in (1..nu).step_by(2) {
            eu = most(eu, off(at(i, j), &[at(i - 1, j), at(i + 1, j)]));
        }
    }
    for j in (1..nv).step_by(2) {
        for i in (0..nu).step_by(2) {
            ev = most(ev, off(at(i, j), &[at(i, j - 1), at(i, j + 1)]));
        }
        for i in (1..nu).step_by(2) {
            let corners = [
                at(i - 1, j - 1),
                at(i + 1, j - 1),
                at(i - 1, j + 1),
                at(i + 1, j + 1),
            ];
            middle = most(middle, off(at(i, j), &corners));
        }
    }
    if eu.0.max(ev.0) < middle.0 {
        (eu, ev) = (middle, middle);
    }
    Straying {
        off: (eu.0, ev.0),
        share: (eu.1, ev.1),
    }
}

/// Splits a piece diced `(nu, nv)` until each part fits `grid_size` points.
pub(crate) fn fit(
    piece: Piece,
    (nu, nv): (usize, usize),
    grid_size: usize,
) -> Vec<(Piece, usize, usize)> {
    let mut out = Vec::new();
    let mut pending = vec![(piece, nu, nv)];
    while let Some((piece, nu, nv)) = pending.pop() {
        if (nu + 1) * (nv + 1) <= grid_size.max(4) || (nu == 1 && nv == 1) {
            out.push((piece, nu, nv));
            continue;
        }
        let along_u = nu >= nv;
        let [a, b] = piece.split(along_u);
        let halves = if along_u {
            ((nu.div_ceil(2), nv), (nu.div_ceil(2), nv))
        } else {
            ((nu, nv.div_ceil(2)), (nu, nv.div_ceil(2)))
        };
        pending.push((b, halves.1 .0, halves.1 .1));
        pending.push((a, halves.0 .0, halves.0 .1));
    }
    out
}

/// The space the trees are built in, as matrices from camera space and back: world space,
/// where a scene's floors and walls usually run along the axes. A floor tilted in camera
/// space has a box as deep as the scene, which every ray of `rays_hd` entered to test the
/// floor's two triangles (a fifth of the triangles its rays tested); in world space the
/// box is flat. Rays are moved there by the instance over each tree, along a direction
/// moved with them, so their distances are the same. Camera space where the camera's
/// transform has no inverse or is not affine (a `Perspective` before `WorldBegin`), which
/// an instance cannot move rays by.
fn tree_space(camera: &Camera) -> (Matrix4, Matrix4) {
    let m = camera.camera_from_world;
    let affine = m.m.map(|row| row[3]) == [0.0, 0.0, 0.0, 1.0];
    match m.inverse() {
        Some(world_from_camera) if affine => (world_from_camera, m),
        _ => (Matrix4::IDENTITY, Matrix4::IDENTITY),
    }
}

impl RayScene {
    /// Dices and displaces the pieces of every primitive visible to rays (`pieces` by the
    /// primitive's place; with `camera_rays`, to the camera's too) and builds their trees:
    /// one for the primitives of each ray mask, under an instance with that mask;
    /// `services` gives each task the frame's answers for the displacement shaders, whose
    /// problems go to the report returned.
    pub(crate) fn build<'a>(
        prims: &[Primitive<'_>],
        pieces: &[Arc<Vec<Piece>>],
        hider: &Hider<'_>,
        (grid_size, camera_rays, photons): (usize, bool, bool),
        services: &(dyn Fn() -> crate::scene::FrameServices<'a> + Sync),
        solids: &Arc<Solids>,
    ) -> (RayScene, Report, String) {
        let (world_from_camera, camera_from_world) = tree_space(hider.camera);
        let work: Vec<(usize, &Piece)> = pieces
            .iter()
            .enumerate()
            .filter(|(i, _)| mask(&prims[*i], (camera_rays, photons)) != 0)
            .flat_map(|(i, list)| list.iter().map(move |p| (i, p)))
            .collect();
        let diced: Vec<Diced> = work
            .par_iter()
            .map(|(i, whole)| {
                let prim = &prims[*i];
                let mut frame = services();
                let mut report = Report::new();
                let (parts, step) = parts(
                    prim,
                    whole,
                    (hider, FOR_RAYS),
                    grid_size,
                    &mut frame,
                    &mut report,
                );
                let grids = parts
                    .into_iter()
                    .map(
                        |Part {
                             piece,
                             nu,
                             nv,
                             p,
                             ng,
                         }| {
                            let n = (nu + 1) * (nv + 1);
                            let positions = (0..n)
                                .map(|k| {
                                    let q = Point3::new(p[k], p[n + k], p[2 * n + k]);
                                    let q = world_from_camera.transform_point(q);
                                    [q.x, q.y, q.z]
                                })
                                .collect();
                            [p, ng].into_iter().for_each(chiaro_math::buffers::give);
                            let grid = RayGrid {
                                piece,
                                nu,
                                nv,
                                step,
                            };
                            (grid, positions)
                        },
                    )
                    .collect();
                let printed = std::mem::take(&mut frame.printed);
                (*i, grids, report, printed)
            })
            .collect();
        let mut report = Report::new();
        let mut printed = String::new();
        let mut objects: Vec<Gridded> = Vec::new();
        for (prim, grids, more, text) in diced {
            match objects.last_mut() {
                Some((last, list)) if *last == prim => list.extend(grids),
                _ => objects.push((prim, grids)),
            }
            report.merge(more);
            printed.push_str(&text);
        }
        // One tree for all the primitives the same rays meet: a ray descends it once, where
        // a tree for each primitive took a descent from the root of each one whose box the
        // ray crossed (four a ray on `rays_hd`, a fifth of its time).
        let sets = TraceSets::of(prims);
        let full = |p: usize| {
            let kinds = mask(&prims[p], (camera_rays, photons));
            kinds | sets.bits(&prims[p], kinds)
        };
        let mut masks: Vec<u32> = objects.iter().map(|(p, _)| full(*p)).collect();
        masks.sort_unstable();
        masks.dedup();
        let alike: Vec<Vec<Gridded>> = masks
            .iter()
            .map(|&m| {
                let (of, rest): (Vec<Gridded>, Vec<Gridded>) = std::mem::take(&mut objects)
                    .into_iter()
                    .partition(|(p, _)| full(*p) == m);
                objects = rest;
                of
            })
            .collect();
        let built: Vec<(Vec<RayObject>, Accel)> =
            alike.into_par_iter().map(RayObject::build_all).collect();
        let mut scene = Scene::new();
        let mut list = Vec::with_capacity(built.len());
        for ((group, accel), m) in built.into_iter().zip(masks) {
            scene.attach(Geometry::Instance {
                of: Arc::new(accel),
                world_from_object: camera_from_world,
                mask: m,
            });
            list.push(group);
        }
        let accel = scene.commit();
        let filtered = list
            .iter()
            .flatten()
            .any(|o| passes_light(&prims[o.prim]).is_some());
        let trimmed = list
            .iter()
            .flatten()
            .any(|o| o.grids.iter().any(|g| g.piece.trim.is_some()));
        (
            RayScene {
                accel,
                counts: RayCounts::default(),
                objects: list,
                filtered,
                trimmed,
                solids: Arc::clone(solids),
                leaves: prims.iter().map(|p| p.attributes.solid).collect(),
                alone: prims.iter().map(alone).collect(),
                uniform: prims
                    .iter()
                    .zip(pieces)
                    .map(|(p, pieces)| uniform::uniform(p, pieces).then(uniform::Answer::new))
                    .collect(),
                sets,
                caches: Default::default(),
                photons: Default::default(),
                skies: Default::default(),
            },
            report,
            printed,
        )
    }

    /// The sampler of the environment map `name`, made once a frame.
    fn sampler(
        &self,
        name: &str,
        make: impl FnOnce() -> Option<sky::Sampler>,
    ) -> Arc<Option<sky::Sampler>> {
        let mut skies = self.skies.lock().unwrap_or_else(|e| e.into_inner());
        skies
            .entry(name.to_owned())
            .or_insert_with(|| Arc::new(make()))
            .clone()
    }

    /// What every hit of `prim` gives, where they all give the same (`uniform`).
    fn uniform(&self, prim: usize) -> Option<&uniform::Answer> {
        self.uniform[prim].as_ref()
    }

    /// Whether rays of this mask can meet anything.
    pub(crate) fn meets_nothing(&self, prims: &[Primitive<'_>], rays: u32) -> bool {
        self.objects
            .iter()
            .flatten()
            .all(|o| mask(&prims[o.prim], (false, true)) & rays == 0)
    }

    /// The box around everything rays meet, in camera space.
    pub(crate) fn bounds(&self) -> chiaro_bvh::Bounds {
        self.accel.bounds()
    }
}

/// What a primitive shadow rays meet lets through (one less its `Opacity`), where it lets
/// something through: `None` for a primitive that stops them.
pub(crate) fn passes_light(prim: &Primitive<'_>) -> Option<[f32; 3]> {
    let a = prim.attributes;
    let through = a.opacity.map(|o| (1.0 - o).clamp(0.0, 1.0));
    (a.rays.filters && through.iter().any(|t| *t > 0.0)).then_some(through)
}

impl RayObject {
    /// Primitives' grids, each primitive one geometry, and the tree of them all.
    fn build_all(diced: Vec<Gridded>) -> (Vec<RayObject>, Accel) {
        let mut scene = Scene::new();
        let objects = diced
            .into_iter()
            .map(|gridded| {
                let (object, geometry) = RayObject::geometry(gridded);
                scene.attach(geometry);
                object
            })
            .collect();
        (objects, scene.commit())
    }

    /// One primitive's grids as one geometry of grids (`chiaro_bvh::Grid`).
    fn geometry((prim, diced): Gridded) -> (RayObject, Geometry) {
        let mut positions = Vec::new();
        let mut shapes = Vec::with_capacity(diced.len());
        let mut grids = Vec::with_capacity(diced.len());
        for (grid, points) in diced {
            shapes.push(Grid {
                first: positions.len() as u32,
                nu: grid.nu as u32,
                nv: grid.nv as u32,
            });
            positions.extend(points);
            grids.push(grid);
        }
        let geometry = Geometry::Grids {
            positions,
            grids: shapes,
        };
        (RayObject { prim, grids }, geometry)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bilinear patch with these corners, (0, 0), (1, 0), (0, 1), (1, 1) in turn.
    fn bilinear(corners: [[f32; 3]; 4]) -> Piece {
        let corners = corners.map(|[x, y, z]| Point3::new(x, y, z));
        Piece::whole(chiaro_geom::Surface::Bilinear { corners }, Vec::new())
    }

    /// The square [0, 1]² of the plane z = 0.
    fn unit_square() -> Piece {
        bilinear([
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [1.0, 1.0, 0.0],
        ])
    }

    /// The disk of radius 1 round the z axis.
    fn unit_disk() -> Piece {
        Piece::whole(
            chiaro_geom::Surface::Disk {
                height: 0.0,
                radius: 1.0,
                thetamax: 360.0,
            },
            Vec::new(),
        )
    }

    #[test]
    fn a_grid_too_big_is_split_into_parts_that_fit() {
        let piece = unit_square();
        let parts = fit(piece, (40, 9), 64);
        assert!(parts.iter().all(|(_, nu, nv)| (nu + 1) * (nv + 1) <= 64));
        let area: f32 = parts
            .iter()
            .map(|(p, _, _)| (p.u[1] - p.u[0]) * (p.v[1] - p.v[0]))
            .sum();
        assert!(
            (area - 1.0).abs() < 1e-6,
            "the parts cover the piece: {area}"
        );
    }

    #[test]
    fn trees_are_built_in_world_space_unless_the_camera_transform_is_projective() {
        let options = crate::camera::CameraOptions::default();
        let turned = Matrix4::rotate(-25.0, 1.0, 0.0, 0.0) * Matrix4::translate(0.0, -1.0, 14.0);
        let (world_from_camera, camera_from_world) = tree_space(&options.camera(turned));
        assert_eq!(camera_from_world, turned);
        let back = world_from_camera * camera_from_world;
        for i in 0..4 {
            for j in 0..4 {
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((back.m[i][j] - want).abs() < 1e-9, "{back:?}");
            }
        }
        let projective = Matrix4::perspective(60.0) * Matrix4::translate(0.0, 0.0, 5.0);
        let (a, b) = tree_space(&options.camera(projective));
        assert_eq!((a, b), (Matrix4::IDENTITY, Matrix4::IDENTITY));
    }

    #[test]
    fn only_a_parallelogram_is_affine() {
        let square = unit_square();
        assert!(affine(&square));
        let half = square.split(true)[1].clone();
        assert!(affine(&half), "a part of a parallelogram is one");
        let slanted = bilinear([
            [0.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            [1.0, 1.0, 5.0],
            [3.0, 1.0, 5.0],
        ]);
        assert!(affine(&slanted));
        let trapezoid = bilinear([
            [0.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            [0.5, 1.0, 0.0],
            [1.5, 1.0, 0.0],
        ]);
        assert!(!affine(&trapezoid), "flat, but its parameters bend");
        assert!(!affine(&unit_disk()));
    }

    #[test]
    fn facets_are_made_fine_enough_to_lie_a_quarter_pixel_from_a_curved_surface() {
        let disk = unit_disk();
        // A disk 32 pixels across: four facets round it would stray almost 5 pixels from
        // its rim; the radial lines (along v) are straight and keep one.
        let m = Matrix4::IDENTITY;
        let (ku, kv) = flat_enough(&disk, &m, 16.0, (4, 1), (100, 100));
        assert_eq!(kv, 1);
        let eu = straying(&disk, &m, (ku, kv)).off.0;
        assert!(
            eu * 16.0 <= FLATNESS,
            "{ku} facets stray {} pixels",
            eu * 16.0
        );
        assert!(ku < 40, "{ku} facets where about 20 do");
        let square = unit_square();
        assert_eq!(flat_enough(&square, &m, 1000.0, (2, 3), (100, 100)), (2, 3));
    }

    /// A disk a pixel wide (its camera dicing one facet each way) is still met as a
    /// round one, each facet's edge straying from the rim by at most `SHAPE` of its
    /// length: about twenty facets round, where two met no ray.
    #[test]
    fn facets_keep_to_the_shape_of_a_surface_the_camera_sees_small() {
        let disk = unit_disk();
        let m = Matrix4::IDENTITY;
        let (ku, kv) = flat_enough(&disk, &m, 0.5, (1, 1), (1, 1));
        assert_eq!(kv, 1, "the radial lines are straight");
        assert!((18..26).contains(&ku), "{ku} facets round the rim");
        let share = straying(&disk, &m, (ku, kv)).share.0;
        assert!(share <= SHAPE, "{ku} facets stray {share} of their length");
    }
}
