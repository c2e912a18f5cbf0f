//! The points of a camera grid that no sample will see, known before its surface shader
//! runs, so that its rays are cast only where they can change the picture. REYES shades a
//! whole grid, wherever it is hidden: the far side of a sphere, a sphere behind another.
//! Shading them costs what shading does, but their rays cost more.
//!
//! What this finds is limited by when a grid is shaded: by the first bucket that needs it,
//! which knows its own samples only. Of the 704,000 micropolygons of `rays_hd`'s mirror
//! spheres (49 of them, 1280 × 720, buckets of 32), more than half are hidden (the spheres
//! cover 300,000 pixels); half lie beyond the samples of the bucket that shades them, and
//! of the others a third are found hidden: the camera's grids cast 739,000 rays where they
//! cast 841,000. In one bucket, a lone sphere's far half is found hidden all but its
//! outline.
//!
//! A micropolygon is hidden when the hider would never sample it (behind the eye, facing
//! away on a one-sided surface, between two blocks), or when the bucket that asked for the
//! grid already holds something opaque nearer than it over all of its samples there, and no
//! other bucket's pixels reach those samples (what a bucket holds only ever comes nearer,
//! so what is hidden there stays hidden; another bucket's samples are not known yet). A
//! point is hidden when no micropolygon within one point of it is seen: a derivative
//! taken at a point that is seen reads its neighbours, which are then shaded in full.
//!
//! The picture is the same whichever bucket shades a grid first (a point one bucket finds
//! hidden is seen by no bucket), so it stays the same at any thread count; the count of
//! rays cast is what changes.

use chiaro_math::Point3;

use crate::reyes::Hider;
use crate::state::Attributes;

/// Whether the bucket asking for a grid can tell that nothing at a raster rectangle
/// (`[x0, y0, x1, y1]`) nearer than a depth will be seen.
pub type Hides<'a> = &'a dyn Fn([f32; 4], f32) -> bool;

/// A camera grid as it stands before its surface shader runs: `nu × nv` points in blocks of
/// `rows` rows, where they will be sampled in camera space (displaced, and stitched to
/// coarser neighbours) and their oriented geometric normals (3 planes each).
pub(crate) struct Placed<'a> {
    pub nu: usize,
    pub nv: usize,
    pub rows: usize,
    pub p: &'a [f32],
    pub ng: &'a [f32],
}

impl Hider<'_> {
    /// The grid's hidden points, by point (see the module's doc).
    pub(crate) fn hidden_points(
        &self,
        g: &Placed<'_>,
        a: &Attributes,
        hides: Hides<'_>,
    ) -> Vec<bool> {
        let (nu, nv) = (g.nu, g.nv);
        let (raster, placed) = self.rastered(g.p, nu * nv);
        let mut seen = vec![false; nu * nv];
        for j in 0..nv.saturating_sub(1) {
            for i in 0..nu.saturating_sub(1) {
                let k = [
                    j * nu + i,
                    j * nu + i + 1,
                    (j + 1) * nu + i,
                    (j + 1) * nu + i + 1,
                ];
                let corners = k.map(|x| raster[x]);
                let shown = (j + 1) % g.rows != 0
                    && self.could_show(k, &placed, (g.p, g.ng), a)
                    && !hides(bound(corners), nearest(corners));
                if shown {
                    k.iter().for_each(|x| seen[*x] = true);
                }
            }
        }
        (0..nu * nv)
            .map(|k| {
                let (i, j) = (k % nu, k / nu);
                let near = |a: usize, n: usize| a.saturating_sub(1)..(a + 2).min(n);
                !near(j, nv).any(|y| near(i, nu).any(|x| seen[y * nu + x]))
            })
            .collect()
    }
}

/// The raster rectangle around four points.
fn bound(c: [Point3; 4]) -> [f32; 4] {
    c.iter()
        .fold([f32::MAX, f32::MAX, f32::MIN, f32::MIN], |r, p| {
            [r[0].min(p.x), r[1].min(p.y), r[2].max(p.x), r[3].max(p.y)]
        })
}

/// The nearest depth of four points.
fn nearest(c: [Point3; 4]) -> f32 {
    c.iter().map(|p| p.z).fold(f32::INFINITY, f32::min)
}
