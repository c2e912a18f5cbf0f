//! The renderer as a receiver of RIB requests. It keeps the frame options and the graphics
//! state (`graphics.rs`), queues the world's geometry (`draw.rs`), and at `WorldEnd`
//! renders it (`world.rs`), runs the `Imager` shader over every pixel, then `Exposure` and
//! `Quantize`, and writes each `Display`. Requests read but not rendered yet are reported
//! once each, never silently dropped.

use std::io::Write;
use std::path::{Path, PathBuf};

use chiaro_bytecode::ShaderType;
use chiaro_math::Bounds3;
use chiaro_ri::{CallRef, CallSink, Ctx, ParamList, Request, Scope, ValueRef};
use chiaro_vm::{Answer, Instance, RendererServices, Report};

use crate::camera::Camera;
use crate::display;
use crate::film::Film;
use crate::library::{Library, SearchPath};
use crate::options::{Display, FrameOptions};
use crate::plan::Screen;
use crate::state::State;

/// What is told of each bucket done.
pub type Progress = Box<dyn Fn(usize, usize) + Send + Sync>;

/// What the shaders of a frame ask the renderer.
pub(crate) struct FrameServices<'a> {
    pub options: &'a FrameOptions,
    pub camera: Option<&'a Camera>,
    pub state: &'a State,
    /// `printf` output, kept to be written in the scene's order when parallel work is done.
    pub printed: String,
    /// Rays, where the frame traces them.
    pub tracer: Option<crate::rays::Tracer<'a>>,
    /// The world's textures.
    pub textures: &'a crate::textures::Texturing,
    /// The problems of shaders run for rays.
    pub report: Report,
}

impl<'a> FrameServices<'a> {
    /// Services for shaders run without rays, printing nothing yet.
    pub(crate) fn new(
        options: &'a FrameOptions,
        camera: Option<&'a Camera>,
        state: &'a State,
        textures: &'a crate::textures::Texturing,
    ) -> FrameServices<'a> {
        FrameServices {
            options,
            camera,
            state,
            printed: String::new(),
            tracer: None,
            report: Report::new(),
            textures,
        }
    }
}

impl FrameServices<'_> {
    /// The matrices from named spaces to camera space, as `space` gives them.
    fn spaces(&self) -> impl Fn(&str) -> Option<chiaro_math::Matrix4> + '_ {
        let (camera, state) = (self.camera, self.state);
        move |name| {
            camera
                .and_then(|c| c.space_to_camera(name))
                .or_else(|| state.named_to_camera(name))
        }
    }
}

