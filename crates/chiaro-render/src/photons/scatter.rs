//! What a surface does to a photon that reaches it, as its attributes say: PRMan's
//! `Attribute "photon" "shadingmodel"` (`"matte"`, `"translucent"`, `"chrome"`, `"glass"`,
//! `"water"`, `"dielectric"`, `"transparent"`, `"shader"`), or AIR's `Attribute "caustic"`
//! `"specularcolor"`, `"refractioncolor"` and `"refractionindex"`; a surface that says
//! neither is matte. Each photon goes one way (Russian roulette, as Jensen has it): a
//! mirror's photon is reflected with the probability of the mirror's mean reflectance and
//! its power coloured by it over that probability, so the power leaving is what the surface
//! reflects on average and the photons stay few.

use std::collections::HashMap;

use chiaro_vm::Answer;

/// How a surface meets photons.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Model {
    /// Diffuse: the photon is stored, and goes on diffusely with the surface's colour.
    Matte,
    /// Diffuse through the surface: stored, and goes on diffusely out of its far side.
    Translucent,
    /// A mirror coloured by the surface's colour.
    Chrome,
    /// Reflected or refracted as Fresnel's equations share them, at this index of
    /// refraction; what passes through is coloured by the surface's colour.
    Dielectric(f32),
    /// Passed through untouched.
    Transparent,
    /// The surface's own shader says (`rays::captured`); where it casts no ray, this is
    /// what becomes of the photon: it is matte.
    Shader,
    /// AIR's: reflected with the probability of the specular colour's mean, refracted
    /// with the refraction colour's at `ior`, else stored.
    Shares {
        specular: [f32; 3],
        refraction: [f32; 3],
        ior: f32,
    },
}

/// An unknown `"shadingmodel"`: its name.
pub(crate) struct Unknown(pub String);

fn colour(user: &HashMap<String, Answer>, name: &str) -> Option<[f32; 3]> {
    match user.get(name) {
        Some(Answer::Floats(f)) if f.len() >= 3 => Some([f[0], f[1], f[2]]),
        Some(Answer::Floats(f)) if f.len() == 1 => Some([f[0]; 3]),
        _ => None,
    }
}

fn number(user: &HashMap<String, Answer>, name: &str) -> Option<f32> {
    match user.get(name) {
        Some(Answer::Floats(f)) => f.first().copied(),
        _ => None,
    }
}

impl Model {
    /// The model a primitive's attributes (`user`, "category:name") give it.
    pub fn of(user: &HashMap<String, Answer>) -> Result<Model, Unknown> {
        if let Some(Answer::Strings(s)) = user.get("photon:shadingmodel") {
            let name = s.first().map(String::as_str).unwrap_or("");
            return match name {
                "matte" | "" => Ok(Model::Matte),
                "translucent" => Ok(Model::Translucent),
                "chrome" => Ok(Model::Chrome),
                "glass" => Ok(Model::Dielectric(1.5)),
                "water" => Ok(Model::Dielectric(1.33)),
                "dielectric" => Ok(Model::Dielectric(
                    number(user, "photon:ior")
                        .filter(|x| *x > 0.0)
                        .unwrap_or(1.5),
                )),
                "transparent" => Ok(Model::Transparent),
                "shader" => Ok(Model::Shader),
                other => Err(Unknown(other.to_owned())),
            };
        }
        let specular = colour(user, "caustic:specularcolor");
        let refraction = colour(user, "caustic:refractioncolor");
        if specular.is_none() && refraction.is_none() {
            return Ok(Model::Matte);
        }
        Ok(Model::Shares {
            specular: specular.unwrap_or([0.0; 3]),
            refraction: refraction.unwrap_or([0.0; 3]),
            ior: number(user, "caustic:refractionindex")
                .filter(|x| *x > 0.0)
                .unwrap_or(1.0),
        })
    }
}

/// What became of a photon at a surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Fate {
    /// The power to store there (the photon's as it arrived, over the chance of storing
    /// it), where the surface is diffuse.
    pub stored: Option<[f32; 3]>,
    /// Where it goes on, with what power, and whether that way is specular.
    pub onward: Option<([f32; 3], [f32; 3], bool)>,
}

fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn mean(c: [f32; 3]) -> f32 {
    (c[0] + c[1] + c[2]) / 3.0
}

