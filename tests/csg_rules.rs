//! CSG by hand: the coincident-surface rule on exact cases, the
//! construction errors, capacity errors, and agreement of the three ways
//! of answering (single hit, spans, brute force) on random rays.
#![cfg(all(feature = "csg", feature = "box", feature = "sphere"))]

use rayhit::glam::Vec3;
use rayhit::{
    Aabb, Csg, CsgError, Expr, Full, Hit, Interval, Ray, Solid, Spans, Sphere, Step, Surface,
};

fn aabb(min: [f32; 3], max: [f32; 3]) -> Aabb {
    Aabb::new(Vec3::from(min), Vec3::from(max)).unwrap()
}

fn ray(o: [f32; 3], d: [f32; 3]) -> Ray {
    Ray::new(Vec3::from(o), Vec3::from(d)).unwrap()
}

/// The three answers of a program, which must be the same hit.
fn answers<const P: usize, const D: usize, const N: usize>(
    csg: &Csg<'_, P, D, N>,
    r: &Ray,
    range: Interval,
) -> Option<Hit> {
    let single = csg.closest_hit(r, range);
    let spans = csg.closest_hit_spans(r, range).unwrap();
    let brute = csg.closest_hit_brute(r, range).unwrap();
    assert_eq!(single, spans, "single hit and spans differ on {r:?}");
    assert_eq!(spans, brute, "pruning changed the answer on {r:?}");
    single
}

fn span_ts<const P: usize, const D: usize, const N: usize>(
    csg: &Csg<'_, P, D, N>,
    r: &Ray,
) -> Vec<(f32, f32)> {
    let mut spans = Spans::<8>::new();
    csg.spans(r, Interval::ALL, &mut spans).unwrap();
    spans.iter().map(|s| (s.enter.t, s.exit.t)).collect()
}

#[test]
fn a_box_minus_a_box_sharing_a_face_leaves_no_sliver() {
    // A = [0,1]³, B = [1,2]×[0,1]² share the face x = 1; along +x from
    // x = −1 the ray is in A on [1, 2] and in B on [2, 3].
    let a = aabb([0.0; 3], [1.0; 3]);
    let b = aabb([1.0, 0.0, 0.0], [2.0, 1.0, 1.0]);
    let r = ray([-1.0, 0.5, 0.5], [1.0, 0.0, 0.0]);
    let minus: Csg<'_, 3> = Expr::leaf(&a).difference(Expr::leaf(&b)).build().unwrap();
    assert_eq!(span_ts(&minus, &r), [(1.0, 2.0)]);
    let h = answers(&minus, &r, Interval::POSITIVE).unwrap();
    assert_eq!((h.t, h.entering, h.normal), (1.0, true, -Vec3::X));
    // The exit at x = 1 is A's own face (A's state changed with the
    // result's), so its normal is A's +x, not B's flipped −x... which is
    // also +x: check the hit's bound is A's by leaving from inside.
    let inside = ray([0.5, 0.5, 0.5], [1.0, 0.0, 0.0]);
    let h = answers(&minus, &inside, Interval::POSITIVE).unwrap();
    assert_eq!((h.t, h.entering, h.normal), (0.5, false, Vec3::X));

    // The union of the touching boxes is one span, the intersection none.
    let union: Csg<'_, 3> = Expr::leaf(&a).union(Expr::leaf(&b)).build().unwrap();
    assert_eq!(span_ts(&union, &r), [(1.0, 3.0)]);
    assert_eq!(
        answers(&union, &inside, Interval::POSITIVE).map(|h| h.t),
        Some(1.5)
    );
    let both: Csg<'_, 3> = Expr::leaf(&a).intersection(Expr::leaf(&b)).build().unwrap();
    assert_eq!(span_ts(&both, &r), []);
    assert_eq!(answers(&both, &r, Interval::POSITIVE), None);
}

