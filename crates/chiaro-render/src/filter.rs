//! Pixel filters (RI spec §4.1.3 and Appendix E: box, triangle, catmull-rom, gaussian,
//! sinc) and the filtering of samples into pixels. A filter of width `w` covers `w` pixels,
//! centred on the pixel.

use std::ops::Range;
use std::sync::{Arc, Mutex, PoisonError};

use crate::lanes::F8;
use crate::samples::{Jitter, Samples, PATTERNS};

/// A `PixelFilter` with its widths.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Filter {
    pub kind: FilterKind,
    pub xwidth: f32,
    pub ywidth: f32,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FilterKind {
    Box,
    Triangle,
    CatmullRom,
    Gaussian,
    Sinc,
}

impl Default for Filter {
    /// The spec's default: gaussian, 2 × 2.
    fn default() -> Filter {
        Filter {
            kind: FilterKind::Gaussian,
            xwidth: 2.0,
            ywidth: 2.0,
        }
    }
}

impl FilterKind {
    /// The filter a name denotes (`"box"`, `"catmull-rom"`...).
    pub fn from_name(name: &str) -> Option<FilterKind> {
        Some(match name {
            "box" => FilterKind::Box,
            "triangle" => FilterKind::Triangle,
            "catmull-rom" | "catmullrom" => FilterKind::CatmullRom,
            "gaussian" => FilterKind::Gaussian,
            "sinc" => FilterKind::Sinc,
            _ => return None,
        })
    }
}

impl Filter {
    /// The weight of a sample `(x, y)` pixels from the pixel's centre.
    pub fn weight(&self, x: f32, y: f32) -> f32 {
        let (hx, hy) = (self.xwidth * 0.5, self.ywidth * 0.5);
        if x.abs() > hx || y.abs() > hy {
            return 0.0;
        }
        match self.kind {
            FilterKind::Box => 1.0,
            FilterKind::Triangle => (1.0 - x.abs() / hx) * (1.0 - y.abs() / hy),
            FilterKind::CatmullRom => {
                let r = (x * x + y * y).sqrt();
                if r < 1.0 {
                    1.5 * r * r * r - 2.5 * r * r + 1.0
                } else if r < 2.0 {
                    -0.5 * r * r * r + 2.5 * r * r - 4.0 * r + 2.0
                } else {
                    0.0
                }
            }
            FilterKind::Gaussian => {
                let (u, v) = (x / hx, y / hy);
                (-2.0 * (u * u + v * v)).exp()
            }
            FilterKind::Sinc => {
                let s = |t: f32| {
                    if t.abs() < 1e-6 {
                        1.0
                    } else {
                        let a = std::f32::consts::PI * t;
                        a.sin() / a
                    }
                };
                s(x) * s(y)
            }
        }
    }

    /// The filter ready to spread samples over pixels: the weight of every sample of
    /// every jitter pattern for every pixel it reaches, worked out once.
    pub fn spread(&self, jitter: &Jitter) -> Spread {
        let (rx, ry) = self.reach();
        let per_pixel = jitter.sx * jitter.sy;
        let (ox, oy) = (rx as isize, ry as isize);
        let (mut weights, mut ranges) = (Vec::new(), Vec::new());
        for p in 0..PATTERNS {
            for dy in -oy..=oy {
                for dx in -ox..=ox {
                    let first = weights.len();
                    for k in 0..per_pixel {
                        let (fx, fy) = jitter.offset(p, k);
                        let w = self.weight(dx as f32 + fx - 0.5, dy as f32 + fy - 0.5);
                        if w != 0.0 {
                            weights.push((k, w));
                        }
                    }
                    ranges.push((first, weights.len()));
                }
            }
        }
        let ranges = ranges
            .into_iter()
            .map(|(first, end): (usize, usize)| {
                (first, end, weights[first..end].iter().map(|(_, w)| w).sum())
            })
            .collect();
        Spread {
            reach: (rx, ry),
            sx: jitter.sx,
            weights,
            ranges,
            placed: Mutex::new(Vec::new()),
        }
    }

    /// Pixels the filter reaches beyond the pixel it is centred on.
    pub fn reach(&self) -> (usize, usize) {
        (
            (self.xwidth * 0.5).ceil() as usize,
            (self.ywidth * 0.5).ceil() as usize,
        )
    }
}

/// A spread's weights placed for one width of sample buffer (`Spread::placed`).
type Placed = Arc<PlacedWeights>;

/// A spread's weights with each sample's cell from its pixel's first: one by one as
/// `(cell, weight)` (`cells`, by `Spread::ranges`), and for colour and alpha also two
/// cells beside each other at a time (`paired`).
struct PlacedWeights {
    cells: Vec<(u32, f32)>,
    paired: Paired,
}

