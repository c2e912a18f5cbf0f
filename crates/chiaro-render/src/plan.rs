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

/// Points along each parameter direction used to measure a piece on screen.
const MEASURE: usize = 6;

/// A piece waiting in the planner: how many eye-plane splits made it (culled past the
/// limit), and its share of the primitive's lattice once known (micropolygons across `u`
/// and `v`).
type Pending = (Piece, u32, Option<(usize, usize)>);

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
enum Screen {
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

    /// Where a camera-space box is: before the near plane or beyond the far one, off the
    /// image, crossing the eye plane, or seen over a raster rectangle.
    fn screen(&self, b: &Bounds3) -> Screen {
        let camera = self.camera;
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
        let (mx, my) = self.margin;
        if !(r.max.x >= -mx && r.min.x <= w + mx && r.max.y >= -my && r.min.y <= h + my) {
            Screen::Hidden
        } else if perspective && b.min.z < EYE {
            Screen::Eye
        } else {
            Screen::Seen([r.min.x, r.min.y, r.max.x, r.max.y])
        }
    }

    /// The piece's length on screen along `u` and `v`, in pixels, measured along its
    /// edges and through its middle (with two points on each line of a bilinear patch,
    /// whose lines are straight).
    fn extent(&self, piece: &Piece, m: &Matrix4) -> (f32, f32) {
        let steps = match *piece.surface {
            Surface::Bilinear { .. } => 2,
            _ => MEASURE,
        };
        let surface = &*piece.surface;
        // The factors of the points on the lines (`Surface::along_u`): each line's own
        // parameter at every step, the others' at its three lines.
        let at = |k: usize| k as f32 / (steps - 1) as f32;
        let u = |s: f32| piece.u[0] + s * (piece.u[1] - piece.u[0]);
        let v = |t: f32| piece.v[0] + t * (piece.v[1] - piece.v[0]);
        let lines = [0.0, 0.5, 1.0];
        let (step_u, line_u): (Vec<Factors>, Vec<Factors>) = (
            (0..steps).map(|k| surface.along_u(u(at(k)))).collect(),
            lines.iter().map(|s| surface.along_u(u(*s))).collect(),
        );
        let (step_v, line_v): (Vec<Factors>, Vec<Factors>) = (
            (0..steps).map(|k| surface.along_v(v(at(k)))).collect(),
            lines.iter().map(|t| surface.along_v(v(*t))).collect(),
        );
        let raster = |fu: &Factors, fv: &Factors| {
            self.camera
                .to_raster(m.transform_point(surface.combine(fu, fv).p))
        };
        // The longest of the three lines, each the sum of its steps across the screen.
        let length = |points: Vec<Point3>| {
            points.windows(2).fold(0.0f32, |total, w| {
                total + ((w[1].x - w[0].x).powi(2) + (w[1].y - w[0].y).powi(2)).sqrt()
            })
        };
        let longest = |line: &dyn Fn(usize) -> Vec<Point3>| {
            (0..3).map(|l| length(line(l))).fold(0.0f32, f32::max)
        };
        (
            longest(&|l| step_u.iter().map(|fu| raster(fu, &line_v[l])).collect()),
            longest(&|l| step_v.iter().map(|fv| raster(&line_u[l], fv)).collect()),
        )
    }

