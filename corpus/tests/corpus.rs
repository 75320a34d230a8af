//! The corpus has the properties the firmware's digests rely on: enough
//! queries of every kind, hits and misses in quantity, near and far, and a
//! digest that sees every bit of every answer. No digest value is written
//! down here: the host's digests are whatever this crate computes, and
//! `cargo xtask embedded` compares the firmware's with them.

use rayhit::glam::Vec3;
use rayhit::{Hit, Interval, Spans, Surface};
use rayhit_corpus::boxes;
use rayhit_corpus::csg;
use rayhit_corpus::kdop::{self, AXES};
use rayhit_corpus::mesh::{self, INDICES, MESHES};
use rayhit_corpus::oriented_box;
use rayhit_corpus::plane::{self, PlaneQuery};
use rayhit_corpus::polygon;
use rayhit_corpus::polyhedron;
use rayhit_corpus::sphere::{self, SphereQuery};
use rayhit_corpus::triangle;
use rayhit_corpus::{
    digests, visit, Answer, Crossings, Digest, Family, Summary, Visitor, MIN_QUERIES,
};

/// Every (family, variant) summary.
fn summaries() -> Vec<(&'static str, &'static str, Summary)> {
    let mut all = Vec::new();
    digests(|family, variant, summary| all.push((family, variant, summary)));
    all
}

#[test]
fn every_family_has_enough_queries_and_unique_variant_names() {
    struct Check(Vec<&'static str>);
    impl Visitor for Check {
        fn family<Q>(&mut self, family: &Family<Q>) {
            assert!(
                family.len >= MIN_QUERIES,
                "{}: {} queries",
                family.name,
                family.len
            );
            assert_eq!(family.queries().count(), family.len as usize);
            let mut names: Vec<_> = family.variants.iter().map(|v| v.name).collect();
            names.sort_unstable();
            names.dedup();
            assert_eq!(
                names.len(),
                family.variants.len(),
                "{}: duplicate variant",
                family.name
            );
            // A CSG program's closest hit is its single-hit evaluator's.
            for required in [closest_variant(family.name), "any_hit"] {
                assert!(
                    family.variant(required).is_some(),
                    "{}: no {required}",
                    family.name
                );
            }
            self.0.push(family.name);
        }
    }
    let mut check = Check(Vec::new());
    visit(&mut check);
    assert_eq!(
        check.0,
        [
            "sphere",
            "plane",
            "triangle",
            "box",
            "slab",
            "kdop",
            "mesh",
            "polygon",
            "polyhedron",
            "oriented_box",
            "csg"
        ]
    );
}

/// The name of a family's default closest-hit query.
fn closest_variant(family: &str) -> &'static str {
    if family == "csg" {
        "single_hit"
    } else {
        "robust"
    }
}

#[test]
fn every_variant_has_hits_and_misses_in_quantity() {
    for (family, variant, s) in summaries() {
        let misses = s.queries - s.hits;
        assert!(
            s.hits >= s.queries / 5 && misses >= s.queries / 5,
            "{family} {variant}: {} hits, {misses} misses of {}",
            s.hits,
            s.queries
        );
    }
}

