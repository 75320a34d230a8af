//! The scalar backends and the error-free transformations, against exact
//! arithmetic (f64 products of f32 values are exact; sums are carried in
//! double-double with `f64::mul_add`-based TwoProduct and TwoSum).

use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;
use rayhit::glam::Vec3;
use rayhit::math::{self, Backend, Fast, Libm, UNIT_ROUNDOFF};

/// The f32 spacing at |x| (x a finite f64).
fn spacing(x: f64) -> f64 {
    rayhit_reference::ulp::f32_spacing(x)
}

/// Every 4099th f32 bit pattern of the positive normal range: about half a
/// million values, every binade, with mantissas spread evenly.
fn normal_samples() -> impl Iterator<Item = f32> {
    (f32::MIN_POSITIVE.to_bits()..f32::MAX.to_bits())
        .step_by(4099)
        .map(f32::from_bits)
}

#[test]
fn fast_backend_error() {
    let mut worst_sqrt: f64 = 0.0;
    let mut worst_div: f64 = 0.0;
    for x in normal_samples() {
        let exact = f64::from(x).sqrt();
        worst_sqrt = worst_sqrt.max((f64::from(Fast::sqrt(x)) - exact).abs() / spacing(exact));
        // Divisors across the whole range, with a numerator whose quotient
        // stays finite.
        for a in [1.0_f32, -3.7, 1e-20] {
            let exact = f64::from(a) / f64::from(x);
            if exact.abs() < f64::from(f32::MIN_POSITIVE) || exact.abs() > f64::from(f32::MAX) {
                continue;
            }
            for b in [x, -x] {
                let exact = f64::from(a) / f64::from(b);
                worst_div =
                    worst_div.max((f64::from(Fast::div(a, b)) - exact).abs() / spacing(exact));
            }
        }
    }
    eprintln!("Fast: sqrt within {worst_sqrt:.3} ULP, div within {worst_div:.3} ULP");
    assert!(worst_sqrt <= f64::from(Fast::ULPS), "sqrt {worst_sqrt} ULP");
    assert!(worst_div <= f64::from(Fast::ULPS), "div {worst_div} ULP");
    // Outside the normal range both fall back to the exact operations.
    for x in [0.0_f32, -0.0, f32::from_bits(1), 1e-40] {
        assert_eq!(Fast::sqrt(x).to_bits(), Libm::sqrt(x).to_bits(), "{x}");
        assert_eq!(
            Fast::div(1e-30, x.max(f32::from_bits(1))),
            1e-30 / x.max(f32::from_bits(1))
        );
    }
}

#[test]
fn libm_backend_is_correctly_rounded() {
    for x in normal_samples() {
        assert_eq!(Libm::sqrt(x), f64::from(x).sqrt() as f32, "{x}");
    }
}

/// s + e = a + b exactly, in f64.
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// Σ terms in double-double: exact to about 2⁻¹⁰⁰ of Σ|terms|.
fn exact_sum(terms: &[f64]) -> f64 {
    let (mut hi, mut lo) = (0.0, 0.0);
    for &t in terms {
        let (s, e) = two_sum(hi, t);
        hi = s;
        lo += e;
    }
    hi + lo
}

/// The product a·b as the exact pair (p, e) (f64 FMA is exact).
fn product(a: f64, b: f64) -> [f64; 2] {
    let p = a * b;
    [p, a.mul_add(b, -p)]
}

#[test]
fn compensated_dot_is_rounded_about_once() {
    let mut rng = Pcg64::seed_from_u64(1);
    let u = f64::from(UNIT_ROUNDOFF);
    let gamma4 = f64::from(math::gamma(4));
    let mut beyond_half_ulp = 0;
    for _ in 0..200_000 {
        let scale = 2f64.powi(rng.random_range(-30..30));
        let a: [f32; 4] = core::array::from_fn(|_| (rng.random_range(-1.0..1.0) * scale) as f32);
        let b: [f32; 4] = core::array::from_fn(|_| rng.random_range(-1.0_f32..1.0));
        let terms: Vec<f64> = (0..4)
            .flat_map(|i| product(f64::from(a[i]), f64::from(b[i])))
            .collect();
        let exact = exact_sum(&terms);
        let magnitude: f64 = (0..4)
            .map(|i| (f64::from(a[i]) * f64::from(b[i])).abs())
            .sum();
        let got = f64::from(math::compensated_dot(a, b));
        // Ogita, Rump and Oishi's bound for Dot2.
        assert!(
            (got - exact).abs() <= u * exact.abs() + gamma4 * gamma4 * magnitude,
            "{a:?}·{b:?}"
        );
        if (got - exact).abs() > 0.5 * spacing(exact) * (1.0 + 1e-9) {
            beyond_half_ulp += 1;
        }
    }
    // Faithful in practice: only strong cancellation leaves the half ULP.
    assert!(
        beyond_half_ulp < 200,
        "{beyond_half_ulp} results beyond half an ULP"
    );
}

#[test]
fn sphere_excess_meets_its_bound() {
    let mut rng = Pcg64::seed_from_u64(2);
    for case in 0..200_000 {
        let r = (2f64.powi(rng.random_range(-20..21)) * rng.random_range(0.5..1.0)) as f32;
        let c = Vec3::from_array(core::array::from_fn(|_| {
            (f64::from(r) * rng.random_range(-3.0..3.0)) as f32
        }));
        // Points near the surface (the hard case), and some anywhere.
        let dir =
            Vec3::from_array(core::array::from_fn(|_| rng.random_range(-1.0_f32..1.0))).normalize();
        let k = if case % 4 == 0 {
            rng.random_range(0.0..3.0)
        } else {
            1.0 + rng.random_range(-1e-5..1e-5)
        };
        let p = c + dir * (r * k as f32);
        let (value, bound) = math::sphere_excess(p, c, r);
        let mut terms = Vec::new();
        for i in 0..3 {
            let d = f64::from(p[i]) - f64::from(c[i]); // exact: the exponents are close
            terms.extend(product(d, d));
        }
        terms.extend(product(f64::from(r), -f64::from(r)));
        let exact = exact_sum(&terms);
        assert!(
            (f64::from(value) - exact).abs() <= f64::from(bound),
            "p {p} c {c} r {r}: {value} vs {exact}, bound {bound}"
        );
    }
}

#[test]
fn normalize_is_unit_at_any_length() {
    let tolerance = f64::from(rayhit::normal_tolerance::<Libm>());
    let mut rng = Pcg64::seed_from_u64(3);
    for _ in 0..100_000 {
        let scale = 2f32.powi(rng.random_range(-140..120));
        let v = Vec3::from_array(core::array::from_fn(|_| {
            rng.random_range(-1.0_f32..1.0) * scale
        }));
        let Some((n, l)) = math::normalize::<Libm>(v) else {
            assert_eq!(v, Vec3::ZERO);
            continue;
        };
        let exact =
            (f64::from(v.x).powi(2) + f64::from(v.y).powi(2) + f64::from(v.z).powi(2)).sqrt();
        let length_bound = 2.5 * f64::from(UNIT_ROUNDOFF) * exact + 2f64.powi(-74);
        assert!(
            (f64::from(l) - exact).abs() <= length_bound,
            "|{v}| = {exact}, not {l}"
        );
        let len = (f64::from(n.x).powi(2) + f64::from(n.y).powi(2) + f64::from(n.z).powi(2)).sqrt();
        assert!((len - 1.0).abs() <= tolerance, "{v} → {n}: {len}");
    }
}
