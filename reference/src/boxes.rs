//! The axis-aligned box `min ≤ p ≤ max` from the user's f32 corners, its
//! test cases, and their [`Case`] impl.
//!
//! # Method and accuracy
//!
//! Not slabs (the core's method): face by face. For each of the six faces
//! `xᵢ = f` (f = minᵢ or maxᵢ) with `Dᵢ ≠ 0`, the line `o + s·D` (D the f32
//! direction as given) meets the face's plane at `s = (f − oᵢ)/Dᵢ`, and the
//! crossing counts when the point lies in the face's closed rectangle:
//! for each other axis j, `minⱼ ≤ oⱼ + s·Dⱼ ≤ maxⱼ`. Multiplied through by
//! `Dᵢ` this is a comparison of products, `(minⱼ − oⱼ)·Dᵢ` against
//! `(f − oᵢ)·Dⱼ` (the sense flipped for `Dᵢ < 0`), with no division: the
//! differences are exact in double-double (TwoSum) and the products of a
//! double-double by an f32 value are exact too whenever the difference fits
//! in 53 bits (any two f32 values within a factor 2²⁹ of each other) and
//! within 2u² otherwise. A ray through an edge or a corner computed in f32
//! is therefore decided exactly: the point is on the boundary of both
//! rectangles, and both crossings count.
//!
//! The crossing's distance is `t = s·|D|`, the quotient in double-double:
//! relative error below 2u (u = 2⁻⁵³), that of `|D|` and the last rounding.
//!
//! The closest hit is the crossing of least t in the open range; at equal t
//! an entering crossing comes first, then the lower axis (the core's rule
//! for edges and corners). The span is from the least entering t to the
//! greatest exiting t.

use crate::dd::{two_sum, Dd};
use crate::hit::{RefHit, RefSpan};
use crate::measure::Case;
use crate::ray::ExactRay;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

/// One crossing of a face: its distance, axis, side and direction.
#[derive(Clone, Copy, Debug)]
struct Crossing {
    t: f64,
    axis: usize,
    on_max: bool,
    entering: bool,
}

/// `a − b` exactly, as a double-double.
fn diff(a: f64, b: f64) -> Dd {
    two_sum(a, -b)
}

/// Every face crossing of the whole line, or `None` for invalid input
/// (non-finite values, zero direction, min > max).
fn crossings(
    origin: [f32; 3],
    direction: [f32; 3],
    min: [f32; 3],
    max: [f32; 3],
) -> Option<Vec<Crossing>> {
    let ray = ExactRay::from_f32(origin, direction)?;
    let (lo, hi) = (min.map(f64::from), max.map(f64::from));
    let valid = lo.iter().chain(&hi).all(|x| x.is_finite()) && (0..3).all(|i| lo[i] <= hi[i]);
    if !valid {
        return None;
    }
    let (o, d) = (ray.origin, ray.dir);
    let mut out = Vec::new();
    for i in 0..3 {
        if d[i] == 0.0 {
            continue; // parallel to both faces of this axis
        }
        for (f, on_max) in [(lo[i], false), (hi[i], true)] {
            let a = diff(f, o[i]);
            // The crossing point's coordinate j, times Dᵢ, is
            // oⱼ·Dᵢ + a·Dⱼ; compare (boundⱼ − oⱼ)·Dᵢ with a·Dⱼ.
            let sign = d[i].signum();
            let inside = (0..3).filter(|&j| j != i).all(|j| {
                let reach = a.mul_f64(d[j]).mul_f64(sign);
                let below = diff(lo[j], o[j]).mul_f64(d[i]).mul_f64(sign);
                let above = diff(hi[j], o[j]).mul_f64(d[i]).mul_f64(sign);
                (reach - below).signum() >= 0.0 && (above - reach).signum() >= 0.0
            });
            if inside {
                let t = (a / Dd::from_f64(d[i])).mul_f64(ray.len).to_f64();
                // Entering through min when Dᵢ > 0, through max when Dᵢ < 0.
                let entering = on_max == (d[i] < 0.0);
                out.push(Crossing {
                    t,
                    axis: i,
                    on_max,
                    entering,
                });
            }
        }
    }
    Some(out)
}