#[test]
fn the_corpus_and_its_digests_are_reproducible() {
    assert_eq!(summaries(), summaries());
    for i in [0, 1, 7, 500, 1023] {
        assert_eq!(sphere::query(i), sphere::query(i));
        assert_eq!(plane::query(i), plane::query(i));
        assert_eq!(triangle::query(i), triangle::query(i));
        assert_eq!(boxes::query(i), boxes::query(i));
        assert_eq!(kdop::query(i), kdop::query(i));
        assert_eq!(mesh::query(i), mesh::query(i));
        assert_eq!(polygon::query(i), polygon::query(i));
        assert_eq!(polyhedron::query(i), polyhedron::query(i));
        assert_eq!(oriented_box::query(i), oriented_box::query(i));
        let (a, b) = (csg::query(i), csg::query(i));
        assert_eq!(
            (a.kind, a.scene, a.ray, a.range),
            (b.kind, b.scene, b.ray, b.range)
        );
    }
    // Different variants answer differently somewhere (the digest is not
    // blind to the answers), and the two textbook sphere forms, which are
    // the same arithmetic scaled by powers of two, answer identically.
    let all = summaries();
    let digest = |f: &str, v: &str| all.iter().find(|s| s.0 == f && s.1 == v).unwrap().2.digest;
    assert_ne!(digest("sphere", "naive"), digest("sphere", "robust"));
    assert_ne!(digest("plane", "naive"), digest("plane", "robust"));
    assert_eq!(digest("sphere", "naive"), digest("sphere", "early_reject"));
    // The k-DOP's per-ray values are the same computed in the query or in
    // the variant, so sharing them changes no bit.
    assert_eq!(digest("kdop", "robust"), digest("kdop", "shared"));
}

/// The digest of a sequence of answers.
fn digest_of(answers: &[Answer]) -> Digest {
    let mut d = Digest::EMPTY;
    for a in answers {
        d.answer(a);
    }
    d
}

#[test]
fn the_digest_changes_when_any_bit_of_any_answer_changes() {
    let query = sphere::FAMILY
        .queries()
        .find(|q| q.kind == "aimed")
        .unwrap();
    let robust = sphere::FAMILY.variant("robust").unwrap();
    let Answer::Closest(Some(hit)) = (robust.run)(&query) else {
        panic!("the first aimed query hits");
    };
    let base = [Answer::Closest(None), Answer::Closest(Some(hit))];
    let reference = digest_of(&base);

    // Every bit of t, the normal and the error bound, one at a time.
    let flip = |x: f32, bit: u32| f32::from_bits(x.to_bits() ^ (1 << bit));
    for bit in 0..32 {
        let variants: [Hit; 5] = [
            Hit {
                t: flip(hit.t, bit),
                ..hit
            },
            Hit {
                normal: Vec3::new(flip(hit.normal.x, bit), hit.normal.y, hit.normal.z),
                ..hit
            },
            Hit {
                normal: Vec3::new(hit.normal.x, flip(hit.normal.y, bit), hit.normal.z),
                ..hit
            },
            Hit {
                normal: Vec3::new(hit.normal.x, hit.normal.y, flip(hit.normal.z, bit)),
                ..hit
            },
            Hit {
                error: flip(hit.error, bit),
                ..hit
            },
        ];
        for changed in variants {
            let answers = [Answer::Closest(None), Answer::Closest(Some(changed))];
            assert_ne!(digest_of(&answers), reference, "bit {bit}: {changed:?}");
        }
    }
    // The entering flag, and +0 against −0.
    let other_side = Hit {
        entering: !hit.entering,
        ..hit
    };
    assert_ne!(
        digest_of(&[Answer::Closest(None), Answer::Closest(Some(other_side))]),
        reference
    );
    let zero = |t| Answer::Closest(Some(Hit { t, ..hit }));
    assert_ne!(digest_of(&[zero(0.0)]), digest_of(&[zero(-0.0)]));

    // Hit against miss, answer kinds against each other, and order.
    let tags = [
        Answer::Closest(None),
        Answer::Any(false),
        Answer::Any(true),
        Answer::Spans(Ok(Spans::new())),
        Answer::Spans(Err(rayhit::Full)),
        Answer::Barycentric(None),
        Answer::Interval(None),
        Answer::Interval(Some((0.0, 0.0))),
        Answer::Mesh(None),
        Answer::Crossings(Crossings::default()),
        Answer::SpanList(Ok(Spans::new())),
        Answer::SpanList(Err(rayhit::Full)),
    ];
    for (i, a) in tags.iter().enumerate() {
        for b in &tags[i + 1..] {
            assert_ne!(
                digest_of(std::slice::from_ref(a)),
                digest_of(std::slice::from_ref(b))
            );
        }
    }
    assert_ne!(
        digest_of(&[Answer::Closest(Some(hit)), Answer::Closest(None)]),
        reference
    );
}

