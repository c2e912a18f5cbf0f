//! `occlusion()` and `indirectdiffuse()` with `"pointbased" 1` and `"filename"` (PRMan 13,
//! Aqsis): the cloud's points, baked with `_area` (else their radius's disc) and, for
//! colour bleeding, `_radiosity`, stand for the scene's surfaces; each shading point
//! gathers them into its microbuffer (`microbuffer`) through their hierarchy (`octree`),
//! far groups of points as one disc.
//!
//! Heeded: `"maxsolidangle"` (0.05), `"microbufres"` (10), `"coneangle"`, `"maxdist"`,
//! `"bias"`, `"hitsides"`, `"coordsystem"` (the cloud's space, `world` by default), and the
//! outputs `"environmentdir"` (the mean open direction) and, of `indirectdiffuse()`,
//! `"occlusion"`. `"clamp"` and `"sortbleeding"` ask for what the microbuffer does anyway
//! (the nearest disc hides those behind it); `"samples"`, `"samplebase"` and `"bounces"`
//! are for rays. Others (an `"environmentmap"`, `"falloff"`) are said.

use std::path::PathBuf;

use chiaro_math::{Matrix4, Point3, Vector3};
use chiaro_vm::RendererCall;

use super::file::Type;
use super::microbuffer::{Gather, Microbuffer, Sides};
use super::octree::{Element, Octree};
use super::{Clouds, Loaded};
use crate::calls::visited;

impl Clouds {
    /// A point-based `occlusion()` or `indirectdiffuse()`: its cloud read from where
    /// `find` says, spaces as `space` gives them (to camera space).
    pub(crate) fn pointbased(
        &self,
        call: &mut RendererCall<'_>,
        find: impl Fn(&str) -> PathBuf,
        space: impl Fn(&str) -> Option<Matrix4>,
    ) {
        super::clear(call);
        let colour = call.function == "indirectdiffuse";
        let instead = if colour {
            "it gives black"
        } else {
            "it gives no occlusion"
        };
        if super::named_file(call).is_none() {
            call.said.push(format!(
                "{}() is asked to be point-based but names no \"filename\": {instead}",
                call.function
            ));
            return;
        }
        let Some(loaded) = self.opened(call, &find, instead) else {
            return;
        };
        let Some(to_cloud) = super::cloud_space(call, 3, &space) else {
            return;
        };
        answer(call, &loaded, &to_cloud, colour);
    }
}

/// The settings of the call, and where its outputs go.
struct Asked {
    how: Gather,
    dir_out: Option<usize>,
    hidden_out: Option<usize>,
}

fn asked(call: &mut RendererCall<'_>, colour: bool) -> Asked {
    let mut asked = Asked {
        how: Gather {
            colour,
            ..Gather::default()
        },
        dir_out: None,
        hidden_out: None,
    };
    let function = call.function;
    for i in (3..call.args.len()).step_by(2) {
        let (Some(Some(name)), Some((layout, value))) = (call.strings.get(i), call.args.get(i + 1))
        else {
            continue;
        };
        let text = call.strings.get(i + 1).cloned().flatten();
        let number = value.at(0, 0);
        let how = &mut asked.how;
        match (name.as_str(), text.as_deref()) {
            ("maxsolidangle", None) => how.maxsolidangle = number.max(0.0),
            ("microbufres", None) => how.resolution = (number as usize).clamp(2, 256),
            ("coneangle", None) => how.coneangle = number.clamp(0.0, std::f32::consts::FRAC_PI_2),
            ("maxdist", None) if number > 0.0 => how.maxdist = number,
            ("maxdist", None) => {}
            ("bias", None) => how.bias = number.max(0.0),
            ("hitsides", Some("both")) => how.sides = Sides::Both,
            ("hitsides", Some("front")) => how.sides = Sides::Front,
            ("hitsides", Some("back")) => how.sides = Sides::Back,
            ("environmentdir", None) if layout.comps == 3 => asked.dir_out = Some(i + 1),
            ("occlusion", None) if colour && layout.comps == 1 => asked.hidden_out = Some(i + 1),
            ("pointbased" | "filename" | "coordsystem" | "clamp" | "sortbleeding", _)
            | ("samples" | "samplebase" | "bounces", None) => {}
            ("environmentmap", Some("")) => {}
            _ => call.said.push(format!(
                "{function}() does not heed \"{name}\" when it is point-based: it is passed over"
            )),
        }
    }
    asked
}

