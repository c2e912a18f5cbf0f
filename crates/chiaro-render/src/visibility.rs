//! What rays see and how far they go, in the dialects real scenes are written in: PRMan's
//! `Attribute "visibility"` names (`camera`, `trace`, `specular`, `diffuse`,
//! `transmission`, `photon`), AIR's (`reflection`, `shadow`, `indirect`), Pixie's (the
//! PRMan names) and BMRT's `Attribute "render" "visibility"` bits, with `Attribute "trace"`
//! and `Option "trace"` / `Option "render" "max_raylevel"` for bias and depth.

use chiaro_vm::Answer;

/// A primitive's part in ray tracing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayAttributes {
    /// Seen by the camera (`"camera"`).
    pub camera: bool,
    /// Met by reflection and refraction rays, `trace()` (`"trace"`, `"specular"`,
    /// `"reflection"`). Off by default, as in PRMan: a scene says which objects rays see.
    pub trace: bool,
    /// Blocks shadow rays, `transmission()` (`"transmission"`, AIR's `"shadow"`, `Attribute
    /// "render" "casts_shadows"`). Off by default, as in PRMan.
    pub transmission: bool,
    /// Shadows take the surface's opacity (`"transmission" "Os"`): light through it is
    /// multiplied by one less its `Opacity`, where otherwise it is stopped.
    pub filters: bool,
    /// `Attribute "trace" "bias"`: how far from its origin a ray begins, so it does not
    /// meet the surface it leaves (PRMan's default).
    pub bias: f32,
    /// `Attribute "trace" "maxspeculardepth"`: the most reflections in a row from this
    /// surface on (PRMan's default).
    pub max_specular_depth: u32,
    /// `Attribute "trace" "displacements"`: whether rays meet the displaced surface (1) or
    /// the surface as modelled (0), which its shaders still displace where a ray's hit is
    /// shaded. On by default, where PRMan leaves it off: rays see what the camera sees.
    pub displacements: bool,
    /// `Attribute "shade" "specularhitmode"`: what a reflection or refraction ray's hit on
    /// this surface gives (PRMan's default, its shaders).
    pub specular_hits: HitMode,
    /// Met by the rays of `occlusion()` and `indirectdiffuse()` (PRMan's `"diffuse"`,
    /// AIR's `"indirect"`). Where a scene never says, a primitive that casts shadows is met
    /// (3Delight's rule, which the tutorial's `envlight` scene relies on: `"transmission"
    /// "opaque"` alone makes the tower occlude).
    pub diffuse: Option<bool>,
    /// Met by photons (PRMan's `"photon"`). Where unsaid, as diffuse rays are where that is
    /// said (AIR's `"indirect"` means both), else met: every surface takes part in a
    /// photon pass unless it says not to, as in PRMan.
    pub photon: Option<bool>,
    /// `Attribute "shade" "diffusehitmode"`: what a diffuse ray's hit on this surface
    /// gives. Its shaders by default, as 3Delight and AIR shade them (PRMan 13 gives the
    /// primitive's `Cs`), so `indirectdiffuse()` brings the light the surface reflects.
    pub diffuse_hits: HitMode,
    /// `Attribute "trace" "maxdiffusedepth"`: the most diffuse bounces in a row from this
    /// surface on (PRMan's default, one).
    pub max_diffuse_depth: u32,
}

/// What a ray's hit gives (PRMan's hit modes): what the surface's shaders make of it, or
/// (`"primitive"`) its `Cs` and `Os` as they are, no shader but its displacement run:
/// cheaper, for surfaces whose reflections need no more.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HitMode {
    Shader,
    Primitive,
}

impl HitMode {
    /// A mode by PRMan's name; `"default"` is none (the surface's own).
    pub fn named(name: &str) -> Option<Option<HitMode>> {
        match name {
            "shader" => Some(Some(HitMode::Shader)),
            "primitive" => Some(Some(HitMode::Primitive)),
            "default" => Some(None),
            _ => None,
        }
    }
}

impl Default for RayAttributes {
    fn default() -> RayAttributes {
        RayAttributes {
            camera: true,
            trace: false,
            transmission: false,
            filters: false,
            bias: 0.01,
            max_specular_depth: 2,
            displacements: true,
            specular_hits: HitMode::Shader,
            diffuse: None,
            photon: None,
            diffuse_hits: HitMode::Shader,
            max_diffuse_depth: 1,
        }
    }
}

