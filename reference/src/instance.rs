//! Affine instances from the user's f32 map x ↦ M·x + c: the oriented box
//! (the cube [−1, 1]³ through M) and the ellipsoid (a sphere through M),
//! their test cases and their [`Case`] impls.
//!
//! # Method and accuracy
//!
//! Independent of the core's: M (f32, exact in f64) is inverted in f64 by
//! the adjugate and one Newton step X ← X + X·(I − M·X), which leaves X
//! within a few f64 ULPs of M⁻¹ times κ (κ ≤ 10³ in every case here, so
//! about 10⁻¹³ relative, 10⁻⁶ of an f32 ULP). The ray goes to object space
//! along the user's own direction D (not normalised): o′ = X·(o − c), with
//! o − c exact (TwoSum) and the products summed in double-double, and
//! d′ = X·D. The object's crossing is solved for the parameter s of the
//! line o′ + s·d′, which is the same parameter as along o + s·D, so the
//! world distance is t = s·|D|.
//!
//! - The cube, face by face: for each face x′ᵢ = ±1 with d′ᵢ ≠ 0, the
//!   crossing s = (±1 − o′ᵢ)/d′ᵢ counts when the point's other two
//!   coordinates lie in [−1, 1] (closed). The closest hit is the least s
//!   in range, entering first at a tie, then the lower axis.
//! - The sphere |x′ − k| = ρ: the quadratic a·s² + 2b·s + c with
//!   a = d′·d′, b = (o′ − k)·d′, c = |o′ − k|² − ρ², solved with the
//!   stable pair q = −(b + sign(b)·√(b² − ac)), s = q/a and s = c/q, in
//!   f64 (relative error of about 10⁻¹⁶·(1 + r/H) with H the half chord:
//!   far below an f32 ULP except within 10⁻⁸·r of tangency, which the
//!   conditioning test calls ill-conditioned).
//!
//! The world normal is X transposed applied to the object normal,
//! normalised.

use crate::dd::{two_sum, Dd};
use crate::hit::{RefHit, RefSpan};
use crate::measure::Case;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

type M3 = [[f64; 3]; 3];

/// The rows of M from glam's column-major array of 9 f32.
fn rows_of(cols: [f32; 9]) -> M3 {
    let c = cols.map(f64::from);
    [[c[0], c[3], c[6]], [c[1], c[4], c[7]], [c[2], c[5], c[8]]]
}

fn mat_vec(m: &M3, v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2])
}

fn mat_t_vec(m: &M3, v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|j| m[0][j] * v[0] + m[1][j] * v[1] + m[2][j] * v[2])
}

fn mat_mul(a: &M3, b: &M3) -> M3 {
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    r
}

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// M⁻¹ in f64 (adjugate, then one Newton step), or `None` if M is singular
/// or not finite.
pub fn invert(m: &M3) -> Option<M3> {
    if !m.iter().flatten().all(|x| x.is_finite()) {
        return None;
    }
    let c =
        |i0: usize, i1: usize, j0: usize, j1: usize| m[i0][j0] * m[i1][j1] - m[i0][j1] * m[i1][j0];
    let cof = [
        [c(1, 2, 1, 2), -c(1, 2, 0, 2), c(1, 2, 0, 1)],
        [-c(0, 2, 1, 2), c(0, 2, 0, 2), -c(0, 2, 0, 1)],
        [c(0, 1, 1, 2), -c(0, 1, 0, 2), c(0, 1, 0, 1)],
    ];
    let det = m[0][0] * cof[0][0] + m[0][1] * cof[0][1] + m[0][2] * cof[0][2];
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let mut x = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            x[i][j] = cof[j][i] / det;
        }
    }
    let mx = mat_mul(m, &x);
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = f64::from(u8::from(i == j)) - mx[i][j];
        }
    }
    let xr = mat_mul(&x, &r);
    for i in 0..3 {
        for j in 0..3 {
            x[i][j] += xr[i][j];
        }
    }
    x.iter().flatten().all(|v| v.is_finite()).then_some(x)
}

/// A valid world ray and map, taken to object space.
struct Placed {
    /// M⁻¹.
    x: M3,
    /// The object origin X·(o − c).
    o: [f64; 3],
    /// The object direction X·D (D as given).
    d: [f64; 3],
    /// |D|.
    len: f64,
}

