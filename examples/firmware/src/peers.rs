//! parry3d's `Ball`, `HalfSpace`, `Triangle` and `Cuboid` as variants
//! `parry3d` of the sphere, plane, triangle and box families, on the same
//! corpus queries.
//!
//! Each peer casts parry's local-frame ray (the ray translated by the
//! shape's position, three subtractions done here), not a ray through a
//! `Pose`, whose quaternion rotation would charge parry for work a
//! translation does not need. parry answers t ≥ 0 only: a hit outside the
//! query's interval, or any hit for an interval below zero, is a miss. Its
//! answer has no error bound and no entering flag; those fields are zero.
//! The ball and the cuboid are cast as solids (an origin inside is a hit at
//! t = 0, parry's convention), the half-space as its boundary, as in the
//! report; the cuboid is centred at the origin of its frame, the ray moved
//! by the box's f32 centre.

use parry3d::math::Vector;
use parry3d::query::{Ray, RayCast, RayIntersection};
use parry3d::shape::{Ball, Cuboid, HalfSpace, Triangle};
use rayhit::glam::Vec3;
use rayhit::{Hit, Interval};
use rayhit_corpus::boxes::{self, BoxQuery};
use rayhit_corpus::plane::{self, PlaneQuery};
use rayhit_corpus::sphere::{self, SphereQuery};
use rayhit_corpus::triangle::{self, TriangleQuery};
use rayhit_corpus::{Answer, Family, Variant, Visitor};

/// Calls `visitor` with each family that has a peer, holding only the
/// peer's variant.
pub fn visit(visitor: &mut impl Visitor) {
    visitor.family(&Family {
        variants: &[Variant {
            name: "parry3d",
            run: ball,
        }],
        ..sphere::FAMILY
    });
    visitor.family(&Family {
        variants: &[Variant {
            name: "parry3d",
            run: half_space,
        }],
        ..plane::FAMILY
    });
    visitor.family(&Family {
        variants: &[Variant {
            name: "parry3d",
            run: triangle,
        }],
        ..triangle::FAMILY
    });
    visitor.family(&Family {
        variants: &[Variant {
            name: "parry3d",
            run: cuboid,
        }],
        ..boxes::FAMILY
    });
}

/// rayhit's glam 0.34 to parry's glam: the same three f32.
fn vector(v: Vec3) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

/// parry's intersection as a closest-hit answer, if it lies in `range`.
fn answer(hit: Option<RayIntersection>, range: Interval) -> Answer {
    Answer::Closest(
        hit.filter(|h| range.contains(h.time_of_impact))
            .map(|h| Hit {
                t: h.time_of_impact,
                normal: Vec3::new(h.normal.x, h.normal.y, h.normal.z),
                error: 0.0,
                entering: false,
            }),
    )
}

/// The longest cast parry is asked for: the interval's end, finite.
fn reach(range: Interval) -> f32 {
    range.max.min(f32::MAX)
}

fn ball(q: &SphereQuery) -> Answer {
    let shape = Ball::new(q.sphere.radius());
    let origin = q.ray.origin() - q.sphere.centre();
    let ray = Ray::new(vector(origin), vector(q.ray.direction()));
    answer(
        shape.cast_local_ray_and_get_normal(&ray, reach(q.range), true),
        q.range,
    )
}

fn half_space(q: &PlaneQuery) -> Answer {
    let shape = HalfSpace::new(vector(q.plane.normal()));
    // The plane's point nearest the coordinate origin, −d·N, as parry
    // would store the half-space's position.
    let foot = q.plane.normal() * -q.plane.offset();
    let ray = Ray::new(vector(q.ray.origin() - foot), vector(q.ray.direction()));
    answer(
        shape.cast_local_ray_and_get_normal(&ray, reach(q.range), false),
        q.range,
    )
}

fn triangle(q: &TriangleQuery) -> Answer {
    let [a, b, c] = q.triangle.vertices().map(vector);
    let ray = Ray::new(vector(q.ray.origin()), vector(q.ray.direction()));
    answer(
        Triangle::new(a, b, c).cast_local_ray_and_get_normal(&ray, reach(q.range), false),
        q.range,
    )
}

fn cuboid(q: &BoxQuery) -> Answer {
    let (lo, hi) = (q.aabb.min(), q.aabb.max());
    let centre = (lo + hi) * 0.5;
    let shape = Cuboid::new(vector((hi - lo) * 0.5));
    let ray = Ray::new(vector(q.ray.origin() - centre), vector(q.ray.direction()));
    answer(
        shape.cast_local_ray_and_get_normal(&ray, reach(q.range), true),
        q.range,
    )
}