/// What became of one name of a ray attribute or option.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Heeded {
    Used,
    /// A name a dialect defines for rays Chiaro does not trace yet (shadow, indirect,
    /// photon rays): kept for `attribute()`, said once.
    NotYet,
    /// A value asking shadows to take the opacity the surface's shader gives (`"shader"`):
    /// its `Opacity` is taken without running the shader, said once.
    AsOs,
    /// Not a name of this category in any dialect.
    Unknown,
    /// Not a category this module reads.
    Elsewhere,
}

fn flag(value: &Answer) -> Option<bool> {
    match value {
        Answer::Floats(f) => f.first().map(|x| *x != 0.0),
        Answer::Strings(_) => None,
    }
}

fn text(value: &Answer) -> Option<&str> {
    match value {
        Answer::Strings(s) => s.first().map(String::as_str),
        Answer::Floats(_) => None,
    }
}

fn number(value: &Answer) -> Option<f32> {
    match value {
        Answer::Floats(f) => f.first().copied(),
        Answer::Strings(_) => None,
    }
}

impl RayAttributes {
    /// Takes `Attribute "category" "name" value` where it is about rays.
    pub fn set(&mut self, category: &str, name: &str, value: &Answer) -> Heeded {
        match (category, name) {
            ("visibility", "camera") => match flag(value) {
                Some(on) => {
                    self.camera = on;
                    Heeded::Used
                }
                None => Heeded::Unknown,
            },
            ("visibility", "trace" | "specular" | "reflection") => match flag(value) {
                Some(on) => {
                    self.trace = on;
                    Heeded::Used
                }
                None => Heeded::Unknown,
            },
            ("visibility", "transmission" | "shadow") | ("render", "casts_shadows") => {
                self.casts(value)
            }
            ("visibility", "diffuse" | "indirect") => match flag(value) {
                Some(on) => {
                    self.diffuse = Some(on);
                    Heeded::Used
                }
                None => Heeded::Unknown,
            },
            ("visibility", "photon") => match flag(value) {
                Some(on) => {
                    self.photon = Some(on);
                    Heeded::Used
                }
                None => Heeded::Unknown,
            },
            ("visibility", _) => Heeded::Unknown,
            // BMRT: 1 camera, 2 reflection rays, 4 shadow rays.
            ("render", "visibility") => match number(value) {
                Some(bits) => {
                    let bits = bits as i32;
                    self.camera = bits & 1 != 0;
                    self.trace = bits & 2 != 0;
                    self.transmission = bits & 4 != 0;
                    Heeded::Used
                }
                None => Heeded::Unknown,
            },
            ("trace", "bias") => match number(value) {
                Some(b) if b >= 0.0 => {
                    self.bias = b;
                    Heeded::Used
                }
                _ => Heeded::Unknown,
            },
            ("trace", "maxspeculardepth") => match number(value) {
                Some(d) if d >= 0.0 => {
                    self.max_specular_depth = d as u32;
                    Heeded::Used
                }
                _ => Heeded::Unknown,
            },
            ("trace", "displacements") => match flag(value) {
                Some(on) => {
                    self.displacements = on;
                    Heeded::Used
                }
                None => Heeded::Unknown,
            },
            ("trace", "maxdiffusedepth") => match number(value) {
                Some(d) if d >= 0.0 => {
                    self.max_diffuse_depth = d as u32;
                    Heeded::Used
                }
                _ => Heeded::Unknown,
            },
            ("trace", "samplemotion") => Heeded::NotYet,
            ("trace", _) => Heeded::Unknown,
            ("shade", "specularhitmode") => match text(value).map(HitMode::named) {
                Some(Some(Some(mode))) => {
                    self.specular_hits = mode;
                    Heeded::Used
                }
                // PRMan's `"cache"` reads hits from a point cloud or brick map.
                _ if text(value) == Some("cache") => Heeded::NotYet,
                _ => Heeded::Unknown,
            },
            // Shadows take the surface's `Opacity` without running its shader, as
            // `"primitive"` asks; the camera's hits run its shaders, as `"shader"` asks.
            ("shade", "transmissionhitmode") => match text(value) {
                Some("primitive") => Heeded::Used,
                Some("shader") => Heeded::AsOs,
                Some("cache") => Heeded::NotYet,
                _ => Heeded::Unknown,
            },
            ("shade", "camerahitmode") => match text(value) {
                Some("shader") => Heeded::Used,
                Some("primitive" | "cache") => Heeded::NotYet,
                _ => Heeded::Unknown,
            },
            ("shade", "diffusehitmode") => match text(value).map(HitMode::named) {
                Some(Some(Some(mode))) => {
                    self.diffuse_hits = mode;
                    Heeded::Used
                }
                _ if text(value) == Some("cache") => Heeded::NotYet,
                _ => Heeded::Unknown,
            },
            _ => Heeded::Elsewhere,
        }
    }
}

