//! Seeded test-ray distributions, shared by the tests, the benchmark and the
//! fuzz targets so that all of them measure the same rays.
//!
//! Every case is plain f32 data, generated in f64 and rounded to f32 once per
//! value; a direction aimed at a target is computed in f32 as
//! `target − origin`, exactly as a user would, and is not normalised.
//!
//! Reproducibility: the random numbers come from `rand_pcg::Pcg64`, which is
//! platform-independent, and the geometry uses only correctly rounded IEEE
//! operations, except `exp2` (sphere radii) and `sin_cos` (ground
//! elevations), which come from the platform's math library. Those may differ
//! by an f64 ULP between platforms, which changes the rounded f32 value with
//! a probability of about 2⁻²⁹ per value.

use crate::vec3::{add, cross, dot, scale_vec, to_f32};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

/// A ray and a sphere, as the f32 values a user passes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SphereCase {
    /// The ray's origin.
    pub origin: [f32; 3],
    /// The ray's direction (nonzero, not normalised).
    pub direction: [f32; 3],
    /// The sphere's centre.
    pub centre: [f32; 3],
    /// The sphere's radius (positive).
    pub radius: f32,
}

impl SphereCase {
    /// The ten inputs in the order origin, direction, centre, radius (the
    /// form the conditioning test perturbs).
    pub fn inputs(&self) -> [f32; 10] {
        let [o, d, c] = [self.origin, self.direction, self.centre];
        [
            o[0],
            o[1],
            o[2],
            d[0],
            d[1],
            d[2],
            c[0],
            c[1],
            c[2],
            self.radius,
        ]
    }

    /// The inverse of [`inputs`](Self::inputs).
    ///
    /// # Panics
    ///
    /// If `inputs` does not hold exactly ten values.
    pub fn from_inputs(inputs: &[f32]) -> SphereCase {
        assert_eq!(inputs.len(), 10, "a sphere case has 10 inputs");
        let v = |i: usize| [inputs[i], inputs[i + 1], inputs[i + 2]];
        SphereCase {
            origin: v(0),
            direction: v(3),
            centre: v(6),
            radius: inputs[9],
        }
    }
}

/// A ray and a plane `a·x + b·y + c·z + d = 0`, as the f32 values a user
/// passes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlaneCase {
    /// The ray's origin.
    pub origin: [f32; 3],
    /// The ray's direction (nonzero, not normalised).
    pub direction: [f32; 3],
    /// The raw coefficients `[a, b, c, d]` (the normal is not normalised).
    pub coeffs: [f32; 4],
}

impl PlaneCase {
    /// The ten inputs in the order origin, direction, coefficients.
    pub fn inputs(&self) -> [f32; 10] {
        let [o, d] = [self.origin, self.direction];
        let [a, b, c, k] = self.coeffs;
        [o[0], o[1], o[2], d[0], d[1], d[2], a, b, c, k]
    }

    /// The inverse of [`inputs`](Self::inputs).
    ///
    /// # Panics
    ///
    /// If `inputs` does not hold exactly ten values.
    pub fn from_inputs(inputs: &[f32]) -> PlaneCase {
        assert_eq!(inputs.len(), 10, "a plane case has 10 inputs");
        PlaneCase {
            origin: [inputs[0], inputs[1], inputs[2]],
            direction: [inputs[3], inputs[4], inputs[5]],
            coeffs: [inputs[6], inputs[7], inputs[8], inputs[9]],
        }
    }
}

