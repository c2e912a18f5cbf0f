//! `gather(category, P, dir, angle, samples, ...)` (PRMan 11-13): `samples` rays from each
//! point within the cone of half-angle `angle` around `dir`, by default spread as the
//! cosine of their angle to `dir` (PRMan's `"distribution" "cosine"`; `"uniform"` spreads
//! them evenly over the cone's solid angle), stratified: a Hammersley set rotated per point
//! (`hammersley.rs`), so the same bits come out at any thread count. All of a loop's rays
//! are cast at once and their hits shaded in batches by primitive, as `trace` shades its
//! own, and the VM then runs the loop's body for each ray (`chiaro-vm`'s `gather.rs`).
//!
//! The outputs: `"surface:X"`, `X` as the hit's shaders leave it (`Ci` and `Oi` after its
//! atmosphere); `"primitive:P"` and `"primitive:Ng"`, the hit once displaced, its
//! shaders not run for them, and other `"primitive:X"` as its shaders leave `X`;
//! `"ray:origin"`, `"ray:direction"` (of unit length) and `"ray:length"` (to the hit,
//! infinite where the ray met nothing), written for the `else` side too. The category
//! `"samplepattern"` casts nothing: the body runs for every direction, with only its
//! `"ray:"` values. Of the optional parameters, `"bias"`, `"maxdist"`, `"distribution"`,
//! `"label"` (`rayinfo("label")` at the hits), `"subset"` and `"hitmode"` (as `trace`'s; in the
//! `"primitive"` mode `"surface:"` variables other than `Ci` and `Oi` are 0, no shader
//! having made them) are heeded; the others are said once.

use std::sync::atomic::Ordering::Relaxed;

use chiaro_bvh::Ray;
use chiaro_vm::{GatherOutput, Gathered, Layout, RendererCall};

use super::cone::{frame_around, in_cone, Spread};
use super::trace::{batches, unheeded, Met, Reach, BATCH};
use super::Tracer;
use crate::aov::Channel;
use crate::calls::{optional, visited};
use crate::hammersley;
use crate::scene::FrameServices;

/// What one output of the loop reads.
#[derive(Clone, PartialEq)]
enum Source {
    Origin,
    Direction,
    Length,
    /// The hit once displaced.
    Position,
    Normal,
    /// What the hit's shaders leave: `Ci`, `Oi`, or a variable kept as a channel.
    Colour,
    Opacity,
    Variable(String),
}

/// The loop's optional parameters that are not outputs.
struct Options<'a> {
    reach: Reach<'a>,
    spread: Spread,
}

/// Reads the optional parameters after the five fixed arguments: the outputs (a name with
/// a `:`), each with what it reads and how many floats its variable holds, and the rest.
fn read<'a>(call: &mut RendererCall<'a>) -> (Vec<Option<(Source, usize)>>, Options<'a>) {
    let mut outputs = Vec::new();
    let mut options = Options {
        reach: Reach::new(),
        spread: Spread::Cosine,
    };
    let layouts: Vec<Layout> = call.args.iter().map(|(l, _)| *l).collect();
    for (i, param) in optional(&call.args, &call.strings, 5)
        .into_iter()
        .enumerate()
    {
        let name = &param.name;
        if let Some((kind, var)) = name.split_once(':') {
            let layout = layouts[5 + 2 * i + 1];
            let source = source(kind, var, layout);
            if source.is_none() {
                call.said.push(format!(
                    "gather() cannot give \"{name}\" yet (the variable is left as it is): it gives \"surface:\" and \"primitive:\" variables of floats and triples, and \"ray:origin\", \"ray:direction\", \"ray:length\""
                ));
            }
            outputs.push(source.map(|s| (s, layout.comps)));
        } else if name == "distribution" {
            match param.text.as_deref() {
                Some("cosine") => options.spread = Spread::Cosine,
                Some("uniform") => options.spread = Spread::Uniform,
                other => call.said.push(format!(
                    "gather() knows the distributions \"cosine\" and \"uniform\", not {other:?}: the rays are spread as the cosine"
                )),
            }
        } else if !options.reach.heeds(&param) {
            call.said.push(unheeded("gather", &param));
        }
    }
    (outputs, options)
}

