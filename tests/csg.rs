//! CSG programs against the f64 reference (`rayhit_reference::csg`): every
//! test scene at every scale (the closest t, the hit/miss answer, the three
//! evaluators bit for bit), inside/outside at sampled t, normals and hit
//! points, spans, the hard cases, and bounds.
//!
//! # Rays per distribution
//!
//! A CSG truth costs 33 reference queries, each classifying every midpoint
//! between the line's crossings against every leaf (in double-double): on
//! this machine (2 cores) 2 000 rays of `deep` take 2.3 s at D/r = 1, of
//! `nut` 1 s, of the others 0.05–0.4 s. The 10⁵ rays for each of
//! the 16 scenes at each of the 4 scales would take about 20 minutes, so by
//! default the five named kinds near the origin (`box_minus_sphere`, `lens`,
//! `nut`, `deep`, `box_minus_box_face`) get [`NAMED_RAYS`] per scale and
//! the rest [`OTHER_RAYS`]; `RAYHIT_CSG_RAYS=100000` runs the full
//! count for the five (about 5 minutes), `RAYHIT_CSG_OTHER_RAYS=100000`
//! for the rest (the bars are the same).
#![cfg(all(
    feature = "csg",
    feature = "sphere",
    feature = "box",
    feature = "plane",
    feature = "slab",
    feature = "polyhedron"
))]

mod common;

use common::{per_scale, point_f64, ray_of, show, unit_defect, Distribution, PerScale, SCALES};
use rayhit::glam::Vec3;
use rayhit::math::Libm;
use rayhit::shapes::sphere::MIN_RADIUS;
use rayhit::{
    normal_tolerance, Aabb, AabbError, ConvexPolyhedron, Csg, Hit, Interval, Plane, PlaneError,
    PolyhedronError, Ray, Slab, SlabError, Solid, Spans, Sphere, SphereError, Step, Surface,
};
use rayhit_reference::csg::{
    csg_cases, csg_miss_cases, inside_samples, scene_index, scenes, CsgCase, Leaf, Scene,
    Step as RefStep,
};
use rayhit_reference::measure::{samples, truth, truths, Truth};
use rayhit_reference::stats::Stats;
use rayhit_reference::ulp::ulp_error;
use rayhit_reference::{boxes, polyhedron, sphere};
use std::sync::OnceLock;

/// The nut's 24-sided prism has 26 planes.
type Poly = ConvexPolyhedron<32>;

/// Room for every scene: `deep` has 33 steps and needs 6 span lists; a ray
/// crosses at most a dozen spans of it.
type Program<'a> = Csg<'a, 40, 8, 16>;

/// Rays per scale of the five named kinds near the origin (see the module
/// documentation), unless `RAYHIT_CSG_RAYS` says otherwise.
const NAMED_RAYS: usize = 10_000;
/// Rays per scale of the other scenes.
const OTHER_RAYS: usize = 3_000;
/// The five named kinds (the coincident faces: `box_minus_box_face`).
const NAMED: [&str; 5] = [
    "box_minus_sphere",
    "lens",
    "nut",
    "deep",
    "box_minus_box_face",
];

/// Rays per scale for scene `scene`: `RAYHIT_CSG_RAYS` (the five named
/// kinds) and `RAYHIT_CSG_OTHER_RAYS` (the rest) override the defaults.
fn rays_for(scene: usize) -> usize {
    let env = |name: &str| std::env::var(name).ok().and_then(|v| v.parse().ok());
    if NAMED.contains(&scenes()[scene].name) {
        env("RAYHIT_CSG_RAYS").unwrap_or(NAMED_RAYS)
    } else {
        env("RAYHIT_CSG_OTHER_RAYS").unwrap_or(OTHER_RAYS)
    }
}

/// A reference leaf as the core's solid.
enum CoreLeaf {
    Sphere(Sphere),
    Box(Aabb),
    Plane(Plane),
    Slab(Slab),
    Poly(Box<Poly>),
}

impl CoreLeaf {
    fn solid(&self) -> &dyn Solid {
        match self {
            CoreLeaf::Sphere(s) => s,
            CoreLeaf::Box(b) => b,
            CoreLeaf::Plane(p) => p,
            CoreLeaf::Slab(s) => s,
            CoreLeaf::Poly(p) => p.as_ref(),
        }
    }
}

/// The core's solid for a reference leaf: a sphere, a box, one plane
/// (its half-space a·x + b·y + c·z + d ≤ 0), two opposite planes as a
/// slab (n·p ≤ −d₁ and −n·p + d₂ ≤ 0: lo = d₂, hi = −d₁, exact), four or
/// more as a convex polyhedron.
fn core_leaf(leaf: &Leaf) -> CoreLeaf {
    match leaf {
        Leaf::Sphere { centre, radius } => {
            CoreLeaf::Sphere(Sphere::new(Vec3::from(*centre), *radius).expect("valid sphere"))
        }
        Leaf::Box { min, max } => {
            CoreLeaf::Box(Aabb::new(Vec3::from(*min), Vec3::from(*max)).expect("valid box"))
        }
        Leaf::Planes(planes) => match planes.as_slice() {
            [[a, b, c, d]] => CoreLeaf::Plane(Plane::new(*a, *b, *c, *d).expect("valid plane")),
            [p, q] => {
                assert!(
                    p[0] == -q[0] && p[1] == -q[1] && p[2] == -q[2],
                    "two planes of a slab are opposite"
                );
                let n = Vec3::new(p[0], p[1], p[2]);
                CoreLeaf::Slab(Slab::new(n, q[3], -p[3]).expect("valid slab"))
            }
            planes => CoreLeaf::Poly(Box::new(
                Poly::from_planes(planes).expect("valid polyhedron"),
            )),
        },
    }
}

