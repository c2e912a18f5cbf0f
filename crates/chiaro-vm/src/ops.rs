//! The data instructions: moves, arithmetic, composing triples and matrices, array loads and
//! stores, texture channels. Division by zero gives 0 and is reported, as OSL's safe
//! division does, so one bad point never poisons an image with NaN.

use chiaro_bytecode::{Base, BinaryOp, Inst, Reg, UnaryOp};

use crate::data::{Layout, Plane, Read, Src, Str};
use crate::exec::Exec;
use crate::lanes::{fill, Lanes};
use crate::math::{mat_inverse, mat_mul};

crate::simd::dispatched! {
    /// Writes component `k` of every selected point from `f(k, i)`.
    fn per_component(
        out: &mut [f32],
        plane: usize,
        width: usize,
        lanes: Lanes<'_>,
        f: impl Fn(usize, usize) -> f32,
    ) {
        for k in 0..width {
            let o = &mut out[k * plane..(k + 1) * plane];
            match lanes {
                Lanes::All(n) => {
                    for (i, x) in o[..n].iter_mut().enumerate() {
                        *x = f(k, i);
                    }
                }
                Lanes::Some(on) => {
                    for (i, x) in o.iter_mut().enumerate() {
                        if on[i] {
                            *x = f(k, i);
                        }
                    }
                }
            }
        }
    }
}

