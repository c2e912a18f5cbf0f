//! The gather at one shading point: the octree's disks and far clusters are drawn into a
//! small cube of texels around the point with a depth test, and the texels inside the cone
//! are summed with cosine weights (Christensen 2008, as in Aqsis's microbuffer variant).
//!
//! The cube is laid out in the shading point's own frame, +z along the normal, rather than
//! on the world axes: the horizon then runs along texel edges (for even resolutions), so a
//! hemisphere is made of whole texels and the cosine weights sum to π closely, and the face
//! behind the surface never holds a counted texel.
//!
//! Each texel keeps the coverage of what it sees, not just a hit: a splat adds to the
//! texels about its direction fractions that sum, weighted by their solid angles, to its
//! own solid angle, so a far disk a hundredth of a texel covers a hundredth of one rather
//! than all or nothing. Coverage adds (the disks tiling one surface do not overlap, so
//! their shares must sum, not compound as independent layers would) up to full; past that,
//! what is nearer keeps its share and what lies behind loses it, which is the depth test
//! in fractional form.

use std::f32::consts::{FRAC_PI_2, PI};

use chiaro_math::{Point3, Vector3};

use super::octree::{Element, Octree, MAX_DEPTH};

/// Which faces of a disk occlude.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Sides {
    Front,
    Back,
    Both,
}

impl Sides {
    fn allows(self, front: bool) -> bool {
        match self {
            Sides::Front => front,
            Sides::Back => !front,
            Sides::Both => true,
        }
    }

    fn occluding(self, front: f32, back: f32) -> f32 {
        match self {
            Sides::Front => front,
            Sides::Back => back,
            Sides::Both => front + back,
        }
    }
}

/// The settings of one gather, the parameters of `occlusion()` and `indirectdiffuse()`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Gather {
    /// Texels along a cube face side (Aqsis's "microbufres").
    pub resolution: usize,
    /// A node whose solid angle from the point is below this is taken whole.
    pub maxsolidangle: f32,
    /// Radians about the normal. Beyond π/2 the cosine weight is zero, so a wider cone is
    /// the hemisphere.
    pub coneangle: f32,
    pub maxdist: f32,
    /// Offset of the point along the normal before gathering.
    pub bias: f32,
    pub sides: Sides,
    /// False for occlusion only, which skips evaluating the clusters' light.
    pub colour: bool,
}

impl Default for Gather {
    fn default() -> Gather {
        Gather {
            resolution: 10,
            maxsolidangle: 0.05,
            coneangle: FRAC_PI_2,
            maxdist: f32::INFINITY,
            bias: 0.0,
            sides: Sides::Both,
            colour: false,
        }
    }
}

/// What a gather saw.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Seen {
    /// Cosine-weighted fraction of the cone covered, 0..1.
    pub occlusion: f32,
    /// Cosine-weighted mean over the cone of the radiosity seen, 0 where open: what
    /// `indirectdiffuse()` returns.
    pub radiosity: [f32; 3],
    /// Cosine-weighted mean direction of the uncovered texels (bent normal), unit, or the
    /// normal where none is open.
    pub open: Vector3,
}

/// A cube of texels reused from point to point: allocate one per thread, not per call, so
/// that a gather allocates nothing.
pub(crate) struct Microbuffer {
    resolution: usize,
    /// Central direction of each texel in the shading point's frame, unit.
    direction: Vec<[f32; 3]>,
    solid_angle: Vec<f32>,
    /// Angular radius of the disc of the texel's solid angle.
    radius: Vec<f32>,
    /// Largest texel solid angle and radius: a disk smaller than the largest texel is
    /// splatted even when near, since the texels' central rays would alias it.
    largest: f32,
    widest: f32,
    /// The cone the weights below are for; NaN before the first gather.
    cone: f32,
    /// Solid angle × cosine inside the cone, 0 outside.
    weight: Vec<f32>,
    /// Texels with weight, the only ones summed or traced.
    active: Vec<u32>,
    total: f32,
    depth: Vec<f32>,
    cover: Vec<f32>,
    /// Radiosity × coverage.
    light: Vec<[f32; 3]>,
    /// The counted texels one splat touches and their unscaled shares of it.
    shares: Vec<(u32, f32)>,
}

