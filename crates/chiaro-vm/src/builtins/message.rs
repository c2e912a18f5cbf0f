//! Message passing and state queries (RI spec §15.8): `option`, `attribute`,
//! `rendererinfo`, `rayinfo` and the ray depth, the values of other shaders (`surface`, `displacement`, `atmosphere`,
//! `incident`, `opposite`), `lightsource` inside `illuminance`, and `shadername`. Each
//! returns 1 and fills its output argument when the answer fits the variable's type, 0 and
//! leaves it alone otherwise, as PRMan does.

use chiaro_bytecode::{Base, Reg};

use crate::exec::Exec;
use crate::lanes::Lanes;
use crate::services::{Answer, Peer};

/// Writes `answer` into `target` at every active point; whether it fitted.
fn store(ex: &mut Exec<'_>, target: Reg, answer: &Answer) -> bool {
    let l = ex.layout(target);
    let values: Vec<f32> = match answer {
        Answer::Floats(v) if l.base != Base::String && v.len() == l.width() => v.clone(),
        Answer::Strings(v) if l.base == Base::String && v.len() == l.len => {
            v.iter().map(|s| ex.strings.add_text(s)).collect()
        }
        _ => return false,
    };
    let plane = l.plane(ex.n);
    let mut out = ex.take(target, &[target]);
    let points: Vec<usize> = match ex.mask.select(l.varying) {
        Lanes::All(n) => (0..n).collect(),
        Lanes::Some(on) => (0..on.len()).filter(|i| on[*i]).collect(),
    };
    for i in points {
        for (k, x) in values.iter().enumerate() {
            out[k * plane + i] = *x;
        }
    }
    ex.put(target, out);
    true
}

/// Sets the call's result to 1 where the value was found.
fn answer(ex: &mut Exec<'_>, dst: Option<Reg>, target: Reg, found: Option<Answer>) {
    let ok = found.is_some_and(|a| store(ex, target, &a));
    super::constant(ex, dst, f32::from(u8::from(ok)));
}

pub fn option(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    let name = ex.text(args[0]);
    let found = ex.services.option(&name);
    answer(ex, dst, args[1], found);
}

/// `textureinfo(texture, name, v)`: 0 where the texture is not there (so a shader may test
/// for it), or the renderer does not know the name.
pub fn textureinfo(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    let (texture, name) = (ex.text(args[0]), ex.text(args[1]));
    let found = ex.services.textureinfo(&texture, &name);
    answer(ex, dst, args[2], found);
}

pub fn attribute(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    let name = ex.text(args[0]);
    let found = ex.services.attribute(&name);
    answer(ex, dst, args[1], found);
}

/// The VM's own answers for what every renderer reports.
fn own_info(name: &str) -> Option<Answer> {
    match name {
        "renderer" => Some(Answer::Strings(vec!["Chiaro".into()])),
        "version" => {
            let v: Vec<f32> = env!("CARGO_PKG_VERSION")
                .split('.')
                .map(|p| p.parse().unwrap_or(0.0))
                .chain(std::iter::repeat(0.0))
                .take(4)
                .collect();
            Some(Answer::Floats(v))
        }
        "versionstring" => Some(Answer::Strings(vec![env!("CARGO_PKG_VERSION").into()])),
        _ => None,
    }
}

pub fn rendererinfo(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    let name = ex.text(args[0]);
    let found = ex.services.rendererinfo(&name).or_else(|| own_info(&name));
    answer(ex, dst, args[1], found);
}

/// `rayinfo(name, value)`: what the renderer knows of the ray being shaded. A name it
/// does not answer is said once, as PRMan's own names that Chiaro lacks would otherwise
/// give 0 without a word.
pub fn rayinfo(ex: &mut Exec<'_>, import: u32, dst: Option<Reg>, args: &[Reg]) {
    let name = ex.text(args[0]);
    if let Some(ok) = along_ray(ex, &name, args[1]) {
        super::constant(ex, dst, f32::from(u8::from(ok)));
        return;
    }
    let found = ex.services.rayinfo(&name);
    if found.is_none() && ex.first_report(import) {
        let points = ex.mask.count();
        ex.warn(
            format!(
                "rayinfo(\"{name}\") is not answered by Chiaro (it returns 0 and leaves its value)"
            ),
            points,
        );
    }
    answer(ex, dst, args[1], found);
}