fn core_leaves(leaves: &[Leaf]) -> Vec<CoreLeaf> {
    leaves.iter().map(core_leaf).collect()
}

/// The core's program for a reference program, step for step.
fn program<'a>(leaves: &'a [CoreLeaf], steps: &[RefStep]) -> Program<'a> {
    let steps: Vec<Step<'a>> = steps
        .iter()
        .map(|s| match s {
            RefStep::Leaf(i) => Step::Leaf(leaves[*i].solid()),
            RefStep::Union => Step::Union,
            RefStep::Intersection => Step::Intersection,
            RefStep::Difference => Step::Difference,
        })
        .collect();
    Csg::new(&steps).expect("a valid program")
}

fn case_ray(c: &CsgCase) -> Ray {
    ray_of(c.origin, c.direction)
}

/// The distribution of scene `scene` at `scale`, cached per binary.
fn distribution(scene: usize, scale: f64) -> &'static Distribution<CsgCase> {
    static CACHE: [PerScale<CsgCase>; 16] = [const { [const { OnceLock::new() }; 4] }; 16];
    per_scale(&CACHE[scene], scale, |scale, k| {
        let seed = 9000 + 16 * k + scene as u64;
        let cases = csg_cases(scene, scale, rays_for(scene), seed);
        let truth = truths(&cases, seed + 100_000);
        (cases, truth)
    })
}

/// The three answers of a program; `Err` with all three if they differ.
type Three = (Option<Hit>, Option<Hit>, Option<Hit>);

fn three(csg: &Program<'_>, ray: &Ray, range: Interval) -> Result<Option<Hit>, Three> {
    let single = csg.closest_hit(ray, range);
    let spans = csg
        .closest_hit_spans(ray, range)
        .expect("room for the spans");
    let brute = csg
        .closest_hit_brute(ray, range)
        .expect("room for the spans");
    if single == spans && spans == brute {
        Ok(single)
    } else {
        Err((single, spans, brute))
    }
}

/// `f` over `items` on two threads (the reference's inside samples are
/// single-threaded and cost 33 queries each).
fn par_map<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let chunk = items.len().div_ceil(threads).max(1);
    std::thread::scope(|s| {
        let parts: Vec<_> = items
            .chunks(chunk)
            .map(|part| s.spawn(|| part.iter().map(&f).collect::<Vec<R>>()))
            .collect();
        parts
            .into_iter()
            .flat_map(|p| p.join().expect("worker panicked"))
            .collect()
    })
}

// ----------------------------------------------------------------------
// 1. The closest t and the hit/miss answer, per scene and scale.
// ----------------------------------------------------------------------

#[test]
fn every_scene_meets_the_bars_at_every_scale_and_the_evaluators_agree() {
    let mut failures = Vec::new();
    let mut disagreements = Vec::new();
    for (i, scene) in scenes().iter().enumerate() {
        let leaves = core_leaves(&scene.leaves);
        let csg = program(&leaves, &scene.steps);
        for scale in SCALES {
            let (cases, truth) = distribution(i, scale);
            let t32: Vec<Option<f32>> = cases
                .iter()
                .map(|c| {
                    debug_assert_eq!(c.leaves, scene.leaves);
                    match three(&csg, &case_ray(c), Interval::POSITIVE) {
                        Ok(h) => h.map(|h| h.t),
                        Err(all) => {
                            disagreements.push(format!("{}: {c:?}: {all:?}", scene.name));
                            all.0.map(|h| h.t)
                        }
                    }
                })
                .collect();
            let s = Stats::from_samples(&samples(truth, &t32));
            show(scene.name, scale, &s);
            let wrong_bar = if scale >= 1e6 { 1e-4 } else { 1e-5 };
            if s.p99_ulp > 4.0 || s.wrong_class_rate > wrong_bar {
                failures.push(format!(
                    "{} at {scale}: p99 {} wrong {}",
                    scene.name, s.p99_ulp, s.wrong_class_rate
                ));
                // The same rays against the reference on the ray's own
                // line (the f32 origin and the unit direction `Ray::new`
                // rounded): what is left is the evaluator's own error.
                let own: Vec<Truth> = cases
                    .iter()
                    .zip(truth)
                    .map(|(c, t)| {
                        let r = case_ray(c);
                        let (o, d) = (r.origin().to_array(), r.direction().to_array());
                        Truth {
                            hit: c.solid().closest(o, d, 0.0, f64::INFINITY),
                            ill_conditioned: t.ill_conditioned,
                        }
                    })
                    .collect();
                show(
                    &format!("{} own line", scene.name),
                    scale,
                    &Stats::from_samples(&samples(&own, &t32)),
                );
                // The worst well-conditioned rays, for a repro.
                for (c, (t, h)) in cases.iter().zip(truth.iter().zip(&t32)).take(200_000) {
                    if t.ill_conditioned {
                        continue;
                    }
                    let bad = match (t.hit, h) {
                        (Some(r), Some(h)) => ulp_error(*h, r.t) > 16.0,
                        (None, None) => false,
                        _ => true,
                    };
                    if bad && failures.len() < 40 {
                        failures.push(format!("  {c:?}: core {h:?} reference {:?}", t.hit));
                    }
                }
            }
        }
    }
    for d in disagreements.iter().take(20) {
        eprintln!("evaluators differ: {d}");
    }
    for f in &failures {
        eprintln!("{f}");
    }
    assert!(
        disagreements.is_empty(),
        "{} rays where the evaluators differ",
        disagreements.len()
    );
    assert!(failures.is_empty(), "bars failed: {}", failures[0]);
}

