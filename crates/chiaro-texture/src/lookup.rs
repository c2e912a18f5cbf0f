//! Filtered lookups: the footprint a shading point covers in the texture (two axes in `s`
//! and `t`, from the grid's derivatives) widened by `"width"` and `"blur"`, turned into an
//! ellipse (its second moments' axes), and read as trilinear probes spaced along the
//! ellipse's longer axis at the level whose texels are as wide as its shorter one. A
//! footprint narrower than a texel reads the finest level bilinearly.

use crate::mip::MipMap;

/// How the probes along the footprint are weighed (`"filter"`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Filter {
    /// All alike.
    Box,
    /// `exp(-8 x²)` across the footprint's width (RenderMan's `gaussian` of that width).
    Gaussian,
}

impl Filter {
    /// The filter of a RenderMan name, if it is one of these.
    pub fn named(name: &str) -> Option<Filter> {
        match name {
            "box" => Some(Filter::Box),
            "gaussian" => Some(Filter::Gaussian),
            _ => None,
        }
    }
}

/// A lookup's optional parameters (RI spec §15.7.1 and PRMan's).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lookup {
    /// `"sblur"`, `"tblur"` (`"blur"` sets both): added to the footprint, in units of the
    /// texture's width and height.
    pub blur: [f32; 2],
    /// `"swidth"`, `"twidth"` (`"width"` sets both): the footprint's scale.
    pub width: [f32; 2],
    pub filter: Filter,
    /// `"lerp"`: whether two levels are blended, or the nearest read alone.
    pub lerp: bool,
    /// `"fill"`: the value of channels the texture does not have.
    pub fill: f32,
    /// The first channel read (`texture("map"[1], ...)`).
    pub first: usize,
}

impl Default for Lookup {
    fn default() -> Lookup {
        Lookup {
            blur: [0.0; 2],
            width: [1.0; 2],
            filter: Filter::Gaussian,
            lerp: true,
            fill: 0.0,
            first: 0,
        }
    }
}

/// The part of the texture a lookup covers, in `s` and `t`, as its second moments: the sum
/// of the outer products of its two axes (a micropolygon's edges in the texture), or of
/// four corners' offsets from their centre, which gives the same for a parallelogram
/// whichever order its corners come in.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Footprint {
    ss: f32,
    st: f32,
    tt: f32,
}

impl Footprint {
    /// The footprint spanned by two axes.
    pub fn axes([a, b]: [[f32; 2]; 2]) -> Footprint {
        Footprint {
            ss: a[0] * a[0] + b[0] * b[0],
            st: a[0] * a[1] + b[0] * b[1],
            tt: a[1] * a[1] + b[1] * b[1],
        }
    }

    /// The footprint of a quadrilateral, and its centre.
    pub fn corners(c: [[f32; 2]; 4]) -> (Footprint, [f32; 2]) {
        let centre = [0, 1].map(|k| c.iter().map(|p| p[k]).sum::<f32>() / 4.0);
        let mut f = Footprint {
            ss: 0.0,
            st: 0.0,
            tt: 0.0,
        };
        for p in c {
            let (ds, dt) = (p[0] - centre[0], p[1] - centre[1]);
            f.ss += ds * ds;
            f.st += ds * dt;
            f.tt += dt * dt;
        }
        (f, centre)
    }
}

#[cfg(test)]
impl Footprint {
    /// Whether two footprints agree within `within` of the larger's size.
    pub(crate) fn near(&self, other: &Footprint, within: f32) -> bool {
        let scale = [self.ss, self.tt, other.ss, other.tt]
            .into_iter()
            .fold(0.0f32, f32::max);
        [
            (self.ss, other.ss),
            (self.st, other.st),
            (self.tt, other.tt),
        ]
        .iter()
        .all(|(a, b)| (a - b).abs() <= within * scale)
    }
}

