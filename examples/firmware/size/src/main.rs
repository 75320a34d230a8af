//! A code-size probe: the smallest firmware that constructs each enabled
//! surface from run-time data and asks it the default query.
//!
//! `cargo xtask embedded` builds it once without features (the baseline) and
//! once per feature set, and reports each set's `.text` and `.rodata` over the
//! baseline in `target/embedded/size.csv`. Inputs and outputs pass through
//! `black_box`, so nothing is folded away at compile time and nothing is
//! dropped as unused: what remains is what a firmware calling these queries
//! pays for.
#![no_std]
#![no_main]

use core::hint::black_box;
use cortex_m_rt::entry;

/// Floats that the compiler cannot see through: a ray and the parameters of
/// each shape (shared between shapes where they fit), as a firmware would
/// receive them from a sensor or a table.
static INPUT: [f32; 13] = [
    0.0, 0.0, -5.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, -1.0,
];

#[entry]
fn main() -> ! {
    probe(black_box(&INPUT));
    loop {
        core::hint::spin_loop();
    }
}

#[cfg(not(any(
    feature = "sphere",
    feature = "plane",
    feature = "triangle",
    feature = "box",
    feature = "slab",
    feature = "kdop",
    feature = "polygon",
    feature = "polyhedron",
    feature = "oriented_box",
    feature = "csg"
)))]
fn probe(v: &[f32; 13]) {
    black_box(v);
}