// ----------------------------------------------------------------------
// 2. Inside/outside at sampled t.
// ----------------------------------------------------------------------

/// Cases per scene and scale whose inside samples are checked (each sample
/// costs 33 reference classifications).
const INSIDE_CASES: usize = 250;
/// Uniform samples per case, besides the midpoints between crossings.
const INSIDE_UNIFORM: usize = 6;

#[test]
fn inside_after_agrees_with_the_reference_at_sampled_t() {
    let mut total = 0usize;
    let mut wrong = Vec::new();
    let mut ill = 0usize;
    for (i, scene) in scenes().iter().enumerate() {
        let leaves = core_leaves(&scene.leaves);
        let csg = program(&leaves, &scene.steps);
        for scale in SCALES {
            let cases = csg_cases(i, scale, INSIDE_CASES, 5000 + i as u64);
            let per_case = par_map(&cases, |c| inside_samples(c, INSIDE_UNIFORM, 77));
            let (mut n, mut bad, mut fragile) = (0, 0, 0);
            for (c, samples) in cases.iter().zip(&per_case) {
                let ray = case_ray(c);
                for s in samples {
                    n += 1;
                    if s.ill_conditioned {
                        fragile += 1;
                        continue;
                    }
                    let t = s.t as f32;
                    assert_eq!(f64::from(t), s.t, "samples are f32 values");
                    if csg.inside_after(&ray, t) != s.inside {
                        bad += 1;
                        wrong.push(format!(
                            "{} t = {t}: reference {} {c:?}",
                            scene.name, s.inside
                        ));
                    }
                }
            }
            eprintln!(
                "{:>28} scale {scale:>8.0e}: samples {n} wrong {:.2e} ill {:.3}",
                scene.name,
                bad as f64 / n.max(1) as f64,
                fragile as f64 / n.max(1) as f64
            );
            total += n;
            ill += fragile;
        }
    }
    for w in wrong.iter().take(10) {
        eprintln!("inside differs: {w}");
    }
    eprintln!(
        "inside samples: {total}, ill-conditioned {ill}, wrong {}",
        wrong.len()
    );
    assert!(
        (wrong.len() as f64) <= 1e-5 * total as f64,
        "{} of {total} inside samples wrong",
        wrong.len()
    );
}

// ----------------------------------------------------------------------
// 3. Normals, entering, and hit points on a leaf's surface.
// ----------------------------------------------------------------------

/// The distance from `p` to leaf `l`'s surface (a plane leaf: to the
/// nearest of its planes).
fn leaf_surface_distance(l: &Leaf, p: [f64; 3]) -> f64 {
    match l {
        Leaf::Sphere { centre, radius } => sphere::distance_to_surface(p, *centre, *radius),
        Leaf::Box { min, max } => boxes::distance_to_surface(p, *min, *max),
        Leaf::Planes(planes) => planes
            .iter()
            .map(|q| polyhedron::signed_distance(p, q).abs())
            .fold(f64::INFINITY, f64::min),
    }
}

/// The smallest sphere radius of a scene (∞ without spheres): a sphere's
/// normal (p − c)/r moves by |Δp|/r when its point moves by Δp.
fn smallest_radius(scene: &Scene) -> f64 {
    scene
        .leaves
        .iter()
        .filter_map(|l| match l {
            Leaf::Sphere { radius, .. } => Some(f64::from(*radius)),
            _ => None,
        })
        .fold(f64::INFINITY, f64::min)
}

/// Rays per scene and scale for the normal and span checks.
const CHECKED: usize = 4_000;

