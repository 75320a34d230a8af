//! The reference checked against itself on every shared distribution: each
//! root's point must lie on the surface to within what its t error allows.
//!
//! A t error δ moves the hit point off the surface by `δ·|n·dir|`, so
//! `distance_to_surface(at(t)) / |n·dir|` bounds δ, up to the rounding of
//! `at(t)` itself. The naive f64 formulas fail this on the huge ground
//! spheres (0.02 f32 ULP at r = 10⁵, 0.16 at r = 10⁶); the reference must
//! stay below 10⁻³ (it measures about 3·10⁻⁹).

use rand::{RngExt, SeedableRng};

use crate::ray::RefRay;
use crate::rays::{self, SphereCase};
use crate::ulp::f32_spacing;
use crate::{plane, sphere};

const COUNT: usize = 2000;
const BOUND_ULPS: f64 = 1e-3;

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The largest implied t error, in f32 ULPs of t, over both roots of every
/// case that hits.
fn sphere_worst(cases: &[SphereCase]) -> f64 {
    let mut worst: f64 = 0.0;
    for c in cases {
        let ray = RefRay::from_f32(c.origin, c.direction).unwrap();
        let all = sphere::spans(
            c.origin,
            c.direction,
            c.centre,
            c.radius,
            f64::MIN,
            f64::MAX,
        );
        for span in all {
            for t in [span.t_enter, span.t_exit] {
                let p = ray.at(t);
                let normal = [0, 1, 2].map(|i| p[i] - f64::from(c.centre[i]));
                let cos = dot(normal, ray.dir).abs() / dot(normal, normal).sqrt();
                if cos < 1e-3 {
                    continue; // grazing: the residual says little about t
                }
                let t_error = sphere::distance_to_surface(p, c.centre, c.radius) / cos;
                worst = worst.max(t_error / f32_spacing(t));
            }
        }
    }
    worst
}

#[test]
fn sphere_roots_lie_on_the_surface() {
    for scale in [1.0, 1e2, 1e4, 1e6] {
        let worst = sphere_worst(&rays::sphere_cases(scale, COUNT, 21));
        assert!(worst < BOUND_ULPS, "scale {scale}: {worst} f32 ULP");
    }
    for radius in [1e4, 1e5, 1e6] {
        let worst = sphere_worst(&rays::sphere_ground_cases(radius, COUNT, 22));
        assert!(worst < BOUND_ULPS, "ground r = {radius}: {worst} f32 ULP");
    }
    let worst = sphere_worst(&rays::sphere_inside_cases(COUNT, 23));
    assert!(worst < BOUND_ULPS, "inside: {worst} f32 ULP");
}

#[test]
fn closest_hit_agrees_with_spans() {
    for c in rays::sphere_cases(1.0, COUNT, 24)
        .into_iter()
        .chain(rays::sphere_inside_cases(COUNT, 25))
    {
        let hit = sphere::closest_hit(c.origin, c.direction, c.centre, c.radius, 0.0, f64::MAX);
        let span = sphere::spans(c.origin, c.direction, c.centre, c.radius, 0.0, f64::MAX);
        match (hit, span.first()) {
            (None, None) => {}
            (Some(h), Some(s)) if h.entering => assert_eq!(h.t, s.t_enter),
            (Some(h), Some(s)) => {
                assert_eq!(h.t, s.t_exit);
                assert!(s.t_enter <= 0.0);
            }
            other => panic!("disagree: {other:?} for {c:?}"),
        }
        if let Some(h) = hit {
            let length = dot(h.normal, h.normal).sqrt();
            assert!((length - 1.0).abs() < 1e-15);
        }
    }
}

#[test]
fn plane_roots_lie_on_the_plane() {
    for scale in [1.0, 1e2, 1e4, 1e6] {
        let mut worst: f64 = 0.0;
        for c in rays::plane_cases(scale, COUNT, 26) {
            let hit = plane::closest_hit(c.origin, c.direction, c.coeffs, f64::MIN, f64::MAX);
            let Some(hit) = hit else { continue };
            let ray = RefRay::from_f32(c.origin, c.direction).unwrap();
            let cos = dot(hit.normal, ray.dir).abs();
            if cos < 1e-3 {
                continue;
            }
            let t_error = plane::distance_to_surface(ray.at(hit.t), c.coeffs) / cos;
            worst = worst.max(t_error / f32_spacing(hit.t));
        }
        assert!(worst < BOUND_ULPS, "plane scale {scale}: {worst} f32 ULP");
    }
}

