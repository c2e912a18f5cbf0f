//! Geometry requests: the primitives the hider draws so far (the quadrics, bilinear and
//! bicubic patches and patch meshes, NURBS patches (`nupatch.rs`), points (`points.rs`),
//! curves (`curves.rs`), subdivision meshes (`subdiv.rs`), blobbies (`blobby.rs`),
//! `Geometry "teapot"`, and polygons: convex ones as fans, concave ones and general
//! polygons with holes as triangles) with their primitive variables, queued with the
//! current attributes and transformation and shaded in parallel when the world ends, or
//! recorded into the object being defined (`objects.rs`); every other primitive is reported
//! where it is named.

use std::sync::Arc;

use chiaro_diag::Span;
use chiaro_geom::{
    is_convex, mesh_patches, teapot, triangulate, Basis, Bicubic, Interp, Kind, MeshAxis, Piece,
    PrimVar, Surface, Trim,
};
use chiaro_math::{Matrix4, Point3};
use chiaro_ri::{CallRef, Ctx, Request, StorageClass, Type, ValueRef};
use chiaro_vm::Instance;

use crate::blobby::blobby;
use crate::curves::curves;
use crate::nupatch::nu_patch;
use crate::objects::Part;
use crate::points::{points, Eye};
use crate::scene::{float, text, Renderer};
use crate::state::{Attributes, Light};
use crate::subdiv::subdivision_mesh;

fn point(v: &ValueRef<'_>) -> Point3 {
    match v {
        ValueRef::Floats(f) if f.len() == 3 => Point3::new(f[0], f[1], f[2]),
        _ => Point3::new(0.0, 0.0, 0.0),
    }
}

/// A request's primitive variables but its positions ("P", "Pw"): name, kind, floats per
/// value, class, values.
pub(crate) struct Var<'a> {
    pub name: &'a str,
    pub kind: Kind,
    pub comps: usize,
    pub class: StorageClass,
    pub values: Vec<f32>,
}

impl Var<'_> {
    /// The primitive variable of these `values`, blended by `interp`.
    pub fn prim(&self, interp: Interp, values: Vec<f32>) -> PrimVar {
        PrimVar {
            name: self.name.to_owned(),
            kind: self.kind,
            comps: self.comps,
            interp,
            values,
        }
    }
}

fn vars<'a>(call: &CallRef<'a>) -> Vec<Var<'a>> {
    call.params
        .iter()
        .filter(|p| p.name != "P" && p.name != "Pw")
        // The widths of points and curves are their shapes', not values to shade with.
        .filter(|p| {
            !matches!(call.request, Request::Points | Request::Curves)
                || (p.name != "width" && p.name != "constantwidth")
        })
        .filter_map(|p| {
            let kind = match p.decl.ty {
                Type::Float | Type::Integer => Kind::Float,
                Type::Color => Kind::Color,
                Type::Point => Kind::Point,
                Type::Vector => Kind::Vector,
                Type::Normal => Kind::Normal,
                _ => return None,
            };
            let values: Vec<f32> = match p.value.as_ref() {
                ValueRef::Floats(v) => v.to_vec(),
                ValueRef::Float(f) => vec![f],
                ValueRef::Ints(v) => v.iter().map(|x| *x as f32).collect(),
                ValueRef::Int(i) => vec![i as f32],
                _ => return None,
            };
            Some(Var {
                name: &p.name,
                kind,
                comps: p.decl.values_per_item(3).max(1),
                class: p.decl.class,
                values,
            })
        })
        .collect()
}

/// Where one face's variables are among the request's values, corners in the order
/// `(0, 0), (1, 0), (0, 1), (1, 1)` of the face's patch.
pub(crate) struct Face {
    /// Its number, for uniform values.
    pub number: usize,
    /// Varying values (and vertex values but on bicubic patches).
    pub corners: [usize; 4],
    /// Facevarying values.
    pub positions: [usize; 4],
    /// A bicubic (or rational) patch's 16 vertex values and how they blend.
    pub cubic: Option<([usize; 16], Interp)>,
}