impl Placed {
    fn new(
        origin: [f32; 3],
        direction: [f32; 3],
        linear: [f32; 9],
        translation: [f32; 3],
    ) -> Option<Placed> {
        let finite = origin
            .iter()
            .chain(&direction)
            .chain(&linear)
            .chain(&translation)
            .all(|v| v.is_finite());
        let dir = direction.map(f64::from);
        let len = norm(dir);
        if !finite || len == 0.0 {
            return None;
        }
        let m = rows_of(linear);
        let x = invert(&m)?;
        let f = [0, 1, 2].map(|i| two_sum(f64::from(origin[i]), -f64::from(translation[i])));
        let o = [0, 1, 2].map(|i| {
            let s = f[0].mul_f64(x[i][0]) + f[1].mul_f64(x[i][1]) + f[2].mul_f64(x[i][2]);
            Dd::to_f64(s)
        });
        Some(Placed {
            x,
            o,
            d: mat_vec(&x, dir),
            len,
        })
    }

    /// The world normal of the object normal `n`.
    fn normal(&self, n: [f64; 3]) -> [f64; 3] {
        let w = mat_t_vec(&self.x, n);
        let l = norm(w);
        w.map(|v| v / l)
    }
}

/// One crossing of an object's surface along the line, in s.
#[derive(Clone, Copy, Debug)]
struct Crossing {
    s: f64,
    axis: usize,
    normal: [f64; 3],
    entering: bool,
}

/// Every crossing of the cube [−1, 1]³ by the line o + s·d.
fn cube_crossings(o: [f64; 3], d: [f64; 3]) -> Vec<Crossing> {
    let mut out = Vec::new();
    for i in 0..3 {
        if d[i] == 0.0 {
            continue;
        }
        for f in [-1.0, 1.0] {
            let s = (f - o[i]) / d[i];
            let inside = (0..3)
                .filter(|&j| j != i)
                .all(|j| (o[j] + s * d[j]).abs() <= 1.0);
            if inside {
                let mut normal = [0.0; 3];
                normal[i] = f;
                out.push(Crossing {
                    s,
                    axis: i,
                    normal,
                    entering: (f < 0.0) == (d[i] > 0.0),
                });
            }
        }
    }
    out
}

/// The two crossings of the sphere |x − k| = ρ (a touch counts twice).
fn sphere_crossings(o: [f64; 3], d: [f64; 3], k: [f64; 3], rho: f64) -> Vec<Crossing> {
    let f = [0, 1, 2].map(|i| o[i] - k[i]);
    let a = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    let b = f[0] * d[0] + f[1] * d[1] + f[2] * d[2];
    // c = |f|² − ρ² as (|f| − ρ)(|f| + ρ) keeps its precision near the surface.
    let fl = norm(f);
    let c = (fl - rho) * (fl + rho);
    // b² − ac as a·(ρ² − |f − (b/a)d|²): no cancellation far away.
    let m = b / a;
    let perp = [0, 1, 2].map(|i| f[i] - m * d[i]);
    let p = norm(perp);
    let disc = a * (rho - p) * (rho + p);
    if disc < 0.0 {
        return Vec::new();
    }
    let h = disc.sqrt();
    let q = -(b + b.signum() * h);
    let (s0, s1) = if q == 0.0 {
        (0.0, 0.0)
    } else {
        let (x, y) = (q / a, c / q);
        if x < y {
            (x, y)
        } else {
            (y, x)
        }
    };
    let normal = |s: f64| {
        let v = [0, 1, 2].map(|i| f[i] + s * d[i]);
        let l = norm(v);
        v.map(|x| x / l)
    };
    vec![
        Crossing {
            s: s0,
            axis: 0,
            normal: normal(s0),
            entering: true,
        },
        Crossing {
            s: s1,
            axis: 0,
            normal: normal(s1),
            entering: false,
        },
    ]
}

/// The object a reference instance places.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Object {
    /// The cube [−1, 1]³ (the oriented box).
    Cube,
    /// The sphere of this centre and radius (an ellipsoid in the world).
    Sphere([f32; 3], f32),
}

impl Object {
    fn crossings(&self, p: &Placed) -> Vec<Crossing> {
        match *self {
            Object::Cube => cube_crossings(p.o, p.d),
            Object::Sphere(k, rho) => {
                if !(rho > 0.0 && rho.is_finite() && k.iter().all(|v| v.is_finite())) {
                    return Vec::new();
                }
                sphere_crossings(p.o, p.d, k.map(f64::from), f64::from(rho))
            }
        }
    }
}

/// The closest crossing with `t_min < t < t_max` of the object placed by
/// x ↦ M·x + c (`linear` is glam's column-major array of M), t the
/// distance along the ray. `None` on a miss or invalid input (a singular
/// or non-finite map, a zero or non-finite direction).
pub fn closest_hit(
    origin: [f32; 3],
    direction: [f32; 3],
    linear: [f32; 9],
    translation: [f32; 3],
    object: Object,
    t_min: f64,
    t_max: f64,
) -> Option<RefHit> {
    let p = Placed::new(origin, direction, linear, translation)?;
    object
        .crossings(&p)
        .into_iter()
        .map(|c| (c.s * p.len, c))
        .filter(|(t, _)| t_min < *t && *t < t_max)
        .min_by(|(ta, a), (tb, b)| {
            ta.total_cmp(tb)
                .then(b.entering.cmp(&a.entering))
                .then(a.axis.cmp(&b.axis))
        })
        .map(|(t, c)| RefHit {
            t,
            normal: p.normal(c.normal),
            entering: c.entering,
        })
}

