//! The second half of the REYES pipeline for a piece the planner made ready (Cook, Carpenter
//! and Catmull 1987): dice it, run its displacement shader, its surface shader with the
//! lights that are on and its atmosphere, and project the grid to raster space for the
//! buckets to sample.

use std::sync::Arc;

use chiaro_bytecode::Base;
use chiaro_geom::{Diced, Kind, Piece, Region, Trim};
use chiaro_math::{buffers, Matrix4, Point3, Vector3};
use chiaro_vm::{Grid, Input, Instance, LightQuery, LightSample, RendererServices, Report, Run};

use crate::aov::{width, Channel};
use crate::area::AreaShape;
use crate::camera::Camera;
pub use crate::micropolygons::ShadedGrid;
use crate::micropolygons::{corners_of, less, more};
use crate::plan::{stretch, Dice};
use crate::shine::shine;
use crate::state::{Attributes, Interpolation, Light};
use crate::stitch::{self, Snap};
use crate::unseen::{Hides, Placed, Sighted};
use crate::visibility::HitMode;

/// What a primitive brings to the hider besides its surface: the state it shades with.
/// The faces of one mesh share it, so their small grids can shade together.
pub struct Primitive<'a> {
    pub attributes: &'a Attributes,
    pub object_to_camera: Matrix4,
    pub surface: &'a Instance,
    pub displacement: Option<&'a Instance>,
    /// Its `Deformation` (a transformation shader), run on the diced points before the
    /// displacement shader.
    pub deformation: Option<&'a Instance>,
    pub lights: &'a [Light],
    /// Where it closes around a volume that hides its own far side from the eye
    /// (`unseen::shell`): the side its parametric normals point to in camera space, 1
    /// out of the volume, -1 into it.
    pub shell: Option<f32>,
}

impl Primitive<'_> {
    /// Whether its shaders may move its points, so its bound grows by
    /// `Attribute "displacementbound"`: a deformation or a displacement shader.
    pub fn may_move(&self) -> bool {
        self.deformation.is_some() || self.displacement.is_some()
    }

    /// Whether they do move them: a deformation always, a displacement where it
    /// displaces truly (not bump mapping).
    pub fn moves(&self) -> bool {
        self.deformation.is_some() || (self.displacement.is_some() && self.attributes.displaces())
    }
}

/// The renderer's answers while a grid shades: its lights, then whatever the frame knows.
pub(crate) struct Lit<'a> {
    lights: &'a [Light],
    shapes: &'a [AreaShape],
    frame: &'a mut dyn RendererServices,
    report: Report,
}

impl<'a> Lit<'a> {
    /// A grid's lights (area lights shining from `shapes`, by their lights' places) and
    /// the frame's answers.
    pub(crate) fn new(
        lights: &'a [Light],
        shapes: &'a [AreaShape],
        frame: &'a mut dyn RendererServices,
    ) -> Lit<'a> {
        Lit {
            lights,
            shapes,
            frame,
            report: Report::new(),
        }
    }

    /// What the lights' shaders reported.
    pub(crate) fn done(self) -> Report {
        self.report
    }
}

impl RendererServices for Lit<'_> {
    fn lights(&mut self, query: &LightQuery<'_>) -> Vec<LightSample> {
        let mut report = std::mem::take(&mut self.report);
        let mut samples = Vec::with_capacity(self.lights.len());
        for light in self.lights {
            shine(
                light,
                self.shapes,
                query,
                &mut *self.frame,
                &mut report,
                &mut samples,
            );
        }
        self.report = report;
        samples
    }

    forward_services!(frame);

    fn renderer_call(&mut self, call: &mut chiaro_vm::RendererCall<'_>) -> bool {
        self.frame.renderer_call(call)
    }

    fn gather(&mut self, call: &mut chiaro_vm::RendererCall<'_>) -> Option<chiaro_vm::Gathered> {
        self.frame.gather(call)
    }
}

/// Gives a run a primitive variable: a global of that name (`Cs`, `Os`, `N`, `s`, `t`;
/// `st` is both `s` and `t`; `Cs` also starts `Ci`, `Os` `Oi`), else the shader's
/// parameter of that name (one value per point, or the first point's for a uniform one).
fn bind(run: &mut chiaro_vm::Run<'_>, name: &str, comps: usize, values: &[f32], n: usize) {
    match name {
        "st" if comps == 2 => {
            let _ = run.set_global("s", Input::Varying(&values[..n]));
            let _ = run.set_global("t", Input::Varying(&values[n..2 * n]));
        }
        "Cs" | "Os" | "N" | "s" | "t" => {
            let _ = run.set_global(name, Input::Varying(values));
            match name {
                "Cs" => {
                    let _ = run.set_global("Ci", Input::Varying(values));
                }
                "Os" => {
                    let _ = run.set_global("Oi", Input::Varying(values));
                }
                _ => {}
            }
        }
        _ => {
            if run.set_param(name, Input::Varying(values)).is_err() {
                let first: Vec<f32> = (0..comps).map(|k| values[k * n]).collect();
                let _ = run.set_param(name, Input::Uniform(&first));
            }
        }
    }
}

