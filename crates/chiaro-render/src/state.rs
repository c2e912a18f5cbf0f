//! The graphics state of RI spec §4: the current transformation, the attributes saved and
//! restored by `AttributeBegin`/`AttributeEnd`, named coordinate systems and the light
//! sources. Before `WorldBegin` the transformation is the camera's; from `WorldBegin` on it
//! takes object space to world space. Transforms compose as the spec says: each new one is
//! applied to points first (`p · new · current`).

use crate::visibility::RayAttributes;
use std::collections::HashMap;
use std::sync::Arc;

use chiaro_geom::{Basis, Trim, TrimLoops};
use chiaro_math::Matrix4;
use chiaro_vm::{Answer, Instance};

/// `Sides 1` or `Sides 2`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sides {
    One,
    Two,
}

/// `ShadingInterpolation`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interpolation {
    Constant,
    Smooth,
}

/// A light source declared in the scene.
#[derive(Clone, Debug)]
pub struct Light {
    /// The shader with its parameters; its `"shader"` space is where it was declared.
    pub instance: Instance,
    /// The handle `Illuminate` names it by.
    pub handle: String,
    /// AIR's `Attribute "light" "shadows" "on"` where it was declared: the renderer
    /// traces its shadows.
    pub shadows: bool,
    /// For an `AreaLightSource`: its shape is what is drawn after it in its attribute
    /// block.
    pub area: Option<AreaLight>,
    /// AIR's `Attribute "light" "nphotons"` where it was declared: the photons it sends
    /// for the frame's own caustic map.
    pub photons: u32,
}

/// What makes a light an area light.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct AreaLight {
    /// Its place in `State::lights`, which its shape is known by.
    pub id: usize,
    /// Its samples per point lit (`Attribute "light" "nsamples"`, PRMan's `"samples"`).
    pub samples: u32,
}

/// What `AttributeBegin` saves.
#[derive(Clone, Debug)]
pub struct Attributes {
    pub color: [f32; 3],
    pub opacity: [f32; 3],
    pub surface: Option<Instance>,
    pub displacement: Option<Instance>,
    /// `Deformation`: a shader of type `transformation` (AIR's, the RI spec's deformation)
    /// that moves the diced points before displacement does.
    pub deformation: Option<Instance>,
    pub atmosphere: Option<Instance>,
    pub interior: Option<Instance>,
    pub exterior: Option<Instance>,
    /// Indices into `State::lights` of the lights that are on.
    pub lights_on: Vec<usize>,
    pub shading_rate: f32,
    pub interpolation: Interpolation,
    pub sides: Sides,
    /// Whether the orientation is the opposite of the coordinate system's handedness
    /// (`Orientation "inside"`, or `ReverseOrientation` an odd number of times).
    pub inside: bool,
    pub matte: bool,
    /// `TextureCoordinates s1 t1 s2 t2 s3 t3 s4 t4`.
    pub texture_coordinates: [f32; 8],
    /// `Basis`: the u and v bases of bicubic patches, with the steps of patch meshes.
    pub basis: [Basis; 2],
    /// `Attribute "displacementbound" "sphere"`, in the coordinate system named with it
    /// (`"object"` by default).
    pub displacement_bound: (f32, String),
    /// `Attribute "render" "truedisplacement"`: move `P` (1) or only turn `N` (0, bump
    /// mapping); `None` when the scene did not say, which displaces truly when a
    /// `displacementbound` is given (as PRMan scenes do) and bump-maps otherwise (as BMRT
    /// and AIR, for whom the tutorial's scenes were written, do by default).
    pub true_displacement: Option<bool>,
    /// `Attribute "identifier" "name"`.
    pub name: Option<String>,
    /// `Attribute "grouping" "membership"`: the groups (PRMan's trace sets) whose rays,
    /// cast with their names as `"subset"`, meet it.
    pub groups: Vec<String>,
    /// Every `Attribute` by `"category:name"`, as `attribute()` asks for them.
    pub user: HashMap<String, Answer>,
    /// What rays see of it and how they leave it.
    pub rays: RayAttributes,
    /// The area light (by its place in `State::lights`) whose shape this is part of.
    pub emits: Option<usize>,
    /// `TrimCurve`: the loops that cut the NURBS patches drawn under it.
    pub trim_loops: Option<Arc<TrimLoops>>,
    /// `Attribute "trimcurve" "sense"`: whether the loops cut away what they enclose
    /// (`"inside"`, the default) or what they do not (`"outside"`).
    pub trim_cut_inside: bool,
    /// The primitive solid (`Solids`' leaf) the surface belongs to, set as it is queued
    /// inside a `SolidBegin` block: it is seen from both sides, and only where the solid's
    /// expression says (`solids.rs`).
    pub solid: Option<u32>,
    /// `Attribute "cull" "hidden"` and `"backfacing"` (PRMan): whether the hider may leave
    /// unshaded what the camera will not see, hidden or turned away; and `"dice"
    /// "rasterorient"`. A bake pass turns them off so every point of the surface is
    /// shaded (and baked), and diced as finely where the camera sees it edge-on.
    pub cull: Cull,
}

