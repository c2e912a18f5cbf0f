//! What the VM asks of the renderer: lights, options and attributes, coordinate systems,
//! messages to other shaders, and the functions that need textures or rays. One trait, so
//! the VM runs on synthetic grids in tests and in `chiaro shade` as it does in a render.

use std::sync::Arc;

use chiaro_math::Matrix4;

use crate::data::{Layout, Src};
use crate::grid::Grid;
use crate::lanes::Lanes;

/// A value the renderer answers a message with (`option("Format", f)`).
#[derive(Clone, Debug, PartialEq)]
pub enum Answer {
    /// Floats in order: a float, a triple, a matrix or an array of them.
    Floats(Vec<f32>),
    Strings(Vec<String>),
}

/// The shaders `surface()`, `displacement()`... read from (RI spec §15.8).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Peer {
    Surface,
    Displacement,
    Atmosphere,
    Incident,
    Opposite,
}

/// How a light shader emits, from the constructs it uses (RI spec §15.6: a light without
/// `illuminate` or `solar` is ambient).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Emission {
    Ambient,
    /// `illuminate`: from a position.
    Local,
    /// `solar`: from infinitely far.
    Distant,
}

/// One light's values over a grid, computed once and read by every `illuminance`,
/// `ambient()`, `diffuse()`, `specular()`... of the surface shader.
#[derive(Clone, Debug, PartialEq)]
pub struct LightSample {
    pub emission: Emission,
    /// `L` as the light left it (from the light towards each point), 3 planes.
    pub l: Vec<f32>,
    pub cl: Vec<f32>,
    /// Empty when the light has no `Ol` (it reads as zeros): few surfaces read `Ol`, and
    /// zeros made for every light of every grid were a seventieth of a lit grid's shading.
    pub ol: Vec<f32>,
    /// The points an `illuminate` or `solar` body ran for (inside the light's cone); an
    /// `illuminance` runs its body for a light only at these. Empty: every point.
    pub lit: Vec<bool>,
    /// The light's `__category` parameter, comma-separated names.
    pub category: String,
    pub nondiffuse: bool,
    pub nonspecular: bool,
    /// Its parameters after it ran, for `lightsource()`; empty unless the query asked.
    pub params: Vec<LightParam>,
}

/// One parameter of a light after it ran.
#[derive(Clone, Debug, PartialEq)]
pub struct LightParam {
    pub name: Arc<str>,
    pub layout: Layout,
    pub values: Vec<f32>,
    /// The text of each value, for a string parameter.
    pub strings: Vec<String>,
}

/// The surface a light shader is asked to illuminate.
#[derive(Clone, Copy, Debug)]
pub struct LightQuery<'a> {
    pub grid: &'a Grid,
    /// The points being lit (`Ps` in the light), 3 planes of `grid.len()`.
    pub p: &'a [f32],
    /// The surface normals there, 3 planes.
    pub n: &'a [f32],
    /// Whether the surface reads the lights' parameters (`lightsource()`): copying them
    /// out of every light's run is not free, and most surfaces never do.
    pub params: bool,
}

/// A call of a function only the renderer can answer (`texture`, `shadow`, `trace`...): its
/// arguments as the shader passed them, and the result to fill.
pub struct RendererCall<'a> {
    pub function: &'a str,
    /// The overload, in the compiler's codes (`f(sff.)`).
    pub signature: &'a str,
    pub args: Vec<(Layout, Src<'a>)>,
    /// The text of every string argument (by position), so name/value options can be read.
    pub strings: Vec<Option<String>>,
    /// The channel each string argument selects (`texture("map"[1], ...)`), 0 where it
    /// names none (by position, as `strings`).
    pub channels: Vec<u32>,
    pub result: Option<(Layout, &'a mut [f32])>,
    pub lanes: Lanes<'a>,
    pub grid: &'a Grid,
    /// The calling shader's globals that the call reads without being passed them, as the
    /// call finds them: `P` (`environment("raytrace", R)` traces from it), a light's `L`
    /// (`shadow("raytrace", Ps)` looks back along it to where the light is), and `s` and
    /// `t` (`texture("map")` reads the texture there).
    pub globals: Vec<(&'static str, Src<'a>)>,
    /// What the renderer has to say of the call (an optional parameter it does not heed):
    /// reported once for the call's place in the shader.
    pub said: Vec<String>,
    /// What the renderer gives back through output optional parameters (`occlusion(...,
    /// "environmentcolor", c)`): by the argument's place, its value's planes of floats a
    /// point (a float's one, a triple's three), written where the call runs.
    pub outputs: Vec<(usize, Vec<f32>)>,
}

impl<'a> RendererCall<'a> {
    /// A global of `globals`.
    pub fn global(&self, name: &str) -> Option<Src<'a>> {
        self.globals
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, s)| *s)
    }
}