/// The geometric normals of a displaced grid: the cross product of its differences along `u`
/// and `v` (forward, backward on the last row or column, as `calculatenormal` takes them),
/// turned to the side of the normals it had before, so "outside" stays outside. Differences
/// along `v` stay inside blocks of `rows` rows.
fn displaced_normals(p: &[f32], before: &[f32], nu: usize, nv: usize, rows: usize) -> Vec<f32> {
    let n = nu * nv;
    let at = |v: &[f32], i: usize| [v[i], v[n + i], v[2 * n + i]];
    let mut out = buffers::copy(before);
    for j in 0..nv {
        for i in 0..nu {
            let k = j * nu + i;
            let (a, b) = if i + 1 < nu { (k + 1, k) } else { (k, k - 1) };
            let (c, e) = if (j + 1) % rows != 0 {
                (k + nu, k)
            } else if rows > 1 {
                (k, k - nu)
            } else {
                (k, k)
            };
            let (pa, pb, pc, pe) = (at(p, a), at(p, b), at(p, c), at(p, e));
            let du = [pa[0] - pb[0], pa[1] - pb[1], pa[2] - pb[2]];
            let dv = [pc[0] - pe[0], pc[1] - pe[1], pc[2] - pe[2]];
            let mut x = [
                du[1] * dv[2] - du[2] * dv[1],
                du[2] * dv[0] - du[0] * dv[2],
                du[0] * dv[1] - du[1] * dv[0],
            ];
            let old = at(before, k);
            if x[0] * old[0] + x[1] * old[1] + x[2] * old[2] < 0.0 {
                x = [-x[0], -x[1], -x[2]];
            }
            if x.iter().any(|c| *c != 0.0) {
                for q in 0..3 {
                    out[q * n + k] = x[q];
                }
            }
        }
    }
    out
}

/// A shader value as `comps` planes of `n` points: a varying value's planes, or a uniform
/// value repeated (floats a value lacks are 0, extra ones dropped).
fn planes_of(v: &[f32], layout: chiaro_vm::Layout, comps: usize, n: usize) -> Vec<f32> {
    let mut out = buffers::zeros(comps * n);
    for k in 0..comps.min(layout.comps) {
        if layout.varying {
            out[k * n..(k + 1) * n].copy_from_slice(&v[k * n..(k + 1) * n]);
        } else {
            out[k * n..(k + 1) * n].fill(v[k]);
        }
    }
    out
}

/// The globals of a shader that moves a grid's points (a deformation, a displacement):
/// the points, their normals, derivatives and parameters.
fn moving<'a>(
    p: &'a [f32],
    ng: &'a [f32],
    [dpdu, dpdv, u, v, s, t]: [&'a [f32]; 6],
) -> [(&'static str, &'a [f32]); 9] {
    [
        ("P", p),
        ("N", ng),
        ("Ng", ng),
        ("dPdu", dpdu),
        ("dPdv", dpdv),
        ("u", u),
        ("v", v),
        ("s", s),
        ("t", t),
    ]
}

/// Reports points a displacement or transformation shader moved farther than the displacement bound the
/// hider grew their bounds by: those parts may be missing from buckets they moved into.
fn check_bound(disp: &Instance, before: &[f32], after: &[f32], bound: f32, report: &mut Report) {
    let n = before.len() / 3;
    let limit = bound * 1.001 + 1e-5;
    let mut over = 0;
    for i in 0..n {
        let d = (0..3)
            .map(|k| (after[k * n + i] - before[k * n + i]).powi(2))
            .sum::<f32>()
            .sqrt();
        if d > limit {
            over += 1;
        }
    }
    if over > 0 {
        let site = chiaro_vm::Site {
            shader: disp.shader.name().to_owned(),
            file: None,
            line: 0,
        };
        let message = format!(
            "points moved beyond Attribute \"displacementbound\" ({bound:.3} in camera space), so parts may be missing"
        );
        report.add(site, message, over);
    }
}

/// `n` copies of `x`, in a spare buffer.
/// A shader's run over `n` points, the problems of its parameters' values reported.
pub(crate) fn started<'i>(instance: &'i Instance, n: usize, report: &mut Report) -> Run<'i> {
    let (run, problems) = instance.start(n);
    for problem in problems {
        let site = chiaro_vm::Site {
            shader: instance.shader.name().to_owned(),
            file: None,
            line: 0,
        };
        report.add(site, problem, n);
    }
    run
}

/// Whether a shader writes the global `name`.
pub(crate) fn writes(instance: &Instance, name: &str) -> bool {
    let program = instance.shader.program();
    program.globals.iter().any(|g| g.name == name && g.written)
}