impl Microbuffer {
    pub fn new(resolution: usize) -> Microbuffer {
        let res = resolution.max(1);
        let texels = 6 * res * res;
        let mut direction = Vec::with_capacity(texels);
        let mut solid_angle = Vec::with_capacity(texels);
        let edge = |i: usize| i as f32 / res as f32 * 2.0 - 1.0;
        let corner = |u: f32, v: f32| (u * v).atan2((1.0 + u * u + v * v).sqrt());
        for face in 0..6 {
            let (a, s) = (face / 2, if face % 2 == 0 { 1.0 } else { -1.0 });
            for j in 0..res {
                for i in 0..res {
                    let (u0, u1, v0, v1) = (edge(i), edge(i + 1), edge(j), edge(j + 1));
                    let (u, v) = (0.5 * (u0 + u1), 0.5 * (v0 + v1));
                    let mut d = [0.0; 3];
                    d[a] = s;
                    d[(a + 1) % 3] = u;
                    d[(a + 2) % 3] = v;
                    let l = (1.0 + u * u + v * v).sqrt();
                    direction.push([d[0] / l, d[1] / l, d[2] / l]);
                    solid_angle
                        .push(corner(u1, v1) - corner(u0, v1) - corner(u1, v0) + corner(u0, v0));
                }
            }
        }
        let radius: Vec<f32> = solid_angle.iter().map(|o| (o / PI).sqrt()).collect();
        Microbuffer {
            resolution: res,
            largest: solid_angle.iter().copied().fold(0.0, f32::max),
            widest: radius.iter().copied().fold(0.0, f32::max),
            direction,
            solid_angle,
            radius,
            cone: f32::NAN,
            weight: vec![0.0; texels],
            active: Vec::with_capacity(texels),
            total: 0.0,
            depth: vec![f32::INFINITY; texels],
            cover: vec![0.0; texels],
            light: vec![[0.0; 3]; texels],
            shares: Vec::with_capacity(texels),
        }
    }

    fn set_cone(&mut self, cone: f32) {
        if cone == self.cone {
            return;
        }
        self.cone = cone;
        let cos = cone.cos();
        self.active.clear();
        self.total = 0.0;
        for (i, d) in self.direction.iter().enumerate() {
            let w = if d[2] > 0.0 && d[2] >= cos {
                self.solid_angle[i] * d[2]
            } else {
                0.0
            };
            self.weight[i] = w;
            if w > 0.0 {
                self.active.push(i as u32);
                self.total += w;
            }
        }
    }

    fn clear(&mut self) {
        self.depth.fill(f32::INFINITY);
        self.cover.fill(0.0);
        self.light.fill([0.0; 3]);
    }

    fn texel(&self, c: [f32; 3]) -> usize {
        let (a, face, m) = face_of(c);
        let res = self.resolution;
        let cell = |t: f32| (((t / m + 1.0) * 0.5 * res as f32) as usize).min(res - 1);
        (face * res + cell(c[(a + 2) % 3])) * res + cell(c[(a + 1) % 3])
    }

    /// Adds coverage `a` of something at `depth` giving `light` to texel `i`.
    fn deposit(&mut self, i: usize, a: f32, depth: f32, light: [f32; 3]) {
        let c = self.cover[i];
        let l = &mut self.light[i];
        if depth < self.depth[i] {
            self.depth[i] = depth;
            let total = (c + a).min(1.0);
            let keep = if c > 0.0 { (total - a) / c } else { 0.0 };
            for (l, b) in l.iter_mut().zip(light) {
                *l = a * b + keep * *l;
            }
            self.cover[i] = total;
        } else {
            let take = a.min(1.0 - c);
            if take > 0.0 {
                for (l, b) in l.iter_mut().zip(light) {
                    *l += take * b;
                }
                self.cover[i] = c + take;
            }
        }
    }

    /// Draws something of solid angle `omega` seen in unit direction `c` (the point's
    /// frame) at `depth` as a disc, its edge softened by a ramp [`SOFTNESS`] texels wide
    /// and its coverage scaled so that what it adds over the texels is its solid angle.
    fn splat(&mut self, c: [f32; 3], omega: f32, depth: f32, light: [f32; 3]) {
        let theta = (1.0 - omega / (2.0 * PI)).max(-1.0).acos();
        let radius = self.radius[self.texel(c)];
        if theta < TINY * radius {
            return self.dab(c, omega, depth, light);
        }
        let soft = SOFTNESS * radius;
        let support = (theta + soft).min(PI).cos();
        let (windows, count) = self.windows(c, theta + soft);
        let mut drawn = 0.0;
        self.shares.clear();
        for w in &windows[..count] {
            for j in w.rows.0..=w.rows.1 {
                for i in w.columns.0..=w.columns.1 {
                    let t = (w.face * self.resolution + j) * self.resolution + i;
                    let d = self.direction[t];
                    let cos = c[0] * d[0] + c[1] * d[1] + c[2] * d[2];
                    if cos <= support {
                        continue;
                    }
                    let chord = (2.0 - 2.0 * cos).max(0.0).sqrt();
                    let share = ((theta + soft - chord) / (2.0 * soft)).min(1.0);
                    if self.weight[t] > 0.0 {
                        drawn += share * self.solid_angle[t];
                        self.shares.push((t as u32, share));
                    }
                }
            }
        }
        if drawn <= 0.0 {
            return;
        }
        let scale = omega * above_the_horizon(c[2], theta) / drawn;
        for k in 0..self.shares.len() {
            let (t, share) = self.shares[k];
            self.deposit(t as usize, (share * scale).min(1.0), depth, light);
        }
    }

