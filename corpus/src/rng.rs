//! The corpus's random numbers: SplitMix64 (Steele, Lea and Flood 2014), and
//! the few f32 draws the generators need, each exact or correctly rounded so
//! that every target draws the same values.

// Each family uses some of these draws; with a family's feature off, its
// draws go unused.
#![cfg_attr(
    not(all(
        feature = "sphere",
        feature = "plane",
        feature = "triangle",
        feature = "box",
        feature = "slab",
        feature = "kdop",
        feature = "mesh",
        feature = "polygon",
        feature = "polyhedron",
        feature = "oriented_box",
        feature = "csg"
    )),
    allow(dead_code)
)]

use rayhit::glam::Vec3;
use rayhit::math::{self, Libm};

/// SplitMix64's increment, 2⁶⁴/φ.
const GOLDEN: u64 = 0x9e37_79b9_7f4a_7c15;

/// SplitMix64's output function, a bijective mix of 64 bits.
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// 2^e for a normal exponent, built from its bits (exact; no `powi`, which
/// `core` lacks).
pub(crate) const fn pow2(e: i32) -> f32 {
    assert!(-126 <= e && e <= 127);
    f32::from_bits(((e + 127) as u32) << 23)
}

/// A SplitMix64 stream.
pub(crate) struct Rng(u64);

impl Rng {
    /// The stream of query `index` of the family seeded `seed`. The start is
    /// mixed, not `seed + index·GOLDEN`: that would make query i + 1's
    /// stream query i's shifted by one draw.
    pub(crate) fn new(seed: u64, index: u32) -> Rng {
        Rng(mix(seed ^ u64::from(index).wrapping_mul(GOLDEN)))
    }

    /// The next 32 bits (the high half of the next 64).
    pub(crate) fn u32(&mut self) -> u32 {
        self.0 = self.0.wrapping_add(GOLDEN);
        (mix(self.0) >> 32) as u32
    }

    /// An integer in [0, n), by a multiply-shift (bias below 2⁻²⁴ for the
    /// small n used here).
    pub(crate) fn below(&mut self, n: u32) -> u32 {
        ((u64::from(self.u32()) * u64::from(n)) >> 32) as u32
    }

    /// Whether a coin with probability `num`/`den` came up.
    pub(crate) fn chance(&mut self, num: u32, den: u32) -> bool {
        self.below(den) < num
    }

    /// A value in [0, 1) on the grid k·2⁻²⁴ (exact).
    pub(crate) fn unit(&mut self) -> f32 {
        (self.u32() >> 8) as f32 * (1.0 / 16_777_216.0)
    }

    /// A value in [−1, 1) on the grid k·2⁻²³ (exact).
    pub(crate) fn signed(&mut self) -> f32 {
        2.0 * self.unit() - 1.0
    }

    /// 2^e for e uniform in [lo, hi).
    pub(crate) fn pow2(&mut self, lo: i32, hi: i32) -> f32 {
        pow2(lo + self.below((hi - lo) as u32) as i32)
    }

    /// A value in [2^lo, 2^hi), uniform in its logarithm to within the
    /// linear spread inside each octave.
    pub(crate) fn log_uniform(&mut self, lo: i32, hi: i32) -> f32 {
        self.pow2(lo, hi) * (1.0 + self.unit())
    }

    /// A point of the cube [−1, 1)³.
    pub(crate) fn cube(&mut self) -> Vec3 {
        Vec3::new(self.signed(), self.signed(), self.signed())
    }

    /// A direction (not unit, not isotropic): a cube point, kept away from
    /// zero.
    pub(crate) fn direction(&mut self) -> Vec3 {
        let v = self.cube();
        if math::max_abs(v) < 1.0 / 16.0 {
            Vec3::new(1.0, v.y, v.z)
        } else {
            v
        }
    }

    /// A unit direction, normalised by rayhit (correctly rounded steps only).
    pub(crate) fn unit_vector(&mut self) -> Vec3 {
        let v = self.direction();
        math::unit_vector::<Libm>(v).unwrap_or(Vec3::X)
    }

    /// A unit vector perpendicular to `axis` (to within rounding).
    pub(crate) fn perpendicular(&mut self, axis: Vec3) -> Vec3 {
        let v = axis.cross(self.direction());
        math::unit_vector::<Libm>(v).unwrap_or_else(|| axis.any_orthonormal_vector())
    }
}

/// `Ray::new`, or a ray along +z if the direction rounded to zero.
pub(crate) fn ray_or_axis(origin: Vec3, direction: Vec3) -> rayhit::Ray {
    rayhit::Ray::new(origin, direction)
        .or_else(|_| rayhit::Ray::new(origin, Vec3::Z))
        .or_else(|_| rayhit::Ray::new(Vec3::ZERO, Vec3::Z))
        .unwrap_or_else(|_| unreachable!("the z axis is a valid ray"))
}
