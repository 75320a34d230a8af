//! The triangle v₀ v₁ v₂ (closed: edges and vertices included), its winding
//! normal n = (v₁ − v₀) × (v₂ − v₀), the seeded test cases of the triangle
//! report, and their [`Case`] impl.
//!
//! # Method
//!
//! Independent of the core's sheared edge functions: the line `o + s·D` (the
//! exact f32 direction D, not normalised) is tested against each edge by the
//! sign of a Plücker-style triple product, and meets the plane by the classic
//! level quotient, all in double-double from the exact f32 inputs:
//!
//! 1. aᵢ = vᵢ − o, each component an exact double-double (TwoSum of two
//!    f32 values widened to f64).
//! 2. Wᵢ = D·(a_j × a_k) for (i, j, k) cyclic: six times the signed volume of
//!    the tetrahedron (o, o + D, v_j, v_k), i.e. on which side of the edge
//!    v_j v_k the line passes. Each product of double-doubles has a relative
//!    error below 7u² (u = 2⁻⁵³), so a sign is wrong only when |Wᵢ| is below
//!    about 2⁻¹⁰⁰ of the magnitudes it is summed from, 10⁻²⁰ f32 ULPs of
//!    the ray's position.
//! 3. The line meets the closed triangle when the three Wᵢ have no two of
//!    opposite signs and D·n ≠ 0 (a ray in the triangle's plane is a miss);
//!    the barycentrics are bᵢ = Wᵢ/ΣWᵢ.
//! 4. s = n·a₀/(n·D), with n in double-double (exact to 2⁻¹⁰⁴ relative) and
//!    the quotient in double-double; t = s·|D|, the only f64 roundings being
//!    |D|'s and the last product's: t is within about 2u relative of the
//!    exact t for the f32 inputs.
//! 5. `entering` is D·n < 0: the ray crosses against the winding's normal.

use crate::conditioning::PERTURBATION_ULPS;
use crate::dd::{norm, two_sum, Dd};
use crate::hit::RefHit;
use crate::measure::{reference_t, truths_with, Case, Truth, TRIANGLE_PERTURBATIONS};
use crate::ray::ExactRay;
use crate::ulp::{f32_spacing, step_f32};
use crate::vec3::{add, cross as cross64, dot as dot64, scale_vec, sub, to_f32};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

/// A double-double 3-vector.
type V3 = [Dd; 3];

/// a − b exactly, per component.
fn diff(a: [f32; 3], b: [f32; 3]) -> V3 {
    [0, 1, 2].map(|i| two_sum(f64::from(a[i]), -f64::from(b[i])))
}

fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn dot(a: V3, b: V3) -> Dd {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn dot_f64(a: V3, d: [f64; 3]) -> Dd {
    a[0].mul_f64(d[0]) + a[1].mul_f64(d[1]) + a[2].mul_f64(d[2])
}

/// The winding normal (v₁ − v₀) × (v₂ − v₀) in double-double.
fn winding_normal(v: &[[f32; 3]; 3]) -> V3 {
    cross(diff(v[1], v[0]), diff(v[2], v[0]))
}

/// Whether the vertices are finite and span a triangle of non-zero area.
fn valid(v: &[[f32; 3]; 3]) -> bool {
    v.iter().flatten().all(|x| x.is_finite()) && winding_normal(v).iter().any(|c| c.signum() != 0.0)
}

/// The unit winding normal in f64.
pub fn unit_normal(v: &[[f32; 3]; 3]) -> [f64; 3] {
    let n = winding_normal(v).map(Dd::to_f64);
    let len = norm(n);
    n.map(|x| x / len)
}

/// A crossing of the closed triangle and its barycentrics (weights of v₀,
/// v₁, v₂, summing to 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefTriangleHit {
    /// t, the unit winding normal and whether the ray goes against it.
    pub hit: RefHit,
    /// The weights of the vertices at the crossing.
    pub barycentrics: [f64; 3],
}

