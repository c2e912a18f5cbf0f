//! What an environment map gives the rays of `occlusion()` and `indirectdiffuse()` that
//! meet nothing, and where to send more of them: a lat-long map's light is summed over
//! cells (its solid angle weighed in), and directions drawn in proportion to it, so a
//! probe's sun is found by the few rays that go towards it rather than by chance. Each
//! point's cosine-spread strata and as many rays drawn from the map are combined by
//! Veach's balance heuristic: a ray of either kind counts the sky it sees as
//! `sky × c / (c + p)` over the rays of its kind, `c` the cosine's density (cos θ / π) and
//! `p` the map's, which holds for a white sky as for a probe with a sun.

use std::f32::consts::{PI, TAU};

use chiaro_math::{Matrix4, Vector3};
use chiaro_texture::Environment;

use super::cone::frame_around;

/// Cells across and down the map's light is summed over, at most.
const ACROSS: usize = 256;
const DOWN: usize = 128;

/// Where a map's light is: by cell, rows from the top, the sum of the light of the cells
/// before it (row by row), and each row's sum before it.
pub(crate) struct Sampler {
    across: usize,
    down: usize,
    cells: Vec<f32>,
    rows: Vec<f32>,
    total: f32,
}

/// A direction's luminance.
pub(crate) fn luminance(c: [f32; 3]) -> f32 {
    (0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]).max(0.0)
}

/// The direction of place `(s, t)` of a lat-long map.
pub(crate) fn direction(s: f32, t: f32) -> [f32; 3] {
    let (lon, lat) = (TAU * s, PI * (0.5 - t));
    [lon.cos() * lat.cos(), lon.sin() * lat.cos(), lat.sin()]
}

/// The latitude of the top of row `j` of `down`.
fn latitude(j: usize, down: usize) -> f32 {
    PI * (0.5 - j as f32 / down as f32)
}

/// The difference of the sines of latitude across row `j` of `down`: the row's solid
/// angle over 2π.
fn band(j: usize, down: usize) -> f32 {
    latitude(j, down).sin() - latitude(j + 1, down).sin()
}

/// The index of the first of `sums` (ascending, from 0) above `x`, less one: the cell `x`
/// falls in.
fn find(sums: &[f32], x: f32) -> usize {
    sums.partition_point(|s| *s <= x).saturating_sub(1)
}

impl Sampler {
    /// The sampler of a lat-long map, read at the level nearest `ACROSS` by `DOWN`
    /// cells; `None` for a cube-face map or one with no light (its rays are then spread
    /// as the cosine alone).
    pub fn of(map: &Environment) -> Option<Sampler> {
        let Environment::LatLong(mip) = map else {
            return None;
        };
        let (w, h) = mip.resolution();
        let level = (0..mip.levels())
            .find(|l| (w >> l) <= ACROSS && (h >> l) <= DOWN)
            .unwrap_or(mip.levels().saturating_sub(1));
        let (across, down) = ((w >> level).max(1), (h >> level).max(1));
        Sampler::of_cells(across, down, |i, j| {
            let mut c = [0.0f32; 3];
            let (s, t) = (
                (i as f32 + 0.5) / across as f32,
                (j as f32 + 0.5) / down as f32,
            );
            mip.bilinear(level, [s, t], 1.0, 0, &mut c);
            luminance(c)
        })
    }

    /// The sampler of `across` by `down` cells of a lat-long layout, cell `(i, j)` (rows
    /// from the top) of the light `light(i, j)` gives per solid angle; `None` where none
    /// has any.
    pub fn of_cells(
        across: usize,
        down: usize,
        mut light: impl FnMut(usize, usize) -> f32,
    ) -> Option<Sampler> {
        let mut cells = Vec::with_capacity(across * down + 1);
        let mut rows = Vec::with_capacity(down + 1);
        let mut sum = 0.0f32;
        for j in 0..down {
            rows.push(sum);
            let band = band(j, down);
            for i in 0..across {
                cells.push(sum);
                sum += light(i, j).max(0.0) * band;
            }
        }
        cells.push(sum);
        rows.push(sum);
        (sum > 0.0 && sum.is_finite()).then_some(Sampler {
            across,
            down,
            cells,
            rows,
            total: sum,
        })
    }

    /// The light summed over the sphere, each cell's by its solid angle.
    pub fn integral(&self) -> f32 {
        self.total * TAU / self.across as f32
    }

    /// The density per solid angle of drawing `d` (in the map's space).
    pub fn density(&self, d: [f32; 3]) -> f32 {
        let Some([s, t]) = chiaro_texture::latlong::place(d) else {
            return 0.0;
        };
        let i = ((s * self.across as f32) as usize).min(self.across - 1);
        let j = ((t * self.down as f32) as usize).min(self.down - 1);
        let k = j * self.across + i;
        let cell = self.cells[k + 1] - self.cells[k];
        let solid_angle = TAU / self.across as f32 * band(j, self.down);
        if solid_angle <= 0.0 {
            return 0.0;
        }
        cell / self.total / solid_angle
    }