fn filled(n: usize, x: f32) -> Vec<f32> {
    let mut v = buffers::take(n);
    v.fill(x);
    v
}

/// The layout of a piece diced whole: one block, each point's steps the grid's.
fn whole(d: &Diced) -> Layout<'static> {
    let n = d.nu * d.nv;
    Layout {
        rows: d.nv,
        du: filled(n, d.du),
        dv: filled(n, d.dv),
        snaps: &[],
    }
}

/// Transforms the three planes of `v` by `f`.
fn map_planes(v: &[f32], n: usize, f: impl Fn([f32; 3]) -> [f32; 3]) -> Vec<f32> {
    let mut out = buffers::take(3 * n);
    // Planes sliced once to `n`, so the loop's reads and writes need no tests of their own.
    let (x, y, z) = (&v[..n], &v[n..2 * n], &v[2 * n..3 * n]);
    let (ox, rest) = out.split_at_mut(n);
    let (oy, oz) = rest.split_at_mut(n);
    for i in 0..n {
        [ox[i], oy[i], oz[i]] = f([x[i], y[i], z[i]]);
    }
    out
}

fn point(m: &Matrix4, p: [f32; 3]) -> [f32; 3] {
    let q = m.transform_point(Point3::new(p[0], p[1], p[2]));
    [q.x, q.y, q.z]
}

fn vector(m: &Matrix4, v: [f32; 3]) -> [f32; 3] {
    let q = m.transform_vector(Vector3::new(v[0], v[1], v[2]));
    [q.x, q.y, q.z]
}

/// Shades the jobs of one frame.
pub struct Hider<'a> {
    pub camera: &'a Camera,
    /// The variables the displays ask for, kept with each grid.
    pub channels: &'a [Channel],
    /// The shapes of the area lights, by their lights' places in the state.
    pub(crate) shapes: &'a [AreaShape],
}

/// How far a grid's shaders run.
#[derive(Clone, Copy)]
enum Stage<'a> {
    /// Only displacement: where the points end up (what rays meet).
    Displaced,
    /// Displacement, surface and atmosphere, seen from there, and the variables to keep
    /// (the displays', or those a ray asks of its hit).
    Shaded(Eye<'a>, &'a [Channel]),
    /// Displacement only, the primitive's `Cs` and `Os` taken as the colour and opacity
    /// (a ray's hit in PRMan's `"primitive"` hit mode); the variables asked for are zeros,
    /// no shader having made them.
    Primitive(&'a [Channel]),
}

/// Where a grid is seen from.
#[derive(Clone, Copy)]
enum Eye<'a> {
    /// The camera, at the origin of camera space, and what the bucket asking for the grid
    /// knows is hidden (`unseen`), where it was asked by one.
    Camera(Option<Hides<'a>>),
    /// Rays, from each point's ray origin (3 planes).
    Rays(&'a [f32]),
}

/// What a grid's shaders made of it, in camera space: where its points ended up, their
/// geometric normals, colour and opacity (empty when only displaced), and the displays'
/// variables.
pub(crate) struct Surfaced {
    pub p: Vec<f32>,
    pub ng: Vec<f32>,
    pub ci: Vec<f32>,
    pub oi: Vec<f32>,
    pub aov: Vec<f32>,
    /// Where a camera grid's points were found to be sampled before it shaded, where
    /// they were looked for (`unseen`): the same as after, as its shader does not move
    /// them.
    pub sighted: Option<Sighted>,
}

impl Surfaced {
    /// Gives the buffers back for the next grid.
    pub(crate) fn recycle(self) {
        [self.p, self.ng, self.ci, self.oi, self.aov]
            .into_iter()
            .for_each(buffers::give);
    }
}

/// How a grid to shade is laid out: blocks of `rows` rows (all of it for a diced piece),
/// each point's parametric steps, and the stretches of its edges stitched to coarser
/// neighbours once its points are where they end up.
struct Layout<'a> {
    rows: usize,
    du: Vec<f32>,
    dv: Vec<f32>,
    snaps: &'a [Snap],
}

