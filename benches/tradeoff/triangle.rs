//! The `triangle` rows: the watertight default (`robust`), Möller–Trumbore
//! (`moller_trumbore`) and parry3d's `Triangle`, on the same rays at
//! D/r = 1, 10², 10⁴, 10⁶ (`rayhit_reference::triangle::triangle_cases`,
//! r the triangle's size).
//!
//! parry's triangle gets the same three f32 vertices and the same unit ray
//! (glam 0.34 to 0.33 by arrays), and casts as a solid (`solid = true`, which
//! for a triangle only matters for a ray starting on it). The truths use the
//! triangle's conditioning test (`rayhit_reference::triangle::truths`): the
//! report's random ±2-ULP perturbations, 128 of them, and eight directed ones.

use super::{measure_row, ray_of, t_of, to_parry, Counted, Row, Variant, P};
use parry3d::query::RayCast;
use rayhit::glam::Vec3;
use rayhit::{Ray, Surface, Triangle};
use rayhit_reference::measure::Truth;
use rayhit_reference::triangle::{self as reference, TriangleCase};
use std::hint::black_box;

/// A triangle case ready for every variant.
struct TriangleInput {
    triangle: Triangle,
    ray: Ray,
    parry: parry3d::shape::Triangle,
    parry_ray: parry3d::query::Ray,
}

fn prepare(c: &TriangleCase) -> TriangleInput {
    let [a, b, d] = c.vertices.map(Vec3::from);
    let triangle = Triangle::new(a, b, d).expect("valid triangle");
    let ray = ray_of(c.origin, c.direction);
    TriangleInput {
        triangle,
        ray,
        parry: parry3d::shape::Triangle::new(to_parry(a), to_parry(b), to_parry(d)),
        parry_ray: parry3d::query::Ray::new(to_parry(ray.origin()), to_parry(ray.direction())),
    }
}

fn variants() -> Vec<Variant<TriangleInput>> {
    vec![
        Variant {
            name: "robust",
            query: |s: &TriangleInput| t_of(s.triangle.closest_hit(&s.ray, P)),
        },
        Variant {
            name: "moller_trumbore",
            query: |s: &TriangleInput| {
                black_box(s.triangle.closest_hit_moller_trumbore(&s.ray, P)).map(|h| h.hit.t)
            },
        },
        Variant {
            name: "parry3d",
            query: |s: &TriangleInput| {
                black_box(
                    s.parry
                        .cast_local_ray_and_get_normal(&s.parry_ray, f32::MAX, true),
                )
                .map(|h| h.time_of_impact)
                .filter(|&t| t > 0.0)
            },
        },
    ]
}

/// The truths, with a progress line (they dominate the run time).
fn truths_of(scale: f64, cases: &[TriangleCase], seed: u64) -> Vec<Truth> {
    eprintln!(
        "reference: triangle at scale {scale:e} ({} rays)",
        cases.len()
    );
    reference::truths(cases, seed)
}

/// The rows of every scale, `n` rays each.
pub(super) fn rows(n: usize) -> Vec<Row> {
    let mut rows = Vec::new();
    for (k, scale) in [1.0, 1e2, 1e4, 1e6].into_iter().enumerate() {
        let cases = reference::triangle_cases(scale, n, 5000 + k as u64);
        let truth = truths_of(scale, &cases, 6000 + k as u64);
        let prepared: Vec<_> = cases.iter().map(prepare).collect();
        rows.extend(measure_row(
            "triangle",
            scale,
            &prepared,
            &truth,
            &variants(),
            Counted::WellConditioned,
        ));
    }
    rows
}
