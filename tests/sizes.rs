//! The README's table of `size_of` is true: every public type's size is
//! listed there and matches.

use core::mem::size_of;
use rayhit::math::{Fast, Libm};
use rayhit::*;

fn sizes() -> Vec<(&'static str, usize)> {
    vec![
        ("Ray", size_of::<Ray>()),
        ("Interval", size_of::<Interval>()),
        ("Hit", size_of::<Hit>()),
        ("Span", size_of::<Span>()),
        ("Spans<1>", size_of::<Spans<1>>()),
        ("Spans<4>", size_of::<Spans<4>>()),
        ("Bounds", size_of::<Bounds>()),
        ("Budget", size_of::<Budget>()),
        ("Exhausted", size_of::<Exhausted>()),
        ("Full", size_of::<Full>()),
        ("Sphere", size_of::<Sphere>()),
        ("Plane", size_of::<Plane>()),
        ("RayError", size_of::<RayError>()),
        ("SphereError", size_of::<SphereError>()),
        ("PlaneError", size_of::<PlaneError>()),
        ("Triangle", size_of::<Triangle>()),
        ("TriangleHit", size_of::<TriangleHit>()),
        ("TriangleMesh", size_of::<TriangleMesh<'static>>()),
        ("MeshHit", size_of::<MeshHit>()),
        ("Aabb", size_of::<Aabb>()),
        ("Slab", size_of::<Slab>()),
        ("Kdop<7>", size_of::<Kdop<7>>()),
        ("KdopAxes<7>", size_of::<KdopAxes<7>>()),
        ("KdopRay<7>", size_of::<KdopRay<7>>()),
        ("TriangleError", size_of::<TriangleError>()),
        ("MeshError", size_of::<MeshError>()),
        ("AabbError", size_of::<AabbError>()),
        ("SlabError", size_of::<SlabError>()),
        ("KdopError", size_of::<KdopError>()),
        ("Polygon", size_of::<Polygon<'static>>()),
        ("OwnedPolygon<8>", size_of::<OwnedPolygon<8>>()),
        ("PolygonError", size_of::<PolygonError>()),
        ("Instance<Sphere>", size_of::<Instance<Sphere>>()),
        ("OrientedBox", size_of::<OrientedBox>()),
        ("InstanceError", size_of::<InstanceError>()),
        ("ConvexPolyhedron<8>", size_of::<ConvexPolyhedron<8>>()),
        ("PolyhedronHit", size_of::<PolyhedronHit>()),
        ("PolyhedronSpan", size_of::<PolyhedronSpan>()),
        ("PolyhedronError", size_of::<PolyhedronError>()),
        ("Step", size_of::<Step<'static>>()),
        ("Csg<16>", size_of::<Csg<'static, 16>>()),
        ("Expr<16>", size_of::<Expr<'static, 16>>()),
        ("CsgError", size_of::<CsgError>()),
        ("CsgHit", size_of::<CsgHit>()),
        ("Libm", size_of::<Libm>()),
        ("Fast", size_of::<Fast>()),
    ]
}

#[test]
fn readme_lists_every_size() {
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    let missing: Vec<String> = sizes()
        .into_iter()
        .map(|(name, size)| format!("| `{name}` | {size} |"))
        .filter(|row| !readme.contains(row))
        .collect();
    assert!(
        missing.is_empty(),
        "README.md lacks the rows\n{}",
        missing.join("\n")
    );
}
