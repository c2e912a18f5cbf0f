//! The first half of the REYES pipeline (Cook, Carpenter and Catmull 1987), before any
//! shading: bound each piece of a primitive in camera space, cull it if it is off screen,
//! split it where it crosses the eye plane or until a grid of micropolygons about
//! `ShadingRate` pixels in area fits `gridsize` points. What comes out are jobs: pieces
//! ready to dice, each with the raster rectangle and the nearest depth it can reach, so the
//! buckets can shade a job only when some of it can be seen (occlusion culling) and drop
//! its grid when the last bucket it reaches is done.
//!
//! A piece whose bound reaches the eye plane cannot be projected: it is split again, at
//! most `Option "limits" "eyesplits"` times (PRMan's eye-split limit), and culled if it
//! still reaches it then. Each such split doubles the pieces, so the limit is what keeps a
//! primitive through the eye (or displaced around it) from splitting without end.

use chiaro_geom::{Factors, Piece, Surface};
use chiaro_math::{Bounds3, Matrix4, Point3, Vector3};

use crate::camera::Camera;
use crate::reyes::Primitive;
use crate::stitch::{self, Snap};

/// The nearest camera depth a perspective bound may reach and still be projected: nearer
/// than this, a bound's raster rectangle grows beyond any use, so the piece counts as
/// crossing the eye plane.
const EYE: f32 = 1e-4;

/// PRMan's default `Option "limits" "eyesplits"`.
pub const EYE_SPLITS: u32 = 10;

/// The most eye splits a scene may ask for: every eye split can double the pieces still
/// crossing (those of a displaced surface around the eye all do), so beyond this a frame
/// would take minutes and gigabytes to plan where ten splits already cull pieces too small
/// to see.
pub const MOST_EYE_SPLITS: u32 = 16;

/// The narrowest a flat piece may be split (in its primitive's parameters) and still be
/// measured for itself.
const SMALLEST: f32 = 1.0 / (1 << 20) as f32;

/// How many times the image's width or height a piece's raster bound may span before it
/// is split to be measured in smaller parts: far enough that an object in view whose
/// bound reaches towards the camera (the tutorial's torus) keeps one lattice, close
/// enough to catch a floor or a wall running past the camera.
const SPRAWL: f32 = 8.0;

/// Points along each parameter direction used to measure a piece on screen (odd, so the
/// middle lines are among them).
const MEASURE: usize = 7;

/// Points enough for a small piece (a quarter of its surface's parameters or less across
/// either way), whose lines bend little: the pieces of ten thousand spheres are measured
/// hundreds of thousands of times, and their planning was mostly this.
const MEASURE_SMALL: usize = 3;

/// The largest share of its surface's parameters a piece measured with `MEASURE_SMALL`
/// points may span.
const SMALL: f32 = 0.25;

/// The grids a guessed rate may fill and still be split on unmeasured: a larger piece's
/// share of its ancestor's rate can be far from its own, since a rate is the largest a
/// piece's lines take. A strip of `rays_hd`'s sky sphere reaching to its pole had the
/// rate of the sphere's waist and was split across `u` into strips a tenth of a pixel
/// wide there: 37 000 grids of 8 to 64 micropolygons where 13 000 now hold the same
/// micropolygons. The pieces this large are few, and measuring them is cheap.
const MEASURED_ABOVE: usize = 16;

/// A piece waiting in the planner: how many eye-plane splits made it (culled past the
/// limit), and how its rate is found.
type Pending = (Piece, u32, Rate);

/// How a waiting piece's rate (micropolygons across `u` and `v`) is found.
#[derive(Clone, Copy, Debug)]
enum Rate {
    /// Measured on screen for itself.
    Measure,
    /// Its share of the rate of an ancestor split ever smaller without its rate falling
    /// (a point far beyond the screen): split on by it, never measured again, so
    /// splitting ends.
    Share(usize, usize),
    /// Its share of the rate its nearest measured ancestor had, split on by it: measured
    /// for itself only where that share is more than one grid holds but no more than four
    /// (a piece near the size of a few grids), or more than `MEASURED_ABOVE` grids hold,
    /// so each branch of splits is measured about once near its end, and at each split of
    /// its first few, rather than at every split. Measuring each piece that fits as well
    /// gave ten thousand spheres a tenth fewer micropolygons, but cost more time
    /// measuring than those saved.
    Guess(usize, usize),
}