fn times(c: [f32; 3], k: [f32; 3], by: f32) -> [f32; 3] {
    [c[0] * k[0] * by, c[1] * k[1] * by, c[2] * k[2] * by]
}

/// `d` mirrored about the unit normal `n`.
fn reflect(d: [f32; 3], n: [f32; 3]) -> [f32; 3] {
    let k = 2.0 * dot(d, n);
    [d[0] - k * n[0], d[1] - k * n[1], d[2] - k * n[2]]
}

/// `d` bent through a surface of unit normal `n` facing it, `eta` the ratio of the
/// indices (from over to); `None` where it is wholly reflected.
fn refract(d: [f32; 3], n: [f32; 3], eta: f32) -> Option<[f32; 3]> {
    let c = -dot(d, n);
    let k = 1.0 - eta * eta * (1.0 - c * c);
    (k >= 0.0).then(|| {
        let a = eta * c - k.sqrt();
        [
            eta * d[0] + a * n[0],
            eta * d[1] + a * n[1],
            eta * d[2] + a * n[2],
        ]
    })
}

/// Fresnel's reflectance for unpolarised light at a cosine `c` from the normal, `eta`
/// the ratio of the indices.
fn fresnel(c: f32, eta: f32) -> f32 {
    let s2 = eta * eta * (1.0 - c * c);
    if s2 >= 1.0 {
        return 1.0;
    }
    let t = (1.0 - s2).sqrt();
    let rs = (eta * c - t) / (eta * c + t);
    let rp = (c - eta * t) / (c + eta * t);
    0.5 * (rs * rs + rp * rp)
}

/// A direction spread as the cosine about the unit normal `n`, from two numbers in [0, 1).
fn diffuse(n: [f32; 3], (a, b): (f32, f32)) -> [f32; 3] {
    let Some([u, v, w]) = crate::rays::frame_around(n) else {
        return n;
    };
    let (r, phi) = (a.sqrt(), std::f32::consts::TAU * b);
    let (x, y, z) = (r * phi.cos(), r * phi.sin(), (1.0 - a).max(0.0).sqrt());
    std::array::from_fn(|k| x * u[k] + y * v[k] + z * w[k])
}

impl Model {
    /// Whether the surface may turn a photon specularly (a mirror, glass), so photons
    /// reaching it may go on to make a caustic.
    pub fn turns(self) -> bool {
        match self {
            Model::Chrome | Model::Dielectric(_) | Model::Shader => true,
            Model::Shares {
                specular,
                refraction,
                ..
            } => mean(specular) + mean(refraction) > 0.0,
            Model::Matte | Model::Translucent | Model::Transparent => false,
        }
    }