#[test]
fn no_query_is_a_generator_fallback() {
    for q in sphere::FAMILY.queries() {
        let unit = q.sphere.centre() == Vec3::ZERO && q.sphere.radius() == 1.0;
        assert!(!unit, "{q:?}");
        assert_ne!(q.ray.direction(), Vec3::Z, "{q:?}");
    }
    for q in plane::FAMILY.queries() {
        let ground = q.plane.normal() == Vec3::Y && q.plane.offset() == 0.0;
        assert!(!ground, "{q:?}");
        assert_ne!(q.ray.direction(), Vec3::Z, "{q:?}");
    }
    for q in triangle::FAMILY.queries() {
        assert_ne!(
            q.triangle.vertices(),
            [Vec3::ZERO, Vec3::X, Vec3::Y],
            "{q:?}"
        );
        assert_ne!(q.ray.direction(), Vec3::Z, "{q:?}");
    }
    for q in rayhit_corpus::slab::FAMILY.queries() {
        let unit = q.slab.normal() == Vec3::Y && q.slab.upper().offset() == -1.0;
        assert!(!unit, "{q:?}");
        assert_ne!(q.ray.direction(), Vec3::Z, "{q:?}");
    }
    for q in boxes::FAMILY.queries() {
        assert_ne!(
            (q.aabb.min(), q.aabb.max()),
            (Vec3::splat(-1.0), Vec3::ONE),
            "{q:?}"
        );
        assert_ne!(q.ray.direction(), Vec3::Z, "{q:?}");
    }
    for q in kdop::FAMILY.queries() {
        assert_eq!(q.axes.normals(), &AXES, "{q:?}");
        assert_ne!(q.kdop, kdop::unit(), "{q:?}");
        assert_ne!(q.ray.direction(), Vec3::Z, "{q:?}");
    }
    for q in mesh::FAMILY.queries() {
        assert_eq!(q.mesh.len(), INDICES.len(), "{q:?}");
        assert_ne!(q.ray.direction(), Vec3::Z, "{q:?}");
    }
}

/// A Vec3 in f64, for the checks below (the corpus's glam has no DVec3
/// conversions without its `std` feature).
#[derive(Clone, Copy)]
struct D3([f64; 3]);

fn d3(v: Vec3) -> D3 {
    D3([v.x, v.y, v.z].map(f64::from))
}

impl D3 {
    fn sub(self, o: D3) -> D3 {
        D3([0, 1, 2].map(|i| self.0[i] - o.0[i]))
    }
    fn dot(self, o: D3) -> f64 {
        (0..3).map(|i| self.0[i] * o.0[i]).sum()
    }
    fn length(self) -> f64 {
        self.dot(self).sqrt()
    }
    fn cross(self, o: D3) -> D3 {
        let (a, b) = (self.0, o.0);
        D3([
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ])
    }
    fn max_abs(self) -> f64 {
        self.0.iter().fold(0.0, |m, x| x.abs().max(m))
    }
}

/// D/r: the distance from the ray's origin to the centre over the radius.
fn ratio(q: &SphereQuery) -> f64 {
    d3(q.ray.origin()).sub(d3(q.sphere.centre())).length() / f64::from(q.sphere.radius())
}

