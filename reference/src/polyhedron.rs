//! The convex polyhedron ∩ᵢ {p : nᵢ·p + dᵢ ≤ 0} from the user's f32 planes,
//! its test cases, and their [`Case`] impl.
//!
//! # Method and accuracy
//!
//! The same half-space clipping as the core, in exact-enough arithmetic:
//! along the line o + s·D (D the f32 direction as given, not normalised),
//! face i has the level gᵢ = nᵢ·o + dᵢ and the rate vᵢ = nᵢ·D. Each product
//! of two f32 values is exact in f64 (48 significant bits), and the sums of
//! four (three) exact products are formed in double-double, so gᵢ and vᵢ
//! carry a relative error of order 2⁻¹⁰⁶ (exactly zero when they are zero,
//! for data of moderate exponent range). The crossing sᵢ = −gᵢ/vᵢ is a
//! double-double quotient. Faces with vᵢ < 0 are entered, vᵢ > 0 left; a
//! face with vᵢ = 0 exactly is parallel: the line is outside it for every s
//! if gᵢ > 0 (a miss) and it constrains nothing otherwise. The line is inside
//! for s in [max entry, min exit], compared in double-double, and the
//! distance is t = s·|D| (relative error below 2u, u = 2⁻⁵³).
//!
//! Ties (equal double-double s) go to the lower face index, as in the core.
//! The closest hit is the entry if it lies in the open range, else the exit.

use crate::dd::{two_prod, Dd};
use crate::hit::{RefHit, RefSpan};
use crate::measure::Case;
use crate::ray::ExactRay;
use crate::vec3::{cross, dot, sub};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

/// A crossing of one face: the distance, the face, and the outward unit
/// normal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaceCrossing {
    /// The distance along the ray (may be ±∞ for an unbounded side).
    pub t: f64,
    /// The face's index (`usize::MAX` for an infinite end).
    pub face: usize,
    /// The face's outward unit normal (zero for an infinite end).
    pub normal: [f64; 3],
}

/// The line's interval inside the polyhedron: entry and exit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    /// Where the line enters.
    pub enter: FaceCrossing,
    /// Where the line leaves.
    pub exit: FaceCrossing,
}

fn exact_sum(terms: &[f64]) -> Dd {
    terms
        .iter()
        .fold(Dd::from_f64(0.0), |acc, &x| acc + Dd::from_f64(x))
}

fn unit_normal(p: &[f32; 4]) -> [f64; 3] {
    let n = [p[0], p[1], p[2]].map(f64::from);
    let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    n.map(|x| x / l)
}

/// The interval of the whole line inside the polyhedron, or `None` if the
/// line misses it or the input is invalid (non-finite values, zero
/// direction, a zero normal).
pub fn interval(origin: [f32; 3], direction: [f32; 3], planes: &[[f32; 4]]) -> Option<Interval> {
    let ray = ExactRay::from_f32(origin, direction)?;
    if planes
        .iter()
        .any(|p| !p.iter().all(|x| x.is_finite()) || p[..3].iter().all(|&x| x == 0.0))
    {
        return None;
    }
    let (o, d) = (ray.origin, ray.dir);
    // (s, face) of the largest entry and the smallest exit.
    let mut near: Option<(Dd, usize)> = None;
    let mut far: Option<(Dd, usize)> = None;
    for (i, p) in planes.iter().enumerate() {
        let n = [p[0], p[1], p[2]].map(f64::from);
        // Products of f32 values are exact in f64; two_prod keeps that
        // explicit (its low part is zero).
        let g = {
            let t: Vec<f64> = (0..3)
                .flat_map(|j| {
                    let q = two_prod(n[j], o[j]);
                    [q.hi, q.lo]
                })
                .chain([f64::from(p[3])])
                .collect();
            exact_sum(&t)
        };
        let v = {
            let t: Vec<f64> = (0..3)
                .flat_map(|j| {
                    let q = two_prod(n[j], d[j]);
                    [q.hi, q.lo]
                })
                .collect();
            exact_sum(&t)
        };
        if v.signum() == 0.0 {
            if g.signum() > 0.0 {
                return None;
            }
            continue;
        }
        let s = -(g / v);
        if v.signum() < 0.0 {
            if near.is_none_or(|(m, _)| (s - m).signum() > 0.0) {
                near = Some((s, i));
            }
        } else if far.is_none_or(|(m, _)| (s - m).signum() < 0.0) {
            far = Some((s, i));
        }
    }
    if let (Some((a, _)), Some((b, _))) = (near, far) {
        if (a - b).signum() > 0.0 {
            return None;
        }
    }
    let end = |e: Option<(Dd, usize)>, inf: f64| match e {
        Some((s, i)) => FaceCrossing {
            t: s.mul_f64(ray.len).to_f64(),
            face: i,
            normal: unit_normal(&planes[i]),
        },
        None => FaceCrossing {
            t: inf,
            face: usize::MAX,
            normal: [0.0; 3],
        },
    };
    Some(Interval {
        enter: end(near, f64::NEG_INFINITY),
        exit: end(far, f64::INFINITY),
    })
}

