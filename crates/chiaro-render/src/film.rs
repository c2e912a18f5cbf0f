//! The film: pixels after filtering, the `Imager` shader run over them, `Exposure`, and
//! `Quantize` with dither (RI spec §4.1.3). Pixels hold premultiplied colour and alpha.

use chiaro_vm::{Grid, Input, Instance, RendererServices, Report};

use crate::aov::{width, Channel};
use crate::options::{Exposure, Quantize};

/// Rows the imager shades at once: a grid of this many rows of the image.
const ROWS_PER_GRID: usize = 16;

/// Colour and coverage per pixel, rows from the top.
#[derive(Clone, Debug, PartialEq)]
pub struct Film {
    pub width: usize,
    pub height: usize,
    /// Where the film's first pixel lies in the image (`CropWindow`).
    pub origin: (usize, usize),
    /// `[r, g, b, a]` per pixel.
    pub pixels: Vec<[f32; 4]>,
    /// The displays' variables, `channels`' floats per pixel.
    pub extra: Vec<f32>,
    pub channels: Vec<Channel>,
    /// The nearest opaque depth at each pixel, where a display asks for it.
    pub depth: Option<Vec<f32>>,
    /// The light each pixel lets through as a function of depth, where a deep shadow map
    /// is displayed.
    pub deep: Option<Vec<Vec<chiaro_texture::deep::Knot>>>,
}

impl Film {
    /// A film of nothing: colour 0, alpha 0, as an empty world leaves it.
    pub fn empty(width: usize, height: usize) -> Film {
        Film {
            width,
            height,
            origin: (0, 0),
            pixels: vec![[0.0; 4]; width * height],
            extra: Vec::new(),
            channels: Vec::new(),
            depth: None,
            deep: None,
        }
    }

    /// Value `c` of pixel `i`: 0 to 3 colour and alpha, 4 depth (the largest float where
    /// nothing was seen), 5 on the displays' variables (0 where the film has none).
    pub fn value(&self, i: usize, c: usize) -> f32 {
        match c {
            0..=3 => self.pixels[i][c],
            4 => self.depth.as_ref().map_or(f32::MAX, |d| d[i]),
            _ => {
                let w = width(&self.channels);
                self.extra.get(i * w + c - 5).copied().unwrap_or(0.0)
            }
        }
    }

    /// Runs an imager shader over every pixel with the spec's imager globals: `P` the
    /// pixel's centre in raster coordinates, `Ci`, `Oi` (1 where covered) and `alpha`; and
    /// Aqsis's `s` and `t`, the centre's raster x and y.
    pub fn run_imager(
        &mut self,
        imager: &Instance,
        services: &mut dyn RendererServices,
        report: &mut Report,
    ) {
        let w = self.width;
        for first in (0..self.height).step_by(ROWS_PER_GRID) {
            let rows = ROWS_PER_GRID.min(self.height - first);
            let n = w * rows;
            let mut planes = [
                vec![0.0; 3 * n],
                vec![0.0; 3 * n],
                vec![0.0; 3 * n],
                vec![0.0; n],
            ];
            for i in 0..n {
                let (x, y) = (i % w, first + i / w);
                let px = self.pixels[y * w + x];
                let [p, ci, oi, alpha] = &mut planes;
                p[i] = (self.origin.0 + x) as f32 + 0.5;
                p[n + i] = (self.origin.1 + y) as f32 + 0.5;
                for k in 0..3 {
                    ci[k * n + i] = px[k];
                    oi[k * n + i] = px[3];
                }
                alpha[i] = px[3];
            }
            let grid = Grid::regular(w, rows, 1.0, 1.0);
            let (mut run, _) = imager.start(n);
            for (name, values) in ["P", "Ci", "Oi", "alpha"].iter().zip(&planes) {
                let _ = run.set_global(name, Input::Varying(values));
            }
            let _ = run.set_global("s", Input::Varying(&planes[0][..n]));
            let _ = run.set_global("t", Input::Varying(&planes[0][n..2 * n]));
            run.set_seed(0x1ea9e, (first * w) as u64);
            run.execute(&grid, services, report, None);
            let ci = run
                .get("Ci")
                .map(|(_, v)| v.to_vec())
                .unwrap_or_else(|| planes[1].clone());
            let alpha = run
                .get("alpha")
                .map(|(_, v)| v.to_vec())
                .unwrap_or_else(|| planes[3].clone());
            for i in 0..n {
                let (x, y) = (i % w, first + i / w);
                let px = &mut self.pixels[y * w + x];
                for k in 0..3 {
                    px[k] = ci[k * n + i];
                }
                px[3] = alpha[i];
            }
        }
    }

    /// `Exposure gain gamma` on colour: `(gain · c)^(1/gamma)`; alpha is left alone.
    pub fn expose(&mut self, e: &Exposure) {
        if e.gain == 1.0 && e.gamma == 1.0 {
            return;
        }
        let inverse = if e.gamma > 0.0 { 1.0 / e.gamma } else { 1.0 };
        for px in &mut self.pixels {
            for c in &mut px[..3] {
                *c = (e.gain * *c).max(0.0).powf(inverse);
            }
        }
    }
}

