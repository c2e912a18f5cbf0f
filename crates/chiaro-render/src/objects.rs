//! Retained geometry (RI spec §5.6): `ObjectBegin` records the surfaces of the geometry
//! requests up to its `ObjectEnd`, and `ObjectInstance` queues them again under the
//! attributes and transformation current where it is named. An object's surfaces are held
//! once, behind `Arc`s, however often it is instanced: a mesh may be large.

use std::collections::HashMap;
use std::sync::Arc;

use chiaro_geom::Piece;
use chiaro_math::Matrix4;
use chiaro_ri::{Ctx, Request, Scope, ValueRef};

use crate::graphics::handle;
use crate::scene::Renderer;

/// The surfaces of one geometry request of an object, with the transformation from the
/// space it was declared in to the object's own.
pub(crate) struct Part {
    pub pieces: Arc<Vec<Piece>>,
    pub transform: Matrix4,
    /// The request, to name it in the warnings of an instance's rendering.
    pub request: Request,
}

/// How long an object lives: its handle is forgotten at the end of the frame or world
/// block it was defined in (RI spec §4, `FrameEnd` and `WorldEnd`).
#[derive(Clone, Copy)]
enum Lifetime {
    Session,
    Frame,
    World,
}

/// An object being defined.
struct Recording {
    handle: String,
    lifetime: Lifetime,
    parts: Vec<Part>,
}

/// The objects defined so far, by handle, one table per lifetime so that an object defined
/// in a world hides one of the same handle defined outside it only until the world ends.
#[derive(Default)]
pub(crate) struct Objects {
    defined: [HashMap<String, Arc<[Part]>>; 3],
    /// Definitions under way, innermost last: a nested `ObjectBegin` (reported by the
    /// validator) is recorded as an object of its own.
    recording: Vec<Recording>,
}

impl Objects {
    /// Whether an object definition is being read.
    pub(crate) fn defining(&self) -> bool {
        !self.recording.is_empty()
    }

    /// The definition geometry goes into now, if any.
    pub(crate) fn recording(&mut self) -> Option<&mut Vec<Part>> {
        self.recording.last_mut().map(|r| &mut r.parts)
    }

    fn find(&self, handle: &str) -> Option<Arc<[Part]>> {
        self.defined
            .iter()
            .rev()
            .find_map(|d| d.get(handle).cloned())
    }

    /// `FrameEnd`: the frame's objects are gone.
    pub(crate) fn frame_end(&mut self) {
        self.defined[Lifetime::Frame as usize].clear();
    }

    /// `WorldEnd`: the world's objects are gone, and so is a definition the world left open
    /// (the graphics state it saved is reset with the world).
    pub(crate) fn world_end(&mut self) {
        self.defined[Lifetime::World as usize].clear();
        self.recording.clear();
    }
}

/// Whether a request may stand in an object definition: geometry, transformations and their
/// blocks, and `Basis`, which shapes the patches recorded. Every other attribute is the
/// instance's (RI spec §5.6).
fn belongs_in_objects(request: Request) -> bool {
    use Request::*;
    !matches!(request.scope(), Scope::Attribute | Scope::AttributeStatic)
        || matches!(
            request,
            Identity
                | Transform
                | ConcatTransform
                | Perspective
                | Translate
                | Rotate
                | Scale
                | Skew
                | TransformBegin
                | TransformEnd
                | AttributeBegin
                | AttributeEnd
                | Basis
                | ObjectBegin
                | ObjectEnd
                | MotionBegin
                | MotionEnd
        )
}

impl Renderer {
    /// Reports and skips an attribute inside an object definition, which would not be kept
    /// with the object; false for a request the definition may hold, or outside one.
    pub(crate) fn misplaced_in_object(&mut self, ctx: &mut Ctx<'_>, request: Request) -> bool {
        if self.objects.recording.is_empty() || belongs_in_objects(request) {
            return false;
        }
        ctx.warning(
            "REN0041",
            format!(
                "`{}` inside an object definition is ignored: an instance takes the attributes current where it is instanced",
                request.name()
            ),
        );
        true
    }