impl Face {
    /// A face whose facevarying values are where its varying ones are, as on patches.
    pub fn patch(number: usize, corners: [usize; 4]) -> Face {
        Face {
            number,
            corners,
            positions: corners,
            cubic: None,
        }
    }
}

/// The variables of one face.
pub(crate) fn face_vars(vars: &[Var<'_>], face: &Face) -> Vec<PrimVar> {
    vars.iter()
        .filter_map(|v| {
            let c = v.comps;
            let pick = |i: usize| v.values.get(i * c..(i + 1) * c);
            let gather = |at: &[usize]| -> Option<Vec<f32>> {
                let mut out = Vec::with_capacity(at.len() * c);
                for q in at {
                    out.extend_from_slice(pick(*q)?);
                }
                Some(out)
            };
            let (interp, values) = match (v.class, &face.cubic) {
                (StorageClass::Constant, _) => (Interp::Constant, pick(0)?.to_vec()),
                (StorageClass::Uniform, _) => (Interp::Constant, pick(face.number)?.to_vec()),
                (StorageClass::FaceVarying | StorageClass::FaceVertex, _) => {
                    (Interp::Corners, gather(&face.positions)?)
                }
                (StorageClass::Vertex, Some((controls, interp))) => {
                    (interp.clone(), gather(controls)?)
                }
                _ => (Interp::Corners, gather(&face.corners)?),
            };
            Some(v.prim(interp, values))
        })
        .collect()
}

/// A polygon's loops (the outer first) as bilinear patches. `verts` are the vertices of
/// its loops one after another (indices into "P"), `loops` how many each loop has, `face`
/// the polygon's number and `first` the index of its first vertex among all the request's
/// face-vertices (for facevarying values). A convex polygon without holes, as most are,
/// needs no triangulation: a quadrilateral is one patch, a polygon of more sides a fan of
/// triangles. A triangle is a patch whose last two corners meet, so its normal
/// `dPdu × dPdv` turns as its corners do.
fn polygon(
    p: &[f32],
    (verts, loops): (&[i32], &[i32]),
    (face, first): (usize, usize),
    vars: &[Var<'_>],
    out: &mut Pieces,
) {
    let vert = |k: usize| verts[k] as usize;
    let at = |k: usize| Point3::new(p[3 * vert(k)], p[3 * vert(k) + 1], p[3 * vert(k) + 2]);
    let mut add = |k: [usize; 4]| {
        let face = Face {
            number: face,
            corners: k.map(vert),
            positions: k.map(|i| first + i),
            cubic: None,
        };
        out.add(
            Surface::Bilinear { corners: k.map(at) },
            face_vars(vars, &face),
            WHOLE,
        );
    };
    if loops.len() == 1 && verts.len() == 3 {
        add([0, 1, 2, 2]);
        return;
    }
    let points: Vec<Point3> = (0..verts.len()).map(at).collect();
    if loops.len() == 1 && is_convex(&points) {
        match verts.len() {
            0..=2 => {}
            4 => add([0, 1, 3, 2]),
            n => {
                for k in 1..n - 1 {
                    add([0, k, k + 1, k + 1]);
                }
            }
        }
        return;
    }
    let loops: Vec<usize> = loops.iter().map(|n| *n as usize).collect();
    for [a, b, c] in triangulate(&points, &loops) {
        add([a, b, c, c]);
    }
}

/// The "P" of a request's parameter list.
pub(crate) fn positions<'a>(call: &CallRef<'a>) -> Result<&'a [f32], String> {
    match call.params.get("P").map(|p| p.value.as_ref()) {
        Some(ValueRef::Floats(v)) if v.len() % 3 == 0 && !v.is_empty() => Ok(v),
        _ => Err(format!("`{}` needs \"P\"", call.request.name())),
    }
}

/// The `N` points of a patch.
fn patch_points<const N: usize>(call: &CallRef<'_>) -> Result<[Point3; N], String> {
    match positions(call) {
        Ok(v) if v.len() == 3 * N => Ok(std::array::from_fn(|k| {
            Point3::new(v[3 * k], v[3 * k + 1], v[3 * k + 2])
        })),
        _ => Err(format!(
            "a {} `Patch` needs \"P\" with {N} points",
            text(&call.args[0])
        )),
    }
}