/// The closest crossing in the open range (`t_min`, `t_max`): the entry if
/// it lies there, else the exit; with its face.
pub fn closest_face_hit(
    origin: [f32; 3],
    direction: [f32; 3],
    planes: &[[f32; 4]],
    t_min: f64,
    t_max: f64,
) -> Option<(RefHit, usize)> {
    let iv = interval(origin, direction, planes)?;
    let inside = |t: f64| t_min < t && t < t_max;
    let (c, entering) = if inside(iv.enter.t) && iv.enter.face != usize::MAX {
        (iv.enter, true)
    } else if inside(iv.exit.t) && iv.exit.face != usize::MAX {
        (iv.exit, false)
    } else {
        return None;
    };
    Some((
        RefHit {
            t: c.t,
            normal: c.normal,
            entering,
        },
        c.face,
    ))
}

/// [`closest_face_hit`] without the face.
pub fn closest_hit(
    origin: [f32; 3],
    direction: [f32; 3],
    planes: &[[f32; 4]],
    t_min: f64,
    t_max: f64,
) -> Option<RefHit> {
    closest_face_hit(origin, direction, planes, t_min, t_max).map(|(h, _)| h)
}

/// The span of the line inside the polyhedron if it meets the open range.
pub fn spans(
    origin: [f32; 3],
    direction: [f32; 3],
    planes: &[[f32; 4]],
    t_min: f64,
    t_max: f64,
) -> Vec<RefSpan> {
    interval(origin, direction, planes)
        .map(|iv| RefSpan {
            t_enter: iv.enter.t,
            t_exit: iv.exit.t,
        })
        .filter(|s| s.overlaps(t_min, t_max))
        .into_iter()
        .collect()
}