    /// Draws something far smaller than a texel, of solid angle `omega` in unit direction
    /// `c`, over the four texels around it, each its bilinear share: as even as a soft
    /// splat's ramp (the same sum wherever the direction falls) at four texels' cost
    /// rather than a ramp's twenty; what falls below the horizon goes to the texels above
    /// it, the direction being above it.
    fn dab(&mut self, c: [f32; 3], omega: f32, depth: f32, light: [f32; 3]) {
        if c[2] <= 0.0 {
            return;
        }
        let (a, face, m) = face_of(c);
        let res = self.resolution;
        let last = res - 1;
        let place = |t: f32| {
            let at = ((t / m + 1.0) * 0.5 * res as f32 - 0.5).clamp(0.0, last as f32);
            let low = (at as usize).min(last);
            (low, (low + 1).min(last), at - low as f32)
        };
        let (r0, r1, fr) = place(c[(a + 2) % 3]);
        let (c0, c1, fc) = place(c[(a + 1) % 3]);
        let texel = |row: usize, column: usize| (face * res + row) * res + column;
        let four = [
            (texel(r0, c0), (1.0 - fr) * (1.0 - fc)),
            (texel(r0, c1), (1.0 - fr) * fc),
            (texel(r1, c0), fr * (1.0 - fc)),
            (texel(r1, c1), fr * fc),
        ];
        let drawn: f32 = four
            .iter()
            .filter(|(t, _)| self.weight[*t] > 0.0)
            .map(|(t, share)| share * self.solid_angle[*t])
            .sum();
        if drawn <= 0.0 {
            return;
        }
        for (t, share) in four {
            if self.weight[t] > 0.0 && share > 0.0 {
                self.deposit(t, (share * omega / drawn).min(1.0), depth, light);
            }
        }
    }

    /// The texel rectangles, one per face, that a cone of half-angle `reach` about `c` may
    /// touch. On a face at distance 1 an angle δ off the direction `(u, v, 1)` spans at
    /// most about `δ (1 + u² + v²)` (the radial stretch of the projection), widened here
    /// for the tangent's growth; a face on the far side of `c`'s axis plane would need a
    /// cone over ~35°, far beyond any useful `maxsolidangle`, so it is not tried.
    fn windows(&self, c: [f32; 3], reach: f32) -> ([Window; 3], usize) {
        let res = self.resolution as f32;
        let spread = if reach < 1.2 {
            1.2 * reach.tan()
        } else {
            f32::INFINITY
        };
        let cell =
            |t: f32| (((t + 1.0) * 0.5 * res).floor().max(0.0) as usize).min(self.resolution - 1);
        let mut out = [Window::default(); 3];
        let mut count = 0;
        for a in 0..3 {
            let m = c[a].abs();
            if m < 1e-3 {
                continue;
            }
            let face = 2 * a + usize::from(c[a] < 0.0);
            let (u, v) = (c[(a + 1) % 3] / m, c[(a + 2) % 3] / m);
            let delta = spread * (1.0 + u * u + v * v);
            if u - delta > 1.0 || u + delta < -1.0 || v - delta > 1.0 || v + delta < -1.0 {
                continue;
            }
            out[count] = Window {
                face,
                columns: (cell(u - delta), cell(u + delta)),
                rows: (cell(v - delta), cell(v + delta)),
            };
            count += 1;
        }
        (out, count)
    }

