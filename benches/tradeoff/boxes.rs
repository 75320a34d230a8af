//! The `box` rows: the notes' slab form (`naive`), the default (`robust`)
//! and parry3d's `Cuboid`, on the same rays at D/r = 1, 10², 10⁴, 10⁶
//! (`rayhit_reference::boxes::box_cases`, r the largest half-size).
//!
//! parry's cuboid is centred at its local origin, so it gets the box's centre
//! and half-sizes ((max ± min)/2, rounded in f32 as a user of parry must) and
//! the ray moved into that frame (o − centre, rounded), prepared outside the
//! timing, as the sphere rows give parry its pose. It casts as a solid
//! (`solid = true`): every ray of these distributions starts outside.

use super::{measure_row, ray_of, t_of, to_parry, truths_of, Counted, Row, Variant, P};
use parry3d::query::RayCast;
use rayhit::glam::Vec3;
use rayhit::{Aabb, Ray, Surface};
use rayhit_reference::boxes::{box_cases, BoxCase};
use std::hint::black_box;

/// A box case ready for every variant.
struct BoxInput {
    aabb: Aabb,
    ray: Ray,
    cuboid: parry3d::shape::Cuboid,
    local_ray: parry3d::query::Ray,
}

fn prepare(c: &BoxCase) -> BoxInput {
    let (min, max) = (Vec3::from(c.min), Vec3::from(c.max));
    let aabb = Aabb::new(min, max).expect("valid box");
    let ray = ray_of(c.origin, c.direction);
    let centre = (min + max) * 0.5;
    BoxInput {
        aabb,
        ray,
        cuboid: parry3d::shape::Cuboid::new(to_parry((max - min) * 0.5)),
        local_ray: parry3d::query::Ray::new(
            to_parry(ray.origin() - centre),
            to_parry(ray.direction()),
        ),
    }
}

fn variants() -> Vec<Variant<BoxInput>> {
    vec![
        Variant {
            name: "naive",
            query: |s: &BoxInput| t_of(s.aabb.closest_hit_naive(&s.ray, P)),
        },
        Variant {
            name: "robust",
            query: |s: &BoxInput| t_of(s.aabb.closest_hit(&s.ray, P)),
        },
        Variant {
            name: "parry3d",
            query: |s: &BoxInput| {
                black_box(
                    s.cuboid
                        .cast_local_ray_and_get_normal(&s.local_ray, f32::MAX, true),
                )
                .map(|h| h.time_of_impact)
            },
        },
    ]
}

/// The rows of the report for the box, `n` rays a scale.
pub fn rows(n: usize) -> Vec<Row> {
    let mut rows = Vec::new();
    for (k, scale) in [1.0, 1e2, 1e4, 1e6].into_iter().enumerate() {
        let cases = box_cases(scale, n, 5000 + k as u64);
        let truth = truths_of("box", scale, &cases, 6000 + k as u64);
        let prepared: Vec<_> = cases.iter().map(prepare).collect();
        rows.extend(measure_row(
            "box",
            scale,
            &prepared,
            &truth,
            &variants(),
            Counted::WellConditioned,
        ));
    }
    rows
}
