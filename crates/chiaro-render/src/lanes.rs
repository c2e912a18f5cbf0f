//! Eight lanes of `f32` for the sampler's inner loop: a micropolygon about a pixel across
//! at 4 × 4 samples spans rows of five or six cells, one step of eight lanes where four
//! lanes took two (a quarter fewer instructions to sample `fbm_hd`). The lanes know which
//! copy of a dispatched loop they are in (`WIDE`, as `cpu::dispatched!` passes it): the
//! AVX2 copy works on them with the processor's 256-bit instructions, the baseline copy
//! with `wide`'s eight lanes, two halves of the baseline's 128-bit ones. `wide` alone
//! cannot serve both: its eight lanes are halves unless the whole build targets AVX,
//! which the released program cannot (it runs on the x86-64 baseline); and plain arrays,
//! left to the optimiser in the AVX2 copy, were split into pairs and shuffled.

use std::ops::{Add, BitAnd, BitOr, Mul, Not, Sub};

use wide::f32x8;

/// Cells the sampler tests at once.
pub const LANES: usize = 8;

/// The lanes as the processor holds them.
#[cfg(target_arch = "x86_64")]
type Repr = std::arch::x86_64::__m256;
#[cfg(not(target_arch = "x86_64"))]
type Repr = f32x8;

/// The processor's lanes at any address, for `F8::store`.
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy)]
#[repr(C, packed)]
struct Unaligned(Repr);

/// A number in each of `LANES` lanes.
#[derive(Clone, Copy)]
pub struct F8<const WIDE: bool>(Repr);

/// A yes or no in each lane, as a number whose bits are all ones or all zeros (what the
/// processor's compares give).
#[derive(Clone, Copy)]
pub struct M8<const WIDE: bool>(Repr);

/// `$wide` (AVX intrinsics, unsafe) in the AVX2 copy, `$here` elsewhere.
macro_rules! choose {
    ($wide:expr, $here:expr) => {{
        #[cfg(target_arch = "x86_64")]
        if WIDE {
            #[allow(unused_imports)]
            use std::arch::x86_64::*;
            // SAFETY: `WIDE` is true only in code `dispatched!` compiled for AVX2 and
            // FMA, run only where the processor has them.
            #[allow(unused_unsafe)]
            return unsafe { $wide };
        }
        $here
    }};
}

/// The lanes as `wide` has them, for the baseline copy.
#[inline(always)]
fn w(r: Repr) -> f32x8 {
    bytemuck::cast(r)
}

/// `wide`'s lanes as the processor holds them.
#[inline(always)]
fn r(v: f32x8) -> Repr {
    bytemuck::cast(v)
}

impl<const WIDE: bool> Add for F8<WIDE> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        choose!(F8(_mm256_add_ps(self.0, o.0)), F8(r(w(self.0) + w(o.0))))
    }
}

impl<const WIDE: bool> Sub for F8<WIDE> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        choose!(F8(_mm256_sub_ps(self.0, o.0)), F8(r(w(self.0) - w(o.0))))
    }
}

impl<const WIDE: bool> Mul for F8<WIDE> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        choose!(F8(_mm256_mul_ps(self.0, o.0)), F8(r(w(self.0) * w(o.0))))
    }
}

impl<const WIDE: bool> BitAnd for M8<WIDE> {
    type Output = Self;
    #[inline(always)]
    fn bitand(self, o: Self) -> Self {
        choose!(M8(_mm256_and_ps(self.0, o.0)), M8(r(w(self.0) & w(o.0))))
    }
}

impl<const WIDE: bool> BitOr for M8<WIDE> {
    type Output = Self;
    #[inline(always)]
    fn bitor(self, o: Self) -> Self {
        choose!(M8(_mm256_or_ps(self.0, o.0)), M8(r(w(self.0) | w(o.0))))
    }
}

impl<const WIDE: bool> Not for M8<WIDE> {
    type Output = Self;
    #[inline(always)]
    fn not(self) -> Self {
        choose!(
            M8(_mm256_xor_ps(
                self.0,
                _mm256_castsi256_ps(_mm256_set1_epi32(-1))
            )),
            M8(r(!w(self.0)))
        )
    }
}

impl<const WIDE: bool> F8<WIDE> {
    #[inline(always)]
    pub fn splat(x: f32) -> Self {
        choose!(F8(_mm256_set1_ps(x)), F8(r(f32x8::splat(x))))
    }

    #[inline(always)]
    pub fn from_array(a: [f32; LANES]) -> Self {
        F8(bytemuck::cast(a))
    }

    #[inline(always)]
    pub fn to_array(self) -> [f32; LANES] {
        bytemuck::cast(self.0)
    }

    /// `a` in the first half of the lanes, `b` in the second: a weight for each of two
    /// cells of four channels side by side (the filter's), kept as two numbers rather
    /// than eight, so a frame's weights fit the first-level cache.
    #[inline(always)]
    pub fn halves([a, b]: [f32; 2]) -> Self {
        choose!(
            F8(_mm256_permutevar8x32_ps(
                _mm256_castps128_ps256(_mm_castpd_ps(_mm_load_sd([a, b].as_ptr().cast::<f64>()))),
                _mm256_setr_epi32(0, 0, 0, 0, 1, 1, 1, 1)
            )),
            F8::from_array([a, a, a, a, b, b, b, b])
        )
    }