/// The primitives with pieces culled at the eye-split limit, by their place in the frame's
/// list, each with how many pieces, in the order they were planned.
pub type Culled = Vec<(usize, usize)>;

/// What a job dices.
#[derive(Clone, Debug)]
pub enum Dice {
    /// A piece, its micropolygons across `u` and `v`, and the stretches of its edges to
    /// stitch to coarser neighbours.
    Grid(Piece, (usize, usize), Vec<Snap>),
    /// Pieces of one micropolygon each (a mesh's small faces), shaded together as the
    /// blocks of one grid.
    Batch(Vec<Piece>),
}

/// A piece (or batch) of a primitive to dice and shade.
#[derive(Clone, Debug)]
pub struct Job {
    /// The primitive, by its place in the frame's list.
    pub prim: usize,
    pub dice: Dice,
    /// `[x0, y0, x1, y1]` in raster space: where its micropolygons can land.
    pub rect: [f32; 4],
    /// The nearest camera depth it can reach.
    pub near: f32,
}

/// Where a camera-space box is on screen.
pub(crate) enum Screen {
    Hidden,
    /// Reaching the eye plane where it could be seen: it projects nowhere sensible, so it
    /// is split, or culled once split `eyesplits` times.
    Eye,
    Seen([f32; 4]),
}

/// The most a transformation lengthens a vector: how far a displacement bound given in
/// object space reaches in camera space.
pub fn stretch(m: &Matrix4) -> f32 {
    (0..3)
        .map(|r| (0..3).map(|c| m.m[r][c] * m.m[r][c]).sum::<f64>().sqrt())
        .fold(0.0, f64::max) as f32
}

/// Whether two pieces carry primitive variables of the same names and sizes, so their
/// grids can be put together.
fn same_vars(a: &Piece, b: &Piece) -> bool {
    a.vars.len() == b.vars.len()
        && a.vars
            .iter()
            .zip(b.vars.iter())
            .all(|(x, y)| x.name == y.name && x.kind == y.kind && x.comps == y.comps)
}

fn union(a: [f32; 4], b: [f32; 4]) -> [f32; 4] {
    [
        a[0].min(b[0]),
        a[1].min(b[1]),
        a[2].max(b[2]),
        a[3].max(b[3]),
    ]
}

/// Plans a frame's primitives into jobs, in the order they come.
pub struct Planner<'a> {
    pub camera: &'a Camera,
    /// `Option "limits" "gridsize"`: the most points a grid may have.
    pub grid_size: usize,
    /// How far beyond the image the pixel filter reaches, in pixels across and down:
    /// surfaces just outside still reach the edge pixels.
    pub margin: (f32, f32),
    /// `Option "limits" "eyesplits"`: how often a piece crossing the eye plane is split
    /// before it is culled.
    pub eye_splits: u32,
    pub jobs: Vec<Job>,
    /// The primitives with pieces culled at the eye-split limit: the renderer warns once
    /// for each.
    pub culled: Culled,
    /// The batch of one-micropolygon pieces being filled.
    batch: Option<Job>,
}