/// Every hit: a unit normal (within `normal_tolerance`), and `ray.at(t)`
/// within `hit.error` of some leaf's surface. On well-conditioned rays
/// `entering` is the reference's, and the normal is the reference's
/// within (|p₃₂ − p_ref| + error)/r_min + 16ε: the chosen leaf is the same
/// (the crossings are far apart), a sphere's normal moves by |Δp|/r with its
/// point, and a plane's is exact up to its normalisation. At an edge (a
/// box's, the nut's) t is well-conditioned but the face is not: another
/// face's normal is allowed on 10⁻³ of the rays (each printed); a normal
/// that is the reference's on the ray's own line (the f32 origin and the
/// unit direction `Ray::new` rounded, which at D/r = 10⁶ moves the line by
/// a tenth of the scene) counts as agreeing (counted apart).
#[test]
fn normals_entering_and_hit_points_are_the_references() {
    let tol = f64::from(normal_tolerance::<Libm>());
    let (mut compared, mut worst, mut edges, mut own_line) = (0usize, 0f64, 0usize, 0usize);
    for (i, scene) in scenes().iter().enumerate() {
        let leaves = core_leaves(&scene.leaves);
        let csg = program(&leaves, &scene.steps);
        let r_min = smallest_radius(scene);
        for scale in SCALES {
            let (cases, truth) = distribution(i, scale);
            for (c, t) in cases.iter().zip(truth).take(CHECKED) {
                let ray = case_ray(c);
                let Some(h) = csg.closest_hit(&ray, Interval::POSITIVE) else {
                    continue;
                };
                assert!(h.t > 0.0 && h.t.is_finite() && h.error.is_finite(), "{c:?}");
                assert!(unit_defect(h.normal) <= tol, "{h:?} {c:?}");
                let p = point_f64(&ray, &h);
                let d = scene
                    .leaves
                    .iter()
                    .map(|l| leaf_surface_distance(l, p))
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    d <= f64::from(h.error),
                    "{} at {scale}: {d} from every leaf, bound {}: {c:?}",
                    scene.name,
                    h.error
                );
                let (Some(want), false) = (t.hit, t.ill_conditioned) else {
                    continue;
                };
                compared += 1;
                assert_eq!(h.entering, want.entering, "{} {c:?}", scene.name);
                let d = ray.direction();
                let o = ray.origin();
                let p_ref = [0, 1, 2].map(|k| f64::from(o[k]) + want.t * f64::from(d[k]));
                let moved = (0..3)
                    .map(|k| (p[k] - p_ref[k]).powi(2))
                    .sum::<f64>()
                    .sqrt();
                let n = h.normal;
                let dn = (0..3)
                    .map(|k| (f64::from(n[k]) - want.normal[k]).powi(2))
                    .sum::<f64>()
                    .sqrt();
                let allowed = (moved + f64::from(h.error)) / r_min + 16.0 * f64::from(f32::EPSILON);
                // The normal on the ray's own line (the f32 origin and unit
                // direction), where rounding the direction moved the line
                // across an edge.
                let own_agrees = || {
                    let own = c
                        .solid()
                        .closest(o.to_array(), d.to_array(), 0.0, f64::INFINITY);
                    own.is_some_and(|w| {
                        let q = [0, 1, 2].map(|k| f64::from(o[k]) + w.t * f64::from(d[k]));
                        let moved = (0..3).map(|k| (p[k] - q[k]).powi(2)).sum::<f64>().sqrt();
                        let dn = (0..3)
                            .map(|k| (f64::from(n[k]) - w.normal[k]).powi(2))
                            .sum::<f64>()
                            .sqrt();
                        dn <= (moved + f64::from(h.error)) / r_min + 16.0 * f64::from(f32::EPSILON)
                    })
                };
                if dn > allowed && own_agrees() {
                    own_line += 1;
                } else if dn > allowed {
                    // Another leaf or face through the same point (an edge,
                    // where t is well-conditioned but the face is not).
                    edges += 1;
                    eprintln!(
                        "{} at {scale}: normal {n:?} vs {:?} (|Δn| {dn:.3e}, allowed {allowed:.3e}): {c:?}",
                        scene.name, want.normal
                    );
                } else {
                    worst = worst.max(dn / allowed);
                }
            }
        }
    }
    eprintln!(
        "normals: {compared} compared, {own_line} the reference's on the ray's own line only, {edges} another face's (at edges), worst |Δn| / allowed of the rest {worst:.3}"
    );
    assert!(compared > 10_000);
    assert!(
        (edges as f64) <= 1e-3 * compared as f64,
        "{edges} of {compared} normals of another face"
    );
}

/// Whether the program evaluates `ray` from a moved origin: its origin is
/// more than four sizes of the bounds from their centre along the ray.
fn from_afar(csg: &Program<'_>, ray: &Ray) -> bool {
    let b = csg.bounds();
    let c = (b.min + b.max) * 0.5;
    let size = (b.max - b.min).abs().max_element();
    ((c - ray.origin()).dot(ray.direction())).abs() > 4.0 * size
}

// ----------------------------------------------------------------------
// 4. Spans.
// ----------------------------------------------------------------------

/// Spans over the whole line: sorted, disjoint, no zero-length span, the
/// right flags; the first end in (0, ∞) of the spans over (0, ∞) is the
/// closest hit; on well-conditioned rays the ends are the reference's
/// boundaries (their number and flags; t's p99 ≤ 4 ULP). The conditioning
/// test is of the closest hit only, so a later boundary may still be
/// fragile: a different count is allowed on 10⁻³ of the rays (each printed),
/// and a count that is the reference's on the ray's own line (its f32 unit
/// direction) is not a difference (counted apart).
///
/// A ray from afar is evaluated from an origin moved near the program
/// (`Frame` in src/csg.rs): a sliver or a gap thinner than one ULP of the
/// world t then has distinct local ends that round to one world t. Only
/// there may a span have zero length, or two spans touch (counted).
#[test]
fn spans_are_sorted_disjoint_and_the_references_boundaries() {
    let mut errors = Vec::new();
    let (mut compared, mut miscounted, mut collapsed, mut own_line) = (0, 0, 0, 0usize);
    for (i, scene) in scenes().iter().enumerate() {
        let leaves = core_leaves(&scene.leaves);
        let csg = program(&leaves, &scene.steps);
        for scale in SCALES {
            let (cases, truth) = distribution(i, scale);
            for (c, t) in cases.iter().zip(truth).take(CHECKED) {
                let ray = case_ray(c);
                let mut all = Spans::<16>::new();
                csg.spans(&ray, Interval::ALL, &mut all).expect("room");
                let far = from_afar(&csg, &ray);
                for s in all.iter() {
                    assert!(s.enter.entering && !s.exit.entering, "{c:?}");
                    assert!(s.enter.t <= s.exit.t, "inverted span {s:?} on {c:?}");
                    if s.enter.t == s.exit.t {
                        assert!(far, "zero-length span {s:?} on {c:?}");
                        collapsed += 1;
                    }
                }
                for w in all.windows(2) {
                    assert!(w[0].exit.t <= w[1].enter.t, "spans overlap {w:?} {c:?}");
                    if w[0].exit.t == w[1].enter.t {
                        assert!(far, "spans touch {w:?} {c:?}");
                        collapsed += 1;
                    }
                }
                let mut ahead = Spans::<16>::new();
                csg.spans(&ray, Interval::POSITIVE, &mut ahead)
                    .expect("room");
                assert_eq!(
                    ahead.first_hit(Interval::POSITIVE),
                    csg.closest_hit(&ray, Interval::POSITIVE),
                    "{c:?}"
                );
                if t.ill_conditioned {
                    continue;
                }
                let want = c.solid().boundaries(c.origin, c.direction);
                let got: Vec<Hit> = all.iter().flat_map(|s| [s.enter, s.exit]).collect();
                compared += 1;
                if got.len() != want.len() {
                    // On the ray's own line (its f32 unit direction)?
                    let (o, d) = (ray.origin().to_array(), ray.direction().to_array());
                    let own = c.solid().boundaries(o, d);
                    if own.len() == got.len() {
                        own_line += 1;
                        continue;
                    }
                    miscounted += 1;
                    eprintln!(
                        "{} at {scale}: {} span ends, reference {}: {c:?}",
                        scene.name,
                        got.len(),
                        want.len()
                    );
                    continue;
                }
                for (g, w) in got.iter().zip(&want) {
                    assert_eq!(g.entering, w.entering, "{c:?}");
                    errors.push(ulp_error(g.t, w.t));
                }
            }
        }
    }
    errors.sort_by(f64::total_cmp);
    let p99 = errors[(errors.len() as f64 * 0.99).ceil() as usize - 1];
    eprintln!(
        "span ends: {} compared on {compared} rays, p99 {p99:.2} ULP, max {:.2}, {own_line} counted as on the ray's own line, {miscounted} rays miscounted, {collapsed} spans or gaps thinner than a ULP of world t",
        errors.len(),
        errors.last().copied().unwrap_or(0.0)
    );
    assert!(p99 <= 4.0, "span ends p99 {p99}");
    assert!(
        (miscounted as f64) <= 1e-3 * compared as f64,
        "{miscounted} of {compared} rays with other span counts"
    );
}

