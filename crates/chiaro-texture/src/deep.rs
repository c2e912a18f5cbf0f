//! Deep shadow maps (Lokovic and Veach, "Deep Shadow Maps", SIGGRAPH 2000; PRMan's
//! `Display "deepshad"`): at each texel, not one depth but the light's transmittance as a
//! function of depth, through every partly transparent surface the texel's samples saw, so
//! a 50 % transparent plane casts a 50 % shadow and coloured glass a coloured one.
//!
//! A texel's function starts at 1 (all light through) and falls at each surface by the
//! share of the texel's samples it covers times its opacity, per colour channel: a
//! staircase, which `compress` turns into the fewest straight pieces that stay within
//! an error of it (the paper's greedy fit), so a smoke volume's thousand small steps
//! become a few slopes. A lookup reads the function at a depth, linear between knots.
//!
//! The file is Chiaro's own (PRMan's is not documented), all little-endian:
//!
//! | bytes | what |
//! |---|---|
//! | 8 | `CHIARODS` |
//! | 4 | version, 1 |
//! | 4 + 4 | width, height (u32) |
//! | 64 + 64 | world to the map's camera, world to its screen (16 f32 each, row by row, points as rows: `p · M`, as `ShadowMap` has them) |
//! | 4 · (width · height + 1) | where each texel's knots begin, rows from the top (u32, counted in knots), and the number of knots |
//! | 16 each | knots: depth, then the transmittance in red, green, blue (f32) |

use std::path::Path;

use crate::shadow::Matrix;

/// The file's first bytes.
pub const MAGIC: &[u8; 8] = b"CHIARODS";
const VERSION: u32 = 1;

/// A depth and the transmittance there (red, green, blue).
pub type Knot = [f32; 4];

/// Every texel's knots, depth increasing; two knots at one depth are a step.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DeepTexels {
    pub width: usize,
    pub height: usize,
    /// Where each texel's knots begin in `knots`, and their number at the end.
    offsets: Vec<u32>,
    knots: Vec<Knot>,
}

impl DeepTexels {
    /// The texels of one function each, rows from the top.
    pub fn new(width: usize, height: usize, texels: &[Vec<Knot>]) -> DeepTexels {
        let mut offsets = Vec::with_capacity(texels.len() + 1);
        let mut knots = Vec::new();
        for t in texels {
            offsets.push(knots.len() as u32);
            knots.extend_from_slice(t);
        }
        offsets.push(knots.len() as u32);
        DeepTexels {
            width,
            height,
            offsets,
            knots,
        }
    }

    /// The knots of texel `(x, y)`.
    pub fn texel(&self, x: usize, y: usize) -> &[Knot] {
        let i = y * self.width + x;
        &self.knots[self.offsets[i] as usize..self.offsets[i + 1] as usize]
    }

    /// How much light texel `(x, y)` lets through to depth `z`.
    pub fn transmittance(&self, x: usize, y: usize, z: f32) -> [f32; 3] {
        at_depth(self.texel(x, y), z)
    }
}

/// A function's value at depth `z`: 1 before its first knot, its last value after its
/// last, linear between.
pub fn at_depth(knots: &[Knot], z: f32) -> [f32; 3] {
    let i = knots.partition_point(|k| k[0] <= z);
    match (i.checked_sub(1).map(|j| knots[j]), knots.get(i)) {
        (None, _) => [1.0; 3],
        (Some(a), None) => [a[1], a[2], a[3]],
        (Some(a), Some(b)) => {
            let f = (z - a[0]) / (b[0] - a[0]);
            std::array::from_fn(|k| a[k + 1] + f * (b[k + 1] - a[k + 1]))
        }
    }
}

/// One texel's function from what its samples saw: `drops` holds, for each surface of
/// each sample, its depth and the transmittance it takes away from the texel (the
/// sample's weight, times what still came through that sample to the surface, times the
/// surface's opacity). Sorted here; the staircase is compressed within `error`.
pub fn texel(drops: &mut [(f32, [f32; 3])], error: f32) -> Vec<Knot> {
    drops.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut stairs: Vec<Knot> = Vec::with_capacity(2 * drops.len());
    let mut t = [1.0f32; 3];
    let mut i = 0;
    while i < drops.len() {
        let z = drops[i].0;
        stairs.push([z, t[0], t[1], t[2]]);
        while i < drops.len() && drops[i].0 == z {
            for (tk, d) in t.iter_mut().zip(drops[i].1) {
                *tk = (*tk - d).max(0.0);
            }
            i += 1;
        }
        stairs.push([z, t[0], t[1], t[2]]);
    }
    compress(&stairs, error)
}