    /// A direction drawn from the map's light for the point `(a, b)` of the unit square,
    /// in the map's space.
    pub fn draw(&self, (a, b): (f32, f32)) -> [f32; 3] {
        let x = a * self.total;
        let j = find(&self.rows, x).min(self.down - 1);
        // Within the row, the cells' sums run from the row's start.
        let row = &self.cells[j * self.across..(j + 1) * self.across + 1];
        let k = find(row, x).min(self.across - 1);
        let (lo, hi) = (row[k], row[k + 1]);
        let along = if hi > lo {
            ((x - lo) / (hi - lo)).clamp(0.0, 1.0)
        } else {
            0.5
        };
        let s = (k as f32 + along) / self.across as f32;
        // Evenly over the cell's solid angle: its sine of latitude drawn evenly.
        let (high, low) = (latitude(j, self.down), latitude(j + 1, self.down));
        let sine = high.sin() + b * (low.sin() - high.sin());
        let lat = sine.clamp(-1.0, 1.0).asin();
        direction(s, 0.5 - lat / PI)
    }
}

/// A call's environment map, placed: what it holds along a direction of the shader's
/// space, where to draw rays towards, and how wide a ray's share of the sky is.
pub(super) struct Sky<'e> {
    pub map: &'e Environment,
    pub sampler: Option<&'e Sampler>,
    /// From the shader's space to the map's, and back.
    pub to_map: Matrix4,
    pub from_map: Matrix4,
    /// The angle a ray stands for, as the map's footprint.
    pub width: f32,
}

fn moved(m: &Matrix4, d: [f32; 3]) -> [f32; 3] {
    let v = m.transform_vector(Vector3::new(d[0], d[1], d[2]));
    [v.x, v.y, v.z]
}

impl Sky<'_> {
    /// What the map holds along `d` (the shader's space).
    pub fn along(&self, d: [f32; 3]) -> [f32; 3] {
        let Some([u, v, w]) = frame_around(moved(&self.to_map, d)) else {
            return [0.0; 3];
        };
        let across = |a: [f32; 3]| a.map(|x| x * self.width);
        crate::textures::environment_along(self.map, w, across(u), across(v))
    }

    /// The map's density of drawing `d` (the shader's space), 0 without a sampler.
    pub fn density(&self, d: [f32; 3]) -> f32 {
        self.sampler
            .map_or(0.0, |s| s.density(moved(&self.to_map, d)))
    }

    /// A direction drawn from the map's light, in the shader's space.
    pub fn draw(&self, square: (f32, f32)) -> Option<[f32; 3]> {
        let d = moved(&self.from_map, self.sampler?.draw(square));
        frame_around(d).map(|[_, _, w]| w)
    }

    /// What a ray along `d` that meets nothing counts of the sky, for a point of normal
    /// `n`: the sky there weighed by the balance heuristic between the cosine's density
    /// and the map's (all of it without a sampler).
    pub fn seen(&self, d: [f32; 3], n: [f32; 3]) -> [f32; 3] {
        let sky = self.along(d);
        if self.sampler.is_none() {
            return sky;
        }
        let c = (d[0] * n[0] + d[1] * n[1] + d[2] * n[2]).max(0.0) / PI;
        let p = self.density(d);
        if c + p <= 0.0 {
            return [0.0; 3];
        }
        sky.map(|x| x * c / (c + p))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use chiaro_texture::{Image, MipMap, Wrap};

    /// A lat-long map `w` by `h` of `light` at each place.
    fn map(w: usize, h: usize, light: impl Fn(f32, f32) -> f32) -> Environment {
        let mut data = Vec::with_capacity(w * h * 3);
        for j in 0..h {
            for i in 0..w {
                let v = light((i as f32 + 0.5) / w as f32, (j as f32 + 0.5) / h as f32);
                data.extend([v, v, v]);
            }
        }
        let image = Image::new(w, h, 3, data);
        Environment::LatLong(MipMap::new(image, [Wrap::Periodic, Wrap::Clamp]))
    }

    #[test]
    fn a_white_sky_is_drawn_evenly_over_the_sphere() {
        let sampler = Sampler::of(&map(64, 32, |_, _| 1.0)).expect("light");
        // Uniform over the sphere: 1 / 4π everywhere, and a quarter of the draws in each
        // octant-pair above and below.
        for d in [[1.0, 0.0, 0.0], [0.0, 0.6, 0.8], [0.0, 0.0, -1.0 + 1e-3]] {
            let p = sampler.density(d);
            assert!((p - 1.0 / (4.0 * PI)).abs() < 0.01, "{d:?}: {p}");
        }
        let up = (0..1024)
            .map(|i| sampler.draw(((i as f32 + 0.5) / 1024.0, 0.37)))
            .filter(|d| d[2] > 0.0)
            .count();
        assert!((up as f32 / 1024.0 - 0.5).abs() < 0.02, "{up} of 1024 up");
    }

    #[test]
    fn a_sun_draws_the_rays_towards_it() {
        // A bright cell near longitude 90°, latitude 45°, on a dim sky.
        let sampler = Sampler::of(&map(64, 32, |s, t| {
            if (s - 0.25).abs() < 0.02 && (t - 0.25).abs() < 0.02 {
                1000.0
            } else {
                0.01
            }
        }))
        .expect("light");
        let sun = direction(0.25, 0.25);
        let near = (0..256)
            .map(|i| sampler.draw(((i as f32 + 0.5) / 256.0, 0.5)))
            .filter(|d| d.iter().zip(&sun).map(|(a, b)| a * b).sum::<f32>() > 0.98)
            .count();
        assert!(near > 200, "{near} of 256 towards the sun");
        assert!(sampler.density(sun) > 100.0 * sampler.density([0.0, 0.0, -1.0]));
    }
}