#[cfg(any(
    feature = "sphere",
    feature = "plane",
    feature = "triangle",
    feature = "box",
    feature = "slab",
    feature = "kdop",
    feature = "polygon",
    feature = "polyhedron",
    feature = "oriented_box",
    feature = "csg"
))]
fn probe(v: &[f32; 13]) {
    #[cfg(any(
        feature = "sphere",
        feature = "plane",
        feature = "triangle",
        feature = "box",
        feature = "slab",
        feature = "polygon",
        feature = "polyhedron",
        feature = "oriented_box",
        feature = "csg"
    ))]
    use rayhit::Surface;
    use rayhit::{glam::Vec3, Interval, Ray};
    let Ok(ray) = Ray::new(Vec3::new(v[0], v[1], v[2]), Vec3::new(v[3], v[4], v[5])) else {
        return;
    };
    #[cfg(feature = "sphere")]
    if let Ok(sphere) = rayhit::Sphere::new(Vec3::new(v[6], v[7], v[8]), v[9]) {
        consume(sphere.closest_hit(&ray, Interval::POSITIVE));
    }
    #[cfg(feature = "plane")]
    if let Ok(plane) = rayhit::Plane::new(v[10], v[11], v[12], v[9]) {
        consume(plane.closest_hit(&ray, Interval::POSITIVE));
    }
    #[cfg(feature = "triangle")]
    {
        let corner = Vec3::new(v[6], v[7], v[8]);
        let (a, b) = (Vec3::new(v[9], v[10], v[11]), Vec3::new(v[11], v[9], v[10]));
        if let Ok(triangle) = rayhit::Triangle::new(corner, corner + a, corner + b) {
            consume(triangle.closest_hit(&ray, Interval::POSITIVE));
        }
    }
    #[cfg(feature = "box")]
    {
        let (centre, half) = (Vec3::new(v[6], v[7], v[8]), Vec3::splat(v[9]));
        if let Ok(aabb) = rayhit::Aabb::new(centre - half, centre + half) {
            consume(aabb.closest_hit(&ray, Interval::POSITIVE));
        }
    }
    #[cfg(feature = "slab")]
    {
        // −1 ≤ −z ≤ 1.
        let normal = Vec3::new(v[10], v[11], v[12]);
        if let Ok(slab) = rayhit::Slab::new(normal, v[12], v[9]) {
            consume(slab.closest_hit(&ray, Interval::POSITIVE));
        }
    }
    #[cfg(feature = "kdop")]
    {
        // A 14-DOP (the box axes and the four diagonals, as the corpus's),
        // −1 ≤ Nᵢ·p ≤ 1, its per-ray values and its interval.
        let (one, zero) = (v[9], v[6]);
        let axes = rayhit::KdopAxes::new([
            Vec3::new(one, zero, zero),
            Vec3::new(zero, one, zero),
            Vec3::new(zero, zero, one),
            Vec3::new(one, one, one),
            Vec3::new(one, -one, one),
            Vec3::new(one, one, -one),
            Vec3::new(-one, one, one),
        ]);
        if let (Ok(axes), Ok(kdop)) = (axes, rayhit::Kdop::new([v[12]; 7], [one; 7])) {
            let per_ray = rayhit::KdopRay::new(&axes, &ray);
            if let Some((t0, t1)) = kdop.interval(&per_ray, Interval::POSITIVE) {
                black_box(t0);
                black_box(t1);
            }
        }
    }
    #[cfg(feature = "polygon")]
    {
        // The square |x|, |y| ≤ 1 in z = 0, its vertices borrowed (as they
        // would be from flash).
        let (one, zero) = (v[9], v[6]);
        let square = [
            Vec3::new(-one, -one, zero),
            Vec3::new(one, -one, zero),
            Vec3::new(one, one, zero),
            Vec3::new(-one, one, zero),
        ];
        if let Ok(polygon) = rayhit::Polygon::new(&square) {
            consume(polygon.closest_hit(&ray, Interval::POSITIVE));
        }
    }
    #[cfg(feature = "polyhedron")]
    {
        // The cube [−1, 1]³ as six half-spaces n·p + d ≤ 0.
        let (one, zero) = (v[9], v[6]);
        let planes = [
            [-one, zero, zero, -one],
            [one, zero, zero, -one],
            [zero, -one, zero, -one],
            [zero, one, zero, -one],
            [zero, zero, -one, -one],
            [zero, zero, one, -one],
        ];
        if let Ok(polyhedron) = rayhit::ConvexPolyhedron::<6>::from_planes(&planes) {
            consume(polyhedron.closest_hit(&ray, Interval::POSITIVE));
        }
    }
    #[cfg(feature = "oriented_box")]
    {
        // The cube [−1, 1]³ through the identity rotation, from its centre,
        // half extents and quaternion.
        let centre = Vec3::new(v[6], v[7], v[8]);
        let rotation = rayhit::glam::Quat::from_xyzw(v[6], v[7], v[8], v[9]);
        if let Ok(obox) = rayhit::OrientedBox::oriented_box(centre, Vec3::splat(v[9]), rotation) {
            consume(obox.closest_hit(&ray, Interval::POSITIVE));
        }
    }
    #[cfg(all(feature = "csg", feature = "sphere"))]
    {
        // A ball-shaped bite out of the cube [−1, 1]³ (or, without `box`,
        // out of the unit ball), built and asked its closest hit: the
        // single-hit evaluator, with the default capacities.
        let (one, zero) = (v[9], v[6]);
        let centre = Vec3::new(v[6], v[7], v[8]);
        #[cfg(feature = "box")]
        let body = rayhit::Aabb::new(centre - Vec3::splat(one), centre + Vec3::splat(one));
        #[cfg(not(feature = "box"))]
        let body = rayhit::Sphere::new(centre, one);
        let bite = rayhit::Sphere::new(centre + Vec3::new(zero, zero, one), one * 0.5);
        if let (Ok(body), Ok(bite)) = (body, bite) {
            let part: Result<rayhit::Csg<'_, 4>, _> = rayhit::Expr::leaf(&body)
                .difference(rayhit::Expr::leaf(&bite))
                .build();
            if let Ok(part) = part {
                consume(part.closest_hit(&ray, Interval::POSITIVE));
            }
        }
    }
}

/// Every field of the hit, as a firmware would use it, one scalar at a time
/// (passing the whole `Option<Hit>` to `black_box` would measure a memcpy).
#[cfg(any(
    feature = "sphere",
    feature = "plane",
    feature = "triangle",
    feature = "box",
    feature = "slab",
    feature = "polygon",
    feature = "polyhedron",
    feature = "oriented_box",
    feature = "csg"
))]
fn consume(hit: Option<rayhit::Hit>) {
    if let Some(hit) = hit {
        for x in [hit.t, hit.normal.x, hit.normal.y, hit.normal.z, hit.error] {
            black_box(x);
        }
        black_box(hit.entering);
    }
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {
        core::hint::spin_loop();
    }
}