/// What the rays of one `gather` loop met, cast all at once before its body first runs.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Gathered {
    /// Rays each point casts: the loop runs this many times.
    pub rays: usize,
    /// By ray, then point: whether the ray met something (the body runs for it) or not
    /// (the `else` side does).
    pub hit: Vec<bool>,
    /// One for each output the call names (the values after names with a `:`, in the
    /// call's order); `None` for a name the renderer does not know, which stays unwritten.
    pub outputs: Vec<Option<GatherOutput>>,
}

/// One output of a `gather` loop for all its rays.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GatherOutput {
    /// By ray, then component plane, then point.
    pub values: Vec<f32>,
    pub comps: usize,
    /// Written where a ray met nothing too (`"ray:direction"`): surface and primitive
    /// values are only written where it met something.
    pub at_misses: bool,
}

/// The renderer, as the VM sees it.
pub trait RendererServices {
    /// The lights that reach a grid, each run once over it.
    fn lights(&mut self, query: &LightQuery<'_>) -> Vec<LightSample> {
        let _ = query;
        Vec::new()
    }

    fn option(&mut self, name: &str) -> Option<Answer> {
        let _ = name;
        None
    }

    fn attribute(&mut self, name: &str) -> Option<Answer> {
        let _ = name;
        None
    }

    /// `rendererinfo`: the VM answers "renderer" and "version" itself when this is `None`.
    fn rendererinfo(&mut self, name: &str) -> Option<Answer> {
        let _ = name;
        None
    }

    /// `textureinfo(texture, name, v)`: what is known of a texture file (`"resolution"`,
    /// `"type"`, `"channels"`...); `None` where there is no such texture or it does not
    /// say.
    fn textureinfo(&mut self, texture: &str, name: &str) -> Option<Answer> {
        let _ = (texture, name);
        None
    }

    /// `rayinfo(name, v)`: what is known of the ray whose hit is being shaded (`"depth"`
    /// is 0 on the camera's grids).
    fn rayinfo(&mut self, name: &str) -> Option<Answer> {
        let _ = name;
        None
    }

    /// A value of another shader bound to the same primitive (`surface("Kd", x)`).
    fn message(&mut self, peer: Peer, name: &str) -> Option<Answer> {
        let _ = (peer, name);
        None
    }

    /// The matrix taking points of the named space (`"world"`, `"camera"`, a
    /// `CoordinateSystem` name...) to `"current"` space. The VM knows `"current"` itself
    /// and the shader's own `"shader"` and `"object"` spaces from its run.
    fn space(&mut self, name: &str) -> Option<Matrix4> {
        let _ = name;
        None
    }

    /// `printf` output, one call per line of text, in grid order.
    fn print(&mut self, text: &str);

    /// `ribprintf` output (AIR's procedure shaders): RIB to read where the shader's
    /// `Procedure` request stands. Services that run no procedure shaders print it.
    fn rib(&mut self, text: &str) {
        self.print(text);
    }

    /// Answers a function that needs textures, shadows or rays; `false` when this renderer
    /// cannot (the VM then warns once per shader and line and leaves zeros).
    fn renderer_call(&mut self, call: &mut RendererCall<'_>) -> bool {
        let _ = call;
        false
    }

    /// Casts the rays of a `gather` loop (`call` holds its arguments; it has no result):
    /// `None` when this renderer cannot, and then every ray meets nothing.
    fn gather(&mut self, call: &mut RendererCall<'_>) -> Option<Gathered> {
        let _ = call;
        None
    }
}
