//! Fuzz target `polygon`: every polygon query's contract, owned against
//! borrowed, and agreement of the robust closest hit with the f64 reference
//! on well-conditioned rays.
//!
//! # Input
//!
//! Byte 0 selects the mode (see the crate docs); raw mode reads origin,
//! direction, a vertex count 3–10 (1 byte), the vertices, `t_min`, `t_max`
//! as f32 bits. Structured mode reads, in order:
//!
//! 1. the scale s = 2^k, k in [−20, 40] (1 byte);
//! 2. the polygon: an outline (1 byte: `rayhit_reference::polygon::outline`,
//!    regular 3- to 10-gons, stars, L and U shapes), a centre c at
//!    s·[−1, 1]³ (12 bytes), a size r = s·2^−j, j in [0, 20] (1 byte), a
//!    plane normal (12 bytes), an in-plane angle (1 byte), the vertices
//!    c + r·(x·e₁ + y·e₂) rounded to f32; a flag byte that may reverse the
//!    winding, snap vertices to powers of two, or lift one vertex off the
//!    plane by 2^−m·r (m in [8, 40]: either side of the planarity tolerance);
//! 3. the origin's mode (1 byte) and parameters (12 bytes): at
//!    c + 2s·[−1, 1]³ (two modes in four), in the polygon's plane, or at a
//!    vertex;
//! 4. the direction's mode (1 byte) and parameters: aimed at a point of the
//!    plane (x, y in [−1.2, 1.2]·r; three modes in eight), exactly at a
//!    vertex, at a point of an edge, along an edge (in the plane), random,
//!    or with power-of-two components;
//! 5. the t range ([`Bytes::range`]).
//!
//! # Invariants
//!
//! The constructor names the first non-finite, then the first out-of-range
//! vertex, then the first repeated one, and agrees between [`Polygon`] and
//! [`OwnedPolygon`]. On every successfully constructed ray and polygon, for
//! the decoded range and for (0, +∞): the robust and `dominant_axis` hits
//! are in range with a finite t, error and normal, a unit normal and
//! `ray.at(t)` within `error` of the reference plane; `any_hit` agrees with
//! `closest_hit`; the one-sided polygon returns exactly the entering hits;
//! the owned polygon answers the same bits; a secondary ray from
//! `offset_origin` back to the side the ray came from misses the polygon.
//! Over (0, +∞) only, the robust hit agrees with the reference on rays that
//! are well-conditioned with a margin.

#![no_main]

use libfuzzer_sys::fuzz_target;
use rayhit::glam::Vec3;
use rayhit::math::Libm;
use rayhit::{
    normal_tolerance, Interval, OwnedPolygon, Polygon, PolygonError, Ray, Surface, MAX_COORD,
};
use rayhit_fuzz::{
    aim, check_hit, is_positive, is_raw_mode, is_well_conditioned, make_ray, max_abs,
    perpendicular_basis, position3, pow2, seed, snap_pow2, widen, Bytes, MAX_ULPS,
};
use rayhit_reference::measure::{reference_t, Case as _};
use rayhit_reference::polygon::{self as reference, PolygonCase};
use rayhit_reference::ulp::ulp_error;

/// A decoded input: the geometry as raw f32 values and the t range.
#[derive(Clone, Debug)]
struct Case {
    geometry: PolygonCase,
    range: Interval,
}

fn decode(data: &[u8]) -> Case {
    let mut b = Bytes::new(data);
    if is_raw_mode(b.byte()) {
        let origin = b.raw3();
        let direction = b.raw3();
        let n = 3 + usize::from(b.choice(8));
        let vertices = (0..n).map(|_| b.raw3()).collect();
        Case {
            geometry: PolygonCase {
                origin,
                direction,
                vertices,
            },
            range: Interval::new(b.raw(), b.raw()),
        }
    } else {
        structured(&mut b)
    }
}