// ----------------------------------------------------------------------
// 5. Hard cases.
// ----------------------------------------------------------------------

/// The centre the reference builds the near scenes about (dyadic).
const NEAR: [f64; 3] = [0.75, -1.5, 2.25];
/// The centre of the `far_*` scenes.
const FAR: [f64; 3] = [1000.5, -750.25, 625.75];

/// The point `centre + offset` in f32, `centre` the one the named scene is
/// built about (exact for dyadic offsets).
fn at(name: &str, offset: [f64; 3]) -> [f32; 3] {
    let c = if name.starts_with("far_") { FAR } else { NEAR };
    [0, 1, 2].map(|k| (c[k] + offset[k]) as f32)
}

/// One hand-made ray on a scene of `scenes()`: the evaluators agree; if the
/// reference calls it well-conditioned, the hit/miss answer, t within 4 ULP
/// and `entering` are the reference's. Returns whether it was compared.
fn check_hard(name: &str, origin: [f32; 3], direction: [f32; 3]) -> bool {
    let i = scene_index(name).unwrap();
    let scene = &scenes()[i];
    let leaves = core_leaves(&scene.leaves);
    let csg = program(&leaves, &scene.steps);
    let case = CsgCase {
        scene: i,
        origin,
        direction,
        leaves: scene.leaves.clone(),
    };
    let ray = case_ray(&case);
    let got = three(&csg, &ray, Interval::POSITIVE)
        .unwrap_or_else(|all| panic!("evaluators differ on {case:?}: {all:?}"));
    for range in [Interval::ALL, Interval::new(0.5, 3.0)] {
        three(&csg, &ray, range)
            .unwrap_or_else(|all| panic!("evaluators differ in {range:?} on {case:?}: {all:?}"));
    }
    let Truth {
        hit: want,
        ill_conditioned,
    } = truth(&case, 1);
    if ill_conditioned {
        return false;
    }
    match (got, want) {
        (None, None) => {}
        (Some(g), Some(w)) => {
            assert!(ulp_error(g.t, w.t) <= 4.0, "{g:?} vs {w:?} on {case:?}");
            assert_eq!(g.entering, w.entering, "{case:?}");
        }
        _ => panic!("{name}: core {got:?}, reference {want:?} on {case:?}"),
    }
    true
}

/// Directions along the axes and the diagonals.
fn directions() -> Vec<[f32; 3]> {
    let mut v = Vec::new();
    for x in [-1.0f32, 0.0, 1.0] {
        for y in [-1.0f32, 0.0, 1.0] {
            for z in [-1.0f32, 0.0, 1.0] {
                if (x, y, z) != (0.0, 0.0, 0.0) {
                    v.push([x, y, z]);
                }
            }
        }
    }
    v
}

