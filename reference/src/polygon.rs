//! The planar polygon v₀ … vₙ₋₁ (closed: edges and vertices included, filled
//! by the non-zero winding rule), its plane, the seeded test cases of the
//! polygon report, and their [`Case`] impl.
//!
//! # The plane
//!
//! The plane is the one the core defines: Newell's normal
//! N = Σ pᵢ × pᵢ₊₁ (pᵢ = vᵢ − v₀, twice the vector area) through the centroid
//! of the vertices c = Σ vᵢ / n; for planar vertices that is their plane,
//! and for f32 vertices off it by their rounding it is a fixed choice both
//! sides make.
//!
//! # Method
//!
//! Independent of the core's sheared frame: everything in double-double
//! from the exact f32 inputs, for the line o + s·D (the exact f32 direction,
//! not normalised).
//!
//! 1. aᵢ = vᵢ − o, exact double-doubles.
//! 2. **Inside**, by the winding number of the line around the polygon, seen
//!    along D: the half-plane bounded by the line is {λD + μf, μ > 0} for the
//!    coordinate axis f along D's smallest component; its plane has the
//!    normal g = D × f, which is exact in f64 (its components are ±Dᵢ or
//!    0). The edge aᵢ → aⱼ crosses that plane iff (g·aᵢ > 0) ≠ (g·aⱼ > 0),
//!    and crosses the half-plane (rather than its mirror) on the side given
//!    by the triple product Wᵢⱼ = D·(aᵢ × aⱼ) (the Plücker side of the edge's
//!    line): upward with W > 0 adds 1, downward with W < 0 subtracts 1,
//!    W = 0 (the line meets the edge) is inside outright. Each sign is of a
//!    double-double value with relative error below about 2⁻¹⁰⁰, so it is
//!    wrong only within 10⁻²⁰ f32 ULPs of an edge.
//! 3. The line meets the polygon when the winding number is not 0, or it
//!    meets an edge, and N·D ≠ 0 (a ray in the plane is a miss).
//! 4. s = (N·a₀ + h)/(N·D), h = N·(c − v₀) = Σ N·pᵢ / n, all double-double;
//!    t = s·|D| (f64 roundings: |D|'s and the last product's), within about
//!    2u relative of the exact t for the f32 inputs.
//! 5. `entering` is N·D < 0: the ray crosses against the winding's normal.

use crate::conditioning::PERTURBATION_ULPS;
use crate::dd::{norm, two_sum, Dd};
use crate::hit::RefHit;
use crate::measure::{reference_t, truths_with, Case, Truth};
use crate::ray::ExactRay;
use crate::ulp::{f32_spacing, step_f32};
use crate::vec3::{add, cross as cross64, dot as dot64, scale_vec, sub, to_f32};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

/// A double-double 3-vector.
type V3 = [Dd; 3];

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

/// The plane: Newell's N and h = N·(c − v₀), or `None` for fewer than 3
/// vertices, non-finite ones, or N = 0.
fn plane(v: &[[f32; 3]]) -> Option<(V3, Dd)> {
    if v.len() < 3 || !v.iter().flatten().all(|x| x.is_finite()) {
        return None;
    }
    let p: Vec<V3> = v.iter().map(|q| diff(*q, v[0])).collect();
    let zero = Dd::from_f64(0.0);
    let mut n = [zero; 3];
    for i in 0..p.len() {
        let c = cross(p[i], p[(i + 1) % p.len()]);
        n = [n[0] + c[0], n[1] + c[1], n[2] + c[2]];
    }
    if n.iter().all(|c| c.signum() == 0.0) {
        return None;
    }
    let mut h = zero;
    for q in &p {
        h = h + dot(n, *q);
    }
    let h = h / Dd::from_f64(p.len() as f64);
    Some((n, h))
}

