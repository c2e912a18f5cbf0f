//! Pictures resampled to another size (`txmake -resize`): separable, each axis in turn,
//! with one of the filters PRMan's `txmake -filter` names, stretched over the source
//! texels an output texel covers when it shrinks, so a picture made smaller is filtered
//! rather than point-sampled. Outside the picture the texels are found as its wrap modes
//! say.

use rayon::prelude::*;

use crate::decode::Image;
use crate::mip::Wrap;

/// A resampling filter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Resample {
    Box,
    Triangle,
    Gaussian,
    CatmullRom,
    Mitchell,
    /// Lanczos-windowed sinc, three lobes.
    Sinc,
}

impl Resample {
    /// The filter of a name as `txmake -filter` spells it.
    pub fn named(name: &str) -> Option<Resample> {
        Some(match name {
            "box" | "point" => Resample::Box,
            "triangle" | "bilinear" => Resample::Triangle,
            "gaussian" => Resample::Gaussian,
            "catmull-rom" | "catmullrom" => Resample::CatmullRom,
            "mitchell" => Resample::Mitchell,
            "sinc" | "lanczos3" | "lanczos" => Resample::Sinc,
            _ => return None,
        })
    }

    /// The filter's width (twice its reach) as the RI spec's filter of its name is given
    /// it where it has the shape `weight` draws: `MakeTexture "gaussian" 2 2` is `weight`
    /// itself, `"gaussian" 4 4` it stretched twice.
    pub fn natural_width(self) -> f32 {
        match self {
            Resample::Box => 1.0,
            Resample::Triangle | Resample::Gaussian => 2.0,
            Resample::CatmullRom | Resample::Mitchell => 4.0,
            Resample::Sinc => 6.0,
        }
    }

    /// How far the filter reaches, in texels of the output at one texel a texel.
    fn radius(self) -> f32 {
        match self {
            Resample::Box => 0.5,
            Resample::Triangle => 1.0,
            Resample::Gaussian => 1.5,
            Resample::CatmullRom | Resample::Mitchell => 2.0,
            Resample::Sinc => 3.0,
        }
    }

    /// The filter's weight at distance `x`.
    fn weight(self, x: f32) -> f32 {
        let x = x.abs();
        match self {
            Resample::Box => (x < 0.5) as u8 as f32,
            Resample::Triangle => (1.0 - x).max(0.0),
            // Falls to a hundredth of its peak at the radius.
            Resample::Gaussian => (-2.0 * x * x).exp(),
            Resample::CatmullRom => cubic(x, 0.0, 0.5),
            Resample::Mitchell => cubic(x, 1.0 / 3.0, 1.0 / 3.0),
            Resample::Sinc => {
                if x < 1e-6 {
                    1.0
                } else if x < 3.0 {
                    let p = std::f32::consts::PI * x;
                    3.0 * p.sin() * (p / 3.0).sin() / (p * p)
                } else {
                    0.0
                }
            }
        }
    }
}

/// Mitchell and Netravali's family of cubics (`b`, `c`), at `x >= 0`.
fn cubic(x: f32, b: f32, c: f32) -> f32 {
    let (x2, x3) = (x * x, x * x * x);
    let v = if x < 1.0 {
        (12.0 - 9.0 * b - 6.0 * c) * x3 + (-18.0 + 12.0 * b + 6.0 * c) * x2 + (6.0 - 2.0 * b)
    } else if x < 2.0 {
        (-b - 6.0 * c) * x3
            + (6.0 * b + 30.0 * c) * x2
            + (-12.0 * b - 48.0 * c) * x
            + (8.0 * b + 24.0 * c)
    } else {
        0.0
    };
    v / 6.0
}

/// `image` resampled to `width × height` with `filter`, wrapping as `wrap` says.
pub fn resize(image: &Image, size: (usize, usize), filter: Resample, wrap: [Wrap; 2]) -> Image {
    resize_scaled(image, size, (filter, [1.0; 2]), wrap)
}

/// `resize` with the filter stretched `scale` times across and down (a filter width over
/// its `natural_width`).
pub fn resize_scaled(
    image: &Image,
    (width, height): (usize, usize),
    (filter, scale): (Resample, [f32; 2]),
    wrap: [Wrap; 2],
) -> Image {
    let c = image.channels;
    let across = axis(image.width, width, (filter, scale[0]), wrap[0]);
    let mut wide = vec![0.0f32; width * image.height * c];
    let line = (width * c).max(1);
    wide.par_chunks_mut(line).enumerate().for_each(|(y, out)| {
        let row = &image.data[y * image.width * c..(y + 1) * image.width * c];
        match c {
            1 => row_across::<1>(row, &across, out),
            3 => row_across::<3>(row, &across, out),
            4 => row_across::<4>(row, &across, out),
            _ => {
                for (texel, taps) in out.chunks_exact_mut(c).zip(&across) {
                    for &(i, w) in taps {
                        for (o, v) in texel.iter_mut().zip(&row[i * c..(i + 1) * c]) {
                            *o += w * v;
                        }
                    }
                }
            }
        }
    });
    let down = axis(image.height, height, (filter, scale[1]), wrap[1]);
    let mut data = vec![0.0f32; width * height * c];
    data.par_chunks_mut(line)
        .zip(&down)
        .for_each(|(out, taps)| {
            for &(i, w) in taps {
                for (o, v) in out.iter_mut().zip(&wide[i * line..(i + 1) * line]) {
                    *o += w * v;
                }
            }
        });
    // The picture's other facts, not its texels (nor its file's own levels, which are of
    // its old size).
    let mut resized = Image::new(width, height, c, data);
    (resized.depth, resized.wrap) = (image.depth, image.wrap);
    (resized.shadow, resized.envmap) = (image.shadow, image.envmap);
    resized
}