/// The cloud's points as discs: `_area` where it was baked (else the disc of the point's
/// radius) and `_radiosity` (else black).
fn discs(loaded: &Loaded) -> Octree {
    let cloud = &loaded.cloud;
    let area = cloud.channel("_area").filter(|(_, t)| *t == Type::Float);
    let radiosity = cloud
        .channel("_radiosity")
        .filter(|(_, t)| *t == Type::Color);
    let elements = cloud
        .points()
        .filter_map(|f| {
            let n = Vector3::new(f[3], f[4], f[5]).normalize();
            let a = match area {
                Some((at, _)) => f[at],
                None => std::f32::consts::PI * f[6] * f[6],
            };
            let radiosity = radiosity.map_or([0.0; 3], |(at, _)| [f[at], f[at + 1], f[at + 2]]);
            (a > 0.0 && a.is_finite() && n.length() > 0.0).then_some(Element {
                p: Point3::new(f[0], f[1], f[2]),
                n,
                area: a,
                radiosity,
            })
        })
        .collect();
    Octree::build(elements)
}

fn answer(call: &mut RendererCall<'_>, loaded: &Loaded, to_cloud: &Matrix4, colour: bool) {
    let asked = asked(call, colour);
    if colour && loaded.cloud.channel("_radiosity").is_none() {
        call.said.push(
            "indirectdiffuse() reads a point cloud baked without \"_radiosity\": its points bring no light".into(),
        );
    }
    let tree = loaded.discs.get_or_init(|| discs(loaded));
    let (Some((_, p)), Some((_, n))) = (call.args.first(), call.args.get(1)) else {
        return;
    };
    let (p, n) = (*p, *n);
    let from_cloud = to_cloud.inverse().unwrap_or(Matrix4::IDENTITY);
    let normals = from_cloud.transpose();
    let count = call.grid.len();
    let mut buffer = Microbuffer::new(asked.how.resolution);
    let mut hidden = vec![0.0f32; count];
    let mut light = vec![0.0f32; 3 * count];
    let mut open = vec![0.0f32; 3 * count];
    for lane in visited(call.lanes) {
        if call.grid.hidden.get(lane) == Some(&true) {
            continue;
        }
        let q = to_cloud.transform_point(Point3::from_slice(&p.get::<3>(lane)));
        let towards = normals
            .transform_vector(Vector3::from_slice(&n.get::<3>(lane)))
            .normalize();
        let seen = tree.gather(q, towards, &asked.how, &mut buffer);
        hidden[lane] = seen.occlusion;
        for k in 0..3 {
            light[k * count + lane] = seen.radiosity[k];
        }
        let dir = from_cloud.transform_vector(seen.open).normalize();
        for (k, x) in [dir.x, dir.y, dir.z].into_iter().enumerate() {
            open[k * count + lane] = x;
        }
    }
    if let Some((layout, out)) = call.result.as_mut() {
        let plane = layout.plane(count);
        for lane in visited(call.lanes) {
            match (colour, layout.comps) {
                (true, 3) => (0..3).for_each(|k| out[k * plane + lane] = light[k * count + lane]),
                (false, _) => out[lane.min(plane.saturating_sub(1))] = hidden[lane],
                _ => {}
            }
        }
    }
    call.outputs.extend(asked.dir_out.map(|at| (at, open)));
    call.outputs.extend(asked.hidden_out.map(|at| (at, hidden)));
}