    /// Intersects the central ray of each texel that may see it with a near disk at
    /// `centre` (relative to the point, in its frame, at distance `d`) of normal `normal`.
    fn trace(
        &mut self,
        centre: [f32; 3],
        normal: [f32; 3],
        reach: f32,
        d: f32,
        light: [f32; 3],
        maxdist: f32,
    ) {
        let dot = |a: [f32; 3], b: [f32; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        let along = dot(centre, normal);
        let threshold = if d > reach {
            ((reach / d).asin() + self.widest).min(PI).cos()
        } else {
            -1.0
        };
        let towards = [centre[0] / d, centre[1] / d, centre[2] / d];
        for k in 0..self.active.len() {
            let i = self.active[k] as usize;
            let dir = self.direction[i];
            if dot(dir, towards) < threshold {
                continue;
            }
            let t = along / dot(dir, normal);
            if !(t > 0.0 && t <= maxdist) {
                continue;
            }
            let off = [
                dir[0] * t - centre[0],
                dir[1] * t - centre[1],
                dir[2] * t - centre[2],
            ];
            if dot(off, off) <= reach * reach {
                self.deposit(i, 1.0, t, light);
            }
        }
    }

    fn result(&self, frame: &Frame) -> Seen {
        if self.total <= 0.0 {
            return Seen {
                open: frame.n,
                ..Seen::default()
            };
        }
        let mut occlusion = 0.0;
        let mut radiosity = [0.0; 3];
        let mut open = [0.0; 3];
        for &i in &self.active {
            let i = i as usize;
            let w = self.weight[i];
            let c = self.cover[i];
            occlusion += w * c;
            for (r, l) in radiosity.iter_mut().zip(self.light[i]) {
                *r += w * l;
            }
            for (o, d) in open.iter_mut().zip(self.direction[i]) {
                *o += w * (1.0 - c) * d;
            }
        }
        let open = frame.world(open);
        Seen {
            occlusion: (occlusion / self.total).min(1.0),
            radiosity: radiosity.map(|r| r / self.total),
            open: if open.length() > 0.0 {
                open.normalize()
            } else {
                frame.n
            },
        }
    }
}

/// The cube face direction `c` falls on: its major axis, the face (`2 × axis`, plus one
/// on the axis's negative side) and the axis component's size.
fn face_of(c: [f32; 3]) -> (usize, usize, f32) {
    let (x, y, z) = (c[0].abs(), c[1].abs(), c[2].abs());
    let a = if x >= y && x >= z {
        0
    } else if y >= z {
        1
    } else {
        2
    };
    (a, 2 * a + usize::from(c[a] < 0.0), c[a].abs())
}

/// Texels `columns` × `rows` (inclusive) of one cube face.
#[derive(Clone, Copy, Default)]
struct Window {
    face: usize,
    columns: (usize, usize),
    rows: (usize, usize),
}

/// The shading point's frame, +z along the normal (and a node's, along its mean normal).
#[derive(Clone, Copy, Debug)]
pub(super) struct Frame {
    t: Vector3,
    b: Vector3,
    n: Vector3,
}

impl Frame {
    /// Duff et al., "Building an orthonormal basis, revisited" (2017): no branch on which
    /// axis the normal is nearest, and no loss of precision near ±z.
    pub(super) fn new(n: Vector3) -> Frame {
        let sign = 1.0f32.copysign(n.z);
        let a = -1.0 / (sign + n.z);
        let b = n.x * n.y * a;
        Frame {
            t: Vector3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x),
            b: Vector3::new(b, sign + n.y * n.y * a, -n.y),
            n,
        }
    }

    pub(super) fn local(&self, v: Vector3) -> [f32; 3] {
        [v.dot(self.t), v.dot(self.b), v.dot(self.n)]
    }

    fn world(&self, l: [f32; 3]) -> Vector3 {
        self.t * l[0] + self.b * l[1] + self.n * l[2]
    }
}

/// Width, in texel radii, of the ramp at a splat's edge. Drawing a splat smaller than a
/// texel into the one texel its centre falls in is unbiased only until texels fill up:
/// the clamp at full coverage then turns the uneven share-out into a loss (10 % inside a
/// closed sphere of clusters). Spreading every splat over its neighbours with a ramp of
/// fixed angular width, the same on all sides, evens the sum out; wider blurs silhouettes
/// for no further gain (2 measured best against 1, 1.5 and 3).
const SOFTNESS: f32 = 2.0;

/// A splat whose radius is below this share of its texel's radius is dabbed (`dab`), not
/// drawn with a ramp: in a closed box of 27 000 discs, 1.7 times as fast a gather for a
/// change of 0.3 % in its light; at half a texel's radius the dabs' uneven sums, clipped
/// at full coverage, left a sphere's inside 1.4 % open.
const TINY: f32 = 0.35;

/// Pending nodes: each level of the tree leaves at most seven siblings waiting.
const STACK: usize = 8 * (MAX_DEPTH as usize + 1);

