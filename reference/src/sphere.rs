//! The solid ball `|x − c|² ≤ r²`.
//!
//! # Method
//!
//! Along the exact ray `o + s·D` (the f32 direction `D`, not normalised) the
//! ball's boundary is the zero set of
//!
//! ```text
//! g(s) = |f + s·D|² − r²,    f = o − c,
//! ```
//!
//! evaluated in double-double arithmetic from the exact inputs (`f` and `r²`
//! are exact, each `Dᵢ` is exact), with `s` itself a double-double so that a
//! root can be resolved far below an f64 ULP of `s` (a far small sphere can
//! be narrower than that ULP). The steps:
//!
//! 1. `s_mid = −(f·D)/(D·D)`, the parameter of the point of the line nearest
//!    the centre.
//! 2. `g(s_mid) = |f + s_mid·D|² − r²`, the squared distance of the line from
//!    the centre less r²: positive is a miss, zero a tangent touch, and
//!    otherwise the half-chord is `h = √(−g(s_mid)/(D·D))`.
//! 3. The roots start at `s_mid ± h`. The one near the origin may carry the
//!    cancellation error of `s_mid − h` (about `u·s_mid`, u = 2⁻⁵³, when the
//!    origin is near the surface of a huge sphere); step 4 removes it.
//! 4. Each root is polished by Newton's method on `g`, stopping when the step
//!    falls below what `g` can resolve, stops shrinking, or stops decreasing
//!    `|g|` (the noise of `g` is reached), or would cross `s_mid` to the
//!    other root; one or two steps are taken, at most six.
//! 5. The distance is `t = s·|D|`.
//!
//! # Accuracy
//!
//! At a root, `g` is evaluated with an absolute error of about
//! `u²·r·(10r + 4t)`, and `|g′| = 2·|D|·H` where H is the half-chord length
//! (in distance units), so the relative error of t is below about
//!
//! ```text
//! 2u + u²·(r/H)·(5r/t + 2),
//! ```
//!
//! that is about 2u ≈ 2.2·10⁻¹⁶ (under 3·10⁻⁹ f32 ULP) unless the ray
//! passes within `H ≈ 2u·r` of tangency or the root is within about `5u·r`
//! of the origin. Hit or miss is decided by the sign of `g(s_mid)` and is right
//! unless `H < u·√(r·(10r + 4t_mid))` (`H/r` below 10⁻¹² for the farthest
//! origins of [`rays`](crate::rays)); a touch is reported only when
//! `g(s_mid)` is exactly zero in double-double. The crate documentation
//! gives the error measured against 500-bit arithmetic.

use crate::dd::{dot, norm, two_prod, two_sum, Dd};
use crate::hit::{RefHit, RefSpan};
use crate::ray::ExactRay;

/// Newton steps allowed per root: one or two reach the resolution of `g`
/// from the starting values, so this bound only caps pathological cases.
const MAX_NEWTON_STEPS: usize = 6;

/// 2⁻¹⁰⁰: the relative resolution of double-double sums, with margin.
const DD_RESOLUTION: f64 = 7.888_609_052_210_118e-31;

/// The first crossing of the sphere's surface with `t_min < t < t_max` (open
/// range), t being the distance along the ray.
///
/// A ray starting inside returns the exit; a tangent ray returns the touch
/// point with `entering = true`. `normal` is the outward unit normal.
/// Returns `None` on a miss, or if the ray or the sphere is invalid (zero or
/// non-finite direction, non-finite values, radius not `> 0`).
pub fn closest_hit(
    origin: [f32; 3],
    direction: [f32; 3],
    centre: [f32; 3],
    radius: f32,
    t_min: f64,
    t_max: f64,
) -> Option<RefHit> {
    let ball = Ball::new(origin, direction, centre, radius)?;
    match ball.roots() {
        Roots::Miss => None,
        Roots::Touch(s) => ball.hit(s, true, t_min, t_max),
        Roots::Pair(s0, s1) => ball
            .hit(s0, true, t_min, t_max)
            .or_else(|| ball.hit(s1, false, t_min, t_max)),
    }
}