/// The unit Newell normal in f64, or `None` for an invalid polygon.
pub fn unit_normal(v: &[[f32; 3]]) -> Option<[f64; 3]> {
    let (n, _) = plane(v)?;
    let n = n.map(Dd::to_f64);
    let len = norm(n);
    Some(n.map(|x| x / len))
}

/// The distance from `point` to the polygon's plane, within a few f64 ULPs;
/// NaN for an invalid polygon or a non-finite point.
pub fn distance_to_plane(point: [f64; 3], v: &[[f32; 3]]) -> f64 {
    let Some((n, h)) = plane(v) else {
        return f64::NAN;
    };
    if !point.iter().all(|x| x.is_finite()) {
        return f64::NAN;
    }
    let rel = [0, 1, 2].map(|i| two_sum(point[i], -f64::from(v[0][i])));
    (dot(n, rel) - h).to_f64().abs() / norm(n.map(Dd::to_f64))
}

/// The largest distance of a vertex from the polygon's plane (NaN for an
/// invalid polygon).
pub fn flatness(v: &[[f32; 3]]) -> f64 {
    v.iter()
        .map(|p| distance_to_plane(p.map(f64::from), v))
        .fold(0.0, |m, d| if d.is_nan() || d > m { d } else { m })
}

/// The winding number of the line o + s·D around the polygon seen along D
/// (step 2), or `None` when the line meets an edge or a vertex exactly.
pub fn winding(origin: [f32; 3], direction: [f32; 3], v: &[[f32; 3]]) -> Option<i32> {
    let d = direction.map(f64::from);
    // f: the axis of D's smallest component; g = D × f, exact.
    let k = (0..3)
        .min_by(|&i, &j| d[i].abs().total_cmp(&d[j].abs()))
        .unwrap_or(0);
    let mut f = [0.0; 3];
    f[k] = 1.0;
    let g = [
        d[1] * f[2] - d[2] * f[1],
        d[2] * f[0] - d[0] * f[2],
        d[0] * f[1] - d[1] * f[0],
    ];
    let a: Vec<V3> = v.iter().map(|p| diff(*p, origin)).collect();
    let mut w = 0;
    for i in 0..a.len() {
        let (p, q) = (a[i], a[(i + 1) % a.len()]);
        let (yp, yq) = (dot_f64(p, g).signum(), dot_f64(q, g).signum());
        let side = dot_f64(cross(p, q), d).signum();
        if (yp > 0.0) != (yq > 0.0) {
            if side == 0.0 {
                return None;
            }
            if yq > 0.0 && side > 0.0 {
                w += 1;
            } else if yq <= 0.0 && side < 0.0 {
                w -= 1;
            }
        } else if side == 0.0 && yp == 0.0 && yq == 0.0 && on_segment(p, q, d) {
            // An edge in the half-plane's plane that the line meets.
            return None;
        }
    }
    Some(w)
}

/// Whether the line through the origin along d meets the segment p q, for
/// p, q, d coplanar with the line (signs only, in double-double).
fn on_segment(p: V3, q: V3, d: [f64; 3]) -> bool {
    // The line meets the segment iff p and q lie on opposite sides of it
    // (or on it) within their common plane: (p × d)·(q × d) ≤ 0.
    let dd = d.map(Dd::from_f64);
    let (pc, qc) = (cross(p, dd), cross(q, dd));
    dot(pc, qc).signum() <= 0.0
}

/// The crossing of the line with the closed polygon, at any t, or `None`
/// for a miss, a ray in the plane, or invalid input.
pub fn crossing(origin: [f32; 3], direction: [f32; 3], v: &[[f32; 3]]) -> Option<RefHit> {
    let ray = ExactRay::from_f32(origin, direction)?;
    let (n, h) = plane(v)?;
    if let Some(w) = winding(origin, direction, v) {
        if w == 0 {
            return None;
        }
    }
    let rate = dot_f64(n, ray.dir);
    if rate.signum() == 0.0 {
        return None;
    }
    let a0 = diff(v[0], origin);
    let s = (dot(n, a0) + h) / rate;
    let t = s.mul_f64(ray.len).to_f64();
    let nf = n.map(Dd::to_f64);
    let len = norm(nf);
    Some(RefHit {
        t,
        normal: nf.map(|x| x / len),
        entering: rate.signum() < 0.0,
    })
}