/// Random finite f32 bit patterns (every magnitude from 2⁻¹⁴⁹ to f32::MAX):
/// no answer is NaN, every normal is unit, spans are ordered.
#[test]
fn arbitrary_inputs_give_sane_answers() {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(27);
    let mut finite = || loop {
        let x = f32::from_bits(rng.random::<u32>());
        if x.is_finite() {
            return x;
        }
    };
    let mut hits = 0;
    for _ in 0..20_000 {
        let v: [f32; 10] = [(); 10].map(|_| finite());
        let c = SphereCase::from_inputs(&v);
        let radius = c.radius.abs();
        let sphere_hit =
            sphere::closest_hit(c.origin, c.direction, c.centre, radius, 0.0, f64::MAX);
        let coeffs = [v[6], v[7], v[8], v[9]];
        let plane_hit = plane::closest_hit(c.origin, c.direction, coeffs, f64::MIN, f64::MAX);
        for h in sphere_hit.iter().chain(&plane_hit) {
            hits += 1;
            assert!(h.t.is_finite(), "{c:?}");
            assert!(
                (dot(h.normal, h.normal).sqrt() - 1.0).abs() < 1e-15,
                "{c:?}"
            );
        }
        for s in sphere::spans(c.origin, c.direction, c.centre, radius, f64::MIN, f64::MAX)
            .iter()
            .chain(&plane::spans(
                c.origin,
                c.direction,
                coeffs,
                f64::MIN,
                f64::MAX,
            ))
        {
            assert!(s.t_enter <= s.t_exit, "{c:?}");
        }
    }
    assert!(
        hits > 1000,
        "only {hits} hits: the test exercises too little"
    );
}

