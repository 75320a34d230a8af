//! Watertightness on closed meshes (issue 4's bar: 0 leaks and 0 double
//! hits for the robust triangle and polygon), a smaller run of the report's
//! `watertight.csv` (`benches/tradeoff/watertight.rs`): the same ten meshes
//! and the same kind of rays, 2,000 per mesh instead of 10⁵, judged by the
//! same reference (`rayhit_reference::watertight`, whose module docs give the
//! meshes, the rays and the silhouette rule).
#![cfg(feature = "triangle")]

use rayhit::glam::Vec3;
use rayhit::{Interval, Ray, Surface, Triangle, TriangleMesh};
use rayhit_reference::watertight::{aims, meshes, Aim, Classifier, Mesh, Tally};

#[cfg(feature = "polygon")]
use rayhit::Polygon;

/// Rays per mesh: 2·10⁴ over the ten meshes.
const RAYS: usize = 2_000;

const P: Interval = Interval::POSITIVE;

/// The ray a user aims: `Ray::new(origin, target − origin)`.
fn ray_of(aim: &Aim) -> Ray {
    Ray::new(Vec3::from(aim.origin), Vec3::from(aim.direction())).unwrap()
}

fn vertices(mesh: &Mesh) -> Vec<Vec3> {
    mesh.vertices.iter().map(|&v| Vec3::from(v)).collect()
}

/// Every aimed ray at `mesh` with the reference's count (`None`: not
/// counted), seeded per mesh.
fn judged(mesh: &Mesh, seed: u64) -> Vec<(Aim, Ray, Option<u32>)> {
    let classifier = Classifier::new(mesh);
    aims(mesh, RAYS, seed)
        .into_iter()
        .map(|aim| {
            let ray = ray_of(&aim);
            let e = classifier.expected(&aim, ray.origin().to_array(), ray.direction().to_array());
            (aim, ray, e)
        })
        .collect()
}

/// The tally of the robust triangles `indices` over `mesh`'s vertices,
/// counting every hit; checks that `TriangleMesh::for_each_hit` counts the
/// same on every ray.
fn triangle_tally(mesh: &Mesh, indices: &[[u32; 3]], rays: &[(Aim, Ray, Option<u32>)]) -> Tally {
    let v = vertices(mesh);
    let triangle_mesh = TriangleMesh::new(&v, indices).unwrap();
    let triangles: Vec<Triangle> = (0..triangle_mesh.len())
        .map(|i| triangle_mesh.triangle(i).unwrap())
        .collect();
    let mut tally = Tally::default();
    for (aim, ray, expected) in rays {
        let hits = triangles
            .iter()
            .filter(|t| t.closest_hit(ray, P).is_some())
            .count() as u32;
        let through_mesh = triangle_mesh.for_each_hit(ray, P, |_, _, _| {}) as u32;
        assert_eq!(hits, through_mesh, "{}: {aim:?}", mesh.name);
        tally.add(*expected, hits);
    }
    tally
}

/// The bar for the triangle, near the origin and at 10³, with the reference
/// counting enough rays on every mesh. Möller–Trumbore's counts are printed
/// for comparison, not asserted (it is not watertight, but whether these
/// rays find that out is not a property of the test).
#[test]
fn robust_triangles_are_watertight_on_every_mesh() {
    for (k, mesh) in meshes().iter().enumerate() {
        let rays = judged(mesh, 100 + k as u64);
        let robust = triangle_tally(mesh, &mesh.triangles, &rays);
        let v = vertices(mesh);
        let mut mt = Tally::default();
        for (_, ray, expected) in &rays {
            let hits = mesh
                .triangles
                .iter()
                .filter(|t| {
                    let [a, b, c] = t.map(|i| v[i as usize]);
                    Triangle::new(a, b, c)
                        .unwrap()
                        .closest_hit_moller_trumbore(ray, P)
                        .is_some()
                })
                .count() as u32;
            mt.add(*expected, hits);
        }
        eprintln!(
            "{:>16}: robust {robust:?}; moller_trumbore {mt:?}",
            mesh.name
        );
        // At least a quarter of the rays is counted (the rest are near the
        // silhouette at their target, mostly the vertex rays): 500 rays.
        assert!(robust.rays >= RAYS / 4, "{}: {robust:?}", mesh.name);
        assert_eq!((robust.leaks, robust.double_hits), (0, 0), "{}", mesh.name);
    }
}