/// The crossing with `t_min < t < t_max` (open range), or `None`.
pub fn closest_hit(
    origin: [f32; 3],
    direction: [f32; 3],
    vertices: &[[f32; 3]],
    t_min: f64,
    t_max: f64,
) -> Option<RefHit> {
    crossing(origin, direction, vertices).filter(|h| t_min < h.t && h.t < t_max)
}

/// A ray and a polygon, as the f32 values a user passes.
#[derive(Clone, Debug, PartialEq)]
pub struct PolygonCase {
    /// The ray's origin.
    pub origin: [f32; 3],
    /// The ray's direction (nonzero, not normalised).
    pub direction: [f32; 3],
    /// The vertices, in order.
    pub vertices: Vec<[f32; 3]>,
}

impl Case for PolygonCase {
    /// Origin, direction, then the vertices, flattened.
    fn inputs(&self) -> Vec<f32> {
        let mut out = Vec::with_capacity(6 + 3 * self.vertices.len());
        out.extend_from_slice(&self.origin);
        out.extend_from_slice(&self.direction);
        for v in &self.vertices {
            out.extend_from_slice(v);
        }
        out
    }

    /// # Panics
    ///
    /// If `inputs` does not hold 6 + 3k values.
    fn from_inputs(inputs: &[f32]) -> Self {
        assert!(
            inputs.len() >= 6 && inputs.len() % 3 == 0,
            "a polygon case has 6 + 3k inputs"
        );
        let v = |i: usize| [inputs[i], inputs[i + 1], inputs[i + 2]];
        PolygonCase {
            origin: v(0),
            direction: v(3),
            vertices: (6..inputs.len()).step_by(3).map(v).collect(),
        }
    }

    fn reference(&self, t_min: f64, t_max: f64) -> Option<RefHit> {
        closest_hit(self.origin, self.direction, &self.vertices, t_min, t_max)
    }
}

/// Random perturbations per ray in the polygon's conditioning test: as for
/// the triangle (`TRIANGLE_PERTURBATIONS`), a ray beside a corner is fragile
/// only towards the corner's wedge.
pub const POLYGON_PERTURBATIONS: usize = 128;

/// The [`Truth`] of every case: [`POLYGON_PERTURBATIONS`] random ±2-ULP
/// perturbations, and the directed ones of [`is_fragile_towards_corners`].
pub fn truths(cases: &[PolygonCase], seed: u64) -> Vec<Truth> {
    let mut all = truths_with(cases, seed, POLYGON_PERTURBATIONS);
    for (truth, case) in all.iter_mut().zip(cases) {
        truth.ill_conditioned = truth.ill_conditioned || is_fragile_towards_corners(case);
    }
    all
}