/// The signed distance of `point` from plane `p`'s plane, (n·x + d)/|n|,
/// positive outside: the products and sum in double-double, then one
/// division (relative error about 2u unless it cancels below 2⁻⁵⁰ of the
/// terms).
pub fn signed_distance(point: [f64; 3], p: &[f32; 4]) -> f64 {
    let n = [p[0], p[1], p[2]].map(f64::from);
    let g = two_prod(n[0], point[0])
        + two_prod(n[1], point[1])
        + two_prod(n[2], point[2])
        + Dd::from_f64(f64::from(p[3]));
    g.to_f64() / (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt()
}

/// A ray and a convex polyhedron, as the f32 values a user passes.
#[derive(Clone, Debug, PartialEq)]
pub struct PolyhedronCase {
    /// The ray's origin.
    pub origin: [f32; 3],
    /// The ray's direction (nonzero, not normalised).
    pub direction: [f32; 3],
    /// The half-spaces a·x + b·y + c·z + d ≤ 0 as `[a, b, c, d]`.
    pub planes: Vec<[f32; 4]>,
}

impl Case for PolyhedronCase {
    /// Origin, direction, then each plane's four coefficients.
    fn inputs(&self) -> Vec<f32> {
        let mut v = Vec::with_capacity(6 + 4 * self.planes.len());
        v.extend_from_slice(&self.origin);
        v.extend_from_slice(&self.direction);
        for p in &self.planes {
            v.extend_from_slice(p);
        }
        v
    }
    /// # Panics
    ///
    /// If the length is not 6 + 4k.
    fn from_inputs(inputs: &[f32]) -> Self {
        assert!(
            inputs.len() >= 6 && (inputs.len() - 6) % 4 == 0,
            "a polyhedron case has 6 + 4k inputs"
        );
        let v = |i: usize| [inputs[i], inputs[i + 1], inputs[i + 2]];
        PolyhedronCase {
            origin: v(0),
            direction: v(3),
            planes: inputs[6..]
                .chunks_exact(4)
                .map(|c| [c[0], c[1], c[2], c[3]])
                .collect(),
        }
    }
    fn reference(&self, t_min: f64, t_max: f64) -> Option<RefHit> {
        closest_hit(self.origin, self.direction, &self.planes, t_min, t_max)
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

/// The face planes (unit outward normal, offset) of the convex hull of
/// points in general position, in f64: every triple with all other points
/// strictly on one side (O(P⁴), for the few points of a test shape).
pub fn hull_planes(points: &[[f64; 3]]) -> Vec<[f64; 4]> {
    let n = points.len();
    let mut out = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            for k in j + 1..n {
                let nrm = cross(sub(points[j], points[i]), sub(points[k], points[i]));
                let l = dot(nrm, nrm).sqrt();
                if l == 0.0 {
                    continue;
                }
                let nrm = nrm.map(|x| x / l);
                let side = |m: usize| dot(nrm, sub(points[m], points[i]));
                let others: Vec<f64> = (0..n)
                    .filter(|&m| m != i && m != j && m != k)
                    .map(side)
                    .collect();
                let outward = if others.iter().all(|&s| s < 0.0) {
                    nrm
                } else if others.iter().all(|&s| s > 0.0) {
                    nrm.map(|x| -x)
                } else {
                    continue;
                };
                out.push([outward[0], outward[1], outward[2], -dot(outward, points[i])]);
            }
        }
    }
    out
}

/// A random rotation matrix (rows), from a uniform unit quaternion.
fn rotation(rng: &mut Pcg64) -> [[f64; 3]; 3] {
    let q = loop {
        let q: [f64; 4] = [(); 4].map(|_| rng.random_range(-1.0..1.0));
        let l2: f64 = q.iter().map(|x| x * x).sum();
        if (1e-4..=1.0).contains(&l2) {
            break q.map(|x| x / l2.sqrt());
        }
    };
    let [w, x, y, z] = q;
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

fn rotate(m: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    [dot(m[0], v), dot(m[1], v), dot(m[2], v)]
}

/// The families of [`random_polyhedron`], in the order they cycle.
pub const FAMILIES: [&str; 4] = ["sphere_hull", "elongated", "cube", "far_from_origin"];

/// A random polyhedron of family `k % 4` with size r: its centre, its f32
/// planes and its points (relative to the centre, in f64).
///
/// - `sphere_hull`: the hull of 6–10 points uniform on the sphere of
///   radius r;
/// - `elongated`: the same points scaled by (1, ¼, ¼) and randomly rotated
///   (a needle of length 2r);
/// - `cube`: the cube of half-size r/√3 (six faces, its corners on the
///   sphere), randomly rotated;
/// - `far_from_origin`: a `sphere_hull` whose centre is moved out to about
///   10³ (so that every level nᵢ·o + dᵢ cancels).
///
/// Centres are uniform in [−2, 2)³ otherwise. Every point is within r of
/// the centre.
pub fn random_polyhedron(rng: &mut Pcg64, k: usize, r: f64) -> ([f64; 3], Vec<[f32; 4]>) {
    let mut centre: [f64; 3] = [(); 3].map(|_| rng.random_range(-2.0..2.0));
    let family = k % FAMILIES.len();
    let rotation_of_cube = rotation(rng);
    let points: Vec<[f64; 3]> = match family {
        2 => Vec::new(),
        _ => {
            let count = rng.random_range(6..=10);
            let m = rotation(rng);
            (0..count)
                .map(|_| {
                    let u = unit_vector(rng);
                    if family == 1 {
                        rotate(&m, [u[0] * r, u[1] * r / 4.0, u[2] * r / 4.0])
                    } else {
                        u.map(|x| x * r)
                    }
                })
                .collect()
        }
    };
    if family == 3 {
        let w = unit_vector(rng);
        centre = [0, 1, 2].map(|i| centre[i] + 1e3 * w[i]);
    }
    let unit_planes = if family == 2 {
        // The cube's faces directly (its coplanar corners would give each
        // face four times, or, by rounding, not at all).
        let m = rotation_of_cube;
        let h = r / 3f64.sqrt();
        (0..6)
            .map(|f| {
                let s = if f % 2 == 0 { 1.0 } else { -1.0 };
                let axis = [0, 1, 2].map(|i| m[i][f / 2] * s);
                [axis[0], axis[1], axis[2], -h]
            })
            .collect()
    } else {
        hull_planes(&points)
    };
    let planes = unit_planes
        .into_iter()
        .map(|p| {
            let d = p[3] - dot([p[0], p[1], p[2]], centre);
            [p[0] as f32, p[1] as f32, p[2] as f32, d as f32]
        })
        .collect();
    (centre, planes)
}

fn aim(origin: [f32; 3], target: [f32; 3]) -> [f32; 3] {
    [0, 1, 2].map(|i| target[i] - origin[i])
}

/// Rays from outside toward random convex polyhedra at distance-to-size
/// ratio `scale` (the report uses 1, 10², 10⁴, 10⁶).
///
/// Per case: a polyhedron of family `FAMILIES[i % 4]` ([`random_polyhedron`])
/// with size r log-uniform in [0.5, 2); origin at distance
/// `D = scale·r·(1 + u′)` from the centre in a uniform direction (outside
/// the circumscribed sphere, so outside); target `centre + 1.2·r·q` with q
/// uniform in the unit ball; direction `target − origin` in f32. About half
/// the rays hit.
pub fn polyhedron_cases(scale: f64, count: usize, seed: u64) -> Vec<PolyhedronCase> {
    let mut rng = Pcg64::seed_from_u64(seed);
    (0..count)
        .map(|i| {
            let r = 0.5 * (2.0 * rng.random::<f64>()).exp2();
            let (centre, planes) = random_polyhedron(&mut rng, i, r);
            let distance = scale * r * (1.0 + rng.random::<f64>());
            let w = unit_vector(&mut rng);
            let origin = [0, 1, 2].map(|j| (centre[j] + distance * w[j]) as f32);
            let q = unit_vector(&mut rng);
            let radius = rng.random::<f64>().cbrt() * 1.2 * r;
            let target = [0, 1, 2].map(|j| (centre[j] + radius * q[j]) as f32);
            PolyhedronCase {
                origin,
                direction: aim(origin, target),
                planes,
            }
        })
        .collect()
}

/// The vertices of the polyhedron of `planes` (in f64, from triples of
/// planes, kept when inside every half-space within 10⁻⁹ of the scale).
pub fn vertices(planes: &[[f32; 4]]) -> Vec<[f64; 3]> {
    let p: Vec<([f64; 3], f64)> = planes
        .iter()
        .map(|q| ([q[0], q[1], q[2]].map(f64::from), f64::from(q[3])))
        .collect();
    let mut out = Vec::new();
    let n = p.len();
    for i in 0..n {
        for j in i + 1..n {
            for k in j + 1..n {
                let (a, b, c) = (p[i], p[j], p[k]);
                let det = dot(a.0, cross(b.0, c.0));
                if det.abs() < 1e-9 {
                    continue;
                }
                let num = [0, 1, 2].map(|m| {
                    a.1 * cross(b.0, c.0)[m] + b.1 * cross(c.0, a.0)[m] + c.1 * cross(a.0, b.0)[m]
                });
                let v = num.map(|x| -x / det);
                let scale = v.iter().map(|x| x.abs()).fold(1.0, f64::max);
                if p.iter().all(|q| dot(q.0, v) + q.1 <= 1e-9 * scale) {
                    out.push(v);
                }
            }
        }
    }
    out
}

/// The kinds of [`polyhedron_hard_cases`], in the order they cycle.
pub const HARD_KINDS: [&str; 8] = [
    "inside",
    "on_face",
    "through_edge",
    "through_vertex",
    "parallel_to_face",
    "grazing",
    "huge",
    "tiny",
];

/// The hard cases, case k of kind `HARD_KINDS[k % 8]`, on polyhedra of
/// every family (as [`polyhedron_cases`], the family cycling with k / 8):
///
/// - `inside`: origin at a random convex combination of the vertices,
///   direction uniform;
/// - `on_face`: origin a convex combination of three vertices of one face,
///   rounded to f32 (within rounding of the face), direction uniform;
/// - `through_edge`: aimed at a point on the segment between two vertices
///   of an edge (computed in f32), from a uniform direction at 2–4 r;
/// - `through_vertex`: aimed at a vertex, likewise;
/// - `parallel_to_face`: direction in a face's plane (its normal's
///   component removed, in f64, rounded), origin off the polyhedron by
///   ±(0…0.5) r along that normal;
/// - `grazing`: aimed at a vertex from a direction within 10⁻³ of a face's
///   plane;
/// - `huge`, `tiny`: a case of [`polyhedron_cases`] at scale 4 whose whole
///   scene is multiplied by 10⁶ or 10⁻⁶ (plane offsets with it).
pub fn polyhedron_hard_cases(count: usize, seed: u64) -> Vec<PolyhedronCase> {
    let mut rng = Pcg64::seed_from_u64(seed);
    (0..count)
        .map(|k| {
            let r = 0.5 * (2.0 * rng.random::<f64>()).exp2();
            let (centre, planes) = random_polyhedron(&mut rng, k / HARD_KINDS.len(), r);
            let verts = vertices(&planes);
            let pick = |rng: &mut Pcg64| verts[rng.random_range(0..verts.len())];
            let uniform = |rng: &mut Pcg64| unit_vector(rng).map(|x| x as f32);
            let to32 = |v: [f64; 3]| v.map(|x| x as f32);
            let from_afar = |rng: &mut Pcg64, target: [f32; 3]| {
                let w = unit_vector(rng);
                let dist = r * rng.random_range(2.0..4.0);
                let origin = [0, 1, 2].map(|i| (f64::from(target[i]) + dist * w[i]) as f32);
                (origin, aim(origin, target))
            };
            // The vertices on face f (within 10⁻⁹ of its plane).
            let on_face = |f: usize| -> Vec<[f64; 3]> {
                verts
                    .iter()
                    .copied()
                    .filter(|v| {
                        let q = &planes[f];
                        let n = [q[0], q[1], q[2]].map(f64::from);
                        (dot(n, *v) + f64::from(q[3])).abs() <= 1e-7
                    })
                    .collect()
            };
            let (origin, direction) = match k % HARD_KINDS.len() {
                0 => {
                    let mut wsum = 0.0;
                    let mut p = [0.0; 3];
                    for v in &verts {
                        let w = rng.random::<f64>();
                        wsum += w;
                        p = [0, 1, 2].map(|i| p[i] + w * v[i]);
                    }
                    (to32(p.map(|x| x / wsum)), uniform(&mut rng))
                }
                1 => {
                    let f = rng.random_range(0..planes.len());
                    let vs = on_face(f);
                    let mut p = [0.0; 3];
                    let mut wsum = 0.0;
                    for v in vs.iter().take(3) {
                        let w = rng.random::<f64>() + 0.1;
                        wsum += w;
                        p = [0, 1, 2].map(|i| p[i] + w * v[i]);
                    }
                    (to32(p.map(|x| x / wsum)), uniform(&mut rng))
                }
                2 => {
                    // Two vertices sharing two faces: an edge.
                    let f = rng.random_range(0..planes.len());
                    let vs = on_face(f);
                    let a = vs[0];
                    let b = vs[1 + rng.random_range(0..vs.len() - 1)];
                    let s = rng.random::<f64>();
                    let a32 = to32(a);
                    let b32 = to32(b);
                    let s32 = s as f32;
                    let target = [0, 1, 2].map(|i| a32[i] + s32 * (b32[i] - a32[i]));
                    from_afar(&mut rng, target)
                }
                3 => {
                    let v = to32(pick(&mut rng));
                    from_afar(&mut rng, v)
                }
                4 => {
                    let f = rng.random_range(0..planes.len());
                    let q = &planes[f];
                    let n = [q[0], q[1], q[2]].map(f64::from);
                    let w = unit_vector(&mut rng);
                    let along = dot(w, n);
                    let dir = [0, 1, 2].map(|i| w[i] - along * n[i]);
                    let foot = on_face(f)[0];
                    let off = rng.random_range(-0.5..0.5) * r;
                    let o = [0, 1, 2].map(|i| foot[i] + off * n[i] - dir[i] * 3.0 * r);
                    (to32(o), to32(dir))
                }
                5 => {
                    let f = rng.random_range(0..planes.len());
                    let q = &planes[f];
                    let n = [q[0], q[1], q[2]].map(f64::from);
                    let w = unit_vector(&mut rng);
                    let along = dot(w, n);
                    let tilt = rng.random_range(-1e-3..1e-3);
                    let dir = [0, 1, 2].map(|i| w[i] - (along - tilt) * n[i]);
                    let v = on_face(f)[0];
                    let o = [0, 1, 2].map(|i| v[i] - dir[i] * 3.0 * r);
                    let target = to32(v);
                    let origin = to32(o);
                    (origin, aim(origin, target))
                }
                kind => {
                    let factor = if kind == 6 { 1e6 } else { 1e-6 };
                    let c = polyhedron_cases(4.0, 1, rng.random())[0].clone();
                    let origin = c.origin.map(|x| (f64::from(x) * factor) as f32);
                    let target = [0, 1, 2].map(|i| {
                        ((f64::from(c.origin[i]) + f64::from(c.direction[i])) * factor) as f32
                    });
                    let planes = c
                        .planes
                        .iter()
                        .map(|p| [p[0], p[1], p[2], (f64::from(p[3]) * factor) as f32])
                        .collect();
                    return PolyhedronCase {
                        origin,
                        direction: aim(origin, target),
                        planes,
                    };
                }
            };
            let _ = centre;
            PolyhedronCase {
                origin,
                direction: if direction == [0.0; 3] {
                    [1.0, 0.0, 0.0]
                } else {
                    direction
                },
                planes,
            }
        })
        .collect()
}

/// The unit cube [0, 1]³ as six planes, for tests.
pub const UNIT_CUBE: [[f32; 4]; 6] = [
    [-1.0, 0.0, 0.0, 0.0],
    [1.0, 0.0, 0.0, -1.0],
    [0.0, -1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, -1.0],
    [0.0, 0.0, -1.0, 0.0],
    [0.0, 0.0, 1.0, -1.0],
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::boxes;

    const ALL: (f64, f64) = (0.0, f64::INFINITY);

    #[test]
    fn cube_agrees_with_the_box_reference() {
        let cases = boxes::box_cases(3.0, 2000, 4);
        for c in &cases {
            // The same box as planes.
            let planes = [
                [-1.0, 0.0, 0.0, c.min[0]],
                [1.0, 0.0, 0.0, -c.max[0]],
                [0.0, -1.0, 0.0, c.min[1]],
                [0.0, 1.0, 0.0, -c.max[1]],
                [0.0, 0.0, -1.0, c.min[2]],
                [0.0, 0.0, 1.0, -c.max[2]],
            ];
            let a = closest_hit(c.origin, c.direction, &planes, ALL.0, ALL.1);
            let b = boxes::closest_hit(c.origin, c.direction, c.min, c.max, ALL.0, ALL.1);
            assert_eq!(a.is_some(), b.is_some(), "{c:?}");
            if let (Some(a), Some(b)) = (a, b) {
                assert!((a.t - b.t).abs() <= 4.0 * f64::EPSILON * b.t, "{c:?}");
                assert_eq!(a.entering, b.entering);
            }
        }
    }

    #[test]
    fn tetrahedron_faces_and_spans() {
        // x, y, z ≥ 0 and x + y + z ≤ 1.
        let tet = [
            [-1.0, 0.0, 0.0, 0.0],
            [0.0, -1.0, 0.0, 0.0],
            [0.0, 0.0, -1.0, 0.0],
            [1.0, 1.0, 1.0, -1.0],
        ];
        let (h, f) = closest_face_hit([0.25, 0.25, -1.0], [0.0, 0.0, 2.0], &tet, ALL.0, ALL.1)
            .expect("hits");
        assert_eq!((h.t, f, h.entering), (1.0, 2, true));
        let iv = interval([0.25, 0.25, -1.0], [0.0, 0.0, 1.0], &tet).unwrap();
        assert_eq!((iv.exit.t, iv.exit.face), (1.5, 3));
        // From inside: the exit.
        let (h, f) = closest_face_hit([0.125, 0.125, 0.125], [1.0, 0.0, 0.0], &tet, ALL.0, ALL.1)
            .expect("hits");
        assert!(h.t == 0.625 && f == 3 && !h.entering);
        // Parallel to x = 0, outside it: a miss; inside: a chord.
        assert!(closest_hit([-0.5, 0.2, -1.0], [0.0, 0.0, 1.0], &tet, ALL.0, ALL.1).is_none());
        let s = spans(
            [0.25, 0.125, -1.0],
            [0.0, 0.0, 1.0],
            &tet,
            f64::NEG_INFINITY,
            ALL.1,
        );
        assert_eq!(s.len(), 1);
        assert_eq!(s[0].t_exit, 1.625);
        assert!((signed_distance([0.0, 0.0, 2.0], &tet[3]) - 1.0 / 3f64.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn cases_follow_their_description() {
        for scale in [1.0, 1e2, 1e4, 1e6] {
            let cases = polyhedron_cases(scale, 2000, 3);
            let hits = cases
                .iter()
                .filter(|c| c.reference(ALL.0, ALL.1).is_some())
                .count() as f64
                / 2000.0;
            assert!((0.2..0.8).contains(&hits), "scale {scale}: hit rate {hits}");
            for c in cases.iter().take(50) {
                assert_eq!(PolyhedronCase::from_inputs(&c.inputs()), *c);
                assert!(c.planes.len() >= 4);
                // The origin starts outside.
                let d = c
                    .planes
                    .iter()
                    .map(|p| signed_distance(c.origin.map(f64::from), p))
                    .fold(f64::NEG_INFINITY, f64::max);
                assert!(d > 0.0, "{scale} {d} {c:?}");
            }
        }
        let hard = polyhedron_hard_cases(800, 1);
        for (k, c) in hard.iter().enumerate() {
            assert!(c.direction != [0.0; 3]);
            if k % HARD_KINDS.len() == 0 {
                let d = c
                    .planes
                    .iter()
                    .map(|p| signed_distance(c.origin.map(f64::from), p))
                    .fold(f64::NEG_INFINITY, f64::max);
                assert!(d < 1e-6, "inside: {d}");
            }
        }
    }
}