impl RendererServices for FrameServices<'_> {
    fn option(&mut self, name: &str) -> Option<Answer> {
        self.options.answer(name)
    }

    /// The camera's spaces (`world`, `screen`, `NDC`, `raster`...) and the scene's
    /// `CoordinateSystem` names.
    fn space(&mut self, name: &str) -> Option<chiaro_math::Matrix4> {
        self.spaces()(name)
    }

    fn print(&mut self, text: &str) {
        self.printed.push_str(text);
    }

    fn textureinfo(&mut self, texture: &str, name: &str) -> Option<Answer> {
        self.textures
            .info(texture, name, &self.options.texture_path)
    }

    fn rayinfo(&mut self, name: &str) -> Option<Answer> {
        let depth = self.tracer.map_or(0, |t| t.depth) as f32;
        match name {
            "depth" | "speculardepth" => Some(Answer::Floats(vec![depth])),
            // Only the hits of reflection and refraction rays are shaded so far.
            "diffusedepth" | "shadowray" => Some(Answer::Floats(vec![0.0])),
            "type" => Some(Answer::Strings(vec![if depth == 0.0 {
                "camera".into()
            } else {
                "specular".into()
            }])),
            "label" => Some(Answer::Strings(vec![self
                .tracer
                .map_or("", |t| t.label)
                .into()])),
            _ => None,
        }
    }

    fn renderer_call(&mut self, call: &mut chiaro_vm::RendererCall<'_>) -> bool {
        let raytraced = call
            .strings
            .first()
            .is_some_and(|s| s.as_deref() == Some("raytrace"));
        match (call.function, self.tracer) {
            ("occlusion" | "indirectdiffuse", _)
                if !call.signature.starts_with("f(s") && crate::cloud::is_pointbased(call) =>
            {
                let textures = self.textures;
                let path = &self.options.texture_path;
                textures.clouds.pointbased(
                    call,
                    |name| textures.made_file(name, path),
                    self.spaces(),
                );
                true
            }
            ("trace", Some(tracer)) => {
                tracer.trace(call, self);
                true
            }
            ("environment", Some(tracer)) if raytraced => tracer.environment(call, self),
            ("transmission" | "visibility", Some(tracer)) => {
                tracer.transmission(call);
                true
            }
            ("occlusion", Some(tracer)) if !call.signature.starts_with("f(s") => {
                tracer.hemisphere(call, self, crate::rays::Asked::Occlusion);
                true
            }
            ("indirectdiffuse", Some(tracer)) => {
                tracer.hemisphere(call, self, crate::rays::Asked::Indirect);
                true
            }
            ("caustic", Some(tracer)) => {
                tracer.caustic(call, self);
                true
            }
            ("photonmap", Some(tracer)) => {
                tracer.photonmap(call, self);
                true
            }
            ("texture", _) => self.textures.texture(call, &self.options.texture_path),
            ("bake", _) => {
                let Some(name) = call.strings.first().cloned().flatten() else {
                    return false;
                };
                let to = self.textures.output_file(&name);
                if let Some(problem) = self.textures.baked.bake(call, to) {
                    call.said.push(problem);
                }
                true
            }
            ("bake3d", _) => {
                let Some(name) = call.strings.first().cloned().flatten() else {
                    return false;
                };
                let to = self.textures.output_file(&name);
                self.textures.clouds.baking.bake3d(call, to, self.spaces());
                true
            }
            ("texture3d", _) => {
                let textures = self.textures;
                let path = &self.options.texture_path;
                textures.clouds.texture3d(
                    call,
                    |name| textures.made_file(name, path),
                    self.spaces(),
                );
                true
            }
            ("bump", _) => crate::textures::bump(call),
            ("environment", _) if !raytraced => {
                self.textures.environment(call, &self.options.texture_path)
            }
            ("shadow", _) if !raytraced => {
                let to_world = self
                    .space("world")
                    .and_then(|m| m.inverse())
                    .unwrap_or(chiaro_math::Matrix4::IDENTITY);
                let bias = self.options.shadow_bias;
                self.textures
                    .shadow(call, &self.options.texture_path, &to_world, bias)
            }
            _ => false,
        }
    }

    fn gather(&mut self, call: &mut chiaro_vm::RendererCall<'_>) -> Option<chiaro_vm::Gathered> {
        let tracer = self.tracer?;
        Some(tracer.gather(call, self))
    }
}

/// Writes shaders' `printf` output.
pub(crate) fn flush(printed: &str) {
    if !printed.is_empty() {
        let _ = std::io::stdout().write_all(printed.as_bytes());
    }
}

/// A parameter list as the values a shader instance takes.
pub fn shader_params(params: &ParamList) -> Vec<(String, Answer)> {
    params
        .iter()
        .map(|p| {
            let value = match p.value.as_ref() {
                ValueRef::Float(f) => Answer::Floats(vec![f]),
                ValueRef::Int(i) => Answer::Floats(vec![i as f32]),
                ValueRef::Floats(f) => Answer::Floats(f.to_vec()),
                ValueRef::Ints(i) => Answer::Floats(i.iter().map(|x| *x as f32).collect()),
                ValueRef::Str(s) => Answer::Strings(vec![s.to_owned()]),
                ValueRef::Strs(s) => Answer::Strings(s.to_vec()),
            };
            (p.name.clone(), value)
        })
        .collect()
}

/// What `FrameBegin` saves and its `FrameEnd` restores, as Aqsis and Pixie do: the options,
/// the graphics state (the camera's transformation, attributes, named coordinate systems)
/// and the shader search path in force outside the frame. A file of several passes (a
/// shadow map, then the picture) places each frame's camera before its `WorldBegin`; without
/// this the second camera would be put after the first.
struct Outer {
    options: FrameOptions,
    state: State,
    shader_path: SearchPath,
}

