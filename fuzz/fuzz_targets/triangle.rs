//! Fuzz target `triangle`: every triangle query's contract, a two-triangle
//! mesh's consistency at its shared edge, and agreement of the robust
//! closest hit with the f64 reference on well-conditioned rays.
//!
//! # Input
//!
//! Byte 0 selects the mode (see the crate docs); raw mode reads origin,
//! direction, v₀, v₁, v₂, `t_min`, `t_max` as f32 bits. Structured mode
//! reads, in order:
//!
//! 1. the scale s = 2^k, k in [−20, 40] (1 byte);
//! 2. the triangle: a centre c at s·[−1, 1]³ (12 bytes), a size
//!    r = s·2^−j, j in [0, 20] (1 byte), and three vertices c + r·[−1, 1]³
//!    (36 bytes);
//! 3. a snap byte: when its high nibble is zero, bits 0–2 round the
//!    vertices, origin and direction to exact powers of two;
//! 4. the origin's mode (1 byte) and parameters (12 bytes): at
//!    c + 2s·[−1, 1]³ (two modes in four), in the triangle's plane (a
//!    barycentric combination, rounded), or at a vertex;
//! 5. the direction's mode (1 byte) and parameters (12 bytes): aimed at a
//!    point with barycentrics in [−0.5, 1.5] (three modes in eight), exactly
//!    at a vertex, at a point of an edge, along an edge (parallel, in the
//!    plane), random, or with power-of-two components;
//! 6. the t range ([`Bytes::range`]).
//!
//! # Invariants
//!
//! On every successfully constructed ray and triangle (and the constructor
//! accepts exactly the documented domain), for the decoded range and for
//! (0, +∞): the robust and Möller–Trumbore hits are in range with a finite
//! t, error and normal, a unit normal and `ray.at(t)` within `error` of the
//! triangle's plane; their barycentrics are in [0, 1] and sum to 1 within
//! 4u (robust) or 16u (Möller–Trumbore); `any_hit` and `Surface::closest_hit`
//! agree with the barycentric query; the one-sided triangle returns exactly
//! the entering hits; a secondary ray from `offset_origin` back to the side
//! the ray came from misses the triangle. The mesh of the triangle and its
//! mirror across the edge v₁v₂ (a parallelogram) never reports both
//! triangles with the same orientation, and its closest hit is the nearer
//! of the two triangles'. Over (0, +∞) only, the closest hit agrees with the
//! reference on rays that are well-conditioned with a margin.

#![no_main]

use libfuzzer_sys::fuzz_target;
use rayhit::glam::Vec3;
use rayhit::math::Libm;
use rayhit::shapes::triangle::{MIN_EDGE, MIN_SINE};
use rayhit::{
    normal_tolerance, Interval, Ray, Surface, Triangle, TriangleError, TriangleHit, TriangleMesh,
    MAX_COORD,
};
use rayhit_fuzz::{
    aim, check_hit, is_positive, is_raw_mode, is_well_conditioned, make_ray, max_abs, position3,
    pow2, prescaled, seed, snap_pow2, widen, Bytes, MAX_ULPS,
};
use rayhit_reference::measure::{reference_t, Case as _};
use rayhit_reference::triangle::{self as reference, TriangleCase};
use rayhit_reference::ulp::ulp_error;

/// A decoded input: the geometry as raw f32 values and the t range.
#[derive(Clone, Copy, Debug)]
struct Case {
    geometry: TriangleCase,
    range: Interval,
}

fn decode(data: &[u8]) -> Case {
    let mut b = Bytes::new(data);
    if is_raw_mode(b.byte()) {
        Case {
            geometry: TriangleCase {
                origin: b.raw3(),
                direction: b.raw3(),
                vertices: [b.raw3(), b.raw3(), b.raw3()],
            },
            range: Interval::new(b.raw(), b.raw()),
        }
    } else {
        structured(&mut b)
    }
}

/// b₀v₀ + b₁v₁ + b₂v₂ in f64.
fn combine(v: &[[f32; 3]; 3], w: [f64; 3]) -> [f64; 3] {
    let v = v.map(widen);
    [0, 1, 2].map(|i| w[0] * v[0][i] + w[1] * v[1][i] + w[2] * v[2][i])
}