/// The object's interval along the whole line, [least entering t, greatest
/// exiting t], if it meets the open range; empty otherwise.
pub fn spans(
    origin: [f32; 3],
    direction: [f32; 3],
    linear: [f32; 9],
    translation: [f32; 3],
    object: Object,
    t_min: f64,
    t_max: f64,
) -> Vec<RefSpan> {
    let Some(p) = Placed::new(origin, direction, linear, translation) else {
        return Vec::new();
    };
    let all = object.crossings(&p);
    let enter = all
        .iter()
        .filter(|c| c.entering)
        .map(|c| c.s * p.len)
        .min_by(f64::total_cmp);
    let exit = all
        .iter()
        .filter(|c| !c.entering)
        .map(|c| c.s * p.len)
        .max_by(f64::total_cmp);
    match (enter, exit) {
        (Some(t_enter), Some(t_exit)) => Some(RefSpan { t_enter, t_exit })
            .filter(|s| s.overlaps(t_min, t_max))
            .into_iter()
            .collect(),
        _ => Vec::new(),
    }
}

/// The exact world normal of the instance at an object normal `n`:
/// normalise(M⁻ᵀ·n), M⁻¹ in f64. NaN for a singular map.
pub fn world_normal(linear: [f32; 9], n: [f64; 3]) -> [f64; 3] {
    match invert(&rows_of(linear)) {
        Some(x) => {
            let w = mat_t_vec(&x, n);
            let l = norm(w);
            w.map(|v| v / l)
        }
        None => [f64::NAN; 3],
    }
}

/// How near the case's line passes to an edge of the cube, in object
/// space: the least distance from the object line o′ + s·d′ to the cube's
/// twelve edges, divided by max(1, |o′|) (the scale of the object
/// coordinates the transform rounds). A ray through an edge or a corner is
/// decided by rounding at the level of u of that scale; the conditioning
/// test, whose random perturbations must land in the wedge of a corner to
/// flip the answer, does not always call such a ray ill-conditioned, so
/// the fuzzer skips agreement below a clearance of 10⁻⁵. +∞ for invalid
/// input.
pub fn edge_clearance(c: &OrientedBoxCase) -> f64 {
    let Some(p) = Placed::new(c.origin, c.direction, c.linear, c.translation) else {
        return f64::INFINITY;
    };
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let (o, d) = (p.o, p.d);
    let dd = dot(d, d);
    let mut best = f64::INFINITY;
    for axis in 0..3 {
        for k in 0..4 {
            // The edge along `axis` at the other two coordinates ±1.
            let mut a = [0.0; 3];
            a[(axis + 1) % 3] = if k & 1 == 0 { -1.0 } else { 1.0 };
            a[(axis + 2) % 3] = if k & 2 == 0 { -1.0 } else { 1.0 };
            let mut e = [0.0; 3];
            e[axis] = 1.0;
            // Points a + u·e (u in [−1, 1]) and o + s·d: minimise over u
            // for the line's nearest point, then clamp.
            let w = [0, 1, 2].map(|i| a[i] - o[i]);
            let (de, dw, ew) = (dot(d, e), dot(d, w), dot(e, w));
            let den = dd - de * de;
            let u = if den > 0.0 {
                ((de * dw - dd * ew) / den).clamp(-1.0, 1.0)
            } else {
                0.0
            };
            let q = [0, 1, 2].map(|i| a[i] + u * e[i]);
            let v = [0, 1, 2].map(|i| q[i] - o[i]);
            let s = dot(v, d) / dd;
            let r = [0, 1, 2].map(|i| v[i] - s * d[i]);
            best = best.min(norm(r));
        }
    }
    best / norm(o).max(1.0)
}

/// The Frobenius condition number ‖M‖_F·‖M⁻¹‖_F of the map (glam's
/// column-major array), in f64; +∞ for a singular or non-finite map.
pub fn condition_number(linear: [f32; 9]) -> f64 {
    let m = rows_of(linear);
    let f = |m: &M3| m.iter().flatten().map(|v| v * v).sum::<f64>().sqrt();
    match invert(&m) {
        Some(x) => f(&m) * f(&x),
        None => f64::INFINITY,
    }
}