/// The crossing of the line with the closed triangle, at any t (steps 1–5),
/// or `None` for a miss, a ray in the triangle's plane, or invalid input.
pub fn crossing(origin: [f32; 3], direction: [f32; 3], v: [[f32; 3]; 3]) -> Option<RefTriangleHit> {
    let ray = ExactRay::from_f32(origin, direction)?;
    if !valid(&v) {
        return None;
    }
    // 1–2.
    let a = v.map(|p| diff(p, origin));
    let w = [
        dot_f64(cross(a[1], a[2]), ray.dir),
        dot_f64(cross(a[2], a[0]), ray.dir),
        dot_f64(cross(a[0], a[1]), ray.dir),
    ];
    // 3.
    let signs = w.map(Dd::signum);
    if signs.contains(&1.0) && signs.contains(&-1.0) {
        return None;
    }
    let n = winding_normal(&v);
    let rate = dot_f64(n, ray.dir);
    if rate.signum() == 0.0 {
        return None;
    }
    let total = w[0] + w[1] + w[2];
    let barycentrics = w.map(|x| (x / total).to_f64());
    // 4.
    let s = dot(n, a[0]) / rate;
    let t = s.mul_f64(ray.len).to_f64();
    Some(RefTriangleHit {
        hit: RefHit {
            t,
            normal: unit_normal(&v),
            entering: rate.signum() < 0.0,
        },
        barycentrics,
    })
}

/// The crossing with `t_min < t < t_max` (open range), or `None`.
pub fn closest_hit(
    origin: [f32; 3],
    direction: [f32; 3],
    vertices: [[f32; 3]; 3],
    t_min: f64,
    t_max: f64,
) -> Option<RefHit> {
    crossing(origin, direction, vertices)
        .map(|c| c.hit)
        .filter(|h| t_min < h.t && h.t < t_max)
}

/// The distance from `point` to the triangle's plane, within a few f64 ULPs
/// (the level n·(p − v₀) in double-double). NaN for invalid vertices or a
/// non-finite point.
pub fn distance_to_plane(point: [f64; 3], v: [[f32; 3]; 3]) -> f64 {
    if !valid(&v) || !point.iter().all(|x| x.is_finite()) {
        return f64::NAN;
    }
    let n = winding_normal(&v);
    let rel = [0, 1, 2].map(|i| two_sum(point[i], -f64::from(v[0][i])));
    dot(n, rel).to_f64().abs() / norm(n.map(Dd::to_f64))
}

/// The barycentrics of the projection of `point` onto the triangle's plane
/// (weights of v₀, v₁, v₂, summing to 1): all in [0, 1] when the point lies
/// over the closed triangle. NaN for invalid input.
pub fn barycentrics_of(point: [f64; 3], v: [[f32; 3]; 3]) -> [f64; 3] {
    if !valid(&v) || !point.iter().all(|x| x.is_finite()) {
        return [f64::NAN; 3];
    }
    let n = winding_normal(&v);
    let p = |x: [f32; 3]| [0, 1, 2].map(|i| two_sum(f64::from(x[i]), -point[i]));
    let a = v.map(p);
    // The signed areas of (point, v_j, v_k) along n.
    let w = [
        dot(cross(a[1], a[2]), n),
        dot(cross(a[2], a[0]), n),
        dot(cross(a[0], a[1]), n),
    ];
    let total = w[0] + w[1] + w[2];
    w.map(|x| (x / total).to_f64())
}

/// A ray and a triangle, as the f32 values a user passes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriangleCase {
    /// The ray's origin.
    pub origin: [f32; 3],
    /// The ray's direction (nonzero, not normalised).
    pub direction: [f32; 3],
    /// The vertices v₀, v₁, v₂.
    pub vertices: [[f32; 3]; 3],
}

impl TriangleCase {
    /// The fifteen inputs: origin, direction, v₀, v₁, v₂.
    pub fn inputs(&self) -> [f32; 15] {
        let mut out = [0.0; 15];
        let parts = [
            self.origin,
            self.direction,
            self.vertices[0],
            self.vertices[1],
            self.vertices[2],
        ];
        for (k, p) in parts.iter().enumerate() {
            out[3 * k..3 * k + 3].copy_from_slice(p);
        }
        out
    }

    /// The inverse of [`inputs`](Self::inputs).
    ///
    /// # Panics
    ///
    /// If `inputs` does not hold exactly fifteen values.
    pub fn from_inputs(inputs: &[f32]) -> TriangleCase {
        assert_eq!(inputs.len(), 15, "a triangle case has 15 inputs");
        let v = |i: usize| [inputs[i], inputs[i + 1], inputs[i + 2]];
        TriangleCase {
            origin: v(0),
            direction: v(3),
            vertices: [v(6), v(9), v(12)],
        }
    }
}