    /// `ObjectBegin handle`: the attributes and transformation are saved, as by
    /// `AttributeBegin`, and the transformation starts afresh as the object's own space.
    pub(crate) fn object_begin(&mut self, name: &ValueRef<'_>) {
        let lifetime = match (&self.camera, self.frame) {
            (Some(_), _) => Lifetime::World,
            (None, Some(_)) => Lifetime::Frame,
            (None, None) => Lifetime::Session,
        };
        self.objects.recording.push(Recording {
            handle: handle(name),
            lifetime,
            parts: Vec::new(),
        });
        self.state.push(false);
        self.state.transform = Matrix4::IDENTITY;
    }

    /// `ObjectEnd`: the object is defined, replacing any of the same handle and lifetime.
    pub(crate) fn object_end(&mut self) {
        let Some(done) = self.objects.recording.pop() else {
            return;
        };
        self.state.pop();
        self.objects.defined[done.lifetime as usize].insert(done.handle, done.parts.into());
    }

    /// `ObjectInstance handle`: the object's surfaces queued under the current attributes,
    /// placed by the current transformation, or recorded into the object being defined.
    pub(crate) fn object_instance(&mut self, ctx: &mut Ctx<'_>, name: &ValueRef<'_>) {
        let h = handle(name);
        let Some(object) = self.objects.find(&h) else {
            ctx.warning(
                "REN0040",
                format!("no object has the handle `{h}`: nothing is drawn"),
            );
            return;
        };
        let here = self.state.transform;
        if let Some(parts) = self.objects.recording() {
            parts.extend(object.iter().map(|p| Part {
                pieces: Arc::clone(&p.pieces),
                transform: p.transform * here,
                request: p.request,
            }));
            return;
        }
        let object_to_camera = self.state.object_to_camera();
        let placed = object
            .iter()
            .map(|p| {
                let what = format!("`{}` of object `{h}`", p.request.name());
                (Arc::clone(&p.pieces), p.transform * object_to_camera, what)
            })
            .collect();
        self.queue(ctx, placed, Vec::new());
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use chiaro_diag::Diagnostics;
    use chiaro_math::Point3;
    use chiaro_rib::{Reader, ReaderOptions};

    /// A renderer that has read `rib` (a world left open, so that its queue stays), and the
    /// messages.
    fn read(rib: &str) -> (Renderer, Vec<String>) {
        let library = crate::library::Library::new(&[]);
        let mut renderer = Renderer::new(library, std::path::Path::new("."));
        let mut diag = Diagnostics::collecting();
        let mut reader = Reader::new(ReaderOptions {
            expand_archives: true,
        });
        let bytes = rib.as_bytes().to_vec();
        reader.read_bytes("scene.rib", bytes, &mut renderer, &mut diag);
        (renderer, diag.short_lines())
    }

    #[test]
    fn instances_share_the_objects_surfaces_and_compose_its_transforms() {
        let (r, msgs) = read(
            "WorldBegin\nObjectBegin 1\nTranslate 0 0 1\nSphere 1 -1 1 360\nObjectEnd\n\
             ObjectInstance 1\nTranslate 2 0 0\nObjectInstance 1\n",
        );
        assert!(msgs.is_empty(), "{msgs:?}");
        let [a, b] = &r.queued[..] else {
            panic!("{} queued", r.queued.len());
        };
        assert!(Arc::ptr_eq(&a.pieces, &b.pieces));
        let origin = |m: Matrix4| m.transform_point(Point3::new(0.0, 0.0, 0.0));
        assert_eq!(origin(a.object_to_camera), Point3::new(0.0, 0.0, 1.0));
        assert_eq!(origin(b.object_to_camera), Point3::new(2.0, 0.0, 1.0));
    }

    #[test]
    fn a_nested_definition_is_an_object_of_its_own_and_a_stray_end_is_left_alone() {
        let (r, _) = read(
            "WorldBegin\nObjectEnd\nObjectBegin 1\nObjectBegin 2\nSphere 1 -1 1 360\nObjectEnd\n\
             Disk 0 1 360\nObjectEnd\nObjectInstance 2\nObjectInstance 1\n",
        );
        assert_eq!(r.queued.len(), 2);
        assert!(r.objects.recording.is_empty());
        assert_eq!(r.state.transform, Matrix4::IDENTITY);
    }
}
