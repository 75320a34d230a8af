//! The `slab` rows: the notes' form (`naive`) and the default (`robust`) on
//! the same rays at D/r = 1, 10², 10⁴, 10⁶ (`rayhit_reference::slab::
//! slab_cases`, r the half-thickness). parry3d has no slab.

use super::{measure_row, ray_of, t_of, truths_of, Counted, Row, Variant, P};
use rayhit::glam::Vec3;
use rayhit::{Ray, Slab, Surface};
use rayhit_reference::slab::{slab_cases, SlabCase};

/// A slab case ready for every variant.
struct SlabInput {
    slab: Slab,
    ray: Ray,
}

fn prepare(c: &SlabCase) -> SlabInput {
    SlabInput {
        slab: Slab::new(Vec3::from(c.normal), c.lo, c.hi).expect("valid slab"),
        ray: ray_of(c.origin, c.direction),
    }
}

fn variants() -> Vec<Variant<SlabInput>> {
    vec![
        Variant {
            name: "naive",
            query: |s: &SlabInput| t_of(s.slab.closest_hit_naive(&s.ray, P)),
        },
        Variant {
            name: "robust",
            query: |s: &SlabInput| t_of(s.slab.closest_hit(&s.ray, P)),
        },
    ]
}

/// The rows of the report for the slab, `n` rays a scale.
pub fn rows(n: usize) -> Vec<Row> {
    let mut rows = Vec::new();
    for (k, scale) in [1.0, 1e2, 1e4, 1e6].into_iter().enumerate() {
        let cases = slab_cases(scale, n, 7000 + k as u64);
        let truth = truths_of("slab", scale, &cases, 8000 + k as u64);
        let prepared: Vec<_> = cases.iter().map(prepare).collect();
        rows.extend(measure_row(
            "slab",
            scale,
            &prepared,
            &truth,
            &variants(),
            Counted::WellConditioned,
        ));
    }
    rows
}
