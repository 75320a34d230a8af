//! The CSG rows: each test scene of `rayhit_reference::csg` (a box minus a
//! ball, a lens, a nut, a tree of 17 leaves, a box minus a box sharing a
//! face) at D/r = 1, 10², 10⁴, 10⁶, by the span evaluator (`spans`), the
//! single-hit evaluator (`single_hit`) and the span evaluator with no
//! pruning (`brute`: every leaf and operator evaluated), plus the deep
//! tree on rays that mostly miss (`csg_deep_miss`, aimed at a box ten
//! times the scene's), where the bounds pay.
//!
//! A row's rays all see one scene, so its solids and program are built
//! once, outside the timing, and the prepared cases are rays.

use super::{measure_row, ray_of, t_of, truths_of, Counted, Row, Variant, P};
use rayhit::glam::Vec3;
use rayhit::{Aabb, ConvexPolyhedron, Csg, Plane, Ray, Slab, Solid, Sphere, Step, Surface};
use rayhit_reference::csg::{csg_cases, csg_miss_cases, scene_index, scenes, CsgCase, Leaf, Scene};

/// Capacities for every scene: 33 steps for the deep tree, whose walk
/// holds 6 lists; spans are few (a ray crosses each leaf at most twice).
type Program = Csg<'static, 40, 8, 16>;

/// A leaf of a reference scene as the core's solid: a sphere, a box, a
/// half-space, a slab (two opposite planes) or a convex polyhedron.
fn solid(leaf: &Leaf) -> Box<dyn Solid> {
    match leaf {
        Leaf::Sphere { centre, radius } => {
            Box::new(Sphere::new(Vec3::from(*centre), *radius).expect("valid sphere"))
        }
        Leaf::Box { min, max } => {
            Box::new(Aabb::new(Vec3::from(*min), Vec3::from(*max)).expect("valid box"))
        }
        Leaf::Planes(planes) => match planes.as_slice() {
            [[a, b, c, d]] => Box::new(Plane::new(*a, *b, *c, *d).expect("valid plane")),
            // n·p + d₁ ≤ 0 and −n·p + d₂ ≤ 0: d₂ ≤ n·p ≤ −d₁.
            [[a, b, c, d1], [_, _, _, d2]] => {
                Box::new(Slab::new(Vec3::new(*a, *b, *c), *d2, -*d1).expect("valid slab"))
            }
            _ => Box::new(ConvexPolyhedron::<32>::from_planes(planes).expect("valid polyhedron")),
        },
    }
}

/// The scene's program over its leaves, leaked: a bench lives as long as
/// its rows.
fn program(scene: &Scene) -> &'static Program {
    let leaves: &'static [Box<dyn Solid>] = Box::leak(
        scene
            .leaves
            .iter()
            .map(solid)
            .collect::<Vec<_>>()
            .into_boxed_slice(),
    );
    let steps: Vec<Step<'static>> = scene
        .steps
        .iter()
        .map(|s| match s {
            rayhit_reference::csg::Step::Leaf(i) => Step::Leaf(leaves[*i].as_ref()),
            rayhit_reference::csg::Step::Union => Step::Union,
            rayhit_reference::csg::Step::Intersection => Step::Intersection,
            rayhit_reference::csg::Step::Difference => Step::Difference,
        })
        .collect();
    Box::leak(Box::new(Program::new(&steps).expect("valid program")))
}

/// A case ready for every variant.
struct CsgInput {
    csg: &'static Program,
    ray: Ray,
}

fn variants() -> Vec<Variant<CsgInput>> {
    vec![
        Variant {
            name: "spans",
            query: |s: &CsgInput| t_of(s.csg.closest_hit_spans(&s.ray, P).ok().flatten()),
        },
        Variant {
            name: "single_hit",
            query: |s: &CsgInput| t_of(s.csg.closest_hit(&s.ray, P)),
        },
        Variant {
            name: "brute",
            query: |s: &CsgInput| t_of(s.csg.closest_hit_brute(&s.ray, P).ok().flatten()),
        },
    ]
}

/// The rows of one scene under its report name, `n` rays a scale; `cases`
/// picks the distribution.
fn scene_rows(
    shape: &'static str,
    scene: &str,
    n: usize,
    seed: u64,
    cases: fn(usize, f64, usize, u64) -> Vec<CsgCase>,
    scale_list: &[f64],
) -> Vec<Row> {
    let index = scene_index(scene).expect("a reference scene");
    let csg = program(&scenes()[index]);
    let mut rows = Vec::new();
    for (k, &scale) in scale_list.iter().enumerate() {
        let cases = cases(index, scale, n, seed + k as u64);
        let truth = truths_of(shape, scale, &cases, seed + 100 + k as u64);
        let prepared: Vec<CsgInput> = cases
            .iter()
            .map(|c| CsgInput {
                csg,
                ray: ray_of(c.origin, c.direction),
            })
            .collect();
        rows.extend(measure_row(
            shape,
            scale,
            &prepared,
            &truth,
            &variants(),
            Counted::WellConditioned,
        ));
    }
    rows
}

/// The CSG rows, `n` rays a row.
pub fn rows(n: usize) -> Vec<Row> {
    const SCALES: [f64; 4] = [1.0, 1e2, 1e4, 1e6];
    let mut rows = Vec::new();
    for (k, (shape, scene)) in [
        ("csg_box_minus_sphere", "box_minus_sphere"),
        ("csg_lens", "lens"),
        ("csg_nut", "nut"),
        ("csg_deep", "deep"),
        ("csg_coincident", "box_minus_box_face"),
    ]
    .into_iter()
    .enumerate()
    {
        rows.extend(scene_rows(
            shape,
            scene,
            n,
            12_000 + 200 * k as u64,
            csg_cases,
            &SCALES,
        ));
    }
    rows.extend(scene_rows(
        "csg_deep_miss",
        "deep",
        n,
        13_000,
        csg_miss_cases,
        &[1.0, 1e2],
    ));
    rows
}
