//! The `kdop` rows: 14-DOPs (the box axes and the four diagonals,
//! `rayhit_reference::kdop::kdop_cases`) at D/r = 1, 10², 10⁴, 10⁶.
//!
//! - `robust`: [`KdopRay::new`] and [`Kdop::interval`] per query, the cost
//!   of one ray against one k-DOP;
//! - `shared`: [`Kdop::interval`] alone, the per-ray values computed before
//!   the timing: the cost of each further k-DOP a ray meets (Kay and
//!   Kajiya's sharing).
//!
//! The reported t is the conservative interval's first end in (0, +∞), so
//! the error columns measure the widening (a few u of t), not an accuracy
//! bar; `hit_rate` above the reference's is the share of rays accepted
//! near the silhouette.

use super::{measure_row, ray_of, truths_of, Counted, Row, Variant, P};
use rayhit::glam::Vec3;
use rayhit::{Kdop, KdopAxes, KdopRay, Ray};
use rayhit_reference::kdop::{kdop_cases, KdopCase, AXES, K};
use std::hint::black_box;

struct KdopInput {
    axes: KdopAxes<K>,
    kdop: Kdop<K>,
    ray: Ray,
    per_ray: KdopRay<K>,
}

fn prepare(c: &KdopCase) -> KdopInput {
    let axes = KdopAxes::new(AXES.map(Vec3::from)).expect("valid axes");
    let ray = ray_of(c.origin, c.direction);
    KdopInput {
        axes,
        kdop: Kdop::new(c.lo, c.hi).expect("valid k-DOP"),
        ray,
        per_ray: KdopRay::new(&axes, &ray),
    }
}

/// The interval's first end in the default range, after `black_box`.
fn first_end(interval: Option<(f32, f32)>) -> Option<f32> {
    let (t0, t1) = black_box(interval)?;
    if P.contains(t0) {
        Some(t0)
    } else if P.contains(t1) {
        Some(t1)
    } else {
        None
    }
}

fn variants() -> Vec<Variant<KdopInput>> {
    vec![
        Variant {
            name: "robust",
            query: |s: &KdopInput| {
                let per_ray = KdopRay::new(&s.axes, &s.ray);
                first_end(s.kdop.interval(&per_ray, P))
            },
        },
        Variant {
            name: "shared",
            query: |s: &KdopInput| first_end(s.kdop.interval(&s.per_ray, P)),
        },
    ]
}

/// The rows of the report for the k-DOP, `n` rays a scale.
pub fn rows(n: usize) -> Vec<Row> {
    let mut rows = Vec::new();
    for (k, scale) in [1.0, 1e2, 1e4, 1e6].into_iter().enumerate() {
        let cases = kdop_cases(scale, n, 9000 + k as u64);
        let truth = truths_of("kdop", scale, &cases, 9100 + k as u64);
        let prepared: Vec<_> = cases.iter().map(prepare).collect();
        rows.extend(measure_row(
            "kdop",
            scale,
            &prepared,
            &truth,
            &variants(),
            Counted::WellConditioned,
        ));
    }
    rows
}
