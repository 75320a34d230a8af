//! Fuzz target `kdop`: the k-DOP's conservative promise on arbitrary input.
//!
//! # Input
//!
//! Byte 0 selects the mode (see the crate docs). Raw mode reads as f32 bits
//! the origin, the direction, a fourth direction (after the three axes), the
//! four lower and four upper bounds, and `t_min`, `t_max`. Structured mode
//! reads the scale s = 2^k (1 byte), a fourth direction in [−1, 1]³
//! (12 bytes), a centre at s·[−1, 1]³ (12 bytes) and per slab a half-width
//! s·2^−j·[0, 1] (4 × 5 bytes), the origin at centre + 4s·[−1, 1]³
//! (12 bytes), the direction aimed at centre + s·[−1, 1]³ or, one time in
//! four, with one component exactly ±0 (1 + 12 + 1 bytes), and the range.
//!
//! # Invariants
//!
//! For every valid ray and k-DOP: if the reference says the ray's own line
//! (its f32 origin and unit direction) meets the k-DOP in the range, the
//! k-DOP does not reject it, and over the whole line its interval contains
//! the reference's; the interval is finite-ordered (t0 ≤ t1, no NaN); the
//! per-ray values give the same answer shared or fresh.

#![no_main]

use libfuzzer_sys::fuzz_target;
use rayhit::glam::Vec3;
use rayhit::{Interval, Kdop, KdopAxes, KdopRay};
use rayhit_fuzz::{aim, is_raw_mode, make_ray, pow2, Bytes};
use rayhit_reference::kdop as reference;

#[derive(Clone, Copy, Debug)]
struct Case {
    origin: [f32; 3],
    direction: [f32; 3],
    normals: [[f32; 3]; 4],
    lo: [f32; 4],
    hi: [f32; 4],
    range: Interval,
}

fn decode(data: &[u8]) -> Case {
    let mut b = Bytes::new(data);
    let axes = |n: [f32; 3]| [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], n];
    if is_raw_mode(b.byte()) {
        let (origin, direction, n) = (b.raw3(), b.raw3(), b.raw3());
        let lo = [b.raw(), b.raw(), b.raw(), b.raw()];
        let hi = [b.raw(), b.raw(), b.raw(), b.raw()];
        return Case {
            origin,
            direction,
            normals: axes(n),
            lo,
            hi,
            range: Interval::new(b.raw(), b.raw()),
        };
    }
    let scale = b.scale();
    let n = b.signed3().map(|x| x as f32);
    let c = b.signed3().map(|x| x * scale);
    let normals = axes(n);
    let mut lo = [0.0; 4];
    let mut hi = [0.0; 4];
    for i in 0..4 {
        let j = b.byte();
        let w = scale * pow2(-i32::from(j % 24)) * b.unit();
        let m = normals[i].map(f64::from);
        let len = (m[0] * m[0] + m[1] * m[1] + m[2] * m[2]).sqrt();
        let mid = m[0] * c[0] + m[1] * c[1] + m[2] * c[2];
        lo[i] = (mid - w * len) as f32;
        hi[i] = (mid + w * len) as f32;
    }
    let origin = b.signed3().map(|x| x * 4.0 * scale);
    let origin = [0, 1, 2].map(|i| (c[i] + origin[i]) as f32);
    let mode = b.choice(4);
    let t = b.signed3();
    let k = usize::from(b.byte() % 3);
    let target = [0, 1, 2].map(|i| (c[i] + scale * t[i]) as f32);
    let mut direction = aim(origin, target);
    if mode == 0 {
        direction[k] = if t[k] < 0.0 { -0.0 } else { 0.0 };
    }
    Case {
        origin,
        direction,
        normals,
        lo,
        hi,
        range: b.range(scale),
    }
}

fn check(case: &Case) {
    let Some(ray) = make_ray(case, case.origin, case.direction) else {
        return;
    };
    let (Ok(axes), Ok(kdop)) = (
        KdopAxes::new(case.normals.map(Vec3::from)),
        Kdop::new(case.lo, case.hi),
    ) else {
        return;
    };
    let per_ray = KdopRay::new(&axes, &ray);
    let own = reference::span(
        ray.origin().to_array(),
        ray.direction().to_array(),
        &case.normals,
        &case.lo,
        &case.hi,
    );
    for range in [case.range, Interval::POSITIVE, Interval::ALL] {
        let got = kdop.interval(&per_ray, range);
        if let Some((t0, t1)) = got {
            assert!(t0 <= t1, "an unordered interval {got:?} on {case:?}");
        }
        let meets = own.is_some_and(|s| s.overlaps(f64::from(range.min), f64::from(range.max)));
        assert!(
            !meets || got.is_some(),
            "rejected a ray whose line meets the k-DOP at {own:?} over {range:?}: {case:?}"
        );
        assert_eq!(got, kdop.interval(&KdopRay::new(&axes, &ray), range));
    }
    if let (Some(s), Some((t0, t1))) = (own, kdop.interval(&per_ray, Interval::ALL)) {
        assert!(
            f64::from(t0) <= s.t_enter && f64::from(t1) >= s.t_exit,
            "[{t0}, {t1}] does not contain {s:?} on {case:?}"
        );
    }
}

fuzz_target!(|data: &[u8]| {
    check(&decode(data));
});