/// Where a camera-space box is: before the near plane or beyond the far one, off the
/// image (and the `margin` a pixel filter reaches beyond it), crossing the eye plane, or
/// seen over a raster rectangle.
pub(crate) fn screen(camera: &Camera, b: &Bounds3, margin: (f32, f32)) -> Screen {
    let perspective = camera.perspective();
    // Seen between the near and far planes (the hider drops micropolygons outside
    // them), and in perspective only in front of the eye.
    let nearest = if perspective {
        camera.near.max(f32::MIN_POSITIVE)
    } else {
        camera.near
    };
    if b.max.z < nearest || b.min.z > camera.far {
        return Screen::Hidden;
    }
    let corners = b.corners();
    let wholly_clipped = camera
        .clipping_planes
        .iter()
        .any(|(at, n)| corners.iter().all(|c| (*c - *at).dot(*n) > 0.0));
    if wholly_clipped {
        return Screen::Hidden;
    }
    // Only the part of the box between those planes can be seen, and its corners
    // project: a box crossing the eye plane is culled here when what of it is in front
    // is off the image (beside or behind the camera), and only split when not.
    let seen = Bounds3 {
        min: Point3::new(b.min.x, b.min.y, b.min.z.max(nearest)),
        max: Point3::new(b.max.x, b.max.y, b.max.z.min(camera.far)),
    };
    let r = seen
        .corners()
        .iter()
        .fold(Bounds3::EMPTY, |r, c| r.union_point(camera.to_raster(*c)));
    let (w, h) = (camera.xres as f32, camera.yres as f32);
    let (mx, my) = margin;
    if !(r.max.x >= -mx && r.min.x <= w + mx && r.max.y >= -my && r.min.y <= h + my) {
        Screen::Hidden
    } else if perspective && b.min.z < EYE {
        Screen::Eye
    } else {
        Screen::Seen([r.min.x, r.min.y, r.max.x, r.max.y])
    }
}