impl Exec<'_> {
    pub(crate) fn operation(&mut self, inst: &Inst) {
        match inst {
            Inst::Move { dst, src } => self.move_value(*dst, *src),
            Inst::Unary { op, dst, a } => self.unary(*op, *dst, *a),
            Inst::Binary { op, dst, a, b } => self.binary(*op, *dst, *a, *b),
            Inst::Compose { dst, parts } => self.compose(*dst, parts),
            Inst::Load { dst, array, index } => self.load(*dst, *array, *index),
            Inst::Store { array, index, src } => self.store(*array, *index, *src),
            Inst::Channel { dst, name, index } => self.channel(*dst, *name, *index),
            _ => {}
        }
    }

    fn move_value(&mut self, dst: Reg, src: Reg) {
        if self.uniform_move(dst, src).is_some() {
            return;
        }
        let (dl, sl) = (self.layout(dst), self.layout(src));
        let mut out = self.take(dst, &[src]);
        {
            let s = self.src(src);
            let plane = dl.plane(self.n);
            let lanes = self.mask.select(dl.varying);
            if sl.width() == 1 && dl.base == Base::Matrix {
                per_component(&mut out, plane, 16, lanes, |k, i| {
                    if k % 5 == 0 {
                        s.at(0, i)
                    } else {
                        0.0
                    }
                });
            } else {
                let one = sl.width() == 1;
                for k in 0..dl.width() {
                    let from = s.plane(if one { 0 } else { k });
                    map_plane(&mut out[k * plane..(k + 1) * plane], from, lanes, |x| x);
                }
            }
        }
        self.put(dst, out);
    }

    fn unary(&mut self, op: UnaryOp, dst: Reg, a: Reg) {
        let dl = self.layout(dst);
        let mut out = self.take(dst, &[a]);
        {
            let s = self.src(a);
            let plane = dl.plane(self.n);
            let lanes = self.mask.select(dl.varying);
            match op {
                UnaryOp::Neg => {
                    for k in 0..dl.width() {
                        let o = &mut out[k * plane..(k + 1) * plane];
                        map_plane(o, s.plane(k), lanes, |x| -x);
                    }
                }
                UnaryOp::Not => fill::<1>(&mut out, plane, lanes, |i| {
                    [f32::from(u8::from(s.at(0, i) == 0.0))]
                }),
            }
        }
        self.put(dst, out);
    }

    /// `a op b` on uniform floats and triples (a float paired with a triple applies to
    /// each component), the arithmetic of loop counters and parameters: a few numbers,
    /// so no buffer is taken or copied. `None` for any other operation, and for a zero
    /// divisor (the general path reports it).
    fn uniform_values(&mut self, op: BinaryOp, dst: Reg, a: Reg, b: Reg) -> Option<()> {
        use BinaryOp::*;
        let plain = |l: Layout| {
            !l.varying && !l.array && (l.comps == 1 || l.comps == 3) && l.base != Base::String
        };
        let (dl, al, bl) = (self.layout(dst), self.layout(a), self.layout(b));
        let w = dl.comps;
        let fits = |l: Layout| plain(l) && (l.comps == 1 || l.comps == w);
        if !(plain(dl) && fits(al) && fits(bl)) || (w == 3 && !matches!(op, Add | Sub | Mul | Div))
        {
            return None;
        }
        let (x, y) = (&self.regs[a.0 as usize], &self.regs[b.0 as usize]);
        let at = |v: &[f32], l: Layout, k: usize| v[if l.comps == 1 { 0 } else { k }];
        let truth = |c: bool| f32::from(u8::from(c));
        let mut r = [0.0; 3];
        for (k, r) in r[..w].iter_mut().enumerate() {
            let (p, q) = (at(x, al, k), at(y, bl, k));
            *r = match op {
                Add => p + q,
                Sub => p - q,
                Mul => p * q,
                Div if q == 0.0 => return None,
                Div => p / q,
                Lt => truth(p < q),
                Le => truth(p <= q),
                Gt => truth(p > q),
                Ge => truth(p >= q),
                Eq => truth(p == q),
                Ne => truth(p != q),
                And => truth(p != 0.0 && q != 0.0),
                Or => truth(p != 0.0 || q != 0.0),
                Dot | Cross => return None,
            };
        }
        self.regs[dst.0 as usize][..w].copy_from_slice(&r[..w]);
        if let Some(wr) = self.written.as_mut() {
            wr[dst.0 as usize] = true;
        }
        Some(())
    }

    /// `dst = src` between uniform values of up to 16 numbers (a float given to a triple
    /// goes to each component): the parameter defaults, without a buffer taken or copied.
    fn uniform_move(&mut self, dst: Reg, src: Reg) -> Option<()> {
        let (dl, sl) = (self.layout(dst), self.layout(src));
        let (w, sw) = (dl.width(), sl.width());
        let matrix_of_float = dl.base == Base::Matrix && sw == 1;
        if dl.varying || sl.varying || matrix_of_float || w > 16 || (sw != 1 && sw < w) {
            return None;
        }
        let mut v = [0.0; 16];
        let s = &self.regs[src.0 as usize];
        for (k, v) in v[..w].iter_mut().enumerate() {
            *v = s[if sw == 1 { 0 } else { k }];
        }
        self.regs[dst.0 as usize][..w].copy_from_slice(&v[..w]);
        if let Some(wr) = self.written.as_mut() {
            wr[dst.0 as usize] = true;
        }
        Some(())
    }

    fn binary(&mut self, op: BinaryOp, dst: Reg, a: Reg, b: Reg) {
        if self.uniform_values(op, dst, a, b).is_some() {
            return;
        }
        let (dl, al, bl) = (self.layout(dst), self.layout(a), self.layout(b));
        let mut out = self.take(dst, &[a, b]);
        let mut zero_divisors = 0;
        {
            let (x, y) = (self.src(a), self.src(b));
            let plane = dl.plane(self.n);
            let lanes = self.mask.select(dl.varying);
            let o = &mut out[..];
            use BinaryOp::*;
            match op {
                Add | Sub | Mul | Div if al.base == Base::Matrix || bl.base == Base::Matrix => {
                    matrix_arithmetic(op, o, plane, lanes, (x, al.comps), (y, bl.comps));
                    if op == Div && bl.comps == 1 {
                        zero_divisors = count(lanes, |i| y.at(0, i) == 0.0);
                    }
                }
                Add | Sub | Mul | Div => {
                    let (ca, cb) = (al.comps, bl.comps);
                    for k in 0..dl.comps {
                        let pa = x.plane(if ca == 1 { 0 } else { k });
                        let pb = y.plane(if cb == 1 { 0 } else { k });
                        arithmetic(op, &mut o[k * plane..(k + 1) * plane], pa, pb, lanes);
                    }
                    // A quick scan first, of divisors only: a zero divisor is rare, counting
                    // under the mask is not free, and a scan that stops at the first zero
                    // goes one point at a time.
                    let any_zero = || {
                        (0..cb).any(|k| match y.plane(k) {
                            Plane::Uniform(v) => v == 0.0,
                            Plane::Varying(p) => p.iter().fold(false, |z, x| z | (*x == 0.0)),
                        })
                    };
                    if op == Div && any_zero() {
                        zero_divisors = count(lanes, |i| (0..cb).any(|k| y.at(k, i) == 0.0));
                    }
                }
                Dot => {
                    let n = plane;
                    reading!(x, 3, n, |a| reading!(y, 3, n, |b| dot_loop(
                        o, plane, lanes, a, b
                    )))
                }
                Cross => {
                    let n = plane;
                    reading!(x, 3, n, |a| reading!(y, 3, n, |b| cross_loop(
                        o, plane, lanes, a, b
                    )))
                }
                Eq | Ne => {
                    let strings = al.base == Base::String;
                    let st = &*self.strings;
                    let width = al.comps;
                    fill::<1>(o, plane, lanes, |i| {
                        let same = if strings {
                            st.text(x.at(0, i)) == st.text(y.at(0, i))
                        } else {
                            (0..width).all(|k| x.at(k, i) == y.at(k, i))
                        };
                        [f32::from(u8::from(same == (op == Eq)))]
                    })
                }
                Lt | Le | Gt | Ge | And | Or => {
                    let n = plane;
                    reading!(x, 1, n, |a| reading!(y, 1, n, |b| compare_loop(
                        op, o, plane, lanes, a, b
                    )))
                }
            }
        }
        self.put(dst, out);
        if zero_divisors > 0 {
            self.warn("division by zero (the result is 0)", zero_divisors);
        }
    }

    fn compose(&mut self, dst: Reg, parts: &[Reg]) {
        let dl = self.layout(dst);
        let mut out = self.take(dst, parts);
        {
            let plane = dl.plane(self.n);
            let lanes = self.mask.select(dl.varying);
            for (k, p) in parts.iter().enumerate() {
                let from = self.src(*p).plane(0);
                map_plane(&mut out[k * plane..(k + 1) * plane], from, lanes, |x| x);
            }
        }
        self.put(dst, out);
    }

    /// The array index of point `i`, clamped into the array; `None` when out of range.
    fn index(index: &Src<'_>, len: usize, i: usize) -> (usize, bool) {
        let x = index.at(0, i);
        let j = x.floor();
        if j >= 0.0 && (j as usize) < len {
            (j as usize, true)
        } else if j >= 0.0 {
            (len - 1, false)
        } else {
            (0, false)
        }
    }

    fn load(&mut self, dst: Reg, array: Reg, index: Reg) {
        let (dl, al) = (self.layout(dst), self.layout(array));
        let mut out = self.take(dst, &[array, index]);
        let bad;
        {
            let (arr, idx) = (self.src(array), self.src(index));
            let plane = dl.plane(self.n);
            let lanes = self.mask.select(dl.varying);
            let c = al.comps;
            per_component(&mut out, plane, c, lanes, |k, i| {
                let (j, _) = Self::index(&idx, al.len, i);
                arr.at(j * c + k, i)
            });
            bad = count(lanes, |i| !Self::index(&idx, al.len, i).1);
        }
        self.put(dst, out);
        if bad > 0 {
            self.warn(
                format!("array index out of range (0 to {})", al.len - 1),
                bad,
            );
        }
    }

    fn store(&mut self, array: Reg, index: Reg, src: Reg) {
        let al = self.layout(array);
        let mut out = self.take(array, &[index, src]);
        let bad;
        {
            let (s, idx) = (self.src(src), self.src(index));
            let plane = al.plane(self.n);
            let lanes = self.mask.select(al.varying);
            let c = al.comps;
            let mut write = |i: usize| {
                let (j, _) = Self::index(&idx, al.len, i);
                for k in 0..c {
                    out[(j * c + k) * plane + i] = s.at(k, i);
                }
            };
            match lanes {
                Lanes::All(n) => (0..n).for_each(&mut write),
                Lanes::Some(on) => (0..on.len()).filter(|i| on[*i]).for_each(write),
            }
            bad = count(lanes, |i| !Self::index(&idx, al.len, i).1);
        }
        self.put(array, out);
        if bad > 0 {
            self.warn(
                format!("array index out of range (0 to {})", al.len - 1),
                bad,
            );
        }
    }

    fn channel(&mut self, dst: Reg, name: Reg, index: Reg) {
        let dl = self.layout(dst);
        let mut out = self.take(dst, &[name, index]);
        let plane = dl.plane(self.n);
        let points: Vec<usize> = match self.mask.select(dl.varying) {
            Lanes::All(n) => (0..n).collect(),
            Lanes::Some(on) => (0..on.len()).filter(|i| on[*i]).collect(),
        };
        for i in points {
            let (n, c) = (self.src(name).at(0, i), self.src(index).at(0, i));
            let s = Str {
                text: self.strings.get(n).text.clone(),
                channel: c.max(0.0) as u32,
            };
            out[i.min(plane - 1)] = self.strings.add(s);
        }
        self.put(dst, out);
    }
}