/// The distance from a world point to the parallelogram P₀ + a·u + b·v,
/// (a, b) ∈ [−1, 1]².
fn parallelogram_distance(q: [f64; 3], p0: [f64; 3], u: [f64; 3], v: [f64; 3]) -> f64 {
    let w = [0, 1, 2].map(|i| q[i] - p0[i]);
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let (uu, uv, vv) = (dot(u, u), dot(u, v), dot(v, v));
    let (wu, wv) = (dot(w, u), dot(w, v));
    let det = uu * vv - uv * uv;
    let at = |a: f64, b: f64| {
        let p = [0, 1, 2].map(|i| p0[i] + a * u[i] + b * v[i]);
        norm([0, 1, 2].map(|i| q[i] - p[i]))
    };
    if det > 0.0 {
        let a = (wu * vv - wv * uv) / det;
        let b = (wv * uu - wu * uv) / det;
        if a.abs() <= 1.0 && b.abs() <= 1.0 {
            return at(a, b);
        }
    }
    // The nearest point is on an edge: a = ±1 or b = ±1, the other clamped.
    let mut best = f64::INFINITY;
    for e in [-1.0, 1.0] {
        // a = e: minimise over b.
        let b = ((wv - e * uv) / vv).clamp(-1.0, 1.0);
        best = best.min(at(e, b));
        let a = ((wu - e * uv) / uu).clamp(-1.0, 1.0);
        best = best.min(at(a, e));
    }
    best
}

/// The distance from a world point to the surface of the oriented box (the
/// parallelepiped c + M·[−1, 1]³): the least distance to its six faces, in
/// f64. NaN for invalid input.
pub fn box_distance_to_surface(point: [f64; 3], linear: [f32; 9], translation: [f32; 3]) -> f64 {
    if !point.iter().all(|v| v.is_finite()) || !linear.iter().all(|v| v.is_finite()) {
        return f64::NAN;
    }
    let m = rows_of(linear);
    let col = |j: usize| [m[0][j], m[1][j], m[2][j]];
    let c = translation.map(f64::from);
    let mut best = f64::INFINITY;
    for i in 0..3 {
        let (u, v) = (col((i + 1) % 3), col((i + 2) % 3));
        for f in [-1.0, 1.0] {
            let w = col(i);
            let p0 = [0, 1, 2].map(|k| c[k] + f * w[k]);
            best = best.min(parallelogram_distance(point, p0, u, v));
        }
    }
    best
}

/// An upper bound on the distance from a world point near the ellipsoid
/// c + M·{|x − k| = ρ} to its surface: the distance to a point of the
/// surface found from it by Newton steps along the gradient of
/// g(x) = |M⁻¹(x − c) − k|² − ρ² (eight of them, each squaring the
/// relative residual), plus that point's residual |g|/|∇g|. The foot point
/// is the nearest one to first order, so the bound exceeds the distance
/// by terms of the order of the distance squared over the smallest
/// semi-axis. NaN for invalid input.
pub fn ellipsoid_distance_to_surface(
    point: [f64; 3],
    linear: [f32; 9],
    translation: [f32; 3],
    centre: [f32; 3],
    radius: f32,
) -> f64 {
    let Some(x) = invert(&rows_of(linear)) else {
        return f64::NAN;
    };
    let r = f64::from(radius);
    // g and ∇g at a world point y, with y − c in double-double.
    let eval = |y: [f64; 3], low: [f64; 3]| {
        let f = [0, 1, 2].map(|i| two_sum(y[i], -f64::from(translation[i])) + Dd::from_f64(low[i]));
        let v = [0, 1, 2].map(|i| {
            let s = f[0].mul_f64(x[i][0]) + f[1].mul_f64(x[i][1]) + f[2].mul_f64(x[i][2]);
            (s - Dd::from_f64(f64::from(centre[i]))).to_f64()
        });
        let l = norm(v);
        ((l - r) * (l + r), mat_t_vec(&x, v.map(|a| 2.0 * a)))
    };
    // The foot point as the point plus a small offset, kept apart so that
    // the offset keeps its precision.
    let mut off = [0.0; 3];
    let (_, grad) = eval(point, off);
    if grad == [0.0; 3] {
        // The point is the centre: every surface point is within ‖M‖_F·ρ.
        let f = rows_of(linear)
            .iter()
            .flatten()
            .map(|v| v * v)
            .sum::<f64>()
            .sqrt();
        return f * r;
    }
    for _ in 0..8 {
        let (g, grad) = eval(point, off);
        let g2 = grad.iter().map(|v| v * v).sum::<f64>();
        if g == 0.0 || g2 == 0.0 {
            break;
        }
        for i in 0..3 {
            off[i] -= g * grad[i] / g2;
        }
    }
    let (g, grad) = eval(point, off);
    let newton = norm(off) + g.abs() / norm(grad);
    // Every surface point is within ‖M‖_F·ρ of the centre c + M·k: a bound
    // that holds where the foot-point iteration does not converge (a point
    // near the centre, where the gradient vanishes).
    let mc = mat_vec(&rows_of(linear), centre.map(f64::from));
    let to_centre = norm([0, 1, 2].map(|i| point[i] - f64::from(translation[i]) - mc[i]));
    let f = rows_of(linear)
        .iter()
        .flatten()
        .map(|v| v * v)
        .sum::<f64>()
        .sqrt();
    let coarse = to_centre + f * r;
    if newton <= coarse {
        newton
    } else {
        coarse
    }
}