/// The crossing of the box's surface with `t_min < t < t_max` (open range)
/// and the least t, t being the distance along the ray; at equal t an
/// entering crossing first, then the lower axis. `normal` is the face's
/// outward axis vector.
///
/// Returns `None` for a ray that does not meet the surface in the range, or
/// invalid input (zero or non-finite direction, non-finite corners,
/// min > max).
pub fn closest_hit(
    origin: [f32; 3],
    direction: [f32; 3],
    min: [f32; 3],
    max: [f32; 3],
    t_min: f64,
    t_max: f64,
) -> Option<RefHit> {
    let all = crossings(origin, direction, min, max)?;
    all.into_iter()
        .filter(|c| t_min < c.t && c.t < t_max)
        .min_by(|a, b| {
            a.t.total_cmp(&b.t)
                .then(b.entering.cmp(&a.entering))
                .then(a.axis.cmp(&b.axis))
        })
        .map(|c| {
            let mut normal = [0.0; 3];
            normal[c.axis] = if c.on_max { 1.0 } else { -1.0 };
            RefHit {
                t: c.t,
                normal,
                entering: c.entering,
            }
        })
}

/// The box's interval along the whole line, `[least entering t, greatest
/// exiting t]`, if the line meets the box and the interval shares a point
/// with the open range `(t_min, t_max)`; empty otherwise.
pub fn spans(
    origin: [f32; 3],
    direction: [f32; 3],
    min: [f32; 3],
    max: [f32; 3],
    t_min: f64,
    t_max: f64,
) -> Vec<RefSpan> {
    let Some(all) = crossings(origin, direction, min, max) else {
        return Vec::new();
    };
    let enter = all
        .iter()
        .filter(|c| c.entering)
        .map(|c| c.t)
        .min_by(f64::total_cmp);
    let exit = all
        .iter()
        .filter(|c| !c.entering)
        .map(|c| c.t)
        .max_by(f64::total_cmp);
    match (enter, exit) {
        (Some(t_enter), Some(t_exit)) => Some(RefSpan { t_enter, t_exit })
            .filter(|s| s.overlaps(t_min, t_max))
            .into_iter()
            .collect(),
        _ => Vec::new(),
    }
}

/// The distance from `point` to the box's surface: to the box for a point
/// outside, to the nearest face for a point inside (the differences of f64
/// values each round once: relative error below 2u). NaN for invalid input.
pub fn distance_to_surface(point: [f64; 3], min: [f32; 3], max: [f32; 3]) -> f64 {
    let (lo, hi) = (min.map(f64::from), max.map(f64::from));
    if !point.iter().all(|x| x.is_finite()) || !(0..3).all(|i| lo[i] <= hi[i]) {
        return f64::NAN;
    }
    if contains(point, min, max) {
        (0..3)
            .map(|i| (point[i] - lo[i]).min(hi[i] - point[i]))
            .fold(f64::INFINITY, f64::min)
    } else {
        let outside = |i: usize| (lo[i] - point[i]).max(point[i] - hi[i]).max(0.0);
        (0..3).map(|i| outside(i).powi(2)).sum::<f64>().sqrt()
    }
}

/// Whether `point` is in the closed box.
pub fn contains(point: [f64; 3], min: [f32; 3], max: [f32; 3]) -> bool {
    (0..3).all(|i| f64::from(min[i]) <= point[i] && point[i] <= f64::from(max[i]))
}

/// A ray and an axis-aligned box, as the f32 values a user passes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoxCase {
    /// The ray's origin.
    pub origin: [f32; 3],
    /// The ray's direction (nonzero, not normalised).
    pub direction: [f32; 3],
    /// The lower corner.
    pub min: [f32; 3],
    /// The upper corner.
    pub max: [f32; 3],
}

