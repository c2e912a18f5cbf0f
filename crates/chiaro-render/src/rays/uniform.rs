//! Primitives whose shading is the same wherever a ray meets them: a backdrop under the
//! standard `constant` (`rays_hd`'s sky, which two of every five of its rays meet). The
//! first ray to meet one shades that hit, and every later hit of the frame takes its
//! colour and opacity, with nothing diced and no shader run: the shader could not have
//! answered otherwise (`Shader::uniform_surface`). Any thread may be the first; the answer
//! is the same.

use std::sync::OnceLock;

use chiaro_geom::Piece;
use chiaro_math::buffers;

use super::trace::Met;
use super::Tracer;
use crate::reyes::{Primitive, Surfaced};
use crate::scene::FrameServices;
use crate::visibility::HitMode;

/// A uniform primitive's colour and opacity, once a ray has met it.
pub(super) type Answer = OnceLock<[[f32; 3]; 2]>;

/// Whether every hit of `prim` shades alike: its surface shader is uniform, nothing moves
/// or colours its points (displacement, primitive variables that could reach the shader's
/// parameters or `Cs` and `Os`), and no volume lies along the rays that meet it. Its hits
/// are then shaded a point each (`alone`), which `Tracer::shade_traced` relies on.
pub(super) fn uniform(prim: &Primitive<'_>, pieces: &[Piece]) -> bool {
    let a = prim.attributes;
    prim.surface.shader.uniform_surface()
        && prim.displacement.is_none()
        && a.atmosphere.is_none()
        && a.interior.is_none()
        && a.exterior.is_none()
        && pieces.iter().all(|p| p.vars.is_empty())
        && super::alone(prim)
}

impl Tracer<'_> {
    /// `shade` for a batch of `trace()`'s hits, all on one primitive: a uniform one's
    /// answer given to each hit (shading the first hit of the frame to find it), any other
    /// shaded as its hits ask.
    pub(super) fn shade_traced(
        &self,
        group: &[Met<'_>],
        frame: &mut FrameServices<'_>,
    ) -> Surfaced {
        let prim = group[0].prim;
        let answer = self
            .scene
            .uniform(prim)
            .filter(|_| self.hit_mode(prim, self.depth + 1) == HitMode::Shader);
        let Some(answer) = answer else {
            return self.shade(group, Some(&[]), frame);
        };
        let [ci, oi] = *answer.get_or_init(|| {
            let s = self.shade(&group[..1], Some(&[]), frame);
            let first = |v: &[f32]| [v[0], v[1], v[2]];
            let found = [first(&s.ci), first(&s.oi)];
            s.recycle();
            found
        });
        let n = group.len();
        let planes = |v: [f32; 3]| {
            let mut out = buffers::with_room(3 * n);
            for c in v {
                out.extend(std::iter::repeat_n(c, n));
            }
            out
        };
        Surfaced {
            p: Vec::new(),
            ng: Vec::new(),
            ci: planes(ci),
            oi: planes(oi),
            aov: Vec::new(),
            sighted: None,
        }
    }
}