fn structured(b: &mut Bytes) -> Case {
    let scale = b.scale();
    let shape = reference::outline(usize::from(b.choice(4)), usize::from(b.choice(8)));
    let centre = b.signed3().map(|x| x * scale);
    let size = scale * pow2(-i32::from(b.choice(21)));
    let n = b.signed3();
    let n = rayhit_fuzz::normalise(n).unwrap_or([0.0, 0.0, 1.0]);
    let (a, c) = perpendicular_basis(n);
    let phi = std::f64::consts::TAU * b.unit();
    let e1 = [0, 1, 2].map(|i| phi.cos() * a[i] + phi.sin() * c[i]);
    let e2 = [
        n[1] * e1[2] - n[2] * e1[1],
        n[2] * e1[0] - n[0] * e1[2],
        n[0] * e1[1] - n[1] * e1[0],
    ];
    let at = |x: f64, y: f64| [0, 1, 2].map(|i| centre[i] + size * (x * e1[i] + y * e2[i]));
    let mut vertices: Vec<[f32; 3]> = shape.iter().map(|p| position3(at(p[0], p[1]))).collect();
    let flags = b.byte();
    if flags & 1 != 0 {
        vertices.reverse();
    }
    if flags & 0xf0 == 0x10 {
        vertices = vertices.iter().map(|v| v.map(snap_pow2)).collect();
    }
    let lift = b.byte();
    if flags & 0xf0 == 0x20 {
        let k = usize::from(lift) % vertices.len();
        let m = 8 + i32::from(lift % 33);
        let v = widen(vertices[k]);
        vertices[k] = position3([0, 1, 2].map(|i| v[i] + size * pow2(-m) * n[i]));
    }
    let w: Vec<[f64; 3]> = vertices.iter().map(|v| widen(*v)).collect();

    let origin_mode = b.choice(4);
    let p = b.signed3();
    let k = usize::from(b.choice(16)) % w.len();
    let origin = match origin_mode {
        2 => position3(at(1.5 * p[0], 1.5 * p[1])),
        3 => vertices[k],
        _ => position3([0, 1, 2].map(|i| centre[i] + 2.0 * scale * p[i])),
    };

    let direction_mode = b.choice(8);
    let q = b.signed3();
    let j = usize::from(b.choice(16)) % w.len();
    let next = (j + 1) % w.len();
    let direction = match direction_mode {
        0..=2 => aim(origin, position3(at(1.2 * q[0], 1.2 * q[1]))),
        3 => aim(origin, vertices[j]),
        4 => {
            let lambda = 0.5 * (q[0] + 1.0);
            let (s, t) = (w[j], w[next]);
            aim(
                origin,
                position3([0, 1, 2].map(|i| s[i] + lambda * (t[i] - s[i]))),
            )
        }
        5 => aim(vertices[j], vertices[next]),
        6 => q.map(|x| x as f32),
        _ => b.pow2_vector(),
    };
    Case {
        geometry: PolygonCase {
            origin,
            direction,
            vertices,
        },
        range: b.range(scale),
    }
}

/// Both constructors, checking the verdicts that can be predicted (count,
/// finiteness, range, repeats, in that order) and that they agree.
fn make_polygon(case: &Case, v: &[Vec3]) -> Option<()> {
    let made = Polygon::new(v);
    let owned = OwnedPolygon::<16>::new(v);
    assert_eq!(
        made.err(),
        owned.as_ref().err().copied(),
        "borrowed and owned constructors disagree on {case:?}"
    );
    let raw = &case.geometry.vertices;
    let expected = if raw.len() < 3 {
        Some(PolygonError::TooFewVertices)
    } else if let Some(i) = raw.iter().position(|p| !p.iter().all(|x| x.is_finite())) {
        Some(PolygonError::VertexNotFinite(i))
    } else if let Some(i) = raw.iter().position(|p| max_abs(*p) > MAX_COORD) {
        Some(PolygonError::VertexTooFar(i))
    } else {
        (0..raw.len())
            .find(|&i| raw[i] == raw[(i + 1) % raw.len()])
            .map(PolygonError::RepeatedVertex)
    };
    if expected.is_some() {
        assert_eq!(made.err(), expected, "wrong verdict on {case:?}");
    }
    made.ok().map(|_| ())
}

