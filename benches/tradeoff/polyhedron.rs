//! The `polyhedron` rows: the notes' loop in plain f32 (`naive`), the
//! default (`robust`) and parry3d's `ConvexPolyhedron`, on the same rays at
//! D/r = 1, 10², 10⁴, 10⁶ (`rayhit_reference::polyhedron::polyhedron_cases`:
//! hulls of 6–10 points on a sphere, needles, cubes, and hulls far from the
//! origin, r the circumscribed radius).
//!
//! parry builds its polyhedron from points (`from_convex_hull`), so it gets
//! the f32 vertices of our polyhedron (the f64 reference's vertices of the
//! case's f32 planes, rounded: the same solid to within rounding), prepared
//! outside the timing, and casts the same ray in its local frame
//! (`cast_local_ray_and_get_normal`, `solid = true`: every ray of these
//! distributions starts outside). A case parry refuses to build is answered
//! `None` by parry's row (counted, reported on stderr).

use super::{measure_row, ray_of, t_of, to_parry, truths_of, Counted, Row, Variant, P};
use parry3d::query::RayCast;
use rayhit::glam::Vec3;
use rayhit::{ConvexPolyhedron, Ray, Surface};
use rayhit_reference::polyhedron::{polyhedron_cases, vertices, PolyhedronCase};
use std::hint::black_box;

/// The capacity: the hulls of ≤ 10 points have ≤ 16 faces.
type Poly = ConvexPolyhedron<16>;

/// A polyhedron case ready for every variant.
struct PolyInput {
    poly: Poly,
    ray: Ray,
    parry: Option<parry3d::shape::ConvexPolyhedron>,
    local_ray: parry3d::query::Ray,
}

fn prepare(c: &PolyhedronCase) -> PolyInput {
    let poly = Poly::from_planes(&c.planes).expect("valid polyhedron");
    let ray = ray_of(c.origin, c.direction);
    let points: Vec<parry3d::math::Vector> = vertices(&c.planes)
        .into_iter()
        .map(|v| to_parry(Vec3::new(v[0] as f32, v[1] as f32, v[2] as f32)))
        .collect();
    PolyInput {
        poly,
        ray,
        parry: parry3d::shape::ConvexPolyhedron::from_convex_hull(&points),
        local_ray: parry3d::query::Ray::new(to_parry(ray.origin()), to_parry(ray.direction())),
    }
}

fn variants() -> Vec<Variant<PolyInput>> {
    vec![
        Variant {
            name: "naive",
            query: |s: &PolyInput| t_of(s.poly.closest_hit_naive(&s.ray, P)),
        },
        Variant {
            name: "robust",
            query: |s: &PolyInput| t_of(s.poly.closest_hit(&s.ray, P)),
        },
        Variant {
            name: "parry3d",
            query: |s: &PolyInput| {
                let shape = s.parry.as_ref()?;
                black_box(shape.cast_local_ray_and_get_normal(&s.local_ray, f32::MAX, true))
                    .map(|h| h.time_of_impact)
            },
        },
    ]
}

/// The rows of the report for the convex polyhedron, `n` rays a scale.
pub fn rows(n: usize) -> Vec<Row> {
    let mut rows = Vec::new();
    for (k, scale) in [1.0, 1e2, 1e4, 1e6].into_iter().enumerate() {
        let cases = polyhedron_cases(scale, n, 7000 + k as u64);
        let truth = truths_of("polyhedron", scale, &cases, 8000 + k as u64);
        let prepared: Vec<_> = cases.iter().map(prepare).collect();
        let refused = prepared.iter().filter(|p| p.parry.is_none()).count();
        if refused > 0 {
            eprintln!("parry3d refused {refused} of {n} polyhedra at scale {scale:e}");
        }
        rows.extend(measure_row(
            "polyhedron",
            scale,
            &prepared,
            &truth,
            &variants(),
            Counted::WellConditioned,
        ));
    }
    rows
}