/// A ray and an oriented box, as the f32 values a user passes to
/// `Instance::new(cube, M, c)`: the box is c + M·[−1, 1]³.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrientedBoxCase {
    /// The ray's origin.
    pub origin: [f32; 3],
    /// The ray's direction (nonzero, not normalised).
    pub direction: [f32; 3],
    /// M, column-major (glam's `Mat3::to_cols_array`): its columns are the
    /// box's half-axes.
    pub linear: [f32; 9],
    /// The centre c.
    pub translation: [f32; 3],
}

impl OrientedBoxCase {
    /// The 18 inputs: origin, direction, M (column-major), translation.
    pub fn inputs(&self) -> [f32; 18] {
        let mut v = [0.0; 18];
        v[0..3].copy_from_slice(&self.origin);
        v[3..6].copy_from_slice(&self.direction);
        v[6..15].copy_from_slice(&self.linear);
        v[15..18].copy_from_slice(&self.translation);
        v
    }

    /// The inverse of [`inputs`](Self::inputs).
    ///
    /// # Panics
    ///
    /// If `inputs` does not hold exactly 18 values.
    pub fn from_inputs(inputs: &[f32]) -> OrientedBoxCase {
        assert_eq!(inputs.len(), 18, "an oriented box case has 18 inputs");
        let v = |i: usize| [inputs[i], inputs[i + 1], inputs[i + 2]];
        let mut linear = [0.0; 9];
        linear.copy_from_slice(&inputs[6..15]);
        OrientedBoxCase {
            origin: v(0),
            direction: v(3),
            linear,
            translation: v(15),
        }
    }

    /// The reference closest hit.
    pub fn closest_hit(&self, t_min: f64, t_max: f64) -> Option<RefHit> {
        closest_hit(
            self.origin,
            self.direction,
            self.linear,
            self.translation,
            Object::Cube,
            t_min,
            t_max,
        )
    }
}

impl Case for OrientedBoxCase {
    fn inputs(&self) -> Vec<f32> {
        OrientedBoxCase::inputs(self).to_vec()
    }
    fn from_inputs(inputs: &[f32]) -> Self {
        OrientedBoxCase::from_inputs(inputs)
    }
    fn reference(&self, t_min: f64, t_max: f64) -> Option<RefHit> {
        self.closest_hit(t_min, t_max)
    }
}

/// A ray and an ellipsoid: the sphere |x − k| = ρ through x ↦ M·x + c.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EllipsoidCase {
    /// The ray and the map, as for the oriented box.
    pub placed: OrientedBoxCase,
    /// The sphere's centre k in object space.
    pub centre: [f32; 3],
    /// The sphere's radius ρ.
    pub radius: f32,
}

impl Case for EllipsoidCase {
    fn inputs(&self) -> Vec<f32> {
        let mut v = self.placed.inputs().to_vec();
        v.extend_from_slice(&self.centre);
        v.push(self.radius);
        v
    }
    fn from_inputs(inputs: &[f32]) -> Self {
        assert_eq!(inputs.len(), 22, "an ellipsoid case has 22 inputs");
        EllipsoidCase {
            placed: OrientedBoxCase::from_inputs(&inputs[..18]),
            centre: [inputs[18], inputs[19], inputs[20]],
            radius: inputs[21],
        }
    }
    fn reference(&self, t_min: f64, t_max: f64) -> Option<RefHit> {
        let p = &self.placed;
        closest_hit(
            p.origin,
            p.direction,
            p.linear,
            p.translation,
            Object::Sphere(self.centre, self.radius),
            t_min,
            t_max,
        )
    }
}

/// Uniform on the unit sphere, by rejection from the cube.
fn unit_vector(rng: &mut Pcg64) -> [f64; 3] {
    loop {
        let p: [f64; 3] = [(); 3].map(|_| rng.random_range(-1.0..1.0));
        let l2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
        if (1e-4..=1.0).contains(&l2) {
            return p.map(|x| x / l2.sqrt());
        }
    }
}

/// A uniformly random rotation matrix (from a uniform unit quaternion).
fn random_rotation(rng: &mut Pcg64) -> M3 {
    let q = loop {
        let p: [f64; 4] = [(); 4].map(|_| rng.random_range(-1.0..1.0));
        let l2: f64 = p.iter().map(|x| x * x).sum();
        if (1e-4..=1.0).contains(&l2) {
            break p.map(|x| x / l2.sqrt());
        }
    };
    let [x, y, z, w] = q;
    [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - w * z),
            2.0 * (x * z + w * y),
        ],
        [
            2.0 * (x * y + w * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - w * x),
        ],
        [
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ]
}