/// Barycentrics (1 − u − v, u, v) from two parameters.
fn weights(p: [f64; 3], lo: f64, hi: f64) -> [f64; 3] {
    let u = lo + (hi - lo) * (0.5 * (p[0] + 1.0));
    let v = lo + (hi - lo) * (0.5 * (p[1] + 1.0));
    [1.0 - u - v, u, v]
}

fn structured(b: &mut Bytes) -> Case {
    let scale = b.scale();
    let centre = b.signed3().map(|x| x * scale);
    let size = scale * pow2(-i32::from(b.choice(21)));
    let mut vertices = [(); 3].map(|_| {
        let d = b.signed3();
        position3([0, 1, 2].map(|i| centre[i] + size * d[i]))
    });
    let snap_bits = b.byte();
    let snap = |bit: u8| snap_bits & 0xf0 == 0 && snap_bits & bit != 0;
    if snap(1) {
        vertices = vertices.map(|v| v.map(snap_pow2));
    }

    let origin_mode = b.choice(4);
    let p = b.signed3();
    let mut origin = match origin_mode {
        2 => position3(combine(&vertices, weights(p, -0.5, 1.5))),
        3 => vertices[usize::from(b.choice(3))],
        _ => position3([0, 1, 2].map(|i| centre[i] + 2.0 * scale * p[i])),
    };
    if snap(2) {
        origin = origin.map(snap_pow2);
    }

    let direction_mode = b.choice(8);
    let w = b.signed3();
    let k = usize::from(b.choice(3));
    let mut direction = match direction_mode {
        0..=2 => aim(origin, position3(combine(&vertices, weights(w, -0.5, 1.5)))),
        3 => aim(origin, vertices[k]),
        4 => {
            let (a, c) = (widen(vertices[k]), widen(vertices[(k + 1) % 3]));
            let lambda = 0.5 * (w[0] + 1.0);
            aim(
                origin,
                position3([0, 1, 2].map(|i| a[i] + lambda * (c[i] - a[i]))),
            )
        }
        5 => aim(vertices[k], vertices[(k + 1) % 3]),
        6 => w.map(|x| x as f32),
        _ => b.pow2_vector(),
    };
    if snap(4) {
        direction = direction.map(snap_pow2);
    }
    Case {
        geometry: TriangleCase {
            origin,
            direction,
            vertices,
        },
        range: b.range(scale),
    }
}

/// The largest component of the longest edge, in f64.
fn longest_edge(v: &[[f32; 3]; 3]) -> f64 {
    let w = v.map(widen);
    (0..3)
        .flat_map(|k| (0..3).map(move |i| (w[(k + 1) % 3][i] - w[k][i]).abs()))
        .fold(0.0, f64::max)
}

/// `Triangle::new`, checking that it accepts exactly the documented domain
/// and names the first bad vertex otherwise (the collinearity test allows
/// the f32 rounding of the sine within a factor 2 of `MIN_SINE`).
fn make_triangle(case: &Case) -> Option<Triangle> {
    let v = case.geometry.vertices;
    let made = Triangle::new(Vec3::from(v[0]), Vec3::from(v[1]), Vec3::from(v[2]));
    // The first bad vertex, each checked for finiteness, then range.
    let bad_vertex = v.iter().enumerate().find_map(|(i, p)| {
        if !p.iter().all(|x| x.is_finite()) {
            Some(TriangleError::VertexNotFinite(i as u8))
        } else if max_abs(*p) > MAX_COORD {
            Some(TriangleError::VertexTooFar(i as u8))
        } else {
            None
        }
    });
    let expected = if bad_vertex.is_some() {
        bad_vertex
    } else if v[0] == v[1] || v[1] == v[2] || v[2] == v[0] {
        Some(TriangleError::RepeatedVertex)
    } else {
        let sine = reference::smallest_sine(&v);
        let limit = f64::from(MIN_SINE);
        let edge = longest_edge(&v) / f64::from(MIN_EDGE);
        if edge < 1.0 - 1e-6 {
            Some(TriangleError::TooSmall)
        } else if edge <= 1.0 + 1e-6 {
            made.err()
                .filter(|e| *e == TriangleError::TooSmall || *e == TriangleError::Collinear)
        } else if sine.is_nan() || sine < limit * 0.5 {
            Some(TriangleError::Collinear)
        } else if sine > limit * 2.0 {
            None
        } else {
            made.err()
        }
    };
    assert_eq!(
        made.err(),
        expected,
        "Triangle::new gave the wrong verdict on {case:?}"
    );
    made.ok()
}

