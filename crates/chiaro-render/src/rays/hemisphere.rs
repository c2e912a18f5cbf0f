//! A point's hemisphere for `occlusion()` and `indirectdiffuse()`: its rays in rings of
//! the angle from the normal and sectors around it (Ward and Heckbert's strata), one ray
//! jittered within each stratum by a hash of the point (so the same bits come out at any
//! thread count), the rings spaced so each holds an equal share of the cosine-weighted
//! (or, `"distribution" "uniform"`, the solid-angle-weighted) hemisphere or cone. What
//! each ray brings and how far it went give the point's answer, and for the irradiance
//! cache the answer's validity radius and its rotation and translation gradients.

use std::f32::consts::{PI, TAU};

use super::cone::Spread;
use crate::irradiance::Record;

/// How a point's rays are laid out.
#[derive(Clone, Copy, Debug)]
pub(super) struct Strata {
    pub rings: usize,
    pub sectors: usize,
    /// The cone's half-angle's sine squared and cosine.
    sin2_max: f32,
    cos_max: f32,
    spread: Spread,
}

impl Strata {
    /// At least `samples` strata (rings by about π times as many sectors, as Ward and
    /// Heckbert lay them out) over the cone of half-angle `cone` (radians, at most a
    /// hemisphere).
    pub fn new(samples: usize, cone: f32, spread: Spread) -> Strata {
        let samples = samples.max(1);
        let rings = ((samples as f32 / PI).sqrt().floor() as usize).clamp(1, samples);
        let sectors = samples.div_ceil(rings);
        let cone = cone.clamp(0.0, PI / 2.0);
        Strata {
            rings,
            sectors,
            sin2_max: cone.sin().powi(2),
            cos_max: cone.cos(),
            spread,
        }
    }

    pub fn count(&self) -> usize {
        self.rings * self.sectors
    }

    /// Whether the gradients can be had: Ward and Heckbert's are for the whole
    /// cosine-weighted hemisphere.
    fn whole(&self) -> bool {
        self.spread == Spread::Cosine && self.cos_max < 1e-4
    }

    /// The cosine of the angle from the normal at a ring's fraction `x` (0 at the normal,
    /// 1 at the cone's edge).
    fn cos_at(&self, x: f32) -> f32 {
        match self.spread {
            Spread::Cosine => (1.0 - x * self.sin2_max).max(0.0).sqrt(),
            Spread::Uniform => 1.0 - x * (1.0 - self.cos_max),
        }
    }

    /// The unit direction of stratum `s` (ring `s / sectors`, sector `s % sectors`) at
    /// `(a, b)` within it, in the frame `[u, v, n]`.
    pub fn direction(&self, frame: [[f32; 3]; 3], s: usize, (a, b): (f32, f32)) -> [f32; 3] {
        let (j, k) = (s / self.sectors, s % self.sectors);
        let cos = self.cos_at((j as f32 + a) / self.rings as f32);
        let sin = (1.0 - cos * cos).max(0.0).sqrt();
        let phi = TAU * (k as f32 + b) / self.sectors as f32;
        let (x, y) = (sin * phi.cos(), sin * phi.sin());
        let [u, v, n] = frame;
        std::array::from_fn(|c| x * u[c] + y * v[c] + cos * n[c])
    }
}

/// What a point's rays brought: by stratum, what came along the ray (`light`) and how far
/// the ray went to what it met (infinite where it met nothing).
pub(super) struct Brought<'a> {
    pub strata: Strata,
    pub frame: [[f32; 3]; 3],
    pub light: &'a [[f32; 3]],
    pub distance: &'a [f32],
}