/// The renderer's view of a RIB stream.
pub struct Renderer {
    pub(crate) options: FrameOptions,
    /// What the current frame restores at its end.
    outer: Option<Box<Outer>>,
    pub(crate) frame: Option<i32>,
    pub(crate) library: Library,
    output_dir: PathBuf,
    /// Transformations, attributes, coordinate systems and lights.
    pub state: State,
    /// The camera of the world being read (set at `WorldBegin`).
    pub camera: Option<Camera>,
    /// The primitives of this world, shaded and sampled at `WorldEnd`.
    pub(crate) queued: Vec<crate::draw::Queued>,
    /// The shaders the last primitive was queued with, shared by the next ones that have
    /// the same (`Renderer::queue`).
    pub(crate) shaders: crate::draw::Shaders,
    /// `ObjectBegin` definitions, and the one being read.
    pub(crate) objects: crate::objects::Objects,
    /// The world's solids, and the `SolidBegin` blocks open.
    pub(crate) solids: crate::solids::Solids,
    /// `--stats`: statistics even where the scene does not ask.
    statistics_forced: bool,
    /// The files written, in order.
    pub written: Vec<PathBuf>,
    /// The maps the world baked (`bake`), by the display each is written as.
    pub(crate) baked: Vec<(Display, Film)>,
    /// Told of each bucket done: buckets done, buckets in the frame.
    pub(crate) progress: Option<Progress>,
    /// The requests reported as not rendered yet, so each is said once.
    pub(crate) unrendered: std::collections::HashSet<Request>,
    /// The `"category:name"` attributes and options reported as not acted on, so each is
    /// said once.
    pub(crate) unheeded: std::collections::HashSet<String>,
    /// Runtime problems of every shader run.
    pub report: Report,
    /// The textures of the world being read, read again for each world.
    pub(crate) textures: crate::textures::Texturing,
}

impl Renderer {
    /// A renderer finding shaders through `library` and writing into `output_dir`.
    pub fn new(library: Library, output_dir: &Path) -> Renderer {
        Renderer {
            options: FrameOptions::default(),
            outer: None,
            frame: None,
            state: State::default(),
            statistics_forced: false,
            unrendered: std::collections::HashSet::new(),
            unheeded: std::collections::HashSet::new(),
            progress: None,
            camera: None,
            queued: Vec::new(),
            shaders: Default::default(),
            objects: Default::default(),
            solids: Default::default(),
            library,
            output_dir: output_dir.to_owned(),
            written: Vec::new(),
            baked: Vec::new(),
            report: Report::new(),
            textures: crate::textures::Texturing::new(output_dir),
        }
    }

    /// The scene's own folder is searched for shaders first, and for textures after the
    /// texture search path.
    pub fn scene_folder(&mut self, folder: &Path) {
        self.library.prepend(folder);
        self.textures.add_scene_folder(folder);
    }

    /// Prints every frame's statistics, whatever the scene says (`chiaro render --stats`).
    /// Tells `progress` of each bucket done (buckets done, buckets in the frame), from
    /// whichever thread rendered it.
    pub fn report_progress(&mut self, progress: Progress) {
        self.progress = Some(progress);
    }

    pub fn always_report_statistics(&mut self) {
        self.options.statistics = true;
        self.statistics_forced = true;
    }

    /// The imager a request names, with its parameters; problems are reported at the
    /// request.
    fn imager(&mut self, ctx: &mut Ctx<'_>, name: &str, params: &ParamList) -> Option<Instance> {
        let shader = self.shader_of(ctx, name, ShaderType::Imager, |kind| {
            (
                "REN0011",
                format!(
                    "`{name}` is a {kind} shader, not an imager: frames are written without it"
                ),
            )
        })?;
        Some(self.bind(ctx, "Imager", name, shader, params))
    }