/// One row resampled across, `C` channels a texel (a fixed count, so a texel's channels
/// are one small array the compiler keeps in registers).
fn row_across<const C: usize>(row: &[f32], across: &[Vec<(usize, f32)>], out: &mut [f32]) {
    for (texel, taps) in out.chunks_exact_mut(C).zip(across) {
        let mut sum = [0.0f32; C];
        for &(i, w) in taps {
            let v: &[f32; C] = row[i * C..(i + 1) * C].try_into().expect("C values");
            for k in 0..C {
                sum[k] += w * v[k];
            }
        }
        texel.copy_from_slice(&sum);
    }
}

/// For each of `to` output texels along an axis of `from`, the source texels it weighs and
/// their weights (summing to 1).
fn axis(
    from: usize,
    to: usize,
    (filter, widen): (Resample, f32),
    wrap: Wrap,
) -> Vec<Vec<(usize, f32)>> {
    let scale = from as f32 / to as f32;
    let stretch = scale.max(1.0) * widen.max(1e-3);
    let reach = filter.radius() * stretch;
    (0..to)
        .map(|x| {
            let centre = (x as f32 + 0.5) * scale;
            let (lo, hi) = (
                (centre - reach - 0.5).floor() as i64,
                (centre + reach - 0.5).ceil() as i64,
            );
            let mut taps: Vec<(usize, f32)> = Vec::new();
            for i in lo..=hi {
                let w = filter.weight((i as f32 + 0.5 - centre) / stretch);
                if w == 0.0 {
                    continue;
                }
                let Some(at) = edge(wrap).place(i, from) else {
                    continue;
                };
                match taps.iter_mut().find(|(j, _)| *j == at) {
                    Some(tap) => tap.1 += w,
                    None => taps.push((at, w)),
                }
            }
            let sum: f32 = taps.iter().map(|(_, w)| w).sum();
            if sum.abs() < 1e-12 {
                // Only a box narrower than the texels can miss them all: take the nearest.
                let at = edge(wrap).place(centre.floor() as i64, from).unwrap_or(0);
                return vec![(at, 1.0)];
            }
            taps.iter().map(|&(i, w)| (i, w / sum)).collect()
        })
        .collect()
}

/// How a resize reads past an axis' ends: as its wrap mode says, but black reads the edge,
/// as a resize should not darken it.
fn edge(wrap: Wrap) -> Wrap {
    match wrap {
        Wrap::Black => Wrap::Clamp,
        other => other,
    }
}

/// The size `txmake -resize` asks for of one axis of `n`: the power of two at or above
/// (`"up"`), at or below (`"down"`), or nearest (`"round"`); `"none"` keeps it. The forms
/// with a trailing `-` are the same here (they differ in PRMan only in the texture
/// coordinates a non-square texture spans, which are 0 to 1 here either way).
pub fn resized(mode: &str, n: usize) -> Option<usize> {
    let (up, down) = (
        n.next_power_of_two(),
        n.next_power_of_two() >> (!n.is_power_of_two()) as u32,
    );
    Some(match mode.trim_end_matches('-') {
        "none" => n,
        "up" => up,
        "down" => down.max(1),
        "round" => {
            if n - down.max(1) <= up - n {
                down.max(1)
            } else {
                up
            }
        }
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_gradient_stays_a_gradient_through_every_filter() {
        let image = Image::from_fn(20, 6, 2, |x, y| vec![(x as f32 + 0.5) / 20.0, y as f32]);
        for name in [
            "box",
            "triangle",
            "gaussian",
            "catmull-rom",
            "mitchell",
            "sinc",
        ] {
            let f = Resample::named(name).unwrap();
            let r = resize(&image, (32, 6), f, [Wrap::Clamp; 2]);
            assert_eq!((r.width, r.height, r.channels), (32, 6, 2));
            // Away from the edges (where clamping bends it) the ramp is read back; a box
            // made larger takes the nearest texel, within half of one.
            let within = if f == Resample::Box {
                0.5 / 20.0 + 1e-6
            } else {
                0.01
            };
            for x in 6..26 {
                let want = (x as f32 + 0.5) / 32.0;
                let got = r.data[(2 * 32 + x) * 2];
                assert!((got - want).abs() < within, "{name} {x}: {got} not {want}");
                assert!((r.data[(2 * 32 + x) * 2 + 1] - 2.0).abs() < 1e-5);
            }
        }
    }

    #[test]
    fn shrinking_a_checker_filters_it_to_its_mean() {
        let image = Image::from_fn(64, 64, 1, |x, y| vec![((x + y) % 2) as f32]);
        let r = resize(&image, (8, 8), Resample::Gaussian, [Wrap::Periodic; 2]);
        assert!(
            r.data.iter().all(|v| (v - 0.5).abs() < 0.01),
            "{:?}",
            &r.data[..8]
        );
    }

    #[test]
    fn sizes_go_to_powers_of_two_as_asked() {
        assert_eq!(resized("up", 300), Some(512));
        assert_eq!(resized("down", 300), Some(256));
        assert_eq!(resized("round", 300), Some(256));
        assert_eq!(resized("round-", 400), Some(512));
        assert_eq!(resized("up", 256), Some(256));
        assert_eq!(resized("down", 256), Some(256));
        assert_eq!(resized("none", 300), Some(300));
        assert_eq!(resized("sideways", 300), None);
    }
}
