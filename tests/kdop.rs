//! The k-DOP against the f64 reference: the conservative promise (never a
//! rejection of a ray whose line meets it, and an interval that contains
//! the exact one), how tight it stays, sharing of the per-ray values, the
//! box as a 6-DOP, and bad input.

mod common;

use common::{ray_of, SCALES};
use rayhit::glam::Vec3;
use rayhit::{Aabb, Interval, Kdop, KdopAxes, KdopError, KdopRay, Ray, Surface};
use rayhit_reference::kdop::{self as reference, KdopCase, AXES, K};

const RAYS: usize = 50_000;

fn axes() -> KdopAxes<K> {
    KdopAxes::new(AXES.map(Vec3::from)).unwrap()
}

fn kdop_case(c: &KdopCase) -> (Kdop<K>, Ray) {
    (
        Kdop::new(c.lo, c.hi).expect("valid k-DOP"),
        ray_of(c.origin, c.direction),
    )
}

/// The reference span of the ray's own line (its f32 origin and unit
/// direction), the line the k-DOP promises to be conservative for.
fn own_span(c: &KdopCase, r: &Ray) -> Option<rayhit_reference::RefSpan> {
    reference::span(
        r.origin().to_array(),
        r.direction().to_array(),
        &AXES,
        &c.lo,
        &c.hi,
    )
}

#[test]
fn never_rejects_a_ray_that_meets_it_and_contains_the_exact_interval() {
    let axes = axes();
    for scale in SCALES {
        let cases = reference::kdop_cases(scale, RAYS, 9000 + scale.log10() as u64);
        let (mut meets, mut extra) = (0, 0);
        for c in &cases {
            let (k, r) = kdop_case(c);
            let per_ray = KdopRay::new(&axes, &r);
            let got = k.interval(&per_ray, Interval::ALL);
            match (own_span(c, &r), got) {
                (Some(want), Some((t0, t1))) => {
                    meets += 1;
                    assert!(
                        f64::from(t0) <= want.t_enter && f64::from(t1) >= want.t_exit,
                        "[{t0}, {t1}] does not contain [{}, {}] ({c:?})",
                        want.t_enter,
                        want.t_exit
                    );
                }
                (Some(want), None) => panic!("rejected a ray that meets it at {want:?}: {c:?}"),
                (None, Some(_)) => extra += 1,
                (None, None) => {}
            }
            // Over (0, +∞) too: a span ahead of the origin is never rejected.
            if own_span(c, &r).is_some_and(|s| s.t_exit > 0.0) {
                assert!(k.may_hit(&per_ray, Interval::POSITIVE), "{c:?}");
            }
        }
        let rate = extra as f64 / cases.len() as f64;
        eprintln!("D/r = {scale:e}: {meets} meet, {extra} accepted that miss ({rate:.2e})");
        assert!(meets > RAYS / 5, "the distribution must hit");
        // Tightness: N·o in plain f32 is only known to a few u·|o|, so the
        // false accepts are the rays that pass within a few u·D of the
        // silhouette: a share that grows as D/r (measured 1.2e-4 at 10², 7.8e-3 at 10⁴). The bar: 40·u·D/r + 10⁻⁴.
        let bar = 40.0 * f64::from(rayhit::math::UNIT_ROUNDOFF) * scale + 1e-4;
        assert!(rate <= bar, "false accepts {rate} at {scale}");
    }
}

#[test]
fn per_ray_values_are_shared_by_every_kdop() {
    let axes = axes();
    let cases = reference::kdop_cases(1e2, 2000, 77);
    let r = ray_of(cases[0].origin, cases[0].direction);
    let shared = KdopRay::new(&axes, &r);
    for c in &cases {
        let k = Kdop::new(c.lo, c.hi).unwrap();
        assert_eq!(
            k.interval(&shared, Interval::ALL),
            k.interval(&KdopRay::new(&axes, &r), Interval::ALL)
        );
        let want = own_span(c, &r);
        if want.is_some() {
            assert!(k.may_hit(&shared, Interval::ALL));
        }
    }
}

#[test]
fn a_box_is_a_six_dop_and_never_tighter() {
    let axes = KdopAxes::new([Vec3::X, Vec3::Y, Vec3::Z]).unwrap();
    let cases = rayhit_reference::boxes::box_cases(1e2, 20_000, 5);
    for c in &cases {
        let b = Aabb::new(Vec3::from(c.min), Vec3::from(c.max)).unwrap();
        let k = Kdop::new(c.min, c.max).unwrap();
        let r = ray_of(c.origin, c.direction);
        if b.any_hit(&r, Interval::POSITIVE) {
            assert!(
                k.may_hit(&KdopRay::new(&axes, &r), Interval::POSITIVE),
                "{c:?}"
            );
        }
    }
}