/// Rays from outside toward spheres, at distance-to-size ratio `scale`
/// (the report uses 1, 10², 10⁴, 10⁶).
///
/// Per case: radius `r = 0.5·4^u` (log-uniform in [0.5, 2)); centre uniform
/// in [−2, 2)³; origin at distance `D = scale·r·(1 + u′)` from the centre,
/// u′ uniform in [0, 1), in a direction uniform on the unit sphere; target
/// `centre + 1.5·r·p`, p uniform in the unit disc perpendicular to the
/// centre–origin line; direction `target − origin` in f32. For far origins
/// about (1/1.5)² ≈ 44% of the rays hit; the rest pass beyond the rim.
pub fn sphere_cases(scale: f64, count: usize, seed: u64) -> Vec<SphereCase> {
    let mut rng = Pcg64::seed_from_u64(seed);
    (0..count)
        .map(|_| {
            let (centre, radius) = random_sphere(&mut rng);
            let distance = scale * radius * (1.0 + rng.random::<f64>());
            let w = unit_vector(&mut rng);
            let origin = add(centre, scale_vec(distance, w));
            let (e1, e2) = perpendicular_basis(w);
            let [x, y] = unit_disc(&mut rng);
            let offset = add(scale_vec(x, e1), scale_vec(y, e2));
            let target = add(centre, scale_vec(1.5 * radius, offset));
            let origin = to_f32(origin);
            SphereCase {
                origin,
                direction: aim(origin, to_f32(target)),
                centre: to_f32(centre),
                radius: radius as f32,
            }
        })
        .collect()
}

/// Rays skimming a huge ball from just above its top: "ground" at the
/// origin.
///
/// Per case: centre `(0, −radius, 0)`; origin `(x, 0.01, z)`, x and z uniform
/// in [−1, 1); direction the unit vector (computed in f64, rounded to f32)
/// at an angle below the horizon uniform in [1°, 90°] and an azimuth uniform
/// in [0°, 360°). Every ray hits (for any radius above 66, where even a 1°
/// ray cannot pass over the curved surface), at t ≈ 0.01/sin(angle). Radii
/// used: 10⁴, 10⁵, 10⁶.
pub fn sphere_ground_cases(radius: f32, count: usize, seed: u64) -> Vec<SphereCase> {
    let mut rng = Pcg64::seed_from_u64(seed);
    (0..count)
        .map(|_| {
            let x = rng.random_range(-1.0..1.0);
            let z = rng.random_range(-1.0..1.0);
            let below = rng.random_range(1f64.to_radians()..=90f64.to_radians());
            let (sin, cos) = below.sin_cos();
            let [ax, az] = unit_circle(&mut rng);
            SphereCase {
                origin: [x as f32, 0.01, z as f32],
                direction: to_f32([cos * ax, -sin, cos * az]),
                centre: [0.0, -radius, 0.0],
                radius,
            }
        })
        .collect()
}

/// Rays starting strictly inside spheres.
///
/// Per case: radius and centre as in [`sphere_cases`]; origin at distance
/// uniform in [0, 0.99·r] from the centre in a direction uniform on the unit
/// sphere; ray direction uniform on the unit sphere (rounded to f32). Every
/// ray exits.
pub fn sphere_inside_cases(count: usize, seed: u64) -> Vec<SphereCase> {
    let mut rng = Pcg64::seed_from_u64(seed);
    (0..count)
        .map(|_| {
            let (centre, radius) = random_sphere(&mut rng);
            let distance = rng.random_range(0.0..=0.99) * radius;
            let origin = add(centre, scale_vec(distance, unit_vector(&mut rng)));
            SphereCase {
                origin: to_f32(origin),
                direction: to_f32(unit_vector(&mut rng)),
                centre: to_f32(centre),
                radius: radius as f32,
            }
        })
        .collect()
}

/// Rays and planes at distance `scale` (the distance-to-size ratio; planes
/// have no size, so it is the distance in units).
///
/// Per case: raw normal `(a, b, c)` with components uniform in [−1, 1)
/// (redrawn while `|n| < 0.1`), `d` uniform in [−1, 1); origin = the plane's
/// point nearest the world origin, plus a lateral offset uniform in the disc
/// of radius `scale` in the plane, plus `±scale·(0.5 + u)` along the unit
/// normal (fair sign, u uniform in [0, 1)); direction uniform on the unit
/// sphere (rounded to f32), so about half the rays hit, grazing ones
/// included.
pub fn plane_cases(scale: f64, count: usize, seed: u64) -> Vec<PlaneCase> {
    let mut rng = Pcg64::seed_from_u64(seed);
    (0..count)
        .map(|_| {
            let (n, length) = loop {
                let n = [(); 3].map(|_| rng.random_range(-1.0..1.0));
                let length = dot(n, n).sqrt();
                if length >= 0.1 {
                    break (n, length);
                }
            };
            let d = rng.random_range(-1.0..1.0);
            let unit = scale_vec(1.0 / length, n);
            let foot = scale_vec(-d / length, unit);
            let (e1, e2) = perpendicular_basis(unit);
            let [x, y] = unit_disc(&mut rng);
            let lateral = add(scale_vec(scale * x, e1), scale_vec(scale * y, e2));
            let side = if rng.random::<bool>() { 1.0 } else { -1.0 };
            let height = side * scale * (0.5 + rng.random::<f64>());
            let origin = add(add(foot, lateral), scale_vec(height, unit));
            let [a, b, c] = to_f32(n);
            PlaneCase {
                origin: to_f32(origin),
                direction: to_f32(unit_vector(&mut rng)),
                coeffs: [a, b, c, d as f32],
            }
        })
        .collect()
}