impl<'a> Planner<'a> {
    pub fn new(
        camera: &'a Camera,
        grid_size: usize,
        margin: (f32, f32),
        eye_splits: u32,
    ) -> Planner<'a> {
        Planner {
            camera,
            grid_size,
            margin,
            eye_splits,
            jobs: Vec::new(),
            culled: Vec::new(),
            batch: None,
        }
    }

    /// The jobs, the last batch included, and the primitives with pieces culled at the
    /// eye-split limit.
    pub fn finish(mut self) -> (Vec<Job>, Culled) {
        self.jobs.extend(self.batch.take());
        (self.jobs, self.culled)
    }

    /// Counts a piece of primitive `index` culled at the eye-split limit.
    fn cull(&mut self, index: usize) {
        match self.culled.last_mut() {
            Some((prim, pieces)) if *prim == index => *pieces += 1,
            _ => self.culled.push((index, 1)),
        }
    }

    /// The piece's bound in camera space.
    fn camera_bound(&self, piece: &Piece, m: &Matrix4) -> Bounds3 {
        piece
            .bound()
            .corners()
            .iter()
            .fold(Bounds3::EMPTY, |b, c| b.union_point(m.transform_point(*c)))
    }

    /// Where a camera-space box is, its pixel filter's `margin` counted (`screen`).
    fn screen(&self, b: &Bounds3) -> Screen {
        screen(self.camera, b, self.margin)
    }

    /// Plans a piece of primitive number `index` (the whole of it, or a face of a mesh).
    /// Pieces that dice to one micropolygon join the batch, which becomes a job when full
    /// or when a piece of another primitive or other variables comes.
    pub fn plan(&mut self, index: usize, prim: &Primitive<'_>, whole: Piece) {
        let m = prim.object_to_camera;
        let side = prim.attributes.shading_rate.max(1e-4).sqrt();
        // Pieces are measured for themselves near the size of a grid (`Rate`), so a
        // grid's micropolygons are about `ShadingRate` on screen wherever it is (the part
        // of a sphere facing the eye and its limb, a floor near and far), at a power of
        // two of micropolygons each way.
        // Where two grids meet at different rates, the finer is stitched to the coarser
        // (`stitch`), across splits and across a closed surface's seam. A flat piece that
        // nothing displaces needs no stitching: its lines of constant `u` or `v` are
        // straight, so the points one grid puts on an edge lie on its neighbour's edge.
        //
        // A piece that displacement moves is measured as if it were turned at least 60
        // degrees towards the eye (`Measure::upright`): its bumps can face the eye where
        // the surface under them does not, and a piece seen edge-on at a limb, measured as
        // the screen shows it, would be diced too coarsely along the eye for them. Its
        // bumps would stand as facets on the silhouette, their normals
        // (`calculatenormal`) taken across too few points. `Attribute "dice"
        // "rasterorient" 0` (PRMan's, for baking) measures every piece as if it faced the
        // eye, so a wall seen edge-on is diced as finely as one seen square.
        let moved = prim.moves();
        let straight = matches!(*whole.surface, Surface::Bilinear { .. }) && !moved;
        // Seams are looked for only where there is stitching (not on a mesh's million
        // flat faces).
        let closed = if straight {
            [false, false]
        } else {
            whole.surface.closed()
        };
        let single = |m: &Matrix4| m.m.map(|row| row.map(|x| x as f32));
        let measure = Measure {
            raster: single(&(m * self.camera.raster_from_camera)),
            upright: match (prim.attributes.cull.raster_orient, moved) {
                (false, _) => Some(1.0),
                (true, true) => Some(UPRIGHT),
                (true, false) => None,
            }
            .map(|least| (single(&m), single(&self.camera.raster_from_camera), least)),
        };
        let mut pending: Vec<Pending> = vec![(whole, 0, Rate::Measure)];
        let first_job = self.jobs.len();
        // `Attribute "displacementbound"`: how far displacement may move points, grown into
        // camera space by the transformation's largest stretch.
        let grow = if prim.may_move() {
            prim.attributes.displacement_bound.0 * stretch(&m)
        } else {
            0.0
        };
        while let Some((piece, splits, rate)) = pending.pop() {
            let mut b = self.camera_bound(&piece, &m);
            if grow > 0.0 {
                let g = Vector3::new(grow, grow, grow);
                b = Bounds3 {
                    min: b.min + -g,
                    max: b.max + g,
                };
            }
            let rect = match self.screen(&b) {
                Screen::Hidden => continue,
                Screen::Eye if splits < self.eye_splits => {
                    let along_u = (piece.u[1] - piece.u[0]) >= (piece.v[1] - piece.v[0]);
                    pending.extend(piece.split(along_u).map(|p| (p, splits + 1, Rate::Measure)));
                    continue;
                }
                Screen::Eye => {
                    self.cull(index);
                    continue;
                }
                Screen::Seen(rect) => rect,
            };
            // A piece that spreads far beyond the image (a floor from under the camera, a
            // wall beside it) is split before it is measured: its rate would be that of
            // its nearest part, out of view, and dice the part in view many times too
            // finely. Its halves off screen are culled; the others are measured for
            // themselves.
            //
            // Splitting shrinks the piece's own bound but not the displacement bound around
            // it, so a piece no larger than that is spread as far as its halves would be
            // (a displaced surface beside the eye), and is measured as it is.
            let (w, h) = (self.camera.xres as f32, self.camera.yres as f32);
            let sprawling = rect[2] - rect[0] > SPRAWL * w || rect[3] - rect[1] > SPRAWL * h;
            let width = (piece.u[1] - piece.u[0]).min(piece.v[1] - piece.v[0]);
            let own = (b.max.x - b.min.x)
                .max(b.max.y - b.min.y)
                .max(b.max.z - b.min.z)
                - 2.0 * grow;
            let shared = matches!(rate, Rate::Share(..));
            if !shared && sprawling && width >= SMALLEST && own > 2.0 * grow {
                let (lu, lv) = measure.extent(&piece);
                pending.extend(piece.split(lu >= lv).map(|p| (p, splits, Rate::Measure)));
                continue;
            }
            // A piece still spreading that far is mostly off screen, and a rate taken from
            // its nearest part would dice millions of grids, most culled one by one: its
            // rate is held to what a piece spanning that far on screen would take.
            let most: usize = if sprawling {
                ((2.0 * SPRAWL * w.max(h) / side) as usize).next_power_of_two()
            } else {
                1 << 16
            };
            let too_big = |(su, sv): (usize, usize)| {
                (su + 1) * (sv + 1) > self.grid_size && (su > 1 || sv > 1)
            };
            let many_grids =
                |(su, sv): (usize, usize)| (su + 1) * (sv + 1) > MEASURED_ABOVE * self.grid_size;
            // The power of two nearest a measured rate (within √2 of it), not the one
            // above: rounding up would dice up to four times the points.
            let segments = |l: f32| {
                let rate = (l / side).max(1.0);
                (2f32.powf(rate.log2().round()) as usize).clamp(1, most.min(1 << 16))
            };
            let ((su, sv), measured) = match rate {
                Rate::Share(su, sv) => ((su, sv), None),
                Rate::Guess(su, sv)
                    if !too_big((su, sv))
                        || (too_big((su / 2, sv / 2)) && !many_grids((su, sv))) =>
                {
                    ((su, sv), None)
                }
                Rate::Measure | Rate::Guess(..) => {
                    let (lu, lv) = measure.extent(&piece);
                    ((segments(lu), segments(lv)), Some((lu, lv)))
                }
            };
            if too_big((su, sv)) {
                // A measured piece splits across its longer side on screen (its rates may
                // both be at their limit); a share of a lattice across its larger share.
                let along_u = match measured {
                    Some((lu, lv)) => su > 1 && (lu >= lv || sv == 1),
                    None => su >= sv,
                };
                let half = if along_u { (su / 2, sv) } else { (su, sv / 2) };
                // The halves take halves of the rate, and are measured again near the size
                // of a few grids (`Rate::Guess`).
                let next = if width < SMALLEST {
                    Rate::Share(half.0, half.1)
                } else {
                    Rate::Guess(half.0, half.1)
                };
                pending.extend(piece.split(along_u).map(|p| (p, splits, next)));
                continue;
            }
            // A job nothing may cull (`Attribute "cull" "hidden" 0`) is nearer than all.
            let near = match prim.attributes.cull.hidden {
                true => b.min.z.max(self.camera.near),
                false => f32::NEG_INFINITY,
            };
            // A batch is not stitched: only a whole primitive (a mesh's small face) or a
            // piece with straight edges joins one.
            let whole = piece.u == [0.0, 1.0] && piece.v == [0.0, 1.0];
            if su == 1 && sv == 1 && (straight || whole) {
                self.batch_up(index, piece, rect, near);
            } else {
                self.jobs.push(Job {
                    prim: index,
                    dice: Dice::Grid(piece, (su, sv), Vec::new()),
                    rect,
                    near,
                });
            }
        }
        if !straight {
            self.stitch(index, first_job, closed);
        }
    }

    /// Stitches the grids of primitive `index` planned from job `first` on, where
    /// pieces measured for themselves meet at different rates, across splits and across
    /// the seams where the surface is `closed`.
    fn stitch(&mut self, index: usize, first: usize, closed: [bool; 2]) {
        let mine: Vec<usize> = (first..self.jobs.len())
            .filter(|k| self.jobs[*k].prim == index && matches!(self.jobs[*k].dice, Dice::Grid(..)))
            .collect();
        let grids: Vec<stitch::Diced<'_>> = mine
            .iter()
            .filter_map(|k| match &self.jobs[*k].dice {
                Dice::Grid(piece, segments, _) => Some(stitch::Diced {
                    piece,
                    segments: *segments,
                }),
                Dice::Batch(_) => None,
            })
            .collect();
        let snaps = stitch::snaps(&grids, closed);
        for (k, found) in mine.into_iter().zip(snaps) {
            if let Dice::Grid(_, _, snaps) = &mut self.jobs[k].dice {
                *snaps = found;
            }
        }
    }

    /// Adds a one-micropolygon piece to the batch.
    fn batch_up(&mut self, index: usize, piece: Piece, rect: [f32; 4], near: f32) {
        if let Some(job) = &mut self.batch {
            if let Dice::Batch(pieces) = &mut job.dice {
                if job.prim == index
                    && 4 * pieces.len() < self.grid_size
                    && same_vars(&pieces[0], &piece)
                {
                    pieces.push(piece);
                    job.rect = union(job.rect, rect);
                    job.near = job.near.min(near);
                    return;
                }
            }
        }
        self.jobs.extend(self.batch.replace(Job {
            prim: index,
            dice: Dice::Batch(vec![piece]),
            rect,
            near,
        }));
    }
}

