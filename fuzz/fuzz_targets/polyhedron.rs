//! Fuzz target `polyhedron`: the constructors (`from_points`, `from_planes`)
//! and every query of the convex polyhedron (`robust` with its faces,
//! `naive`, `any_hit`, `span`, spans), the conservative-culling promise,
//! and agreement of the closest hit with the f64 reference on
//! well-conditioned rays.
//!
//! # Input
//!
//! Byte 0 selects the mode (see the crate docs); raw mode reads origin,
//! direction, six planes `[a, b, c, d]` of `from_planes`, `t_min`, `t_max`
//! as f32 bits. Structured mode reads, in order:
//!
//! 1. the scale s = 2^k, k in [−20, 40] (1 byte);
//! 2. the shape: a centre at s·[−1, 1]³ (12 bytes), a size s·(¼ + [0, 1])
//!    (4 bytes), a kind (1 byte): 4–10 points in a ball stretched per axis
//!    by 2⁻ʲ (1 + 12 per point + 1 bytes), an axis-aligned box from its
//!    corners, or a tetrahedron; built by `from_points`;
//! 3. the origin's mode (1 byte) and parameters (12 + 1 bytes): outside at
//!    centre + 4·size·[−1, 1]³ (two modes in five), inside (at the centroid
//!    moved a little), exactly on a point, or far away at up to 2²⁰ sizes;
//! 4. the direction's mode (1 byte) and parameters (12 + 1 bytes): aimed at
//!    a point in or around the shape (two in six), at one of the points, at
//!    a point between two points computed in f32, axis-aligned (two
//!    components ±0), or aimed and one component scaled by 2⁻³⁰…2⁻¹⁴⁹;
//! 5. the t range ([`Bytes::range`]).
//!
//! # Invariants
//!
//! The constructors never panic, and a polyhedron they return has 4 to N
//! faces and bounds holding every input point (finite, or everything for a
//! sliver f32 cannot resolve). On every valid ray,
//! for the decoded range and for (0, +∞): hits of `closest_hit`,
//! `closest_face_hit` and `closest_hit_naive` are in range with finite t
//! and error and a unit normal equal to the face's, and `ray.at(t)` within
//! `error` of that face's plane; the robust hit's point lies inside every
//! other half-space to within its error plus 2⁻¹⁶ of the point's
//! magnitude (t itself is a few ULP off), and its normal faces the ray
//! exactly when `entering` (unless the ray is within 2⁻²⁰ of parallel to
//! the face, where the rounded unit normal cannot tell); `any_hit` agrees with `closest_hit`; the spans
//! hold at most one sorted span that meets the range, whose ends pass the
//! same checks and whose first end in range is the closest hit. Over
//! (0, +∞): if the reference says the ray's own line (its f32 origin and
//! unit direction) meets the polyhedron, the robust query hits; and on rays
//! well-conditioned with a margin, the closest hit agrees with the
//! reference for the user's direction, except where the rounding of the
//! direction alone flips the reference's answer (then with the reference
//! for the ray's own line) (the reference gets the planes the
//! polyhedron stores, which are the polyhedron exactly).

#![no_main]

use libfuzzer_sys::fuzz_target;
use rayhit::glam::Vec3;
use rayhit::math::Libm;
use rayhit::{normal_tolerance, ConvexPolyhedron, Interval, Ray, Solid, Spans, Surface};
use rayhit_fuzz::{
    aim, check_agreement, check_crossing, check_hit, is_positive, is_raw_mode, make_ray, max_abs,
    point_f64, position3, pow2, prescaled, seed, Bytes,
};
use rayhit_reference::measure::{reference_t, Case as _};
use rayhit_reference::polyhedron::{self as reference, PolyhedronCase};

type Poly = ConvexPolyhedron<32>;

/// Agreement is checked only for shapes at least 2⁻²⁰ of the scene's
/// coordinates across (as for the box: a sliver thinner than the
/// conditioning test's own perturbation of the line is "well-conditioned"
/// for a miss that rounding alone can turn into a hit).
const RESOLVABLE: f32 = 1_048_576.0;

