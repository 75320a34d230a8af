//! The `polygon` rows: the watertight default (`robust`) and the notes'
//! method (`dominant_axis`), on the same rays at D/r = 1, 10², 10⁴, 10⁶
//! (`rayhit_reference::polygon::polygon_cases`: regular 3- to 10-gons,
//! stars, L and U shapes in random orientations, r the polygon's radius).
//!
//! The `polygon_convex` rows repeat both on the convex cases only (the
//! regular n-gons, a quarter of the rays) next to `triangle_fan`, the
//! polygon as a fan of rayhit's watertight triangles (v₀, vᵢ, vᵢ₊₁), each
//! tested in turn: the peer a user without a polygon type would write. The
//! truths use the polygon's conditioning test
//! (`rayhit_reference::polygon::truths`): 128 random ±2-ULP perturbations
//! and six directed ones.

use super::{measure_row, ray_of, t_of, Counted, Row, Variant, P};
use rayhit::glam::Vec3;
use rayhit::{Polygon, Ray, Surface, Triangle};
use rayhit_reference::measure::Truth;
use rayhit_reference::polygon::{self as reference, PolygonCase};
use std::hint::black_box;

/// A polygon case ready for every variant. The vertices are leaked so that
/// the borrowed polygon can live next to them (a bench's few MB).
struct PolygonInput {
    polygon: Polygon<'static>,
    fan: Vec<Triangle>,
    ray: Ray,
}

fn prepare(c: &PolygonCase) -> PolygonInput {
    let v: Vec<Vec3> = c.vertices.iter().map(|p| Vec3::from(*p)).collect();
    let v: &'static [Vec3] = Box::leak(v.into_boxed_slice());
    let polygon = Polygon::new(v).expect("valid polygon");
    let fan = (1..v.len() - 1)
        .filter_map(|i| Triangle::new(v[0], v[i], v[i + 1]).ok())
        .collect();
    PolygonInput {
        polygon,
        fan,
        ray: ray_of(c.origin, c.direction),
    }
}

fn variants(with_fan: bool) -> Vec<Variant<PolygonInput>> {
    let mut v = vec![
        Variant {
            name: "robust",
            query: |s: &PolygonInput| t_of(s.polygon.closest_hit(&s.ray, P)),
        },
        Variant {
            name: "dominant_axis",
            query: |s: &PolygonInput| t_of(s.polygon.closest_hit_dominant_axis(&s.ray, P)),
        },
    ];
    if with_fan {
        v.push(Variant {
            name: "triangle_fan",
            query: |s: &PolygonInput| {
                let mut best = None;
                let mut range = P;
                for tri in &s.fan {
                    if let Some(h) = tri.closest_hit(&s.ray, range) {
                        range.max = h.t;
                        best = Some(h);
                    }
                }
                black_box(best).map(|h| h.t)
            },
        });
    }
    v
}

/// Whether a case's polygon is convex: the generator's regular n-gons (the
/// other shapes are stars, L and U), told by every turn having one sign.
fn convex(c: &PolygonCase) -> bool {
    let v: Vec<[f64; 3]> = c.vertices.iter().map(|p| p.map(f64::from)).collect();
    let Some(n) = reference::unit_normal(&c.vertices) else {
        return false;
    };
    let k = v.len();
    (0..k).all(|i| {
        let (a, b, d) = (v[i], v[(i + 1) % k], v[(i + 2) % k]);
        let e = [0, 1, 2].map(|j| b[j] - a[j]);
        let f = [0, 1, 2].map(|j| d[j] - b[j]);
        let c = [
            e[1] * f[2] - e[2] * f[1],
            e[2] * f[0] - e[0] * f[2],
            e[0] * f[1] - e[1] * f[0],
        ];
        c[0] * n[0] + c[1] * n[1] + c[2] * n[2] > 0.0
    })
}

/// The truths, with a progress line (they dominate the run time).
fn truths_of(scale: f64, cases: &[PolygonCase], seed: u64) -> Vec<Truth> {
    eprintln!(
        "reference: polygon at scale {scale:e} ({} rays)",
        cases.len()
    );
    reference::truths(cases, seed)
}

/// The rows of every scale, `n` rays each (and the convex subset's).
pub(super) fn rows(n: usize) -> Vec<Row> {
    let mut rows = Vec::new();
    for (k, scale) in [1.0, 1e2, 1e4, 1e6].into_iter().enumerate() {
        let cases = reference::polygon_cases(scale, n, 7000 + k as u64);
        let truth = truths_of(scale, &cases, 8000 + k as u64);
        let prepared: Vec<_> = cases.iter().map(prepare).collect();
        rows.extend(measure_row(
            "polygon",
            scale,
            &prepared,
            &truth,
            &variants(false),
            Counted::WellConditioned,
        ));
        let (convex_prepared, convex_truth): (Vec<_>, Vec<_>) = cases
            .iter()
            .zip(&truth)
            .filter(|(c, _)| convex(c))
            .map(|(c, t)| (prepare(c), *t))
            .unzip();
        rows.extend(measure_row(
            "polygon_convex",
            scale,
            &convex_prepared,
            &convex_truth,
            &variants(true),
            Counted::WellConditioned,
        ));
    }
    rows
}
