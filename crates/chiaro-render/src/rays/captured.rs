//! Photons that follow a surface's own shader (`Attribute "photon" "shadingmodel"
//! "shader"`): the shader runs at the photons' hits, unlit, with each `trace()` it calls
//! answered white and its direction kept. What it gives is then the sum of the weights it
//! puts on its rays (a mirror's reflectance, glass's Fresnel shares), each ray's direction
//! being where a photon would go. Where it casts several, a second run answers only one
//! (drawn for each photon) white, to learn that ray's weight. The photon goes on along one
//! of them with the chance of their mean weight, else it is stored, as a surface that
//! turns none of the light it gets is diffuse.

use chiaro_vm::{Gathered, LightQuery, LightSample, RendererCall, RendererServices};

use crate::calls::visited;

/// The frame's services but for `trace()`, whose calls are kept and answered as `only`
/// says: white for every call, or at each point only for the call of that number.
pub(super) struct Capture<'f> {
    pub frame: &'f mut dyn RendererServices,
    /// By call, in the order the shader made them: each point's direction.
    pub calls: Vec<Vec<Option<[f32; 3]>>>,
    /// By point, the call answered white (all where `None`).
    pub only: Option<Vec<usize>>,
}

impl Capture<'_> {
    fn trace(&mut self, call: &mut RendererCall<'_>) {
        let n = call.grid.len();
        let lanes = visited(call.lanes);
        let number = self.calls.len();
        let mut directions = vec![None; n];
        if let Some((_, along)) = call.args.get(1) {
            for &lane in &lanes {
                directions[lane] = Some(along.get::<3>(lane));
            }
        }
        self.calls.push(directions);
        let Some((layout, out)) = call.result.as_mut() else {
            return;
        };
        let plane = layout.plane(n);
        for values in out.chunks_exact_mut(plane).take(layout.comps.min(3)) {
            for &lane in &lanes {
                let white = self
                    .only
                    .as_ref()
                    .is_none_or(|o| o.get(lane) == Some(&number));
                values[lane] = if white { 1.0 } else { 0.0 };
            }
        }
    }
}

impl RendererServices for Capture<'_> {
    fn lights(&mut self, query: &LightQuery<'_>) -> Vec<LightSample> {
        self.frame.lights(query)
    }

    forward_services!(frame);

    fn renderer_call(&mut self, call: &mut RendererCall<'_>) -> bool {
        // The colour `trace()`, not the one giving the distance to the hit.
        if call.function == "trace" && call.signature.starts_with('c') {
            self.trace(call);
            return true;
        }
        self.frame.renderer_call(call)
    }

    fn gather(&mut self, call: &mut RendererCall<'_>) -> Option<Gathered> {
        self.frame.gather(call)
    }
}

/// The rays the calls of `calls` cast at `point`: each call's number and direction.
pub(super) fn at_point(calls: &[Vec<Option<[f32; 3]>>], point: usize) -> Vec<(usize, [f32; 3])> {
    calls
        .iter()
        .enumerate()
        .filter_map(|(c, dirs)| dirs.get(point).copied().flatten().map(|d| (c, d)))
        .collect()
}