/// `a · b` over the grid for one combination of uniform and varying operands. This loop
/// and `cross_loop` are compiled on their own, as `faceforward`'s is: four of each inside
/// `binary` left their per-point closures calls.
#[inline(never)]
fn dot_loop(o: &mut [f32], plane: usize, lanes: Lanes<'_>, a: impl Read<3>, b: impl Read<3>) {
    if let (Lanes::All(n), Some(a), Some(b)) = (lanes, a.planes(), b.planes()) {
        if plane == n {
            return dot_planes(&mut o[..n], a, b);
        }
    }
    fill::<1>(o, plane, lanes, |i| {
        let (p, q) = (a.read(i), b.read(i));
        [p[0] * q[0] + p[1] * q[1] + p[2] * q[2]]
    })
}

/// `a < b` and the other comparisons (1 or 0) over the grid, as `dot_loop`: one loop per
/// operator, so none tests the operator at every point (a varying loop counter's test
/// was an eighth of `fbm`'s shading).
#[inline(never)]
fn compare_loop(
    op: BinaryOp,
    o: &mut [f32],
    plane: usize,
    lanes: Lanes<'_>,
    a: impl Read<1>,
    b: impl Read<1>,
) {
    let (a, b) = (|i| a.read(i)[0], |i| b.read(i)[0]);
    let out = (o, plane, lanes);
    match op {
        BinaryOp::Lt => truth(out, |i| a(i) < b(i)),
        BinaryOp::Le => truth(out, |i| a(i) <= b(i)),
        BinaryOp::Gt => truth(out, |i| a(i) > b(i)),
        BinaryOp::Ge => truth(out, |i| a(i) >= b(i)),
        BinaryOp::And => truth(out, |i| a(i) != 0.0 && b(i) != 0.0),
        _ => truth(out, |i| a(i) != 0.0 || b(i) != 0.0),
    }
}