/// The interval of the whole line inside the ball, `[t0, t1]` with the roots
/// unclipped, if it shares a point with the open range `(t_min, t_max)`;
/// otherwise (or on a miss, or for an invalid ray or sphere) empty. A tangent
/// ray gives the one-point span `[t, t]`.
pub fn spans(
    origin: [f32; 3],
    direction: [f32; 3],
    centre: [f32; 3],
    radius: f32,
    t_min: f64,
    t_max: f64,
) -> Vec<RefSpan> {
    let Some(ball) = Ball::new(origin, direction, centre, radius) else {
        return Vec::new();
    };
    let (s0, s1) = match ball.roots() {
        Roots::Miss => return Vec::new(),
        Roots::Touch(s) => (s, s),
        Roots::Pair(s0, s1) => (s0, s1),
    };
    let span = RefSpan {
        t_enter: ball.distance(s0),
        t_exit: ball.distance(s1),
    };
    Some(span)
        .filter(|span| span.overlaps(t_min, t_max))
        .into_iter()
        .collect()
}

/// The distance `| |p − c| − r |` from `point` to the sphere's surface, with
/// a relative error of a few f64 ULPs even for points very near the surface.
/// NaN if the point or the sphere is invalid.
pub fn distance_to_surface(point: [f64; 3], centre: [f32; 3], radius: f32) -> f64 {
    let Some(excess) = squared_excess(point, centre, radius) else {
        return f64::NAN;
    };
    // |p−c|² − r² = (|p−c| − r)(|p−c| + r): dividing the accurate difference
    // of squares by the sum (no cancellation) gives the distance accurately.
    let distance_from_centre = excess.sum.to_f64().sqrt();
    let denominator = distance_from_centre + f64::from(radius);
    if denominator == 0.0 {
        return 0.0;
    }
    (excess.value.to_f64() / denominator).abs()
}

/// Whether `point` is in the closed ball, `|p − c|² ≤ r²`, decided from a
/// double-double difference (correct unless the point is within ~10⁻³⁰·r² of
/// the surface in `|p − c|²`). False if the point or the sphere is invalid.
pub fn contains(point: [f64; 3], centre: [f32; 3], radius: f32) -> bool {
    squared_excess(point, centre, radius).is_some_and(|excess| excess.value.signum() <= 0.0)
}

/// `|p − c|²` and `|p − c|² − r²` in double-double.
struct SquaredExcess {
    sum: Dd,
    value: Dd,
}

/// `None` for a non-finite point or an invalid sphere.
fn squared_excess(point: [f64; 3], centre: [f32; 3], radius: f32) -> Option<SquaredExcess> {
    let centre = valid_centre(centre, radius)?;
    if !point.iter().all(|x| x.is_finite()) {
        return None;
    }
    let r = f64::from(radius);
    // p − c exactly: each difference is a TwoSum.
    let v = [0, 1, 2].map(|i| two_sum(point[i], -centre[i]));
    let sum = v[0].square() + v[1].square() + v[2].square();
    Some(SquaredExcess {
        sum,
        value: sum - two_prod(r, r),
    })
}

/// The centre in f64 if the sphere is valid (finite, radius > 0).
fn valid_centre(centre: [f32; 3], radius: f32) -> Option<[f64; 3]> {
    let valid = centre.iter().all(|x| x.is_finite()) && radius.is_finite() && radius > 0.0;
    valid.then(|| centre.map(f64::from))
}

/// The roots of `g`, as parameters `s` along the exact direction.
enum Roots {
    Miss,
    /// A double root: the ray touches the surface.
    Touch(Dd),
    /// Two roots, `s0 ≤ s1`.
    Pair(Dd, Dd),
}

/// Which root a Newton iteration is refining: it must stay on that side of
/// `s_mid`.
#[derive(Clone, Copy)]
enum Side {
    Near,
    Far,
}

/// A valid ray and ball, with the exact quantities `g` is built from.
struct Ball {
    ray: ExactRay,
    /// `f = o − c`, exact.
    f: [Dd; 3],
    /// `r²`, exact.
    r2: Dd,
    /// `D·D`, exact to double-double.
    dd: Dd,
    /// `|f|`, within an f64 ULP or so.
    f_len: f64,
}