impl Case for TriangleCase {
    fn inputs(&self) -> Vec<f32> {
        TriangleCase::inputs(self).to_vec()
    }
    fn from_inputs(inputs: &[f32]) -> Self {
        TriangleCase::from_inputs(inputs)
    }
    fn reference(&self, t_min: f64, t_max: f64) -> Option<RefHit> {
        closest_hit(self.origin, self.direction, self.vertices, t_min, t_max)
    }
}

/// The [`Truth`] of every case, with the triangle's conditioning test: the
/// report's ±2-ULP random perturbations ([`TRIANGLE_PERTURBATIONS`] of
/// them), and eight directed ones ([`is_fragile_towards_corners`]).
pub fn truths(cases: &[TriangleCase], seed: u64) -> Vec<Truth> {
    let mut all = truths_with(cases, seed, TRIANGLE_PERTURBATIONS);
    for (truth, case) in all.iter_mut().zip(cases) {
        truth.ill_conditioned = truth.ill_conditioned || is_fragile_towards_corners(case);
    }
    all
}

/// Whether moving every input by exactly ±2 ULPs, with the signs chosen to
/// push the ray's crossing of the triangle's plane towards (or away from)
/// each vertex and the centroid, flips hit/miss or moves t by more than 16
/// ULPs: eight perturbations of the same size as the report's random ones.
///
/// Why: a ray passing just beside a corner is fragile only towards the
/// corner's wedge, and far away (D/r ≥ 10⁴) an oblique triangle projects to
/// not much more than the ±2-ULP perturbations move the ray (about 4u·D):
/// random sign patterns land on such small targets rarely. A push towards
/// the triangle finds those it does not jump over. (A triangle that
/// projects to less than the push itself is jumped over by every ±2-ULP
/// perturbation, so no test of that size can call a ray beside it
/// ill-conditioned, although the rounding of a unit direction, half an ULP,
/// can put the ray on it: tests/triangle.rs counts those rays.)
pub fn is_fragile_towards_corners(case: &TriangleCase) -> bool {
    let inputs = case.inputs();
    let base = reference_t::<TriangleCase>(&inputs);
    let (o, d) = (case.origin.map(f64::from), case.direction.map(f64::from));
    // Where the line meets the plane (s = 1 if the plane is parallel).
    let n = winding_normal(&case.vertices).map(Dd::to_f64);
    let v = v64(&case.vertices);
    let rate = dot64(n, d);
    let s = if rate != 0.0 {
        dot64(n, sub(v[0], o)) / rate
    } else {
        1.0
    };
    let q = add(o, scale_vec(s, d));
    let centroid = scale_vec(1.0 / 3.0, add(add(v[0], v[1]), v[2]));
    for goal in [v[0], v[1], v[2], centroid] {
        let towards = sub(goal, q);
        for sign in [1, -1] {
            // Origin and direction move the crossing along `towards` (for
            // s > 0), the vertices against it.
            let step = |x: f32, w: f64, k: i32| {
                let dir = if w > 0.0 { k } else { -k };
                step_f32(x, dir * PERTURBATION_ULPS)
            };
            let k = if s >= 0.0 { sign } else { -sign };
            let mut moved = inputs;
            for i in 0..3 {
                moved[i] = step(inputs[i], towards[i], k);
                moved[3 + i] = step(inputs[3 + i], towards[i], k);
                for j in 0..3 {
                    moved[6 + 3 * j + i] = step(inputs[6 + 3 * j + i], towards[i], -k);
                }
            }
            let fragile = match (base, reference_t::<TriangleCase>(&moved)) {
                (None, None) => false,
                (Some(t), Some(m)) => (m - t).abs() > 16.0 * f32_spacing(t) || m.is_nan(),
                _ => true,
            };
            if fragile {
                return true;
            }
        }
    }
    false
}