    /// The shader `name` if it is of type `wanted`; else `None`, said where it was looked
    /// for, or as `wrong` says of the type it has.
    pub(crate) fn shader_of(
        &mut self,
        ctx: &mut Ctx<'_>,
        name: &str,
        wanted: ShaderType,
        wrong: impl FnOnce(&str) -> (&'static str, String),
    ) -> Option<std::sync::Arc<chiaro_vm::Shader>> {
        let shader = self.library.find_for(name, Some(ctx.span), ctx.diag)?;
        if shader.kind() != wanted {
            let (code, message) = wrong(&format!("{:?}", shader.kind()).to_lowercase());
            ctx.error(code, message);
            return None;
        }
        Some(shader)
    }

    /// An instance of `shader` with the request's parameters, declared in the current
    /// object space; parameters the shader lacks or that do not fit are reported and left
    /// out.
    pub(crate) fn bind(
        &mut self,
        ctx: &mut Ctx<'_>,
        request: &str,
        name: &str,
        shader: std::sync::Arc<chiaro_vm::Shader>,
        params: &ParamList,
    ) -> Instance {
        let mut instance = self.state.instance(shader, shader_params(params));
        for problem in instance.check() {
            ctx.warning("REN0012", format!("{request} \"{name}\": {problem}"));
        }
        instance
            .params
            .retain(|(p, _)| instance.shader.param(p).is_some());
        // Points, vectors and normals are given in the shader's space; the shader works in
        // "current" (camera) space (RI spec §4.3).
        let m = self.state.object_to_camera();
        let normals = m
            .inverse()
            .unwrap_or(chiaro_math::Matrix4::IDENTITY)
            .transpose();
        for (name, value) in instance.params.iter_mut() {
            let (Some((_, layout)), Answer::Floats(v)) = (instance.shader.param(name), value)
            else {
                continue;
            };
            let to_current = |t: &mut [f32]| {
                let (x, y, z) = (t[0], t[1], t[2]);
                let r = match layout.base {
                    chiaro_bytecode::Base::Point => {
                        m.transform_point(chiaro_math::Point3::new(x, y, z))
                    }
                    chiaro_bytecode::Base::Vector => {
                        let q = m.transform_vector(chiaro_math::Vector3::new(x, y, z));
                        chiaro_math::Point3::new(q.x, q.y, q.z)
                    }
                    chiaro_bytecode::Base::Normal => {
                        let q = normals.transform_vector(chiaro_math::Vector3::new(x, y, z));
                        chiaro_math::Point3::new(q.x, q.y, q.z)
                    }
                    _ => return,
                };
                t.copy_from_slice(&[r.x, r.y, r.z]);
            };
            if layout.base.is_geometric() {
                v.chunks_exact_mut(3).for_each(to_current);
            }
        }
        instance
    }

    /// Renders the frame the world just closed.
    fn world_end(&mut self, ctx: &mut Ctx<'_>) {
        let options = self.options.clone();
        let mut stats = crate::stats::FrameStats::default();
        let [x0, y0, x1, y1] = options.camera.crop_pixels();
        // The film takes the rendered pixels over rather than being made empty first: an
        // HD frame's colours alone are 44 MB.
        let rendered = self.render_world(ctx, &options, &mut stats);
        let mut film = match rendered {
            Some(pixels) => Film {
                pixels: pixels.rgba,
                extra: pixels.extra,
                depth: pixels.depth,
                deep: pixels.deep,
                channels: pixels.channels,
                ..Film::empty(0, 0)
            },
            None => Film::empty(x1 - x0, y1 - y0),
        };
        (film.width, film.height, film.origin) = (x1 - x0, y1 - y0, (x0, y0));
        let start = std::time::Instant::now();
        if let Some(imager) = &options.imager {
            let mut services =
                FrameServices::new(&options, self.camera.as_ref(), &self.state, &self.textures);
            film.run_imager(imager, &mut services, &mut self.report);
            flush(&services.printed);
        }
        film.expose(&options.exposure);
        // Baked maps are data (positions, normals): written as baked, not exposed.
        let baked = std::mem::take(&mut self.baked);
        for d in options.outputs() {
            let film = baked
                .iter()
                .find(|(b, _)| b.name == d.name)
                .map_or(&film, |(_, f)| f);
            let d = match self.frame {
                Some(n) if d.name.contains('#') => Display {
                    name: d.name.replace('#', &format!("{n:04}")),
                    ..d
                },
                _ => d,
            };
            let quantize = (&options.color, &options.depth);
            let views = self.camera.as_ref().map(Camera::shadow_views);
            match display::write(&d, film, quantize, &self.output_dir, views.as_ref()) {
                Ok(written) => {
                    for w in written {
                        for note in w.notes {
                            ctx.warning("REN0020", note);
                        }
                        self.written.push(w.path);
                    }
                }
                Err(e) => ctx.error("REN0021", e),
            }
        }
        for problem in self.textures.baked.write_all() {
            ctx.error("REN0111", problem);
        }
        for problem in self.textures.clouds.baking.write_all() {
            ctx.error("REN0114", problem);
        }
        stats.film = start.elapsed();
        stats.tiles = self.textures.tile_stats();
        if options.statistics || self.statistics_forced {
            for line in stats.lines(self.frame) {
                eprintln!("{line}");
            }
        }
        self.state.world_end();
        self.objects.world_end();
        self.camera = None;
        // The world's textures (its imager's too) are let go: the next world reads them
        // again, as a pass between may have remade them.
        self.textures.forget();
    }

    fn display(&mut self, name: &str, driver: &str, mode: &str, params: &ParamList) {
        let (add, name) = match name.strip_prefix('+') {
            Some(rest) => (true, rest),
            None => (false, name),
        };
        if !add {
            self.options.displays.clear();
        }
        self.options.displays.push(Display {
            name: name.to_owned(),
            driver: driver.to_owned(),
            mode: mode.to_owned(),
            sample_type: params.string("type").map(str::to_owned),
            quantize: params.floats("quantize").filter(|q| q.len() == 4).map(|q| {
                crate::options::Quantize {
                    one: q[1] as i32,
                    min: q[2] as i32,
                    max: q[3] as i32,
                    dither: params
                        .floats("dither")
                        .and_then(|d| d.first().copied())
                        .unwrap_or(0.0),
                }
            }),
        });
    }
}

pub(crate) fn float(v: &ValueRef<'_>) -> f32 {
    match v {
        ValueRef::Float(f) => *f,
        ValueRef::Int(i) => *i as f32,
        _ => 0.0,
    }
}

pub(crate) fn int(v: &ValueRef<'_>) -> i32 {
    match v {
        ValueRef::Int(i) => *i,
        ValueRef::Float(f) => *f as i32,
        _ => 0,
    }
}

pub(crate) fn text<'a>(v: &ValueRef<'a>) -> &'a str {
    match v {
        ValueRef::Str(s) => s,
        _ => "",
    }
}