/// Writes 1 where `test` holds and 0 where not.
#[inline(always)]
fn truth((o, plane, lanes): (&mut [f32], usize, Lanes<'_>), test: impl Fn(usize) -> bool) {
    fill::<1>(o, plane, lanes, |i| [f32::from(u8::from(test(i)))]);
}

crate::simd::dispatched! {
    /// `dot_loop` over every point of two varying triples, each plane cut to the loop's
    /// length so that no index needs a check.
    fn dot_planes(o: &mut [f32], a: [&[f32]; 3], b: [&[f32]; 3]) {
        let n = o.len();
        let ([ax, ay, az], [bx, by, bz]) = (a.map(|p| &p[..n]), b.map(|p| &p[..n]));
        for i in 0..n {
            o[i] = ax[i] * bx[i] + ay[i] * by[i] + az[i] * bz[i];
        }
    }
}

/// `a × b` over the grid, as `dot_loop`.
#[inline(never)]
fn cross_loop(o: &mut [f32], plane: usize, lanes: Lanes<'_>, a: impl Read<3>, b: impl Read<3>) {
    fill::<3>(o, plane, lanes, |i| {
        let (p, q) = (a.read(i), b.read(i));
        [
            p[1] * q[2] - p[2] * q[1],
            p[2] * q[0] - p[0] * q[2],
            p[0] * q[1] - p[1] * q[0],
        ]
    })
}

/// Sets every component of the selected points to `value`.
pub(crate) fn fill_value(out: &mut [f32], layout: Layout, n: usize, lanes: Lanes<'_>, value: f32) {
    per_component(out, layout.plane(n), layout.width(), lanes, |_, _| value);
}

crate::simd::dispatched! {
    /// `out = f(a)` for one component (a plane of `out`) at the selected points: a copy
    /// or a negation, looped as `arithmetic` is.
    fn map_plane(out: &mut [f32], a: Plane<'_>, lanes: Lanes<'_>, f: impl Fn(f32) -> f32) {
        match (a, lanes) {
            (Plane::Varying(a), Lanes::All(n)) => {
                for (o, a) in out[..n].iter_mut().zip(&a[..n]) {
                    *o = f(*a);
                }
            }
            (Plane::Uniform(a), Lanes::All(n)) => out[..n].fill(f(a)),
            (a, Lanes::Some(on)) => {
                for (i, (o, on)) in out.iter_mut().zip(on).enumerate() {
                    if *on {
                        *o = f(a.at(i));
                    }
                }
            }
        }
    }
}

crate::simd::dispatched! {
    /// One component of `a op b` for `+ - * /` (division by zero gives 0): loops the
    /// compiler vectorises, one per kind of operand, so the common case costs what the
    /// arithmetic does.
    pub(crate) fn arithmetic(op: BinaryOp, out: &mut [f32], a: Plane<'_>, b: Plane<'_>, lanes: Lanes<'_>) {
        macro_rules! run {
            ($f:expr) => {{
                let f = $f;
                match (a, b, lanes) {
                    (Plane::Varying(a), Plane::Varying(b), Lanes::All(n)) => {
                        for ((o, a), b) in out[..n].iter_mut().zip(&a[..n]).zip(&b[..n]) {
                            *o = f(*a, *b);
                        }
                    }
                    (Plane::Varying(a), Plane::Uniform(b), Lanes::All(n)) => {
                        for (o, a) in out[..n].iter_mut().zip(&a[..n]) {
                            *o = f(*a, b);
                        }
                    }
                    (Plane::Uniform(a), Plane::Varying(b), Lanes::All(n)) => {
                        for (o, b) in out[..n].iter_mut().zip(&b[..n]) {
                            *o = f(a, *b);
                        }
                    }
                    (Plane::Uniform(a), Plane::Uniform(b), Lanes::All(n)) => out[..n].fill(f(a, b)),
                    (a, b, Lanes::Some(on)) => {
                        for (i, (o, on)) in out.iter_mut().zip(on).enumerate() {
                            let r = f(a.at(i), b.at(i));
                            *o = if *on { r } else { *o };
                        }
                    }
                }
            }};
        }
        match op {
            BinaryOp::Add => run!(|p: f32, q: f32| p + q),
            BinaryOp::Sub => run!(|p: f32, q: f32| p - q),
            BinaryOp::Mul => run!(|p: f32, q: f32| p * q),
            _ => run!(|p: f32, q: f32| if q == 0.0 { 0.0 } else { p / q }),
        }
    }
}

/// How many selected points satisfy `f`.
pub(crate) fn count(lanes: Lanes<'_>, f: impl Fn(usize) -> bool) -> usize {
    match lanes {
        Lanes::All(n) => (0..n).filter(|i| f(*i)).count(),
        Lanes::Some(on) => (0..on.len()).filter(|i| on[*i] && f(*i)).count(),
    }
}

/// `+ - * /` where a matrix is involved: matrix products, division by the inverse, and a
/// float applied to every element.
fn matrix_arithmetic(
    op: BinaryOp,
    out: &mut [f32],
    plane: usize,
    lanes: Lanes<'_>,
    (x, ca): (Src<'_>, usize),
    (y, cb): (Src<'_>, usize),
) {
    let value = |i: usize| -> [f32; 16] {
        let a: [f32; 16] = std::array::from_fn(|k| x.at(if ca == 1 { 0 } else { k }, i));
        let b: [f32; 16] = std::array::from_fn(|k| y.at(if cb == 1 { 0 } else { k }, i));
        match op {
            BinaryOp::Mul if ca == 16 && cb == 16 => mat_mul(&a, &b),
            BinaryOp::Div if ca == 16 && cb == 16 => mat_mul(&a, &mat_inverse(&b)),
            _ => std::array::from_fn(|k| match op {
                BinaryOp::Add => a[k] + b[k],
                BinaryOp::Sub => a[k] - b[k],
                BinaryOp::Mul => a[k] * b[k],
                _ if b[k] == 0.0 => 0.0,
                _ => a[k] / b[k],
            }),
        }
    };
    fill::<16>(out, plane, lanes, value);
}
