//! The graphics-state requests (RI spec §4.2-4.3): camera options, transformations,
//! coordinate systems and attributes, and the shaders bound to them.

use std::sync::Arc;

use crate::visibility::{membership, Heeded};
use chiaro_bytecode::ShaderType;
use chiaro_geom::{Basis, TrimCurve, TrimLoops};
use chiaro_math::Matrix4;
use chiaro_ri::{CallRef, Ctx, Request, ValueRef};
use chiaro_vm::Answer;

use crate::camera::Projection;
use crate::scene::{float, int, shader_params, text, Renderer};
use crate::state::{Interpolation, Sides};

impl Renderer {
    /// `RiTransformPoints`: points from one space to another as the graphics state places
    /// them now (`"object"` the current transformation's, the camera's spaces, named
    /// coordinate systems); false where a space is unknown (the camera's before
    /// `WorldBegin`).
    pub fn transform_points(&self, from: &str, to: &str, points: &mut [[f32; 3]]) -> bool {
        let to_camera = |name: &str| match name {
            "object" | "shader" => Some(self.state.object_to_camera()),
            _ => self
                .camera
                .as_ref()
                .and_then(|c| c.space_to_camera(name))
                .or_else(|| self.state.named_to_camera(name)),
        };
        let (Some(a), Some(b)) = (to_camera(from), to_camera(to)) else {
            return false;
        };
        let Some(back) = b.inverse() else {
            return false;
        };
        let m = a * back;
        for p in points {
            let q = m.transform_point(chiaro_math::Point3::new(p[0], p[1], p[2]));
            *p = [q.x, q.y, q.z];
        }
        true
    }
}

/// A matrix argument: 16 numbers in RIB order.
fn matrix(v: &ValueRef<'_>) -> Option<Matrix4> {
    match v {
        ValueRef::Floats(f) if f.len() == 16 => {
            let m: [f32; 16] = std::array::from_fn(|i| f[i]);
            Some(Matrix4::from_rib(&m))
        }
        _ => None,
    }
}

fn triple(v: &ValueRef<'_>) -> Option<[f32; 3]> {
    match v {
        ValueRef::Floats(f) if f.len() == 3 => Some([f[0], f[1], f[2]]),
        _ => None,
    }
}

/// A light or object handle: a number or a string.
pub(crate) fn handle(v: &ValueRef<'_>) -> String {
    match v {
        ValueRef::Int(i) => i.to_string(),
        ValueRef::Float(f) => f.to_string(),
        ValueRef::Str(s) => (*s).to_owned(),
        _ => String::new(),
    }
}

/// The loops of a `TrimCurve`'s arguments (`ncurves order knot min max n u v w`), or why
/// they make none.
fn trim_loops(a: &[ValueRef<'_>]) -> Result<TrimLoops, String> {
    let ints = |v: &ValueRef<'_>| match v {
        ValueRef::Ints(v) if v.iter().all(|n| *n >= 0) => {
            Ok(v.iter().map(|n| *n as usize).collect::<Vec<_>>())
        }
        _ => Err("its counts are not 0 or more".to_owned()),
    };
    let floats = |v: &ValueRef<'_>| match v {
        ValueRef::Floats(v) => v.to_vec(),
        ValueRef::Float(f) => vec![*f],
        _ => Vec::new(),
    };
    let (ncurves, order, n) = (ints(&a[0])?, ints(&a[1])?, ints(&a[5])?);
    let (knots, min, max) = (floats(&a[2]), floats(&a[3]), floats(&a[4]));
    let (u, v, w) = (floats(&a[6]), floats(&a[7]), floats(&a[8]));
    let curves = ncurves.iter().sum::<usize>();
    if [order.len(), n.len(), min.len(), max.len()]
        .iter()
        .any(|l| *l != curves)
    {
        return Err(format!("its loops hold {curves} curves, but not an order, a count of points, a min and a max for each"));
    }
    let points: usize = n.iter().sum();
    if [u.len(), v.len(), w.len()].iter().any(|l| *l != points) {
        return Err(format!(
            "its curves need {points} values in each of u, v and w"
        ));
    }
    if knots.len() != points + order.iter().sum::<usize>() {
        return Err(format!(
            "its curves need {} knots, not {}",
            points + order.iter().sum::<usize>(),
            knots.len()
        ));
    }
    let homogeneous: Vec<[f32; 3]> = (0..points).map(|k| [u[k], v[k], w[k]]).collect();
    let (mut at, mut knot) = (0, 0);
    let mut curve = 0;
    let mut loops = Vec::with_capacity(ncurves.len());
    for count in ncurves {
        let mut this = Vec::with_capacity(count);
        for _ in 0..count {
            let (k, m) = (order[curve], n[curve]);
            this.push(TrimCurve {
                order: k,
                knots: &knots[knot..knot + m + k],
                range: [min[curve], max[curve]],
                points: &homogeneous[at..at + m],
            });
            (at, knot, curve) = (at + m, knot + m + k, curve + 1);
        }
        loops.push(this);
    }
    TrimLoops::new(&loops)
}