#[test]
fn a_difference_flips_the_normals_of_what_it_subtracts() {
    // A = [0,2]³ minus B = [1,3]×[0,2]²: along +x the result is [1, 2]
    // (x from 0 to 1), its exit B's entry face turned inside out.
    let a = aabb([0.0; 3], [2.0; 3]);
    let b = aabb([1.0, 0.0, 0.0], [3.0, 2.0, 2.0]);
    let minus: Csg<'_, 3> = Expr::leaf(&a).difference(Expr::leaf(&b)).build().unwrap();
    let r = ray([-1.0, 1.0, 1.0], [1.0, 0.0, 0.0]);
    assert_eq!(span_ts(&minus, &r), [(1.0, 2.0)]);
    let inside = ray([0.5, 1.0, 1.0], [1.0, 0.0, 0.0]);
    let h = answers(&minus, &inside, Interval::POSITIVE).unwrap();
    // B enters at x = 1 with normal −x; the result leaves there, facing +x.
    assert_eq!((h.t, h.entering, h.normal), (0.5, false, Vec3::X));
    // From the far side, the ray enters the result through B's face.
    let back = ray([1.5, 1.0, 1.0], [-1.0, 0.0, 0.0]);
    let h = answers(&minus, &back, Interval::POSITIVE).unwrap();
    assert_eq!((h.t, h.entering, h.normal), (0.5, true, Vec3::X));
    // The leaf each boundary lies on: B (step 1) there, A (step 0) from
    // outside on A's side.
    assert_eq!(
        minus
            .closest_leaf_hit(&back, Interval::POSITIVE)
            .map(|h| h.leaf),
        Some(1)
    );
    let front = ray([-1.0, 1.0, 1.0], [1.0, 0.0, 0.0]);
    assert_eq!(
        minus
            .closest_leaf_hit(&front, Interval::POSITIVE)
            .map(|h| h.leaf),
        Some(0)
    );
}

#[test]
fn spheres_touching_at_a_point_meet_in_one_span_or_two() {
    // Unit spheres at x = ±1 touch at the origin. Along the x axis both
    // compute the crossing at x = 0 exactly, so the union is one span.
    let l = Sphere::new(Vec3::new(-1.0, 0.0, 0.0), 1.0).unwrap();
    let rt = Sphere::new(Vec3::new(1.0, 0.0, 0.0), 1.0).unwrap();
    let r = ray([-5.0, 0.0, 0.0], [1.0, 0.0, 0.0]);
    let union: Csg<'_, 3> = Expr::leaf(&l).union(Expr::leaf(&rt)).build().unwrap();
    assert_eq!(span_ts(&union, &r), [(3.0, 7.0)]);
    let both: Csg<'_, 3> = Expr::leaf(&l)
        .intersection(Expr::leaf(&rt))
        .build()
        .unwrap();
    assert_eq!(span_ts(&both, &r), []);
    assert_eq!(answers(&both, &r, Interval::POSITIVE), None);
    // From inside the left sphere: the first boundary is the far side.
    let inside = ray([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]);
    assert_eq!(
        answers(&union, &inside, Interval::POSITIVE).map(|h| (h.t, h.entering)),
        Some((3.0, false))
    );
    assert!(union.inside_after(&inside, 0.5) && union.inside_after(&inside, 1.0));
    assert!(!union.inside_after(&inside, 3.0));
}

#[test]
fn construction_errors() {
    let a = aabb([0.0; 3], [1.0; 3]);
    let leaf = Step::Leaf(&a);
    assert_eq!(Csg::<4>::new(&[]).err(), Some(CsgError::Empty));
    assert_eq!(
        Csg::<2>::new(&[leaf, leaf, Step::Union]).err(),
        Some(CsgError::TooManySteps { capacity: 2 })
    );
    assert_eq!(
        Csg::<4>::new(&[leaf, Step::Union]).err(),
        Some(CsgError::MissingOperand { step: 1 })
    );
    assert_eq!(
        Csg::<4>::new(&[leaf, leaf, leaf, Step::Union]).err(),
        Some(CsgError::Unfinished { results: 2 })
    );
    // a (b (c d ∪) ∪) ∪ holds four lists, then a merge's output: five.
    let right_chain = [
        leaf,
        leaf,
        leaf,
        leaf,
        Step::Union,
        Step::Union,
        Step::Union,
    ];
    assert_eq!(
        Csg::<8, 4>::new(&right_chain).err(),
        Some(CsgError::TooDeep {
            depth: 5,
            capacity: 4
        })
    );
    assert_eq!(Csg::<8, 5>::new(&right_chain).map(|c| c.depth()), Ok(5));
    // The left chain needs three whatever its length.
    let left_chain = [
        leaf,
        leaf,
        Step::Union,
        leaf,
        Step::Union,
        leaf,
        Step::Union,
    ];
    assert_eq!(Csg::<8, 3>::new(&left_chain).map(|c| c.depth()), Ok(3));
    // An expression that outgrows P is refused when built.
    let e = Expr::<4>::leaf(&a)
        .union(Expr::leaf(&a))
        .union(Expr::leaf(&a));
    assert_eq!(
        e.build::<4, 8>().err(),
        Some(CsgError::TooManySteps { capacity: 4 })
    );
}