#[test]
fn origins_inside_on_faces_edges_and_corners() {
    let (mut compared, mut total) = (0, 0);
    // Deep inside a corner piece of the box minus the ball, inside the
    // lens, the nut's body, the notched box, the union, the deep tree.
    let inside = [
        ("box_minus_sphere", [0.95, 0.95, 0.95]),
        ("box_minus_sphere", [-0.9, 0.95, -0.9]),
        ("lens", [0.0, 0.0, 0.0]),
        ("nut", [0.75, 0.0, 0.0]),
        ("box_minus_box_face", [-0.5, 0.0, 0.0]),
        ("union_boxes_face", [0.0, 0.0, 0.0]),
        ("intersect_boxes_face", [0.5, 0.0, 0.0]),
        ("touching_spheres", [-0.5, 0.0, 0.0]),
        ("far_box_minus_box_face", [-0.5, 0.25, 0.25]),
    ];
    // On faces, edges and corners of the coincident scenes (dyadic: exact
    // in f32), and on the shared faces themselves.
    let on = [
        ("box_minus_box_face", [1.0, 0.0, 0.0]), // the notch's far face
        ("box_minus_box_face", [0.0, 0.0, 0.0]), // the notch's inner face
        ("box_minus_box_face", [0.0, 0.5, 1.0]), // a notch corner
        ("box_minus_box_face", [1.0, 0.5, 0.0]), // a notch edge
        ("box_minus_box_face", [-1.0, -1.0, -1.0]), // a box corner
        ("union_boxes_face", [0.0, 1.0, 1.0]),   // the shared face's corner
        ("union_boxes_face", [0.0, 0.25, 0.5]),  // on the shared face
        ("intersect_boxes_face", [1.0, 1.0, 0.0]), // the shared face's edge
        ("intersect_boxes_face", [0.0, -1.0, -1.0]),
        ("box_minus_sphere", [1.0, 0.0, 0.0]), // inside the ball
        ("box_minus_sphere", [1.0, 1.0, 1.0]),
        ("touching_spheres", [0.0, 0.0, 0.0]), // the touching point
    ];
    // The same points of the far scenes (the same offsets about FAR).
    let far: Vec<(String, [f64; 3])> = on.iter().map(|(n, o)| (format!("far_{n}"), *o)).collect();
    let all = inside
        .iter()
        .chain(&on)
        .map(|(n, o)| (*n, *o))
        .chain(far.iter().map(|(n, o)| (n.as_str(), *o)));
    for (name, offset) in all {
        let o = at(name, offset);
        for d in directions() {
            total += 1;
            compared += usize::from(check_hard(name, o, d));
        }
        // And from outside, aimed exactly at the point (through the edge
        // or the corner).
        for d in directions() {
            let from = [0, 1, 2].map(|k| o[k] - 4.0 * d[k]);
            total += 1;
            compared += usize::from(check_hard(name, from, d));
        }
    }
    eprintln!("hard origins: {compared} of {total} well-conditioned and compared");
    assert!(compared * 5 > total);
}

#[test]
fn parallel_and_grazing_rays() {
    let (mut compared, mut total) = (0, 0);
    // Parallel to box faces: axis directions at levels on, between and
    // beside the faces of the coincident scenes and the box minus the ball.
    let levels = [-1.0, -0.5, -0.25, 0.0, 0.25, 0.5, 1.0, 1.5];
    for name in [
        "box_minus_box_face",
        "union_boxes_face",
        "intersect_boxes_face",
        "box_minus_sphere",
        "deep",
        "far_box_minus_box_face",
    ] {
        for &u in &levels {
            for &v in &levels {
                for axis in 0..3 {
                    let mut off = [0.0; 3];
                    off[axis] = -4.0;
                    off[(axis + 1) % 3] = u;
                    off[(axis + 2) % 3] = v;
                    let mut d = [0.0; 3];
                    d[axis] = 1.0;
                    total += 1;
                    compared += usize::from(check_hard(name, at(name, off), d));
                }
            }
        }
    }
    // Grazing the balls: tangent lines of the lens's and the touching
    // spheres' balls, and of the ball of the box minus the ball (r = 1.25),
    // at the exact tangent height and a few ULPs either side.
    for (name, centre, r) in [
        ("lens", [-0.6, 0.0, 0.0], 1.0),
        ("lens", [0.6, 0.0, 0.0], 1.0),
        ("touching_spheres", [-0.5, 0.0, 0.0], 0.5),
        ("box_minus_sphere", [0.0, 0.0, 0.0], 1.25),
    ] {
        for k in -3i32..=3 {
            let o = at(name, [centre[0], centre[1] - 4.0, centre[2] + r]);
            let z = rayhit_reference::ulp::step_f32(o[2], k);
            total += 1;
            compared += usize::from(check_hard(name, [o[0], o[1], z], [0.0, 1.0, 0.0]));
        }
    }
    eprintln!("parallel and grazing: {compared} of {total} compared");
    assert!(compared * 2 > total);
}

/// A scene that is not in `scenes()`: the reference's closest hit
/// directly, for rays built to be well-conditioned (crossings far apart).
fn check_custom(scene: &Scene, origin: [f32; 3], direction: [f32; 3], expect_hit: bool) {
    let leaves = core_leaves(&scene.leaves);
    let csg = program(&leaves, &scene.steps);
    let ray = ray_of(origin, direction);
    let got = three(&csg, &ray, Interval::POSITIVE)
        .unwrap_or_else(|all| panic!("evaluators differ on {origin:?} {direction:?}: {all:?}"));
    let want = scene.closest(origin, direction, 0.0, f64::INFINITY);
    assert_eq!(
        got.is_some(),
        expect_hit,
        "{origin:?} {direction:?}: {got:?}"
    );
    match (got, want) {
        (None, None) => {}
        (Some(g), Some(w)) => {
            assert!(
                ulp_error(g.t, w.t) <= 4.0,
                "{}: {g:?} vs {w:?} from {origin:?} along {direction:?}",
                scene.name
            );
            assert_eq!(g.entering, w.entering);
            let p = point_f64(&ray, &g);
            let d = scene
                .leaves
                .iter()
                .map(|l| leaf_surface_distance(l, p))
                .fold(f64::INFINITY, f64::min);
            assert!(d <= f64::from(g.error), "{d} > {}", g.error);
            let (b, e) = (csg.bounds(), Vec3::splat(g.error));
            let p = g.point(&ray);
            assert!(p.cmpge(b.min - e).all() && p.cmple(b.max + e).all());
        }
        _ => panic!("{}: core {got:?}, reference {want:?}", scene.name),
    }
}

