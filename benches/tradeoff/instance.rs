//! The `oriented_box` rows: the instance of the cube [−1, 1]³ (`robust`),
//! the textbook transform-and-slab form (`naive`) and parry3d's `Cuboid`
//! with a pose, on the same rays at D/r = 1, 10², 10⁴, 10⁶
//! (`rayhit_reference::instance::oriented_box_cases`: M = R·diag(h) in
//! f32, r the largest half extent).
//!
//! - `naive`: o′ = M⁻¹(o − c) and d′ = M⁻¹d in plain f32 (the stored
//!   inverse, so no construction cost is timed), then per axis
//!   t = (±1 − o′ᵢ)/d′ᵢ ordered by a comparison, the largest entry against
//!   the smallest exit, no widening and no care for NaN. With d′ = M⁻¹d
//!   for the unit d, the object parameter is the world distance, so t
//!   needs no conversion. Only t is returned (no normal, no bound).
//! - `parry3d`: a `Cuboid` of the half extents |Mⱼ| (the columns' lengths)
//!   with the pose (c, the rotation M·diag(1/h) as a quaternion), derived
//!   from the case in f64 and rounded to f32 outside the timing, cast as a
//!   solid with `cast_ray_and_get_normal`, the world ray as given.

use super::{measure_row, ray_of, t_of, to_parry, truths_of, Counted, Row, Variant, P};
use parry3d::query::RayCast;
use rayhit::glam::{Mat3, Vec3};
use rayhit::{Aabb, Instance, OrientedBox, Ray, Surface};
use rayhit_reference::instance::{oriented_box_cases, OrientedBoxCase};
use std::hint::black_box;

/// A case ready for every variant.
struct Input {
    oriented: OrientedBox,
    ray: Ray,
    inverse: Mat3,
    centre: Vec3,
    cuboid: parry3d::shape::Cuboid,
    pose: parry3d::math::Pose,
    parry_ray: parry3d::query::Ray,
}

/// The unit quaternion (x, y, z, w) of a rotation matrix given by rows
/// (Shepperd's method: the largest of the four squares first).
fn quaternion(r: [[f64; 3]; 3]) -> [f64; 4] {
    let tr = r[0][0] + r[1][1] + r[2][2];
    let q = if tr > 0.0 {
        let s = 2.0 * (1.0 + tr).sqrt();
        [
            (r[2][1] - r[1][2]) / s,
            (r[0][2] - r[2][0]) / s,
            (r[1][0] - r[0][1]) / s,
            0.25 * s,
        ]
    } else if r[0][0] > r[1][1] && r[0][0] > r[2][2] {
        let s = 2.0 * (1.0 + r[0][0] - r[1][1] - r[2][2]).sqrt();
        [
            0.25 * s,
            (r[0][1] + r[1][0]) / s,
            (r[0][2] + r[2][0]) / s,
            (r[2][1] - r[1][2]) / s,
        ]
    } else if r[1][1] > r[2][2] {
        let s = 2.0 * (1.0 + r[1][1] - r[0][0] - r[2][2]).sqrt();
        [
            (r[0][1] + r[1][0]) / s,
            0.25 * s,
            (r[1][2] + r[2][1]) / s,
            (r[0][2] - r[2][0]) / s,
        ]
    } else {
        let s = 2.0 * (1.0 + r[2][2] - r[0][0] - r[1][1]).sqrt();
        [
            (r[0][2] + r[2][0]) / s,
            (r[1][2] + r[2][1]) / s,
            0.25 * s,
            (r[1][0] - r[0][1]) / s,
        ]
    };
    let l = q.iter().map(|x| x * x).sum::<f64>().sqrt();
    q.map(|x| x / l)
}

fn prepare(c: &OrientedBoxCase) -> Input {
    let m = Mat3::from_cols_array(&c.linear);
    let cube = Aabb::new(Vec3::NEG_ONE, Vec3::ONE).expect("the cube");
    let oriented = Instance::new(cube, m, Vec3::from(c.translation)).expect("valid instance");
    let ray = ray_of(c.origin, c.direction);
    // parry's pose: half extents and the rotation, from M in f64.
    let col = |j: usize| [0, 1, 2].map(|i| f64::from(c.linear[3 * j + i]));
    let h = [0, 1, 2].map(|j| col(j).iter().map(|x| x * x).sum::<f64>().sqrt());
    let rot = [0, 1, 2].map(|i| [0, 1, 2].map(|j| col(j)[i] / h[j]));
    let [x, y, z, w] = quaternion(rot).map(|v| v as f32);
    let half = Vec3::new(h[0] as f32, h[1] as f32, h[2] as f32);
    Input {
        oriented,
        ray,
        inverse: oriented.inverse(),
        centre: Vec3::from(c.translation),
        cuboid: parry3d::shape::Cuboid::new(to_parry(half)),
        pose: parry3d::math::Pose::from_parts(
            to_parry(Vec3::from(c.translation)),
            parry3d::math::Rotation::from_xyzw(x, y, z, w),
        ),
        parry_ray: parry3d::query::Ray::new(to_parry(ray.origin()), to_parry(ray.direction())),
    }
}

/// The textbook form (see the module docs).
fn naive(s: &Input) -> Option<f32> {
    let o = (s.inverse * (s.ray.origin() - s.centre)).to_array();
    let d = (s.inverse * s.ray.direction()).to_array();
    let (mut near, mut far) = (f32::NEG_INFINITY, f32::INFINITY);
    for i in 0..3 {
        let t0 = (-1.0 - o[i]) / d[i];
        let t1 = (1.0 - o[i]) / d[i];
        let (t0, t1) = if t0 > t1 { (t1, t0) } else { (t0, t1) };
        if t0 > near {
            near = t0;
        }
        if t1 < far {
            far = t1;
        }
    }
    let t = if near > far {
        None
    } else if near > 0.0 {
        Some(near)
    } else if far > 0.0 {
        Some(far)
    } else {
        None
    };
    black_box(t)
}

fn variants() -> Vec<Variant<Input>> {
    vec![
        Variant {
            name: "naive",
            query: naive,
        },
        Variant {
            name: "robust",
            query: |s: &Input| t_of(s.oriented.closest_hit(&s.ray, P)),
        },
        Variant {
            name: "parry3d",
            query: |s: &Input| {
                black_box(
                    s.cuboid
                        .cast_ray_and_get_normal(&s.pose, &s.parry_ray, f32::MAX, true),
                )
                .map(|h| h.time_of_impact)
            },
        },
    ]
}

/// The rows of the report for the oriented box, `n` rays a scale.
pub fn rows(n: usize) -> Vec<Row> {
    let mut rows = Vec::new();
    for (k, scale) in [1.0, 1e2, 1e4, 1e6].into_iter().enumerate() {
        let cases = oriented_box_cases(scale, n, 7000 + k as u64);
        let truth = truths_of("oriented_box", scale, &cases, 8000 + k as u64);
        let prepared: Vec<_> = cases.iter().map(prepare).collect();
        rows.extend(measure_row(
            "oriented_box",
            scale,
            &prepared,
            &truth,
            &variants(),
            Counted::WellConditioned,
        ));
    }
    rows
}