/// A dither offset in [-1, 1) from the pixel and channel alone, so the same image comes
/// out whatever the thread count.
fn dither_noise(x: usize, y: usize, channel: usize) -> f32 {
    let mut h = (x as u64) << 40 ^ (y as u64) << 16 ^ channel as u64 ^ 0x9e37_79b9_7f4a_7c15;
    h = (h ^ (h >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    h = (h ^ (h >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    h ^= h >> 31;
    (h >> 40) as f32 / (1u64 << 23) as f32 - 1.0
}

/// `Quantize` worked out once per display: `value = round(one · v + dither · noise)`
/// clamped to `[min, max]` (RI spec), with nothing left to test per value but the two
/// bounds. Quantizing with `f32::clamp` and a branching round was nearly all of writing
/// an HD frame, a seventh of the whole render.
#[derive(Clone, Copy, Debug)]
pub struct Quantizer {
    one: f32,
    min: f32,
    max: f32,
    dither: f32,
    /// `one == 0`: values are left as they are.
    off: bool,
}

impl Quantizer {
    pub fn new(q: &Quantize) -> Quantizer {
        Quantizer {
            one: q.one as f32,
            min: q.min as f32,
            max: q.max as f32,
            dither: q.dither,
            off: q.one == 0,
        }
    }

    /// The value stored for `v` at channel `channel` of pixel `(x, y)`. NaN stays NaN, as
    /// `f32::clamp` leaves it; bounds the wrong way round (the request warns) give `min`
    /// below it and `max` otherwise, rather than a panic.
    #[inline(always)]
    pub fn apply(&self, v: f32, x: usize, y: usize, channel: usize) -> f32 {
        self.apply_rounding(v, (x, y, channel), round)
    }

    /// `apply`, rounding by `round`: `f32::round` where SSE4.1 makes it a few vector
    /// instructions (the AVX2 copy of a row's loop), where `round`'s conversion to an
    /// integer stays one lane at a time. The two give the same bits.
    #[inline(always)]
    pub fn apply_rounding(
        &self,
        v: f32,
        (x, y, channel): (usize, usize, usize),
        round: impl Fn(f32) -> f32,
    ) -> f32 {
        if self.off {
            return v;
        }
        let noise = if self.dither != 0.0 {
            self.dither * dither_noise(x, y, channel)
        } else {
            0.0
        };
        let r = round(self.one * v + noise);
        if r < self.min {
            self.min
        } else if r > self.max {
            self.max
        } else {
            r
        }
    }
}

/// `x.round()` (halves away from zero) without a branch the compiler keeps: `f32::round`
/// is a call to the C library on x86-64 without SSE4.1.
#[inline(always)]
pub(crate) fn round(x: f32) -> f32 {
    // Truncated toward zero (keeping the sign of a zero), the part left is exact while
    // `|x| < 2^23`; beyond it every float is whole, and NaN fails the test and stays.
    let whole = (x as i32 as f32).copysign(x);
    let part = x - whole;
    let step = if part >= 0.5 {
        1.0
    } else if part <= -0.5 {
        -1.0
    } else {
        0.0
    };
    // A sum of zero keeps the sign of `x`, as `-0.3` rounds to `-0`.
    if x.abs() < 8_388_608.0 {
        (whole + step).copysign(x)
    } else {
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantize_rounds_dithers_and_clamps() {
        let q = Quantize {
            one: 255,
            min: 0,
            max: 255,
            dither: 0.0,
        };
        let plain = Quantizer::new(&q);
        assert_eq!(plain.apply(0.5, 0, 0, 0), 128.0);
        assert_eq!(plain.apply(2.0, 0, 0, 0), 255.0);
        assert_eq!(plain.apply(-1.0, 0, 0, 0), 0.0);
        assert!(plain.apply(f32::NAN, 0, 0, 0).is_nan());
        let d = Quantizer::new(&Quantize { dither: 0.5, ..q });
        // Dither moves a value by at most half a step, and averages out.
        let values: Vec<f32> = (0..1000).map(|i| d.apply(0.3, i, 3, 0)).collect();
        assert!(values.iter().all(|v| *v == 76.0 || *v == 77.0));
        let mean = values.iter().sum::<f32>() / 1000.0;
        assert!((mean - 76.5).abs() < 0.1, "{mean}");
    }

    #[test]
    fn round_gives_the_bits_of_the_librarys_round() {
        let mut xs = vec![
            0.0,
            -0.0,
            0.5,
            -0.5,
            1.5,
            -1.5,
            2.5,
            0.49999997,
            -0.49999997,
            8_388_607.5,
            8_388_608.0,
            1e30,
            -1e30,
            f32::INFINITY,
            f32::NEG_INFINITY,
            254.5,
            255.49998,
        ];
        // Every step across a few units, and spread over the range quantize sees.
        xs.extend((0..200_000).map(|i| i as f32 * 0.000_61 - 61.0));
        xs.extend((0..10_000).map(|i| (i as f32 * 7.77).sin() * 70_000.0));
        for x in xs {
            assert_eq!(round(x).to_bits(), x.round().to_bits(), "{x}");
        }
        assert!(round(f32::NAN).is_nan());
    }

    #[test]
    fn exposure_applies_gain_then_gamma() {
        let mut f = Film::empty(1, 1);
        f.pixels[0] = [0.25, 1.0, 0.0, 0.5];
        f.expose(&Exposure {
            gain: 2.0,
            gamma: 2.0,
        });
        let p = f.pixels[0];
        assert!((p[0] - 0.5f32.sqrt()).abs() < 1e-6);
        assert!((p[1] - 2.0f32.sqrt()).abs() < 1e-6);
        assert_eq!((p[2], p[3]), (0.0, 0.5));
    }
}