/// What an output named `kind:var` reads, where Chiaro can give it to a variable of
/// `layout`.
fn source(kind: &str, var: &str, layout: Layout) -> Option<Source> {
    let fits = !layout.array && matches!(layout.comps, 1 | 3);
    let triple = layout.comps == 3;
    let source = match (kind, var) {
        ("ray", "origin") if triple => Source::Origin,
        ("ray", "direction") if triple => Source::Direction,
        ("ray", "length") if !triple => Source::Length,
        ("ray", _) => return None,
        ("primitive", "P") if triple => Source::Position,
        ("primitive", "Ng") if triple => Source::Normal,
        ("surface" | "primitive", "Ci") => Source::Colour,
        ("surface" | "primitive", "Oi") => Source::Opacity,
        ("surface" | "primitive", v) => Source::Variable(v.to_owned()),
        _ => return None,
    };
    (fits && layout.base != chiaro_bytecode::Base::String).then_some(source)
}

/// One ray of the loop: where it starts, its unit direction, and how far it went to its
/// hit (infinite where it met nothing or was not cast).
#[derive(Clone, Copy)]
struct Cast {
    origin: [f32; 3],
    dir: [f32; 3],
    length: f32,
}

impl Tracer<'_> {
    /// Casts the rays of a `gather` loop and gives what they met.
    pub(crate) fn gather(
        &self,
        call: &mut RendererCall<'_>,
        frame: &mut FrameServices<'_>,
    ) -> Gathered {
        let n = call.grid.len();
        let lanes = visited(call.lanes);
        let (outputs, options) = read(call);
        let arg = |i: usize| call.args.get(i).map(|(_, s)| *s);
        let (Some(from), Some(along), Some(angle), Some(samples)) =
            (arg(1), arg(2), arg(3), arg(4))
        else {
            return Gathered::default();
        };
        let first = lanes.first().copied().unwrap_or(0);
        let rays = samples.get::<1>(first)[0].round().max(0.0) as usize;
        let category = call.strings.first().cloned().flatten().unwrap_or_default();
        let traced = match category.as_str() {
            "illuminance" | "environment" => true,
            "samplepattern" => false,
            other => {
                call.said.push(format!(
                    "gather() knows the categories \"illuminance\" (AIR's \"environment\") and \"samplepattern\", not \"{other}\": its rays are traced"
                ));
                true
            }
        };
        let none = Cast {
            origin: [0.0; 3],
            dir: [0.0; 3],
            length: f32::INFINITY,
        };
        let mut casts = vec![none; rays * n];
        let mut hit = vec![!traced; rays * n];
        let cast = traced && self.may_cast();
        let bias = self.prims[self.from].attributes.rays.bias;
        let mask = options.reach.mask(self.scene, super::TRACE);
        let mut met = Vec::new();
        let mut count = 0;
        for &lane in &lanes {
            let (org, d) = (from.get::<3>(lane), along.get::<3>(lane));
            let Some(axes) = frame_around(d).filter(|_| org.iter().all(|x| x.is_finite())) else {
                hit[lane..].iter_mut().step_by(n).for_each(|h| *h = false);
                continue;
            };
            let cos_max = angle.get::<1>(lane)[0]
                .clamp(0.0, std::f32::consts::PI)
                .cos();
            let by = hammersley::rotation(org, 0x6761_7468);
            for r in 0..rays {
                let square = hammersley::rotated(hammersley::base(r as u32, rays as u32), by);
                let dir = in_cone(axes, cos_max, options.spread, square);
                let slot = r * n + lane;
                casts[slot] = Cast {
                    origin: org,
                    dir,
                    length: f32::INFINITY,
                };
                if !cast {
                    continue;
                }
                count += 1;
                let ray = Ray {
                    org,
                    dir,
                    tnear: options.reach.bias(lane, bias),
                    tfar: options.reach.far(lane),
                    mask,
                };
                if let Some((m, t)) = self.scene.meet(&ray, slot, org) {
                    casts[slot].length = t;
                    hit[slot] = true;
                    met.push(m);
                }
            }
        }
        self.scene.counts.traced.fetch_add(count, Relaxed);
        self.scene.counts.hits.fetch_add(met.len(), Relaxed);
        let mut values: Vec<Option<GatherOutput>> = outputs
            .iter()
            .map(|o| {
                o.as_ref().map(|(source, comps)| GatherOutput {
                    values: vec![0.0; rays * comps * n],
                    comps: *comps,
                    at_misses: matches!(
                        source,
                        Source::Origin | Source::Direction | Source::Length
                    ),
                })
            })
            .collect();
        for (o, out) in outputs.iter().zip(values.iter_mut()) {
            let (Some((source, comps)), Some(out)) = (o, out) else {
                continue;
            };
            for (slot, c) in casts.iter().enumerate() {
                let (r, lane) = (slot / n, slot % n);
                let value = match source {
                    Source::Origin => c.origin,
                    Source::Direction => c.dir,
                    Source::Length => [c.length; 3],
                    _ => continue,
                };
                for (k, v) in value.iter().take(*comps).enumerate() {
                    out.values[(r * comps + k) * n + lane] = *v;
                }
            }
        }
        let casting = options.reach.casting(self);
        casting.shade_gathered(&mut met, &outputs, &mut values, n, frame);
        Gathered {
            rays,
            hit,
            outputs: values,
        }
    }

    /// Shades the loop's hits as far as its outputs need and writes what they read.
    fn shade_gathered(
        &self,
        met: &mut [Met<'_>],
        outputs: &[Option<(Source, usize)>],
        values: &mut [Option<GatherOutput>],
        n: usize,
        frame: &mut FrameServices<'_>,
    ) {
        let mut channels: Vec<Channel> = Vec::new();
        let mut shaded = false;
        let mut displaced = false;
        for (source, comps) in outputs.iter().flatten() {
            match source {
                Source::Position | Source::Normal => displaced = true,
                Source::Colour | Source::Opacity => shaded = true,
                Source::Variable(name) => {
                    shaded = true;
                    if !channels.iter().any(|c| c.name == *name) {
                        let offset = channels.iter().map(|c| c.comps).sum();
                        channels.push(Channel {
                            name: name.clone(),
                            comps: *comps,
                            offset,
                        });
                    }
                }
                Source::Origin | Source::Direction | Source::Length => {}
            }
        }
        if !(shaded || displaced) {
            return;
        }
        met.sort_by_key(|m| (m.prim, m.lane));
        for range in batches(met, BATCH) {
            let batch = &met[range];
            let mut s = self.shade(batch, shaded.then_some(&channels[..]), frame);
            if shaded {
                self.through_volumes(batch, &mut s, frame);
            }
            let per = self.scene.points_per_hit(batch[0].prim);
            let points = per * batch.len();
            for (o, out) in outputs.iter().zip(values.iter_mut()) {
                let (Some((source, comps)), Some(out)) = (o, out) else {
                    continue;
                };
                let (from, start) = match source {
                    Source::Position => (&s.p, 0),
                    Source::Normal => (&s.ng, 0),
                    Source::Colour => (&s.ci, 0),
                    Source::Opacity => (&s.oi, 0),
                    Source::Variable(name) => {
                        let c = channels.iter().find(|c| c.name == *name);
                        (&s.aov, c.map_or(0, |c| c.offset * points))
                    }
                    Source::Origin | Source::Direction | Source::Length => continue,
                };
                for (b, m) in batch.iter().enumerate() {
                    let (r, lane) = (m.lane / n, m.lane % n);
                    let i = per * b + m.corner;
                    for k in 0..*comps {
                        out.values[(r * comps + k) * n + lane] =
                            from.get(start + k * points + i).copied().unwrap_or(0.0);
                    }
                }
            }
            s.recycle();
        }
    }
}