/// The weights of cells side by side taken two at a time, as a cell's four channels are
/// a vector of eight with its neighbour's: each pair's first cell and its two weights
/// (spread over the vector's halves as they are used: eight numbers a pair made a
/// frame's weights 64 KB, read from the second-level cache a pixel at a time); the cells
/// left over alone. By pattern and offset as `Spread::ranges`: `(pairs, singles)` ranges
/// of each.
struct Paired {
    pairs: Vec<(u32, [f32; 2])>,
    singles: Vec<(u32, f32)>,
    /// With the sum of each range's weights.
    ranges: Vec<([u32; 4], f32)>,
}

impl Paired {
    /// The pairs and singles of `cells`, weights by `ranges` (a range's cells in order, all
    /// of one pixel): two cells make a pair where the second follows the first in the
    /// sample buffer.
    fn new(cells: &[(u32, f32)], ranges: &[(usize, usize, f32)]) -> Paired {
        let mut paired = Paired {
            pairs: Vec::new(),
            singles: Vec::new(),
            ranges: Vec::with_capacity(ranges.len()),
        };
        for &(first, end, sum) in ranges {
            let (pairs, singles) = (paired.pairs.len() as u32, paired.singles.len() as u32);
            let mut rest = &cells[first..end];
            while let Some((&(k, w), after)) = rest.split_first() {
                match after.first() {
                    Some(&(next, v)) if next == k + 1 => {
                        paired.pairs.push((k, [w, v]));
                        rest = &after[1..];
                    }
                    _ => {
                        paired.singles.push((k, w));
                        rest = after;
                    }
                }
            }
            let ends = [paired.pairs.len() as u32, paired.singles.len() as u32];
            paired
                .ranges
                .push(([pairs, ends[0], singles, ends[1]], sum));
        }
        paired
    }
}

/// A filter's weights for the samples of each jitter pattern at each pixel offset, so
/// filtering is multiplying and adding.
pub struct Spread {
    reach: (usize, usize),
    /// The samples that count and their weights, per pattern and offset `(dx, dy)` from
    /// the pixel filtered (rows from `-reach.1`, `dx` fastest): `ranges` of `weights`,
    /// each with the sum of its weights, so a pixel's total takes one addition per
    /// neighbour instead of one per sample.
    weights: Vec<(usize, f32)>,
    ranges: Vec<(usize, usize, f32)>,
    /// Samples across a pixel.
    sx: usize,
    /// `weights` with each sample's cell from its pixel's first, for the rows of cells
    /// that sample buffers have had (a frame's buckets have one or two widths): the
    /// filter's inner loop then reads a cell and a weight and adds.
    placed: Mutex<Vec<(usize, Placed)>>,
}

impl Spread {
    /// `weights` placed for a sample buffer whose rows are `row` cells long.
    fn placed(&self, row: usize) -> Placed {
        let mut placed = self.placed.lock().unwrap_or_else(PoisonError::into_inner);
        if let Some((_, cells)) = placed.iter().find(|(r, _)| *r == row) {
            return Arc::clone(cells);
        }
        let sx = self.sx;
        let cells: Vec<(u32, f32)> = self
            .weights
            .iter()
            .map(|&(k, w)| (((k / sx) * row + k % sx) as u32, w))
            .collect();
        let paired = Paired::new(&cells, &self.ranges);
        let placed_weights: Placed = Arc::new(PlacedWeights { cells, paired });
        placed.push((row, Arc::clone(&placed_weights)));
        placed_weights
    }

    crate::cpu::dispatched! {
        /// Filters the resolved colour and alpha of a rectangle's samples (in `samples`' cell
        /// order) into the pixels of the rectangle `x0, y0, width, height` of the image, which
        /// should lie inside it with the filter's reach (a pixel whose reach the samples miss
        /// is weighed by those there are): four floats per pixel, the samples taken two at a
        /// time where they lie side by side (`Paired`), a vector of eight floats.
        pub fn apply_rgba(&self, samples: &Samples, values: &[[f32; 4]], rect: [usize; 4]) -> Vec<f32>
            = apply_rgba_here, apply_rgba_avx2
    }

