//! `watertight.csv`: leaks and double hits on closed meshes (issue 4).
//!
//! Ten meshes (`rayhit_reference::watertight::meshes`: a cube of quads, an
//! icosphere, a long prism of slivers, a 64-sided pyramid and a star prism,
//! each near the origin and at coordinates around 10³), and rays aimed
//! exactly at f32 points of their shared edges and at their shared vertices
//! from every octant around them and from inside
//! (`rayhit_reference::watertight::aims`): 10⁶ in all, or
//! `RAYHIT_BENCH_WATERTIGHT_RAYS`. Each ray is followed through the whole
//! mesh: every face is queried on (0, ∞) and every hit counted. The
//! reference (`Classifier::expected`) gives the exact number of crossings,
//! or leaves the ray out (near the silhouette, or passing near another
//! edge); `leaks` are the counted rays with fewer hits, `double_hits` those
//! with more. `rays` is the number counted; the printed table also gives the
//! number left out (31% of the 10⁶, nearly all because their target is on
//! the silhouette: the rule and the figures are in the reference's module
//! docs).
//!
//! Variants, all on the same rays (`Ray::new(origin, target − origin)`):
//!
//! - `polygon`, `polygon_dominant_axis` (feature `polygon`): each face as a
//!   `Polygon` (quads, the pyramid's 64-gon base, the star's concave caps;
//!   triangles elsewhere), by `closest_hit` and by
//!   `closest_hit_dominant_axis`;
//! - `triangle`: the faces triangulated, each a `Triangle` by `closest_hit`
//!   (robust); the count is checked equal to `TriangleMesh::for_each_hit`'s
//!   on every ray (the same test through the mesh's shared ray setup);
//! - `moller_trumbore`: the same triangles by
//!   `Triangle::closest_hit_moller_trumbore`;
//! - `parry3d`: parry's `TriMesh` of the same vertices and triangles. Its
//!   ray cast stops at the first hit, so the count walks its BVH
//!   (`Bvh::leaves`, pruning nodes whose box the ray misses, as its ray cast
//!   prunes them) and casts the ray on every triangle reached
//!   (`Triangle::cast_local_ray`, the per-triangle test its `TriMesh` ray
//!   cast uses), counting hits with t > 0.
//!
//! `RAYHIT_BENCH_ONLY=watertight` makes the bench skip the report and write
//! only this table.

use super::to_parry;
use parry3d::query::RayCast;
use rayhit::glam::Vec3;
use rayhit::{Interval, Ray, Surface, Triangle, TriangleMesh};
use rayhit_reference::watertight::{aims, meshes, Classifier, Mesh, Tally};
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

#[cfg(feature = "polygon")]
use rayhit::Polygon;

/// The header issue 4 fixes.
const HEADER: &str = "mesh,variant,rays,leaks,double_hits";

/// Rays in all, over the ten meshes, unless `RAYHIT_BENCH_WATERTIGHT_RAYS`.
const RAYS: usize = 1_000_000;

const P: Interval = Interval::POSITIVE;

/// The variants, in the order of the rows.
const VARIANTS: &[&str] = &[
    #[cfg(feature = "polygon")]
    "polygon",
    #[cfg(feature = "polygon")]
    "polygon_dominant_axis",
    "triangle",
    "moller_trumbore",
    "parry3d",
];

/// One mesh's tallies, in [`VARIANTS`] order.
struct MeshRows {
    mesh: &'static str,
    tallies: Vec<Tally>,
}

