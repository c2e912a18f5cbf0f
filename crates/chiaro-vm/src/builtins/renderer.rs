//! The built-ins only a renderer can answer (textures, shadows, rays, point clouds, baking):
//! each hands its arguments to `RendererServices::renderer_call`. Until a renderer answers,
//! the result is zero and the call is reported once per shader and line, naming the
//! function, so a shader that needs them renders and says what is missing.

use chiaro_bytecode::{Base, Reg, ShaderType};

use crate::data::{Layout, Src};
use crate::exec::Exec;
use crate::services::{RendererCall, RendererServices};

/// A varying vector.
const TRIPLE: Layout = Layout {
    base: Base::Vector,
    comps: 3,
    len: 1,
    array: false,
    varying: true,
};

/// The functions that go to the renderer.
const RENDERER: &[&str] = &[
    "texture",
    "environment",
    "shadow",
    "trace",
    "occlusion",
    "indirectdiffuse",
    "photonmap",
    "caustic",
    "transmission",
    "raylabel",
    "visibility",
    "bake",
    "bake3d",
    "texture3d",
    "bump",
    "ptexture",
    "rayserver",
    "rayserver_indirect",
    "rayserver_photon",
];

pub(crate) fn by_name(name: &str) -> Option<super::Impl> {
    RENDERER.contains(&name).then_some(ask as super::Impl)
}

/// Asks the renderer, one name at a time where a string argument varies over the grid (a
/// light choosing each point's shadow map by the direction to it, as `shadowpoint`
/// does): each call sees the points that name one file, and only them.
fn ask(ex: &mut Exec<'_>, import: u32, dst: Option<Reg>, args: &[Reg]) {
    let named: Vec<Reg> = args
        .iter()
        .copied()
        .filter(|a| {
            let l = ex.layout(*a);
            l.base == Base::String && l.varying
        })
        .collect();
    if named.is_empty() {
        return ask_once(ex, import, dst, args);
    }
    let whole = ex.mask.lanes().to_vec();
    let mut groups: Vec<(Vec<u32>, Vec<bool>)> = Vec::new();
    for (i, _) in whole.iter().enumerate().filter(|(_, on)| **on) {
        let key: Vec<u32> = named
            .iter()
            .map(|r| ex.src(*r).at(0, i).to_bits())
            .collect();
        match groups.iter_mut().find(|(k, _)| *k == key) {
            Some((_, lanes)) => lanes[i] = true,
            None => {
                let mut lanes = vec![false; whole.len()];
                lanes[i] = true;
                groups.push((key, lanes));
            }
        }
    }
    if groups.len() <= 1 {
        return ask_once(ex, import, dst, args);
    }
    for (_, lanes) in &groups {
        ex.mask.set_lanes(lanes);
        ask_once(ex, import, dst, args);
    }
    ex.mask.set_lanes(&whole);
}

/// Asks the renderer once, for the points the mask has on.
fn ask_once(ex: &mut Exec<'_>, import: u32, dst: Option<Reg>, args: &[Reg]) {
    let (answered, result) = with_call(ex, import, dst, args, |services, call| {
        services.renderer_call(call)
    });
    if let (Some(d), Some(buffer)) = (dst, result) {
        ex.put(d, buffer);
    }
    if !answered {
        super::constant(ex, dst, 0.0);
        unanswered(ex, import, "the result is 0");
    }
}

/// Says once for the call's place that the renderer does not answer it yet, and what the
/// shader gets instead.
pub(super) fn unanswered(ex: &mut Exec<'_>, import: u32, instead: &str) {
    warn_once(ex, import, |function| {
        format!("{function}() needs the renderer, which does not answer it yet ({instead})")
    });
}

/// Warns once for the call's place, with the message `say` makes of the function's name.
fn warn_once(ex: &mut Exec<'_>, import: u32, say: impl FnOnce(&str) -> String) {
    if ex.first_report(import) {
        let message = say(&ex.shader.program.imports[import as usize].name);
        let points = ex.mask.count();
        ex.warn(message, points);
    }
}