#[test]
fn sphere_queries_span_near_and_far_inside_and_grazing() {
    let queries: Vec<SphereQuery> = sphere::FAMILY.queries().collect();
    for kind in sphere::KINDS {
        let n = queries.iter().filter(|q| q.kind == kind).count();
        assert!(n >= 100, "{kind}: {n}");
    }
    let outside: Vec<f64> = queries.iter().map(ratio).filter(|&r| r > 1.0).collect();
    // Every decade of D/r from 1 to 10⁶.
    for decade in 0..6 {
        let (lo, hi) = (10f64.powi(decade), 10f64.powi(decade + 1));
        let n = outside.iter().filter(|&&r| (lo..hi).contains(&r)).count();
        assert!(n >= 20, "D/r in [{lo:e}, {hi:e}): {n}");
    }
    assert!(outside.iter().any(|&r| r >= 1e6));
    let inside = queries.iter().filter(|q| ratio(q) < 0.99).count();
    assert!(inside >= 100, "{inside} rays start inside");
    // Grazing: the line passes within 2⁻⁷ r of the silhouette, on both sides.
    let (mut graze_in, mut graze_out) = (0, 0);
    for q in queries.iter().filter(|q| q.kind == "grazing") {
        let f = d3(q.ray.origin()).sub(d3(q.sphere.centre()));
        let d = d3(q.ray.direction());
        let miss = f.cross(d).length() / d.length() / f64::from(q.sphere.radius());
        // The f32 direction itself is only good to about 2⁻²³ of D, which
        // at D/r = 2²¹ is a quarter of r: far away, grazing is a matter of
        // the ray's rounding (which is why these rays are there).
        let slack = 1.0 / 64.0 + 2f64.powi(-22) * f.length() / f64::from(q.sphere.radius());
        assert!((miss - 1.0).abs() < slack, "{miss}: {q:?}");
        if miss < 1.0 {
            graze_in += 1;
        } else {
            graze_out += 1;
        }
    }
    assert!(graze_in >= 30 && graze_out >= 30, "{graze_in} {graze_out}");
    // Ranges other than t > 0, including the whole line.
    assert!(
        queries
            .iter()
            .filter(|q| q.range != Interval::POSITIVE)
            .count()
            >= 100
    );
    assert!(queries.iter().any(|q| q.range == Interval::ALL));
}

#[test]
fn plane_queries_include_parallel_grazing_one_sided_and_on_plane() {
    let queries: Vec<PlaneQuery> = plane::FAMILY.queries().collect();
    for kind in plane::KINDS {
        let n = queries.iter().filter(|q| q.kind == kind).count();
        assert!(n >= 100, "{kind}: {n}");
    }
    // Exactly parallel: N·d = 0 in exact arithmetic (one non-zero component
    // of N, the direction's zero there), so no variant may report a hit.
    let parallel: Vec<&PlaneQuery> = queries.iter().filter(|q| q.kind == "parallel").collect();
    for q in &parallel {
        let exact = d3(q.plane.normal()).dot(d3(q.ray.direction()));
        assert_eq!(exact, 0.0, "{q:?}");
        assert!(q.plane.closest_hit(&q.ray, q.range).is_none(), "{q:?}");
    }
    // Their spans: the whole line from below or on the plane, else nothing.
    let spans = plane::FAMILY.variant("spans").unwrap();
    let whole = parallel.iter().filter(|q| (spans.run)(q).is_hit()).count();
    assert!(
        whole >= 20 && parallel.len() - whole >= 20,
        "{whole} of {}",
        parallel.len()
    );
    assert!(queries.iter().filter(|q| q.plane.is_one_sided()).count() >= 100);
    // Origins on the plane, to within a few ULP of their coordinates.
    let on = queries
        .iter()
        .filter(|q| {
            let o = d3(q.ray.origin());
            let height = d3(q.plane.normal()).dot(o) + f64::from(q.plane.offset());
            height.abs() <= 1e-5 * (1.0 + o.max_abs())
        })
        .count();
    assert!(on >= 100, "{on} origins on the plane");
    // Near and far: the origin's distance from the plane over 2⁻¹⁰ … 2³⁰.
    let heights: Vec<f64> = queries
        .iter()
        .map(|q| {
            let o = d3(q.ray.origin());
            (d3(q.plane.normal()).dot(o) + f64::from(q.plane.offset())).abs()
        })
        .collect();
    assert!(heights.iter().any(|&h| (1e-3..1e-1).contains(&h)));
    assert!(heights.iter().any(|&h| h > 1e8));
}