/// Every query on one range.
fn check_queries(
    case: &Case,
    poly: &Polygon,
    owned: &OwnedPolygon<16>,
    ray: &Ray,
    range: Interval,
) {
    let distance = |p: [f64; 3]| reference::distance_to_plane(p, &case.geometry.vertices);
    let tolerance = normal_tolerance::<Libm>();
    let hit = poly.closest_hit(ray, range);
    if let Some(h) = hit {
        check_hit("robust", case, ray, &h, range, tolerance, distance);
    }
    if let Some(h) = poly.closest_hit_dominant_axis(ray, range) {
        check_hit("dominant_axis", case, ray, &h, range, tolerance, distance);
    }
    assert_eq!(
        poly.any_hit(ray, range),
        hit.is_some(),
        "any_hit disagrees with closest_hit {hit:?} over {range:?} on {case:?}"
    );
    assert_eq!(
        owned.closest_hit(ray, range),
        hit,
        "owned and borrowed polygons disagree over {range:?} on {case:?}"
    );
    assert_eq!(
        owned.closest_hit_dominant_axis(ray, range),
        poly.closest_hit_dominant_axis(ray, range)
    );
    let one = poly.one_sided();
    assert_eq!(
        one.closest_hit(ray, range),
        hit.filter(|h| h.entering),
        "one-sided hit is not the entering two-sided one over {range:?} on {case:?}"
    );
    assert_eq!(one.any_hit(ray, range), hit.is_some_and(|h| h.entering));
    if let Some(h) = one.closest_hit_dominant_axis(ray, range) {
        assert!(
            h.entering,
            "one-sided dominant_axis hit a back face on {case:?}"
        );
    }
    if let Some(h) = hit {
        let away = if h.entering { h.normal } else { -h.normal };
        let origin = h.offset_origin(ray, away);
        if let Ok(secondary) = Ray::new(origin, away) {
            let again = poly.closest_hit(&secondary, Interval::POSITIVE);
            assert!(
                again.is_none(),
                "secondary ray from offset origin {origin:?} along {away:?} hit again: \
                 {again:?}; first hit {h:?} over {range:?} on {case:?}"
            );
        }
    }
}

