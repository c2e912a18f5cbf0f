//! The records a grid's points make of their hemispheres (`indirect.rs`): what each
//! point's rays found open, the order points become records in, and the clamping of their
//! radii by their neighbours'.

use super::indirect::Asked;
use crate::irradiance::Record;

/// A point the call answers at: its lane, place and unit normal.
#[derive(Clone, Copy)]
pub(super) struct Point {
    pub(super) lane: usize,
    pub(super) p: [f32; 3],
    pub(super) n: [f32; 3],
}

/// A point whose hemisphere is worked out here: which point, where its rays' slots
/// start, and its record once its rays have brought what they met.
pub(super) struct Fresh {
    pub(super) point: usize,
    pub(super) start: usize,
    /// The least and most validity radius it may have.
    pub(super) bounds: (f32, f32),
    /// What its rays found open.
    pub(super) open: Open,
    pub(super) record: Record,
}

/// What a point's rays found of the open sky: the sky seen by the strata's rays that met
/// nothing and by those drawn from the map's light, each a mean over the strata (as
/// `sky.rs` weighs them), the share of the strata's rays that met something, and the sum
/// of the open directions.
#[derive(Clone, Copy, Default)]
pub(super) struct Open {
    pub(super) missed: [f32; 3],
    pub(super) drawn: [f32; 3],
    pub(super) hidden: f32,
    pub(super) dir: [f32; 3],
}

impl Open {
    /// A record of the strata with what the open sky adds: `indirectdiffuse()`'s answer
    /// takes the drawn rays' sky (the strata's own is in their light already) and gives
    /// the share hidden; `occlusion()` gives all the sky seen and the open direction.
    pub(super) fn with(&self, record: Record, asked: Asked) -> Record {
        match asked {
            Asked::Indirect => Record {
                value: std::array::from_fn(|c| record.value[c] + self.drawn[c]),
                extra: [self.hidden, 0.0, 0.0, 0.0, 0.0, 0.0],
                ..record
            },
            Asked::Occlusion => {
                let sky: [f32; 3] = std::array::from_fn(|c| self.missed[c] + self.drawn[c]);
                Record {
                    extra: [
                        sky[0],
                        sky[1],
                        sky[2],
                        self.dir[0],
                        self.dir[1],
                        self.dir[2],
                    ],
                    ..record
                }
            }
        }
    }
}

/// The points in the order they may become records: those deepest inside the grid
/// (farthest in rows and columns from its edges and its blocks') first, so a record at
/// an edge where the surface meets another (whose rays see past it) comes after the
/// records beside it, whose radii then keep its own small (`clamp_neighbours`).
pub(super) fn inside_out(points: &[Point], grid: &chiaro_vm::Grid) -> Vec<usize> {
    let (nu, rows) = (grid.nu.max(1), grid.block_rows.max(1));
    let depth = |lane: usize| {
        let (u, v) = (lane % nu, (lane / nu) % rows);
        u.min(nu - 1 - u).min(v).min(rows - 1 - v)
    };
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by_key(|&i| std::cmp::Reverse(depth(points[i].lane)));
    order
}

/// Keeps the radius of each record made this round (`fresh[from..]`) within each
/// neighbour's radius plus their distance, and the earlier fresh ones within the new
/// ones'; neighbours are records whose normals are near enough for their points to read
/// each other. Whether some radius shrank.
pub(super) fn clamp_neighbours(
    fresh: &mut [Fresh],
    from: usize,
    cached: &[Record],
    maxerror: f32,
) -> bool {
    let near = |a: &Record, b: &Record| {
        let turn = (1.0 - a.n.iter().zip(&b.n).map(|(x, y)| x * y).sum::<f32>()).max(0.0);
        (turn.sqrt() < maxerror).then(|| {
            let d: f32 = (0..3).map(|k| (a.p[k] - b.p[k]).powi(2)).sum();
            d.sqrt()
        })
    };
    let mut shrank = false;
    for i in from..fresh.len() {
        let mut most = fresh[i].record.radius;
        for r in cached {
            if let Some(d) = near(&fresh[i].record, r) {
                most = most.min(r.radius + d);
            }
        }
        for j in 0..fresh.len() {
            if j == i {
                continue;
            }
            if let Some(d) = near(&fresh[i].record, &fresh[j].record) {
                most = most.min(fresh[j].record.radius + d);
                let theirs = fresh[i].record.radius + d;
                if j < from && theirs < fresh[j].record.radius {
                    fresh[j].record.radius = theirs;
                    shrank = true;
                }
            }
        }
        if most < fresh[i].record.radius {
            fresh[i].record.radius = most;
            shrank = true;
        }
    }
    shrank
}