    /// The body of `apply_rgba`, compiled once per instruction set. Its own loops rather
    /// than `each_pixel`'s closures: the hottest part of filtering a frame, where the
    /// sources' places came to as many instructions as the samples' sums.
    #[inline(always)]
    fn apply_rgba_here<const WIDE: bool>(
        &self,
        samples: &Samples,
        values: &[[f32; 4]],
        [x0, y0, width, height]: [usize; 4],
    ) -> Vec<f32> {
        let mut out = vec![0.0; width * height * 4];
        let placed = self.placed(samples.row());
        let paired = &placed.paired;
        let (rx, ry) = (self.reach.0 as isize, self.reach.1 as isize);
        let across = 2 * self.reach.0 + 1;
        let offsets = across * (2 * self.reach.1 + 1);
        let (ax, ay) = (samples.x0, samples.y0);
        let (bx, by) = (ax + samples.width as isize, ay + samples.height as isize);
        // Cells from one pixel to the next across, and down.
        let (sx, band) = (samples.sx, samples.sy * samples.row());
        let flat: &[f32] = bytemuck::cast_slice(values);
        // By construction (`Paired::new`) a pair's two cells are two of one pixel's, whose
        // last is at most the last of `values` (checked here), and a range's pairs and
        // singles within their lists; the ranges are one per pattern and offset. The loads
        // below read within them all.
        assert!(
            flat.len() >= 4 * band * samples.height && paired.ranges.len() == PATTERNS * offsets
        );
        for y in y0..y0 + height {
            let py = y as isize;
            let rows = (py - ry).max(ay)..(py + ry + 1).min(by);
            for x in x0..x0 + width {
                let px = x as isize;
                let columns = (px - rx).max(ax)..(px + rx + 1).min(bx);
                // Two sums of pairs take them in turn, so adding one need not wait for the
                // previous; cells alone have their own.
                let (mut even, mut odd) = (F8::<WIDE>::splat(0.0), F8::<WIDE>::splat(0.0));
                let mut alone = [0.0f32; 4];
                let mut total = 0.0;
                for ny in rows.clone() {
                    let line = (ny - ay) as usize;
                    let patterns = samples.patterns(ny);
                    let first_offset = (ny - py + ry) as usize * across;
                    for nx in columns.clone() {
                        let column = (nx - ax) as usize;
                        let range =
                            patterns[column] * offsets + first_offset + (nx - px + rx) as usize;
                        // SAFETY: a pattern is below `PATTERNS` and the offset below
                        // `offsets`: within `ranges`, whose ranges lie within their lists
                        // (above).
                        let &([p0, p1, s0, s1], weight) =
                            unsafe { paired.ranges.get_unchecked(range) };
                        total += weight;
                        let base = line * band + column * sx;
                        let pair = |&(k, w): &(u32, [f32; 2])| {
                            // SAFETY: within `values` (above).
                            F8::halves(w)
                                * unsafe { F8::load_unchecked(flat, 4 * (base + k as usize)) }
                        };
                        // SAFETY: the range's pairs lie within the list (above).
                        let mut pairs =
                            unsafe { paired.pairs.get_unchecked(p0 as usize..p1 as usize) }
                                .chunks_exact(2);
                        for two in &mut pairs {
                            even = even + pair(&two[0]);
                            odd = odd + pair(&two[1]);
                        }
                        if let [last] = pairs.remainder() {
                            even = even + pair(last);
                        }
                        // SAFETY: as its pairs, its singles (above).
                        let singles =
                            unsafe { paired.singles.get_unchecked(s0 as usize..s1 as usize) };
                        for &(k, w) in singles {
                            let v = &values[base + k as usize];
                            for q in 0..4 {
                                alone[q] += w * v[q];
                            }
                        }
                    }
                }
                if total != 0.0 {
                    let at = ((y - y0) * width + (x - x0)) * 4;
                    let sums = (even + odd).to_array();
                    // One slice, so the four channels are one vector add and divide.
                    let pixel: &mut [f32; 4] = (&mut out[at..at + 4]).try_into().unwrap();
                    for q in 0..4 {
                        pixel[q] = (sums[q] + sums[4 + q] + alone[q]) / total;
                    }
                }
            }
        }
        out
    }

    /// Filters `stride` floats per cell (the displays' variables) as `apply_rgba` filters
    /// colour: `stride` floats per pixel.
    pub fn apply(
        &self,
        samples: &Samples,
        values: &[f32],
        stride: usize,
        rect: [usize; 4],
    ) -> Vec<f32> {
        let [_, _, width, height] = rect;
        let mut out = vec![0.0; width * height * stride];
        let mut sum = vec![0.0f32; stride];
        self.each_pixel(samples, rect, |at, sources| {
            sum.fill(0.0);
            let total = sources.each(|base, weights| {
                for &(k, w) in weights {
                    let cell = base + k as usize;
                    let v = &values[cell * stride..(cell + 1) * stride];
                    for (acc, v) in sum.iter_mut().zip(v) {
                        *acc += w * v;
                    }
                }
            });
            if total != 0.0 {
                for (o, acc) in out[at * stride..(at + 1) * stride].iter_mut().zip(&sum) {
                    *o = acc / total;
                }
            }
        });
        out
    }