/// The matrices a piece is measured with, in single precision (all a rate rounded to a
/// power of two needs): object to raster space, and for a piece measured upright, object
/// to camera and camera to raster space and the least share of its length turned square
/// to the eye a step counts.
struct Measure {
    raster: Single,
    upright: Option<(Single, Single, f32)>,
}

/// A transformation matrix in single precision.
type Single = [[f32; 4]; 4];

/// The point `q · m` with the homogeneous divide.
fn transform(m: &Single, q: [f32; 3]) -> [f32; 3] {
    let c = |k: usize| q[0] * m[0][k] + q[1] * m[1][k] + q[2] * m[2][k] + m[3][k];
    let w = c(3);
    let w = if w != 0.0 { 1.0 / w } else { 1.0 };
    [c(0) * w, c(1) * w, c(2) * w]
}

/// How much of a step's length, seen square on, counts at least for a piece that
/// displacement moves: the cosine of 60 degrees.
const UPRIGHT: f32 = 0.5;

impl Measure {
    /// The piece's length on screen along `u` and `v`, in pixels: the longest of its two
    /// edges and its middle line each way, measured through a lattice of points on it
    /// (three each way on a bilinear patch, whose lines are straight, or a small piece).
    /// Where the piece is measured `upright`, a step counts at least its share of the
    /// length it would have on screen turned square to the eye where it is.
    fn extent(&self, piece: &Piece) -> (f32, f32) {
        let small = (piece.u[1] - piece.u[0]).max(piece.v[1] - piece.v[0]) <= SMALL;
        let n = match *piece.surface {
            Surface::Bilinear { .. } => MEASURE_SMALL,
            _ if small => MEASURE_SMALL,
            _ => MEASURE,
        };
        let surface = &*piece.surface;
        let at = |k: usize| k as f32 / (n - 1) as f32;
        // The factors of the lattice's columns and rows (`Surface::along_u`), and its
        // points in raster space (and camera space to measure upright). Arrays, not
        // vectors: every piece of a primitive is measured, and allocating them was a tenth
        // of planning ten thousand spheres.
        let (mut fu, mut fv) = ([Factors::default(); MEASURE], [Factors::default(); MEASURE]);
        for k in 0..n {
            fu[k] = surface.along_u(piece.u[0] + at(k) * (piece.u[1] - piece.u[0]));
            fv[k] = surface.along_v(piece.v[0] + at(k) * (piece.v[1] - piece.v[0]));
        }
        let mut raster = [[[0.0f32; 3]; MEASURE]; MEASURE];
        let mut camera = [[[0.0f32; 3]; MEASURE]; MEASURE];
        for j in 0..n {
            for i in 0..n {
                let q = surface.combine(&fu[i], &fv[j]).p;
                raster[j][i] = transform(&self.raster, [q.x, q.y, q.z]);
                if let Some((to_camera, _, _)) = &self.upright {
                    camera[j][i] = transform(to_camera, [q.x, q.y, q.z]);
                }
            }
        }
        let across =
            |a: [f32; 3], b: [f32; 3]| ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
        let step = |(j0, i0): (usize, usize), (j1, i1): (usize, usize)| {
            let flat = across(raster[j0][i0], raster[j1][i1]);
            let Some((_, to_raster, least)) = &self.upright else {
                return flat;
            };
            // The step's length in camera space, laid across the view at its middle.
            let (a, b) = (camera[j0][i0], camera[j1][i1]);
            let d = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2) + (b[2] - a[2]).powi(2)).sqrt();
            let mid = [
                (a[0] + b[0]) * 0.5,
                (a[1] + b[1]) * 0.5,
                (a[2] + b[2]) * 0.5,
            ];
            let square = across(
                transform(to_raster, mid),
                transform(to_raster, [mid[0] + d, mid[1], mid[2]]),
            );
            flat.max(least * square)
        };
        let lines = [0, n / 2, n - 1];
        let longest =
            |length: &dyn Fn(usize) -> f32| lines.map(length).into_iter().fold(0.0f32, f32::max);
        (
            longest(&|j| (1..n).map(|i| step((j, i - 1), (j, i))).sum()),
            longest(&|i| (1..n).map(|j| step((j - 1, i), (j, i))).sum()),
        )
    }
}
