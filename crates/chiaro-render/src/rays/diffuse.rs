//! The settings of a call of `occlusion()` or `indirectdiffuse()`: its optional
//! parameters read once (`Settings::of`), what tells its answers apart in the caches, and
//! how a hit's distance weakens what it hides.

use chiaro_vm::RendererCall;

use super::cone::Spread;
use super::hemisphere::Strata;
use super::indirect::Asked;
use super::trace::{unheeded, Reach};
use crate::calls::{optional, Param};
use crate::irradiance::Key;

/// How a hit's distance weakens what it hides (`"falloff"`, `"falloffmode"`).
#[derive(Clone, Copy)]
pub(super) enum Falloff {
    None,
    /// `exp(-falloff × distance)`.
    Exponential(f32),
    /// `(1 - distance / maxdist) ^ falloff`.
    Polynomial(f32),
}

/// A call's settings.
pub(super) struct Settings<'a> {
    pub(super) reach: Reach<'a>,
    pub(super) cone: f32,
    pub(super) spread: Spread,
    pub(super) falloff: Falloff,
    pub(super) environment: Option<String>,
    pub(super) space: String,
    pub(super) maxerror: Option<f32>,
    pub(super) maxpixeldist: Option<f32>,
    /// The places of the output parameters' variables among the call's arguments:
    /// `occlusion()`'s `"environmentcolor"` and `"environmentdir"`, `indirectdiffuse()`'s
    /// `"occlusion"`.
    pub(super) sky_out: Option<usize>,
    pub(super) dir_out: Option<usize>,
    pub(super) hidden_out: Option<usize>,
    /// `"hitsides"`: the sides of surfaces the rays meet (the others they pass through).
    pub(super) sides: Sides,
}

/// Which sides of the surfaces they meet diffuse rays stop at.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Sides {
    Both,
    Front,
    Back,
}

impl<'a> Settings<'a> {
    /// PRMan's defaults: the whole hemisphere, cosine-weighted, to infinity.
    pub(super) fn new() -> Settings<'a> {
        Settings {
            reach: Reach::new(),
            cone: std::f32::consts::FRAC_PI_2,
            spread: Spread::Cosine,
            falloff: Falloff::None,
            environment: None,
            space: "world".into(),
            maxerror: None,
            maxpixeldist: None,
            sky_out: None,
            dir_out: None,
            hidden_out: None,
            sides: Sides::Both,
        }
    }

    /// Whether the sky is summed: for `indirectdiffuse()`, and for `occlusion()` where its
    /// `"environmentcolor"` is asked for.
    pub(super) fn sums_sky(&self, asked: Asked) -> bool {
        asked == Asked::Indirect || self.sky_out.is_some()
    }

    pub(super) fn of(call: &mut RendererCall<'a>, asked: Asked) -> Settings<'a> {
        let mut settings = Settings::new();
        let (mut falloff, mut mode) = (0.0, 0.0);
        let function = asked.name();
        let first = |p: &Param<'_>| p.value.get::<1>(0)[0];
        for (k, param) in optional(&call.args, &call.strings, 3)
            .into_iter()
            .enumerate()
        {
            let at = 3 + 2 * k + 1;
            let comps = call.args.get(at).map_or(0, |(l, _)| l.comps);
            match (param.name.as_str(), param.text.as_deref()) {
                ("environmentcolor", None) if asked == Asked::Occlusion && comps == 3 => {
                    settings.sky_out = Some(at)
                }
                ("environmentdir", None) if asked == Asked::Occlusion && comps == 3 => {
                    settings.dir_out = Some(at)
                }
                ("occlusion", None) if asked == Asked::Indirect && comps == 1 => {
                    settings.hidden_out = Some(at)
                }
                ("hitsides", Some("both")) => settings.sides = Sides::Both,
                ("hitsides", Some("front")) => settings.sides = Sides::Front,
                ("hitsides", Some("back")) => settings.sides = Sides::Back,
                ("hitsides", other) => call.said.push(format!(
                    "{function}() knows the hit sides \"front\", \"back\" and \"both\", not {other:?}: its rays meet both"
                )),
                ("coneangle", None) => settings.cone = first(&param),
                ("distribution", Some("cosine")) => settings.spread = Spread::Cosine,
                ("distribution", Some("uniform")) => settings.spread = Spread::Uniform,
                ("environmentmap", Some(map)) => {
                    settings.environment = (!map.is_empty()).then(|| map.to_owned())
                }
                ("environmentspace", Some(space)) => settings.space = space.to_owned(),
                ("falloff", None) => falloff = first(&param),
                ("falloffmode", None) => mode = first(&param),
                ("maxerror", None) => settings.maxerror = Some(first(&param)),
                ("maxpixeldist", None) => settings.maxpixeldist = Some(first(&param)),
                ("samplebase", None) if first(&param) == 0.0 => {}
                // `"pointbased" 1` is answered from a point cloud (`cloud`): 0 asks rays.
                ("pointbased", None) if first(&param) == 0.0 => {}
                ("distribution", other) => call.said.push(format!(
                    "{function}() knows the distributions \"cosine\" and \"uniform\", not {other:?}: the rays are spread as the cosine"
                )),
                _ => {
                    if !settings.reach.heeds(&param) {
                        call.said.push(unheeded(function, &param));
                    }
                }
            }
        }
        if falloff > 0.0 {
            settings.falloff = if mode == 1.0 {
                Falloff::Polynomial(falloff)
            } else {
                Falloff::Exponential(falloff)
            };
        }
        settings
    }

    /// What tells this call's answers from others' in the caches.
    pub(super) fn key(&self, asked: Asked, strata: &Strata, maxdist: f32, handle: String) -> Key {
        let falloff = match self.falloff {
            Falloff::None => (0, 0.0),
            Falloff::Exponential(f) => (1, f),
            Falloff::Polynomial(f) => (2, f),
        };
        Key {
            function: asked.name(),
            settings: format!(
                "{:?} {} {} {} {:?} {} {:?} {:?} {:?} {} {:?}",
                self.sides,
                self.sky_out.is_some() || self.dir_out.is_some(),
                strata.count(),
                self.cone,
                self.spread,
                maxdist,
                falloff,
                self.environment,
                self.reach.subset(),
                self.space,
                self.reach.hit_mode(),
            ),
            handle,
        }
    }

    /// How much a hit `distance` away hides, of rays reaching `maxdist`.
    pub(super) fn hides(&self, distance: f32, maxdist: f32) -> f32 {
        match self.falloff {
            Falloff::None => 1.0,
            Falloff::Exponential(f) => (-f * distance).exp(),
            Falloff::Polynomial(f) if maxdist.is_finite() => {
                (1.0 - distance / maxdist).clamp(0.0, 1.0).powf(f)
            }
            Falloff::Polynomial(_) => 1.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn falloff_weakens_far_hits_as_prman_says() {
        let mut s = Settings::new();
        assert_eq!(s.hides(5.0, 10.0), 1.0);
        s.falloff = Falloff::Exponential(2.0);
        assert!((s.hides(0.5, 10.0) - (-1.0f32).exp()).abs() < 1e-6);
        s.falloff = Falloff::Polynomial(2.0);
        assert!((s.hides(5.0, 10.0) - 0.25).abs() < 1e-6);
    }
}