/// The hit checks of one variant's barycentric hit.
fn check_triangle_hit(
    what: &str,
    case: &Case,
    ray: &Ray,
    hit: &TriangleHit,
    range: Interval,
    sum_ulps: f64,
) {
    let v = case.geometry.vertices;
    let distance = |p: [f64; 3]| reference::distance_to_plane(p, v);
    check_hit(
        what,
        case,
        ray,
        &hit.hit,
        range,
        normal_tolerance::<Libm>(),
        distance,
    );
    let b = hit.barycentrics.map(f64::from);
    assert!(
        b.iter().all(|x| (0.0..=1.0).contains(x)),
        "{what}: barycentrics {b:?} outside [0, 1] on {case:?}"
    );
    let sum = b.iter().sum::<f64>();
    let bound = sum_ulps * f64::from(f32::EPSILON) / 2.0;
    assert!(
        (sum - 1.0).abs() <= bound,
        "{what}: barycentrics {b:?} sum to {sum}, beyond 1 ± {bound:e} on {case:?}"
    );
}

/// Every query of the module docs on one range.
fn check_queries(case: &Case, tri: &Triangle, ray: &Ray, range: Interval) {
    let hit = tri.closest_hit_barycentric(ray, range);
    if let Some(h) = hit {
        check_triangle_hit("closest_hit_barycentric", case, ray, &h, range, 4.0);
    }
    if let Some(h) = tri.closest_hit_moller_trumbore(ray, range) {
        check_triangle_hit("closest_hit_moller_trumbore", case, ray, &h, range, 16.0);
    }
    assert_eq!(
        tri.closest_hit(ray, range),
        hit.map(|h| h.hit),
        "Surface::closest_hit differs from the barycentric query over {range:?} on {case:?}"
    );
    assert_eq!(
        tri.any_hit(ray, range),
        hit.is_some(),
        "any_hit disagrees with closest_hit {hit:?} over {range:?} on {case:?}"
    );
    let one = tri.one_sided();
    assert_eq!(
        one.closest_hit_barycentric(ray, range),
        hit.filter(|h| h.hit.entering),
        "one-sided hit is not the entering two-sided one over {range:?} on {case:?}"
    );
    assert_eq!(
        one.any_hit(ray, range),
        hit.is_some_and(|h| h.hit.entering),
        "one-sided any_hit disagrees over {range:?} on {case:?}"
    );

    // Back to the side the ray came from, from the offset origin.
    if let Some(h) = hit {
        let h = h.hit;
        let away = if h.entering { h.normal } else { -h.normal };
        let origin = h.offset_origin(ray, away);
        if let Ok(secondary) = Ray::new(origin, away) {
            let again = tri.closest_hit(&secondary, Interval::POSITIVE);
            assert!(
                again.is_none(),
                "secondary ray from offset origin {origin:?} along {away:?} hit again: \
                 {again:?}; first hit {h:?} over {range:?} on {case:?}"
            );
        }
    }

    // The parallelogram v₀ v₁ v₃ v₂ (v₃ = v₁ + v₂ − v₀, rounded) as two
    // triangles sharing v₁v₂, traversed in opposite directions.
    let [a, b, c] = case.geometry.vertices.map(Vec3::from);
    let vertices = [a, b, c, b + c - a];
    let indices = [[0, 1, 2], [2, 1, 3]];
    if let Ok(mesh) = TriangleMesh::new(&vertices, &indices) {
        let mut found: Vec<(usize, f32, bool)> = Vec::new();
        mesh.for_each_hit(ray, range, |i, t, entering| found.push((i, t, entering)));
        if found.len() == 2 {
            assert!(
                found[0].2 != found[1].2,
                "both triangles of a parallelogram hit with the same orientation: {found:?} \
                 over {range:?} on {case:?}"
            );
        }
        let nearest = found
            .iter()
            .fold(None, |m: Option<(usize, f32, bool)>, &x| match m {
                Some(y) if y.1 <= x.1 => Some(y),
                _ => Some(x),
            });
        let got = mesh.closest_hit(ray, range);
        assert_eq!(
            got.map(|h| (h.triangle, h.hit.hit.t, h.hit.hit.entering)),
            nearest,
            "mesh closest_hit is not the nearest of its hits over {range:?} on {case:?}"
        );
        assert_eq!(mesh.any_hit(ray, range), !found.is_empty());
    }
}