/// Requests read and checked but not rendered yet: each is reported the first time.
const NOT_RENDERED: &[Request] = &[
    Request::DepthOfField,
    Request::Shutter,
    Request::MotionBegin,
    Request::GeometricApproximation,
    Request::Detail,
    Request::DetailRange,
    Request::RelativeDetail,
    Request::ColorSamples,
];

/// The most samples one pixel's filter may weigh (samples per pixel times the pixels the
/// filter reaches): the filter's table of weights (for each of the jitter patterns) and
/// each bucket's samples grow with it, so `PixelSamples 1000 1000` or a filter hundreds of
/// pixels wide is cut down to this, with a warning, rather than exhausting memory.
const MOST_FILTERED: usize = 1 << 16;

/// The most pixels an image may have: its pixels are held as floats until the frame is
/// written (16 bytes each for colour and alpha), 2 GB at this size.
const MOST_PIXELS: u64 = 1 << 27;

/// How many samples a pixel's filter weighs.
fn filtered(samples: (usize, usize), filter: &crate::filter::Filter) -> usize {
    let (rx, ry) = filter.reach();
    samples.0 * samples.1 * (2 * rx + 1) * (2 * ry + 1)
}

impl CallSink for Renderer {
    /// The raster area a procedural's bound covers, as the planner finds a piece's
    /// (`plan::screen`); where the camera sees none of it, 0 if rays may still meet what
    /// it makes (`Attribute "visibility"` `"trace"` or `"transmission"`), else `None`: it
    /// is never expanded.
    fn procedural_detail(&mut self, bound: &[f32]) -> Option<f32> {
        let Some(camera) = &self.camera else {
            return Some(f32::INFINITY);
        };
        let Ok(bound) = <&[f32; 6]>::try_from(bound) else {
            return Some(f32::INFINITY);
        };
        let m = self.state.object_to_camera();
        let b = Bounds3::from_rib(bound)
            .corners()
            .iter()
            .fold(Bounds3::EMPTY, |b, c| b.union_point(m.transform_point(*c)));
        let margin = (
            self.options.filter.xwidth * 0.5,
            self.options.filter.ywidth * 0.5,
        );
        let seen = match crate::plan::screen(camera, &b, margin) {
            Screen::Hidden => None,
            // Reaching the eye plane: as large as the image.
            Screen::Eye => Some((camera.xres * camera.yres) as f32),
            Screen::Seen([x0, y0, x1, y1]) => Some((x1 - x0) * (y1 - y0)),
        };
        let rays = &self.state.attributes.rays;
        seen.or((rays.trace || rays.transmission).then_some(0.0))
    }

    fn procedure_rib(&mut self, ctx: &mut Ctx<'_>, call: CallRef<'_>) -> Option<Vec<u8>> {
        self.procedure(ctx, call)
    }

