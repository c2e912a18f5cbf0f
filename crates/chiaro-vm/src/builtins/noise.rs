//! `noise`, `pnoise` and `cellnoise` in one to four dimensions with float or triple results
//! (RI spec §15.1), over the functions of `crate::noise`. A triple result is three
//! independent channels.

use chiaro_bytecode::Reg;

#[cfg(target_arch = "x86_64")]
use crate::data::Plane;
use crate::exec::Exec;
use crate::lanes::fill;
#[cfg(target_arch = "x86_64")]
use crate::lanes::Lanes;
use crate::noise as n;
#[cfg(target_arch = "x86_64")]
use crate::noise_avx2 as avx2;

/// Which arguments a call of a noise function passes.
#[derive(Clone, Copy)]
enum Domain {
    /// `(float)`
    F,
    /// `(float, float)`
    FF,
    /// `(point)`
    P,
    /// `(point, float)`
    PF,
}

fn domain(ex: &Exec<'_>, args: &[Reg], periodic: bool) -> Domain {
    let point = ex.layout(args[0]).comps == 3;
    let count = if periodic { args.len() / 2 } else { args.len() };
    match (point, count) {
        (false, 1) => Domain::F,
        (false, _) => Domain::FF,
        (true, 1) => Domain::P,
        (true, _) => Domain::PF,
    }
}

/// Runs `f(point, channel)` with the call's arguments gathered as up to 4 coordinates (and
/// up to 4 periods after them).
fn run(
    ex: &mut Exec<'_>,
    dst: Option<Reg>,
    args: &[Reg],
    periodic: bool,
    f: impl Fn(Domain, [f32; 8], u32) -> f32,
) {
    let Some(d) = dst else { return };
    let dom = domain(ex, args, periodic);
    let dl = ex.layout(d);
    let mut out = ex.take(d, args);
    {
        let srcs: Vec<_> = args
            .iter()
            .map(|a| (ex.src(*a), ex.layout(*a).comps))
            .collect();
        let half = if periodic { srcs.len() / 2 } else { srcs.len() };
        let coords = move |i: usize| -> [f32; 8] {
            let mut c = [0.0; 8];
            for (start, part) in [(0, &srcs[..half]), (4, &srcs[half..])] {
                let mut k = start;
                for (s, comps) in part {
                    for m in 0..*comps {
                        if k < start + 4 {
                            c[k] = s.at(m, i);
                        }
                        k += 1;
                    }
                }
            }
            c
        };
        let plane = dl.plane(ex.n);
        let lanes = ex.mask.select(dl.varying);
        if dl.comps == 3 {
            fill::<3>(&mut out, plane, lanes, |i| {
                let c = coords(i);
                [f(dom, c, 0), f(dom, c, 1), f(dom, c, 2)]
            });
        } else {
            fill::<1>(&mut out, plane, lanes, |i| [f(dom, coords(i), 0)]);
        }
    }
    ex.put(d, out);
}

/// `noise(point)` straight over the planes: the form pattern shaders call in their loops,
/// eight points at a time where the processor has AVX2 (`noise_avx2`).
fn noise_of_point(ex: &mut Exec<'_>, d: Reg, p: Reg) {
    let dl = ex.layout(d);
    let mut out = ex.take(d, &[p]);
    {
        let src = ex.src(p);
        let (x, y, z) = (src.plane(0), src.plane(1), src.plane(2));
        let plane = dl.plane(ex.n);
        for ch in 0..dl.comps {
            let out = &mut out[ch * plane..(ch + 1) * plane];
            let lanes = ex.mask.select(dl.varying);
            let one = |i: usize| [n::noise3([x.at(i), y.at(i), z.at(i)], ch as u32)];
            #[cfg(target_arch = "x86_64")]
            if let (Lanes::All(count), true) = (&lanes, crate::simd::avx2()) {
                let eights = count / avx2::LANES * avx2::LANES;
                for first in (0..eights).step_by(avx2::LANES) {
                    let gather = |p: &Plane<'_>| std::array::from_fn(|k| p.at(first + k));
                    let (px, py, pz) = (gather(&x), gather(&y), gather(&z));
                    let lanes: &mut [f32; avx2::LANES] = (&mut out[first..first + avx2::LANES])
                        .try_into()
                        .expect("eight points");
                    // SAFETY: `available` said the processor has AVX2.
                    if !unsafe { avx2::noise3([&px, &py, &pz], ch as u32, lanes) } {
                        for (k, v) in lanes.iter_mut().enumerate() {
                            *v = one(first + k)[0];
                        }
                    }
                }
                for (i, v) in out.iter_mut().enumerate().take(*count).skip(eights) {
                    *v = one(i)[0];
                }
                continue;
            }
            fill::<1>(out, plane, lanes, one);
        }
    }
    ex.put(d, out);
}

pub fn noise(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    if let (Some(d), [p]) = (dst, args) {
        if ex.layout(*p).comps == 3 {
            return noise_of_point(ex, d, *p);
        }
    }
    run(ex, dst, args, false, |d, c, ch| match d {
        Domain::F => n::noise1(c[0], ch),
        Domain::FF => n::noise2(c[0], c[1], ch),
        Domain::P => n::noise3([c[0], c[1], c[2]], ch),
        Domain::PF => n::noise4([c[0], c[1], c[2]], c[3], ch),
    });
}

/// The periods follow the coordinates: `pnoise(x, y, px, py)`, `pnoise(p, t, pp, pt)`.
pub fn pnoise(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    run(ex, dst, args, true, |d, c, ch| match d {
        Domain::F => n::pnoise1(c[0], c[4], ch),
        Domain::FF => n::pnoise2(c[0], c[1], c[4], c[5], ch),
        Domain::P => n::pnoise3([c[0], c[1], c[2]], [c[4], c[5], c[6]], ch),
        Domain::PF => n::pnoise4([c[0], c[1], c[2]], c[3], [c[4], c[5], c[6]], c[7], ch),
    });
}

pub fn cellnoise(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    run(ex, dst, args, false, |d, c, ch| match d {
        Domain::F => n::cellnoise1(c[0], ch),
        Domain::FF => n::cellnoise2(c[0], c[1], ch),
        Domain::P => n::cellnoise3([c[0], c[1], c[2]], ch),
        Domain::PF => n::cellnoise4([c[0], c[1], c[2]], c[3], ch),
    });
}