#[test]
fn the_default_queries_agree_with_each_other() {
    // any_hit says hit exactly when the robust closest hit exists, and the
    // spans' first crossing in range is that hit: the contract of Surface and
    // Solid, checked over the corpus.
    struct Agree;
    impl Visitor for Agree {
        fn family<Q>(&mut self, family: &Family<Q>) {
            let [robust, any] =
                [closest_variant(family.name), "any_hit"].map(|n| family.variant(n).unwrap());
            // Triangles are surfaces, not solids: no spans. A CSG program's
            // `spans` is its span evaluator's closest hit; its list is
            // `span_list`.
            let spans = if family.name == "csg" {
                family.variant("span_list")
            } else {
                family.variant("spans")
            };
            for (i, q) in family.queries().enumerate() {
                let answer = (robust.run)(&q);
                assert_eq!(
                    (any.run)(&q).is_hit(),
                    answer.is_hit(),
                    "{} {i}",
                    family.name
                );
                let closest = match answer {
                    Answer::Closest(hit) => hit,
                    Answer::Barycentric(hit) => hit.map(|(hit, _)| hit),
                    Answer::Mesh(hit) => hit.map(|(_, hit, _)| hit),
                    // A bounding volume's interval: nothing more to compare.
                    Answer::Interval(_) => continue,
                    other => panic!("robust answered {other:?}"),
                };
                let Some(spans) = spans else { continue };
                match (spans.run)(&q) {
                    Answer::Spans(Ok(list)) => {
                        if let Some(hit) = closest {
                            assert!(list.contains(hit.t), "{} {i}", family.name);
                        }
                    }
                    Answer::SpanList(Ok(list)) => {
                        if let Some(hit) = closest {
                            assert!(list.contains(hit.t), "{} {i}", family.name);
                        }
                    }
                    _ => panic!("{} {i}: spans did not fit", family.name),
                }
            }
        }
    }
    visit(&mut Agree);
}

#[test]
fn triangle_and_box_queries_cover_every_kind_and_tie() {
    for kind in triangle::KINDS {
        let n = triangle::FAMILY
            .queries()
            .filter(|q| q.kind == kind)
            .count();
        assert!(n >= 100, "{kind}: {n}");
    }
    for kind in boxes::KINDS {
        let n = boxes::FAMILY.queries().filter(|q| q.kind == kind).count();
        assert!(n >= 100, "{kind}: {n}");
    }
    // Exactly parallel triangles: the direction's z is ±0 and the triangle
    // lies in z = c, so no variant may report a hit.
    for q in triangle::FAMILY.queries().filter(|q| q.kind == "parallel") {
        assert_eq!(q.ray.direction().z, 0.0, "{q:?}");
        let [a, b, c] = q.triangle.vertices();
        assert!(a.z == b.z && b.z == c.z, "{q:?}");
        for v in triangle::FAMILY.variants {
            assert!(!(v.run)(&q).is_hit(), "{}: {q:?}", v.name);
        }
    }
    // Rays starting inside a box hit its exit, whatever their direction.
    let robust = boxes::FAMILY.variant("robust").unwrap();
    for q in boxes::FAMILY.queries().filter(|q| q.kind == "inside") {
        assert!((robust.run)(&q).is_hit(), "{q:?}");
    }
}