/// Regions diced `side × side` each as one grid of blocks (`Piece::dice_blocks`), laid
/// out.
fn blocks(regions: &[Region<'_>], side: usize) -> (Diced, Layout<'static>) {
    let (diced, steps) = Piece::dice_blocks(regions, side);
    let each = |step: fn(&(f32, f32)) -> f32| {
        steps
            .iter()
            .flat_map(|s| std::iter::repeat_n(step(s), side * side))
            .collect()
    };
    let layout = Layout {
        rows: side,
        du: each(|s| s.0),
        dv: each(|s| s.1),
        snaps: &[],
    };
    (diced, layout)
}

impl Hider<'_> {
    crate::cpu::dispatched! {
        /// Dices and shades a job of a primitive; problems of its shaders go to `report`.
        /// `None` when none of its micropolygons can be seen; `hides` tells what the
        /// bucket asking for it already hides (its rays are not cast there, `unseen`).
        /// The AVX2 copy takes a quarter fewer instructions for the hider's own part (the
        /// grid moved into camera and raster space, what can be seen marked); the shaders
        /// run alike in both.
        pub fn render(
            &self,
            prim: &Primitive<'_>,
            dice: &Dice,
            hides: Option<Hides<'_>>,
            frame: &mut dyn RendererServices,
            report: &mut Report,
        ) -> Option<ShadedGrid>
            = render_here, render_avx2
    }

    /// The body of `render`, compiled once per instruction set.
    #[inline(always)]
    fn render_here<const WIDE: bool>(
        &self,
        prim: &Primitive<'_>,
        dice: &Dice,
        hides: Option<Hides<'_>>,
        frame: &mut dyn RendererServices,
        report: &mut Report,
    ) -> Option<ShadedGrid> {
        let trim = match dice {
            Dice::Grid(piece, ..) => piece.trim.as_ref(),
            Dice::Batch(pieces) => pieces.first().and_then(|p| p.trim.as_ref()),
        };
        let (grid, layout) = match dice {
            Dice::Grid(piece, (su, sv), snaps) => {
                let grid = piece.dice(su + 1, sv + 1);
                let n = grid.nu * grid.nv;
                let layout = Layout {
                    rows: grid.nv,
                    du: filled(n, grid.du),
                    dv: filled(n, grid.dv),
                    snaps,
                };
                (grid, layout)
            }
            Dice::Batch(pieces) => {
                let regions: Vec<Region<'_>> = pieces.iter().map(Piece::region).collect();
                blocks(&regions, 2)
            }
        };
        let shaded = self.shade::<WIDE>(prim, (&grid, layout, trim), hides, frame, report);
        grid.recycle();
        shaded
    }

    /// Shades a diced grid for the camera: its shaders, then stitched and projected for
    /// the buckets, cut by its primitive's `trim`; generic over the copy of `render` it is
    /// part of, so each has its own and inlines it.
    #[inline(always)]
    fn shade<const WIDE: bool>(
        &self,
        prim: &Primitive<'_>,
        (d, layout, trim): (&Diced, Layout<'_>, Option<&Arc<Trim>>),
        hides: Option<Hides<'_>>,
        frame: &mut dyn RendererServices,
        report: &mut Report,
    ) -> Option<ShadedGrid> {
        let (rows, snaps) = (layout.rows, layout.snaps);
        let Surfaced {
            mut p,
            ng,
            ci,
            oi,
            aov,
            sighted,
        } = self.surfaced::<WIDE>(
            prim,
            d,
            layout,
            Stage::Shaded(Eye::Camera(hides), self.channels),
            frame,
            report,
        );
        stitch::apply(&mut p, d.nu, d.nv, snaps);
        let mut shaded =
            self.finish::<WIDE>(d, rows, (&p, &ng), (ci, oi), prim.attributes, sighted);
        if let Some(trim) = trim {
            crate::trimmed::cut(&mut shaded, d, trim);
        }
        shaded.aov = aov;
        [p, ng].into_iter().for_each(buffers::give);
        shaded.seen.iter().any(|s| *s).then_some(shaded)
    }

    /// Shades a piece diced whole (`d`, in its own parameters rather than the camera's)
    /// as the camera would, keeping `channels`: what baking lays out over the piece's
    /// texture coordinates.
    pub(crate) fn shade_diced(
        &self,
        prim: &Primitive<'_>,
        d: &Diced,
        channels: &[Channel],
        frame: &mut dyn RendererServices,
        report: &mut Report,
    ) -> Surfaced {
        let stage = Stage::Shaded(Eye::Camera(None), channels);
        self.surfaced::<false>(prim, d, whole(d), stage, frame, report)
    }

    /// Where a diced grid's points end up in camera space once displaced, and the
    /// surface's oriented geometric normals there (3 planes each): what rays meet and
    /// what area lights shine from.
    pub(crate) fn displaced(
        &self,
        prim: &Primitive<'_>,
        d: &Diced,
        frame: &mut dyn RendererServices,
        report: &mut Report,
    ) -> (Vec<f32>, Vec<f32>) {
        let s = self.surfaced::<false>(prim, d, whole(d), Stage::Displaced, frame, report);
        (s.p, s.ng)
    }

    /// Shades pieces of one micropolygon each, diced `side × side` (`blocks`), as one grid
    /// seen from ray origins (3 planes, `side²` points a block): ray hits with their
    /// neighbours, or alone, keeping `channels`; with `None`, only displaced.
    pub(crate) fn shade_blocks(
        &self,
        prim: &Primitive<'_>,
        (regions, side): (&[Region<'_>], usize),
        (origins, mode): (&[f32], HitMode),
        channels: Option<&[Channel]>,
        frame: &mut dyn RendererServices,
        report: &mut Report,
    ) -> Surfaced {
        let (d, layout) = blocks(regions, side);
        let stage = match (channels, mode) {
            (Some(c), HitMode::Shader) => Stage::Shaded(Eye::Rays(origins), c),
            (Some(c), HitMode::Primitive) => Stage::Primitive(c),
            (None, _) => Stage::Displaced,
        };
        let s = self.surfaced::<false>(prim, &d, layout, stage, frame, report);
        d.recycle();
        s
    }

    /// Runs a diced grid's shaders as far as `stage` asks, in camera space; generic as
    /// `shade` is (the grid is moved into camera space here).
    #[inline(always)]
    fn surfaced<const WIDE: bool>(
        &self,
        prim: &Primitive<'_>,
        d: &Diced,
        layout: Layout<'_>,
        stage: Stage<'_>,
        frame: &mut dyn RendererServices,
        report: &mut Report,
    ) -> Surfaced {
        let n = d.nu * d.nv;
        let m = prim.object_to_camera;
        let normals = m.inverse().unwrap_or(Matrix4::IDENTITY).transpose();
        let flip = if prim.attributes.inside { -1.0 } else { 1.0 };
        let p = map_planes(&d.p, n, |x| point(&m, x));
        let dpdu = map_planes(&d.dpdu, n, |x| vector(&m, x));
        let dpdv = map_planes(&d.dpdv, n, |x| vector(&m, x));
        let ng = map_planes(&d.ng, n, |x| {
            let v = vector(&normals, x);
            [v[0] * flip, v[1] * flip, v[2] * flip]
        });
        let a = prim.attributes;
        let tc = a.texture_coordinates;
        let st = |u: f32, v: f32, k: usize| {
            let (a0, a1, a2, a3) = (tc[k], tc[2 + k], tc[4 + k], tc[6 + k]);
            (1.0 - v) * ((1.0 - u) * a0 + u * a1) + v * ((1.0 - u) * a2 + u * a3)
        };
        // Worked out only for shaders that read them and displays that show them: the
        // floor of `rays_hd` reads them, its forty-nine mirrors and their rays' hits do not.
        // A shader's globals are those its code reads (`Shader::global`): a built-in that
        // reads `s` and `t` for it (the one-argument `texture()`) must have the compiler
        // list them.
        let st_named = |name: &str| name == "s" || name == "t";
        let shown = match &stage {
            Stage::Shaded(_, channels) | Stage::Primitive(channels) => channels,
            Stage::Displaced => &[][..],
        };
        let reads_st = shown.iter().any(|c| st_named(&c.name))
            || [Some(prim.surface), prim.displacement, prim.deformation]
                .into_iter()
                .flatten()
                .any(|i| i.shader.global("s").is_some() || i.shader.global("t").is_some());
        let (mut s, mut t) = (buffers::take(n), buffers::take(n));
        if reads_st {
            for i in 0..n {
                (s[i], t[i]) = (st(d.u[i], d.v[i], 0), st(d.u[i], d.v[i], 1));
            }
        }
        let (mut cs, mut os) = (buffers::with_room(3 * n), buffers::with_room(3 * n));
        for (c, o) in a.color.iter().zip(&a.opacity) {
            cs.extend(std::iter::repeat_n(*c, n));
            os.extend(std::iter::repeat_n(*o, n));
        }
        let vars: Vec<(&str, usize, Vec<f32>)> = d
            .vars
            .iter()
            .map(|(name, kind, comps, values)| {
                let values = match kind {
                    Kind::Point => map_planes(values, n, |x| point(&m, x)),
                    Kind::Vector => map_planes(values, n, |x| vector(&m, x)),
                    Kind::Normal => map_planes(values, n, |x| vector(&normals, x)),
                    Kind::Float | Kind::Color => buffers::copy(values),
                };
                (name.as_str(), *comps, values)
            })
            .collect();
        let Layout {
            rows,
            du,
            dv,
            snaps,
        } = layout;
        let mut grid = Grid::blocks(d.nu, rows, d.nv / rows.max(1), du, dv);
        let (du, dv) = (&grid.du, &grid.dv);
        let mut lit = Lit::new(prim.lights, self.shapes, frame);
        // One shader of the primitive on the grid with `globals`, its variables and spaces.
        let shade = |instance: &Instance,
                     grid: &Grid,
                     globals: &[(&str, &[f32])],
                     wanted: &[Channel],
                     report: &mut Report,
                     lit: &mut Lit<'_>| {
            let mut run = started(instance, n, report);
            // Lent, not copied: the planes outlive the run, and one its shader does not
            // use but its lights read (`P`, `N`, `Ng`) is then read where it lies.
            for (name, values) in globals
                .iter()
                .chain([("du", &du[..]), ("dv", &dv[..])].iter())
            {
                let _ = run.lend_global(name, Input::Varying(values));
            }
            for (name, comps, values) in &vars {
                bind(&mut run, name, *comps, values, n);
            }
            let _ = run.set_global("E", Input::Uniform(&[0.0, 0.0, 0.0]));
            run.set_space("object", m);
            run.execute(grid, lit, report, None);
            let out = |name: &str| run.get(name).map(|(_, v)| buffers::copy(v));
            let outputs: Vec<Option<Vec<f32>>> = wanted
                .iter()
                .map(|c| {
                    let (layout, v) = run.get(&c.name)?;
                    (layout.base != Base::String).then(|| planes_of(v, layout, c.comps, n))
                })
                .collect();
            (out("P"), out("N"), out("Ci"), out("Oi"), outputs)
        };
        let (mut p, mut ng, mut shading_normal) = (p, buffers::copy(&ng), ng);
        // A deformation (a transformation shader) moves the points first, always truly:
        // the normals are the moved surface's, and displacement runs on it.
        if let Some(deform) = prim.deformation {
            let globals = moving(&p, &ng, [&dpdu, &dpdv, &d.u, &d.v, &s, &t]);
            let (moved, turned, ci, oi, _) = shade(deform, &grid, &globals, &[], report, &mut lit);
            [turned, ci, oi]
                .into_iter()
                .flatten()
                .for_each(buffers::give);
            if let Some(moved) = moved {
                let bound = a.displacement_bound.0 * stretch(&m);
                check_bound(deform, &p, &moved, bound, report);
                buffers::give(std::mem::replace(&mut p, moved));
                let deformed = displaced_normals(&p, &ng, d.nu, d.nv, rows);
                buffers::give(std::mem::replace(
                    &mut shading_normal,
                    buffers::copy(&deformed),
                ));
                buffers::give(std::mem::replace(&mut ng, deformed));
            }
        }
        // Displacement moves `P` (and sets `N`), or with "truedisplacement" 0 only turns `N`:
        // bump mapping, as BMRT and AIR do by default.
        if let Some(disp) = prim.displacement {
            let mut globals = moving(&p, &ng, [&dpdu, &dpdv, &d.u, &d.v, &s, &t]).to_vec();
            globals.extend([("I", &p[..]), ("Cs", &cs[..])]);
            let (moved, turned, ci, oi, _) = shade(disp, &grid, &globals, &[], report, &mut lit);
            [ci, oi].into_iter().flatten().for_each(buffers::give);
            if let Some(nn) = turned {
                buffers::give(std::mem::replace(&mut shading_normal, nn));
            }
            match (a.displaces(), moved) {
                (true, Some(moved)) => {
                    check_bound(
                        disp,
                        &p,
                        &moved,
                        a.displacement_bound.0 * stretch(&m),
                        report,
                    );
                    buffers::give(std::mem::replace(&mut p, moved));
                    let displaced = displaced_normals(&p, &ng, d.nu, d.nv, rows);
                    buffers::give(std::mem::replace(&mut ng, displaced));
                }
                (_, moved) => moved.into_iter().for_each(buffers::give),
            }
        }
        let (eye, channels) = match stage {
            Stage::Displaced | Stage::Primitive(_) => {
                let (ci, oi, aov) = match stage {
                    Stage::Primitive(channels) => {
                        // A varying `Cs` or `Os` given with the primitive, else its
                        // attributes.
                        let given = |name: &str, attribute: Vec<f32>| match vars
                            .iter()
                            .find(|(v, comps, _)| *v == name && *comps == 3)
                        {
                            Some((_, _, values)) => {
                                buffers::give(attribute);
                                buffers::copy(values)
                            }
                            None => attribute,
                        };
                        let comps: usize = channels.iter().map(|c| c.comps).sum();
                        (given("Cs", cs), given("Os", os), vec![0.0; comps * n])
                    }
                    _ => {
                        [cs, os].into_iter().for_each(buffers::give);
                        (Vec::new(), Vec::new(), Vec::new())
                    }
                };
                let spent = [shading_normal, dpdu, dpdv, s, t];
                spent
                    .into_iter()
                    .chain(vars.into_iter().map(|(_, _, values)| values))
                    .chain([std::mem::take(&mut grid.du), std::mem::take(&mut grid.dv)])
                    .for_each(buffers::give);
                report.merge(std::mem::take(&mut lit.report));
                return Surfaced {
                    p,
                    ng,
                    ci,
                    oi,
                    aov,
                    sighted: None,
                };
            }
            Stage::Shaded(eye, channels) => (eye, channels),
        };
        let mut sighted = None;
        if let Eye::Camera(Some(hides)) = eye {
            if crate::rays::casts_rays(prim) && !writes(prim.surface, "P") && a.cull.any() {
                // Where the points will be sampled: stitched to coarser neighbours.
                let mut stitched = buffers::copy(&p);
                stitch::apply(&mut stitched, d.nu, d.nv, snaps);
                let placed = Placed {
                    nu: d.nu,
                    nv: d.nv,
                    rows,
                    p: &stitched,
                    ng: &ng,
                    ring: [Some(prim.surface), a.atmosphere.as_ref()]
                        .into_iter()
                        .flatten()
                        .chain(prim.lights.iter().map(|l| &l.instance))
                        .any(|i| i.shader.reads_neighbours()),
                };
                // The far side of a shell only on a grid of one block, a piece of it.
                let shell = prim.shell.filter(|_| rows == d.nv);
                let (hidden, seen) = self.hidden_points(&placed, a, shell, hides);
                (grid.hidden, sighted) = (hidden, Some(seen));
                buffers::give(stitched);
            }
        }
        // `I` runs from the eye, at the camera's origin, or from each ray's origin.
        let incident = match eye {
            Eye::Camera(_) => None,
            Eye::Rays(origins) => {
                let mut i = buffers::take(3 * n);
                for (k, x) in i.iter_mut().enumerate() {
                    *x = p[k] - origins[k];
                }
                Some(i)
            }
        };
        let globals: [(&str, &[f32]); 14] = [
            ("P", &p),
            ("N", &shading_normal),
            ("Ng", &ng),
            ("I", incident.as_deref().unwrap_or(&p)),
            ("dPdu", &dpdu),
            ("dPdv", &dpdv),
            ("u", &d.u),
            ("v", &d.v),
            ("s", &s),
            ("t", &t),
            ("Cs", &cs),
            ("Os", &os),
            ("Ci", &cs),
            ("Oi", &os),
        ];
        let (moved, turned, ci, oi, outputs) =
            shade(prim.surface, &grid, &globals, channels, report, &mut lit);
        turned.into_iter().for_each(buffers::give);
        let (mut ci, mut oi) = (
            ci.unwrap_or_else(|| buffers::copy(&cs)),
            oi.unwrap_or_else(|| buffers::copy(&os)),
        );
        if let Some(atmosphere) = &a.atmosphere {
            let at = moved.as_deref().unwrap_or(&p);
            let globals: [(&str, &[f32]); 4] = [
                ("P", at),
                ("I", incident.as_deref().unwrap_or(at)),
                ("Ci", &ci),
                ("Oi", &oi),
            ];
            let (at, normal, c, o, _) = shade(atmosphere, &grid, &globals, &[], report, &mut lit);
            [at, normal].into_iter().flatten().for_each(buffers::give);
            if let Some(c) = c {
                buffers::give(std::mem::replace(&mut ci, c));
            }
            if let Some(o) = o {
                buffers::give(std::mem::replace(&mut oi, o));
            }
        }
        report.merge(std::mem::take(&mut lit.report));
        // The displays' variables: the final colour and opacity, else what the surface
        // shader left, else the globals it was given.
        let mut aov = Vec::with_capacity(width(channels) * n);
        for (c, output) in channels.iter().zip(outputs) {
            let given = globals.iter().find(|(name, _)| *name == c.name);
            let values = match c.name.as_str() {
                "Ci" => Some(ci.clone()),
                "Oi" => Some(oi.clone()),
                "du" => Some(du.clone()),
                "dv" => Some(dv.clone()),
                _ => output.or_else(|| given.map(|(_, v)| v[..c.comps.min(3) * n].to_vec())),
            };
            let mut values = values.unwrap_or_default();
            values.resize(c.comps * n, 0.0);
            aov.extend(values);
        }
        let p = match moved {
            Some(moved) => {
                buffers::give(p);
                moved
            }
            None => p,
        };
        let spent = [shading_normal, dpdu, dpdv, s, t, cs, os];
        spent
            .into_iter()
            .chain(incident)
            .chain(vars.into_iter().map(|(_, _, values)| values))
            .chain([std::mem::take(&mut grid.du), std::mem::take(&mut grid.dv)])
            .for_each(buffers::give);
        Surfaced {
            p,
            ng,
            ci,
            oi,
            aov,
            sighted,
        }
    }

    /// The grid's `n` points (3 planes of camera space) in raster space, and whether each
    /// lies within the clipping range at a raster position (a displacement can make a
    /// point NaN or infinite): once per point, not once per corner.
    pub(crate) fn rastered(&self, p: &[f32], n: usize) -> (Vec<Point3>, Vec<bool>) {
        let raster: Vec<Point3> = (0..n)
            .map(|i| {
                self.camera
                    .to_raster(Point3::new(p[i], p[n + i], p[2 * n + i]))
            })
            .collect();
        let placed = raster
            .iter()
            .map(|c| {
                c.z > self.camera.near
                    && c.z <= self.camera.far
                    && c.x.is_finite()
                    && c.y.is_finite()
            })
            .collect();
        (raster, placed)
    }

    /// Whether the micropolygon of corners `k` can be seen at all: its corners placed
    /// (`rastered`), facing the eye on a one-sided surface, and not beyond a clipping
    /// plane; `p` and `ng` are the grid's points and normals in camera space.
    pub(crate) fn could_show(
        &self,
        k: [usize; 4],
        placed: &[bool],
        (p, ng): (&[f32], &[f32]),
        a: &Attributes,
    ) -> bool {
        let n = placed.len();
        let at = |v: &[f32], i: usize| [v[i], v[n + i], v[2 * n + i]];
        let in_depth = k.iter().all(|x| placed[*x]);
        let facing = a.two_sided() || self.faces_eye(at(p, k[0]), at(ng, k[0]));
        let kept = self.camera.clipping_planes.is_empty() || {
            let c = k.iter().fold([0.0f32; 3], |a, x| {
                let q = at(p, *x);
                [a[0] + q[0] / 4.0, a[1] + q[1] / 4.0, a[2] + q[2] / 4.0]
            });
            !self.camera.clipped(Point3::new(c[0], c[1], c[2]))
        };
        in_depth && facing && kept
    }

    /// Whether a surface at camera-space point `q` of normal `n` faces the eye: its normal
    /// against the line from the eye (the view direction, `+z`, under an orthographic
    /// projection).
    fn faces_eye(&self, q: [f32; 3], n: [f32; 3]) -> bool {
        let d = if self.camera.perspective() {
            q
        } else {
            [0.0, 0.0, 1.0]
        };
        d[0] * n[0] + d[1] * n[1] + d[2] * n[2] <= 0.0
    }

    /// Per micropolygon of a solid's grid, whether it faces the eye, by its normal at its
    /// middle (the mean of its corners'): an edge-on one's corners may disagree.
    fn fronts(&self, (nu, nv): (usize, usize), (p, ng): (&[f32], &[f32])) -> Vec<bool> {
        let n = nu * nv;
        let mean = |v: &[f32], k: &[usize; 4]| -> [f32; 3] {
            std::array::from_fn(|c| k.iter().map(|x| v[c * n + x]).sum::<f32>() * 0.25)
        };
        (0..nv - 1)
            .flat_map(|j| (0..nu - 1).map(move |i| corners_of(nu, i, j)))
            .map(|k| self.faces_eye(mean(p, &k), mean(ng, &k)))
            .collect()
    }

    /// The grid in raster space, with the micropolygons that can be seen marked (none
    /// joins two blocks of `rows` rows). Generic as `shade` is.
    #[inline(always)]
    fn finish<const WIDE: bool>(
        &self,
        d: &Diced,
        rows: usize,
        (p, ng): (&[f32], &[f32]),
        (ci, oi): (Vec<f32>, Vec<f32>),
        a: &Attributes,
        sighted: Option<Sighted>,
    ) -> ShadedGrid {
        let (nu, nv) = (d.nu, d.nv);
        let (raster, known) = match sighted {
            Some(Sighted { raster, can_show }) => (raster, Ok(can_show)),
            None => {
                let (raster, placed) = self.rastered(p, nu * nv);
                (raster, Err(placed))
            }
        };
        let mut seen = Vec::with_capacity((nu - 1) * (nv - 1));
        const NONE: [f32; 4] = [f32::MAX, f32::MAX, f32::MIN, f32::MIN];
        let mut bound = NONE;
        let mut near = f32::INFINITY;
        let mut row_bounds = Vec::with_capacity(nv - 1);
        let mut row_near = Vec::with_capacity(nv - 1);
        for j in 0..nv - 1 {
            let mut row = NONE;
            let mut row_z = f32::INFINITY;
            for i in 0..nu - 1 {
                let k = corners_of(nu, i, j);
                let visible = match &known {
                    Ok(can_show) => can_show[j * (nu - 1) + i],
                    Err(placed) => (j + 1) % rows != 0 && self.could_show(k, placed, (p, ng), a),
                };
                if visible {
                    // `less` and `more`, not `min` and `max`: a visible micropolygon's corners
                    // are placed, none of them NaN.
                    for x in k {
                        let c = raster[x];
                        row = [
                            less(row[0], c.x),
                            less(row[1], c.y),
                            more(row[2], c.x),
                            more(row[3], c.y),
                        ];
                        row_z = less(row_z, c.z);
                    }
                }
                seen.push(visible);
            }
            bound = [
                bound[0].min(row[0]),
                bound[1].min(row[1]),
                bound[2].max(row[2]),
                bound[3].max(row[3]),
            ];
            near = near.min(row_z);
            row_bounds.push(row);
            row_near.push(row_z);
        }
        let opaque = oi.iter().all(|o| *o >= 1.0);
        ShadedGrid {
            nu,
            nv,
            raster,
            ci,
            oi: if opaque { Vec::new() } else { oi },
            seen,
            constant: a.interpolation == Interpolation::Constant,
            matte: a.matte,
            bound,
            row_bounds,
            row_near,
            near,
            aov: Vec::new(),
            trim: None,
            solid: a.solid.map(|leaf| (leaf, self.fronts((nu, nv), (p, ng)))),
        }
    }
}