/// The bar for the polygon: each face one `Polygon` (quads, the 64-gon, the
/// star's concave caps).
#[cfg(feature = "polygon")]
#[test]
fn robust_polygons_are_watertight_on_every_mesh() {
    for (k, mesh) in meshes().iter().enumerate() {
        let rays = judged(mesh, 100 + k as u64);
        let v = vertices(mesh);
        let faces: Vec<Vec<Vec3>> = mesh
            .faces
            .iter()
            .map(|f| f.iter().map(|&i| v[i as usize]).collect())
            .collect();
        let polygons: Vec<Polygon> = faces.iter().map(|f| Polygon::new(f).unwrap()).collect();
        let (mut robust, mut dominant) = (Tally::default(), Tally::default());
        for (_, ray, expected) in &rays {
            let count = |f: &dyn Fn(&Polygon) -> bool| polygons.iter().filter(|p| f(p)).count();
            robust.add(
                *expected,
                count(&|p| p.closest_hit(ray, P).is_some()) as u32,
            );
            dominant.add(
                *expected,
                count(&|p| p.closest_hit_dominant_axis(ray, P).is_some()) as u32,
            );
        }
        eprintln!(
            "{:>16}: polygon {robust:?}; dominant_axis {dominant:?}",
            mesh.name
        );
        assert!(robust.rays >= RAYS / 4, "{}: {robust:?}", mesh.name);
        assert_eq!((robust.leaks, robust.double_hits), (0, 0), "{}", mesh.name);
    }
}

/// The reference's counts are the ones exact arithmetic gives a convex mesh:
/// 2 from outside, 1 from inside; and the star prism sees counts above 2
/// (rays through two of its points), so its rays test more than convexity.
#[test]
fn reference_counts_are_those_of_the_shapes() {
    for (k, mesh) in meshes().iter().enumerate() {
        let rays = judged(mesh, 100 + k as u64);
        let counted: Vec<(bool, u32)> = rays
            .iter()
            .filter_map(|(aim, _, e)| e.map(|e| (aim.inside, e)))
            .collect();
        if mesh.convex {
            for &(inside, e) in &counted {
                assert_eq!(e, if inside { 1 } else { 2 }, "{}", mesh.name);
            }
        } else {
            assert!(
                counted.iter().any(|&(inside, e)| !inside && e >= 4),
                "{}",
                mesh.name
            );
            assert!(
                counted.iter().any(|&(inside, e)| inside && e >= 3),
                "{}",
                mesh.name
            );
        }
        assert!(counted.iter().any(|&(inside, _)| inside), "{}", mesh.name);
    }
}

/// The harness can fail both ways: with one triangle removed (a hole), the
/// robust triangles leak on rays the intact mesh's reference counts; with
/// one triangle doubled, they hit twice.
#[test]
fn a_mesh_with_a_hole_leaks_and_a_doubled_face_double_hits() {
    for (k, mesh) in meshes().iter().enumerate() {
        let rays = judged(mesh, 100 + k as u64);
        let f = k % mesh.triangles.len();
        let holed = mesh.without_triangle(f);
        let tally = triangle_tally(mesh, &holed, &rays);
        assert!(tally.leaks > 0, "{}: {tally:?}", mesh.name);
        assert_eq!(tally.double_hits, 0, "{}: {tally:?}", mesh.name);
        let mut doubled = mesh.triangles.clone();
        doubled.push(mesh.triangles[f]);
        let tally = triangle_tally(mesh, &doubled, &rays);
        assert!(tally.double_hits > 0, "{}: {tally:?}", mesh.name);
        assert_eq!(tally.leaks, 0, "{}: {tally:?}", mesh.name);
    }
}