    /// What becomes of a photon of `power` travelling along the unit `d` that meets a
    /// surface of unit normal `n` (either side) and colour `cs`; `pick` and `spread` are
    /// numbers in [0, 1) for the choice and a diffuse direction.
    pub fn scatter(
        self,
        (d, power): ([f32; 3], [f32; 3]),
        (n, cs): ([f32; 3], [f32; 3]),
        (pick, spread): (f32, (f32, f32)),
    ) -> Fate {
        let entering = dot(d, n) < 0.0;
        let facing = if entering { n } else { n.map(|x| -x) };
        let away = facing.map(|x| -x);
        let go = |p: f32, k: [f32; 3]| times(power, k, 1.0 / p);
        match self {
            Model::Transparent => Fate {
                stored: None,
                onward: Some((d, power, false)),
            },
            Model::Matte | Model::Translucent | Model::Shader => {
                let p = mean(cs).clamp(0.0, 1.0);
                let side = if self == Model::Translucent {
                    away
                } else {
                    facing
                };
                Fate {
                    stored: Some(power),
                    onward: (pick < p).then(|| (diffuse(side, spread), go(p, cs), false)),
                }
            }
            Model::Chrome => {
                let p = mean(cs).clamp(0.0, 1.0);
                Fate {
                    stored: None,
                    onward: (pick < p).then(|| (reflect(d, facing), go(p, cs), true)),
                }
            }
            Model::Dielectric(ior) => {
                let eta = if entering { 1.0 / ior } else { ior };
                let f = fresnel(-dot(d, facing), eta);
                let onward = if pick < f {
                    (reflect(d, facing), power, true)
                } else {
                    match refract(d, facing, eta) {
                        Some(t) => (t, times(power, cs, 1.0), true),
                        None => (reflect(d, facing), power, true),
                    }
                };
                Fate {
                    stored: None,
                    onward: Some(onward),
                }
            }
            Model::Shares {
                specular,
                refraction,
                ior,
            } => {
                let (ps, pt) = (
                    mean(specular).clamp(0.0, 1.0),
                    mean(refraction).clamp(0.0, 1.0),
                );
                if pick < ps {
                    return Fate {
                        stored: None,
                        onward: Some((reflect(d, facing), go(ps, specular), true)),
                    };
                }
                if pick < ps + pt {
                    let eta = if entering { 1.0 / ior } else { ior };
                    let t = refract(d, facing, eta).unwrap_or_else(|| reflect(d, facing));
                    return Fate {
                        stored: None,
                        onward: Some((t, go(pt, refraction), true)),
                    };
                }
                let absorbed = 1.0 - ps - pt;
                Fate {
                    stored: (absorbed > 1e-6).then(|| power.map(|x| x / absorbed)),
                    onward: None,
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn user(pairs: &[(&str, Answer)]) -> HashMap<String, Answer> {
        pairs
            .iter()
            .map(|(k, v)| ((*k).to_owned(), v.clone()))
            .collect()
    }

    #[test]
    fn the_attributes_name_the_model() {
        let s = |x: &str| Answer::Strings(vec![x.into()]);
        assert_eq!(Model::of(&user(&[])).ok(), Some(Model::Matte));
        assert_eq!(
            Model::of(&user(&[("photon:shadingmodel", s("water"))])).ok(),
            Some(Model::Dielectric(1.33))
        );
        let air = Model::of(&user(&[(
            "caustic:specularcolor",
            Answer::Floats(vec![0.4, 0.4, 0.4]),
        )]));
        assert_eq!(
            air.ok(),
            Some(Model::Shares {
                specular: [0.4; 3],
                refraction: [0.0; 3],
                ior: 1.0
            })
        );
        assert!(Model::of(&user(&[("photon:shadingmodel", s("velvet"))])).is_err());
    }

    #[test]
    fn a_mirror_reflects_with_its_reflectance_and_keeps_the_power_on_average() {
        let model = Model::Shares {
            specular: [0.4; 3],
            refraction: [0.0; 3],
            ior: 1.0,
        };
        let d = [0.6, -0.8, 0.0];
        let (mut reflected, mut power, mut stored) = (0, 0.0, 0.0);
        let n = 1000;
        for i in 0..n {
            let pick = (i as f32 + 0.5) / n as f32;
            let fate = model.scatter(
                (d, [1.0; 3]),
                ([0.0, 1.0, 0.0], [1.0; 3]),
                (pick, (0.5, 0.5)),
            );
            if let Some((dir, p, specular)) = fate.onward {
                reflected += 1;
                power += p[0];
                assert!(specular);
                assert!((dir[1] - 0.8).abs() < 1e-6 && (dir[0] - 0.6).abs() < 1e-6);
            }
            stored += fate.stored.map_or(0.0, |s| s[0]);
        }
        assert_eq!(reflected, 400);
        assert!((power / n as f32 - 0.4).abs() < 1e-4, "{power}");
        assert!((stored / n as f32 - 1.0).abs() < 1e-4, "stored {stored}");
    }

    #[test]
    fn glass_bends_by_snell_and_reflects_wholly_past_the_critical_angle() {
        let glass = Model::Dielectric(1.5);
        let s = (0.3f32).sin();
        let d = [s, -(0.3f32).cos(), 0.0];
        let fate = glass.scatter(
            (d, [1.0; 3]),
            ([0.0, 1.0, 0.0], [1.0; 3]),
            (0.99, (0.5, 0.5)),
        );
        let (t, _, _) = fate.onward.unwrap();
        assert!((t[0] - s / 1.5).abs() < 1e-5, "{t:?}");
        // Leaving through the surface at 60°, past asin(1/1.5) = 41.8°: reflected back in
        // whatever the pick.
        let inside = [(1.047f32).sin(), (1.047f32).cos(), 0.0];
        let fate = glass.scatter(
            (inside, [1.0; 3]),
            ([0.0, 1.0, 0.0], [1.0; 3]),
            (0.99, (0.5, 0.5)),
        );
        assert!(fate.onward.unwrap().0[1] < 0.0);
        assert!((fresnel(1.0, 1.0 / 1.5) - 0.04).abs() < 1e-3);
    }
}
