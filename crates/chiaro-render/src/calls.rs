//! What the renderer's answers to shaders' calls share: reading a call's optional
//! parameters (name and value pairs after its fixed arguments) and the points it visits.

use chiaro_vm::{Lanes, Layout, Src};

/// An optional parameter: its name, its value, and that as a string where it is one.
pub(crate) struct Param<'a> {
    pub name: String,
    pub value: Src<'a>,
    pub text: Option<String>,
}

/// The optional parameters of a call from argument `first` on (`args` and `strings` as
/// the call has them).
pub(crate) fn optional<'a>(
    args: &[(Layout, Src<'a>)],
    strings: &[Option<String>],
    first: usize,
) -> Vec<Param<'a>> {
    (first..args.len())
        .step_by(2)
        .filter_map(|i| {
            Some(Param {
                name: strings.get(i)?.clone()?,
                value: args.get(i + 1)?.1,
                text: strings.get(i + 1).cloned().flatten(),
            })
        })
        .collect()
}

/// The points a call's loop visits.
pub(crate) fn visited(lanes: Lanes<'_>) -> Vec<usize> {
    match lanes {
        Lanes::All(n) => (0..n).collect(),
        Lanes::Some(on) => (0..on.len()).filter(|i| on[*i]).collect(),
    }
}

/// Blackens the first three components of a call's result at `lanes` (a colour, a
/// float), the answer where nothing is found; the planes of the result and how many.
pub(crate) fn blacken(out: &mut [f32], (plane, comps): (usize, usize), lanes: &[usize]) {
    for values in out.chunks_exact_mut(plane).take(comps.min(3)) {
        for &lane in lanes {
            values[lane] = 0.0;
        }
    }
}