impl BoxCase {
    /// The twelve inputs in the order origin, direction, min, max.
    pub fn inputs(&self) -> [f32; 12] {
        let mut v = [0.0; 12];
        v[0..3].copy_from_slice(&self.origin);
        v[3..6].copy_from_slice(&self.direction);
        v[6..9].copy_from_slice(&self.min);
        v[9..12].copy_from_slice(&self.max);
        v
    }

    /// The inverse of [`inputs`](Self::inputs).
    ///
    /// # Panics
    ///
    /// If `inputs` does not hold exactly twelve values.
    pub fn from_inputs(inputs: &[f32]) -> BoxCase {
        assert_eq!(inputs.len(), 12, "a box case has 12 inputs");
        let v = |i: usize| [inputs[i], inputs[i + 1], inputs[i + 2]];
        BoxCase {
            origin: v(0),
            direction: v(3),
            min: v(6),
            max: v(9),
        }
    }
}

impl Case for BoxCase {
    fn inputs(&self) -> Vec<f32> {
        BoxCase::inputs(self).to_vec()
    }
    fn from_inputs(inputs: &[f32]) -> Self {
        BoxCase::from_inputs(inputs)
    }
    /// A perturbed input may put min above max: that box is empty, a miss.
    fn reference(&self, t_min: f64, t_max: f64) -> Option<RefHit> {
        closest_hit(
            self.origin,
            self.direction,
            self.min,
            self.max,
            t_min,
            t_max,
        )
    }
}

/// A random box: centre uniform in [−2, 2)³ and half-sizes per axis
/// `r·(0.25 + 0.75·u)`, with the size `r = 0.5·4^u` log-uniform in [0.5, 2)
/// (the largest half-size is at most r). Returns (centre, half-sizes, r).
fn random_box(rng: &mut Pcg64) -> ([f64; 3], [f64; 3], f64) {
    let r = 0.5 * (2.0 * rng.random::<f64>()).exp2();
    let centre = [(); 3].map(|_| rng.random_range(-2.0..2.0));
    let half = [(); 3].map(|_| r * (0.25 + 0.75 * rng.random::<f64>()));
    (centre, half, r)
}