#[test]
fn huge_and_tiny_components() {
    // A ball of radius 10⁶ minus a small box at its centre.
    let huge = Scene {
        name: "huge_ball_minus_box",
        leaves: vec![
            Leaf::Sphere {
                centre: [0.0; 3],
                radius: 1e6,
            },
            Leaf::Box {
                min: [-1.0, -2.0, -0.5],
                max: [1.0, 2.0, 0.5],
            },
        ],
        steps: vec![RefStep::Leaf(0), RefStep::Leaf(1), RefStep::Difference],
    };
    // From far outside: the big ball.
    check_custom(&huge, [3e6, 0.1, 0.2], [-1.0, 0.0, 0.0], true);
    check_custom(&huge, [3e6, 5e5, -2e5], [-1.0, -0.1, 0.05], true);
    // From inside the ball, beside the box: into the box (leaving the result).
    check_custom(&huge, [-10.0, 0.25, 0.125], [1.0, 0.0, 0.0], true);
    check_custom(&huge, [0.25, 0.5, 7.0], [0.0, 0.0, -1.0], true);
    check_custom(&huge, [0.3, 0.7, 100.0], [0.01, 0.02, -1.0], true);
    // From inside the box: out of its far side into the result.
    check_custom(&huge, [0.0, 0.0, 0.0], [0.0, 1.0, 0.0], true);
    // Beyond the box, inside the ball: the ball's far side, 10⁶ away.
    check_custom(&huge, [5.0, 0.0, 0.0], [1.0, 0.0, 0.0], true);

    // A box minus a ball of the smallest radius, and a tiny box: both are
    // far below the box's ULP at its corners, but exact at its centre.
    let r = MIN_RADIUS * 4.0;
    let tiny = Scene {
        name: "box_minus_tiny_ball",
        leaves: vec![
            Leaf::Box {
                min: [-1.0; 3],
                max: [1.0; 3],
            },
            Leaf::Sphere {
                centre: [0.0; 3],
                radius: r,
            },
        ],
        steps: vec![RefStep::Leaf(0), RefStep::Leaf(1), RefStep::Difference],
    };
    check_custom(&tiny, [-3.0, 0.0, 0.0], [1.0, 0.0, 0.0], true);
    // Starting just before the tiny ball on its axis: its entry is the hit.
    check_custom(&tiny, [-4.0 * r, 0.0, 0.0], [1.0, 0.0, 0.0], true);
    check_custom(&tiny, [0.0, 0.0, 5.0 * r], [0.0, 0.0, -1.0], true);
    let small = Scene {
        name: "tiny_box_union_ball",
        leaves: vec![
            Leaf::Box {
                min: [1e-20, 1e-20, 1e-20],
                max: [3e-20, 2e-20, 2e-20],
            },
            Leaf::Sphere {
                centre: [0.0, 0.0, 5.0],
                radius: 1.0,
            },
        ],
        steps: vec![RefStep::Leaf(0), RefStep::Leaf(1), RefStep::Union],
    };
    check_custom(&small, [0.0, 1.5e-20, 1.5e-20], [1.0, 0.0, 0.0], true);
    check_custom(&small, [2e-20, 1.5e-20, -1.0], [0.0, 0.0, 1.0], true);
    check_custom(&small, [2e-20, 3e-20, -1.0], [0.0, 0.0, 1.0], true);
    check_custom(&small, [2e-20, 3e-20, 10.0], [0.0, 1.0, 0.0], false);
}

#[test]
fn nan_and_infinity_in_every_input_are_refused_and_queries_stay_total() {
    let bad = [f32::NAN, f32::INFINITY, f32::NEG_INFINITY];
    for x in bad {
        assert_eq!(
            Sphere::new(Vec3::new(0.0, x, 0.0), 1.0),
            Err(SphereError::CentreNotFinite)
        );
        assert!(matches!(
            Sphere::new(Vec3::ZERO, x),
            Err(SphereError::RadiusNotFinite | SphereError::RadiusNotPositive)
        ));
        assert!(matches!(
            Aabb::new(Vec3::new(x, 0.0, 0.0), Vec3::ONE),
            Err(AabbError::MinNotFinite)
        ));
        assert!(matches!(
            Aabb::new(Vec3::ZERO, Vec3::new(1.0, 1.0, x)),
            Err(AabbError::MaxNotFinite)
        ));
        for k in 0..4 {
            let mut p = [0.0, 0.0, 1.0, -1.0];
            p[k] = x;
            let e = Plane::new(p[0], p[1], p[2], p[3]).unwrap_err();
            let want = if k < 3 {
                PlaneError::NormalNotFinite
            } else {
                PlaneError::OffsetNotFinite
            };
            assert_eq!(e, want, "plane {p:?}");
            assert!(matches!(
                Slab::new(Vec3::from([p[0], p[1], p[2]]), p[3], 2.0),
                Err(SlabError::Plane(_))
            ));
            let mut planes = [
                [1.0, 0.0, 0.0, -1.0],
                [-1.0, 0.0, 0.0, -1.0],
                [0.0, 1.0, 0.0, -1.0],
                [0.0, -1.0, 0.0, -1.0],
                [0.0, 0.0, 1.0, -1.0],
                [0.0, 0.0, -1.0, -1.0],
            ];
            planes[3][k] = x;
            assert_eq!(
                Poly::from_planes(&planes).unwrap_err(),
                PolyhedronError::NotFinite { index: 3 }
            );
        }
        assert!(Slab::new(Vec3::Z, 0.0, x).is_err());
        assert!(Ray::new(Vec3::new(x, 0.0, 0.0), Vec3::X).is_err());
        assert!(Ray::new(Vec3::ZERO, Vec3::new(1.0, x, 0.0)).is_err());
    }
    // Queries with NaN and infinite ranges and sample t on a valid program:
    // no panic, no NaN, the evaluators agree.
    let scene = &scenes()[scene_index("deep").unwrap()];
    let leaves = core_leaves(&scene.leaves);
    let csg = program(&leaves, &scene.steps);
    let (c, _) = scene.centre_and_size();
    let ray = ray_of(
        [c[0] as f32 - 3.0, c[1] as f32 + 0.1, c[2] as f32],
        [1.0, 0.0, 0.0],
    );
    for range in [
        Interval::new(f32::NAN, 1.0),
        Interval::new(0.0, f32::NAN),
        Interval::new(f32::NAN, f32::NAN),
        Interval::new(f32::INFINITY, f32::INFINITY),
        Interval::new(f32::NEG_INFINITY, f32::NEG_INFINITY),
    ] {
        assert_eq!(three(&csg, &ray, range), Ok(None), "{range:?}");
        let mut s = Spans::<16>::new();
        csg.spans(&ray, range, &mut s).unwrap();
        assert!(s.is_empty(), "{range:?}");
    }
    for t in [
        f32::NAN,
        f32::INFINITY,
        f32::NEG_INFINITY,
        f32::MAX,
        -f32::MAX,
    ] {
        let _ = csg.inside_after(&ray, t);
    }
    assert!(!csg.inside_after(&ray, f32::INFINITY));
    assert!(!csg.inside_after(&ray, f32::NEG_INFINITY));
}