#[test]
fn kdop_queries_are_conservative_and_cover_every_kind() {
    let [robust, shared, any] =
        ["robust", "shared", "any_hit"].map(|n| kdop::FAMILY.variant(n).unwrap());
    for kind in kdop::KINDS {
        let n = kdop::FAMILY.queries().filter(|q| q.kind == kind).count();
        assert!(n >= 100, "{kind}: {n}");
    }
    for q in kdop::FAMILY.queries() {
        let answer = (robust.run)(&q);
        // The shared per-ray values give the very same interval.
        let (Answer::Interval(a), Answer::Interval(b)) = (&answer, (shared.run)(&q)) else {
            panic!("{q:?}: not an interval");
        };
        assert_eq!(
            a.map(|(t0, t1)| (t0.to_bits(), t1.to_bits())),
            b.map(|(t0, t1)| (t0.to_bits(), t1.to_bits())),
            "{q:?}"
        );
        assert_eq!((any.run)(&q).is_hit(), answer.is_hit(), "{q:?}");
        // Rays aimed at enclosed points, or starting at one, hit what the
        // k-DOP bounds: a conservative bound never rejects them.
        if matches!(q.kind, "aimed" | "inside" | "vertex" | "flat") {
            assert!(answer.is_hit(), "{q:?}");
        }
    }
    // Exactly parallel to a box axis: the origin's side of that slab decides
    // (outside by 4 half-sizes or more, or at an enclosed point's level).
    let (mut outside, mut level) = (0, 0);
    for q in kdop::FAMILY.queries().filter(|q| q.kind == "parallel") {
        let (o, d) = (q.ray.origin(), q.ray.direction());
        let j = (0..3).find(|&j| d[j] == 0.0).expect("a zero component");
        let out = o[j] < q.kdop.lo()[j] || o[j] > q.kdop.hi()[j];
        assert_eq!((robust.run)(&q).is_hit(), !out, "{q:?}");
        if out {
            outside += 1;
        } else {
            level += 1;
        }
    }
    assert!(outside >= 30 && level >= 30, "{outside} {level}");
    // The flat k-DOPs have a slab of (nearly) zero thickness on z: only the
    // enclosure's outward rounding, γ₅·|z| and a next_up/next_down on each
    // side, about 2·(5 + 2)·2⁻²⁴·|z| ≈ 8.3·10⁻⁷·|z| in all; 10⁻⁵ leaves a
    // factor of ten (and the 1 covers z near 0).
    for q in kdop::FAMILY.queries().filter(|q| q.kind == "flat") {
        let (lo, hi) = (q.kdop.lo()[2], q.kdop.hi()[2]);
        assert!(hi - lo <= 1e-5 * (1.0 + hi.abs()), "{q:?}");
    }
}

#[test]
fn the_meshes_are_closed_outward_octahedra() {
    for m in &MESHES {
        for [a, b, c] in INDICES {
            let [a, b, c] = [a, b, c].map(|k| d3(m.vertices[k as usize]));
            let normal = b.sub(a).cross(c.sub(a));
            let centroid = D3([0, 1, 2].map(|i| (a.0[i] + b.0[i] + c.0[i]) / 3.0));
            assert!(
                normal.dot(centroid.sub(d3(m.centre))) > 0.0,
                "a face faces inward"
            );
        }
        // Closed: every edge is shared by exactly two faces, in opposite
        // directions.
        for [a, b, c] in INDICES {
            for (p, q) in [(a, b), (b, c), (c, a)] {
                let twins = INDICES
                    .iter()
                    .filter(|f| (0..3).any(|k| f[k] == q && f[(k + 1) % 3] == p))
                    .count();
                assert_eq!(twins, 1, "edge {p}-{q}");
            }
        }
        let far = m
            .vertices
            .iter()
            .map(|v| d3(*v).sub(d3(m.centre)).length())
            .fold(0.0, f64::max);
        assert!((far / f64::from(m.radius) - 1.0).abs() < 0.05, "{far}");
    }
}