/// Rays whose exact answers were computed once in 500-bit arithmetic
/// (mpmath, from the f32 inputs as exact rationals) and rounded to f64: per
/// source distribution, the ray where the reference erred most and one at
/// random. Sphere inputs are origin, direction, centre, radius (f32 bits);
/// the answers are the two roots `t0 ≤ t1` of the whole line.
#[rustfmt::skip]
const SPHERE_EXACT: [(&str, [u32; 10], f64, f64); 26] = [
    ("sphere1e0", [0x3f938d47, 0xbf77ab63, 0xbe19e41d, 0xbf928357, 0xbf79fa41, 0x3fc618c2, 0x3e78c3e1, 0xbf578bbd, 0x3fb8e8aa, 0x3f8eed7c], 1.0015688340489932, 2.136966500088129),
    ("sphere1e0", [0xbe2d6b46, 0x3f1d306f, 0x3f8dd0ae, 0x3eca2388, 0x403445c4, 0xbdbade90, 0x3f87e8f5, 0x3ffd25f4, 0x3daf52f8, 0x3fd1ce6b], 0.7292871046318965, 2.37748605506517),
    ("sphere1e2", [0xc2e4ba5a, 0x42818a8a, 0xc1dd832f, 0x42e29fd4, 0xc281cf41, 0x41cbbaeb, 0xbf8ccf70, 0xbdea2de8, 0xbffae5fc, 0x3f2d99fa], 132.42083407474357, 133.66687638860236),
    ("sphere1e2", [0x412ce888, 0xc2ae4f38, 0xc24bd7e1, 0xc135cdd2, 0x42b01931, 0x42539478, 0xbf69cda4, 0x3f6c9364, 0x3fe714df, 0x3f10ca14], 102.92299907663858, 103.75901913387969),
    ("sphere1e4", [0x46824b5e, 0x44dae713, 0xc543e964, 0xc68247c6, 0xc4dad165, 0x4543ef84, 0x3fdf16e0, 0xbe4468b8, 0xbec60cd2, 0x3fa0200d], 17057.604506440217, 17058.52976819601),
    ("sphere1e4", [0x456b87dc, 0xc5751538, 0xc5f1175d, 0xc56b92c8, 0x45750cde, 0x45f122ba, 0xbf24a92e, 0xbeac5a24, 0x3fac322d, 0x3f0ca1e6], 9439.897145359007, 9440.91739853704),
    ("sphere1e6", [0xc9ad5c97, 0xc9aaacbc, 0x495f83be, 0x49ad5caa, 0x49aaacba, 0xc95f83a8, 0x3fcb3f10, 0x3e5e2420, 0x3f76540a, 0x3fa0821c], 2193159.76784225, 2193161.272526397),
    ("sphere1e6", [0xc832c95e, 0x49524b36, 0xc85c6535, 0x4832c9ee, 0xc9524b53, 0x485c652c, 0x3fe0c386, 0xbfefbe7b, 0xbd071786, 0x3f47573b], 909065.8107896226, 909066.9893596411),
    ("ground1e4", [0x3f65478a, 0x3c23d70a, 0xbf6d5dcc, 0xbf3aea27, 0xbe535273, 0xbf26c1c1, 0x00000000, 0xc61c4000, 0x00000000, 0x461c4000], 0.048858855354106306, 4127.439280629521),
    ("ground1e4", [0xbd6b3559, 0x3c23d70a, 0xbe5ed776, 0x3f220955, 0xbf43860e, 0x3e01a848, 0x00000000, 0xc61c4000, 0x00000000, 0x461c4000], 0.013096256133384523, 15275.415274279154),
    ("ground1e5", [0x3f7d229b, 0x3c23d70a, 0x3e5ee342, 0x3e0ebc1f, 0xbf2a0a6e, 0xbf3c0348, 0x00000000, 0xc7c35000, 0x00000000, 0x47c35000], 0.015062927884417434, 132844.37076149433),
    ("ground1e5", [0x3f25c2db, 0x3c23d70a, 0xbdd1c246, 0x3f5226fc, 0xbccb74e5, 0xbf120dab, 0x00000000, 0xc7c35000, 0x00000000, 0x47c35000], 0.4028559718004472, 4965.620339629602),
    ("ground1e6", [0xbf55ee60, 0x3c23d70a, 0x3d5987f2, 0xbf3f6bee, 0xbf1f10f5, 0xbe6fb92c, 0x00000000, 0xc9742400, 0x00000000, 0x49742400], 0.016094504389369043, 1242703.7410733742),
    ("ground1e6", [0x3f5e3b2d, 0x3c23d70a, 0x3dd20421, 0x3f1de203, 0xbed07e5d, 0x3f2c7523, 0x00000000, 0xc9742400, 0x00000000, 0x49742400], 0.024558083549323744, 814426.8957184599),
    ("inside", [0x3e72f428, 0xc006aa03, 0x3f464420, 0x3f11412f, 0xbf127f48, 0xbf1793c8, 0x3e579b7e, 0xbfaf6d8a, 0x3f54c403, 0x3fcfff03], -1.9909665041282818, 1.0539817043884538),
    ("inside", [0xc01b2b93, 0xbdf3a44b, 0xbf1d51fc, 0x3eddc811, 0x3f53ac82, 0x3eb7aad1, 0xbff98b70, 0xbea265c9, 0x3e271f21, 0x3f9d09a4], -0.5384387807684028, 1.180114150494163),
    ("surface", [0x3f0e143a, 0x3eca9177, 0xbf2f3d23, 0xbe459960, 0x3eb97238, 0x3e979cf8, 0xbf24b198, 0x3e898330, 0xbf8ab63c, 0x3fa27cea], -1.8850512120652844e-07, 0.2648567264481876),
    ("surface", [0x3b64625f, 0x3ff7dd1c, 0x3fa90ceb, 0x3e92cae8, 0x3f00c788, 0x3de67be0, 0x3fc295e4, 0x3f430170, 0x3fb2b35c, 0x3ff5bf44], -0.5004373715558087, 1.775033047459392e-07),
    ("wild", [0xac6e5dc1, 0xce940887, 0xc24adce8, 0x95b8a42a, 0xce06272f, 0xd9825095, 0x3ccdec4a, 0x39a1dc95, 0x4667aa1e, 0x5a00206d], -9016112385636960.0, 9016112385606900.0),
    ("wild", [0x30c50a0f, 0xcdd6623f, 0xceec0d33, 0xe610811d, 0xdea8540f, 0x3feaa62c, 0xb0bd7e9d, 0xba5a4583, 0xbb13cf76, 0x597a2284], -4400418406808730.0, 4400418406776765.0),
    ("wild_aimed", [0xcaf8eec6, 0x4d8ae979, 0xbc4958a2, 0x4af564bb, 0x53046d05, 0x45dc7816, 0xc813b41e, 0x53047e62, 0x3576952a, 0x4744d8d9], 568764679998.7589, 568764750577.926),
    ("wild_aimed", [0x483ab531, 0xc7cb0a91, 0x411a5730, 0x52188218, 0xcd194d95, 0x4c757188, 0x52183571, 0xb892e6eb, 0x2d50d58e, 0x4ddb2560], 163006807217.38583, 163858440983.52383),
    ("tangent", [0xc0548da4, 0x4116af34, 0xbe7a4caf, 0x3e38ea7b, 0xbf7d10bf, 0x3c600aa4, 0xbfee7a10, 0x3fc3b570, 0x3f2b0990, 0x3f4eb2b6], 7.954449104054717, 8.113683306261848),
    ("tangent", [0x40dbd570, 0xc0a0f105, 0x4033b138, 0xbf426211, 0x3f21bf47, 0xbe3d7fa5, 0x3fb479b8, 0xbf4a7350, 0x3f536168, 0x3f3813ea], 7.0829281119886405, 7.2267861829757285),
    ("tangent_search", [0x3f5d7bd6, 0x3f0060d0, 0xc8927c00, 0x00000000, 0x00000000, 0x40e00000, 0x00000000, 0x00000000, 0x00000000, 0x3f800000], 299999.99999968463, 300000.00000031537),
    ("tangent_search", [0x3f2d3a0a, 0x3f3c7d75, 0xc8927c00, 0x00000000, 0x00000000, 0x40e00000, 0x00000000, 0x00000000, 0x00000000, 0x3f800000], 299999.9999996474, 300000.0000003526),
];