    /// Calls `pixel` for each pixel of `rect`, with its index in the rectangle and its
    /// sources.
    #[inline(always)]
    fn each_pixel(
        &self,
        samples: &Samples,
        [x0, y0, width, height]: [usize; 4],
        mut pixel: impl FnMut(usize, &Sources),
    ) {
        let (rx, ry) = (self.reach.0 as isize, self.reach.1 as isize);
        let (ax, ay) = (samples.x0, samples.y0);
        let (bx, by) = (ax + samples.width as isize, ay + samples.height as isize);
        let placed = self.placed(samples.row());
        for y in y0..y0 + height {
            for x in x0..x0 + width {
                let (px, py) = (x as isize, y as isize);
                let sources = Sources {
                    spread: self,
                    samples,
                    placed: &placed.cells,
                    x: px,
                    y: py,
                    columns: (px - rx).max(ax)..(px + rx + 1).min(bx),
                    rows: (py - ry).max(ay)..(py + ry + 1).min(by),
                };
                pixel((y - y0) * width + (x - x0), &sources);
            }
        }
    }
}

/// The samples that reach one pixel: those of the pixels within the filter's reach.
struct Sources<'a> {
    spread: &'a Spread,
    samples: &'a Samples,
    /// The spread's weights with each sample's cell from its pixel's first.
    placed: &'a [(u32, f32)],
    x: isize,
    y: isize,
    columns: Range<isize>,
    rows: Range<isize>,
}

impl Sources<'_> {
    /// Calls `f` with each pixel within reach: its first cell and the place of its
    /// pattern's weights.
    #[inline(always)]
    fn pixels(&self, mut f: impl FnMut(usize, usize)) {
        let (rx, ry) = self.spread.reach;
        let across = 2 * rx + 1;
        let offsets = across * (2 * ry + 1);
        for py in self.rows.clone() {
            for px in self.columns.clone() {
                let offset = (py - self.y + ry as isize) as usize * across
                    + (px - self.x + rx as isize) as usize;
                f(
                    self.samples.index(px, py, 0),
                    self.samples.pattern(px, py) * offsets + offset,
                );
            }
        }
    }

    /// Calls `add` with each pixel's first cell and the samples that count, by their cell
    /// from that one, with their weights; gives the sum of all the weights (0 where no
    /// sample reaches).
    #[inline(always)]
    fn each(&self, mut add: impl FnMut(usize, &[(u32, f32)])) -> f32 {
        let mut total = 0.0;
        self.pixels(|base, range| {
            let (first, end, sum) = self.spread.ranges[range];
            add(base, &self.placed[first..end]);
            total += sum;
        });
        total
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn filters_peak_at_the_centre_and_vanish_beyond_their_width() {
        for kind in [
            FilterKind::Box,
            FilterKind::Triangle,
            FilterKind::CatmullRom,
            FilterKind::Gaussian,
            FilterKind::Sinc,
        ] {
            let f = Filter {
                kind,
                xwidth: 2.0,
                ywidth: 2.0,
            };
            assert_eq!(f.weight(0.0, 0.0), 1.0, "{kind:?}");
            assert_eq!(f.weight(1.1, 0.0), 0.0, "{kind:?}");
            assert!(f.weight(0.5, 0.0) <= 1.0, "{kind:?}");
        }
        let g = Filter::default();
        assert!((g.weight(1.0, 0.0) - (-2.0f32).exp()).abs() < 1e-6);
    }

    #[test]
    fn a_constant_image_stays_constant_through_any_filter() {
        let samples = Samples::new([0, 0, 5, 4], 2, 2, 0);
        let values = [0.25, 0.5, 0.75, 1.0].repeat(5 * 4 * 4);
        for kind in [
            FilterKind::Box,
            FilterKind::Gaussian,
            FilterKind::CatmullRom,
        ] {
            let f = Filter {
                kind,
                xwidth: 3.0,
                ywidth: 3.0,
            };
            let out = f
                .spread(&samples.jitter)
                .apply(&samples, &values, 4, [1, 1, 3, 2]);
            for p in out.chunks(4) {
                for (c, want) in p.iter().zip([0.25, 0.5, 0.75, 1.0]) {
                    assert!((c - want).abs() < 1e-5, "{kind:?}: {p:?}");
                }
            }
        }
    }
}