/// What the hider may leave unshaded, and whether it dices by what the camera sees
/// (`Attributes::cull`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Cull {
    pub hidden: bool,
    pub backfacing: bool,
    /// Whether a piece seen edge-on is diced as the screen shows it (more coarsely).
    pub raster_orient: bool,
}

impl Cull {
    /// Whether the hider may leave unshaded any point the camera does not see.
    pub fn any(self) -> bool {
        self.hidden && self.backfacing
    }
}

impl Attributes {
    /// The trim the next NURBS patch takes, if a `TrimCurve` is current.
    pub fn trim(&self) -> Option<Arc<Trim>> {
        self.trim_loops.as_ref().map(|loops| {
            Arc::new(Trim::Loops {
                loops: Arc::clone(loops),
                cut_inside: self.trim_cut_inside,
            })
        })
    }

    /// Whether both sides can be seen: `Sides 2`, or a solid's surface, whose back shows
    /// where another solid cuts it open.
    pub fn two_sided(&self) -> bool {
        self.sides == Sides::Two || self.solid.is_some()
    }

    /// Whether displacement moves points, as `true_displacement` explains.
    pub fn displaces(&self) -> bool {
        self.true_displacement
            .unwrap_or(self.displacement_bound.0 > 0.0)
    }
}

impl Default for Attributes {
    /// The spec's initial attributes: white, opaque, no shaders, no lights on, shading
    /// rate 1, smooth shading, two-sided, outside orientation, bezier patches.
    fn default() -> Attributes {
        Attributes {
            color: [1.0; 3],
            opacity: [1.0; 3],
            surface: None,
            displacement: None,
            deformation: None,
            atmosphere: None,
            interior: None,
            exterior: None,
            lights_on: Vec::new(),
            shading_rate: 1.0,
            interpolation: Interpolation::Smooth,
            sides: Sides::Two,
            inside: false,
            matte: false,
            texture_coordinates: [0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 1.0],
            basis: [Basis::BEZIER; 2],
            displacement_bound: (0.0, "object".into()),
            true_displacement: None,
            name: None,
            groups: Vec::new(),
            user: HashMap::new(),
            rays: RayAttributes::default(),
            emits: None,
            trim_loops: None,
            trim_cut_inside: true,
            solid: None,
            cull: Cull {
                hidden: true,
                backfacing: true,
                raster_orient: true,
            },
        }
    }
}

/// One level of the attribute and transformation stacks.
#[derive(Clone, Debug)]
struct Level {
    attributes: Attributes,
    transform: Matrix4,
    /// Whether this level only saves the transformation (`TransformBegin`).
    transform_only: bool,
}

/// The current graphics state.
#[derive(Clone, Debug)]
pub struct State {
    pub attributes: Attributes,
    /// Object space to world space (inside the world), or world to camera (before it).
    pub transform: Matrix4,
    /// Set at `WorldBegin`: the transformation the camera options left.
    pub camera_from_world: Option<Matrix4>,
    stack: Vec<Level>,
    /// `CoordinateSystem` names, as object-to-world matrices (camera-relative before the world).
    pub coordinate_systems: HashMap<String, Matrix4>,
    pub lights: Vec<Light>,
    /// The state at `WorldBegin`, which `WorldEnd` restores (Aqsis and Pixie save the
    /// graphics state with each world and frame): the next world starts from the camera and
    /// the attributes the options left, with the coordinate systems named before it.
    before_world: Option<Box<State>>,
}

impl Default for State {
    fn default() -> State {
        State {
            attributes: Attributes::default(),
            transform: Matrix4::IDENTITY,
            camera_from_world: None,
            stack: Vec::new(),
            coordinate_systems: HashMap::new(),
            lights: Vec::new(),
            before_world: None,
        }
    }
}

impl State {
    /// `AttributeBegin` (`transform_only`: `TransformBegin`).
    pub fn push(&mut self, transform_only: bool) {
        self.stack.push(Level {
            attributes: self.attributes.clone(),
            transform: self.transform,
            transform_only,
        });
    }

    /// `AttributeEnd` / `TransformEnd`: false when nothing was saved.
    pub fn pop(&mut self) -> bool {
        let Some(level) = self.stack.pop() else {
            return false;
        };
        self.transform = level.transform;
        if !level.transform_only {
            self.attributes = level.attributes;
        }
        true
    }