/// `rayinfo("origin" | "direction" | "length")`, point by point: `I` runs from where the
/// ray being shaded set out (the eye, for the camera's grids) to `P`, so the origin is
/// `P - I`, the direction `I` made of unit length and the length `I`'s (the compiler
/// gives a shader that calls `rayinfo` both globals). `None` for other
/// names; `Some(false)` where the value's type does not fit (it is left as it was).
fn along_ray(ex: &mut Exec<'_>, name: &str, target: Reg) -> Option<bool> {
    let comps = match name {
        "origin" | "direction" => 3,
        "length" => 1,
        _ => return None,
    };
    let l = ex.layout(target);
    if l.array || l.comps != comps {
        return Some(false);
    }
    let n = ex.n;
    let (Some(p), Some(i)) = (ex.global_src("P"), ex.global_src("I")) else {
        return Some(false);
    };
    let rays: Vec<[f32; 3]> = (0..n)
        .map(|k| {
            let (p, i) = (p.get::<3>(k), i.get::<3>(k));
            let length = (i[0] * i[0] + i[1] * i[1] + i[2] * i[2]).sqrt();
            match name {
                "origin" => std::array::from_fn(|c| p[c] - i[c]),
                "direction" if length > 0.0 => i.map(|x| x / length),
                "direction" => [0.0; 3],
                _ => [length, 0.0, 0.0],
            }
        })
        .collect();
    if comps == 3 {
        super::write_arg::<3>(ex, target, |k, _| rays[k]);
    } else {
        super::write_arg::<1>(ex, target, |k, _| [rays[k][0]]);
    }
    Some(true)
}

/// The uniform float the renderer answers `rayinfo(name)` with, or 0.
fn ray_float(ex: &mut Exec<'_>, name: &str) -> f32 {
    match ex.services.rayinfo(name) {
        Some(Answer::Floats(f)) => f.first().copied().unwrap_or(0.0),
        _ => 0.0,
    }
}

/// `raydepth()` (PRMan), `raylevel()` (3Delight, AIR): 0 on the camera's grids, one more
/// for each ray in a row.
pub fn raydepth(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, _: &[Reg]) {
    let depth = ray_float(ex, "depth");
    super::constant(ex, dst, depth);
}

/// `isshadowray()`: whether the point is shaded for a shadow ray.
pub fn isshadowray(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, _: &[Reg]) {
    let shadow = ray_float(ex, "shadowray");
    super::constant(ex, dst, shadow);
}

fn peer(ex: &mut Exec<'_>, p: Peer, dst: Option<Reg>, args: &[Reg]) {
    let name = ex.text(args[0]);
    let found = ex.services.message(p, &name);
    answer(ex, dst, args[1], found);
}

pub fn surface(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    peer(ex, Peer::Surface, dst, args);
}

pub fn displacement(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    peer(ex, Peer::Displacement, dst, args);
}

pub fn atmosphere(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    peer(ex, Peer::Atmosphere, dst, args);
}

pub fn incident(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    peer(ex, Peer::Incident, dst, args);
}

pub fn opposite(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    peer(ex, Peer::Opposite, dst, args);
}

/// `lightsource(name, var)`: a parameter of the light the enclosing `illuminance` is at.
pub fn lightsource(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    let name = ex.text(args[0]);
    let target = args[1];
    let tl = ex.layout(target);
    let found = ex.light.and_then(|j| {
        let lights = ex.lights.as_ref()?;
        let p = lights.get(j)?.params.iter().find(|p| *p.name == *name)?;
        Some((p.layout, p.values.clone(), p.strings.clone()))
    });
    let ok = match found {
        Some((l, _, strings)) if l.base == Base::String && tl.base == Base::String => {
            store(ex, target, &Answer::Strings(strings))
        }
        Some((l, values, _)) if l.width() == tl.width() && l.base != Base::String => {
            let n = ex.n;
            let plane = tl.plane(n);
            let lp = l.plane(n);
            let mut out = ex.take(target, &[target]);
            let points: Vec<usize> = match ex.mask.select(tl.varying) {
                Lanes::All(m) => (0..m).collect(),
                Lanes::Some(on) => (0..on.len()).filter(|i| on[*i]).collect(),
            };
            for i in points {
                for k in 0..tl.width() {
                    out[k * plane + i] = values[k * lp + if l.varying { i } else { 0 }];
                }
            }
            ex.put(target, out);
            true
        }
        _ => false,
    };
    super::constant(ex, dst, f32::from(u8::from(ok)));
}

/// `shadername()` is this shader's name; `shadername("surface")` another's, by message.
pub fn shadername(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    let Some(d) = dst else { return };
    let name = match args.first() {
        None => ex.shader.name().to_owned(),
        Some(r) => {
            let which = match ex.text(*r).as_str() {
                "surface" => Some(Peer::Surface),
                "displacement" => Some(Peer::Displacement),
                "atmosphere" => Some(Peer::Atmosphere),
                "interior" | "exterior" => Some(Peer::Incident),
                _ => None,
            };
            match which.and_then(|p| ex.services.message(p, "shadername")) {
                Some(Answer::Strings(v)) => v.into_iter().next().unwrap_or_default(),
                _ => String::new(),
            }
        }
    };
    let s = ex.strings.add_text(&name);
    let dl = ex.layout(d);
    let mut out = ex.take(d, &[]);
    crate::lanes::fill::<1>(&mut out, dl.plane(ex.n), ex.mask.select(dl.varying), |_| {
        [s]
    });
    ex.put(d, out);
}