#[test]
fn full_lists_are_errors_and_the_single_hit_evaluator_needs_none() {
    // Six disjoint boxes along x, unioned left to right: the fifth union's
    // operand holds five spans, the result six.
    let boxes: Vec<Aabb> = (0..6)
        .map(|k| aabb([2.0 * k as f32, 0.0, 0.0], [2.0 * k as f32 + 1.0, 1.0, 1.0]))
        .collect();
    let mut e = Expr::<16>::leaf(&boxes[0]);
    for b in &boxes[1..] {
        e = e.union(Expr::leaf(b));
    }
    let r = ray([-1.0, 0.5, 0.5], [1.0, 0.0, 0.0]);
    let mut out = Spans::<8>::new();
    // N = 4: an intermediate list of five overflows, whatever `out` holds.
    let small: Csg<'_, 16, 3, 4> = e.build().unwrap();
    assert_eq!(small.spans(&r, Interval::ALL, &mut out), Err(Full));
    assert_eq!(small.closest_hit_spans(&r, Interval::POSITIVE), Err(Full));
    assert_eq!(
        small.closest_hit(&r, Interval::POSITIVE).map(|h| h.t),
        Some(1.0)
    );
    // `any_hit` runs the span evaluator and, on `Full`, the single-hit one.
    assert!(small.any_hit(&r, Interval::POSITIVE));
    // N = 5: the intermediates fit, and the root writes to the caller's
    // list, which must hold six.
    let roomy: Csg<'_, 16, 3, 5> = e.build().unwrap();
    let mut five = Spans::<5>::new();
    assert_eq!(roomy.spans(&r, Interval::ALL, &mut five), Err(Full));
    assert_eq!(roomy.spans(&r, Interval::ALL, &mut out), Ok(()));
    assert_eq!(out.len(), 6);
    // `closest_hit_spans` gathers the root in a list of N: six is too many.
    assert_eq!(roomy.closest_hit_spans(&r, Interval::POSITIVE), Err(Full));
    // From inside the third box (t in [5, 6]) only four spans meet the
    // range: they fit, and the first boundary is that box's exit.
    let later = Interval::new(5.5, f32::INFINITY);
    assert_eq!(
        small.closest_hit_spans(&r, later).map(|h| h.map(|h| h.t)),
        Ok(Some(6.0))
    );

    // The union cut by a ball the ray misses (its bound the ray meets, so
    // nothing is pruned): the union's list overflows, and the fallback
    // answers no hit.
    let ball = Sphere::new(Vec3::new(5.0, 1.3, 1.3), 1.0).unwrap();
    let cut: Csg<'_, 16, 3, 4> = e.clone().intersection(Expr::leaf(&ball)).build().unwrap();
    assert_eq!(cut.closest_hit_spans(&r, Interval::POSITIVE), Err(Full));
    assert_eq!(cut.closest_hit(&r, Interval::POSITIVE), None);
    assert!(!cut.any_hit(&r, Interval::POSITIVE));
    // With room for the union's six spans, the span evaluator agrees.
    let wide: Csg<'_, 16, 3, 6> = e.intersection(Expr::leaf(&ball)).build().unwrap();
    assert_eq!(wide.closest_hit_spans(&r, Interval::POSITIVE), Ok(None));
    assert!(!wide.any_hit(&r, Interval::POSITIVE));
}

