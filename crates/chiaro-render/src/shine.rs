//! Running a grid's lights: a point light once, an area light once per sample from points
//! on its shape, and shadows traced where asked: by AIR's `Attribute "light" "shadows"
//! "on"` for any light, and by `shadow("raytrace", Ps)` in a light shader, as the standard
//! shadow lights call it when their shadow name is `"raytrace"`. Either way the ray runs
//! from `Ps` back along the light's `L` to where the light left it (for a distant light,
//! as far as any scene reaches), and whatever casts shadows on the way hides the light.

use chiaro_bytecode::Base;
use chiaro_math::buffers;
use chiaro_vm::{
    Emission, Lanes, Layout, LightQuery, LightSample, RendererCall, RendererServices, Report, Src,
};

use crate::area::AreaShape;
use crate::state::Light;

/// A varying point or colour.
const TRIPLE: Layout = Layout {
    base: Base::Point,
    comps: 3,
    len: 1,
    array: false,
    varying: true,
};

/// Where the light each point of `ps` gets left its light: back along `l`, the light's
/// `L` there, or for a distant light as far as any scene could reach (3 planes).
fn back_along(ps: &Src<'_>, l: &Src<'_>, emission: Emission, n: usize) -> Vec<f32> {
    let mut to = buffers::take(3 * n);
    for i in 0..n {
        let (p, l) = (ps.get::<3>(i), l.get::<3>(i));
        let scale = match emission {
            Emission::Distant => {
                let length = (l[0] * l[0] + l[1] * l[1] + l[2] * l[2]).sqrt();
                if length > 0.0 {
                    1e7 / length
                } else {
                    0.0
                }
            }
            _ => 1.0,
        };
        for k in 0..3 {
            to[k * n + i] = p[k] - scale * l[k];
        }
    }
    to
}

/// An optional parameter passed on to `transmission()`: its name, and the call's arguments
/// for the name and for the value.
type Passed<'a> = (&'static str, (Layout, Src<'a>), (Layout, Src<'a>));

/// How much of each point's light arrives, for the points of `lanes`: 1 where nothing that
/// casts shadows lies between `ps` and `to` (3 planes each), 0 where something does, with
/// `transmission()`'s optional parameters `options` (name, its argument, its value); `None`
/// when the frame traces no shadows.
fn unshadowed<'a>(
    frame: &mut dyn RendererServices,
    grid: &chiaro_vm::Grid,
    lanes: Lanes<'_>,
    (ps, to): (&'a [f32], &'a [f32]),
    options: &[Passed<'a>],
) -> Option<Vec<f32>> {
    let n = grid.len();
    let mut out = buffers::zeros(3 * n);
    let mut args = vec![
        (TRIPLE, Src::new(ps, &TRIPLE, n)),
        (TRIPLE, Src::new(to, &TRIPLE, n)),
    ];
    let mut strings = vec![None, None];
    for (name, at, value) in options {
        args.extend([*at, *value]);
        strings.extend([Some((*name).to_owned()), None]);
    }
    let mut call = RendererCall {
        function: "transmission",
        signature: "c(pp)",
        args,
        channels: vec![0; strings.len()],
        strings,
        result: Some((TRIPLE, &mut out)),
        lanes,
        grid,
        globals: Vec::new(),
        said: Vec::new(),
        outputs: Vec::new(),
    };
    if frame.renderer_call(&mut call) {
        Some(out)
    } else {
        buffers::give(out);
        None
    }
}

/// The services a light shader runs with: the frame's, but for `shadow("raytrace", ...)`,
/// traced back along the light's `L`.
struct Shining<'f> {
    frame: &'f mut dyn RendererServices,
    emission: Emission,
}