/// glam's column-major array of the f32 rounding of rows `m`.
fn cols_f32(m: &M3) -> [f32; 9] {
    let mut c = [0.0; 9];
    for j in 0..3 {
        for i in 0..3 {
            c[3 * j + i] = m[i][j] as f32;
        }
    }
    c
}

/// A random oriented box: centre uniform in [−2, 2)³, half extents
/// `r·(0.25 + 0.75·u)` with r = 0.5·4^u log-uniform in [0.5, 2), a uniform
/// rotation; M = R·diag(h) rounded to f32. Returns (M rows in f64 before
/// rounding, centre, r).
fn random_oriented(rng: &mut Pcg64) -> (M3, [f64; 3], f64) {
    let r = 0.5 * (2.0 * rng.random::<f64>()).exp2();
    let centre = [(); 3].map(|_| rng.random_range(-2.0..2.0));
    let h = [(); 3].map(|_| r * (0.25 + 0.75 * rng.random::<f64>()));
    let rot = random_rotation(rng);
    let m = [0, 1, 2].map(|i| [0, 1, 2].map(|j| rot[i][j] * h[j]));
    (m, centre, r)
}

/// Whether a world point is inside the closed box c + M·[−1, 1]³.
pub fn box_contains(point: [f64; 3], linear: [f32; 9], translation: [f32; 3]) -> bool {
    let Some(x) = invert(&rows_of(linear)) else {
        return false;
    };
    let f = [0, 1, 2].map(|i| point[i] - f64::from(translation[i]));
    mat_vec(&x, f).iter().all(|v| v.abs() <= 1.0)
}

/// Rays from outside toward oriented boxes at distance-to-size ratio
/// `scale` (1, 10², 10⁴, 10⁶ in the report), as for the axis-aligned box
/// (`boxes::box_cases`) with a uniformly random rotation: per case a box as
/// in `random_oriented`, an origin at distance `scale·r·(1 + u′)` from the
/// centre in a uniform direction (redrawn if inside, only at scale 1), and
/// the direction towards `c + M·(1.5·q)`, q uniform in [−1, 1)³, in f32.
/// About half the rays hit.
pub fn oriented_box_cases(scale: f64, count: usize, seed: u64) -> Vec<OrientedBoxCase> {
    let mut rng = Pcg64::seed_from_u64(seed);
    (0..count)
        .map(|_| loop {
            let (m, centre, r) = random_oriented(&mut rng);
            let distance = scale * r * (1.0 + rng.random::<f64>());
            let w = unit_vector(&mut rng);
            let origin = [0, 1, 2].map(|i| (centre[i] + distance * w[i]) as f32);
            let q = [(); 3].map(|_| 1.5 * rng.random_range(-1.0..1.0));
            let local = mat_vec(&m, q);
            let target = [0, 1, 2].map(|i| (centre[i] + local[i]) as f32);
            let linear = cols_f32(&m);
            let translation = centre.map(|x| x as f32);
            if box_contains(origin.map(f64::from), linear, translation) {
                continue;
            }
            let direction = [0, 1, 2].map(|i| target[i] - origin[i]);
            if direction == [0.0; 3] {
                continue;
            }
            break OrientedBoxCase {
                origin,
                direction,
                linear,
                translation,
            };
        })
        .collect()
}

/// The kinds of [`oriented_box_hard_cases`], case k being of kind
/// `k % HARD_KINDS.len()`.
pub const HARD_KINDS: [&str; 10] = [
    "inside",
    "on_face",
    "parallel_to_face",
    "through_edge",
    "through_corner",
    "grazing",
    "mirror",
    "sheared",
    "huge",
    "tiny",
];