/// Radius log-uniform in [0.5, 2) and centre uniform in [−2, 2)³.
fn random_sphere(rng: &mut Pcg64) -> ([f64; 3], f64) {
    let radius = 0.5 * (2.0 * rng.random::<f64>()).exp2();
    let centre = [(); 3].map(|_| rng.random_range(-2.0..2.0));
    (centre, radius)
}

/// Uniform on the unit sphere, by rejection from the cube (no trigonometry,
/// so it is reproducible everywhere); points near the centre are rejected
/// too, so normalising them loses nothing.
fn unit_vector(rng: &mut Pcg64) -> [f64; 3] {
    loop {
        let p = [(); 3].map(|_| rng.random_range(-1.0..1.0));
        let length2 = dot(p, p);
        if (1e-4..=1.0).contains(&length2) {
            return scale_vec(1.0 / length2.sqrt(), p);
        }
    }
}

/// Uniform in the open unit disc, by rejection from the square.
fn unit_disc(rng: &mut Pcg64) -> [f64; 2] {
    loop {
        let [x, y] = [(); 2].map(|_| rng.random_range(-1.0..1.0));
        if x * x + y * y < 1.0 {
            return [x, y];
        }
    }
}

/// Uniform on the unit circle: a disc point, normalised.
fn unit_circle(rng: &mut Pcg64) -> [f64; 2] {
    loop {
        let [x, y] = unit_disc(rng);
        let length2 = x * x + y * y;
        if length2 >= 1e-4 {
            let length = length2.sqrt();
            return [x / length, y / length];
        }
    }
}

/// Two unit vectors completing the unit vector `w` to an orthonormal basis:
/// cross `w` with the axis it is least aligned with (no near-parallel cross
/// product), then cross again.
fn perpendicular_basis(w: [f64; 3]) -> ([f64; 3], [f64; 3]) {
    let magnitudes = w.map(f64::abs);
    let axis = if magnitudes[0] <= magnitudes[1] && magnitudes[0] <= magnitudes[2] {
        [1.0, 0.0, 0.0]
    } else if magnitudes[1] <= magnitudes[2] {
        [0.0, 1.0, 0.0]
    } else {
        [0.0, 0.0, 1.0]
    };
    let e1 = cross(axis, w);
    let e1 = scale_vec(1.0 / dot(e1, e1).sqrt(), e1);
    (e1, cross(w, e1))
}