impl Ball {
    fn new(origin: [f32; 3], direction: [f32; 3], centre: [f32; 3], radius: f32) -> Option<Ball> {
        let ray = ExactRay::from_f32(origin, direction)?;
        let centre = valid_centre(centre, radius)?;
        let r = f64::from(radius);
        // TwoSum makes o − c exact whatever the magnitudes.
        let f = [0, 1, 2].map(|i| two_sum(ray.origin[i], -centre[i]));
        Some(Ball {
            ray,
            f,
            r2: two_prod(r, r),
            dd: dot(ray.dir, ray.dir),
            f_len: norm(f.map(Dd::to_f64)),
        })
    }

    /// `q(s) = f + s·D`, the offset of the ray point from the centre.
    fn offset(&self, s: Dd) -> [Dd; 3] {
        [0, 1, 2].map(|i| self.f[i] + s.mul_f64(self.ray.dir[i]))
    }

    /// `g(s)` in double-double, and `g′(s) = 2·q·D` (rounded: only Newton's
    /// step size depends on it).
    fn g(&self, s: Dd) -> (Dd, f64) {
        let q = self.offset(s);
        let d = self.ray.dir;
        let g = q[0].square() + q[1].square() + q[2].square() - self.r2;
        let slope = 2.0 * (q[0].hi * d[0] + q[1].hi * d[1] + q[2].hi * d[2]);
        (g, slope)
    }

    /// Steps 1–4 of the module documentation.
    fn roots(&self) -> Roots {
        let d = self.ray.dir;
        // 1. Nearest point of the line to the centre, in double-double: the
        //    roots are resolved relative to it.
        let f_dot_d = self.f[0].mul_f64(d[0]) + self.f[1].mul_f64(d[1]) + self.f[2].mul_f64(d[2]);
        let s_mid = -(f_dot_d / self.dd);
        // 2. The line's squared distance from the centre, less r²: cancels
        //    near tangency, hence double-double.
        let (g_mid, _) = self.g(s_mid);
        let side = g_mid.signum();
        if side > 0.0 {
            return Roots::Miss;
        }
        if side == 0.0 {
            return Roots::Touch(s_mid);
        }
        let half_chord = Dd::from_f64((-g_mid.to_f64() / self.dd.to_f64()).sqrt());
        // 3–4. Start at s_mid ± h, polish against the double-double g.
        Roots::Pair(
            self.polish(s_mid - half_chord, s_mid, Side::Near),
            self.polish(s_mid + half_chord, s_mid, Side::Far),
        )
    }

    /// Newton's method on `g` from `s`, stopping when the step is below the
    /// resolution of `g`, stops shrinking or stops decreasing `|g|` (the
    /// noise of `g` is reached), when it would cross `s_mid`, or when it is
    /// not finite (zero slope).
    fn polish(&self, mut s: Dd, s_mid: Dd, side: Side) -> Dd {
        let (mut g, mut slope) = self.g(s);
        let mut last_step = f64::INFINITY;
        for _ in 0..MAX_NEWTON_STEPS {
            let step = g.to_f64() / slope;
            if !step.is_finite() || step.abs() >= last_step {
                break;
            }
            let next = s - Dd::from_f64(step);
            let offset = (next - s_mid).signum();
            let stays = match side {
                Side::Near => offset <= 0.0,
                Side::Far => offset >= 0.0,
            };
            if !stays {
                break;
            }
            let (g_next, slope_next) = self.g(next);
            if g_next.to_f64().abs() > g.to_f64().abs() {
                break;
            }
            (s, g, slope, last_step) = (next, g_next, slope_next, step.abs());
            if last_step <= self.resolution(s) {
                break;
            }
        }
        s
    }

    /// The smallest change of `s` that `g` can see: each `qᵢ = fᵢ + s·Dᵢ` is
    /// resolved to about 2⁻¹⁰⁰ of `|f| + |s|·|D|`.
    fn resolution(&self, s: Dd) -> f64 {
        DD_RESOLUTION * (self.f_len / self.ray.len + s.hi.abs())
    }

    /// The distance along the ray at parameter `s`.
    fn distance(&self, s: Dd) -> f64 {
        s.mul_f64(self.ray.len).to_f64()
    }