/// Rays toward triangles at distance-to-size ratio `scale` (the report uses
/// 1, 10², 10⁴, 10⁶).
///
/// Per case: size r log-uniform in [0.5, 2); centre c uniform in [−2, 2)³;
/// vertices c + r·uᵢ, uᵢ uniform on the unit sphere (redrawn until the
/// smallest angle's sine is at least 0.05, so no sliver); origin at distance
/// D = scale·r·(1 + u′) from c in a direction uniform on the unit sphere (so
/// some rays graze the plane). The target, then `direction = target − origin`
/// in f32:
///
/// - 7 cases in 10: a point of the triangle scaled by 1.5 about its centroid
///   (uniform, so about 1/2.25 ≈ 44 % hit);
/// - 1 in 10: a point of an edge (rounded to f32, so just off it);
/// - 1 in 10: a point at 10⁻³·r + 2⁻¹⁶·D from a vertex. (Not the vertex
///   itself, nor within a few ULPs of the origin's magnitude of it: such a
///   ray is fragile, but the conditioning test finds that only if one of its
///   32 random perturbations lands in the triangle's wedge at the vertex,
///   which for a 30° corner fails 6 % of the time. Rays through vertices are
///   the watertightness tests' business);
/// - 1 in 10: as the first, with the direction then scaled by an exact power
///   of two 2ᵏ, k uniform in [−60, 60] (tiny and huge components).
pub fn triangle_cases(scale: f64, count: usize, seed: u64) -> Vec<TriangleCase> {
    let mut rng = Pcg64::seed_from_u64(seed);
    (0..count)
        .map(|_| {
            let radius = 0.5 * (2.0 * rng.random::<f64>()).exp2();
            let centre: [f64; 3] = [(); 3].map(|_| rng.random_range(-2.0..2.0));
            let vertices = loop {
                let v = [(); 3].map(|_| to_f32(add(centre, scale_vec(radius, sphere(&mut rng)))));
                if smallest_sine(&v) >= 0.05 {
                    break v;
                }
            };
            let w = v64(&vertices);
            let centroid = scale_vec(1.0 / 3.0, add(add(w[0], w[1]), w[2]));
            let distance = scale * radius * (1.0 + rng.random::<f64>());
            let origin = to_f32(add(centre, scale_vec(distance, sphere(&mut rng))));
            let mode = rng.random_range(0..10);
            let target = match mode {
                7 => {
                    let k = rng.random_range(0..3);
                    let lambda = rng.random::<f64>();
                    let (a, b) = (w[k], w[(k + 1) % 3]);
                    to_f32(add(a, scale_vec(lambda, sub(b, a))))
                }
                8 => {
                    let k = rng.random_range(0..3);
                    let reach = 1e-3 * radius + distance / 65536.0;
                    let nudge = scale_vec(reach, sphere(&mut rng));
                    to_f32(add(w[k], nudge))
                }
                _ => {
                    let p = in_triangle(&mut rng, &w);
                    to_f32(add(centroid, scale_vec(1.5, sub(p, centroid))))
                }
            };
            let mut direction = [0, 1, 2].map(|i| target[i] - origin[i]);
            if mode == 9 {
                let k = rng.random_range(-60..=60);
                let factor = 2f64.powi(k);
                direction = direction.map(|x| (f64::from(x) * factor) as f32);
            }
            TriangleCase {
                origin,
                direction,
                vertices,
            }
        })
        .collect()
}

/// The smallest of the sines of the three angles (1 for an equilateral
/// triangle, 0 for a degenerate one).
pub fn smallest_sine(v: &[[f32; 3]; 3]) -> f64 {
    let w = v64(v);
    let mut least = f64::INFINITY;
    for i in 0..3 {
        let a = sub(w[(i + 1) % 3], w[i]);
        let b = sub(w[(i + 2) % 3], w[i]);
        let c = cross64(a, b);
        let s = dot64(c, c).sqrt() / (dot64(a, a) * dot64(b, b)).sqrt();
        if s.is_nan() || s < least {
            least = s;
        }
    }
    if least.is_finite() {
        least
    } else {
        0.0
    }
}

/// Uniform in the triangle (the square-root trick, no trigonometry).
fn in_triangle(rng: &mut Pcg64, w: &[[f64; 3]; 3]) -> [f64; 3] {
    let r1 = rng.random::<f64>().sqrt();
    let r2 = rng.random::<f64>();
    let b = [1.0 - r1, r1 * (1.0 - r2), r1 * r2];
    [0, 1, 2].map(|i| b[0] * w[0][i] + b[1] * w[1][i] + b[2] * w[2][i])
}