/// The fewest knots whose straight pieces stay within `error` of the piecewise-linear
/// function through `points` (depth increasing) in every channel: each piece reaches as
/// far as some slope from its first knot keeps every point passed within `error`
/// (Lokovic and Veach's greedy fit). The last point is kept exactly, as is a step larger
/// than `error`.
pub fn compress(points: &[Knot], error: f32) -> Vec<Knot> {
    let Some(&first) = points.first() else {
        return Vec::new();
    };
    let mut out = vec![first];
    let mut origin = first;
    let unbounded = ([f32::NEG_INFINITY; 3], [f32::INFINITY; 3]);
    let (mut lo, mut hi) = unbounded;
    let mut last: Option<usize> = None;
    let mut i = 1;
    while i < points.len() {
        let p = points[i];
        let dz = p[0] - origin[0];
        let (mut nlo, mut nhi) = (lo, hi);
        let mut fits = true;
        for k in 0..3 {
            let dv = p[k + 1] - origin[k + 1];
            if dz > 0.0 {
                nlo[k] = nlo[k].max((dv - error) / dz);
                nhi[k] = nhi[k].min((dv + error) / dz);
                fits &= nlo[k] <= nhi[k];
            } else {
                fits &= dv.abs() <= error;
            }
        }
        if fits {
            (lo, hi, last) = (nlo, nhi, Some(i));
            i += 1;
            continue;
        }
        origin = match last {
            // A step at the piece's first depth: the point is the next knot.
            None => {
                i += 1;
                p
            }
            Some(j) => along(origin, (lo, hi), points[j][0]),
        };
        out.push(origin);
        (lo, hi, last) = (unbounded.0, unbounded.1, None);
    }
    if let Some(j) = last {
        out.push(along(origin, (lo, hi), points[j][0]));
    }
    let end = points[points.len() - 1];
    if out.last() != Some(&end) {
        out.push(end);
    }
    out
}

/// The knot at depth `z` on the piece from `origin` whose slope lies midway in the bounds
/// (level where only steps bound it).
fn along(origin: Knot, (lo, hi): ([f32; 3], [f32; 3]), z: f32) -> Knot {
    let dz = z - origin[0];
    let mut k = [z, 0.0, 0.0, 0.0];
    for c in 0..3 {
        let slope = if lo[c].is_finite() && hi[c].is_finite() {
            0.5 * (lo[c] + hi[c])
        } else {
            0.0
        };
        k[c + 1] = (origin[c + 1] + slope * dz).clamp(0.0, 1.0);
    }
    k
}