impl Brought<'_> {
    /// The mean of what the rays brought: the point's answer.
    pub fn mean(&self) -> [f32; 3] {
        let k = self.light.len().max(1) as f32;
        std::array::from_fn(|c| self.light.iter().map(|l| l[c]).sum::<f32>() / k)
    }

    /// The harmonic mean of the distances to what the rays met (infinite where they met
    /// nothing).
    fn harmonic(&self) -> f32 {
        // Folded from +0 (an empty `sum` is -0, whose inverse is -∞).
        let inverse = self
            .distance
            .iter()
            .filter(|d| d.is_finite())
            .fold(0.0f32, |sum, d| sum + 1.0 / d.max(1e-12));
        self.distance.len() as f32 / inverse
    }

    /// The record of this point at `p`: its answer valid within the harmonic mean
    /// distance of what its rays met, kept within `[least, most]`. Where that is made
    /// larger, the translation gradient is made as much smaller (Křivánek's
    /// correction): the gradient of a record in a crease, a hit a hair away, would carry
    /// its answer far past what it says over the wider reach.
    pub fn record(&self, p: [f32; 3], (least, most): (f32, f32)) -> Record {
        let harmonic = self.harmonic();
        let radius = harmonic.clamp(least, most.max(least));
        let (rotation, mut translation) = if self.strata.whole() {
            (self.rotation(), self.translation())
        } else {
            ([[0.0; 3]; 3], [[0.0; 3]; 3])
        };
        if harmonic < radius {
            let by = harmonic / radius;
            translation = translation.map(|g| g.map(|x| x * by));
        }
        Record {
            p,
            n: self.frame[2],
            radius,
            value: self.mean(),
            rotation,
            translation,
            extra: [0.0; 6],
        }
    }

    fn at(&self, j: usize, k: usize) -> ([f32; 3], f32) {
        let s = j * self.strata.sectors + k;
        (self.light[s], self.distance[s])
    }

    /// The direction in the base plane at angle `phi` around the normal.
    fn across(&self, phi: f32) -> [f32; 3] {
        let [u, v, _] = self.frame;
        std::array::from_fn(|c| phi.cos() * u[c] + phi.sin() * v[c])
    }

    /// How the answer changes as the normal turns: for a turn by the small vector `w`
    /// (the axis times the angle), by `w` dotted with this, by channel. The mean over
    /// the rays of what each brought times `n × ω / cos θ` (the cosine-weighted
    /// estimate of the answer's derivative), that taken at the middle of each stratum:
    /// `tan θ` along the direction a quarter-turn on from the ray's around the normal.
    fn rotation(&self) -> [[f32; 3]; 3] {
        let (m, sectors) = (self.strata.rings, self.strata.sectors);
        let mut g = [[0.0f32; 3]; 3];
        for k in 0..sectors {
            let phi = TAU * (k as f32 + 0.5) / sectors as f32;
            let v = self.across(phi + PI / 2.0);
            for j in 0..m {
                let sin2 = (j as f32 + 0.5) / m as f32;
                let tan = (sin2 / (1.0 - sin2)).sqrt();
                let (l, _) = self.at(j, k);
                for (c, gc) in g.iter_mut().enumerate() {
                    for (x, vx) in gc.iter_mut().zip(v) {
                        *x += tan * l[c] * vx;
                    }
                }
            }
        }
        let share = 1.0 / (m * sectors) as f32;
        g.map(|gc| gc.map(|x| x * share))
    }

    /// How the answer changes as the point moves, by channel (Ward and Heckbert's
    /// translation gradient, over π for an answer that is a mean): the change, across each
    /// boundary between neighbouring strata, of the share of the hemisphere each side
    /// holds as the point moves, times the difference of what they brought, over the
    /// nearer of their distances.
    fn translation(&self) -> [[f32; 3]; 3] {
        let (m, sectors) = (self.strata.rings, self.strata.sectors);
        let mf = m as f32;
        let mut g = [[0.0f32; 3]; 3];
        let mut add = |dir: [f32; 3], weight: f32, a: [f32; 3], b: [f32; 3]| {
            for (c, gc) in g.iter_mut().enumerate() {
                let d = weight * (a[c] - b[c]);
                for (x, dx) in gc.iter_mut().zip(dir) {
                    *x += d * dx;
                }
            }
        };
        for k in 0..sectors {
            let middle = self.across(TAU * (k as f32 + 0.5) / sectors as f32);
            // Between rings j - 1 and j, along the sector's middle.
            for j in 1..m {
                let sin2 = j as f32 / mf;
                let (sin, cos2) = (sin2.sqrt(), 1.0 - sin2);
                let ((l, r), (l0, r0)) = (self.at(j, k), self.at(j - 1, k));
                let near = r.min(r0);
                if near.is_finite() {
                    add(middle, TAU / sectors as f32 * sin * cos2 / near, l, l0);
                }
            }
            // Between sectors k - 1 and k, across their boundary.
            let before = (k + sectors - 1) % sectors;
            let boundary = TAU * k as f32 / sectors as f32;
            let onward = self.across(boundary + PI / 2.0);
            for j in 0..m {
                let sin_low = (j as f32 / mf).sqrt();
                let sin_high = ((j + 1) as f32 / mf).min(1.0).sqrt();
                let ((l, r), (l0, r0)) = (self.at(j, k), self.at(j, before));
                let near = r.min(r0);
                if near.is_finite() {
                    add(onward, (sin_high - sin_low) / near, l, l0);
                }
            }
        }
        g.map(|gc| gc.map(|x| x / PI))
    }
}