/// Hands the call of `import` to `answer` as the renderer sees it: its arguments, the text
/// of its string arguments, the globals it may read unnamed and, where `dst` is given, a
/// result to fill (given back). What the renderer says of the call is reported once for
/// its place in the shader.
pub(super) fn with_call<T>(
    ex: &mut Exec<'_>,
    import: u32,
    dst: Option<Reg>,
    args: &[Reg],
    answer: impl FnOnce(&mut dyn RendererServices, &mut RendererCall<'_>) -> T,
) -> (T, Option<Vec<f32>>) {
    let import_entry = &ex.shader.program.imports[import as usize];
    let (function, signature) = (import_entry.name.clone(), import_entry.signature.clone());
    let mut result = dst.map(|d| (ex.layout(d), ex.take(d, args)));
    // Strings are read at the first point the call runs on: one that varies has its value
    // there for every point of the call (`ask` sees to that).
    let first = ex.mask.lanes().iter().position(|on| *on).unwrap_or(0);
    let strings: Vec<Option<String>> = args
        .iter()
        .map(|a| {
            (ex.layout(*a).base == Base::String)
                .then(|| ex.strings.text(ex.src(*a).at(0, first)).to_owned())
        })
        .collect();
    let channels: Vec<u32> = args
        .iter()
        .map(|a| match ex.layout(*a).base {
            Base::String => ex.strings.get(ex.src(*a).at(0, first)).channel,
            _ => 0,
        })
        .collect();
    let (answered, said, outputs) = {
        // Borrowed field by field, so the services can be called while the registers are read.
        let Exec {
            shader,
            regs,
            services,
            mask,
            grid,
            n,
            emitted_l,
            ..
        } = &mut *ex;
        let views: Vec<(Layout, Src<'_>)> = args
            .iter()
            .map(|a| {
                let l = shader.layout(*a);
                (l, Src::new(&regs[a.0 as usize], &l, *n))
            })
            .collect();
        let lanes = mask.select(result.as_ref().is_none_or(|(l, _)| l.varying));
        let global = |name: &str| {
            shader
                .global(name)
                .map(|(r, l)| Src::new(&regs[r.0 as usize], &l, *n))
        };
        let mut globals: Vec<(&'static str, Src<'_>)> = Vec::new();
        for name in ["P", "s", "t"] {
            if let Some(g) = global(name) {
                globals.push((name, g));
            }
        }
        if shader.kind() == ShaderType::Light {
            // A light that never names `L` keeps it aside for the surfaces.
            let l = global("L").or_else(|| emitted_l.as_deref().map(|l| Src::new(l, &TRIPLE, *n)));
            globals.extend(l.map(|l| ("L", l)));
        }
        let mut call = RendererCall {
            function: &function,
            signature: &signature,
            args: views,
            strings,
            channels,
            result: result.as_mut().map(|(l, b)| (*l, &mut b[..])),
            lanes,
            grid,
            globals,
            said: Vec::new(),
            outputs: Vec::new(),
        };
        let answered = answer(&mut **services, &mut call);
        (answered, call.said, call.outputs)
    };
    let n = ex.n;
    for (at, values) in outputs {
        let Some(&target) = args.get(at) else {
            continue;
        };
        match ex.layout(target).comps {
            1 if values.len() >= n => super::write_arg::<1>(ex, target, |i, _| [values[i]]),
            3 if values.len() >= 3 * n => super::write_arg::<3>(ex, target, |i, _| {
                std::array::from_fn(|c| values[c * n + i])
            }),
            _ => {}
        }
    }
    if !said.is_empty() && ex.first_report(import) {
        let points = ex.mask.count();
        for s in said {
            ex.warn(s, points);
        }
    }
    (answered, result.map(|(_, buffer)| buffer))
}

/// An import the VM has no implementation of (a newer compiler's built-in).
pub(crate) fn unknown(ex: &mut Exec<'_>, import: u32, dst: Option<Reg>, _: &[Reg]) {
    super::constant(ex, dst, 0.0);
    warn_once(ex, import, |name| {
        format!("{name}() is not implemented by this version of Chiaro (the result is 0)")
    });
}