#[test]
fn mesh_queries_are_watertight_and_cover_every_kind() {
    let [robust, each] = ["robust", "for_each_hit"].map(|n| mesh::FAMILY.variant(n).unwrap());
    for kind in mesh::KINDS {
        let n = mesh::FAMILY.queries().filter(|q| q.kind == kind).count();
        assert!(n >= 100, "{kind}: {n}");
    }
    let (mut through_edges, mut from_inside) = (0, 0);
    for q in mesh::FAMILY.queries() {
        let Answer::Crossings(crossings) = (each.run)(&q) else {
            panic!("{q:?}: no crossings");
        };
        // The closest hit is the first crossing.
        let Answer::Mesh(closest) = (robust.run)(&q) else {
            panic!("{q:?}: no mesh answer");
        };
        let first = crossings
            .as_slice()
            .iter()
            .map(|c| c.1)
            .fold(f32::INFINITY, f32::min);
        assert_eq!(
            closest.map(|(_, hit, _)| hit.t),
            (crossings.count > 0).then_some(first),
            "{q:?}"
        );
        let count = crossings.count;
        match q.kind {
            // A line from outside a closed mesh crosses it an even number of
            // times, whatever edges or vertices it goes through (a ray that
            // only touches the silhouette crosses it none).
            "aimed" | "edge" | "vertex" | "general" => {
                assert!(count == 0 || count == 2, "{count} crossings: {q:?}");
                through_edges += u32::from(q.kind != "aimed" && count == 2);
            }
            // From inside, exactly once, through an edge or vertex too.
            "inside" | "edge_inside" => {
                assert_eq!(count, 1, "{q:?}");
                from_inside += 1;
            }
            _ => {}
        }
    }
    assert!(
        through_edges >= 100 && from_inside >= 200,
        "{through_edges} {from_inside}"
    );
}

#[test]
fn polyhedron_queries_cover_every_kind_and_hit_from_inside() {
    let robust = polyhedron::FAMILY.variant("robust").unwrap();
    for kind in polyhedron::KINDS {
        let n = polyhedron::FAMILY
            .queries()
            .filter(|q| q.kind == kind)
            .count();
        assert!(n >= 100, "{kind}: {n}");
    }
    for q in polyhedron::FAMILY.queries() {
        assert_ne!(q.polyhedron, polyhedron::unit(), "{q:?}");
        assert_eq!(q.polyhedron.len(), polyhedron::PLANES, "{q:?}");
        // (Parallel rays run along an axis on purpose.)
        if q.kind != "parallel" {
            assert_ne!(q.ray.direction(), Vec3::Z, "{q:?}");
        }
        // Aimed at a point near the centre, or starting there: a hit.
        if matches!(q.kind, "aimed" | "inside") {
            assert!((robust.run)(&q).is_hit(), "{q:?}");
        }
    }
}

#[test]
fn oriented_box_queries_cover_every_kind_and_hit_from_inside() {
    let robust = oriented_box::FAMILY.variant("robust").unwrap();
    for kind in oriented_box::KINDS {
        let n = oriented_box::FAMILY
            .queries()
            .filter(|q| q.kind == kind)
            .count();
        assert!(n >= 100, "{kind}: {n}");
    }
    let mut turned = 0;
    for q in oriented_box::FAMILY.queries() {
        assert_ne!(q.obox, oriented_box::unit(), "{q:?}");
        assert_ne!(q.ray.direction(), Vec3::Z, "{q:?}");
        // Aimed at a point of the box, or starting at one: a hit; passing
        // 2 r or more from the centre: a miss.
        let hit = (robust.run)(&q).is_hit();
        match q.kind {
            "aimed" | "inside" => assert!(hit, "{q:?}"),
            "beside" => assert!(!hit, "{q:?}"),
            _ => {}
        }
        // Most boxes are turned off the axes (M not diagonal).
        let m = q.obox.linear();
        turned += usize::from(m.x_axis.y != 0.0 || m.x_axis.z != 0.0 || m.y_axis.z != 0.0);
    }
    assert!(turned >= 800, "{turned}");
}