/// The direction from `origin` to `target`, subtracted in f32 as a user
/// would.
fn aim(origin: [f32; 3], target: [f32; 3]) -> [f32; 3] {
    [0, 1, 2].map(|i| target[i] - origin[i])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{plane, sphere};

    const N: usize = 4000;

    fn distance(a: [f32; 3], b: [f32; 3]) -> f64 {
        let d = [0, 1, 2].map(|i| f64::from(a[i]) - f64::from(b[i]));
        dot(d, d).sqrt()
    }

    fn sphere_hit_rate(cases: &[SphereCase]) -> f64 {
        let hits = cases
            .iter()
            .filter(|c| {
                sphere::closest_hit(
                    c.origin,
                    c.direction,
                    c.centre,
                    c.radius,
                    0.0,
                    f64::INFINITY,
                )
                .is_some()
            })
            .count();
        hits as f64 / cases.len() as f64
    }

    #[test]
    fn inputs_round_trip() {
        let s = sphere_cases(1.0, 3, 1);
        for case in &s {
            assert_eq!(SphereCase::from_inputs(&case.inputs()), *case);
            assert_eq!(case.inputs()[9], case.radius);
        }
        for case in &plane_cases(1.0, 3, 1) {
            assert_eq!(PlaneCase::from_inputs(&case.inputs()), *case);
            assert_eq!(case.inputs()[6..], case.coeffs);
        }
    }

    #[test]
    fn distributions_are_deterministic_per_seed() {
        assert_eq!(sphere_cases(1e2, 50, 9), sphere_cases(1e2, 50, 9));
        assert_ne!(sphere_cases(1e2, 50, 9), sphere_cases(1e2, 50, 10));
        assert_eq!(plane_cases(1.0, 50, 9), plane_cases(1.0, 50, 9));
        assert_eq!(sphere_inside_cases(50, 2), sphere_inside_cases(50, 2));
        assert_eq!(
            sphere_ground_cases(1e6, 50, 2),
            sphere_ground_cases(1e6, 50, 2)
        );
        assert_eq!(sphere_cases(1.0, 20, 3).len(), 20);
    }

    #[test]
    fn sphere_cases_follow_their_description() {
        for scale in [1.0, 1e2, 1e4, 1e6] {
            let cases = sphere_cases(scale, N, 42);
            for c in &cases {
                let r = f64::from(c.radius);
                assert!((0.5..=2.0).contains(&r));
                assert!(c.centre.iter().all(|x| (-2.0..=2.0).contains(x)));
                let ratio = distance(c.origin, c.centre) / (scale * r);
                assert!((1.0 - 1e-6..=2.0 + 1e-6).contains(&ratio), "ratio {ratio}");
            }
            let rate = sphere_hit_rate(&cases);
            // (1/1.5)² for far origins; about 0.82 at scale 1, where the
            // silhouette seen from D ∈ [r, 2r) covers much of the disc.
            let expected = if scale == 1.0 { 0.78..0.86 } else { 0.42..0.47 };
            assert!(expected.contains(&rate), "scale {scale}: hit rate {rate}");
        }
    }

    #[test]
    fn ground_cases_start_just_above_and_all_hit() {
        for radius in [1e4, 1e5, 1e6] {
            let cases = sphere_ground_cases(radius, N, 5);
            for c in &cases {
                assert_eq!(c.centre, [0.0, -radius, 0.0]);
                assert_eq!(c.origin[1], 0.01);
                let d = c.direction.map(f64::from);
                let sin_below = -d[1] / dot(d, d).sqrt();
                let (lo, hi) = (1f64.to_radians().sin(), 1.0);
                assert!(sin_below > lo * (1.0 - 1e-6) && sin_below <= hi);
            }
            assert_eq!(sphere_hit_rate(&cases), 1.0);
        }
    }

    #[test]
    fn inside_cases_start_inside() {
        let cases = sphere_inside_cases(N, 8);
        for c in &cases {
            assert!(distance(c.origin, c.centre) < 0.99 * f64::from(c.radius) + 1e-6);
            let o = c.origin.map(f64::from);
            assert!(sphere::contains(o, c.centre, c.radius));
        }
        assert_eq!(sphere_hit_rate(&cases), 1.0);
    }

    #[test]
    fn plane_cases_follow_their_description() {
        for scale in [1.0, 1e2, 1e4, 1e6] {
            let cases = plane_cases(scale, N, 77);
            let mut hits = 0;
            for c in &cases {
                let n = [c.coeffs[0], c.coeffs[1], c.coeffs[2]].map(f64::from);
                assert!(dot(n, n).sqrt() >= 0.1 - 1e-6);
                let o = c.origin.map(f64::from);
                let height = plane::distance_to_surface(o, c.coeffs) / scale;
                assert!(
                    (0.5 - 1e-6..=1.5 + 1e-6).contains(&height),
                    "height {height}"
                );
                let hit = plane::closest_hit(c.origin, c.direction, c.coeffs, 0.0, f64::INFINITY);
                hits += usize::from(hit.is_some());
            }
            let rate = hits as f64 / N as f64;
            assert!(
                (0.47..0.53).contains(&rate),
                "scale {scale}: hit rate {rate}"
            );
        }
    }
}