#[cfg(test)]
mod tests {
    use super::super::cone::frame_around;
    use super::*;
    use crate::hammersley;

    fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
        a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    }

    /// What a point on the floor (z = 0, normal up, or `n`) sees of a wall of height `h`
    /// standing at x = `d`: 1 and the distance where a ray meets it.
    fn wall(p: [f32; 3], dir: [f32; 3], d: f32, h: f32) -> ([f32; 3], f32) {
        if dir[0] <= 0.0 {
            return ([0.0; 3], f32::INFINITY);
        }
        let t = (d - p[0]) / dir[0];
        let z = p[2] + t * dir[2];
        if t > 0.0 && (0.0..=h).contains(&z) {
            ([1.0; 3], t)
        } else {
            ([0.0; 3], f32::INFINITY)
        }
    }

    fn cast(p: [f32; 3], n: [f32; 3], samples: usize, d: f32, h: f32) -> Record {
        let strata = Strata::new(samples, PI / 2.0, Spread::Cosine);
        let frame = frame_around(n).expect("a normal");
        let key = hammersley::key(p, 7);
        let (light, distance): (Vec<[f32; 3]>, Vec<f32>) = (0..strata.count())
            .map(|s| {
                let dir = strata.direction(frame, s, hammersley::jittered(key, s as u32));
                wall(p, dir, d, h)
            })
            .unzip();
        let b = Brought {
            strata,
            frame,
            light: &light,
            distance: &distance,
        };
        b.record(p, (0.0, f32::INFINITY))
    }

    #[test]
    fn rings_hold_equal_shares_of_the_cosine_weighted_hemisphere() {
        let s = Strata::new(64, PI / 2.0, Spread::Cosine);
        assert_eq!((s.rings, s.sectors), (4, 16));
        let frame = frame_around([0.0, 0.0, 1.0]).expect("a normal");
        // The mean cosine of a cosine-weighted hemisphere is 2/3.
        let mean = (0..s.count())
            .map(|i| s.direction(frame, i, (0.5, 0.5))[2])
            .sum::<f32>()
            / s.count() as f32;
        assert!((mean - 2.0 / 3.0).abs() < 0.01, "{mean}");
        assert_eq!(Strata::new(1024, PI / 2.0, Spread::Cosine).count(), 1026);
    }

    #[test]
    fn an_infinite_wall_beside_a_point_hides_half_its_hemisphere() {
        let r = cast([0.0; 3], [0.0, 0.0, 1.0], 256, 1.0, f32::INFINITY);
        assert!((r.value[0] - 0.5).abs() < 0.01, "{}", r.value[0]);
    }

    #[test]
    fn the_gradients_follow_the_answer_as_the_point_moves_and_turns() {
        // A low wall: the nearer the point, the more it hides.
        let at = |x: f32, n: [f32; 3]| cast([x, 0.0, 0.0], n, 4096, 1.0, 0.5);
        let up = [0.0, 0.0, 1.0];
        let here = at(0.0, up);
        let step = 0.05;
        let moved = (at(step, up).value[0] - at(-step, up).value[0]) / (2.0 * step);
        let g = here.translation[0];
        assert!(
            (g[0] - moved).abs() < 0.15 * moved.abs(),
            "{g:?} against {moved}"
        );
        assert!(g[1].abs() < 0.05 * moved.abs() && g[2].abs() < 1e-6);
        // Tilting the normal towards the wall (a turn about +y) sees more of it.
        let angle = 0.1f32;
        let tilted = |a: f32| at(0.0, [a.sin(), 0.0, a.cos()]).value[0];
        let turned = (tilted(angle) - tilted(-angle)) / (2.0 * angle);
        let r = here.rotation[0];
        assert!(
            (r[1] - turned).abs() < 0.15 * turned.abs(),
            "{r:?} against {turned}"
        );
        assert!(dot(r, [1.0, 0.0, 0.0]).abs() < 0.05 * turned.abs());
    }
}