/// One basis of a `Basis` request; an unknown name, or a step under 1, is reported and
/// replaced by bezier's (RI spec §4.2).
fn cubic_basis(ctx: &mut Ctx<'_>, basis: &ValueRef<'_>, step: i32) -> Basis {
    let found = match basis {
        ValueRef::Str(name) => Basis::named(name).or_else(|| {
            ctx.warning(
                "REN0035",
                format!("unknown basis \"{name}\" (expected \"bezier\", \"b-spline\", \"catmull-rom\", \"hermite\", \"power\" or 16 numbers): bezier is used"),
            );
            None
        }),
        ValueRef::Floats(m) => <&[f32; 16]>::try_from(*m)
            .ok()
            .map(|m| Basis::from_rib(m, 0)),
        _ => None,
    };
    let basis = found.unwrap_or(Basis::BEZIER);
    match usize::try_from(step) {
        Ok(step) if step >= 1 => Basis { step, ..basis },
        _ => {
            ctx.warning(
                "REN0035",
                format!(
                    "a basis step must be at least 1, not {step}: {} is used",
                    basis.step.max(1)
                ),
            );
            Basis {
                step: basis.step.max(1),
                ..basis
            }
        }
    }
}

impl Renderer {
    /// Handles a graphics-state request; false for one it does not concern.
    pub(crate) fn graphics_state(&mut self, ctx: &mut Ctx<'_>, call: CallRef<'_>) -> bool {
        let a = call.args;
        let cam = &mut self.options.camera;
        match call.request {
            Request::Projection => match text(&a[0]) {
                "perspective" => {
                    let fov = match call.params.get("fov").map(|p| p.value.as_ref()) {
                        Some(ValueRef::Floats(f)) if !f.is_empty() => f[0],
                        Some(ValueRef::Float(f)) => f,
                        _ => 90.0,
                    };
                    cam.projection = Projection::Perspective { fov };
                }
                "orthographic" => cam.projection = Projection::Orthographic,
                other => ctx.warning(
                    "REN0030",
                    format!("the projection \"{other}\" is not supported: orthographic is used"),
                ),
            },
            Request::ScreenWindow => {
                cam.screen_window = Some([float(&a[0]), float(&a[1]), float(&a[2]), float(&a[3])])
            }
            Request::FrameAspectRatio => cam.frame_aspect = Some(float(&a[0])),
            Request::Clipping => {
                cam.near = float(&a[0]);
                cam.far = float(&a[1]);
            }
            Request::Identity => self.state.transform = Matrix4::IDENTITY,
            Request::Transform => match matrix(&a[0]) {
                Some(m) => self.state.transform = m,
                None => return false,
            },
            Request::ConcatTransform => match matrix(&a[0]) {
                Some(m) => self.state.concat(m),
                None => return false,
            },
            Request::Translate => self.state.concat(Matrix4::translate(
                float(&a[0]).into(),
                float(&a[1]).into(),
                float(&a[2]).into(),
            )),
            Request::Rotate => self.state.concat(Matrix4::rotate(
                float(&a[0]).into(),
                float(&a[1]).into(),
                float(&a[2]).into(),
                float(&a[3]).into(),
            )),
            Request::Scale => self.state.concat(Matrix4::scale(
                float(&a[0]).into(),
                float(&a[1]).into(),
                float(&a[2]).into(),
            )),
            Request::Perspective => self.state.concat(Matrix4::perspective(float(&a[0]).into())),
            Request::SolidBegin => self.solid_begin(ctx, text(&a[0])),
            Request::SolidEnd => {
                self.solids.end();
                self.state.pop();
            }
            Request::TransformBegin => self.state.push(true),
            Request::AttributeBegin => self.state.push(false),
            Request::TransformEnd | Request::AttributeEnd => {
                self.state.pop();
            }
            Request::CoordinateSystem | Request::ScopedCoordinateSystem => {
                self.state.name_space(text(&a[0]))
            }
            Request::CoordSysTransform => {
                let name = text(&a[0]);
                let known = match name {
                    "world" => {
                        self.state.transform = Matrix4::IDENTITY;
                        true
                    }
                    _ => self.state.use_space(name),
                };
                if !known {
                    ctx.error(
                        "REN0031",
                        format!("no coordinate system is named \"{name}\""),
                    );
                }
            }
            Request::Color => match triple(&a[0]) {
                Some(c) => self.state.attributes.color = c,
                None => return false,
            },
            Request::Opacity => match triple(&a[0]) {
                Some(c) => self.state.attributes.opacity = c,
                None => return false,
            },
            Request::TextureCoordinates => {
                self.state.attributes.texture_coordinates = std::array::from_fn(|i| float(&a[i]))
            }
            Request::ShadingRate => self.state.attributes.shading_rate = float(&a[0]).max(1e-4),
            Request::ShadingInterpolation => {
                self.state.attributes.interpolation = match text(&a[0]) {
                    "constant" => Interpolation::Constant,
                    _ => Interpolation::Smooth,
                }
            }
            Request::Sides => {
                self.state.attributes.sides = if int(&a[0]) == 1 {
                    Sides::One
                } else {
                    Sides::Two
                }
            }
            Request::Orientation => {
                // "outside"/"lh" follow the coordinate system, "inside"/"rh" oppose it
                // (RI spec §4.2); the handedness itself is taken into account when
                // geometry is diced.
                self.state.attributes.inside = matches!(text(&a[0]), "inside" | "rh");
            }
            Request::ReverseOrientation => {
                self.state.attributes.inside = !self.state.attributes.inside
            }
            Request::Matte => self.state.attributes.matte = int(&a[0]) != 0,
            Request::Basis => {
                self.state.attributes.basis = [(&a[0], &a[1]), (&a[2], &a[3])]
                    .map(|(basis, step)| cubic_basis(ctx, basis, int(step)));
            }
            Request::TrimCurve => match trim_loops(a) {
                Ok(loops) => self.state.attributes.trim_loops = Some(Arc::new(loops)),
                Err(why) => {
                    ctx.warning(
                        "REN0038",
                        format!("`TrimCurve`: {why}; the NURBS patches after it are not trimmed"),
                    );
                    self.state.attributes.trim_loops = None;
                }
            },
            Request::Attribute => self.attribute(ctx, text(&a[0]), call),
            Request::Surface
            | Request::Displacement
            | Request::Deformation
            | Request::Atmosphere
            | Request::Interior
            | Request::Exterior => self.bind_shader(ctx, call),
            Request::LightSource | Request::AreaLightSource => {
                let name = text(&a[0]);
                let found = self.shader_of(ctx, name, ShaderType::Light, |_| {
                    ("REN0032", format!("`{name}` is not a light shader"))
                });
                if let Some(shader) = found {
                    let request = call.request.name();
                    let instance = self.bind(ctx, request, name, shader, call.params);
                    let samples = (call.request == Request::AreaLightSource)
                        .then(|| self.state.area_samples());
                    self.state.add_light(instance, handle(&a[1]), samples);
                }
            }
            Request::Illuminate => {
                let h = handle(&a[0]);
                if !self.state.illuminate(&h, int(&a[1]) != 0) {
                    ctx.error("REN0033", format!("no light source has the handle {h}"));
                }
            }
            _ => return false,
        }
        true
    }