/// What the decoder built.
#[derive(Clone, Debug)]
enum Shape {
    Points(Vec<[f32; 3]>),
    Planes(Vec<[f32; 4]>),
}

#[derive(Clone, Debug)]
struct Case {
    origin: [f32; 3],
    direction: [f32; 3],
    shape: Shape,
    range: Interval,
}

fn decode(data: &[u8]) -> Case {
    let mut b = Bytes::new(data);
    if is_raw_mode(b.byte()) {
        let origin = b.raw3();
        let direction = b.raw3();
        let planes = (0..6)
            .map(|_| [b.raw(), b.raw(), b.raw(), b.raw()])
            .collect();
        return Case {
            origin,
            direction,
            shape: Shape::Planes(planes),
            range: Interval::new(b.raw(), b.raw()),
        };
    }
    let scale = b.scale();
    let centre = b.signed3().map(|x| x * scale);
    let size = scale * (0.25 + b.unit());
    let kind = b.choice(4);
    let points: Vec<[f32; 3]> = match kind {
        0 => {
            let lo = position3([0, 1, 2].map(|i| centre[i] - size));
            let hi = position3([0, 1, 2].map(|i| centre[i] + size * (0.1 + b.unit())));
            (0..8)
                .map(|k| [0, 1, 2].map(|i| if k >> i & 1 == 1 { hi[i] } else { lo[i] }))
                .collect()
        }
        1 => {
            let s = size;
            [
                [1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [0.0, 0.0, 1.0],
                [0.0, 0.0, 0.0],
            ]
            .iter()
            .map(|v: &[f64; 3]| position3([0, 1, 2].map(|i| centre[i] + s * v[i])))
            .collect()
        }
        _ => {
            let count = 4 + usize::from(b.byte() % 7);
            let stretch = b.byte();
            let st = [0, 1, 2].map(|i| pow2(-i32::from(stretch >> (2 * i) & 3) * 2));
            (0..count)
                .map(|_| {
                    let p = b.signed3();
                    position3([0, 1, 2].map(|i| centre[i] + size * st[i] * p[i]))
                })
                .collect()
        }
    };
    let centroid = {
        let n = points.len() as f64;
        [0, 1, 2].map(|i| points.iter().map(|p| f64::from(p[i])).sum::<f64>() / n)
    };
    let pick = |k: u8| points[usize::from(k) % points.len()];

    let origin_mode = b.choice(5);
    let p = b.signed3();
    let k = b.byte();
    let origin = match origin_mode {
        2 => position3([0, 1, 2].map(|i| centroid[i] + 0.01 * size * p[i])),
        3 => pick(k),
        4 => {
            let far = size * pow2(i32::from(k % 21));
            position3([0, 1, 2].map(|i| centroid[i] + far * p[i]))
        }
        _ => position3([0, 1, 2].map(|i| centroid[i] + 4.0 * size * p[i])),
    };

    let direction_mode = b.choice(6);
    let w = b.signed3();
    let j = b.byte();
    let ja = usize::from(j % 3);
    let target_in = position3([0, 1, 2].map(|i| centroid[i] + 0.75 * size * w[i]));
    let direction = match direction_mode {
        2 => aim(origin, pick(j)),
        3 => {
            let (a, c) = (pick(j), pick(j / 16 + 1));
            let s = (0.5 * w[0] + 0.5) as f32;
            aim(origin, [0, 1, 2].map(|i| a[i] + s * (c[i] - a[i])))
        }
        4 => {
            let zero = |x: f64| if x < 0.0 { -0.0 } else { 0.0 };
            let mut d = w.map(zero);
            d[ja] = if w[ja] < 0.0 { -1.0 } else { 1.0 };
            d
        }
        5 => {
            let mut d = aim(origin, target_in);
            d[ja] *= pow2(-30 - i32::from(j / 3 % 90)) as f32;
            d
        }
        _ => aim(origin, target_in),
    };
    Case {
        origin,
        direction,
        shape: Shape::Points(points),
        range: b.range(scale),
    }
}

fn make(case: &Case) -> Option<Poly> {
    let poly = match &case.shape {
        Shape::Points(p) => {
            let v: Vec<Vec3> = p.iter().map(|x| Vec3::from(*x)).collect();
            let made = Poly::from_points(&v).ok()?;
            let b = made.bounds();
            for q in &v {
                // Every point lies in the polyhedron to within 2⁻²⁴·|q|₁
                // (the rounding of the supporting planes' offsets), so in
                // the bounds widened by that much.
                let slack = Vec3::splat((q.x.abs() + q.y.abs() + q.z.abs()) / 8_388_608.0);
                assert!(
                    (*q + slack).cmpge(b.min).all() && (*q - slack).cmple(b.max).all(),
                    "point {q:?} outside the bounds {b:?} on {case:?}"
                );
            }
            made
        }
        Shape::Planes(p) => Poly::from_planes(p).ok()?,
    };
    assert!(
        (4..=32).contains(&poly.len()),
        "{} faces on {case:?}",
        poly.len()
    );
    let b = poly.bounds();
    assert!(
        (b.min.is_finite() && b.max.is_finite()) || b == rayhit::Bounds::EVERYTHING,
        "bounds {b:?} on {case:?}"
    );
    Some(poly)
}

fn planes_of(poly: &Poly) -> Vec<[f32; 4]> {
    (0..poly.len()).filter_map(|i| poly.plane(i)).collect()
}

fn check_queries(case: &Case, poly: &Poly, planes: &[[f32; 4]], ray: &Ray, range: Interval) {
    let tolerance = normal_tolerance::<Libm>();
    let face_distance = |face: usize| {
        let plane = planes[face];
        move |p: [f64; 3]| reference::signed_distance(p, &plane).abs()
    };
    let fh = poly.closest_face_hit(ray, range);
    let hit = poly.closest_hit(ray, range);
    assert_eq!(
        fh.map(|h| h.hit),
        hit,
        "closest_face_hit vs closest_hit on {case:?}"
    );
    if let Some(fh) = fh {
        let h = fh.hit;
        check_hit(
            "closest_hit",
            case,
            ray,
            &h,
            range,
            tolerance,
            face_distance(fh.face),
        );
        assert_eq!(
            Some(h.normal),
            poly.normal(fh.face),
            "normal of the face on {case:?}"
        );
        // The side is decided on the exact coefficients, the dot here on
        // the rounded unit normal (within 6u of unit, each component ½u
        // off): only a dot above 2⁻²⁰ in magnitude must agree.
        let facing = h.normal.dot(ray.direction());
        assert!(
            facing.abs() <= 1.0 / 1_048_576.0 || (facing < 0.0) == h.entering,
            "the normal does not face the ray exactly when entering: {h:?} on {case:?}"
        );
        let q = point_f64(ray, &h);
        let magnitude = q
            .iter()
            .map(|x| x.abs())
            .fold(f64::from(h.t.abs()), f64::max);
        for (i, plane) in planes.iter().enumerate() {
            let out = reference::signed_distance(q, plane);
            assert!(
                i == fh.face || out <= f64::from(h.error) + magnitude * pow2(-16),
                "hit {h:?} on face {} lies {out:e} outside face {i} on {case:?}",
                fh.face
            );
        }
    }
    if let Some(h) = poly.closest_hit_naive(ray, range) {
        assert!(range.contains(h.t) && h.t.is_finite() && h.error.is_finite());
    }
    assert_eq!(
        poly.any_hit(ray, range),
        hit.is_some(),
        "any_hit disagrees with closest_hit {hit:?} over {range:?} on {case:?}"
    );
    let mut spans = Spans::<1>::new();
    assert!(
        poly.spans(ray, range, &mut spans).is_ok(),
        "a polyhedron's spans overflowed a list of one on {case:?}"
    );
    let span = poly.span(ray, range);
    assert_eq!(span.is_some(), !spans.is_empty());
    if let Some(s) = span {
        assert!(
            s.enter.hit.t <= s.exit.hit.t && s.enter.hit.entering && !s.exit.hit.entering,
            "span not sorted or mislabelled: {s:?} on {case:?}"
        );
        assert!(
            range.overlaps(s.enter.hit.t, s.exit.hit.t),
            "span {s:?} does not meet {range:?} on {case:?}"
        );
        for end in [s.enter, s.exit] {
            check_crossing(
                "span",
                case,
                ray,
                &end.hit,
                tolerance,
                face_distance(end.face),
            );
        }
    }
    assert_eq!(
        spans.first_hit(range),
        hit,
        "the span's first end in {range:?} is not the closest hit on {case:?}"
    );
}

fn check(case: &Case, seed: u64) {
    let ray = make_ray(case, case.origin, case.direction);
    let poly = make(case);
    let (Some(ray), Some(poly)) = (ray, poly) else {
        return;
    };
    let planes = planes_of(&poly);
    check_queries(case, &poly, &planes, &ray, case.range);
    if !is_positive(case.range) {
        check_queries(case, &poly, &planes, &ray, Interval::POSITIVE);
    }

    // The culling promise, for the line the query sees.
    let hit = poly.closest_hit(&ray, Interval::POSITIVE);
    let own = reference::closest_hit(
        ray.origin().to_array(),
        ray.direction().to_array(),
        &planes,
        0.0,
        f64::INFINITY,
    );
    assert!(
        own.is_none() || hit.is_some(),
        "a false miss: the reference hits the ray's own line at {own:?} on {case:?}"
    );

    // Agreement with the reference for the user's direction, for a shape
    // the conditioning test can resolve: its width (the least extent of its
    // vertices along a face normal, from the reference's vertices: the
    // bounds of a sliver are inflated by its vertices' error bounds, and
    // axis extents miss a sliver lying askew; the fuzzer found both).
    let verts = reference::vertices(&planes);
    let extent = planes
        .iter()
        .map(|p| {
            let n = [p[0], p[1], p[2]].map(f64::from);
            let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
            let (lo, hi) = verts
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                    let h = (n[0] * v[0] + n[1] * v[1] + n[2] * v[2]) / l;
                    (a.min(h), b.max(h))
                });
            hi - lo
        })
        .fold(f64::INFINITY, f64::min);
    let far = verts
        .iter()
        .flat_map(|v| v.iter())
        .fold(f64::from(max_abs(case.origin)), |m, x| m.max(x.abs()));
    // (No vertices, or NaN: skip too.)
    if far.is_nan() || extent.is_nan() || far > f64::from(RESOLVABLE) * extent {
        return;
    }
    let d = ray.direction().to_array();
    if (0..3).any(|i| case.direction[i] != 0.0 && rayhit::math::abs(d[i]) < f32::MIN_POSITIVE) {
        return;
    }
    let geometry = PolyhedronCase {
        origin: case.origin,
        direction: case.direction,
        planes,
    };
    // Where `Ray::new`'s rounding of the direction alone flips the answer
    // (the reference for the ray's own line and for the user's differ in
    // hit/miss), the query is held to its own line: the culling promise
    // above. The fuzzer finds such lines through an edge that the ±8-ULP
    // conditioning test calls well-conditioned (three examined, in 10⁶
    // runs: a grazing chord shorter than an ULP of t, on a tetrahedron and
    // on two slivers; the core was right for its own line each time); the
    // box target meets them rarely enough to keep its check on the user's
    // line.
    let user = geometry.reference(0.0, f64::INFINITY);
    if user.is_some() != own.is_some() {
        return;
    }
    let mut inputs = geometry.inputs();
    let dir = prescaled([inputs[3], inputs[4], inputs[5]], 3);
    inputs[3..6].copy_from_slice(&dir);
    check_agreement(
        case,
        hit,
        user,
        f64::INFINITY,
        &inputs,
        seed,
        reference_t::<PolyhedronCase>,
    );
}

fuzz_target!(|data: &[u8]| {
    check(&decode(data), seed(data));
});
