//! The functions that differentiate over the grid (RI spec §15.1-15.2): `Du`, `Dv`, `Deriv`,
//! `area`, `calculatenormal` and `filterstep`, all from the differences between neighbours
//! that `Grid` takes.

use chiaro_bytecode::{Base, Reg};

use crate::exec::Exec;
use crate::lanes::fill;
use crate::math::{cross, length};

/// `Du(x)` or `Dv(x)` into `dst`, for floats and triples; a uniform `x` has none.
fn derivative(ex: &mut Exec<'_>, dst: Option<Reg>, x: Reg, along_u: bool) {
    let Some(d) = dst else { return };
    let (dl, xl) = (ex.layout(d), ex.layout(x));
    let mut out = ex.take(d, &[x]);
    {
        let plane = dl.plane(ex.n);
        let lanes = ex.mask.select(dl.varying);
        let values = &ex.regs[x.0 as usize];
        let grid = ex.grid;
        let of = |k: usize, i: usize| {
            if xl.varying {
                grid.derivative(values, k, i, along_u)
            } else {
                0.0
            }
        };
        if dl.comps == 3 {
            fill::<3>(&mut out, plane, lanes, |i| {
                std::array::from_fn(|k| of(k, i))
            });
        } else {
            fill::<1>(&mut out, plane, lanes, |i| [of(0, i)]);
        }
    }
    ex.put(d, out);
}

pub fn du(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    derivative(ex, dst, args[0], true);
}

pub fn dv(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    derivative(ex, dst, args[0], false);
}

/// `Deriv(num, den) = Du(num) / Du(den) + Dv(num) / Dv(den)` (RI spec §15.1); a direction
/// in which `den` does not change adds nothing.
pub fn deriv(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    let Some(d) = dst else { return };
    let (num, den) = (args[0], args[1]);
    let (dl, nl, dnl) = (ex.layout(d), ex.layout(num), ex.layout(den));
    let mut out = ex.take(d, args);
    {
        let plane = dl.plane(ex.n);
        let lanes = ex.mask.select(dl.varying);
        let (nv, dv) = (&ex.regs[num.0 as usize], &ex.regs[den.0 as usize]);
        let grid = ex.grid;
        let part = |k: usize, i: usize, u: bool| {
            let dn = if nl.varying {
                grid.derivative(nv, k, i, u)
            } else {
                0.0
            };
            let dd = if dnl.varying {
                grid.derivative(dv, 0, i, u)
            } else {
                0.0
            };
            if dd == 0.0 {
                0.0
            } else {
                dn / dd
            }
        };
        let of = |k: usize, i: usize| part(k, i, true) + part(k, i, false);
        if dl.comps == 3 {
            fill::<3>(&mut out, plane, lanes, |i| {
                std::array::from_fn(|k| of(k, i))
            });
        } else {
            fill::<1>(&mut out, plane, lanes, |i| [of(0, i)]);
        }
    }
    ex.put(d, out);
}

/// The two edges of the micropolygon at each point: `Du(P) du` and `Dv(P) dv`.
fn edges(ex: &Exec<'_>, p: Reg, i: usize) -> ([f32; 3], [f32; 3]) {
    let values = &ex.regs[p.0 as usize];
    if !ex.layout(p).varying {
        return ([0.0; 3], [0.0; 3]);
    }
    let g = ex.grid;
    (
        std::array::from_fn(|k| g.difference(values, k, i, true)),
        std::array::from_fn(|k| g.difference(values, k, i, false)),
    )
}

/// `area(P)`: the area of the micropolygon at each point, `length(Du(P) du ^ Dv(P) dv)`.
pub fn area(ex: &mut Exec<'_>, import: u32, dst: Option<Reg>, args: &[Reg]) {
    let Some(d) = dst else { return };
    if let Some(measure) = args.get(1).map(|r| ex.text(*r)) {
        if ex.first_report(import) {
            let points = ex.mask.count();
            ex.warn(
                format!("area(P, \"{measure}\"): measures are not told apart yet; this is the area of P as given"),
                points,
            );
        }
    }
    let dl = ex.layout(d);
    let mut out = ex.take(d, args);
    {
        let plane = dl.plane(ex.n);
        let lanes = ex.mask.select(dl.varying);
        fill::<1>(&mut out, plane, lanes, |i| {
            let (a, b) = edges(ex, args[0], i);
            [length(cross(a, b))]
        });
    }
    ex.put(d, out);
}