/// The most probes along a footprint: past this much longer than wide, it is read as
/// this much, a little blurred across.
const MOST_PROBES: usize = 16;

impl MipMap {
    /// The texture at `st` filtered over `footprint`, into `out`: channels `lookup.first`
    /// on, `lookup.fill` where the texture has no more.
    pub fn filtered(&self, st: [f32; 2], footprint: Footprint, lookup: &Lookup, out: &mut [f32]) {
        out.fill(0.0);
        let (w, h) = self.resolution();
        let (w, h) = (w as f32, h as f32);
        // The footprint's second moments in texels of the finest level, widened, with the
        // blur's.
        let (ws, wt) = (lookup.width[0] * w, lookup.width[1] * h);
        let (bs, bt) = (lookup.blur[0] * w, lookup.blur[1] * h);
        let xx = footprint.ss * ws * ws + bs * bs;
        let yy = footprint.tt * wt * wt + bt * bt;
        let xy = footprint.st * ws * wt;
        let mean = 0.5 * (xx + yy);
        let spread = (0.25 * (xx - yy) * (xx - yy) + xy * xy).sqrt();
        let major = (mean + spread).max(0.0).sqrt();
        let minor = (mean - spread)
            .max(0.0)
            .sqrt()
            .max(major / MOST_PROBES as f32);
        let along = if xy != 0.0 {
            [mean + spread - yy, xy]
        } else if xx >= yy {
            [1.0, 0.0]
        } else {
            [0.0, 1.0]
        };
        let norm = (along[0] * along[0] + along[1] * along[1]).sqrt();
        let probes = if major.is_finite() && minor > 0.0 {
            ((major / minor).ceil() as usize).clamp(1, MOST_PROBES)
        } else {
            1
        };
        let lod = if minor > 0.0 && minor.is_finite() {
            minor.log2()
        } else {
            0.0
        };
        // The longer axis, back in `s` and `t`.
        let step = if probes > 1 && norm > 0.0 {
            [along[0] / norm * major / w, along[1] / norm * major / h]
        } else {
            [0.0; 2]
        };
        let mut total = 0.0;
        for i in 0..probes {
            let x = (i as f32 + 0.5) / probes as f32 - 0.5;
            let weight = match lookup.filter {
                Filter::Box => 1.0,
                Filter::Gaussian => (-8.0 * x * x).exp(),
            };
            let at = [st[0] + x * step[0], st[1] + x * step[1]];
            self.trilinear(lod, at, weight, lookup.first, out, lookup.lerp);
            total += weight;
        }
        for o in out.iter_mut() {
            *o /= total;
        }
        let have = self.channels().saturating_sub(lookup.first);
        for o in out.iter_mut().skip(have) {
            *o = lookup.fill;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Image, Wrap};

    /// A checker of squares `side` texels wide, 0 and 1.
    fn checker(n: usize, side: usize) -> MipMap {
        let image = Image::from_fn(n, n, 1, |x, y| vec![((x / side + y / side) % 2) as f32]);
        MipMap::new(image, [Wrap::Periodic; 2])
    }

    fn read(m: &MipMap, st: [f32; 2], axes: [[f32; 2]; 2], lookup: &Lookup) -> f32 {
        let mut out = [0.0];
        m.filtered(st, Footprint::axes(axes), lookup, &mut out);
        out[0]
    }

    #[test]
    fn a_checker_finer_than_the_footprint_filters_to_its_mean() {
        let m = checker(256, 2);
        // A footprint 16 texels across: eight periods.
        let d = 16.0 / 256.0;
        for st in [[0.3, 0.6], [0.51, 0.07], [0.9, 0.9]] {
            for filter in [Filter::Box, Filter::Gaussian] {
                let lookup = Lookup {
                    filter,
                    ..Lookup::default()
                };
                let v = read(&m, st, [[d, 0.0], [0.0, d]], &lookup);
                assert!((v - 0.5).abs() < 1e-3, "{st:?}: {v}");
            }
        }
    }

    #[test]
    fn a_checker_coarser_than_the_footprint_stays_sharp() {
        let m = checker(256, 32);
        let d = 0.5 / 256.0;
        for (st, want) in [([0.05, 0.05], 0.0), ([0.2, 0.05], 1.0), ([0.2, 0.2], 0.0)] {
            let v = read(&m, st, [[d, 0.0], [0.0, d]], &Lookup::default());
            assert!((v - want).abs() < 1e-6, "{st:?}: {v}");
        }
    }

    #[test]
    fn a_long_thin_footprint_blurs_along_itself_only() {
        // Stripes across s: a footprint long in s averages them, long in t keeps them.
        let image = Image::from_fn(256, 256, 1, |x, _| vec![((x / 4) % 2) as f32]);
        let m = MipMap::new(image, [Wrap::Periodic; 2]);
        let (long, thin) = (64.0 / 256.0, 0.5 / 256.0);
        let st = [(8.0 * 4.0 + 2.0) / 256.0, 0.5];
        let across = read(&m, st, [[long, 0.0], [0.0, thin]], &Lookup::default());
        assert!((across - 0.5).abs() < 0.02, "{across}");
        let along = read(&m, st, [[thin, 0.0], [0.0, long]], &Lookup::default());
        assert!((along - 0.0).abs() < 0.02, "{along}");
    }

    #[test]
    fn blur_and_width_widen_the_footprint() {
        let m = checker(256, 2);
        let d = 0.5 / 256.0;
        // Inside one square: texels 76 and 77 across, 152 and 153 down.
        let st = [76.7 / 256.0, 152.7 / 256.0];
        let sharp = read(&m, st, [[d, 0.0], [0.0, d]], &Lookup::default());
        assert_eq!(sharp, 0.0);
        for lookup in [
            Lookup {
                blur: [0.1; 2],
                ..Lookup::default()
            },
            Lookup {
                width: [64.0; 2],
                ..Lookup::default()
            },
        ] {
            let v = read(&m, st, [[d, 0.0], [0.0, d]], &lookup);
            assert!((v - 0.5).abs() < 1e-3, "{lookup:?}: {v}");
        }
    }

    #[test]
    fn four_corners_in_either_order_make_the_footprint_of_their_edges() {
        let (a, b) = ([0.1, 0.02], [-0.03, 0.2]);
        let p = [0.4, 0.5];
        let at = |x: f32, y: f32| [p[0] + x * a[0] + y * b[0], p[1] + x * a[1] + y * b[1]];
        let grid = Footprint::corners([at(0.0, 0.0), at(1.0, 0.0), at(0.0, 1.0), at(1.0, 1.0)]);
        let around = Footprint::corners([at(0.0, 0.0), at(1.0, 0.0), at(1.0, 1.0), at(0.0, 1.0)]);
        let want = Footprint::axes([a, b]);
        for (f, centre) in [grid, around] {
            assert!((f.ss - want.ss).abs() < 1e-6 && (f.st - want.st).abs() < 1e-6);
            assert!((f.tt - want.tt).abs() < 1e-6);
            assert!((centre[0] - at(0.5, 0.5)[0]).abs() < 1e-6);
        }
    }

    #[test]
    fn channels_past_the_texture_take_the_fill() {
        let m = MipMap::new(
            Image::from_fn(4, 4, 2, |_, _| vec![0.25, 0.75]),
            [Wrap::Clamp; 2],
        );
        let mut out = [0.0; 3];
        let lookup = Lookup {
            fill: 0.5,
            first: 1,
            ..Lookup::default()
        };
        m.filtered(
            [0.5, 0.5],
            Footprint::axes([[0.0; 2]; 2]),
            &lookup,
            &mut out,
        );
        assert_eq!(out, [0.75, 0.5, 0.5]);
    }
}