/// The hard cases of the oriented box, by kind ([`HARD_KINDS`]):
///
/// - `inside`: the origin inside the box, a uniform direction;
/// - `on_face`: the origin at `c + M·p` with one of p's coordinates ±1
///   (on a face up to the f32 rounding), a uniform direction;
/// - `parallel_to_face`: the direction is exactly one of M's f32 columns
///   (parallel to four faces in exact arithmetic), from an origin beside
///   the box, inside its slab or just outside it;
/// - `through_edge`, `through_corner`: aimed from afar at `c + M·p` with two
///   (three) of p's coordinates ±1;
/// - `grazing`: aimed at a point just beyond an edge, by 10⁻⁷…10⁻³ of the
///   size;
/// - `mirror`: a random case with one column of M negated (det M < 0);
/// - `sheared`: M a random matrix with entries in [−1, 1) (κ ≤ 100);
/// - `huge`, `tiny`: a random case with every length scaled by 10⁶ or 10⁻⁶.
pub fn oriented_box_hard_cases(count: usize, seed: u64) -> Vec<OrientedBoxCase> {
    let mut rng = Pcg64::seed_from_u64(seed);
    let n = HARD_KINDS.len();
    (0..count)
        .map(|k| loop {
            let (m, centre, r) = random_oriented(&mut rng);
            let linear = cols_f32(&m);
            let translation = centre.map(|x| x as f32);
            let at = |p: [f64; 3]| {
                let l = mat_vec(&m, p);
                [0, 1, 2].map(|i| (centre[i] + l[i]) as f32)
            };
            let sign = |rng: &mut Pcg64| if rng.random::<bool>() { 1.0 } else { -1.0 };
            let afar = |rng: &mut Pcg64, target: [f32; 3]| {
                let w = unit_vector(rng);
                let d = 4.0 * r * (1.0 + rng.random::<f64>());
                [0, 1, 2].map(|i| (f64::from(target[i]) + d * w[i]) as f32)
            };
            let make =
                |origin: [f32; 3], direction: [f32; 3], linear, translation| OrientedBoxCase {
                    origin,
                    direction,
                    linear,
                    translation,
                };
            let case = match k % n {
                0 => {
                    let p = [(); 3].map(|_| rng.random_range(-0.95..0.95));
                    let d = unit_vector(&mut rng).map(|x| x as f32);
                    make(at(p), d, linear, translation)
                }
                1 => {
                    let mut p = [(); 3].map(|_| rng.random_range(-0.95..0.95));
                    p[rng.random_range(0..3)] = sign(&mut rng);
                    let d = unit_vector(&mut rng).map(|x| x as f32);
                    make(at(p), d, linear, translation)
                }
                2 => {
                    let j = rng.random_range(0..3);
                    let mut p = [(); 3].map(|_| rng.random_range(-1.2..1.2));
                    p[j] = -3.0 * sign(&mut rng);
                    let origin = at(p);
                    let s = if p[j] < 0.0 { 1.0 } else { -1.0 };
                    let direction = [0, 1, 2].map(|i| s * linear[3 * j + i]);
                    make(origin, direction, linear, translation)
                }
                3 | 4 => {
                    let mut p = [(); 3].map(|_| rng.random_range(-1.0..1.0));
                    let i = rng.random_range(0..3);
                    for (a, v) in p.iter_mut().enumerate() {
                        if a != i || k % n == 4 {
                            *v = sign(&mut rng);
                        }
                    }
                    let target = at(p);
                    let origin = afar(&mut rng, target);
                    let direction = [0, 1, 2].map(|a| target[a] - origin[a]);
                    make(origin, direction, linear, translation)
                }
                5 => {
                    let mut p = [(); 3].map(|_| rng.random_range(-1.0..1.0));
                    let i = rng.random_range(0..3);
                    let beyond = 1.0 + 10f64.powf(-rng.random_range(3.0..7.0));
                    for (a, v) in p.iter_mut().enumerate() {
                        if a != i {
                            *v = sign(&mut rng) * beyond;
                        }
                    }
                    let target = at(p);
                    let origin = afar(&mut rng, target);
                    let direction = [0, 1, 2].map(|a| target[a] - origin[a]);
                    make(origin, direction, linear, translation)
                }
                6 => {
                    let mut c = oriented_box_cases(4.0, 1, rng.random()).remove(0);
                    let j = rng.random_range(0..3);
                    for i in 0..3 {
                        c.linear[3 * j + i] = -c.linear[3 * j + i];
                    }
                    c
                }
                7 => {
                    let g: M3 = [(); 3].map(|_| [(); 3].map(|_| r * rng.random_range(-1.0..1.0)));
                    let Some(x) = invert(&g) else { continue };
                    let big = |m: &M3| m.iter().flatten().map(|v| v * v).sum::<f64>().sqrt();
                    if big(&g) * big(&x) > 100.0 {
                        continue;
                    }
                    let linear = cols_f32(&g);
                    let w = unit_vector(&mut rng);
                    let d = 4.0 * r * (1.0 + rng.random::<f64>()) * 3.0;
                    let origin = [0, 1, 2].map(|i| (centre[i] + d * w[i]) as f32);
                    let q = [(); 3].map(|_| 1.2 * rng.random_range(-1.0..1.0));
                    let l = mat_vec(&g, q);
                    let target = [0, 1, 2].map(|i| (centre[i] + l[i]) as f32);
                    let direction = [0, 1, 2].map(|a| target[a] - origin[a]);
                    make(origin, direction, linear, translation)
                }
                _ => {
                    let factor = if k % n == 8 { 1e6 } else { 1e-6 };
                    let c = oriented_box_cases(4.0, 1, rng.random()).remove(0);
                    let s = |v: [f32; 3]| v.map(|x| (f64::from(x) * factor) as f32);
                    let origin = s(c.origin);
                    let target = [0, 1, 2].map(|i| {
                        let t = f64::from(c.origin[i]) + f64::from(c.direction[i]);
                        (t * factor) as f32
                    });
                    OrientedBoxCase {
                        origin,
                        direction: [0, 1, 2].map(|i| target[i] - origin[i]),
                        linear: c.linear.map(|x| (f64::from(x) * factor) as f32),
                        translation: s(c.translation),
                    }
                }
            };
            if case.direction.iter().all(|&x| x == 0.0) {
                continue;
            }
            break case;
        })
        .collect()
}