    /// `Surface`, `Displacement`, `Atmosphere`, `Interior`, `Exterior` name, with a shader
    /// of the matching type ("null" or "" clears it, and so does a shader that cannot be
    /// found or is of another type, once reported).
    fn bind_shader(&mut self, ctx: &mut Ctx<'_>, call: CallRef<'_>) {
        let name = text(&call.args[0]);
        let (wanted, request) = match call.request {
            Request::Surface => (ShaderType::Surface, "Surface"),
            Request::Displacement => (ShaderType::Displacement, "Displacement"),
            Request::Deformation => (ShaderType::Transformation, "Deformation"),
            Request::Atmosphere => (ShaderType::Volume, "Atmosphere"),
            Request::Interior => (ShaderType::Volume, "Interior"),
            _ => (ShaderType::Volume, "Exterior"),
        };
        // A shader not found is reported where it was looked for; the object goes on
        // without it (a surface then renders with `defaultsurface`).
        let instance = match name {
            "" | "null" => None,
            _ => self
                .shader_of(ctx, name, wanted, |kind| {
                    let want = format!("{wanted:?}").to_lowercase();
                    (
                        "REN0034",
                        format!("{request} \"{name}\" is a {kind} shader, not a {want}"),
                    )
                })
                .map(|s| self.bind(ctx, request, name, s, call.params)),
        };
        let a = &mut self.state.attributes;
        match call.request {
            Request::Surface => a.surface = instance,
            Request::Displacement => a.displacement = instance,
            Request::Deformation => a.deformation = instance,
            Request::Atmosphere => a.atmosphere = instance,
            Request::Interior => a.interior = instance,
            _ => a.exterior = instance,
        }
    }