/// Whether the triangle, seen along the ray, is narrower than 2⁻¹⁰ of the
/// scene's magnitude (the origin's and the vertices' coordinates and the
/// distance): within about 2¹⁴ ULPs of edge-on. There the margin test's
/// perturbations (8 ULPs of those magnitudes) jump over the thin image or
/// miss the wedge of its corner, none flips the answer, and the ray is
/// called well-conditioned although the half-ULP rounding of its unit
/// direction decides it: the conditioning test's blind spot (see
/// `tests/triangle.rs`), not a verdict on the intersector. Rays within
/// 2⁻¹⁶ of that magnitude of a corner are left out for the same reason (the
/// wedge). The fuzzer found four such rays (cos 5·10⁻⁴, 3.7·10⁻⁵ and, at D/r = 10⁶, smaller
/// triangles) before this was added.
fn below_resolution(g: &TriangleCase) -> bool {
    let v = g.vertices.map(widen);
    let n = reference::unit_normal(&g.vertices);
    let d = widen(g.direction);
    let len = |x: [f64; 3]| (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
    let cos = (n[0] * d[0] + n[1] * d[1] + n[2] * d[2]).abs() / len(d);
    let edges = [0, 1, 2].map(|k| {
        let e = [0, 1, 2].map(|i| v[(k + 1) % 3][i] - v[k][i]);
        len(e)
    });
    let longest = edges.iter().copied().fold(0.0, f64::max);
    let a = [0, 1, 2].map(|i| v[1][i] - v[0][i]);
    let b = [0, 1, 2].map(|i| v[2][i] - v[0][i]);
    let c = [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ];
    // The triangle's smallest height, as the ray sees it.
    let height = len(c) / longest * cos;
    let o = widen(g.origin);
    let distance = len([0, 1, 2].map(|i| v[0][i] - o[i]));
    let magnitude = f64::from(max_abs(g.origin))
        + g.vertices
            .iter()
            .map(|p| f64::from(max_abs(*p)))
            .fold(0.0, f64::max)
        + distance;
    // How near the line passes to each corner.
    let near_corner = v.iter().any(|p| {
        let w = [0, 1, 2].map(|i| p[i] - o[i]);
        let x = [
            w[1] * d[2] - w[2] * d[1],
            w[2] * d[0] - w[0] * d[2],
            w[0] * d[1] - w[1] * d[0],
        ];
        len(x) / len(d) <= magnitude * pow2(-16)
    });
    near_corner || height.is_nan() || height <= magnitude * pow2(-10)
}

/// Longest edge² over twice the area: 1.15 for an equilateral triangle,
/// large for a sliver.
fn aspect_ratio(v: &[[f32; 3]; 3]) -> f64 {
    let w = v.map(widen);
    let len2 = |x: [f64; 3]| x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
    let longest = (0..3)
        .map(|k| len2([0, 1, 2].map(|i| w[(k + 1) % 3][i] - w[k][i])))
        .fold(0.0, f64::max);
    let a = [0, 1, 2].map(|i| w[1][i] - w[0][i]);
    let b = [0, 1, 2].map(|i| w[2][i] - w[0][i]);
    let c = [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ];
    longest / len2(c).sqrt()
}

/// Whether the ray passes so near an edge's line, in absolute terms, that
/// the f32 edge function there (a projected double area) is below 2⁻¹⁰⁰:
/// its products then fall into the subnormal range and lose their bits. The
/// relative perturbation of the conditioning test does not see that (a
/// coordinate of 10⁻³⁶ has ULPs of 10⁻⁴³), so such rays are left out of the
/// agreement check: near the world origin f32 arithmetic cannot follow the
/// reference's relative precision. (Found by the fuzzer: a ray 2·10⁻³⁶ from
/// an edge of a 3·10⁻¹⁰ triangle, and one along the plane z = 0 through an
/// edge in it, 10⁻³⁸ off.)
fn underflows(g: &TriangleCase) -> bool {
    let o = widen(g.origin);
    let d = widen(g.direction);
    let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    let a = g.vertices.map(|p| {
        let p = widen(p);
        [p[0] - o[0], p[1] - o[1], p[2] - o[2]]
    });
    let w = |p: [f64; 3], q: [f64; 3]| {
        let c = [
            p[1] * q[2] - p[2] * q[1],
            p[2] * q[0] - p[0] * q[2],
            p[0] * q[1] - p[1] * q[0],
        ];
        ((c[0] * d[0] + c[1] * d[1] + c[2] * d[2]) / len).abs()
    };
    let least = w(a[1], a[2]).min(w(a[2], a[0])).min(w(a[0], a[1]));
    // The same in relative terms, from the reference's exact barycentrics:
    // a weight below 2⁻⁶⁰ is an edge passed at a distance only zero or
    // subnormal coordinates can express (f64 cannot compute `least` then).
    let on_edge_line = reference::crossing(g.origin, g.direction, g.vertices)
        .is_some_and(|c| c.barycentrics.iter().any(|b| b.abs() < pow2(-60)));
    on_edge_line || least.is_nan() || least < pow2(-100)
}

/// The geometric inputs of the conditioning tests, the direction prescaled
/// ([`prescaled`]).
fn conditioning_inputs(g: &TriangleCase) -> Vec<f32> {
    let mut inputs = g.inputs().to_vec();
    inputs[3..6].copy_from_slice(&prescaled(g.direction, 3));
    inputs
}

fn check(case: &Case, seed: u64) {
    let g = &case.geometry;
    let ray = make_ray(case, g.origin, g.direction);
    let tri = make_triangle(case);
    let (Some(ray), Some(tri)) = (ray, tri) else {
        return;
    };
    check_queries(case, &tri, &ray, case.range);
    if !is_positive(case.range) {
        check_queries(case, &tri, &ray, Interval::POSITIVE);
    }

    // Agreement with the reference over (0, +∞), on rays that are
    // well-conditioned with a margin, and not fragile towards a corner
    // (the triangle's own directed test, `is_fragile_towards_corners`).
    let hit = tri.closest_hit(&ray, Interval::POSITIVE);
    let want = g.reference(0.0, f64::INFINITY);
    // A crossing nearer the origin than its own error bound δt (about 2⁻²⁰
    // of the vertices' distances) is documented as not reported; allow it
    // with margin.
    let o = widen(g.origin);
    let reach = g
        .vertices
        .iter()
        .map(|p| {
            let p = widen(*p);
            ((p[0] - o[0]).powi(2) + (p[1] - o[1]).powi(2) + (p[2] - o[2]).powi(2)).sqrt()
        })
        .fold(0.0, f64::max);
    // t is the barycentric interpolation of the vertices' depths, so its
    // error grows with the triangle's aspect ratio (a far vertex's depth
    // weighted by a slightly wrong weight): the allowance is MAX_ULPS times
    // the aspect ratio, longest edge² over twice the area.
    let allowed = MAX_ULPS * aspect_ratio(&g.vertices).max(1.0);
    let agrees = match (hit, want) {
        (None, None) => true,
        (Some(h), Some(r)) => ulp_error(h.t, r.t) <= allowed && h.entering == r.entering,
        (None, Some(r)) => r.t <= reach * pow2(-14),
        (Some(_), None) => false,
    };
    if agrees {
        return;
    }
    let scaled = TriangleCase::from_inputs(&conditioning_inputs(g));
    if below_resolution(g)
        || underflows(g)
        || reference::is_fragile_towards_corners(&scaled)
        || !is_well_conditioned(&conditioning_inputs(g), seed, reference_t::<TriangleCase>)
    {
        return;
    }
    panic!(
        "robust closest_hit disagrees with the reference on a well-conditioned ray: rayhit \
         {hit:?}, reference {want:?}, on {case:?}"
    );
}

fuzz_target!(|data: &[u8]| {
    check(&decode(data), seed(data));
});