/// Whether moving every input by exactly ±2 ULPs, with the signs chosen to
/// push the ray's crossing of the plane towards (or away from) the nearest
/// vertex, the nearest point of the nearest edge and the centroid, flips
/// hit/miss or moves t by more than 16 ULPs: six perturbations of the
/// report's size, which find the fragile rays beside a corner or a thin
/// image that random sign patterns rarely land on (see the triangle's).
pub fn is_fragile_towards_corners(case: &PolygonCase) -> bool {
    let inputs = case.inputs();
    let base = reference_t::<PolygonCase>(&inputs);
    let Some(n) = unit_normal(&case.vertices) else {
        return false;
    };
    let (o, d) = (case.origin.map(f64::from), case.direction.map(f64::from));
    let v: Vec<[f64; 3]> = case.vertices.iter().map(|p| p.map(f64::from)).collect();
    let rate = dot64(n, d);
    let s = if rate != 0.0 {
        dot64(n, sub(v[0], o)) / rate
    } else {
        1.0
    };
    let q = add(o, scale_vec(s, d));
    let count = v.len() as f64;
    let centroid = v
        .iter()
        .fold([0.0; 3], |a, p| add(a, scale_vec(1.0 / count, *p)));
    let nearest_vertex = *v
        .iter()
        .min_by(|a, b| dist2(**a, q).total_cmp(&dist2(**b, q)))
        .unwrap_or(&centroid);
    let nearest_edge = (0..v.len())
        .map(|i| closest_on_segment(v[i], v[(i + 1) % v.len()], q))
        .min_by(|a, b| dist2(*a, q).total_cmp(&dist2(*b, q)))
        .unwrap_or(centroid);
    let nv = v.len();
    for goal in [nearest_vertex, nearest_edge, centroid] {
        let towards = sub(goal, q);
        for sign in [1, -1] {
            let step = |x: f32, w: f64, k: i32| {
                let dir = if w > 0.0 { k } else { -k };
                step_f32(x, dir * PERTURBATION_ULPS)
            };
            let k = if s >= 0.0 { sign } else { -sign };
            let mut moved = inputs.clone();
            for i in 0..3 {
                moved[i] = step(inputs[i], towards[i], k);
                moved[3 + i] = step(inputs[3 + i], towards[i], k);
                for j in 0..nv {
                    moved[6 + 3 * j + i] = step(inputs[6 + 3 * j + i], towards[i], -k);
                }
            }
            let fragile = match (base, reference_t::<PolygonCase>(&moved)) {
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

/// The outline shapes of [`polygon_cases`], in the unit disc of their own
/// plane: (x, y) pairs, counter-clockwise.
pub fn outline(kind: usize, k: usize) -> Vec<[f64; 2]> {
    use std::f64::consts::TAU;
    match kind % 4 {
        // A regular k-gon, k in 3..=10.
        0 => {
            let k = 3 + k % 8;
            (0..k)
                .map(|i| {
                    let a = TAU * i as f64 / k as f64;
                    [a.cos(), a.sin()]
                })
                .collect()
        }
        // A star of 5..=8 points, inner radius 0.45.
        1 => {
            let k = 5 + k % 4;
            (0..2 * k)
                .map(|i| {
                    let a = TAU * i as f64 / (2 * k) as f64;
                    let r = if i % 2 == 0 { 1.0 } else { 0.45 };
                    [r * a.cos(), r * a.sin()]
                })
                .collect()
        }
        // An L: a square of side 1.4 less its upper right part (concave at
        // (−0.1, −0.1)).
        2 => [
            [-0.7, -0.7],
            [0.7, -0.7],
            [0.7, -0.1],
            [-0.1, -0.1],
            [-0.1, 0.7],
            [-0.7, 0.7],
        ]
        .to_vec(),
        // A U (a notch from the top).
        _ => [
            [-0.7, -0.7],
            [0.7, -0.7],
            [0.7, 0.7],
            [0.25, 0.7],
            [0.25, -0.2],
            [-0.25, -0.2],
            [-0.25, 0.7],
            [-0.7, 0.7],
        ]
        .to_vec(),
    }
}

/// Rays toward polygons at distance-to-size ratio `scale` (the report uses
/// 1, 10², 10⁴, 10⁶).
///
/// Per case: an outline ([`outline`]: regular 3- to 10-gons, 5- to 8-point
/// stars, L and U shapes, a quarter each), of radius r log-uniform in
/// [0.5, 2), in a plane of uniformly random orientation (a random rotation),
/// centred at c uniform in [−2, 2)³, each vertex rounded to f32; the origin
/// at distance D = scale·r·(1 + u′) from c in a direction uniform on the
/// unit sphere. The target, then `direction = target − origin` in f32:
///
/// - 7 cases in 10: a point of the square [−1.2, 1.2]²·r of the outline's
///   plane (about 30–60 % hit, by shape);
/// - 1 in 10: a point of an edge (rounded to f32, so just off it);
/// - 1 in 10: a point at 10⁻³·r + 2⁻¹⁶·D from a vertex;
/// - 1 in 10: as the first, with the direction then scaled by an exact power
///   of two 2ᵏ, k uniform in [−60, 60].
pub fn polygon_cases(scale: f64, count: usize, seed: u64) -> Vec<PolygonCase> {
    let mut rng = Pcg64::seed_from_u64(seed);
    (0..count)
        .map(|_| {
            let radius = 0.5 * (2.0 * rng.random::<f64>()).exp2();
            let centre: [f64; 3] = [(); 3].map(|_| rng.random_range(-2.0..2.0));
            let kind = rng.random_range(0..4usize);
            let k = rng.random_range(0..8usize);
            let shape = outline(kind, k);
            // An orthonormal frame (e1, e2, normal) of random orientation.
            let normal = sphere(&mut rng);
            let helper = if normal[0].abs() < 0.6 {
                [1.0, 0.0, 0.0]
            } else {
                [0.0, 1.0, 0.0]
            };
            let a = unit(cross64(normal, helper));
            let b = cross64(normal, a);
            let phi = rng.random_range(0.0..std::f64::consts::TAU);
            let e1 = add(scale_vec(phi.cos(), a), scale_vec(phi.sin(), b));
            let e2 = cross64(normal, e1);
            let at = |x: f64, y: f64| {
                add(
                    centre,
                    add(scale_vec(radius * x, e1), scale_vec(radius * y, e2)),
                )
            };
            let vertices: Vec<[f32; 3]> = shape.iter().map(|p| to_f32(at(p[0], p[1]))).collect();
            let w: Vec<[f64; 3]> = vertices.iter().map(|p| p.map(f64::from)).collect();
            let distance = scale * radius * (1.0 + rng.random::<f64>());
            let origin = to_f32(add(centre, scale_vec(distance, sphere(&mut rng))));
            let mode = rng.random_range(0..10);
            let target = match mode {
                7 => {
                    let i = rng.random_range(0..w.len());
                    let lambda = rng.random::<f64>();
                    let (p, q) = (w[i], w[(i + 1) % w.len()]);
                    to_f32(add(p, scale_vec(lambda, sub(q, p))))
                }
                8 => {
                    let i = rng.random_range(0..w.len());
                    let reach = 1e-3 * radius + distance / 65536.0;
                    to_f32(add(w[i], scale_vec(reach, sphere(&mut rng))))
                }
                _ => {
                    let x = rng.random_range(-1.2..1.2);
                    let y = rng.random_range(-1.2..1.2);
                    to_f32(at(x, y))
                }
            };
            let mut direction = [0, 1, 2].map(|i| target[i] - origin[i]);
            if mode == 9 {
                let k = rng.random_range(-60..=60);
                let factor = 2f64.powi(k);
                direction = direction.map(|x| (f64::from(x) * factor) as f32);
            }
            PolygonCase {
                origin,
                direction,
                vertices,
            }
        })
        .collect()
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

fn unit(v: [f64; 3]) -> [f64; 3] {
    scale_vec(1.0 / dot64(v, v).sqrt(), v)
}

fn closest_on_segment(a: [f64; 3], b: [f64; 3], q: [f64; 3]) -> [f64; 3] {
    let ab = sub(b, a);
    let l = dot64(ab, ab);
    let lambda = if l > 0.0 {
        (dot64(sub(q, a), ab) / l).clamp(0.0, 1.0)
    } else {
        0.0
    };
    add(a, scale_vec(lambda, ab))
}

fn dist2(a: [f64; 3], b: [f64; 3]) -> f64 {
    let d = sub(a, b);
    dot64(d, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An L in the plane z = 5, counter-clockwise seen from +z.
    fn l_shape() -> Vec<[f32; 3]> {
        [
            [0.0, 0.0],
            [4.0, 0.0],
            [4.0, 1.0],
            [1.0, 1.0],
            [1.0, 4.0],
            [0.0, 4.0],
        ]
        .iter()
        .map(|p| [p[0], p[1], 5.0])
        .collect()
    }

    #[test]
    fn concave_inside_outside_and_notch() {
        let l = l_shape();
        let up = [0.0, 0.0, 1.0];
        let c = crossing([3.0, 0.5, 0.0], up, &l).unwrap();
        assert_eq!(c.t, 5.0);
        assert_eq!(c.normal, [0.0, 0.0, 1.0]);
        assert!(!c.entering);
        assert!(crossing([3.0, 3.0, 0.0], up, &l).is_none());
        assert!(crossing([0.5, 3.5, 0.0], up, &l).is_some());
        assert!(crossing([-0.5, 0.5, 0.0], up, &l).is_none());
        // Edges and vertices are closed.
        assert!(crossing([2.0, 1.0, 0.0], up, &l).is_some());
        assert!(crossing([1.0, 1.0, 0.0], up, &l).is_some());
        assert!(crossing([4.0, 0.0, 0.0], up, &l).is_some());
        // From above: entering.
        assert!(
            crossing([0.5, 0.5, 9.0], [0.0, 0.0, -1.0], &l)
                .unwrap()
                .entering
        );
        // In the plane: a miss.
        assert!(crossing([-1.0, 0.5, 5.0], [1.0, 0.0, 0.0], &l).is_none());
        // Reversed winding: the normal flips.
        let mut r = l.clone();
        r.reverse();
        assert_eq!(unit_normal(&r).unwrap(), [0.0, 0.0, -1.0]);
        assert!(crossing([3.0, 0.5, 0.0], up, &r).unwrap().entering);
    }

    #[test]
    fn slanted_and_far() {
        let l = l_shape();
        let c = crossing([0.0, 0.0, 0.0], [0.5, 0.5, 5.0], &l).unwrap();
        assert!((c.t - 25.5f64.sqrt()).abs() <= 4.0 * f64::EPSILON);
        let c = crossing([0.25, 0.5, -4.0e6], [0.0, 0.0, 1.0], &l).unwrap();
        assert_eq!(c.t, 4.0e6 + 5.0);
        assert_eq!(distance_to_plane([0.0, 0.0, 2.0], &l), 3.0);
        assert_eq!(flatness(&l), 0.0);
        assert!(distance_to_plane([0.0; 3], &[[0.0; 3]; 3]).is_nan());
    }

    #[test]
    fn winding_sees_oblique_lines() {
        // A square, lines in every direction through its centre and outside.
        let sq: Vec<[f32; 3]> = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]]
            .iter()
            .map(|p| [p[0], p[1], 0.0])
            .collect();
        for d in [[0.3, 0.2, 1.0], [-0.4, 0.9, -1.0], [1.0, 1.0, 0.1]] {
            let o = [1.0 - d[0], 1.0 - d[1], -d[2]];
            assert_ne!(winding(o, d, &sq).unwrap(), 0, "{d:?}");
            let o = [3.0 - d[0], 1.0 - d[1], -d[2]];
            assert_eq!(winding(o, d, &sq).unwrap(), 0, "{d:?}");
        }
    }

    #[test]
    fn cases_follow_their_description() {
        for scale in [1.0, 1e2, 1e4, 1e6] {
            let cases = polygon_cases(scale, 2000, 9);
            assert_eq!(cases, polygon_cases(scale, 2000, 9));
            let mut hits = 0;
            for c in &cases {
                assert_eq!(PolygonCase::from_inputs(&c.inputs()), *c);
                assert!(flatness(&c.vertices) < 1e-6);
                hits += usize::from(c.reference(0.0, f64::INFINITY).is_some());
            }
            let rate = hits as f64 / cases.len() as f64;
            assert!(
                (0.25..0.75).contains(&rate),
                "scale {scale}: hit rate {rate}"
            );
        }
    }
}
