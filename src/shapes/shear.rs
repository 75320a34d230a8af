//! The ray-aligned frame shared by the watertight triangle and polygon
//! tests (Woop, Benthin and Wald 2013; [`crate::shapes::triangle`], steps
//! 1–4): the ray becomes the +z axis by a permutation and a shear, and the
//! side of a sheared edge on which the ray passes gets its exact sign, with
//! exact zeros broken by one fixed perturbation of the ray.
//!
//! Every surface that decides "inside" from these signs decides shared
//! edges and vertices identically: a vertex's sheared coordinates depend
//! only on the vertex and the ray, the edge function of q → p is exactly
//! the negation of that of p → q, and the tie-break moves the ray to the
//! same point (−ε, ε²) of the sheared plane for every surface. So a closed
//! mesh of triangles and polygons, mixed, is watertight as a whole.

use crate::math;
use crate::ray::Ray;
use glam::Vec3;

/// Which ray component becomes z (step 1), and which x and y: three
/// indices into [x, y, z], each below 3.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Axes {
    pub(crate) kx: usize,
    pub(crate) ky: usize,
    pub(crate) kz: usize,
}

impl Axes {
    /// The components of v in the permuted order (kx, ky, kz). Selected by
    /// index, not by a match: the axes change from ray to ray, and a branch
    /// per vertex that the predictor cannot learn cost a third of the test.
    /// The `% 3` lets the compiler see that the indices are in range, so no
    /// bounds check (and no panic path) is emitted.
    #[inline]
    pub(crate) fn permute(self, v: Vec3) -> (f32, f32, f32) {
        let a = [v.x, v.y, v.z];
        (a[self.kx % 3], a[self.ky % 3], a[self.kz % 3])
    }
}

/// A ray prepared for the robust test (steps 1 and 2's shear factors):
/// computed once and shared by every triangle the ray meets.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ShearedRay {
    pub(crate) origin: Vec3,
    pub(crate) axes: Axes,
    pub(crate) sx: f32,
    pub(crate) sy: f32,
    // The depths and d_kz are the triangle's (its t interpolates them); the
    // polygon takes t from its plane.
    #[cfg_attr(not(feature = "triangle"), allow(dead_code))]
    pub(crate) dz: f32,
    /// 1/d_kz, rounded.
    #[cfg_attr(not(feature = "triangle"), allow(dead_code))]
    pub(crate) inv_dz: f32,
}

/// A vertex translated to the ray origin, permuted and sheared (step 2).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Sheared {
    pub(crate) x: f32,
    pub(crate) y: f32,
    #[cfg_attr(not(feature = "triangle"), allow(dead_code))]
    pub(crate) z: f32,
}

/// The sign of an edge function, −1, 0 or +1 (0 only for an edge seen
/// end-on).
pub(crate) type Sign = i8;

#[inline]
pub(crate) fn sign_of(x: f32) -> Sign {
    if x > 0.0 {
        1
    } else if x < 0.0 {
        -1
    } else {
        0
    }
}

/// The exact product a·b as fl(a·b) + error, with the operands in a fixed
/// order (by bit pattern), so that the result does not depend on which
/// triangle asks even where a partial product underflows.
#[inline]
fn ordered_product(a: f32, b: f32) -> (f32, f32) {
    if a.to_bits() <= b.to_bits() {
        math::two_product(a, b)
    } else {
        math::two_product(b, a)
    }
}

/// The edge function of the directed edge p → q at the ray (step 3).
#[inline]
pub(crate) fn edge(p: Sheared, q: Sheared) -> f32 {
    p.x * q.y - p.y * q.x
}

/// The exact, tie-broken sign of the edge function e of p → q (step 4).
#[inline]
pub(crate) fn sign_of_edge(e: f32, p: Sheared, q: Sheared) -> Sign {
    if e != 0.0 {
        sign_of(e)
    } else {
        exact_sign(p, q)
    }
}