impl Octree {
    /// Gathers at `p` with normal `n`.
    ///
    /// A node is taken whole when its bounding sphere's solid angle (from its middle, or
    /// from its centre as the point sees it where that is nearer) is below
    /// `maxsolidangle`, and its splat lies clear of the horizon. Its projected area says
    /// how much it occludes, not how far its estimate can be off: a long low wall seen
    /// from the floor at its foot is nearly edge-on, so small by its projected area, yet
    /// its near end is far nearer than its centre. Taken whole on the projected area (or
    /// on its mean with the head-on area) such nodes left the occlusion half of what it
    /// is; by the bound they are opened until their size is small beside their distance,
    /// which is what the splat's first-order estimate needs.
    pub fn gather(&self, p: Point3, n: Vector3, how: &Gather, buffer: &mut Microbuffer) -> Seen {
        self.gather_counted(p, n, how, buffer).0
    }

    /// The gather, and how many nodes it visited.
    fn gather_counted(
        &self,
        p: Point3,
        n: Vector3,
        how: &Gather,
        buffer: &mut Microbuffer,
    ) -> (Seen, usize) {
        if buffer.resolution != how.resolution.max(1) {
            *buffer = Microbuffer::new(how.resolution);
        }
        let cone = how.coneangle.clamp(0.0, FRAC_PI_2);
        buffer.set_cone(cone);
        buffer.clear();
        let n = n.normalize();
        let p = p + n * how.bias;
        let frame = Frame::new(n);
        let (cos_cone, sin_cone) = (cone.cos(), cone.sin());
        let mut stack = [0u32; STACK];
        let mut top = usize::from(!self.nodes.is_empty());
        let mut visits = 0;
        while top > 0 {
            top -= 1;
            let node = &self.nodes[stack[top] as usize];
            visits += 1;
            if node.distance_to(p) > how.maxdist {
                continue;
            }
            let middle = Point3::new(
                0.5 * (node.lo.x + node.hi.x),
                0.5 * (node.lo.y + node.hi.y),
                0.5 * (node.lo.z + node.hi.z),
            );
            let to = middle - p;
            let (d, r) = (to.length(), 0.5 * (node.hi - node.lo).length());
            if d > r {
                let (sin, cos) = (r / d, (1.0 - (r / d) * (r / d)).sqrt());
                if n.dot(to) < d * (cos_cone * cos - sin_cone * sin) {
                    continue;
                }
            }
            if let Some((normal, offset, within)) = node.plane {
                if (normal.dot(p - Point3::default()) - offset).abs() <= within {
                    continue;
                }
            }
            let far = d;
            if !node.contains(p) {
                let seen_from = (p - node.centroid).normalize();
                let to = node.centre_towards(seen_from, how.sides) - p;
                let d = to.length();
                if d > 0.0 {
                    let w = to * (-1.0 / d);
                    let (front, back) = node.projected_towards(w);
                    let area = how.sides.occluding(front, back);
                    let omega = area / (d * d);
                    let towards = frame.local(to * (1.0 / d));
                    if PI * r * r < how.maxsolidangle * (d * d).min(far * far)
                        && clear_of_the_horizon(towards, omega)
                    {
                        if area > 0.0 && d <= how.maxdist {
                            let light = if how.colour && how.sides != Sides::Back {
                                node.power_towards(w).map(|p| p / area)
                            } else {
                                [0.0; 3]
                            };
                            buffer.splat(towards, omega, d, light);
                        }
                        continue;
                    }
                }
            }
            let first = node.first as usize;
            if node.children == 0 {
                for e in &self.elements[first..first + node.count as usize] {
                    element(buffer, e, p, &frame, how);
                }
            } else {
                for c in 0..node.children as usize {
                    stack[top] = (first + c) as u32;
                    top += 1;
                }
            }
        }
        (buffer.result(&frame), visits)
    }
}

/// The share of a round splat of angular radius `theta`, its centre at height `z` (the
/// sine of its elevation) in the point's frame, that lies above the horizon: the part of
/// a disc a chord cuts off. A splat is drawn with soft edges over the texels above the
/// horizon, then scaled to this share of its solid angle, so the soft edge loses nothing
/// where it reaches below: with the share taken of all its texels, the small splats of a
/// wall's foot seen from the floor lost half their occlusion there.
fn above_the_horizon(z: f32, theta: f32) -> f32 {
    if theta <= 0.0 {
        return if z > 0.0 { 1.0 } else { 0.0 };
    }
    let x = (z.clamp(-1.0, 1.0).asin() / theta).clamp(-1.0, 1.0);
    1.0 - (x.acos() - x * (1.0 - x * x).sqrt()) / PI
}