#[test]
fn parallel_rays_and_zero_components() {
    let axes = KdopAxes::new([Vec3::X, Vec3::Y, Vec3::Z, Vec3::ONE]).unwrap();
    let normals = axes.normals().map(|n| n.to_array());
    // The unit cube with its corner cut by x + y + z ≤ 2.5.
    let k = Kdop::new([0.0, 0.0, 0.0, 0.0], [1.0, 1.0, 1.0, 2.5]).unwrap();
    for (o, d, meets) in [
        ([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], true), // along an edge
        ([-1.0, 0.0, 0.0], [1.0, -0.0, -0.0], true), // with −0 components
        ([-1.0, 1.0, 1.0], [1.0, 0.0, 0.0], true), // the edge under the cut: 0 ≤ x ≤ ½
        ([-1.0, 2.0, 0.5], [1.0, 0.0, 0.0], false), // parallel, beside the cube
        ([0.5, 0.5, 0.5], [0.0, 0.0, 1.0], true),  // from inside
    ] {
        let r = ray_of(o, d);
        let want = reference::span(o, d, &normals, k.lo(), k.hi());
        assert_eq!(want.is_some(), meets, "{o:?} {d:?}");
        let got = k.may_hit(&KdopRay::new(&axes, &r), Interval::ALL);
        // Conservative always; an exactly parallel ray outside is rejected.
        assert_eq!(got, meets, "{o:?} {d:?}");
    }
}

#[test]
fn constructors_reject_bad_input() {
    assert_eq!(KdopAxes::new([Vec3::ZERO]), Err(KdopError::NormalZero));
    assert_eq!(
        KdopAxes::new([Vec3::new(f32::NAN, 0.0, 0.0)]),
        Err(KdopError::NormalNotFinite)
    );
    assert_eq!(
        KdopAxes::new([Vec3::splat(1e-7)]),
        Err(KdopError::NormalOutOfRange)
    );
    assert_eq!(
        KdopAxes::new([Vec3::splat(1e7)]),
        Err(KdopError::NormalOutOfRange)
    );
    assert_eq!(Kdop::new([1.0], [0.0]), Err(KdopError::Inverted));
    assert_eq!(Kdop::new([f32::NAN], [0.0]), Err(KdopError::BoundNotFinite));
    assert_eq!(
        Kdop::new([0.0], [f32::INFINITY]),
        Err(KdopError::BoundNotFinite)
    );
    assert_eq!(Kdop::new([0.0], [1e30]), Err(KdopError::BoundTooFar));
    let axes = KdopAxes::new([Vec3::X]).unwrap();
    assert!(axes.enclose(&[]).is_none());
    let k = axes
        .enclose(&[Vec3::new(-1.0, 5.0, 5.0), Vec3::new(2.0, 0.0, 0.0)])
        .unwrap()
        .unwrap();
    assert!(k.lo()[0] <= -1.0 && k.hi()[0] >= 2.0);
}

/// The fuzzer's finding (fuzz/, target `kdop`): a k-DOP shrunk to the point
/// 0 with a fourth direction (2.1·10⁻⁶, 5·10⁻³⁹, 0), and a ray along +y from
/// 2.8·10⁻¹⁷ through it. N·o = 1.4·10⁻⁵⁵ underflowed to 0 and its error
/// bound with it, so the fourth slab said t = 0 exactly and the y slab
/// t = −2.8·10⁻¹⁷: rejected. The bounds now carry an underflow floor.
#[test]
fn fuzz_finding_underflowing_level() {
    let normals = [
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        [2.056_360_2e-6, 4.9739e-39, 0.0],
    ];
    let axes = KdopAxes::new(normals.map(Vec3::from)).unwrap();
    let k = Kdop::new([0.0; 4], [0.0; 4]).unwrap();
    let (o, d) = ([0.0, 2.779_030_4e-17, -0.0], [0.0, 4.045_899e-14, 0.0]);
    let r = ray_of(o, d);
    let want =
        reference::span(o, d, &normals, k.lo(), k.hi()).expect("the line passes through the point");
    let (t0, t1) = k
        .interval(&KdopRay::new(&axes, &r), Interval::ALL)
        .expect("not rejected");
    assert!(f64::from(t0) <= want.t_enter && f64::from(t1) >= want.t_exit);
}
