//! With the feature `defmt`, every public type implements `defmt::Format`
//! (DESIGN.md). A compile-time check: this file fails to build if one does
//! not. Run by CI as `cargo test -p rayhit --features defmt,micromath --test formats`.
#![cfg(feature = "defmt")]

use rayhit::math::{Fast, Libm};
use rayhit::{
    Aabb, AabbError, Bounds, Budget, ConvexPolyhedron, Csg, CsgError, CsgHit, Exhausted, Expr,
    Full, Hit, Instance, InstanceError, Interval, Kdop, KdopAxes, KdopError, KdopRay, MeshError,
    MeshHit, OrientedBox, OwnedPolygon, Plane, PlaneError, Polygon, PolygonError, PolyhedronError,
    PolyhedronHit, PolyhedronSpan, Ray, RayError, Slab, SlabError, Span, Spans, Sphere,
    SphereError, Step, Triangle, TriangleError, TriangleHit, TriangleMesh,
};

fn implements_format<T: defmt::Format + ?Sized>() {}

#[test]
fn every_public_type_is_format() {
    implements_format::<Ray>();
    implements_format::<RayError>();
    implements_format::<Interval>();
    implements_format::<Hit>();
    implements_format::<Span>();
    implements_format::<Spans<4>>();
    implements_format::<Full>();
    implements_format::<Bounds>();
    implements_format::<Budget>();
    implements_format::<Exhausted>();
    implements_format::<Libm>();
    implements_format::<Fast>();
    implements_format::<Sphere>();
    implements_format::<SphereError>();
    implements_format::<Plane>();
    implements_format::<PlaneError>();
    implements_format::<Triangle>();
    implements_format::<TriangleError>();
    implements_format::<TriangleHit>();
    implements_format::<TriangleMesh<'static>>();
    implements_format::<MeshError>();
    implements_format::<MeshHit>();
    implements_format::<Aabb>();
    implements_format::<AabbError>();
    implements_format::<Slab>();
    implements_format::<SlabError>();
    implements_format::<Kdop<7>>();
    implements_format::<KdopAxes<7>>();
    implements_format::<KdopRay<7>>();
    implements_format::<KdopError>();
    implements_format::<Polygon<'static>>();
    implements_format::<OwnedPolygon<8>>();
    implements_format::<PolygonError>();
    implements_format::<Instance<Sphere>>();
    implements_format::<OrientedBox>();
    implements_format::<InstanceError>();
    implements_format::<ConvexPolyhedron<8>>();
    implements_format::<PolyhedronHit>();
    implements_format::<PolyhedronSpan>();
    implements_format::<PolyhedronError>();
    implements_format::<Step<'static>>();
    implements_format::<Csg<'static, 4>>();
    implements_format::<Expr<'static, 4>>();
    implements_format::<CsgError>();
    implements_format::<CsgHit>();
}