impl Shining<'_> {
    /// `shadow("raytrace", Ps)`: 0 where the light is seen from `Ps`, 1 where it is hidden.
    /// `"samples"` rays spread over a cone of half-angle `"blur"` radians (`transmission()`'s
    /// `"samplecone"`) soften it, and `"bias"` moves the rays' ends; the shadow-map
    /// parameters (`"width"`, `"filter"`...) mean nothing to a ray.
    fn shadow(&mut self, call: &mut RendererCall<'_>) -> bool {
        let n = call.grid.len();
        let mut options = Vec::new();
        for j in (2..call.args.len().saturating_sub(1)).step_by(2) {
            let name = match call.strings.get(j).cloned().flatten().as_deref() {
                Some("samples") => "samples",
                Some("blur") => "samplecone",
                Some("bias") => "bias",
                _ => continue,
            };
            options.push((name, call.args[j], call.args[j + 1]));
        }
        let (Some((_, ps)), Some(l)) = (call.args.get(1), call.global("L")) else {
            return false;
        };
        let mut ps_planes = buffers::take(3 * n);
        for i in 0..n {
            let p = ps.get::<3>(i);
            for k in 0..3 {
                ps_planes[k * n + i] = p[k];
            }
        }
        let to = back_along(ps, &l, self.emission, n);
        let seen = unshadowed(
            self.frame,
            call.grid,
            call.lanes,
            (&ps_planes, &to),
            &options,
        );
        [ps_planes, to].into_iter().for_each(buffers::give);
        let (Some(seen), Some((layout, out))) = (seen, call.result.as_mut()) else {
            return false;
        };
        let plane = layout.plane(n);
        for k in 0..layout.comps.min(3) {
            for i in 0..plane.min(n) {
                out[k * plane + i] = 1.0 - seen[k * n + i];
            }
        }
        buffers::give(seen);
        true
    }
}

impl RendererServices for Shining<'_> {
    forward_services!(frame);

    fn renderer_call(&mut self, call: &mut RendererCall<'_>) -> bool {
        let raytraced = call
            .strings
            .first()
            .is_some_and(|s| s.as_deref() == Some("raytrace"));
        if call.function == "shadow" && raytraced && self.shadow(call) {
            return true;
        }
        self.frame.renderer_call(call)
    }

    fn gather(&mut self, call: &mut RendererCall<'_>) -> Option<chiaro_vm::Gathered> {
        self.frame.gather(call)
    }
}

/// Multiplies a light's `Cl` by how much of it arrives past what casts shadows, traced
/// from each point lit back along `L`.
fn shadowed(sample: &mut LightSample, query: &LightQuery<'_>, frame: &mut dyn RendererServices) {
    let n = query.grid.len();
    if sample.emission == Emission::Ambient || sample.l.len() < 3 * n {
        return;
    }
    let ps = Src::new(query.p, &TRIPLE, n);
    let to = back_along(&ps, &Src::new(&sample.l, &TRIPLE, n), sample.emission, n);
    let lanes = if sample.lit.is_empty() {
        Lanes::All(n)
    } else {
        Lanes::Some(&sample.lit)
    };
    if let Some(seen) = unshadowed(frame, query.grid, lanes, (query.p, &to), &[]) {
        for (c, s) in sample.cl.iter_mut().zip(&seen) {
            *c *= s;
        }
        buffers::give(seen);
    }
    buffers::give(to);
}

/// Runs one light over the points of `query`, adding what it leaves to `out`: one sample
/// for a point light (or an area light without a shape), one a sample for an area light,
/// each with its share of the light.
pub(crate) fn shine(
    light: &Light,
    shapes: &[AreaShape],
    query: &LightQuery<'_>,
    frame: &mut dyn RendererServices,
    report: &mut Report,
    out: &mut Vec<LightSample>,
) {
    let n = query.grid.len();
    let shape = light
        .area
        .and_then(|a| shapes.get(a.id).map(|s| (a, s)))
        .filter(|(_, s)| !s.is_empty());
    let Some((area, shape)) = shape else {
        let mut shining = Shining {
            frame,
            emission: light.instance.shader.emission(),
        };
        let mut sample = light.instance.illuminate(query, None, &mut shining, report);
        if light.shadows {
            shadowed(&mut sample, query, frame);
        }
        out.push(sample);
        return;
    };
    let share = 1.0 / area.samples as f32;
    for s in 0..area.samples {
        let (p, normals) = shape.samples(query.p, n, area.id, s, area.samples);
        let mut shining = Shining {
            frame,
            emission: light.instance.shader.emission(),
        };
        let on = Some((&p[..], &normals[..]));
        let mut sample = light.instance.illuminate(query, on, &mut shining, report);
        if light.shadows {
            shadowed(&mut sample, query, frame);
        }
        sample
            .cl
            .iter_mut()
            .chain(&mut sample.ol)
            .for_each(|c| *c *= share);
        out.push(sample);
        [p, normals].into_iter().for_each(buffers::give);
    }
}