    /// The crossing at parameter `s`, if its distance is in `(t_min, t_max)`.
    fn hit(&self, s: Dd, entering: bool, t_min: f64, t_max: f64) -> Option<RefHit> {
        let t = self.distance(s);
        (t_min < t && t < t_max).then(|| RefHit {
            t,
            normal: self.normal(s),
            entering,
        })
    }

    /// The outward unit normal `q(s)/|q(s)|`; `−D/|D|` in the degenerate case
    /// `q = 0` (impossible for `r > 0`, kept so no NaN can escape).
    fn normal(&self, s: Dd) -> [f64; 3] {
        let q = self.offset(s).map(Dd::to_f64);
        let len = norm(q);
        if len > 0.0 {
            q.map(|x| x / len)
        } else {
            self.ray.unit().dir.map(|x| -x)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ray::RefRay;

    const ALL: (f64, f64) = (0.0, f64::INFINITY);

    fn hit(o: [f32; 3], d: [f32; 3], c: [f32; 3], r: f32) -> Option<RefHit> {
        closest_hit(o, d, c, r, ALL.0, ALL.1)
    }

    #[test]
    fn head_on_hit_is_exact() {
        let h = hit([0.0, 0.0, -5.0], [0.0, 0.0, 1.0], [0.0; 3], 1.0).unwrap();
        assert_eq!(h.t, 4.0);
        assert_eq!(h.normal, [0.0, 0.0, -1.0]);
        assert!(h.entering);
        // An unnormalised direction gives the same distance.
        let h = hit([0.0, 0.0, -5.0], [0.0, 0.0, 0.1], [0.0; 3], 1.0).unwrap();
        assert_eq!(h.t, 4.0);
    }

    #[test]
    fn from_inside_returns_the_exit() {
        let h = hit([0.0; 3], [0.0, 3.0, 4.0], [0.0; 3], 2.0).unwrap();
        assert_eq!(h.t, 2.0);
        assert!(!h.entering);
        assert!(
            (h.normal[1] - 0.6).abs() <= f64::EPSILON && (h.normal[2] - 0.8).abs() <= f64::EPSILON
        );
        let s = spans([0.0; 3], [0.0, 0.0, 1.0], [0.0; 3], 2.0, 0.0, 1.0);
        assert_eq!(
            s,
            vec![RefSpan {
                t_enter: -2.0,
                t_exit: 2.0
            }]
        );
    }

    #[test]
    fn range_is_open_and_respected() {
        let o = [0.0, 0.0, -5.0];
        let d = [0.0, 0.0, 1.0];
        // Excluding the entry gives the exit; excluding both gives nothing.
        let h = closest_hit(o, d, [0.0; 3], 1.0, 4.0, 10.0).unwrap();
        assert_eq!((h.t, h.entering), (6.0, false));
        assert!(closest_hit(o, d, [0.0; 3], 1.0, 0.0, 4.0).is_none());
        assert!(closest_hit(o, d, [0.0; 3], 1.0, 6.0, 10.0).is_none());
        assert!(spans(o, d, [0.0; 3], 1.0, 6.0, 10.0).is_empty());
        assert_eq!(spans(o, d, [0.0; 3], 1.0, 5.9, 10.0).len(), 1);
    }

    #[test]
    fn tangent_ray_touches_once() {
        let h = hit([1.0, 0.0, -5.0], [0.0, 0.0, 1.0], [0.0; 3], 1.0).unwrap();
        assert_eq!(h.t, 5.0);
        assert!(h.entering);
        assert_eq!(h.normal, [1.0, 0.0, 0.0]);
        let s = spans([1.0, 0.0, -5.0], [0.0, 0.0, 1.0], [0.0; 3], 1.0, 0.0, 9.0);
        assert_eq!(
            s,
            vec![RefSpan {
                t_enter: 5.0,
                t_exit: 5.0
            }]
        );
        // One f32 step further out misses.
        let beyond = 1.0f32 + f32::EPSILON;
        assert!(hit([beyond, 0.0, -5.0], [0.0, 0.0, 1.0], [0.0; 3], 1.0).is_none());
    }

    #[test]
    fn near_tangent_chord_is_accurate() {
        // x = 1 − 2⁻²⁴: half-chord √(1 − x²) = √(2⁻²³ − 2⁻⁴⁸).
        let x = 1.0f32 - f32::EPSILON / 2.0;
        let s = spans([x, 0.0, -5.0], [0.0, 0.0, 1.0], [0.0; 3], 1.0, 0.0, 9.0);
        let h = (2f64.powi(-23) - 2f64.powi(-48)).sqrt();
        assert!((s[0].t_enter - (5.0 - h)).abs() <= 4.0 * f64::EPSILON * 5.0);
        assert!((s[0].t_exit - (5.0 + h)).abs() <= 4.0 * f64::EPSILON * 5.0);
    }

    #[test]
    fn miss_and_invalid_inputs_give_nothing() {
        assert!(hit([0.0, 2.0, -5.0], [0.0, 0.0, 1.0], [0.0; 3], 1.0).is_none());
        assert!(hit([0.0, 0.0, -5.0], [0.0, 0.0, -1.0], [0.0; 3], 1.0).is_none());
        assert!(hit([0.0; 3], [0.0; 3], [0.0; 3], 1.0).is_none());
        assert!(hit([0.0, 0.0, -5.0], [0.0, 0.0, 1.0], [0.0; 3], 0.0).is_none());
        assert!(hit([0.0, 0.0, -5.0], [0.0, 0.0, 1.0], [0.0; 3], -1.0).is_none());
        assert!(hit([0.0, 0.0, -5.0], [0.0, 0.0, 1.0], [f32::NAN; 3], 1.0).is_none());
        assert!(distance_to_surface([0.0; 3], [0.0; 3], f32::NAN).is_nan());
    }

    /// Vertical ray down onto the top of a huge ball centred at (0, −r, 0):
    /// t = y₀ + r − √(r² − ρ²) = y₀ + ρ²/(r + √(r² − ρ²)), free of
    /// cancellation.
    #[test]
    fn huge_ground_vertical_matches_closed_form() {
        for radius in [1e4f32, 1e5, 1e6] {
            for (x, z) in [(0.0f32, 0.0f32), (0.5, -0.25), (-1.0, 1.0), (0.123, 0.987)] {
                let y0 = 0.01f32;
                let h = hit([x, y0, z], [0.0, -1.0, 0.0], [0.0, -radius, 0.0], radius).unwrap();
                let (r, x, z) = (f64::from(radius), f64::from(x), f64::from(z));
                let rho2 = x * x + z * z;
                let expected = f64::from(y0) + rho2 / (r + (r * r - rho2).sqrt());
                assert!(
                    ((h.t - expected) / expected).abs() < 1e-14,
                    "r {radius}: {} vs {expected}",
                    h.t
                );
                assert!(h.entering && h.normal[1] > 0.999_999);
            }
        }
    }

    /// Ground rays at a slant: the hit point lies on the surface to within
    /// what f64 can represent of it.
    #[test]
    fn huge_ground_slant_hit_is_on_the_surface() {
        let centre = [0.0, -1e6f32, 0.0];
        let d = [0.6f32, -0.1, 0.3];
        let h = hit([0.3, 0.01, -0.7], d, centre, 1e6).unwrap();
        let ray = RefRay::from_f32([0.3, 0.01, -0.7], d).unwrap();
        let p = ray.at(h.t);
        // A t error δ moves the point off the surface by about δ·|n·dir|.
        let cos = -(h.normal[0] * ray.dir[0] + h.normal[1] * ray.dir[1] + h.normal[2] * ray.dir[2]);
        let t_error = distance_to_surface(p, centre, 1e6) / cos;
        assert!(t_error < 1e-15 * h.t, "t {} error {t_error}", h.t);
        // Roughly 0.01 / sin(elevation), far from the naive f64 formula's noise.
        assert!((h.t / (0.01 / -ray.dir[1]) - 1.0).abs() < 1e-4);
    }

    #[test]
    fn origin_on_the_surface() {
        // Leaving outward: no crossing after t = 0. Going inward: the far side.
        assert!(hit([0.0, 0.0, -1.0], [0.0, 0.0, -1.0], [0.0; 3], 1.0).is_none());
        let h = hit([0.0, 0.0, -1.0], [0.0, 0.0, 1.0], [0.0; 3], 1.0).unwrap();
        assert_eq!((h.t, h.entering), (2.0, false));
    }

    #[test]
    fn origin_just_outside_gives_tiny_t() {
        // Origin one f32 step above the unit sphere's top, ray straight down.
        let y = 1.0f32 + f32::EPSILON;
        let h = hit([0.0, y, 0.0], [0.0, -1.0, 0.0], [0.0; 3], 1.0).unwrap();
        assert_eq!(h.t, f64::from(f32::EPSILON));
        // Slanted: t solves t² − 2yt·cos + y² − 1 = 0; near root by Vieta.
        let h = hit([0.0, y, 0.0], [1.0, -1.0, 0.0], [0.0; 3], 1.0).unwrap();
        let (y, c) = (f64::from(y), std::f64::consts::FRAC_1_SQRT_2);
        let b = y * c;
        let far = b + (b * b - (y * y - 1.0)).sqrt();
        let near = (y - 1.0) * (y + 1.0) / far;
        assert!(((h.t - near) / near).abs() < 1e-15, "{} vs {near}", h.t);
    }

    #[test]
    fn far_sphere() {
        // 2·10⁶ away along +x; unit sphere at the origin.
        let h = hit([-2e6, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0; 3], 0.5).unwrap();
        assert_eq!(h.t, 2e6 - 0.5);
        let h = hit([-2e6, 0.25, 0.0], [1.0, 0.0, 0.0], [0.0; 3], 0.5).unwrap();
        let expected = 2e6 - (0.1875f64).sqrt();
        assert!((h.t - expected).abs() <= f64::EPSILON * 2e6);
    }

    #[test]
    fn tiny_far_sphere_is_resolved() {
        // r = 10⁻⁶ at 10¹¹: the whole ball is narrower than an f64 ULP of t
        // (1.5·10⁻⁵), so only the double-double parameter sees the hit (the
        // direction's length 3 makes s = t/3 inexact in f64).
        let (r, y) = (1e-6f32, 3e-7f32);
        let h = hit([-1e11, y, 0.0], [3.0, 0.0, 0.0], [0.0; 3], r).unwrap();
        assert_eq!(h.t, f64::from(1e11f32));
        let (r, y) = (f64::from(r), f64::from(y));
        let expected = [-(r * r - y * y).sqrt() / r, y / r, 0.0];
        assert!(
            (0..3).all(|i| (h.normal[i] - expected[i]).abs() < 1e-12),
            "{:?}",
            h.normal
        );
        assert!(hit(
            [-1e11, 2.0 * r as f32, 0.0],
            [1.0, 0.0, 0.0],
            [0.0; 3],
            r as f32
        )
        .is_none());
    }

    #[test]
    fn distance_and_containment() {
        assert_eq!(distance_to_surface([2.0, 0.0, 0.0], [0.0; 3], 1.0), 1.0);
        assert_eq!(distance_to_surface([0.0; 3], [0.0; 3], 1.0), 1.0);
        assert_eq!(
            distance_to_surface([1.0, 1.0, -1.0], [1.0, 1.0, 1.0], 0.5),
            1.5
        );
        // Just outside: the exact distance is p − 1 (Sterbenz), far below
        // f64's cancellation in |p| − r.
        let p = 1.0 + 1e-12;
        let dist = distance_to_surface([p, 0.0, 0.0], [0.0; 3], 1.0);
        assert!(((dist - (p - 1.0)) / (p - 1.0)).abs() < 1e-15);
        let p = [0.6, 0.8 + 1e-15, 0.0];
        let dist = distance_to_surface(p, [0.0; 3], 1.0);
        assert!(dist > 0.5e-15 && dist < 1.5e-15, "{dist}");
        assert!(contains([0.0; 3], [0.0; 3], 1.0));
        assert!(contains([1.0, 0.0, 0.0], [0.0; 3], 1.0));
        assert!(!contains([1.0 + f64::EPSILON, 0.0, 0.0], [0.0; 3], 1.0));
        assert!(!contains([0.0; 3], [0.0; 3], -1.0));
    }
}