fn corners(centre: [f64; 3], half: [f64; 3]) -> ([f32; 3], [f32; 3]) {
    (
        [0, 1, 2].map(|i| (centre[i] - half[i]) as f32),
        [0, 1, 2].map(|i| (centre[i] + half[i]) as f32),
    )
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

fn aim(origin: [f32; 3], target: [f32; 3]) -> [f32; 3] {
    [0, 1, 2].map(|i| target[i] - origin[i])
}

/// Rays from outside toward boxes, at distance-to-size ratio `scale` (the
/// report uses 1, 10², 10⁴, 10⁶; the size r bounds the half-sizes).
///
/// Per case: a box as in `random_box` (centre in [−2, 2)³, size r
/// log-uniform in [0.5, 2), half-sizes in [r/4, r]); origin at distance
/// `D = scale·r·(1 + u′)` from the centre in a uniform direction, moved out
/// of the box if it lands inside (only at scale 1); target
/// `centre + 1.5·(h ∘ q)` with q uniform in [−1, 1)³ (h the half-sizes);
/// direction `target − origin` in f32. About two thirds of the rays hit.
pub fn box_cases(scale: f64, count: usize, seed: u64) -> Vec<BoxCase> {
    let mut rng = Pcg64::seed_from_u64(seed);
    (0..count)
        .map(|_| loop {
            let (centre, half, r) = random_box(&mut rng);
            let distance = scale * r * (1.0 + rng.random::<f64>());
            let w = unit_vector(&mut rng);
            let origin = [0, 1, 2].map(|i| (centre[i] + distance * w[i]) as f32);
            let q = [(); 3].map(|_| rng.random_range(-1.0..1.0));
            let target = [0, 1, 2].map(|i| (centre[i] + 1.5 * half[i] * q[i]) as f32);
            let (min, max) = corners(centre, half);
            if contains(origin.map(f64::from), min, max) {
                continue;
            }
            break BoxCase {
                origin,
                direction: aim(origin, target),
                min,
                max,
            };
        })
        .collect()
}

/// The kinds of [`box_hard_cases`], in the order they cycle.
pub const HARD_KINDS: [&str; 9] = [
    "inside",
    "on_face",
    "parallel_on_slab_plane",
    "through_edge",
    "through_corner",
    "axis_aligned",
    "tiny_components",
    "huge_box",
    "tiny_box",
];

/// The hard cases, case k of kind `HARD_KINDS[k % 9]` (boxes as in
/// [`box_cases`] unless said otherwise):
///
/// - `inside`: origin uniform inside the box, direction uniform;
/// - `on_face`: origin on a face (one coordinate exactly minᵢ or maxᵢ, the
///   others inside), direction uniform (into or out of the box);
/// - `parallel_on_slab_plane`: origin with one coordinate exactly on a face
///   plane and the others within 2r of the centre, direction with that
///   component exactly zero (±0, either sign);
/// - `through_edge`: aimed at a point of an edge (two coordinates exactly
///   on face planes), from a uniform direction at 2–4 r;
/// - `through_corner`: aimed at a corner, likewise;
/// - `axis_aligned`: direction ±eᵢ (two components exactly zero, of random
///   sign), origin within 2r laterally and 3r back along the axis;
/// - `tiny_components`: aimed at the box (as [`box_cases`] at scale 4), then
///   one or two components multiplied by 10⁻¹⁰…10⁻³⁸;
/// - `huge_box`, `tiny_box`: the whole scene (box, origin, target) of
///   [`box_cases`] at scale 4 multiplied by 10⁶ or 10⁻⁶.
pub fn box_hard_cases(count: usize, seed: u64) -> Vec<BoxCase> {
    let mut rng = Pcg64::seed_from_u64(seed);
    (0..count)
        .map(|k| {
            let (centre, half, r) = random_box(&mut rng);
            let (min, max) = corners(centre, half);
            let (lo, hi) = (min.map(f64::from), max.map(f64::from));
            let inside_point =
                |rng: &mut Pcg64| [0, 1, 2].map(|i| rng.random_range(lo[i]..=hi[i]) as f32);
            let around = |rng: &mut Pcg64, reach: f64| {
                [0, 1, 2].map(|i| (centre[i] + reach * rng.random_range(-1.0..1.0)) as f32)
            };
            let face =
                |rng: &mut Pcg64, i: usize| if rng.random::<bool>() { max[i] } else { min[i] };
            let from_afar = |rng: &mut Pcg64, target: [f32; 3]| {
                let w = unit_vector(rng);
                let dist = r * rng.random_range(2.0..4.0);
                let origin = [0, 1, 2].map(|i| (f64::from(target[i]) + dist * w[i]) as f32);
                BoxCase {
                    origin,
                    direction: aim(origin, target),
                    min,
                    max,
                }
            };
            let uniform = |rng: &mut Pcg64| unit_vector(rng).map(|x| x as f32);
            match k % HARD_KINDS.len() {
                0 => BoxCase {
                    origin: inside_point(&mut rng),
                    direction: uniform(&mut rng),
                    min,
                    max,
                },
                1 => {
                    let mut origin = inside_point(&mut rng);
                    let i = rng.random_range(0..3);
                    origin[i] = face(&mut rng, i);
                    BoxCase {
                        origin,
                        direction: uniform(&mut rng),
                        min,
                        max,
                    }
                }
                2 => {
                    let mut origin = around(&mut rng, 2.0 * r);
                    let i = rng.random_range(0..3);
                    origin[i] = face(&mut rng, i);
                    let mut direction = uniform(&mut rng);
                    direction[i] = if rng.random::<bool>() { 0.0 } else { -0.0 };
                    if direction == [0.0; 3] {
                        direction[(i + 1) % 3] = 1.0;
                    }
                    BoxCase {
                        origin,
                        direction,
                        min,
                        max,
                    }
                }
                3 => {
                    let mut target = inside_point(&mut rng);
                    let i = rng.random_range(0..3);
                    target[(i + 1) % 3] = face(&mut rng, (i + 1) % 3);
                    target[(i + 2) % 3] = face(&mut rng, (i + 2) % 3);
                    from_afar(&mut rng, target)
                }
                4 => {
                    let target = [0, 1, 2].map(|i| face(&mut rng, i));
                    from_afar(&mut rng, target)
                }
                5 => {
                    let i = rng.random_range(0..3);
                    let mut origin = around(&mut rng, 2.0 * r);
                    let back = if rng.random::<bool>() { 1.0 } else { -1.0 };
                    origin[i] = (centre[i] - back * 3.0 * r) as f32;
                    let zero = |rng: &mut Pcg64| if rng.random::<bool>() { 0.0 } else { -0.0 };
                    let mut direction = [zero(&mut rng), zero(&mut rng), zero(&mut rng)];
                    direction[i] = back as f32;
                    BoxCase {
                        origin,
                        direction,
                        min,
                        max,
                    }
                }
                6 => {
                    let mut c = box_cases(4.0, 1, rng.random()).remove(0);
                    let i = rng.random_range(0..3);
                    let tiny = 10f64.powf(-rng.random_range(10.0..38.0)) as f32;
                    c.direction[i] *= tiny;
                    if rng.random::<bool>() {
                        c.direction[(i + 1) % 3] *= tiny;
                    }
                    c
                }
                _ => {
                    let factor = if k % HARD_KINDS.len() == 7 { 1e6 } else { 1e-6 };
                    let c = box_cases(4.0, 1, rng.random()).remove(0);
                    let s = |v: [f32; 3]| v.map(|x| (f64::from(x) * factor) as f32);
                    let origin = s(c.origin);
                    let target = [0, 1, 2].map(|i| {
                        let t = f64::from(c.origin[i]) + f64::from(c.direction[i]);
                        (t * factor) as f32
                    });
                    BoxCase {
                        origin,
                        direction: aim(origin, target),
                        min: s(c.min),
                        max: s(c.max),
                    }
                }
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const ALL: (f64, f64) = (0.0, f64::INFINITY);
    const UNIT: ([f32; 3], [f32; 3]) = ([0.0; 3], [1.0; 3]);

    #[test]
    fn head_on_and_from_inside() {
        let (lo, hi) = UNIT;
        let h = closest_hit([0.5, 0.5, -2.0], [0.0, 0.0, 3.0], lo, hi, ALL.0, ALL.1).unwrap();
        assert_eq!((h.t, h.normal, h.entering), (2.0, [0.0, 0.0, -1.0], true));
        let h = closest_hit([0.5, 0.5, 0.5], [1.0, 0.0, 0.0], lo, hi, ALL.0, ALL.1).unwrap();
        assert_eq!((h.t, h.normal, h.entering), (0.5, [1.0, 0.0, 0.0], false));
        let s = spans(
            [0.5, 0.5, 0.5],
            [1.0, 0.0, 0.0],
            lo,
            hi,
            f64::NEG_INFINITY,
            ALL.1,
        );
        assert_eq!(
            s,
            vec![RefSpan {
                t_enter: -0.5,
                t_exit: 0.5
            }]
        );
    }

    #[test]
    fn edges_corners_and_faces_count_as_the_box() {
        let (lo, hi) = UNIT;
        // Through the corner (0, 0, 0) diagonally: enters at the corner.
        let h = closest_hit([-1.0; 3], [1.0; 3], lo, hi, ALL.0, ALL.1).unwrap();
        assert!((h.t - 3f64.sqrt()).abs() < 1e-15 && h.entering);
        assert_eq!(h.normal, [-1.0, 0.0, 0.0], "lowest axis at a corner");
        // Along an edge (y = 0, z = 0), parallel to x: enters through x = 0.
        let h = closest_hit([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], lo, hi, ALL.0, ALL.1).unwrap();
        assert_eq!((h.t, h.entering), (1.0, true));
        // In the plane of a face, outside it: a miss.
        assert!(closest_hit([-1.0, 1.5, 0.0], [1.0, 0.0, 0.0], lo, hi, ALL.0, ALL.1).is_none());
        // Touching the corner (0, 1) of a square from outside: a zero-length span.
        let s = spans([-1.0, 0.0, 0.5], [1.0, 1.0, 0.0], lo, hi, ALL.0, ALL.1);
        assert_eq!(s.len(), 1);
        assert!((s[0].t_enter - s[0].t_exit).abs() < 1e-15);
    }

    #[test]
    fn flat_box_and_invalid_input() {
        let (lo, hi) = ([0.0, 0.0, 1.0], [1.0, 1.0, 1.0]);
        let s = spans([0.5, 0.5, 0.0], [0.0, 0.0, 1.0], lo, hi, ALL.0, ALL.1);
        assert_eq!(
            s,
            vec![RefSpan {
                t_enter: 1.0,
                t_exit: 1.0
            }]
        );
        assert!(closest_hit([0.0; 3], [1.0, 0.0, 0.0], [1.0; 3], [0.0; 3], ALL.0, ALL.1).is_none());
        assert!(closest_hit([0.0; 3], [0.0; 3], lo, hi, ALL.0, ALL.1).is_none());
        assert!(distance_to_surface([0.0; 3], [1.0; 3], [0.0; 3]).is_nan());
    }

    #[test]
    fn distance_and_containment() {
        let (lo, hi) = UNIT;
        assert_eq!(distance_to_surface([0.5, 0.5, 0.25], lo, hi), 0.25);
        assert_eq!(distance_to_surface([2.0, 0.5, 0.5], lo, hi), 1.0);
        assert_eq!(distance_to_surface([4.0, 5.0, 0.5], lo, hi), 5.0);
        assert!(
            contains([1.0, 0.0, 0.5], lo, hi) && !contains([1.0 + f64::EPSILON, 0.0, 0.5], lo, hi)
        );
    }

    #[test]
    fn cases_follow_their_description() {
        for scale in [1.0, 1e2, 1e4, 1e6] {
            let cases = box_cases(scale, 4000, 3);
            let hits = cases
                .iter()
                .filter(|c| c.reference(ALL.0, ALL.1).is_some())
                .count() as f64
                / 4000.0;
            assert!((0.2..0.8).contains(&hits), "scale {scale}: hit rate {hits}");
            for c in &cases {
                assert_eq!(BoxCase::from_inputs(&c.inputs()), *c);
                assert!(!contains(c.origin.map(f64::from), c.min, c.max));
            }
        }
        let hard = box_hard_cases(900, 1);
        for (k, c) in hard.iter().enumerate() {
            match k % HARD_KINDS.len() {
                0 => assert!(contains(c.origin.map(f64::from), c.min, c.max)),
                1 => assert!(
                    (0..3).any(|i| c.origin[i] == c.min[i] || c.origin[i] == c.max[i])
                        && contains(c.origin.map(f64::from), c.min, c.max)
                ),
                2 | 5 => assert!(c.direction.contains(&0.0)),
                _ => {}
            }
            assert!(c.direction != [0.0; 3]);
        }
        assert_eq!(box_cases(1e2, 20, 9), box_cases(1e2, 20, 9));
    }
}