/// Uniform on the unit sphere, by rejection from the cube.
fn sphere(rng: &mut Pcg64) -> [f64; 3] {
    loop {
        let p: [f64; 3] = [(); 3].map(|_| rng.random_range(-1.0..1.0));
        let l2 = dot64(p, p);
        if (1e-4..=1.0).contains(&l2) {
            return scale_vec(1.0 / l2.sqrt(), p);
        }
    }
}

fn v64(v: &[[f32; 3]; 3]) -> [[f64; 3]; 3] {
    v.map(|p| p.map(f64::from))
}

#[cfg(test)]
mod tests {
    use super::*;

    const TRI: [[f32; 3]; 3] = [[0.0, 0.0, 5.0], [4.0, 0.0, 5.0], [0.0, 4.0, 5.0]];

    #[test]
    fn head_on_hit_with_barycentrics() {
        let c = crossing([1.0, 1.0, 0.0], [0.0, 0.0, 2.0], TRI).unwrap();
        assert_eq!(c.hit.t, 5.0);
        assert_eq!(c.hit.normal, [0.0, 0.0, 1.0]);
        assert!(!c.hit.entering);
        assert_eq!(c.barycentrics, [0.5, 0.25, 0.25]);
        let c = crossing([1.0, 1.0, 10.0], [0.0, 0.0, -1.0], TRI).unwrap();
        assert!(c.hit.entering && c.hit.t == 5.0);
    }

    #[test]
    fn edges_and_vertices_are_closed_and_outside_misses() {
        assert!(crossing([2.0, 2.0, 0.0], [0.0, 0.0, 1.0], TRI).is_some());
        assert!(crossing([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], TRI).is_some());
        assert!(crossing([2.0, 2.000001, 0.0], [0.0, 0.0, 1.0], TRI).is_none());
        assert!(crossing([-0.1, 1.0, 0.0], [0.0, 0.0, 1.0], TRI).is_none());
        // In the plane: a miss.
        assert!(crossing([-1.0, 1.0, 5.0], [1.0, 0.0, 0.0], TRI).is_none());
        // Behind the origin: crossing at negative t, not a closest hit.
        let c = crossing([1.0, 1.0, 6.0], [0.0, 0.0, 1.0], TRI).unwrap();
        assert_eq!(c.hit.t, -1.0);
        assert!(closest_hit([1.0, 1.0, 6.0], [0.0, 0.0, 1.0], TRI, 0.0, f64::INFINITY).is_none());
    }

    #[test]
    fn slanted_distance_and_point_queries() {
        let d = [1.0, 1.0, 5.0];
        let c = crossing([0.0; 3], d, TRI).unwrap();
        assert!((c.hit.t - 27f64.sqrt()).abs() <= 4.0 * f64::EPSILON);
        assert_eq!(distance_to_plane([0.0, 0.0, 2.0], TRI), 3.0);
        let b = barycentrics_of([1.0, 1.0, -7.0], TRI);
        assert_eq!(b, [0.5, 0.25, 0.25]);
        assert!(distance_to_plane([0.0; 3], [[0.0; 3]; 3]).is_nan());
    }

    #[test]
    fn far_origin_keeps_its_accuracy() {
        // D/r = 10⁶: the plane level and the quotient are double-double.
        let o = [0.25, 0.5, -4.0e6];
        let c = crossing(o, [0.0, 0.0, 1.0], TRI).unwrap();
        assert_eq!(c.hit.t, 4.0e6 + 5.0);
    }

    #[test]
    fn cases_follow_their_description() {
        for scale in [1.0, 1e2, 1e4, 1e6] {
            let cases = triangle_cases(scale, 4000, 9);
            assert_eq!(cases, triangle_cases(scale, 4000, 9));
            let mut hits = 0;
            for c in &cases {
                assert!(smallest_sine(&c.vertices) >= 0.05);
                assert_eq!(TriangleCase::from_inputs(&c.inputs()), *c);
                hits += usize::from(c.reference(0.0, f64::INFINITY).is_some());
            }
            let rate = hits as f64 / cases.len() as f64;
            // About 0.42, less at 10⁶, where the near-vertex targets spread
            // to 2⁻¹⁶·D around the corner.
            assert!(
                (0.3..0.75).contains(&rate),
                "scale {scale}: hit rate {rate}"
            );
        }
    }
}