impl RayAttributes {
    /// Whether a primitive casts shadows, from a flag or PRMan's and AIR's words.
    fn casts(&mut self, value: &Answer) -> Heeded {
        let (on, heeded) = match value {
            Answer::Floats(f) if !f.is_empty() => ((f[0] != 0.0, false), Heeded::Used),
            Answer::Strings(s) if !s.is_empty() => match s[0].as_str() {
                "opaque" => ((true, false), Heeded::Used),
                "Os" => ((true, true), Heeded::Used),
                "shader" | "shade" => ((true, true), Heeded::AsOs),
                "transparent" | "none" => ((false, false), Heeded::Used),
                _ => return Heeded::Unknown,
            },
            _ => return Heeded::Unknown,
        };
        (self.transmission, self.filters) = on;
        heeded
    }
}

/// The groups `Attribute "grouping" "membership" text` leaves a primitive in, from those it
/// was in (PRMan's trace sets): names apart by commas or spaces; where the text starts
/// with `+`, they are added to the groups it was in, else they are all it is in.
pub fn membership(current: &[String], text: &str) -> Vec<String> {
    let adding = text.trim_start().starts_with('+');
    let mut groups = if adding { current.to_vec() } else { Vec::new() };
    for name in text.split([',', ' ', '\t']) {
        let name = name.trim().trim_start_matches('+');
        if !name.is_empty() && !groups.iter().any(|g| g == name) {
            groups.push(name.to_owned());
        }
    }
    groups
}

/// PRMan's default `Option "trace" "maxdepth"`.
pub const MAX_DEPTH: u32 = 10;