    /// Plans a piece of primitive number `index` (the whole of it, or a face of a mesh).
    /// Pieces that dice to one micropolygon join the batch, which becomes a job when full
    /// or when a piece of another primitive or other variables comes.
    pub fn plan(&mut self, index: usize, prim: &Primitive<'_>, whole: Piece) {
        let m = prim.object_to_camera;
        let side = prim.attributes.shading_rate.max(1e-4).sqrt();
        // Each piece with, once known, its share of the primitive's lattice: a power of two
        // of micropolygons each way, measured on the first piece that is wholly in view.
        // Pieces split from it halve their share, so neighbours put their points on each
        // other's edges and no crack opens between grids.
        //
        // A flat piece that nothing displaces is the exception: its lines of constant `u`
        // or `v` are straight, so the points one grid puts on an edge lie on its
        // neighbour's edge whatever either's rate, and each piece is measured for itself.
        // A floor running from under the camera to the horizon is then diced finely only
        // where it is near, not everywhere at its nearest part's rate.
        let straight =
            matches!(*whole.surface, Surface::Bilinear { .. }) && prim.displacement.is_none();
        let mut pending: Vec<Pending> = vec![(whole, 0, None)];
        let first_job = self.jobs.len();
        // `Attribute "displacementbound"`: how far displacement may move points, grown into
        // camera space by the transformation's largest stretch.
        let grow = if prim.displacement.is_some() {
            prim.attributes.displacement_bound.0 * stretch(&m)
        } else {
            0.0
        };
        while let Some((piece, splits, lattice)) = pending.pop() {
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
                    pending.extend(piece.split(along_u).map(|p| (p, splits + 1, None)));
                    continue;
                }
                Screen::Eye => {
                    self.cull(index);
                    continue;
                }
                Screen::Seen(rect) => rect,
            };
            // A piece not yet given a lattice that spreads far beyond the image (a floor
            // from under the camera, a wall beside it) is split before it is measured:
            // its lattice would take the rate of its nearest part, out of view, and dice
            // the part in view many times too finely. Its halves off screen are culled;
            // the others are measured for themselves, and where two of them meet at
            // different rates the finer is stitched to the coarser (`stitch`).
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
            if lattice.is_none() && sprawling && width >= SMALLEST && own > 2.0 * grow {
                let (lu, lv) = self.extent(&piece, &m);
                pending.extend(piece.split(lu >= lv).map(|p| (p, splits, None)));
                continue;
            }
            // A piece still spreading that far is mostly off screen, and a rate taken from
            // its nearest part would dice millions of grids, most culled one by one: its
            // lattice is held to what a piece spanning that far on screen would take.
            let most: usize = if sprawling {
                ((2.0 * SPRAWL * w.max(h) / side) as usize).next_power_of_two()
            } else {
                1 << 16
            };
            let measured = lattice.is_none().then(|| self.extent(&piece, &m));
            let (su, sv) = lattice.unwrap_or_else(|| {
                let (lu, lv) = measured.unwrap_or_default();
                // The power of two nearest the measured rate (within √2 of it), not the
                // one above: rounding up would dice up to four times the points.
                let segments = |l: f32| {
                    let rate = (l / side).max(1.0);
                    (2f32.powf(rate.log2().round()) as usize).clamp(1, most.min(1 << 16))
                };
                (segments(lu), segments(lv))
            });
            if (su + 1) * (sv + 1) > self.grid_size && (su > 1 || sv > 1) {
                // A measured piece splits across its longer side on screen (its rates may
                // both be at their limit); a share of a lattice across its larger share.
                let along_u = match measured {
                    Some((lu, lv)) => su > 1 && (lu >= lv || sv == 1),
                    None => su >= sv,
                };
                let half = if along_u { (su / 2, sv) } else { (su, sv / 2) };
                // A flat piece is measured again, but one split ever smaller without its
                // rate falling (a point far beyond the screen) takes shares from here on,
                // so splitting ends.
                let share = (!straight || width < SMALLEST).then_some(half);
                pending.extend(piece.split(along_u).map(|p| (p, splits, share)));
                continue;
            }
            let near = b.min.z.max(self.camera.near);
            if su == 1 && sv == 1 {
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
            self.stitch(index, first_job);
        }
    }

    /// Stitches the grids of primitive `index` planned from job `first` on, where
    /// pieces measured for themselves meet at different rates.
    fn stitch(&mut self, index: usize, first: usize) {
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
        let snaps = stitch::snaps(&grids);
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