#[test]
fn empty_and_inverted_ranges_miss() {
    let scene = &scenes()[scene_index("box_minus_sphere").unwrap()];
    let leaves = core_leaves(&scene.leaves);
    let csg = program(&leaves, &scene.steps);
    let (cases, _) = distribution(scene_index("box_minus_sphere").unwrap(), 1.0);
    for c in cases.iter().take(2000) {
        let ray = case_ray(c);
        let Some(h) = csg.closest_hit(&ray, Interval::POSITIVE) else {
            continue;
        };
        for range in [
            Interval::new(h.t, h.t),
            Interval::new(h.t + 1.0, h.t - 1.0),
            Interval::new(1.0, 0.0),
            Interval::new(0.0, 0.0),
        ] {
            assert_eq!(three(&csg, &ray, range), Ok(None), "{range:?} {c:?}");
            let mut s = Spans::<16>::new();
            csg.spans(&ray, range, &mut s).unwrap();
            assert!(s.is_empty());
        }
        // The range just around the hit finds it, and just past it does not.
        let around = Interval::new(h.t * 0.5, h.t * 2.0);
        assert_eq!(three(&csg, &ray, around).unwrap().map(|g| g.t), Some(h.t));
        let next = three(&csg, &ray, Interval::new(h.t, f32::INFINITY)).unwrap();
        assert!(next.is_none_or(|g| g.t > h.t && g.entering != h.entering));
    }
}

/// The miss distribution: the pruned span evaluator and the single-hit
/// evaluator answer exactly as the brute force one on every ray (no false
/// miss by pruning), over (0, ∞), the whole line, and a finite range.
#[test]
fn pruning_never_changes_an_answer_on_the_miss_distribution() {
    let mut rays = 0;
    let mut hits = 0;
    for (i, scene) in scenes().iter().enumerate() {
        let leaves = core_leaves(&scene.leaves);
        let csg = program(&leaves, &scene.steps);
        for (k, scale) in SCALES.into_iter().enumerate() {
            for c in csg_miss_cases(i, scale, 5_000, 600 + 16 * k as u64 + i as u64) {
                let ray = case_ray(&c);
                for range in [Interval::POSITIVE, Interval::ALL, Interval::new(0.0, 2.0)] {
                    let h = three(&csg, &ray, range).unwrap_or_else(|all| {
                        panic!("{}: {c:?} in {range:?}: {all:?}", scene.name)
                    });
                    hits += usize::from(h.is_some());
                    if let Some(h) = h {
                        let (b, e) = (csg.bounds(), Vec3::splat(h.error));
                        let p = h.point(&ray);
                        assert!(
                            p.cmpge(b.min - e).all() && p.cmple(b.max + e).all(),
                            "{c:?}"
                        );
                    }
                }
                rays += 1;
            }
        }
    }
    eprintln!("miss distribution: {rays} rays, {hits} hits over three ranges");
}

// ----------------------------------------------------------------------
// 6. Bounds.
// ----------------------------------------------------------------------

/// The program's bounds hold the reference's bound of the scene, and every
/// span end's point within the hit's error bound: `ray.at(t)` is rounded,
/// and a leaf's bounds are its surface's (a box's are its corners), so a
/// point on a face can lie one ULP outside (counted and printed).
#[test]
fn bounds_contain_every_hit_point() {
    let (mut points, mut outside) = (0usize, 0usize);
    for (i, scene) in scenes().iter().enumerate() {
        let leaves = core_leaves(&scene.leaves);
        let csg = program(&leaves, &scene.steps);
        let b = csg.bounds();
        let (lo, hi) = scene.bound();
        for k in 0..3 {
            assert!(
                f64::from(b.min[k]) <= lo[k] && f64::from(b.max[k]) >= hi[k],
                "{}",
                scene.name
            );
        }
        for scale in SCALES {
            let (cases, _) = distribution(i, scale);
            for c in cases {
                let ray = case_ray(c);
                let mut all = Spans::<16>::new();
                csg.spans(&ray, Interval::ALL, &mut all).unwrap();
                for h in all.iter().flat_map(|s| [s.enter, s.exit]) {
                    let p = h.point(&ray);
                    points += 1;
                    if !b.contains(p) {
                        outside += 1;
                        let e = Vec3::splat(h.error);
                        let grown = rayhit::Bounds {
                            min: b.min - e,
                            max: b.max + e,
                        };
                        assert!(
                            grown.contains(p),
                            "{}: {p:?} beyond {b:?} by more than {}: {c:?}",
                            scene.name,
                            h.error
                        );
                    }
                }
            }
        }
    }
    eprintln!(
        "bounds: {outside} of {points} span-end points outside the bounds, all within their error"
    );
}