    /// The first `LANES` numbers of `v`.
    #[inline(always)]
    pub fn load(v: &[f32]) -> Self {
        let v: &[f32; LANES] = v[..LANES].try_into().expect("LANES numbers");
        choose!(F8(_mm256_loadu_ps(v.as_ptr())), F8::from_array(*v))
    }

    /// The `LANES` numbers of `v` from `at` on, unchecked: for a loop whose places were
    /// checked once before it (the filter's, where four checks a step were half its
    /// instructions).
    ///
    /// # Safety
    /// `at + LANES <= v.len()`.
    #[inline(always)]
    pub unsafe fn load_unchecked(v: &[f32], at: usize) -> Self {
        debug_assert!(at + LANES <= v.len());
        // SAFETY: the caller's promise; the pointer is read unaligned.
        let p = unsafe { v.as_ptr().add(at) };
        choose!(
            F8(_mm256_loadu_ps(p)),
            F8::from_array(unsafe { p.cast::<[f32; LANES]>().read_unaligned() })
        )
    }

    /// Writes the lanes over the first `LANES` numbers of `v`. The AVX2 copy's store is
    /// volatile: a plain one of lanes picked from what `v` held, the optimiser made a
    /// masked store (`vmaskmovps`), which AMD's Zen 3 runs at one per dozen cycles, a
    /// fifth of the time of `fbm_hd`'s sampling.
    #[inline(always)]
    pub fn store(self, v: &mut [f32]) {
        let v = &mut v[..LANES];
        choose!(
            std::ptr::write_volatile(v.as_mut_ptr().cast::<Unaligned>(), Unaligned(self.0)),
            v.copy_from_slice(&self.to_array())
        )
    }

    /// `store` at `at`, unchecked, as `load_unchecked` loads.
    ///
    /// # Safety
    /// `at + LANES <= v.len()`.
    #[inline(always)]
    pub unsafe fn store_unchecked(self, v: &mut [f32], at: usize) {
        debug_assert!(at + LANES <= v.len());
        // SAFETY: the caller's promise; written as `store` writes.
        let p = unsafe { v.as_mut_ptr().add(at) };
        choose!(
            std::ptr::write_volatile(p.cast::<Unaligned>(), Unaligned(self.0)),
            unsafe { p.cast::<[f32; LANES]>().write_unaligned(self.to_array()) }
        )
    }

    #[inline(always)]
    pub fn lt(self, o: Self) -> M8<WIDE> {
        choose!(
            M8(_mm256_cmp_ps::<_CMP_LT_OQ>(self.0, o.0)),
            M8(r(w(self.0).simd_lt(w(o.0))))
        )
    }

    #[inline(always)]
    pub fn ge(self, o: Self) -> M8<WIDE> {
        choose!(
            M8(_mm256_cmp_ps::<_CMP_GE_OQ>(self.0, o.0)),
            M8(r(w(self.0).simd_ge(w(o.0))))
        )
    }

    #[inline(always)]
    pub fn eq(self, o: Self) -> M8<WIDE> {
        choose!(
            M8(_mm256_cmp_ps::<_CMP_EQ_OQ>(self.0, o.0)),
            M8(r(w(self.0).simd_eq(w(o.0))))
        )
    }
}

impl<const WIDE: bool> M8<WIDE> {
    /// `self ? a : b` in each lane.
    #[inline(always)]
    pub fn pick(self, a: F8<WIDE>, b: F8<WIDE>) -> F8<WIDE> {
        choose!(
            F8(_mm256_blendv_ps(b.0, a.0, self.0)),
            F8(r(w(self.0).select(w(a.0), w(b.0))))
        )
    }

    /// A bit per lane, the first lane's lowest.
    #[inline(always)]
    pub fn bits(self) -> u32 {
        choose!(_mm256_movemask_ps(self.0) as u32, w(self.0).to_bitmask())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What the tests ask of both copies: picks, bits and the arithmetic.
    fn check<const WIDE: bool>() {
        let a = F8::<WIDE>::from_array([0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0]);
        let b = F8::splat(3.5);
        let m = a.lt(b) | a.eq(F8::splat(6.0));
        let want = [0.0, 1.0, 2.0, 3.0, 3.5, 3.5, 6.0, 3.5];
        assert_eq!(m.pick(a, b).to_array(), want);
        assert_eq!(m.bits(), 0b0100_1111);
        assert_eq!((!m & a.ge(F8::splat(5.0))).bits(), 0b1010_0000);
        let (sum, less, times) = (a + b, a - b, a * b);
        for i in 0..LANES {
            let (x, y) = (a.to_array()[i], 3.5);
            assert_eq!(sum.to_array()[i], x + y);
            assert_eq!(less.to_array()[i], x - y);
            assert_eq!(times.to_array()[i], x * y);
        }
        assert_eq!(
            F8::<WIDE>::halves([1.5, -2.0]).to_array(),
            [1.5, 1.5, 1.5, 1.5, -2.0, -2.0, -2.0, -2.0]
        );
        let mut v = [9.0; LANES + 1];
        F8::<WIDE>::load(&want).store(&mut v[1..]);
        assert_eq!(v[0], 9.0);
        assert_eq!(&v[1..], &want);
    }

    #[test]
    fn both_copies_of_the_lanes_work_alike() {
        check::<false>();
        #[cfg(target_arch = "x86_64")]
        if crate::cpu::avx2() {
            // SAFETY: the processor has AVX2 and FMA.
            unsafe { wide() };
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn wide() {
        check::<true>();
    }
}
