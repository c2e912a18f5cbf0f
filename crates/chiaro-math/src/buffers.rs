//! The float buffers this thread has freed, for the next to fill: a grid's planes as
//! they are diced, moved into camera space and handed to its shaders, and in the shading
//! VM the working planes of built-ins, copies of registers, parameters and globals given,
//! and the planes a light hands its surface. A grid's buffers pass from stage to stage
//! (a light's `L` ends in the surface's run, a diced `P` in the shaded grid), so the
//! spares are the thread's rather than one stage's. Allocated afresh, the 3-plane buffers
//! of a grid of 17 × 17 points are too big for `malloc`'s fast path: in the VM alone they
//! were a dozen trips through `malloc` and `free` per lit grid, a fifth of the
//! instructions of a small grid's shading. Here because every crate that makes grids
//! (`chiaro-geom`, `chiaro-vm`, `chiaro-render`) is built on this one.

use std::cell::RefCell;

/// Spares kept per thread: more than a lit grid frees at once, few enough that a
/// thread never holds more than a few grids' worth.
const KEPT: usize = 48;

thread_local! {
    static SPARE: RefCell<Vec<Vec<f32>>> = const { RefCell::new(Vec::new()) };
    static LITTLE: RefCell<Vec<Vec<f32>>> = const { RefCell::new(Vec::new()) };
}

/// Below this many floats a buffer is a little one: little ones are kept apart, each with
/// room for this many, since a grid-sized spare handed out for a parameter's one value
/// came back holding one value, and the next grid's plane found no spare its length and
/// was filled out with zeros. A batch of ray hits is a grid of a few points, its planes
/// all little: from `malloc` they were some 870 000 trips there and back a frame of
/// `rays_hd` at a quarter of its size.
const SMALL: usize = 64;

/// A spare of at least `len` values where there is one, else any (it grows once).
fn spare(len: usize) -> Option<Vec<f32>> {
    SPARE.with(|s| {
        let mut s = s.borrow_mut();
        let fits = s.iter().rposition(|v| v.len() >= len);
        fits.map(|i| s.swap_remove(i)).or_else(|| s.pop())
    })
}

/// A little buffer, empty, with room for `SMALL` values.
fn little() -> Vec<f32> {
    LITTLE
        .with(|s| s.borrow_mut().pop())
        .unwrap_or_else(|| Vec::with_capacity(SMALL))
}

/// An empty buffer with room for `len` values, a spare's where there is one.
pub fn with_room(len: usize) -> Vec<f32> {
    if len < SMALL {
        let mut v = little();
        v.clear();
        return v;
    }
    let mut v = spare(len).unwrap_or_default();
    v.clear();
    v.reserve(len);
    v
}

/// A buffer of `len` values for a caller that writes them all before it reads any: what
/// they hold is whatever their last use left. One at least that long is looked for
/// first, since a shorter one is filled out with zeros (or moved to grow).
pub fn take(len: usize) -> Vec<f32> {
    let mut v = if len < SMALL {
        little()
    } else {
        spare(len).unwrap_or_default()
    };
    v.truncate(len);
    v.resize(len, 0.0);
    v
}

/// `len` zeros.
pub fn zeros(len: usize) -> Vec<f32> {
    let mut v = with_room(len);
    v.resize(len, 0.0);
    v
}

/// A copy of `values`.
pub fn copy(values: &[f32]) -> Vec<f32> {
    let mut v = with_room(values.len());
    v.extend_from_slice(values);
    v
}

/// Gives a buffer back for the next `with_room` or `take` on this thread (one with less
/// room than a little one's to `malloc`).
pub fn give(v: Vec<f32>) {
    let kept = match v.capacity() {
        c if c < SMALL => return,
        SMALL => &LITTLE,
        _ => &SPARE,
    };
    kept.with(|s| {
        let mut s = s.borrow_mut();
        if s.len() < KEPT {
            s.push(v);
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_buffer_given_back_is_handed_out_again() {
        let v = copy(&[1.0; SMALL * 2]);
        let at = v.as_ptr();
        give(v);
        let w = take(SMALL);
        assert_eq!((w.as_ptr(), w.len()), (at, SMALL));
        assert_eq!(w[SMALL - 1], 1.0, "what its last use left");
        give(w);
        assert!(with_room(SMALL).is_empty());
        assert_eq!(zeros(4), vec![0.0; 4]);
    }

    #[test]
    fn a_little_buffer_comes_back_for_little_ones_only() {
        let v = with_room(3);
        assert_eq!(v.capacity(), SMALL);
        let at = v.as_ptr();
        give(v);
        let plane = take(2 * SMALL);
        assert_ne!(plane.as_ptr(), at, "a grid's plane is no little one");
        let w = take(5);
        assert_eq!((w.as_ptr(), w.len()), (at, 5));
        give(plane);
        give(w);
    }

    #[test]
    fn a_buffer_with_less_room_than_a_little_one_is_not_kept() {
        let kept = || LITTLE.with(|s| s.borrow().len()) + SPARE.with(|s| s.borrow().len());
        let before = kept();
        give(Vec::with_capacity(3));
        assert_eq!(kept(), before);
    }
}