/// Writes a deep shadow map with its camera's matrices.
pub fn write_deep(path: &Path, texels: &DeepTexels, views: &[Matrix; 2]) -> Result<(), String> {
    let mut bytes =
        Vec::with_capacity(8 + 12 + 128 + 4 * texels.offsets.len() + 16 * texels.knots.len());
    bytes.extend_from_slice(MAGIC);
    for v in [VERSION, texels.width as u32, texels.height as u32] {
        bytes.extend_from_slice(&v.to_le_bytes());
    }
    for m in views {
        for v in m.as_flattened() {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
    }
    for v in &texels.offsets {
        bytes.extend_from_slice(&v.to_le_bytes());
    }
    for v in texels.knots.as_flattened() {
        bytes.extend_from_slice(&v.to_le_bytes());
    }
    std::fs::write(path, bytes).map_err(|e| e.to_string())
}

/// Reads a deep shadow map `write_deep` wrote (the bytes of its file).
pub fn read_deep(bytes: &[u8]) -> Result<(DeepTexels, [Matrix; 2]), String> {
    let mut r = Reader { bytes, at: 0 };
    if r.take(8)? != MAGIC {
        return Err("it is not a deep shadow map of Chiaro's".to_owned());
    }
    let version = r.word()?;
    if version != VERSION {
        return Err(format!(
            "its version is {version}: this Chiaro reads version {VERSION}"
        ));
    }
    let (width, height) = (r.word()? as usize, r.word()? as usize);
    let mut views = [[[0.0f32; 4]; 4]; 2];
    for v in views.iter_mut().flat_map(|m| m.as_flattened_mut()) {
        *v = r.float()?;
    }
    let texels = width
        .checked_mul(height)
        .filter(|n| *n < u32::MAX as usize)
        .ok_or("its size is too large")?;
    let offsets = (0..=texels)
        .map(|_| r.word())
        .collect::<Result<Vec<u32>, String>>()?;
    let count = offsets[texels] as usize;
    let ordered = offsets.windows(2).all(|w| w[0] <= w[1]);
    if !ordered || offsets[0] != 0 {
        return Err("its texels' offsets are out of order (a damaged file?)".to_owned());
    }
    let mut knots = Vec::with_capacity(count.min(bytes.len() / 16));
    for _ in 0..count {
        knots.push([r.float()?, r.float()?, r.float()?, r.float()?]);
    }
    let deep = DeepTexels {
        width,
        height,
        offsets,
        knots,
    };
    Ok((deep, views))
}

/// A file's bytes read in order.
struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        let piece = self
            .bytes
            .get(self.at..self.at + n)
            .ok_or("the deep shadow map ends early (cut short?)")?;
        self.at += n;
        Ok(piece)
    }

    fn word(&mut self) -> Result<u32, String> {
        Ok(u32::from_le_bytes(
            self.take(4)?.try_into().expect("four bytes"),
        ))
    }

    fn float(&mut self) -> Result<f32, String> {
        self.word().map(f32::from_bits)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_half_transparent_surface_over_half_the_samples_lets_three_quarters_through() {
        // Four samples: two see a 50 % surface at depth 2, and all four an opaque one at 5.
        let mut drops = vec![
            (2.0, [0.125; 3]),
            (2.0, [0.125; 3]),
            (5.0, [0.125; 3]),
            (5.0, [0.125; 3]),
            (5.0, [0.25; 3]),
            (5.0, [0.25; 3]),
        ];
        let knots = texel(&mut drops, 0.001);
        assert_eq!(at_depth(&knots, 1.0), [1.0; 3]);
        assert_eq!(at_depth(&knots, 3.0), [0.75; 3]);
        assert_eq!(at_depth(&knots, 6.0), [0.0; 3]);
        assert_eq!(knots.len(), 4, "{knots:?}");
    }

    #[test]
    fn many_small_steps_become_a_slope_within_the_error() {
        // A hundred surfaces of 1 % each, evenly through depths 1 to 2: nearly a ramp.
        let mut drops: Vec<(f32, [f32; 3])> = (0..100)
            .map(|i| (1.0 + i as f32 / 100.0, [0.01, 0.005, 0.0]))
            .collect();
        let exact = {
            let mut d = drops.clone();
            texel(&mut d, 0.0)
        };
        let knots = texel(&mut drops, 0.02);
        assert!(knots.len() < 12, "{} knots", knots.len());
        for i in 0..=400 {
            let z = 0.9 + i as f32 / 300.0;
            let (a, b) = (at_depth(&knots, z), at_depth(&exact, z));
            for k in 0..3 {
                assert!((a[k] - b[k]).abs() <= 0.02 + 1e-5, "{z}: {a:?} {b:?}");
            }
        }
        assert!((at_depth(&knots, 3.0)[0]).abs() < 1e-6);
        assert!((at_depth(&knots, 3.0)[1] - 0.5).abs() < 1e-5);
        assert_eq!(at_depth(&knots, 3.0)[2], 1.0);
    }

    #[test]
    fn a_map_reads_back_what_was_written_and_a_damaged_one_says_so() {
        let texels = DeepTexels::new(
            2,
            1,
            &[vec![], vec![[1.0, 1.0, 1.0, 1.0], [1.0, 0.5, 0.25, 0.0]]],
        );
        let views = [[[1.0, 2.0, 3.0, 4.0]; 4], [[5.0; 4]; 4]];
        let path = std::env::temp_dir().join(format!("chiaro-deep-{}.dsm", std::process::id()));
        write_deep(&path, &texels, &views).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let (back, v) = read_deep(&bytes).unwrap();
        assert_eq!((back, v), (texels.clone(), views));
        assert_eq!(texels.transmittance(0, 0, 9.0), [1.0; 3]);
        assert_eq!(texels.transmittance(1, 0, 2.0), [0.5, 0.25, 0.0]);
        assert!(read_deep(&bytes[..bytes.len() - 3])
            .unwrap_err()
            .contains("ends early"));
        assert!(read_deep(b"II*\0....").is_err());
        std::fs::remove_file(path).unwrap();
    }
}