    /// `Attribute "category" ...`: the ones the renderer acts on, and every value kept for
    /// the shaders' `attribute("category:name", v)`.
    fn attribute(&mut self, ctx: &mut Ctx<'_>, category: &str, call: CallRef<'_>) {
        let a = &mut self.state.attributes;
        for (name, value) in shader_params(call.params) {
            let said = match a.rays.set(category, &name, &value) {
                Heeded::NotYet => Some("is read but not used yet: it asks for what Chiaro's rays do not do so far (motion, hit modes of cached or primitive hits)"),
                Heeded::AsOs => Some("asks shadows to take the opacity the surface's shader gives, which Chiaro does not run for shadows yet: they take its `Opacity`, as \"Os\" asks"),
                Heeded::Unknown => Some("is not an attribute of rays in PRMan's, AIR's, Pixie's or BMRT's words (or its value is not one it takes)"),
                Heeded::Used | Heeded::Elsewhere => None,
            };
            if let Some(said) = said {
                if self.unheeded.insert(format!("{category}:{name}")) {
                    ctx.warning(
                        "REN0060",
                        format!("`Attribute \"{category}\" \"{name}\"` {said}"),
                    );
                }
            }
            match (category, name.as_str(), &value) {
                ("displacementbound", "sphere", Answer::Floats(f)) if !f.is_empty() => {
                    a.displacement_bound.0 = f[0]
                }
                ("displacementbound", "coordinatesystem", Answer::Strings(s)) if !s.is_empty() => {
                    a.displacement_bound.1 = s[0].clone()
                }
                ("render", "truedisplacement", Answer::Floats(f)) if !f.is_empty() => {
                    a.true_displacement = Some(f[0] != 0.0)
                }
                ("cull", "hidden", Answer::Floats(f)) if !f.is_empty() => {
                    a.cull.hidden = f[0] != 0.0
                }
                ("cull", "backfacing", Answer::Floats(f)) if !f.is_empty() => {
                    a.cull.backfacing = f[0] != 0.0
                }
                ("dice", "rasterorient", Answer::Floats(f)) if !f.is_empty() => {
                    a.cull.raster_orient = f[0] != 0.0
                }
                ("identifier", "name", Answer::Strings(s)) if !s.is_empty() => {
                    a.name = Some(s[0].clone())
                }
                ("grouping", "membership", Answer::Strings(s)) if !s.is_empty() => {
                    a.groups = membership(&a.groups, &s[0])
                }
                ("trimcurve", "sense", Answer::Strings(s)) if !s.is_empty() => {
                    match s[0].as_str() {
                        "inside" => a.trim_cut_inside = true,
                        "outside" => a.trim_cut_inside = false,
                        other => ctx.warning(
                            "REN0038",
                            format!("`Attribute \"trimcurve\" \"sense\"` is \"inside\" or \"outside\", not \"{other}\": it is passed over"),
                        ),
                    }
                }
                _ => {}
            }
            a.user.insert(format!("{category}:{name}"), value);
        }
    }
}