/// Whether the polygon, seen along the ray, is narrower than 2⁻¹⁰ of the
/// scene's magnitude, or the ray passes within 2⁻¹⁶ of it of a vertex: the
/// conditioning test's blind spot (see the triangle target's
/// `below_resolution`), not a verdict on the intersector.
fn below_resolution(g: &PolygonCase) -> bool {
    let Some(n) = reference::unit_normal(&g.vertices) else {
        return true;
    };
    let d = widen(g.direction);
    let len = |x: [f64; 3]| (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
    let cos = (n[0] * d[0] + n[1] * d[1] + n[2] * d[2]).abs() / len(d);
    let v: Vec<[f64; 3]> = g.vertices.iter().map(|p| widen(*p)).collect();
    let o = widen(g.origin);
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in &v {
        for i in 0..3 {
            lo[i] = lo[i].min(p[i]);
            hi[i] = hi[i].max(p[i]);
        }
    }
    let extent = (0..3).map(|i| hi[i] - lo[i]).fold(0.0, f64::max);
    let distance = v
        .iter()
        .map(|p| len([0, 1, 2].map(|i| p[i] - o[i])))
        .fold(0.0, f64::max);
    let magnitude = f64::from(max_abs(g.origin))
        + g.vertices
            .iter()
            .map(|p| f64::from(max_abs(*p)))
            .fold(0.0, f64::max)
        + distance;
    // How near the line passes to each vertex and each edge's line segment.
    let near = |p: [f64; 3]| {
        let w = [0, 1, 2].map(|i| p[i] - o[i]);
        let x = [
            w[1] * d[2] - w[2] * d[1],
            w[2] * d[0] - w[0] * d[2],
            w[0] * d[1] - w[1] * d[0],
        ];
        len(x) / len(d)
    };
    let near_corner = v.iter().any(|p| near(*p) <= magnitude * pow2(-16));
    near_corner || cos.is_nan() || extent * cos <= magnitude * pow2(-10)
}

/// Whether the ray passes so near an edge's line, in absolute terms, that
/// the f32 edge function there is below 2⁻¹⁰⁰ (subnormal products): the
/// triangle target's `underflows`, per edge.
fn underflows(g: &PolygonCase) -> bool {
    let o = widen(g.origin);
    let d = widen(g.direction);
    let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    let a: Vec<[f64; 3]> = g
        .vertices
        .iter()
        .map(|p| {
            let p = widen(*p);
            [p[0] - o[0], p[1] - o[1], p[2] - o[2]]
        })
        .collect();
    (0..a.len()).any(|i| {
        let (p, q) = (a[i], a[(i + 1) % a.len()]);
        let c = [
            p[1] * q[2] - p[2] * q[1],
            p[2] * q[0] - p[0] * q[2],
            p[0] * q[1] - p[1] * q[0],
        ];
        let w = ((c[0] * d[0] + c[1] * d[1] + c[2] * d[2]) / len).abs();
        w.is_nan() || w < pow2(-100)
    })
}

/// The inputs of the conditioning tests, the direction prescaled.
fn conditioning_inputs(g: &PolygonCase) -> Vec<f32> {
    let mut inputs = g.inputs();
    let d = rayhit_fuzz::prescaled(g.direction, 3);
    inputs[3..6].copy_from_slice(&d);
    inputs
}

fn check(case: &Case, seed: u64) {
    let g = &case.geometry;
    let ray = make_ray(case, g.origin, g.direction);
    let v: Vec<Vec3> = g.vertices.iter().map(|p| Vec3::from(*p)).collect();
    let made = make_polygon(case, &v);
    let (Some(ray), Some(())) = (ray, made) else {
        return;
    };
    let (Ok(poly), Ok(owned)) = (Polygon::new(&v), OwnedPolygon::<16>::new(&v)) else {
        return;
    };
    assert_eq!(owned.as_polygon(), poly);
    check_queries(case, &poly, &owned, &ray, case.range);
    if !is_positive(case.range) {
        check_queries(case, &poly, &owned, &ray, Interval::POSITIVE);
    }

    // Agreement with the reference over (0, +∞).
    let hit = poly.closest_hit(&ray, Interval::POSITIVE);
    let want = g.reference(0.0, f64::INFINITY);
    let o = widen(g.origin);
    let reach = g
        .vertices
        .iter()
        .map(|p| {
            let p = widen(*p);
            ((p[0] - o[0]).powi(2) + (p[1] - o[1]).powi(2) + (p[2] - o[2]).powi(2)).sqrt()
        })
        .fold(0.0, f64::max);
    let agrees = match (hit, want) {
        (None, None) => true,
        (Some(h), Some(r)) => ulp_error(h.t, r.t) <= MAX_ULPS && h.entering == r.entering,
        // Within its own error bound of the origin (about 2⁻²⁰ of the
        // distances): documented as not reported.
        (None, Some(r)) => r.t <= reach * pow2(-14),
        (Some(_), None) => false,
    };
    if agrees {
        return;
    }
    let scaled = PolygonCase::from_inputs(&conditioning_inputs(g));
    if below_resolution(g)
        || underflows(g)
        || reference::is_fragile_towards_corners(&scaled)
        || !is_well_conditioned(&conditioning_inputs(g), seed, reference_t::<PolygonCase>)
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