    fn call(&mut self, ctx: &mut Ctx<'_>, call: CallRef<'_>) {
        let a = call.args;
        match call.request {
            // Run when the reader asks for its RIB next (`procedure_rib`).
            Request::Procedure => {}
            Request::Format => {
                let (x, y) = (int(&a[0]), int(&a[1]));
                if x > 0 && y > 0 && x as u64 * y as u64 > MOST_PIXELS {
                    ctx.error(
                        "REN0037",
                        format!(
                            "a {x} × {y} image is more than the {MOST_PIXELS} pixels the renderer takes: the format stays {} × {}",
                            self.options.camera.xres, self.options.camera.yres
                        ),
                    );
                } else if x > 0 && y > 0 {
                    self.options.camera.xres = x as usize;
                    self.options.camera.yres = y as usize;
                }
                let aspect = float(&a[2]);
                if aspect > 0.0 {
                    self.options.camera.pixel_aspect = aspect;
                }
            }
            Request::Exposure => {
                self.options.exposure.gain = float(&a[0]);
                self.options.exposure.gamma = float(&a[1]);
            }
            Request::Quantize => {
                let mut q = crate::options::Quantize {
                    one: int(&a[1]),
                    min: int(&a[2]),
                    max: int(&a[3]),
                    dither: float(&a[4]),
                };
                if q.min > q.max {
                    ctx.warning(
                        "REN0013",
                        format!(
                            "Quantize's min {} is above its max {}: they are taken the other way round",
                            q.min, q.max
                        ),
                    );
                    (q.min, q.max) = (q.max, q.min);
                }
                match text(&a[0]) {
                    "rgba" => self.options.color = q,
                    "z" => self.options.depth = q,
                    other => ctx.warning(
                        "REN0013",
                        format!("Quantize \"{other}\" is not a kind of output (\"rgba\" or \"z\")"),
                    ),
                }
            }
            Request::Display => self.display(text(&a[0]), text(&a[1]), text(&a[2]), call.params),
            Request::Imager => {
                self.options.imager = match text(&a[0]) {
                    "" | "null" => None,
                    name => self.imager(ctx, name, call.params),
                }
            }
            Request::FrameBegin => {
                self.outer = Some(Box::new(Outer {
                    options: self.options.clone(),
                    state: self.state.clone(),
                    shader_path: self.library.path(),
                }));
                self.frame = Some(int(&a[0]));
            }
            Request::FrameEnd => {
                if let Some(outer) = self.outer.take() {
                    self.options = outer.options;
                    self.state = outer.state;
                    self.library.restore_path(outer.shader_path);
                }
                self.objects.frame_end();
                self.frame = None;
            }
            Request::WorldBegin => {
                self.state.world_begin();
                self.solids = Default::default();
                self.textures.hold_within(self.options.texture_memory);
                let camera_from_world = self
                    .state
                    .camera_from_world
                    .unwrap_or(chiaro_math::Matrix4::IDENTITY);
                self.camera = Some(self.options.camera.camera(camera_from_world));
            }
            Request::WorldEnd => self.world_end(ctx),
            Request::CropWindow => {
                self.options.camera.crop = [0, 1, 2, 3].map(|i| float(&a[i]));
            }
            Request::ClippingPlane => {
                let m = self.state.object_to_camera();
                let f = |i: usize| float(&a[i]);
                let at = m.transform_point(chiaro_math::Point3::new(f(0), f(1), f(2)));
                let normals = m
                    .inverse()
                    .unwrap_or(chiaro_math::Matrix4::IDENTITY)
                    .transpose();
                let n = normals.transform_vector(chiaro_math::Vector3::new(f(3), f(4), f(5)));
                self.options.camera.clipping_planes.push((at, n));
            }
            Request::Hider => self.hider(ctx, text(&a[0]), call.params),
            Request::MakeTexture => {
                let args = [0, 1, 2, 3, 4].map(|i| text(&a[i]));
                let made = crate::textures::Made::Texture([args[2], args[3]]);
                let (names, filter) = ((&[args[0]][..], args[1]), args[4]);
                let widths = [float(&a[5]), float(&a[6])];
                self.textures.make(
                    ctx,
                    made,
                    names,
                    (filter, widths),
                    call.params,
                    &self.options.texture_path,
                );
            }
            Request::MakeShadow => {
                let names = (&[text(&a[0])][..], text(&a[1]));
                self.textures.make(
                    ctx,
                    crate::textures::Made::Shadow,
                    names,
                    ("box", [1.0; 2]),
                    call.params,
                    &self.options.texture_path,
                );
            }
            Request::MakeLatLongEnvironment => {
                let (names, filter) = ((&[text(&a[0])][..], text(&a[1])), text(&a[2]));
                let widths = [float(&a[3]), float(&a[4])];
                self.textures.make(
                    ctx,
                    crate::textures::Made::LatLong,
                    names,
                    (filter, widths),
                    call.params,
                    &self.options.texture_path,
                );
            }
            Request::MakeCubeFaceEnvironment => {
                let faces = [0, 1, 2, 3, 4, 5].map(|i| text(&a[i]));
                let made = crate::textures::Made::Cube(float(&a[7]));
                self.textures.make(
                    ctx,
                    made,
                    (&faces, text(&a[6])),
                    (text(&a[8]), [float(&a[9]), float(&a[10])]),
                    call.params,
                    &self.options.texture_path,
                );
            }
            Request::MakeBump if self.unrendered.insert(Request::MakeBump) => ctx.warning(
                "REN0101",
                "`MakeBump` is obsolete (RI spec 3.2 keeps it for old files; bump maps are read as textures with `texture()` and displaced in the shader): it makes nothing",
            ),
            r if NOT_RENDERED.contains(&r) && self.unrendered.insert(r) => ctx.warning(
                "REN0101",
                format!("`{}` is not rendered yet: it is ignored", r.name()),
            ),
            Request::Option if text(&a[0]) == "searchpath" => {
                if let Some(path) = call.params.string("shader") {
                    let parts: Vec<String> = path.split(':').map(str::to_owned).collect();
                    self.library.set_path(&parts);
                }
                if let Some(path) = call.params.string("texture") {
                    let old = std::mem::take(&mut self.options.texture_path);
                    self.options.texture_path = path
                        .split(':')
                        .flat_map(|p| match p {
                            "&" => old.clone(),
                            p => vec![p.to_owned()],
                        })
                        .collect();
                }
            }
            _ if self.misplaced_in_object(ctx, call.request) => {}
            Request::ObjectBegin => self.object_begin(&a[0]),
            Request::ObjectEnd => self.object_end(),
            Request::ObjectInstance => self.object_instance(ctx, &a[0]),
            _ if self.graphics_state(ctx, call) => {}
            Request::PixelSamples => {
                let asked = (float(&a[0]).round().max(1.0), float(&a[1]).round().max(1.0));
                let mut samples = (asked.0.min(256.0) as usize, asked.1.min(256.0) as usize);
                while filtered(samples, &self.options.filter) > MOST_FILTERED && samples != (1, 1) {
                    samples = ((samples.0 / 2).max(1), (samples.1 / 2).max(1));
                }
                if (samples.0 as f32, samples.1 as f32) != asked {
                    ctx.warning(
                        "REN0036",
                        format!(
                            "`PixelSamples {} {}` is more than the filter can weigh (at most {MOST_FILTERED} samples within a pixel's filter): {} × {} are taken",
                            asked.0, asked.1, samples.0, samples.1
                        ),
                    );
                }
                self.options.pixel_samples = samples;
            }
            Request::PixelFilter => match crate::filter::FilterKind::from_name(text(&a[0])) {
                Some(kind) => {
                    let asked = (float(&a[1]).max(1e-3), float(&a[2]).max(1e-3));
                    let mut filter = crate::filter::Filter {
                        kind,
                        xwidth: asked.0.min(256.0),
                        ywidth: asked.1.min(256.0),
                    };
                    while filtered(self.options.pixel_samples, &filter) > MOST_FILTERED {
                        filter.xwidth *= 0.5;
                        filter.ywidth *= 0.5;
                    }
                    if (filter.xwidth, filter.ywidth) != asked {
                        ctx.warning(
                            "REN0036",
                            format!(
                                "a {} × {} pixel filter is wider than the renderer can weigh (at most {MOST_FILTERED} samples within a pixel's filter): {} × {} is used",
                                asked.0, asked.1, filter.xwidth, filter.ywidth
                            ),
                        );
                    }
                    self.options.filter = filter;
                }
                None => ctx.warning(
                    "REN0014",
                    format!(
                        "the pixel filter \"{}\" is unknown: the gaussian is used",
                        text(&a[0])
                    ),
                ),
            },
            Request::Option if text(&a[0]) == "statistics" => {
                if let Some(p) = call.params.get("endofframe") {
                    self.options.statistics = match p.value.as_ref() {
                        ValueRef::Ints(v) => v.first().is_some_and(|x| *x != 0),
                        ValueRef::Int(v) => v != 0,
                        ValueRef::Floats(v) => v.first().is_some_and(|x| *x != 0.0),
                        _ => self.options.statistics,
                    };
                }
            }
            Request::Option if text(&a[0]) == "limits" => {
                if let Some(p) = call.params.get("bucketsize") {
                    if let ValueRef::Ints(v) = p.value.as_ref() {
                        if let Some(size) = v.first().filter(|s| **s >= 1) {
                            self.options.bucket_size = *size as usize;
                        }
                    }
                }
                if let Some(p) = call.params.get("gridsize") {
                    let size = match p.value.as_ref() {
                        ValueRef::Ints(v) if !v.is_empty() => v[0] as usize,
                        ValueRef::Int(v) => v as usize,
                        ValueRef::Floats(v) if !v.is_empty() => v[0] as usize,
                        _ => 0,
                    };
                    if size >= 4 {
                        self.options.grid_size = size;
                    }
                }
                if let Some(p) = call.params.get("eyesplits") {
                    self.eye_splits(ctx, p.value.as_ref());
                }
                if let Some(p) = call.params.get("deepshadowerror") {
                    match p.value.as_ref() {
                        ValueRef::Floats(v) if v.first().is_some_and(|e| *e >= 0.0) => {
                            self.options.deep_shadow_error = v[0];
                        }
                        _ => ctx.warning(
                            "REN0073",
                            "`Option \"limits\" \"deepshadowerror\"` takes one float of at least 0: it is passed over",
                        ),
                    }
                }
                if let Some(p) = call.params.get("texturememory") {
                    match p.value.as_ref() {
                        ValueRef::Ints(v) if v.first().is_some_and(|kb| *kb > 0) => {
                            self.options.texture_memory = v[0] as usize * 1024;
                        }
                        ValueRef::Floats(v) if v.first().is_some_and(|kb| *kb > 0.0) => {
                            self.options.texture_memory = (v[0] * 1024.0) as usize;
                        }
                        _ => ctx.warning(
                            "REN0073",
                            "`Option \"limits\" \"texturememory\"` takes one number of KB above 0: it is passed over",
                        ),
                    }
                }
                const HEEDED: [&str; 5] = ["bucketsize", "gridsize", "eyesplits", "deepshadowerror", "texturememory"];
                for p in call.params.iter() {
                    if !HEEDED.contains(&p.name.as_str()) && self.unheeded.insert(format!("limits:{}", p.name)) {
                        ctx.warning(
                            "REN0061",
                            format!("`Option \"limits\" \"{}\"` is not used by Chiaro yet", p.name),
                        );
                    }
                }
            }
            Request::Option if text(&a[0]) == "shadow" => {
                for (name, value) in shader_params(call.params) {
                    match (name.as_str(), value) {
                        ("bias", Answer::Floats(v)) if !v.is_empty() => {
                            self.options.shadow_bias = Some(v[0]);
                        }
                        _ => {
                            if self.unheeded.insert(format!("shadow:{name}")) {
                                ctx.warning(
                                    "REN0061",
                                    format!(
                                        "`Option \"shadow\" \"{name}\"` is not used by Chiaro yet"
                                    ),
                                );
                            }
                        }
                    }
                }
            }
            Request::Option if matches!(text(&a[0]), "trace" | "render") => {
                for (name, value) in shader_params(call.params) {
                    match crate::visibility::max_depth(text(&a[0]), &name, &value) {
                        Some(depth) => self.options.max_ray_depth = depth,
                        None => {
                            let key = format!("{}:{name}", text(&a[0]));
                            if self.unheeded.insert(key) {
                                ctx.warning(
                                    "REN0061",
                                    format!(
                                        "`Option \"{}\" \"{name}\"` is not used by Chiaro yet",
                                        text(&a[0])
                                    ),
                                );
                            }
                        }
                    }
                }
            }
            r if matches!(r.scope(), Scope::Geometry | Scope::GeometryStatic) => {
                self.draw(ctx, call)
            }
            _ => {}
        }
    }
}