    /// Applies `m` to points before the current transformation (`ConcatTransform`,
    /// `Translate`, `Rotate`, `Scale`...).
    pub fn concat(&mut self, m: Matrix4) {
        self.transform = m * self.transform;
    }

    /// `WorldBegin`: the transformation so far becomes the camera's, and object space
    /// starts as world space.
    pub fn world_begin(&mut self) {
        self.before_world = Some(Box::new(self.clone()));
        self.camera_from_world = Some(self.transform);
        self.transform = Matrix4::IDENTITY;
        // Coordinate systems named before the world were camera-relative; they are kept in
        // world terms from here on.
        if let Some(world_from_camera) = self.world_from_camera() {
            for m in self.coordinate_systems.values_mut() {
                *m = *m * world_from_camera;
            }
        }
    }

    /// `WorldEnd`: back to the state at `WorldBegin`: the camera's transformation, the
    /// attributes and lights set before the world, the coordinate systems named before it
    /// (in camera terms again). A `WorldEnd` with no world leaves the state as it is.
    pub fn world_end(&mut self) {
        if let Some(before) = self.before_world.take() {
            *self = *before;
        }
    }

    /// Camera points to world points.
    fn world_from_camera(&self) -> Option<Matrix4> {
        self.camera_from_world?.inverse()
    }

    /// The current object space to camera space.
    pub fn object_to_camera(&self) -> Matrix4 {
        match self.camera_from_world {
            Some(c) => self.transform * c,
            None => self.transform,
        }
    }

    /// A shader instance declared now: its parameters, and `"shader"` space the current
    /// object space, both as camera-space matrices.
    pub fn instance(
        &self,
        shader: Arc<chiaro_vm::Shader>,
        params: Vec<(String, Answer)>,
    ) -> Instance {
        let mut i = Instance::new(shader);
        i.params = params;
        i.spaces.push(("shader".into(), self.object_to_camera()));
        i
    }

    /// `LightSource`: declares the light and turns it on; an area light (`samples`) takes
    /// what is drawn after it in the attribute block as its shape.
    pub fn add_light(&mut self, instance: Instance, handle: String, samples: Option<u32>) -> usize {
        let shadows = match self.attributes.user.get("light:shadows") {
            Some(Answer::Strings(s)) => s.first().is_some_and(|s| s == "on"),
            Some(Answer::Floats(f)) => f.first().is_some_and(|f| *f != 0.0),
            None => false,
        };
        let photons = match self.attributes.user.get("light:nphotons") {
            Some(Answer::Floats(f)) => f.first().map_or(0, |n| n.clamp(0.0, 1e9) as u32),
            _ => 0,
        };
        let index = self.lights.len();
        self.lights.push(Light {
            instance,
            handle,
            shadows,
            photons,
            area: samples.map(|samples| AreaLight { id: index, samples }),
        });
        self.attributes.lights_on.push(index);
        if samples.is_some() {
            self.attributes.emits = Some(index);
        }
        index
    }

    /// The samples per point lit an `AreaLightSource` declared now takes: `Attribute
    /// "light" "nsamples"` (AIR, BMRT) or `"samples"` (PRMan), 16 when neither is given.
    pub fn area_samples(&self) -> u32 {
        ["light:nsamples", "light:samples"]
            .iter()
            .find_map(|k| match self.attributes.user.get(*k) {
                Some(Answer::Floats(f)) => f.first().map(|f| f.clamp(1.0, 4096.0) as u32),
                _ => None,
            })
            .unwrap_or(16)
    }

    /// `Illuminate handle on`: the most recent light declared with that handle.
    pub fn illuminate(&mut self, handle: &str, on: bool) -> bool {
        let Some(index) = self.lights.iter().rposition(|l| l.handle == handle) else {
            return false;
        };
        self.attributes.lights_on.retain(|i| *i != index);
        if on {
            self.attributes.lights_on.push(index);
        }
        true
    }

    /// `CoordinateSystem name`: the current object space under that name.
    pub fn name_space(&mut self, name: &str) {
        self.coordinate_systems
            .insert(name.to_owned(), self.transform);
    }

    /// A named space as a matrix to camera space (`None` for a name never declared).
    pub fn named_to_camera(&self, name: &str) -> Option<Matrix4> {
        let m = self.coordinate_systems.get(name)?;
        Some(match self.camera_from_world {
            Some(c) => *m * c,
            None => *m,
        })
    }