/// A request's array of integers, none negative (so each is an index as it is: a mesh's
/// millions of indices are not copied).
fn counts<'a>(v: &ValueRef<'a>, what: &str, request: Request) -> Result<&'a [i32], String> {
    match v {
        ValueRef::Ints(v) if v.iter().all(|n| *n >= 0) => Ok(v),
        ValueRef::Ints(_) => Err(format!("`{}` has a negative {what}", request.name())),
        _ => Err(format!("`{}` needs its {what}", request.name())),
    }
}

/// The polygons of `PointsPolygons` (one loop each) or `PointsGeneralPolygons`: a polygon
/// whose vertices are not all in "P" is left out, as the validator reports it.
fn points_polygons(
    p: &[f32],
    (nloops, nverts, verts): (Option<&[i32]>, &[i32], &[i32]),
    vars: &[Var<'_>],
    out: &mut Pieces,
) {
    let (mut loop_at, mut vert_at) = (0, 0);
    let faces = nloops.map_or(nverts.len(), <[i32]>::len);
    for number in 0..faces {
        // `PointsPolygons`: one loop a face.
        let n = nloops.map_or(1, |l| l[number] as usize);
        let Some(loops) = nverts.get(loop_at..loop_at + n) else {
            return;
        };
        let total = loops.iter().map(|n| *n as usize).sum::<usize>();
        let Some(face) = verts.get(vert_at..vert_at + total) else {
            return;
        };
        if face.iter().all(|i| 3 * (*i as usize) + 2 < p.len()) {
            polygon(p, (face, loops), (number, vert_at), vars, out);
        }
        loop_at += n;
        vert_at += total;
    }
}

/// How vertex values blend on a bicubic patch under the current bases.
fn cubic_interp([u, v]: &[Basis; 2]) -> Interp {
    Interp::Bicubic {
        ubasis: u.matrix,
        vbasis: v.matrix,
    }
}

/// A bicubic patch under the current u and v bases.
fn bicubic(points: [Point3; 16], [u, v]: &[Basis; 2]) -> Surface {
    Surface::Bicubic(Box::new(Bicubic {
        points,
        ubasis: u.matrix,
        vbasis: v.matrix,
    }))
}

/// The patches of `PatchMesh "bicubic"` under the current basis.
fn bicubic_mesh(
    call: &CallRef<'_>,
    basis: &[Basis; 2],
    vars: &[Var<'_>],
    out: &mut Pieces,
) -> Result<(), String> {
    let (a, p) = (call.args, positions(call)?);
    let (ValueRef::Int(nu), ValueRef::Int(nv)) = (a[1], a[3]) else {
        return Err("`PatchMesh` needs its sizes".into());
    };
    let axis = |n: i32, wrap: &ValueRef<'_>, b: &Basis| MeshAxis {
        points: n.max(0) as usize,
        periodic: text(wrap) == "periodic",
        step: b.step,
    };
    let (u, v) = (axis(nu, &a[2], &basis[0]), axis(nv, &a[4], &basis[1]));
    if u.points * v.points * 3 != p.len() {
        return Err(format!(
            "a {nu} × {nv} `PatchMesh` needs {} points in \"P\"",
            u.points * v.points
        ));
    }
    let patches = mesh_patches(u, v).ok_or_else(|| {
        let need = |x: &MeshAxis| {
            if x.periodic {
                format!("a multiple of {}", x.step)
            } else {
                format!("4 plus a multiple of {}", x.step)
            }
        };
        format!(
            "a bicubic `PatchMesh` of the current basis steps needs {} points along u and {} along v, not {nu} × {nv}",
            need(&u),
            need(&v)
        )
    })?;
    let at = |q: usize| Point3::new(p[3 * q], p[3 * q + 1], p[3 * q + 2]);
    let (pu, pv) = (u.patches().unwrap_or(1), v.patches().unwrap_or(1));
    for (number, patch) in patches.into_iter().enumerate() {
        let surface = bicubic(patch.controls.map(at), basis);
        let face = Face {
            cubic: Some((patch.controls, cubic_interp(basis))),
            ..Face::patch(number, patch.corners)
        };
        let window = mesh_window(number % pu, number / pu, pu, pv);
        out.add(surface, face_vars(vars, &face), window);
    }
    Ok(())
}

/// The surfaces a geometry request describes under the current attributes (bicubic
/// patches under the current basis, NURBS patches under the current trim curve), points
/// facing the `eye`, or why it cannot be drawn.
fn surfaces(
    call: &CallRef<'_>,
    (attributes, eye): (&Attributes, &Eye),
    ground: &chiaro_geom::Grounds<'_>,
    unsupported: &mut Vec<String>,
) -> Result<Pieces, String> {
    let basis = &attributes.basis;
    let a = call.args;
    let f = |i: usize| float(&a[i]);
    let vars = vars(call);
    let mut out = Pieces::default();
    match call.request {
        Request::Polygon | Request::GeneralPolygon => {
            let p = positions(call)?;
            let n = p.len() / 3;
            let Ok(count) = i32::try_from(n) else {
                return Err(format!("a polygon of {n} vertices is too big to draw"));
            };
            let verts: Vec<i32> = (0..count).collect();
            let one = [count];
            let loops = match call.request {
                Request::GeneralPolygon => counts(&a[0], "vertex counts", call.request)?,
                _ => &one,
            };
            let total = loops.iter().map(|n| *n as usize).sum::<usize>();
            if total != n {
                return Err(format!(
                    "`GeneralPolygon` has {total} vertices in its loops but {n} in \"P\""
                ));
            }
            polygon(p, (&verts, loops), (0, 0), &vars, &mut out);
            return Ok(out);
        }
        Request::PointsPolygons | Request::PointsGeneralPolygons => {
            let p = positions(call)?;
            let general = call.request == Request::PointsGeneralPolygons;
            let verts = counts(&a[usize::from(general) + 1], "vertex indices", call.request)?;
            let nverts = counts(&a[usize::from(general)], "vertex counts", call.request)?;
            let nloops = if general {
                Some(counts(&a[0], "loop counts", call.request)?)
            } else {
                None
            };
            out.list
                .reserve_exact(nloops.map_or(nverts.len(), <[i32]>::len));
            points_polygons(p, (nloops, nverts, verts), &vars, &mut out);
            return Ok(out);
        }
        Request::Blobby => {
            let view = (eye, attributes.shading_rate);
            blobby(call, &vars, view, ground, &mut out, unsupported)?;
            return Ok(out);
        }
        Request::Points => {
            points(call, &vars, eye, &mut out)?;
            return Ok(out);
        }
        Request::Curves => {
            curves(call, &vars, (&basis[1], eye), &mut out)?;
            return Ok(out);
        }
        Request::SubdivisionMesh | Request::HierarchicalSubdivisionMesh => {
            subdivision_mesh(call, (&vars, eye), &mut out, unsupported)?;
            return Ok(out);
        }
        Request::Geometry => {
            let name = text(&a[0]);
            if name != "teapot" {
                return Err(format!(
                    "`Geometry \"{name}\"` is not one Chiaro knows: it draws \"teapot\""
                ));
            }
            let bezier = [Basis::BEZIER, Basis::BEZIER];
            for (number, points) in teapot().into_iter().enumerate() {
                let face = Face {
                    cubic: Some((std::array::from_fn(|k| k), cubic_interp(&bezier))),
                    ..Face::patch(number, [0, 1, 2, 3])
                };
                out.add(bicubic(points, &bezier), face_vars(&vars, &face), WHOLE);
            }
            return Ok(out);
        }
        Request::NuPatch => {
            out.trim = attributes.trim();
            nu_patch(call, &vars, &mut out)?;
            return Ok(out);
        }
        Request::PatchMesh if text(&a[0]) == "bicubic" => {
            bicubic_mesh(call, basis, &vars, &mut out)?;
            return Ok(out);
        }
        Request::PatchMesh if text(&a[0]) == "bilinear" => {
            let p = positions(call)?;
            let (ValueRef::Int(nu), ValueRef::Int(nv)) = (a[1], a[3]) else {
                return Err("`PatchMesh` needs its sizes".into());
            };
            let (nu, nv) = (nu.max(0) as usize, nv.max(0) as usize);
            if nu * nv * 3 != p.len() || nu < 1 || nv < 1 {
                return Err(format!(
                    "a {nu} × {nv} `PatchMesh` needs {} points in \"P\"",
                    nu * nv
                ));
            }
            let (uwrap, vwrap) = (text(&a[2]) == "periodic", text(&a[4]) == "periodic");
            let (pu, pv) = (
                if uwrap { nu } else { nu - 1 },
                if vwrap { nv } else { nv - 1 },
            );
            for j in 0..pv {
                for i in 0..pu {
                    let at = |i: usize, j: usize| (j % nv) * nu + (i % nu);
                    let k = [at(i, j), at(i + 1, j), at(i, j + 1), at(i + 1, j + 1)];
                    let v = |q: usize| Point3::new(p[3 * q], p[3 * q + 1], p[3 * q + 2]);
                    let surface = Surface::Bilinear { corners: k.map(v) };
                    let vars = face_vars(&vars, &Face::patch(j * pu + i, k));
                    out.add(surface, vars, mesh_window(i, j, pu, pv));
                }
            }
            return Ok(out);
        }
        _ => {}
    }
    // The quadrics and patches: four corners, in (u, v) order.
    let mut face = Face::patch(0, [0, 1, 2, 3]);
    let surface = match call.request {
        Request::Sphere => Surface::Sphere { radius: f(0), zmin: f(1), zmax: f(2), thetamax: f(3) },
        Request::Cone => Surface::Cone { height: f(0), radius: f(1), thetamax: f(2) },
        Request::Cylinder => Surface::Cylinder { radius: f(0), zmin: f(1), zmax: f(2), thetamax: f(3) },
        Request::Hyperboloid => Surface::Hyperboloid { p1: point(&a[0]), p2: point(&a[1]), thetamax: f(2) },
        Request::Paraboloid => Surface::Paraboloid { rmax: f(0), zmin: f(1), zmax: f(2), thetamax: f(3) },
        Request::Disk => Surface::Disk { height: f(0), radius: f(1), thetamax: f(2) },
        Request::Torus => Surface::Torus { major: f(0), minor: f(1), phimin: f(2), phimax: f(3), thetamax: f(4) },
        Request::Patch if text(&a[0]) == "bilinear" => Surface::Bilinear { corners: patch_points(call)? },
        Request::Patch if text(&a[0]) == "bicubic" => {
            face.cubic = Some((std::array::from_fn(|k| k), cubic_interp(basis)));
            bicubic(patch_points(call)?, basis)
        }
        r => {
            return Err(format!(
                "`{}{}` is not rendered yet: the REYES hider draws quadrics, bilinear and bicubic patches and patch meshes, NURBS patches, subdivision meshes, blobbies, points, curves, the teapot, and polygons (general ones with holes too) so far",
                r.name(),
                if matches!(r, Request::Patch | Request::PatchMesh | Request::Procedural) { format!(" \"{}\"", text(&a[0])) } else { String::new() }
            ))
        }
    };
    out.add(surface, face_vars(&vars, &face), WHOLE);
    Ok(out)
}

/// A primitive read in the world, waiting for `WorldEnd` with the state it was declared in.
pub(crate) struct Queued {
    /// The whole surfaces, as pieces to plan; an object's instances share them.
    pub pieces: Arc<Vec<Piece>>,
    /// What drew it (``"`Disk`"``, ``"`Sphere` of object `ball`"``) and where, for the
    /// warnings of its rendering.
    pub what: String,
    pub span: Span,
    pub attributes: Attributes,
    pub object_to_camera: Matrix4,
    /// Shared with the primitives queued before and after it under the same shaders: ten
    /// thousand spheres made thirty allocations each copying them.
    pub surface: Arc<Instance>,
    pub lights: Arc<Vec<Light>>,
    /// BakeAIR's `"constant string bakemap_X" "map"`: the variable and the map (`bake`).
    pub bakes: Vec<crate::bake::Asked>,
}

/// BakeAIR's requests among a primitive's parameters: `"bakemap_X" "map"`, the variable
/// `X` and the display `map`.
fn bakes(call: &CallRef<'_>) -> Vec<crate::bake::Asked> {
    call.params
        .iter()
        .filter_map(|p| {
            let var = p.name.strip_prefix("bakemap_")?;
            let map = match &p.value {
                chiaro_ri::Value::Str(s) => s.clone(),
                chiaro_ri::Value::Strs(v) => v.first()?.clone(),
                _ => return None,
            };
            Some((var.to_owned(), map))
        })
        .collect()
}

/// The surface shader and the lights the last primitive was queued with.
#[derive(Default)]
pub(crate) struct Shaders {
    surface: Option<Arc<Instance>>,
    lights: Option<Arc<Vec<Light>>>,
}

/// Whether two instances are the same shader with the same parameter values and spaces.
fn same(a: &Instance, b: &Instance) -> bool {
    Arc::ptr_eq(&a.shader, &b.shader) && a.params == b.params && a.spaces == b.spaces
}

impl Shaders {
    /// `surface` and `lights`, shared with the last primitive's where they are the same.
    fn share(&mut self, surface: &Instance, lights: &[&Light]) -> (Arc<Instance>, Arc<Vec<Light>>) {
        let surface = match &self.surface {
            Some(last) if same(last, surface) => Arc::clone(last),
            _ => Arc::new(surface.clone()),
        };
        let lights = match &self.lights {
            Some(last)
                if last.len() == lights.len()
                    && last.iter().zip(lights).all(|(a, b)| {
                        same(&a.instance, &b.instance) && (a.shadows, a.area) == (b.shadows, b.area)
                    }) =>
            {
                Arc::clone(last)
            }
            _ => Arc::new(lights.iter().map(|l| (*l).clone()).collect()),
        };
        self.surface = Some(Arc::clone(&surface));
        self.lights = Some(Arc::clone(&lights));
        (surface, lights)
    }
}

/// The whole surfaces a request describes, as pieces to plan: made one by one as the
/// request is read, so a mesh of a million faces is never held twice.
#[derive(Default)]
pub(crate) struct Pieces {
    list: Vec<Piece>,
    /// What the pieces added leave out of their parameters (a trimmed NURBS patch's loops,
    /// a point's square's corners).
    pub trim: Option<Arc<Trim>>,
    /// The variables of the faces that have none of their own: one list they share.
    none: Arc<Vec<PrimVar>>,
}

impl Pieces {
    /// A surface, its primitive variables, and the part of the request's parameter square
    /// it covers (`[u0, u1, v0, v1]`).
    pub fn add(&mut self, surface: Surface, vars: Vec<PrimVar>, window: [f32; 4]) {
        self.add_part(surface, vars, window, [[0.0, 1.0]; 2]);
    }

    /// As `add`, the part `u × v` of the surface's parameter square alone.
    pub fn add_part(
        &mut self,
        surface: Surface,
        vars: Vec<PrimVar>,
        window: [f32; 4],
        [u, v]: [[f32; 2]; 2],
    ) {
        self.list.push(Piece {
            surface: Arc::new(surface),
            u,
            v,
            window,
            trim: self.trim.clone(),
            vars: if vars.is_empty() {
                Arc::clone(&self.none)
            } else {
                Arc::new(vars)
            },
        });
    }

    /// The pieces, to be shared by the jobs planned from them and an object's instances.
    fn shared(self) -> Arc<Vec<Piece>> {
        Arc::new(self.list)
    }
}

/// All of the parameter square.
const WHOLE: [f32; 4] = [0.0, 1.0, 0.0, 1.0];

/// Patch `(i, j)` of a mesh of `pu × pv` patches: the mesh's `u` and `v` run from 0 to 1
/// over all of it (RI spec §5.3), so its texture coordinates do too.
fn mesh_window(i: usize, j: usize, pu: usize, pv: usize) -> [f32; 4] {
    let (pu, pv) = (pu.max(1) as f32, pv.max(1) as f32);
    [
        i as f32 / pu,
        (i + 1) as f32 / pu,
        j as f32 / pv,
        (j + 1) as f32 / pv,
    ]
}

impl Renderer {
    /// Draws a geometry request, or records it into the object being defined, or reports
    /// why it cannot.
    pub(crate) fn draw(&mut self, ctx: &mut Ctx<'_>, call: CallRef<'_>) {
        let eye = Eye {
            camera_from_object: self.state.object_to_camera(),
            perspective: self.camera.as_ref().is_none_or(|c| c.perspective()),
            raster: self.camera.as_ref().map(|c| (c.raster_from_camera, c.near)),
        };
        if call.request == Request::Points
            && self.objects.recording().is_some()
            && self.unrendered.insert(Request::Points)
        {
            ctx.warning(
                "REN0102",
                "`Points` in an object face the eye as the object is defined, not as each instance places them",
            );
        }
        let mut unsupported = Vec::new();
        let (textures, path) = (&self.textures, &self.options.texture_path);
        let world_from_blob = self.state.transform;
        let ground = |name: &str| -> Result<Arc<dyn chiaro_geom::Ground>, String> {
            let map = textures.depth_map(name, path)?;
            Ok(Arc::new(crate::blobby::MapGround {
                map,
                world_from_blob,
            }))
        };
        let view = (&self.state.attributes, &eye);
        let surfaces = surfaces(&call, view, &ground, &mut unsupported);
        for what in unsupported {
            ctx.warning("REN0103", format!("`{}`: {what}", call.request.name()));
        }
        let surfaces = match surfaces {
            Ok(s) => s,
            Err(why) => {
                ctx.warning("REN0100", why);
                return;
            }
        };
        let transform = self.state.transform;
        if let Some(parts) = self.objects.recording() {
            parts.push(Part {
                pieces: surfaces.shared(),
                transform,
                request: call.request,
            });
            return;
        }
        if self.camera.is_none() {
            return;
        }
        let object_to_camera = self.state.object_to_camera();
        let what = format!("`{}`", call.request.name());
        let bakes = bakes(&call);
        self.queue(
            ctx,
            vec![(surfaces.shared(), object_to_camera, what)],
            bakes,
        );
    }

    /// Queues surfaces, each with its object-to-camera matrix and what drew it, under the
    /// current attributes, surface shader and lights, with what they are to bake.
    pub(crate) fn queue(
        &mut self,
        ctx: &mut Ctx<'_>,
        placed: Vec<(Arc<Vec<Piece>>, Matrix4, String)>,
        bakes: Vec<crate::bake::Asked>,
    ) {
        if self.camera.is_none() || placed.is_empty() {
            return;
        }
        let default;
        let shader = match &self.state.attributes.surface {
            Some(s) => s,
            None => match self
                .library
                .find_for("defaultsurface", Some(ctx.span), ctx.diag)
            {
                Some(s) => {
                    default = self.state.instance(s, Vec::new());
                    &default
                }
                None => return,
            },
        };
        let lights: Vec<&Light> = self
            .state
            .attributes
            .lights_on
            .iter()
            .filter_map(|i| self.state.lights.get(*i))
            .collect();
        let (surface, lights) = self.shaders.share(shader, &lights);
        let mut attributes = self.state.attributes.clone();
        attributes.solid = self.solids.leaf();
        for (pieces, object_to_camera, what) in placed {
            self.queued.push(Queued {
                pieces,
                what,
                span: ctx.span,
                attributes: attributes.clone(),
                object_to_camera,
                surface: Arc::clone(&surface),
                lights: Arc::clone(&lights),
                bakes: bakes.clone(),
            });
        }
    }
}