/// Whether a splat of solid angle `omega` centred on the direction `c` (in the point's
/// frame) lies wholly above the point's horizon. A node straddling it (a long low wall
/// seen from the floor at its foot, whose splat is round where the wall is a strip) is
/// opened rather than taken whole: the part of a round splat below the horizon is lost,
/// and the strip's occlusion with it (half of it, two units from a wall one unit high).
fn clear_of_the_horizon(c: [f32; 3], omega: f32) -> bool {
    let radius = (1.0 - omega / (2.0 * PI)).max(-1.0).acos();
    c[2] > 0.0 && c[2].min(1.0).asin() > radius
}

/// How far off its plane, in its reaches, a point over a disk is taken to lie on it.
const ON_SURFACE: f32 = 0.05;

/// Draws one disk: splatted when it is small from `p`, traced texel by texel when near.
fn element(buffer: &mut Microbuffer, e: &Element, p: Point3, frame: &Frame, how: &Gather) {
    let to = e.p - p;
    let d = to.length();
    let height = -to.dot(e.n);
    let reach = e.reach();
    // A disk whose plane passes through the point (its own, its neighbours on a flat
    // surface) is met edge-on by every ray that is not in that plane. One a hair off the
    // point and over it is the facet of the surface the point lies on: the cloud's discs
    // sit at its micropolygons' middles, a little inside a curved surface the camera's
    // points lie exactly on, and seen from behind so near, it would hide the whole
    // hemisphere.
    let lateral2 = d * d - height * height;
    let own = height.abs() <= ON_SURFACE * reach && lateral2 <= (1.5 * reach).powi(2);
    if height.abs() <= 1e-3 * reach || own || d - reach > how.maxdist {
        return;
    }
    let front = height > 0.0;
    if !how.sides.allows(front) {
        return;
    }
    let light = if front && how.colour {
        e.radiosity
    } else {
        [0.0; 3]
    };
    let omega = e.area * height.abs() / (d * d * d);
    if d > reach && omega <= how.maxsolidangle.max(buffer.largest) {
        if d <= how.maxdist {
            buffer.splat(frame.local(to * (1.0 / d)), omega, d, light);
        }
    } else {
        buffer.trace(
            frame.local(to),
            frame.local(e.n),
            reach,
            d,
            light,
            how.maxdist,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const UP: Vector3 = Vector3::new(0.0, 0.0, 1.0);

    fn square(at: Point3, n: Vector3, area: f32) -> Element {
        Element {
            p: at,
            n,
            area,
            radiosity: [0.0; 3],
        }
    }

    /// A floor (z = 0, x < 0) and a wall (x = 0, facing −x), each 40 × 40 in elements of
    /// side 0.1.
    fn floor_and_wall(wall: bool) -> Octree {
        let mut elements = Vec::new();
        for i in 0..400 {
            for j in 0..400 {
                let y = -19.95 + 0.1 * j as f32;
                let s = 0.05 + 0.1 * i as f32;
                elements.push(square(Point3::new(-s, y, 0.0), UP, 0.01));
                if wall {
                    elements.push(square(
                        Point3::new(0.0, y, s),
                        Vector3::new(-1.0, 0.0, 0.0),
                        0.01,
                    ));
                }
            }
        }
        Octree::build(elements)
    }

    /// A disk of radius 1 at height `h` over the origin, of elements on a 0.05 grid.
    fn disk(h: f32, n: Vector3) -> Octree {
        let mut elements = Vec::new();
        for i in -20..=20 {
            for j in -20..=20 {
                let (x, y) = (0.05 * i as f32, 0.05 * j as f32);
                if x * x + y * y <= 1.0 {
                    elements.push(square(Point3::new(x, y, h), n, 0.0025));
                }
            }
        }
        Octree::build(elements)
    }

    /// A unit sphere about the origin of evenly spread (Fibonacci) elements.
    fn sphere(inward: bool) -> Octree {
        let count = 20000;
        let golden = PI * (3.0 - 5.0f32.sqrt());
        let elements = (0..count)
            .map(|i| {
                let z = 1.0 - (i as f32 + 0.5) * 2.0 / count as f32;
                let r = (1.0 - z * z).sqrt();
                let phi = golden * i as f32;
                let out = Vector3::new(r * phi.cos(), r * phi.sin(), z);
                Element {
                    p: Point3::new(out.x, out.y, out.z),
                    n: if inward { -out } else { out },
                    area: 4.0 * PI / count as f32,
                    radiosity: [1.0, 0.5, 0.25],
                }
            })
            .collect();
        Octree::build(elements)
    }

    fn gather(octree: &Octree, p: Point3, how: Gather) -> (Seen, usize) {
        let mut buffer = Microbuffer::new(how.resolution);
        octree.gather_counted(p, UP, &how, &mut buffer)
    }

    #[test]
    fn foot_of_a_wall_is_half_occluded_and_a_floor_alone_not() {
        let octree = floor_and_wall(true);
        let (seen, _) = gather(&octree, Point3::new(-0.05, 0.05, 0.0), Gather::default());
        println!("foot of the wall: {seen:?}");
        assert!((seen.occlusion - 0.5).abs() < 0.05, "{seen:?}");
        assert!(seen.open.x < -0.3 && seen.open.z > 0.3, "{seen:?}");
        // Further out the finite wall covers less: its form factor from a point at distance
        // `a`, for the wall's y from y0 to y1 and height h.
        let (a, y0, y1, h) = (2.05f32, -20.05f32, 19.95f32, 40.0f32);
        let k = (a * a + h * h).sqrt();
        let side = |y: f32| (y / a).atan() - a / k * (y / k).atan();
        let expected = (side(y1) - side(y0)) / (2.0 * PI);
        let (seen, _) = gather(&octree, Point3::new(-a, 0.05, 0.0), Gather::default());
        println!(
            "{a} from the wall: {} (form factor {expected})",
            seen.occlusion
        );
        assert!((seen.occlusion - expected).abs() < 0.03, "{seen:?}");
        let floor = floor_and_wall(false);
        let (seen, _) = gather(&floor, Point3::new(-20.05, 0.05, 0.0), Gather::default());
        println!("open floor: {seen:?}");
        assert!(seen.occlusion < 0.02, "{seen:?}");
        assert!((seen.open.z - 1.0).abs() < 1e-3, "{seen:?}");
    }

    #[test]
    fn disk_overhead_covers_its_solid_angle_from_the_sides_it_shows() {
        let (seen, _) = gather(&disk(1.0, -UP), Point3::default(), Gather::default());
        println!("disk facing down: {}", seen.occlusion);
        assert!((seen.occlusion - 0.5).abs() < 0.04, "{seen:?}");
        let how = Gather {
            sides: Sides::Front,
            ..Gather::default()
        };
        let (seen, _) = gather(&disk(1.0, UP), Point3::default(), how);
        println!("disk facing up, front only: {}", seen.occlusion);
        assert!(seen.occlusion < 0.02, "{seen:?}");
    }

    #[test]
    fn inside_a_sphere_sees_only_its_inner_light() {
        let how = Gather {
            colour: true,
            ..Gather::default()
        };
        let (seen, _) = gather(&sphere(true), Point3::default(), how);
        println!("inside a sphere facing in: {seen:?}");
        assert!((seen.occlusion - 1.0).abs() < 0.02, "{seen:?}");
        for (got, want) in seen.radiosity.into_iter().zip([1.0, 0.5, 0.25]) {
            assert!((got - want).abs() < 0.03 * want, "{seen:?}");
        }
        let (seen, _) = gather(&sphere(false), Point3::default(), how);
        println!("inside a sphere facing out: {seen:?}");
        assert!((seen.occlusion - 1.0).abs() < 0.02, "{seen:?}");
        assert!(seen.radiosity.iter().all(|&r| r.abs() < 0.01), "{seen:?}");
    }

    #[test]
    fn points_on_a_sphere_see_its_inner_light() {
        let octree = sphere(true);
        let how = Gather {
            colour: true,
            ..Gather::default()
        };
        for at in [
            Vector3::new(0.0, 0.0, 1.0),
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(0.0, -1.0, 0.0),
            Vector3::new(0.6, 0.0, 0.8),
            Vector3::new(0.48, 0.6, 0.64),
        ] {
            let mut buffer = Microbuffer::new(how.resolution);
            let (seen, _) =
                octree.gather_counted(Point3::new(at.x, at.y, at.z), -at, &how, &mut buffer);
            println!("on the sphere at {at:?}: {seen:?}");
            assert!((seen.occlusion - 1.0).abs() < 0.02, "{seen:?}");
            for (got, want) in seen.radiosity.into_iter().zip([1.0, 0.5, 0.25]) {
                assert!((got - want).abs() < 0.05 * want, "{seen:?}");
            }
        }
    }

    #[test]
    fn far_clusters_are_taken_whole() {
        let far = disk(20.0, -UP);
        let expected = 1.0 / 401.0;
        let (whole, coarse) = gather(&far, Point3::default(), Gather::default());
        let exact = Gather {
            maxsolidangle: 0.0,
            ..Gather::default()
        };
        let (each, fine) = gather(&far, Point3::default(), exact);
        println!(
            "disk at 20: {} in {coarse} nodes whole, {} in {fine} nodes each, expected {expected}",
            whole.occlusion, each.occlusion
        );
        assert!((whole.occlusion - expected).abs() < 0.3 * expected);
        assert!((each.occlusion - expected).abs() < 0.3 * expected);
        assert!(coarse < fine);
        let (near, _) = gather(&disk(1.0, -UP), Point3::default(), exact);
        println!("disk at 1, maxsolidangle 0: {}", near.occlusion);
        assert!((near.occlusion - 0.5).abs() < 0.04);
    }

    #[test]
    fn nothing_beyond_maxdist_occludes() {
        let how = Gather {
            maxdist: 0.5,
            ..Gather::default()
        };
        let (seen, _) = gather(&disk(1.0, -UP), Point3::default(), how);
        assert_eq!(seen.occlusion, 0.0);
    }

    #[test]
    fn narrower_cone_is_normalised_to_itself() {
        let how = Gather {
            coneangle: PI / 4.0,
            ..Gather::default()
        };
        let (seen, _) = gather(&floor_and_wall(true), Point3::new(-0.05, 0.05, 0.0), how);
        println!("foot of the wall, cone π/4: {}", seen.occlusion);
        assert!((0.0..=1.0).contains(&seen.occlusion));
        assert!((seen.occlusion - 0.5).abs() < 0.1, "{seen:?}");
        let (seen, _) = gather(&sphere(true), Point3::default(), how);
        println!("inside a sphere, cone π/4: {}", seen.occlusion);
        assert!((seen.occlusion - 1.0).abs() < 0.02, "{seen:?}");
    }

    #[test]
    fn a_turned_scene_gives_the_same_answer() {
        let turn = Frame::new(Vector3::new(0.48, -0.6, 0.64));
        let elements = disk(1.0, -UP)
            .elements
            .iter()
            .map(|e| Element {
                p: Point3::default() + turn.world([e.p.x, e.p.y, e.p.z]),
                n: turn.world([e.n.x, e.n.y, e.n.z]),
                ..*e
            })
            .collect();
        let how = Gather::default();
        let mut buffer = Microbuffer::new(how.resolution);
        let seen = Octree::build(elements).gather(Point3::default(), turn.n, &how, &mut buffer);
        println!("disk facing down, turned: {}", seen.occlusion);
        assert!((seen.occlusion - 0.5).abs() < 0.04, "{seen:?}");
        assert!(seen.open.dot(turn.n) > 0.99, "{seen:?}");
    }

    #[test]
    fn a_disk_through_the_point_does_not_occlude_it() {
        let own = square(Point3::default(), UP, 0.01);
        let beside = square(Point3::new(0.03, 0.0, 1e-7), UP, 0.01);
        let tilted = square(
            Point3::new(0.0, 0.0, 0.0),
            Vector3::new(0.0, 0.6, 0.8),
            0.01,
        );
        for e in [own, beside, tilted] {
            let (seen, _) = gather(
                &Octree::build(vec![e]),
                Point3::default(),
                Gather::default(),
            );
            assert_eq!(seen.occlusion, 0.0, "{e:?}");
        }
    }

    #[test]
    fn frame_is_orthonormal_with_n_as_z() {
        for n in [UP, -UP, Vector3::new(0.3, -0.8, 0.1).normalize()] {
            let f = Frame::new(n);
            assert!(
                f.t.dot(f.b).abs() < 1e-6 && f.t.dot(n).abs() < 1e-6 && f.b.dot(n).abs() < 1e-6
            );
            assert!((f.t.cross(f.b).dot(n) - 1.0).abs() < 1e-5);
        }
    }

    #[test]
    fn a_splat_adds_its_solid_angle_wherever_it_falls() {
        let mut buffer = Microbuffer::new(16);
        buffer.set_cone(FRAC_PI_2);
        for c in [
            [0.0f32, 0.0, 1.0],
            [1.0, 0.0, 1.0],
            [0.577, 0.577, 0.577],
            [0.9, 0.1, 0.42],
            [-0.2, 0.95, 0.24],
        ] {
            buffer.clear();
            let length = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
            let c = c.map(|x| x / length);
            buffer.splat(c, 0.02, 1.0, [1.0; 3]);
            let covered: f32 = (0..buffer.cover.len())
                .map(|i| buffer.cover[i] * buffer.solid_angle[i])
                .sum();
            assert!((covered - 0.02).abs() < 1e-4, "{c:?}: {covered}");
        }
    }

    #[test]
    fn texels_tile_the_sphere() {
        let buffer = Microbuffer::new(10);
        let total: f32 = buffer.solid_angle.iter().sum();
        assert!((total - 4.0 * PI).abs() < 1e-3);
        for (i, &d) in buffer.direction.iter().enumerate() {
            assert_eq!(buffer.texel(d), i);
        }
    }
}