    /// `CoordSysTransform name`: the current transformation becomes the named space's.
    pub fn use_space(&mut self, name: &str) -> bool {
        match self.coordinate_systems.get(name) {
            Some(m) => {
                self.transform = *m;
                true
            }
            None => false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use chiaro_math::Point3;

    fn close(a: Point3, b: Point3) -> bool {
        (a - b).length() < 1e-5
    }

    #[test]
    fn new_transforms_apply_to_points_first() {
        let mut s = State::default();
        s.world_begin();
        // Translate then Rotate, as RIB lists them: a point is rotated, then translated.
        s.concat(Matrix4::translate(1.0, 0.0, 0.0));
        s.concat(Matrix4::rotate(90.0, 0.0, 0.0, 1.0));
        let p = s.transform.transform_point(Point3::new(1.0, 0.0, 0.0));
        assert!(close(p, Point3::new(1.0, 1.0, 0.0)), "{p:?}");
    }

    #[test]
    fn the_camera_transform_is_what_comes_before_the_world() {
        let mut s = State::default();
        s.concat(Matrix4::translate(0.0, 0.0, 5.0));
        s.world_begin();
        s.concat(Matrix4::translate(1.0, 0.0, 0.0));
        let p = s
            .object_to_camera()
            .transform_point(Point3::new(0.0, 0.0, 0.0));
        assert!(close(p, Point3::new(1.0, 0.0, 5.0)));
        s.name_space("here");
        let q = s
            .named_to_camera("here")
            .unwrap()
            .transform_point(Point3::new(0.0, 1.0, 0.0));
        assert!(close(q, Point3::new(1.0, 1.0, 5.0)));
    }

    #[test]
    fn world_end_restores_the_state_at_world_begin() {
        let mut s = State::default();
        s.concat(Matrix4::translate(0.0, 0.0, 5.0));
        s.attributes.color = [1.0, 0.0, 0.0];
        s.name_space("before");
        let before = s.named_to_camera("before");
        s.world_begin();
        s.attributes.color = [0.0, 1.0, 0.0];
        s.concat(Matrix4::scale(2.0, 2.0, 2.0));
        s.name_space("inside");
        s.push(false);
        s.world_end();
        assert_eq!(s.transform, Matrix4::translate(0.0, 0.0, 5.0));
        assert_eq!(s.attributes.color, [1.0, 0.0, 0.0]);
        assert_eq!(s.named_to_camera("before"), before);
        assert!(s.named_to_camera("inside").is_none() && !s.pop());
        // The next world sees through the same camera.
        s.world_begin();
        assert_eq!(s.camera_from_world, Some(Matrix4::translate(0.0, 0.0, 5.0)));
    }

    #[test]
    fn attribute_blocks_restore_and_transform_blocks_keep_attributes() {
        let mut s = State::default();
        s.world_begin();
        s.push(false);
        s.attributes.color = [1.0, 0.0, 0.0];
        s.concat(Matrix4::scale(2.0, 2.0, 2.0));
        s.push(true);
        s.attributes.shading_rate = 4.0;
        s.concat(Matrix4::translate(1.0, 1.0, 1.0));
        assert!(s.pop());
        assert_eq!(
            (s.attributes.shading_rate, s.transform),
            (4.0, Matrix4::scale(2.0, 2.0, 2.0))
        );
        assert!(s.pop());
        assert_eq!(
            (s.attributes.color, s.transform),
            ([1.0; 3], Matrix4::IDENTITY)
        );
        assert!(!s.pop());
    }

    #[test]
    fn lights_turn_on_when_declared_and_illuminate_switches_them() {
        let src = "light l() { Cl = 1; }";
        let mut diag = chiaro_diag::Diagnostics::collecting();
        struct NoFiles;
        impl chiaro_sl::preprocess::Loader for NoFiles {
            fn load(&mut self, _: &str) -> Option<String> {
                None
            }
        }
        let p =
            chiaro_sl::compile("l.sl", src, &Default::default(), &mut NoFiles, &mut diag).remove(0);
        let shader = Arc::new(chiaro_vm::Shader::load(p).unwrap());
        let mut s = State::default();
        s.world_begin();
        s.push(false);
        let a = s.add_light(
            s.instance(Arc::clone(&shader), Vec::new()),
            "1".into(),
            None,
        );
        let b = s.add_light(s.instance(shader, Vec::new()), "key".into(), None);
        assert_eq!(s.attributes.lights_on, vec![a, b]);
        assert!(s.illuminate("1", false));
        assert_eq!(s.attributes.lights_on, vec![b]);
        assert!(!s.illuminate("nosuch", true));
        s.pop();
        // Lights stay declared after the block; which are on is an attribute.
        assert_eq!((s.lights.len(), s.attributes.lights_on.len()), (2, 0));
        assert!(s.illuminate("key", true));
        assert_eq!(s.attributes.lights_on, vec![b]);
    }
}