/// As [`SPHERE_EXACT`] for planes: origin, direction, coefficients; the
/// answer is the crossing t (of either sign).
#[rustfmt::skip]
const PLANE_EXACT: [(&str, [u32; 10], f64); 8] = [
    ("plane1e0", [0xbf977d3a, 0x3b4b22f3, 0xbf9c62fb, 0xbf1fbe57, 0xbf4297b8, 0x3e398bd2, 0xbf14d8a9, 0x3d52aec6, 0xbee07140, 0xbe4602ce], -4.218456570215051),
    ("plane1e0", [0xbec853dd, 0xbdd92113, 0x3df8fbda, 0x3e92d55f, 0x3f55a1bf, 0x3ef0e4c2, 0xbdf33e8a, 0xbefd1da0, 0x3dfe7db1, 0x3ea374f2], 1.1161873404065272),
    ("plane1e2", [0x42415852, 0x42d1eeff, 0xc2fd9be9, 0x3e7df8ea, 0xbf718d12, 0xbe60c63b, 0x3da308f5, 0xbe452b35, 0x3f141104, 0x3f02fc20], 1197.786909531972),
    ("plane1e2", [0xc28affbf, 0xc148f22a, 0x4255bd45, 0x3deb94c9, 0x3f783759, 0xbe5d2e3e, 0xbf7c7d9f, 0x3f27bce6, 0x3edf1da1, 0xbf31dfab], -193.835623675081),
    ("plane1e4", [0x434d5b85, 0x460d30f4, 0x45988b82, 0x3f24d980, 0xbe9314c3, 0xbf358728, 0xbef9e90c, 0xbf6b4ce8, 0x3ede7b57, 0x3eda2d21], -17534.223288340945),
    ("plane1e4", [0x4612fb41, 0xc5d23853, 0xc5b80caa, 0xbe9c9e72, 0x3f6ee88a, 0x3e40eea5, 0xbf53c300, 0x3f452b12, 0x3f4d57a5, 0x3d970472], 15750.23609387112),
    ("plane1e6", [0xc801db1b, 0x4849320f, 0xc977a1bb, 0xbf7b8337, 0x3d02029c, 0x3e3c1a38, 0xbec50e10, 0x3c36da99, 0x3f1c365a, 0xbf0da2ae], 1152643.1725040723),
    ("plane1e6", [0xc7ab63a8, 0x4909705d, 0xc9774a1e, 0x3f697335, 0xbebc7ab4, 0xbe39bad3, 0xbe001586, 0x3e950bac, 0x3f139098, 0xbef7c5ee], -1255481.7460905255),
];

/// Four f64 ULPs of relative error: twice the worst measured, so that the
/// test catches any loss of the double-double accuracy.
const EXACT_TOLERANCE: f64 = 4.0 * f64::EPSILON / 2.0;

#[test]
fn sphere_matches_500_bit_answers() {
    for (name, bits, t0, t1) in SPHERE_EXACT {
        let c = SphereCase::from_inputs(&bits.map(f32::from_bits));
        let spans = sphere::spans(
            c.origin,
            c.direction,
            c.centre,
            c.radius,
            f64::MIN,
            f64::MAX,
        );
        let span = spans.first().unwrap_or_else(|| panic!("{name}: missed"));
        for (got, exact) in [(span.t_enter, t0), (span.t_exit, t1)] {
            let error = ((got - exact) / exact).abs();
            assert!(error <= EXACT_TOLERANCE, "{name}: {got} vs {exact}");
        }
    }
}

#[test]
fn plane_matches_500_bit_answers() {
    for (name, bits, t) in PLANE_EXACT {
        let c = rays::PlaneCase::from_inputs(&bits.map(f32::from_bits));
        let hit = plane::closest_hit(c.origin, c.direction, c.coeffs, f64::MIN, f64::MAX);
        let got = hit.unwrap_or_else(|| panic!("{name}: missed")).t;
        assert!(
            ((got - t) / t).abs() <= EXACT_TOLERANCE,
            "{name}: {got} vs {t}"
        );
    }
}