/// The depth an option names: `Option "trace" "maxdepth"` or AIR's `Option "render"
/// "max_raylevel"`.
pub fn max_depth(category: &str, name: &str, value: &Answer) -> Option<u32> {
    match (category, name) {
        ("trace", "maxdepth") | ("render", "max_raylevel") => {
            number(value).filter(|d| *d >= 0.0).map(|d| d as u32)
        }
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_dialect_makes_a_primitive_visible_to_reflections() {
        let on = Answer::Floats(vec![1.0]);
        for (category, name) in [
            ("visibility", "trace"),
            ("visibility", "specular"),
            ("visibility", "reflection"),
        ] {
            let mut a = RayAttributes::default();
            assert!(!a.trace);
            assert_eq!(a.set(category, name, &on), Heeded::Used);
            assert!(a.trace, "{name}");
        }
        let mut bmrt = RayAttributes::default();
        assert_eq!(
            bmrt.set("render", "visibility", &Answer::Floats(vec![2.0])),
            Heeded::Used
        );
        assert!(bmrt.trace && !bmrt.camera);
    }

    #[test]
    fn names_not_traced_yet_and_unknown_names_are_told_apart() {
        let mut a = RayAttributes::default();
        let opaque = Answer::Strings(vec!["opaque".into()]);
        assert_eq!(a.set("trace", "samplemotion", &opaque), Heeded::NotYet);
        assert_eq!(a.set("visibility", "photon", &opaque), Heeded::Unknown);
        assert_eq!(a.set("visibility", "indirect", &opaque), Heeded::Unknown);
        assert_eq!(a.set("visibility", "mirrors", &opaque), Heeded::Unknown);
        assert_eq!(
            a.set("trace", "bias", &Answer::Floats(vec![0.5])),
            Heeded::Used
        );
        assert_eq!(a.bias, 0.5);
        assert_eq!(a.set("shade", "rate", &opaque), Heeded::Elsewhere);
        assert_eq!(a.set("shade", "diffusehitmode", &opaque), Heeded::Unknown);
        assert_eq!(a.set("shade", "specularhitmode", &opaque), Heeded::Unknown);
        assert_eq!(
            a,
            RayAttributes {
                bias: 0.5,
                ..Default::default()
            }
        );
    }

    #[test]
    fn diffuse_rays_meet_what_casts_shadows_until_a_scene_says() {
        let on = Answer::Floats(vec![1.0]);
        let off = Answer::Floats(vec![0.0]);
        let mut a = RayAttributes::default();
        assert_eq!(a.diffuse, None);
        assert_eq!(a.set("visibility", "indirect", &on), Heeded::Used);
        assert_eq!(a.diffuse, Some(true));
        assert_eq!(a.set("visibility", "diffuse", &off), Heeded::Used);
        assert_eq!(a.diffuse, Some(false));
        let primitive = Answer::Strings(vec!["primitive".into()]);
        assert_eq!(a.set("shade", "diffusehitmode", &primitive), Heeded::Used);
        assert_eq!(a.diffuse_hits, HitMode::Primitive);
        assert_eq!(
            a.set("trace", "maxdiffusedepth", &Answer::Floats(vec![3.0])),
            Heeded::Used
        );
        assert_eq!(a.max_diffuse_depth, 3);
    }

    #[test]
    fn shadows_are_cast_in_each_dialects_words() {
        let words = |w: &str| Answer::Strings(vec![w.into()]);
        let mut a = RayAttributes::default();
        assert_eq!(
            a.set("visibility", "transmission", &words("opaque")),
            Heeded::Used
        );
        assert!(a.transmission);
        assert_eq!(
            a.set("visibility", "transmission", &words("transparent")),
            Heeded::Used
        );
        assert!(!a.transmission);
        assert_eq!(
            a.set("visibility", "shadow", &Answer::Floats(vec![1.0])),
            Heeded::Used
        );
        assert!(a.transmission);
        assert_eq!(a.set("render", "casts_shadows", &words("Os")), Heeded::Used);
        assert!(a.transmission && a.filters);
        assert_eq!(
            a.set("visibility", "transmission", &words("shader")),
            Heeded::AsOs
        );
        assert_eq!(
            a.set("visibility", "transmission", &words("opaque")),
            Heeded::Used
        );
        assert!(a.transmission && !a.filters);
        assert_eq!(
            a.set("render", "casts_shadows", &words("maybe")),
            Heeded::Unknown
        );
    }

    #[test]
    fn both_depth_options_are_read() {
        let four = Answer::Floats(vec![4.0]);
        assert_eq!(max_depth("trace", "maxdepth", &four), Some(4));
        assert_eq!(max_depth("render", "max_raylevel", &four), Some(4));
        assert_eq!(max_depth("render", "minshadowbias", &four), None);
    }

    #[test]
    fn a_surface_says_what_reflections_of_it_give() {
        let words = |w: &str| Answer::Strings(vec![w.into()]);
        let mut a = RayAttributes::default();
        assert_eq!(a.specular_hits, HitMode::Shader);
        let primitive = words("primitive");
        assert_eq!(a.set("shade", "specularhitmode", &primitive), Heeded::Used);
        assert_eq!(a.specular_hits, HitMode::Primitive);
        let cache = words("cache");
        assert_eq!(a.set("shade", "specularhitmode", &cache), Heeded::NotYet);
        assert_eq!(a.specular_hits, HitMode::Primitive, "unchanged");
        let shader = words("shader");
        assert_eq!(a.set("shade", "transmissionhitmode", &shader), Heeded::AsOs);
        assert_eq!(a.set("shade", "camerahitmode", &primitive), Heeded::NotYet);
        assert_eq!(HitMode::named("default"), Some(None));
        assert_eq!(HitMode::named("mirror"), None);
    }

    #[test]
    fn a_membership_names_its_groups_or_adds_to_them() {
        let was = vec!["walls".to_owned()];
        assert_eq!(membership(&was, "mirrors, glass"), ["mirrors", "glass"]);
        assert_eq!(membership(&was, "+mirrors,walls"), ["walls", "mirrors"]);
        assert_eq!(
            membership(&was, "+ glass +lamp"),
            ["walls", "glass", "lamp"]
        );
        assert!(membership(&was, "").is_empty());
    }
}