/// Step 4 for an f32 edge function that rounded to zero: the sign of
/// p_x·q_y − p_y·q_x exactly, and where that is zero, the sign the
/// perturbation (−ε, ε²) of the ray gives it: that of q_y − p_y, or of
/// q_x − p_x if that is zero (0 only for p = q, an edge seen end-on).
#[cold]
#[inline(never)]
fn exact_sign(p: Sheared, q: Sheared) -> Sign {
    // fl(p_x·q_y) = fl(p_y·q_x) here, so the exact difference is that of
    // the two rounding errors, and comparing them is exact.
    let (_, e1) = ordered_product(p.x, q.y);
    let (_, e2) = ordered_product(p.y, q.x);
    if e1 > e2 {
        return 1;
    }
    if e1 < e2 {
        return -1;
    }
    let dy = sign_of(q.y - p.y);
    if dy != 0 {
        return dy;
    }
    sign_of(q.x - p.x)
}

impl ShearedRay {
    /// Step 1 and the shear factors of step 2.
    #[inline]
    pub(crate) fn new(ray: &Ray) -> ShearedRay {
        let d = ray.direction();
        let (ax, ay, az) = (math::abs(d.x), math::abs(d.y), math::abs(d.z));
        // pbrt's MaxComponentIndex: ties go to the later axis.
        let kz = if ax > ay {
            if ax > az {
                0
            } else {
                2
            }
        } else if ay > az {
            1
        } else {
            2
        };
        let (kx, ky) = ((kz + 1) % 3, (kz + 2) % 3);
        let negative = [d.x, d.y, d.z][kz] < 0.0;
        let axes = if negative {
            Axes { kx: ky, ky: kx, kz }
        } else {
            Axes { kx, ky, kz }
        };
        let (dx, dy, dz) = axes.permute(d);
        // |d_kz| ≥ 1/√3 for a unit d, so |S| ≤ 1; one reciprocal serves
        // both (S is then within 2u of the quotient, which δx allows for).
        let inv_dz = 1.0 / dz;
        ShearedRay {
            origin: ray.origin(),
            axes,
            sx: -dx * inv_dz,
            sy: -dy * inv_dz,
            dz,
            inv_dz,
        }
    }

    /// Step 2 for one vertex.
    #[inline]
    pub(crate) fn shear(&self, v: Vec3) -> Sheared {
        let (px, py, pz) = self.axes.permute(v - self.origin);
        Sheared {
            x: px + self.sx * pz,
            y: py + self.sy * pz,
            z: pz,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reversed_edges_negate_exactly() {
        let p = Sheared {
            x: 0.1,
            y: 0.3,
            z: 1.0,
        };
        let q = Sheared {
            x: 0.2,
            y: 0.6,
            z: 1.0,
        };
        let (a, b) = (edge(p, q), edge(q, p));
        let (sa, sb) = (sign_of_edge(a, p, q), sign_of_edge(b, q, p));
        assert_eq!(a, -b);
        assert_eq!(sa, -sb);
        assert_ne!(sa, 0);
    }

    #[test]
    fn exact_zero_ties_by_the_perturbation() {
        // Collinear with the origin exactly: the tie goes by q_y − p_y.
        let p = Sheared {
            x: 1.0,
            y: 2.0,
            z: 1.0,
        };
        let q = Sheared {
            x: 2.0,
            y: 4.0,
            z: 1.0,
        };
        assert_eq!((edge(p, q), exact_sign(p, q)), (0.0, 1));
        assert_eq!((edge(q, p), exact_sign(q, p)), (0.0, -1));
        // Horizontal: by q_x − p_x.
        let (p, q) = (
            Sheared {
                x: -1.0,
                y: 0.0,
                z: 1.0,
            },
            Sheared {
                x: 3.0,
                y: 0.0,
                z: 1.0,
            },
        );
        assert_eq!(exact_sign(p, q), 1);
        assert_eq!(exact_sign(q, p), -1);
        // End-on: no sign.
        assert_eq!(exact_sign(p, p), 0);
    }

    #[test]
    fn rounded_zero_gets_the_exact_sign() {
        // (1 + 2⁻¹²)² and 1 + 2⁻¹¹ round to the same f32, but differ by 2⁻²⁴.
        let a = 1.0 + 1.0 / 4096.0;
        let p = Sheared {
            x: a,
            y: 1.0,
            z: 1.0,
        };
        let q = Sheared {
            x: 1.0 + 1.0 / 2048.0,
            y: a,
            z: 1.0,
        };
        assert_eq!(edge(p, q), 0.0);
        assert_eq!(sign_of_edge(0.0, p, q), 1);
        assert_eq!(sign_of_edge(0.0, q, p), -1);
    }
}