#[test]
fn polygon_queries_cover_every_kind_and_hit_inside() {
    let robust = polygon::FAMILY.variant("robust").unwrap();
    for kind in polygon::KINDS {
        let n = polygon::FAMILY.queries().filter(|q| q.kind == kind).count();
        assert!(n >= 100, "{kind}: {n}");
    }
    let (mut one_sided, mut aimed, mut aimed_hits) = (0, 0, 0);
    for q in polygon::FAMILY.queries() {
        assert_ne!(q.polygon, polygon::unit(), "{q:?}");
        assert_ne!(q.ray.direction(), Vec3::Z, "{q:?}");
        let culls = q.polygon.as_polygon().is_one_sided();
        let back = q.polygon.normal().dot(q.ray.direction()) > 0.0;
        if q.kind == "aimed" && !(culls && back) {
            aimed += 1;
            aimed_hits += usize::from((robust.run)(&q).is_hit());
        }
        one_sided += usize::from(culls);
    }
    // Aimed well inside and not culled: a hit, but for the odd far ray
    // nearly in the plane, whose f32 rounding (2⁻²⁴ of D) moves the
    // crossing by more than the margin (query 332: D/r = 2²¹, 1.3° off the
    // plane; the watertight triangles of its fan miss it too).
    assert!(aimed_hits * 100 >= aimed * 98, "{aimed_hits} of {aimed}");
    assert!((150..400).contains(&one_sided), "{one_sided}");
}

#[test]
fn csg_queries_cover_every_scene_and_kind_and_the_evaluators_agree() {
    for scene in &csg::SCENES {
        let program = csg::program(scene);
        assert_eq!(program.steps().len(), scene.steps.len(), "{}", scene.name);
        for step in scene.steps {
            if let rayhit::Step::Leaf(leaf) = step {
                assert!(leaf.bounds().min.is_finite(), "{}: {step:?}", scene.name);
            }
        }
    }
    let variant = |n: &str| csg::FAMILY.variant(n).unwrap();
    let [single, spans, brute, any, list] =
        ["single_hit", "spans", "brute", "any_hit", "span_list"].map(variant);
    let mut counts = std::collections::BTreeMap::new();
    let (mut longest, mut parallel_hits) = (0, 0);
    for (i, q) in csg::FAMILY.queries().enumerate() {
        *counts.entry((q.scene, q.kind)).or_insert(0) += 1;
        let Answer::Closest(hit) = (single.run)(&q) else {
            panic!("{i}: single_hit answered otherwise");
        };
        // No program overflows its lists: the span evaluators answer, and
        // answer the single-hit evaluator's hit, bit for bit.
        for v in [spans, brute] {
            match (v.run)(&q) {
                Answer::Closest(h) => assert_eq!(
                    h.map(|h| (
                        h.t.to_bits(),
                        h.normal.to_array().map(f32::to_bits),
                        h.entering
                    )),
                    hit.map(|h| (
                        h.t.to_bits(),
                        h.normal.to_array().map(f32::to_bits),
                        h.entering
                    )),
                    "{i} {}: {q:?}",
                    v.name
                ),
                other => panic!("{i} {}: {other:?}", v.name),
            }
        }
        assert_eq!((any.run)(&q).is_hit(), hit.is_some(), "{i}: {q:?}");
        let Answer::SpanList(Ok(l)) = (list.run)(&q) else {
            panic!("{i}: the span list did not fit: {q:?}");
        };
        longest = longest.max(l.len());
        // Aimed at a point inside, or starting at one: a hit.
        if matches!(q.kind, "aimed" | "inside") {
            assert!(hit.is_some(), "{i}: {q:?}");
        }
        if q.kind != "parallel" {
            assert_ne!(q.ray.direction(), Vec3::Z, "{q:?}");
        }
        parallel_hits += usize::from(q.kind == "parallel" && hit.is_some());
    }
    assert_eq!(
        counts.len(),
        csg::SCENES.len() * csg::KINDS.len(),
        "{counts:?}"
    );
    assert!(counts.values().all(|&n| n == 64), "{counts:?}");
    // Some rays meet the solid more than once; none fills the list.
    assert!(
        (2..rayhit_corpus::SPAN_LIST_CAPACITY).contains(&longest),
        "{longest}"
    );
    // Parallel rays at the faces' levels hit or miss: both, in quantity.
    assert!((64..240).contains(&parallel_hits), "{parallel_hits}");
}