/// `calculatenormal(P) = Du(P) ^ Dv(P)`, turned round where the primitive's orientation
/// says its normals point the other way.
pub fn calculatenormal(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    let Some(d) = dst else { return };
    let dl = ex.layout(d);
    let flip = if ex.flip_normals { -1.0 } else { 1.0 };
    let mut out = ex.take(d, args);
    {
        let plane = dl.plane(ex.n);
        let lanes = ex.mask.select(dl.varying);
        let values = &ex.regs[args[0].0 as usize];
        let varying = ex.layout(args[0]).varying;
        let g = ex.grid;
        fill::<3>(&mut out, plane, lanes, |i| {
            if !varying {
                return [0.0; 3];
            }
            // Built out rather than by `from_fn`, which stayed a call per point.
            let along = |u: bool| {
                [
                    g.derivative(values, 0, i, u),
                    g.derivative(values, 1, i, u),
                    g.derivative(values, 2, i, u),
                ]
            };
            let (a, b) = (along(true), along(false));
            let n = cross(a, b);
            [n[0] * flip, n[1] * flip, n[2] * flip]
        });
    }
    ex.put(d, out);
}

/// `filterstep(edge, s1 [, s2] [, "width", w, "filter", "box"])`: `step(edge, s)` filtered
/// over the point's footprint: over `[s1, s2]` when both are given, else over
/// `abs(Du(s1) du) + abs(Dv(s1) dv)` about `s1` (RI spec §15.1), scaled by "width".
pub fn filterstep(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    let Some(d) = dst else { return };
    let pairs_from = if args.len() >= 3 && ex.layout(args[2]).base == Base::Float {
        3
    } else {
        2
    };
    let mut width = 1.0;
    for pair in args[pairs_from..].chunks(2) {
        let name = ex.text(pair[0]);
        match (name.as_str(), pair.get(1)) {
            ("width" | "swidth" | "twidth", Some(v)) => width = ex.src(*v).at(0, 0),
            ("filter", Some(v)) => {
                let filter = ex.text(*v);
                if filter != "box" {
                    let points = ex.mask.count();
                    ex.warn(
                        format!("filterstep's \"{filter}\" filter is not implemented; the box filter is used"),
                        points,
                    );
                }
            }
            (other, _) => {
                let points = ex.mask.count();
                ex.warn(format!("filterstep has no option \"{other}\""), points);
            }
        }
    }
    let dl = ex.layout(d);
    let mut out = ex.take(d, args);
    {
        let plane = dl.plane(ex.n);
        let lanes = ex.mask.select(dl.varying);
        let (e, s1) = (ex.src(args[0]), ex.src(args[1]));
        let s2 = (pairs_from == 3).then(|| ex.src(args[2]));
        let (values, varying) = (&ex.regs[args[1].0 as usize], ex.layout(args[1]).varying);
        let g = ex.grid;
        fill::<1>(&mut out, plane, lanes, |i| {
            let edge = e.at(0, i);
            let (lo, hi) = match &s2 {
                Some(s2) => {
                    let (a, b) = (s1.at(0, i), s2.at(0, i));
                    let (c, h) = ((a + b) / 2.0, (b - a).abs() * width / 2.0);
                    (c - h, c + h)
                }
                None => {
                    let s = s1.at(0, i);
                    let fw = if varying {
                        g.difference(values, 0, i, true).abs()
                            + g.difference(values, 0, i, false).abs()
                    } else {
                        0.0
                    };
                    let h = fw * width / 2.0;
                    (s - h, s + h)
                }
            };
            [if hi <= lo {
                if lo < edge {
                    0.0
                } else {
                    1.0
                }
            } else {
                ((hi - edge) / (hi - lo)).clamp(0.0, 1.0)
            }]
        });
    }
    ex.put(d, out);
}