/// A box minus a ball, a lens and a three-level tree agree three ways on
/// random rays from every side, hits and misses.
#[test]
fn the_evaluators_agree_on_random_rays() {
    use rand::{RngExt, SeedableRng};
    let cube = aabb([-1.0; 3], [1.0; 3]);
    let ball = Sphere::new(Vec3::new(0.3, 0.2, 0.9), 0.7).unwrap();
    let s1 = Sphere::new(Vec3::new(-0.5, 0.0, 0.0), 1.0).unwrap();
    let s2 = Sphere::new(Vec3::new(0.5, 0.0, 0.0), 1.0).unwrap();
    let bar = aabb([-2.0, -0.2, -0.2], [2.0, 0.2, 0.2]);
    let bite: Csg<'_, 3> = Expr::leaf(&cube)
        .difference(Expr::leaf(&ball))
        .build()
        .unwrap();
    let lens: Csg<'_, 3> = Expr::leaf(&s1)
        .intersection(Expr::leaf(&s2))
        .build()
        .unwrap();
    let tree: Csg<'_, 9, 4, 8> = Expr::leaf(&cube)
        .difference(Expr::leaf(&ball))
        .union(Expr::leaf(&s1).intersection(Expr::leaf(&s2)))
        .difference(Expr::leaf(&bar))
        .build()
        .unwrap();
    let mut rng = rand_pcg::Pcg64::seed_from_u64(5);
    let mut hits = [0usize; 3];
    for _ in 0..20_000 {
        let o: [f32; 3] = core::array::from_fn(|_| rng.random_range(-4.0..4.0));
        let aim: [f32; 3] = core::array::from_fn(|_| rng.random_range(-1.5..1.5));
        let d = [aim[0] - o[0], aim[1] - o[1], aim[2] - o[2]];
        let Ok(r) = Ray::new(Vec3::from(o), Vec3::from(d)) else {
            continue;
        };
        let lo = rng.random_range(-1.0..3.0);
        let range = Interval::new(lo, lo + rng.random_range(0.1..8.0));
        let found = [
            answers(&bite, &r, range),
            answers(&lens, &r, range),
            answers(&tree, &r, range),
        ];
        for (k, hit) in found.into_iter().enumerate() {
            if let Some(h) = hit {
                hits[k] += 1;
                assert!(range.contains(h.t) && (h.normal.length() - 1.0).abs() < 1e-6);
            }
        }
    }
    assert!(hits.iter().all(|&h| h > 1000), "{hits:?}");
}

/// A program's spans meet the range, so a program nested in another says
/// "outside" where its pieces lie beyond the range (a fuzz finding: a − b
/// left the piece of a before b's start, and the outer single-hit walk read
/// the nested program as inside).
#[test]
fn regression_nested_program_spans_meet_the_range() {
    let a = Sphere::new(Vec3::ZERO, 10.0).unwrap();
    let b = Sphere::new(Vec3::new(2.0, 0.0, 0.0), 10.0).unwrap();
    let c = Sphere::new(Vec3::ZERO, 1.0).unwrap();
    let r = ray([0.0; 3], [1.0, 0.0, 0.0]);
    let inner: Csg<'_, 3> = Expr::leaf(&a).difference(Expr::leaf(&b)).build().unwrap();
    let mut spans = Spans::<4>::new();
    inner.spans(&r, Interval::POSITIVE, &mut spans).unwrap();
    assert!(spans.is_empty(), "{spans:?}");
    assert_eq!(span_ts(&inner, &r), [(-10.0, -8.0)]);
    let outer: Csg<'_, 3> = Expr::leaf(&inner).union(Expr::leaf(&c)).build().unwrap();
    let h = answers(&outer, &r, Interval::POSITIVE).unwrap();
    assert_eq!((h.t, h.entering), (1.0, false));
    assert!(!outer.inside_after(&r, 5.0) && outer.inside_after(&r, 0.5));
}