/// Rays towards ellipsoids: a unit sphere at the object origin through a
/// random non-uniform M (semi-axes in a ratio up to 1 : 4, rotated), at
/// distance-to-size ratio `scale`, aimed as for the oriented box.
pub fn ellipsoid_cases(scale: f64, count: usize, seed: u64) -> Vec<EllipsoidCase> {
    oriented_box_cases(scale, count, seed)
        .into_iter()
        .map(|placed| EllipsoidCase {
            placed,
            centre: [0.0; 3],
            radius: 1.0,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const ALL: (f64, f64) = (0.0, f64::INFINITY);
    const IDENTITY: [f32; 9] = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];

    #[test]
    fn identity_cube_is_the_box_reference() {
        let h = closest_hit(
            [0.5, 0.25, -3.0],
            [0.0, 0.0, 2.0],
            IDENTITY,
            [0.0; 3],
            Object::Cube,
            ALL.0,
            ALL.1,
        )
        .unwrap();
        assert_eq!((h.t, h.normal, h.entering), (2.0, [0.0, 0.0, -1.0], true));
        let want = crate::boxes::closest_hit(
            [0.5, 0.25, -3.0],
            [0.0, 0.0, 2.0],
            [-1.0; 3],
            [1.0; 3],
            ALL.0,
            ALL.1,
        )
        .unwrap();
        assert_eq!(h, want);
    }

    #[test]
    fn scaled_and_moved_sphere() {
        // Semi-axes (4, 2, 1) at (0, 0, 10): along y from −10 the entry is at y = −2.
        let m = [4.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 1.0];
        let h = closest_hit(
            [0.0, -10.0, 10.0],
            [0.0, 3.0, 0.0],
            m,
            [0.0, 0.0, 10.0],
            Object::Sphere([0.0; 3], 1.0),
            ALL.0,
            ALL.1,
        )
        .unwrap();
        assert_eq!((h.t, h.normal, h.entering), (8.0, [0.0, -1.0, 0.0], true));
        let d =
            ellipsoid_distance_to_surface([0.0, -2.5, 10.0], m, [0.0, 0.0, 10.0], [0.0; 3], 1.0);
        assert!((d - 0.5).abs() < 0.05, "{d}");
    }

    #[test]
    fn box_distance_and_mirror() {
        let m = [2.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -1.0];
        assert!((box_distance_to_surface([3.0, 0.0, 0.0], m, [0.0; 3]) - 1.0).abs() < 1e-15);
        assert!((box_distance_to_surface([0.0, 0.0, 0.0], m, [0.0; 3]) - 1.0).abs() < 1e-15);
        assert!(
            (box_distance_to_surface([3.0, 2.0, 0.0], m, [0.0; 3]) - 2f64.sqrt()).abs() < 1e-15
        );
        // The mirror flips z: the face z′ = +1 is at world z = −1, and its
        // world normal is still outward (−z).
        let h = closest_hit(
            [0.0, 0.0, -5.0],
            [0.0, 0.0, 1.0],
            m,
            [0.0; 3],
            Object::Cube,
            ALL.0,
            ALL.1,
        )
        .unwrap();
        assert_eq!((h.t, h.normal, h.entering), (4.0, [0.0, 0.0, -1.0], true));
    }

    #[test]
    fn cases_follow_their_description() {
        for scale in [1.0, 1e2, 1e4, 1e6] {
            let cases = oriented_box_cases(scale, 2000, 3);
            let hits = cases
                .iter()
                .filter(|c| c.closest_hit(ALL.0, ALL.1).is_some())
                .count() as f64
                / 2000.0;
            assert!((0.2..0.8).contains(&hits), "scale {scale}: {hits}");
            for c in &cases {
                assert_eq!(OrientedBoxCase::from_inputs(&c.inputs()), *c);
            }
        }
        let hard = oriented_box_hard_cases(200, 1);
        for (k, c) in hard.iter().enumerate() {
            if k % HARD_KINDS.len() == 0 {
                assert!(box_contains(
                    c.origin.map(f64::from),
                    c.linear,
                    c.translation
                ));
            }
        }
    }
}