/// Counts every variant's hits on `n` rays at `mesh`.
fn count(mesh: &Mesh, n: usize, seed: u64) -> MeshRows {
    let vertices: Vec<Vec3> = mesh.vertices.iter().map(|&v| Vec3::from(v)).collect();
    let triangle_mesh = TriangleMesh::new(&vertices, &mesh.triangles).expect("valid mesh");
    let triangles: Vec<Triangle> = (0..triangle_mesh.len())
        .map(|i| triangle_mesh.triangle(i).expect("in range"))
        .collect();
    let parry = parry3d::shape::TriMesh::new(
        vertices.iter().map(|&v| to_parry(v)).collect(),
        mesh.triangles.clone(),
    )
    .expect("parry accepts the mesh");
    #[cfg(feature = "polygon")]
    let faces: Vec<Vec<Vec3>> = mesh
        .faces
        .iter()
        .map(|f| f.iter().map(|&i| vertices[i as usize]).collect())
        .collect();
    #[cfg(feature = "polygon")]
    let polygons: Vec<Polygon> = faces
        .iter()
        .map(|f| Polygon::new(f).expect("planar face"))
        .collect();
    let classifier = Classifier::new(mesh);
    let mut tallies = vec![Tally::default(); VARIANTS.len()];
    for aim in aims(mesh, n, seed) {
        let ray = Ray::new(Vec3::from(aim.origin), Vec3::from(aim.direction()))
            .expect("origin and target differ");
        let expected =
            classifier.expected(&aim, ray.origin().to_array(), ray.direction().to_array());
        if expected.is_none() {
            for t in &mut tallies {
                t.add(None, 0);
            }
            continue;
        }
        let hits = |f: &dyn Fn(&Triangle) -> bool| triangles.iter().filter(|t| f(t)).count() as u32;
        let robust = hits(&|t| t.closest_hit(&ray, P).is_some());
        let through_mesh = triangle_mesh.for_each_hit(&ray, P, |_, _, _| {}) as u32;
        assert_eq!(
            robust, through_mesh,
            "{}: Triangle and TriangleMesh disagree on {aim:?}",
            mesh.name
        );
        let parry_ray = parry3d::query::Ray::new(to_parry(ray.origin()), to_parry(ray.direction()));
        let parry_hits = parry
            .bvh()
            .leaves(|node| node.cast_ray(&parry_ray, f32::MAX) < f32::MAX)
            .filter(|&i| {
                parry
                    .triangle(i)
                    .cast_local_ray(&parry_ray, f32::MAX, true)
                    .is_some_and(|t| t > 0.0)
            })
            .count() as u32;
        let mut counts: Vec<u32> = Vec::with_capacity(VARIANTS.len());
        #[cfg(feature = "polygon")]
        {
            let count = |f: &dyn Fn(&Polygon) -> bool| polygons.iter().filter(|p| f(p)).count();
            counts.push(count(&|p| p.closest_hit(&ray, P).is_some()) as u32);
            counts.push(count(&|p| p.closest_hit_dominant_axis(&ray, P).is_some()) as u32);
        }
        counts.extend([
            robust,
            hits(&|t| t.closest_hit_moller_trumbore(&ray, P).is_some()),
            parry_hits,
        ]);
        for (t, c) in tallies.iter_mut().zip(counts) {
            t.add(expected, c);
        }
    }
    MeshRows {
        mesh: mesh.name,
        tallies,
    }
}

/// Counts every mesh and variant, writes `dir/watertight.csv` and prints the
/// table.
pub(super) fn write(dir: &Path) {
    let total: usize = std::env::var("RAYHIT_BENCH_WATERTIGHT_RAYS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(RAYS);
    let meshes = meshes();
    let per_mesh = total.div_ceil(meshes.len());
    let start = Instant::now();
    let rows: Vec<MeshRows> = meshes
        .iter()
        .enumerate()
        .map(|(k, m)| {
            let t = Instant::now();
            let rows = count(m, per_mesh, 9000 + k as u64);
            eprintln!(
                "watertight: {} ({per_mesh} rays) in {:.1} s",
                m.name,
                t.elapsed().as_secs_f64()
            );
            rows
        })
        .collect();
    let mut csv = String::from(HEADER);
    csv.push('\n');
    let mut table = String::from(
        "| mesh | variant | rays | skipped | leaks | double_hits |\n|---|---|---|---|---|---|\n",
    );
    for r in &rows {
        for (variant, t) in VARIANTS.iter().zip(&r.tallies) {
            writeln!(
                csv,
                "{},{variant},{},{},{}",
                r.mesh, t.rays, t.leaks, t.double_hits
            )
            .unwrap();
            writeln!(
                table,
                "| {} | {variant} | {} | {} | {} | {} |",
                r.mesh, t.rays, t.skipped, t.leaks, t.double_hits
            )
            .unwrap();
        }
    }
    println!("{table}");
    println!(
        "watertight: {} rays aimed in {:.1} s",
        per_mesh * meshes.len(),
        start.elapsed().as_secs_f64()
    );
    std::fs::create_dir_all(dir).expect("create the output directory");
    std::fs::write(dir.join("watertight.csv"), csv).expect("write watertight.csv");
    println!("wrote {}", dir.join("watertight.csv").display());
}
