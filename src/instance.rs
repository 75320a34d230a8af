//! Affine instancing (notes, slide 13: "transform the ray back to object
//! space"): any [`Surface`] placed in the world by x ↦ M·x + c, and the
//! oriented box, the cube [−1, 1]³ through an instance.
//!
//! **Representation.** A `Mat3` M (glam's column-major 3×3, read here by
//! rows) and a `Vec3` translation c, not glam's `Affine3A`: `Affine3A`
//! holds `Vec3A`s (16 bytes each, 48 + 16 bytes with padding against
//! 36 + 12) and the crate's API type is `Vec3`; more to the point, every
//! product below is written out with its own order of summation, so that
//! the bits are the same on every target and the rounding can be counted.
//!
//! **Construction** ([`Instance::new`]) validates M and c, then inverts M
//! once, in f32 (no f64: the core is f32 only, for bit-identical results on
//! Cortex-M):
//!
//! 1. M is scaled by a power of two so that its largest entry lies in
//!    [1, 4) (exact), so that the determinant neither underflows nor
//!    overflows.
//! 2. The adjugate over the determinant gives an estimate X₀ of M⁻¹ with a
//!    relative error of about κ·γ₆ (κ the condition number).
//! 3. Two steps of Newton–Schulz refinement, X ← X + X·(I − M·X), with the
//!    residual I − M·X computed as a compensated dot product
//!    ([`math::compensated_dot`]), as accurate as in twice the precision:
//!    each step squares the relative residual, down to the κ·u that a
//!    matrix of f32 entries can reach.
//! 4. Even the correctly rounded f32 inverse has a residual of about κ·u
//!    (each entry's rounding, times |M|), which would perturb the instance
//!    by κ·u of its size (the fuzzer found a box with κ = 957 whose rays
//!    were off by 6·10⁻⁵ of it): the next correction X_lo = X·(I − M·X) is
//!    kept as a low part, so that X + X_lo has a residual of about
//!    u + (κu)², and the query applies both.
//! 5. The residual of the pair, max |I − M·(X + X_lo)|ᵢⱼ, is measured
//!    (compensated): if it exceeds 2⁻¹⁶ the inverse is refused. So is any M
//!    whose Frobenius condition number ‖M‖_F·‖X‖_F exceeds
//!    [`MAX_CONDITION`] = 2¹⁶ (below it, κ·γ₆ < 2⁻⁴ and the refinement
//!    converges from step 2's estimate).
//!
//! The inverse transpose, which maps normals, is X read by columns: no
//! second matrix is stored (the high part only: a normal's direction is
//! within about κ·u of exact, 2.5u measured on the oriented boxes).
//!
//! **The query**, step by step:
//!
//! 1. The origin is moved along the line to its point nearest c, at
//!    t₀ = (c − o)·d, and that point's offset from c, w = o + t₀·d − c, is
//!    computed accurately (o − c and t₀·dᵢ split exactly by TwoSum and
//!    TwoProduct, the nearly cancelling leading parts summed exactly).
//!    This is what keeps a far instance accurate: the object origin
//!    o′ = X·w is then a few object sizes from the object, so the rounding
//!    of o′ and of d′ = X·d moves the object line by a few u of the
//!    object's size, not of the distance (without the move, at D/r = 10⁶
//!    the wrong-classification rate was 6·10⁻⁴). It pays for near origins
//!    too: t = t₀ + s/L then has a small s, whose errors count less (with
//!    the move skipped within four object sizes, p99 at D/r = 1 was 3.9
//!    ULP instead of 2.7). The world ray's own f32 line is left unchanged:
//!    t₀ is an f32 number, part of t. For κ_F above
//!    [`COMPENSATE_ABOVE`] = 16 both products are compensated dot products
//!    ([`math::compensated_dot`]) with both parts of the inverse, as
//!    accurate as in twice the precision, so that an ill-conditioned M
//!    (whose terms cancel by up to κ) does not move the object line by
//!    κ·u; below, plain f32 (three products and two sums a component).
//! 2. The ray [`Ray`] stores a unit direction, so the object ray is
//!    o′ + s·ê with ê = d′/L and L = |d′|, and a world distance is
//!    t = t₀ + s/L. The range's ends go to object distances (t − t₀)·L,
//!    widened by their rounding, and each crossing's world t is checked
//!    against the open range itself (a crossing the widening admitted
//!    below `range.min` is skipped for the next one, up to four
//!    times).
//! 3. If o′ still lies beyond [`MAX_COORD`] (an instance over 2⁴⁰ of its
//!    own sizes from the line), the object origin is moved along the line
//!    to the point nearest the object's origin, o″ = o′ − (o′·ê)·ê, and
//!    the move added to t₀; a line that still passes farther than
//!    `MAX_COORD` from the object's origin misses.
//! 4. The object's own query, on the object ray.
//! 5. The hit back in the world: t = t₀ + s/L, the normal
//!    normalise(M⁻ᵀ·n′) (the inverse transpose keeps normals perpendicular
//!    to the surface and outward, for mirrors too: (M⁻ᵀn)·(Mn) = |n|² > 0),
//!    and `entering` unchanged (x ↦ M·x + c maps inside to inside).
//! 6. The error bound, derived a posteriori so that it holds however
//!    inaccurate steps 1–5 were: with p′ = the object ray's `at(s)` (the
//!    point the object's bound e′ speaks of), there is a y on the object's
//!    surface with |p′ − y| ≤ e′, so M·y + c is on the world surface and the
//!    world point q = `ray.at(t)` is within
//!    |q − (M·p′ + c)| + ‖M‖₂·e′ of it. P = M·p′ + c is computed in f32
//!    with the user's M (no inverse involved), each component within
//!    γ₄·(Σⱼ|mᵢⱼ·p′ⱼ| + |cᵢ|) of exact, and the Euclidean |q − P| is bounded
//!    by the sum of the component differences. ‖M‖₂ is bounded by the
//!    Frobenius norm, rounded up at construction. The sum is inflated by
//!    γ₈ for its own roundings.
//!
//! **Accuracy.** t carries the object query's error plus the roundings of
//! steps 1, 2 and 5. Measured for the oriented box against the f64
//! reference (`tests/instance.rs`, 10⁵ rays a scale): p99 2.7, 1.3, 1.3,
//! 1.1 ULP at D/r = 1, 10², 10⁴, 10⁶ (max 7.6 ULP, at D/r = 1), and wrong
//! classification 0, 0, 0, 2·10⁻⁵; for the ellipsoid p99 2.1 … 0.9 ULP.
//! The identity instance is not bit-identical to the bare shape (step 1
//! moves the origin, and ê is d renormalised): for a box t is within 4 ULP
//! of the bare t (two thirds of the hits are identical), for a sphere
//! within 4 + 4/cos θ ULP at incidence θ.
//!
//! **Cost.** About 150 flops beyond the object's query: the move of the
//! origin (error-free products and sums, 90), the two matrix products
//! (30), `Ray::new`'s normalisation of ê, and for a hit the normal's
//! normalisation and the bound (40). `tradeoff` measures the oriented box
//! at 100–140 ns a ray against 60–65 for parry3d's `Cuboid` with a pose on
//! a loaded x86_64 host (30 for the axis-aligned box alone).
//! [`Surface::any_hit`] skips the normal and the bound but runs the
//! object's closest hit, so that it honours the world range exactly as
//! [`Surface::closest_hit`] does.

// The validation and the range checks are written `!(x > 0.0)`, `!(a < b)`
// on purpose: they are true for NaN, which must be refused too.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::hit::{Full, Hit, Span, SpanSink};
use crate::math::{self, gamma, DefaultBackend};
use crate::ray::{Interval, Ray, MAX_COORD};
use crate::shape::{Bounds, Solid, Surface};
#[cfg(feature = "box")]
use glam::Quat;
use glam::{Mat3, Vec3};

#[cfg(feature = "box")]
use crate::shapes::boxes::Aabb;

/// The largest Frobenius condition number ‖M‖_F·‖M⁻¹‖_F an [`Instance`]
/// accepts, 2¹⁶ = 65 536 (a box 1 : 20 000 in its sides, or a shear of
/// about 1 : 250). Below it the refined inverse, in two f32 parts, has a
/// residual of about u + (κu)² (see the module docs); above it f32 cannot
/// invert M reliably. Near the bound a general (not diagonal-like) M can
/// still fail the residual check of 2⁻¹⁶ and be refused as
/// [`InstanceError::IllConditioned`].
pub const MAX_CONDITION: f32 = 65_536.0;

/// The largest magnitude of an entry of M or of M⁻¹ an [`Instance`]
/// accepts, 2³² ≈ 4.3·10⁹: with coordinates up to [`MAX_COORD`] = 2⁴⁰,
/// every transformed point, distance and bound then stays below 2⁷⁶, far
/// from f32 overflow.
pub const MAX_SCALE: f32 = 4_294_967_296.0;

/// The condition number above which the query applies the inverse by
/// compensated dot products, 16. Below it the plain products' error,
/// γ₃·Σ|Xᵢⱼ·wⱼ| ≤ √3·κ·γ₃ of the object coordinates, is small enough for
/// the accuracy bars (the oriented boxes of `tests/instance.rs` have
/// κ_F ≤ 12; their p99 is 2.7 ULP at D/r = 1 this way, 2.5 compensated),
/// and it saves about 400 flops a query.
pub const COMPENSATE_ABOVE: f32 = 16.0;

/// The residual max |I − M·M̃⁻¹| above which the computed inverse is
/// refused (never reached below [`MAX_CONDITION`]; a safeguard).
const MAX_RESIDUAL: f32 = 1.0 / 65_536.0;

/// How many object crossings on or below the range's start (admitted by
/// the widened object range) a query skips before it gives up.
const RETRIES: usize = 4;

/// Step 6's inflation of the bound's sum, 1 + γ₈.
const BOUND_INFLATE: f32 = 1.0 + gamma(8);

/// Step 6's rounding of one component of P = M·p′ + c (three products and
/// three sums, γ₆ to cover the f32 evaluation of the bound itself too).
const POINT_ROUNDING: f32 = gamma(6);

/// A shape `S` placed in the world by the affine map x ↦ M·x + c.
///
/// It is a [`Surface`] for every surface `S`, and a [`Solid`] when `S` is
/// one (spans mapped back to world t). Size: `S` plus 128 bytes (M, its
/// inverse in two parts, c, ‖M‖ and a flag).
///
/// An ellipsoid is a sphere through a non-uniform scale:
///
/// ```
/// use rayhit::{Instance, Interval, Ray, Sphere, Surface, glam::{Mat3, Vec3}};
/// let unit = Sphere::new(Vec3::ZERO, 1.0)?;
/// // Semi-axes 4, 2, 1, centred at (0, 0, 10).
/// let m = Mat3::from_diagonal(Vec3::new(4.0, 2.0, 1.0));
/// let ellipsoid = Instance::new(unit, m, Vec3::new(0.0, 0.0, 10.0))?;
/// let ray = Ray::new(Vec3::new(0.0, -10.0, 10.0), Vec3::Y)?;
/// let hit = ellipsoid.closest_hit(&ray, Interval::POSITIVE).expect("aimed at it");
/// assert_eq!(hit.t, 8.0); // world distance: 10 − 2, not the object's 10 − 1
/// assert_eq!(hit.normal, -Vec3::Y);
/// assert!(hit.entering && hit.error < 1e-5);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Instance<S> {
    shape: S,
    /// M by rows.
    linear: [[f32; 3]; 3],
    /// M⁻¹ by rows, refined (module docs, construction step 3).
    inverse: [[f32; 3]; 3],
    /// The low part of M⁻¹ (construction step 4): `inverse + inverse_lo`
    /// is M⁻¹ to about u + (κu)².
    inverse_lo: [[f32; 3]; 3],
    /// Whether κ_F exceeds [`COMPENSATE_ABOVE`]: the query then applies
    /// both parts of the inverse by compensated dot products.
    compensate: bool,
    translation: Vec3,
    /// ‖M‖_F rounded up: a bound on ‖M‖₂.
    norm: f32,
}

/// The oriented box: the cube [−1, 1]³ through an instance, so that M's
/// columns are the box's half-axes. Made by
/// [`Instance::oriented_box`] or by [`Instance::new`] from any invertible
/// M. A [`Solid`]: at most one span.
#[cfg(feature = "box")]
pub type OrientedBox = Instance<Aabb>;

/// Why [`Instance::new`] or [`Instance::oriented_box`] refused its input.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum InstanceError {
    /// An entry of the linear part M is NaN or infinite.
    LinearNotFinite,
    /// A component of the translation (the centre) is NaN or infinite.
    TranslationNotFinite,
    /// A component of the translation exceeds [`MAX_COORD`] in magnitude.
    TranslationTooFar,
    /// M is singular: its determinant is zero (or underflows even after
    /// rescaling).
    NotInvertible,
    /// M's condition number exceeds [`MAX_CONDITION`], or its computed
    /// inverse does not pass the residual check: f32 cannot invert it
    /// reliably.
    IllConditioned,
    /// An entry of M or of M⁻¹ exceeds [`MAX_SCALE`] in magnitude.
    ScaleOutOfRange,
    /// A half extent of an oriented box is NaN, infinite, zero or negative.
    HalfExtentsInvalid,
    /// The rotation quaternion is not finite or not of unit length to
    /// within 2⁻¹⁰.
    RotationNotUnit,
}

impl core::fmt::Display for InstanceError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            InstanceError::LinearNotFinite => "instance matrix is not finite",
            InstanceError::TranslationNotFinite => "instance translation is not finite",
            InstanceError::TranslationTooFar => "instance translation exceeds MAX_COORD",
            InstanceError::NotInvertible => "instance matrix is singular",
            InstanceError::IllConditioned => "instance matrix is too ill-conditioned for f32",
            InstanceError::ScaleOutOfRange => "instance matrix or its inverse exceeds MAX_SCALE",
            InstanceError::HalfExtentsInvalid => "oriented box half extents are not positive",
            InstanceError::RotationNotUnit => "oriented box rotation is not a unit quaternion",
        })
    }
}

impl core::error::Error for InstanceError {}

type Rows = [[f32; 3]; 3];

/// Row i of `m` times v, summed left to right (no fused multiply-add).
#[inline]
fn row_dot(r: [f32; 3], v: [f32; 3]) -> f32 {
    (r[0] * v[0] + r[1] * v[1]) + r[2] * v[2]
}

/// m·v by rows.
#[inline]
fn mul(m: &Rows, v: [f32; 3]) -> [f32; 3] {
    [row_dot(m[0], v), row_dot(m[1], v), row_dot(m[2], v)]
}

/// mᵀ·v (column j of m dotted with v), for normals through the inverse.
#[inline]
fn mul_transpose(m: &Rows, v: [f32; 3]) -> [f32; 3] {
    let col = |j: usize| [m[0][j], m[1][j], m[2][j]];
    [row_dot(col(0), v), row_dot(col(1), v), row_dot(col(2), v)]
}

/// The residual R = I − m·x, each entry a compensated dot product.
fn residual(m: &Rows, x: &Rows) -> Rows {
    let mut r = [[0.0; 3]; 3];
    for (i, ri) in r.iter_mut().enumerate() {
        for (j, rij) in ri.iter_mut().enumerate() {
            let id = if i == j { 1.0 } else { 0.0 };
            // [m_i0, m_i1, m_i2, -1] · [x_0j, x_1j, x_2j, id]: 1 − Σ exactly
            // cancelled in the compensated sum.
            let v = math::compensated_dot(
                [m[i][0], m[i][1], m[i][2], -1.0],
                [x[0][j], x[1][j], x[2][j], id],
            );
            *rij = -v;
        }
    }
    r
}

/// The largest |entry|.
fn max_entry(m: &Rows) -> f32 {
    let mut best = 0.0;
    for r in m {
        let a = math::max_abs(Vec3::from(*r));
        // NaN compares false: checked finite before.
        if a > best {
            best = a;
        }
    }
    best
}

/// ‖m‖_F, rounded up (γ₁₀ covers the nine squares, eight sums, the root).
fn frobenius_up(m: &Rows) -> f32 {
    let mut s = 0.0;
    for r in m {
        for &x in r {
            s += x * x;
        }
    }
    math::next_up(math::sqrt(s) * (1.0 + gamma(10)))
}

fn from_mat3(m: Mat3) -> Rows {
    let r = |i: usize| m.row(i).to_array();
    [r(0), r(1), r(2)]
}

fn to_mat3(m: &Rows) -> Mat3 {
    Mat3::from_cols_array_2d(m).transpose()
}

/// Steps 1–5 of the construction: the refined inverse of m (finite), as
/// a high part and a low part.
fn invert(m: &Rows) -> Result<(Rows, Rows, f32), InstanceError> {
    let big = max_entry(m);
    if !(big > 0.0) {
        return Err(InstanceError::NotInvertible);
    }
    // 1. Scale into [1, 4) by a power of two (exact, entries ≤ 2³² so no
    //    overflow, and the factor is normal since big ≥ 2⁻³²·... see below).
    let s = math::rescale_factor(big);
    let a: Rows = m.map(|r| r.map(|x| x * s));
    // 2. Adjugate over determinant.
    let cof =
        |i0: usize, i1: usize, j0: usize, j1: usize| a[i0][j0] * a[i1][j1] - a[i0][j1] * a[i1][j0];
    let c00 = cof(1, 2, 1, 2);
    let c01 = -cof(1, 2, 0, 2);
    let c02 = cof(1, 2, 0, 1);
    let det = (a[0][0] * c00 + a[0][1] * c01) + a[0][2] * c02;
    if !(math::abs(det) > 0.0) || !det.is_finite() {
        return Err(InstanceError::NotInvertible);
    }
    let inv_det = 1.0 / det;
    // Adjugate = transpose of the cofactor matrix.
    let adj: Rows = [
        [c00, -cof(0, 2, 1, 2), cof(0, 1, 1, 2)],
        [c01, cof(0, 2, 0, 2), -cof(0, 1, 0, 2)],
        [c02, -cof(0, 2, 0, 1), cof(0, 1, 0, 1)],
    ];
    let mut x: Rows = adj.map(|r| r.map(|v| v * inv_det));
    if !x.iter().flatten().all(|v| v.is_finite()) {
        return Err(InstanceError::IllConditioned);
    }
    // The condition number, from the estimate (a scale-free quantity).
    let kappa = frobenius_up(&a) * frobenius_up(&x);
    if !(kappa <= MAX_CONDITION) {
        return Err(InstanceError::IllConditioned);
    }
    // 3. Two Newton–Schulz steps: X ← X + X·R, R = I − A·X.
    for _ in 0..2 {
        let r = residual(&a, &x);
        let mut next = x;
        for (i, row) in next.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                let corr = (x[i][0] * r[0][j] + x[i][1] * r[1][j]) + x[i][2] * r[2][j];
                *v = x[i][j] + corr;
            }
        }
        x = next;
    }
    // 4. The low part: even the correctly rounded f32 inverse leaves a
    //    residual of about κ·u (each entry's rounding times |A|), which
    //    would perturb the instance by κ·u of its size; X_lo = X·R is the
    //    next Newton correction, kept apart, so that X + X_lo has a residual
    //    of about u + (κu)².
    let r = residual(&a, &x);
    let mut lo = [[0.0; 3]; 3];
    for (i, row) in lo.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = (x[i][0] * r[0][j] + x[i][1] * r[1][j]) + x[i][2] * r[2][j];
        }
    }
    // 5. The residual of the pair, compensated.
    let mut worst = 0.0;
    for (i, ai) in a.iter().enumerate() {
        for j in 0..3 {
            let id = if i == j { 1.0 } else { 0.0 };
            let v = math::compensated_dot(
                [ai[0], ai[1], ai[2], ai[0], ai[1], ai[2], -1.0],
                [x[0][j], x[1][j], x[2][j], lo[0][j], lo[1][j], lo[2][j], id],
            );
            if !(math::abs(v) <= worst) {
                worst = math::abs(v);
            }
        }
    }
    if !(worst <= MAX_RESIDUAL) {
        return Err(InstanceError::IllConditioned);
    }
    // Undo the scaling: (s·M)⁻¹ = M⁻¹/s, so M⁻¹ = s·X (exact unless the
    // entries leave the normal range, which MAX_SCALE excludes below).
    let hi: Rows = x.map(|r| r.map(|v| v * s));
    let lo: Rows = lo.map(|r| r.map(|v| v * s));
    if !(max_entry(&hi) <= MAX_SCALE) {
        return Err(InstanceError::ScaleOutOfRange);
    }
    Ok((hi, lo, kappa))
}

/// The unit rotation matrix of a quaternion (x, y, z, w), normalised first.
#[cfg(feature = "box")]
fn rotation_rows(q: Quat) -> Option<Rows> {
    let (x, y, z, w) = (q.x, q.y, q.z, q.w);
    let n2 = (x * x + y * y) + (z * z + w * w);
    if !n2.is_finite() || math::abs(n2 - 1.0) > 1.0 / 1024.0 {
        return None;
    }
    // Scale by 1/|q|² inside the products (2/n2 for the doubled terms).
    let k = 2.0 / n2;
    let (xx, yy, zz) = (x * x * k, y * y * k, z * z * k);
    let (xy, xz, yz) = (x * y * k, x * z * k, y * z * k);
    let (wx, wy, wz) = (w * x * k, w * y * k, w * z * k);
    Some([
        [1.0 - (yy + zz), xy - wz, xz + wy],
        [xy + wz, 1.0 - (xx + zz), yz - wx],
        [xz - wy, yz + wx, 1.0 - (xx + yy)],
    ])
}

impl<S> Instance<S> {
    /// `shape` placed by x ↦ `linear`·x + `translation`.
    ///
    /// Errors, in this order: a non-finite entry of `linear`
    /// ([`InstanceError::LinearNotFinite`]), a non-finite or too distant
    /// translation, an entry of `linear` beyond [`MAX_SCALE`]
    /// ([`InstanceError::ScaleOutOfRange`]), a singular M
    /// ([`InstanceError::NotInvertible`]), a condition number beyond
    /// [`MAX_CONDITION`] ([`InstanceError::IllConditioned`]), an entry of
    /// M⁻¹ beyond [`MAX_SCALE`]. Mirrors (det M < 0) and shears are
    /// accepted. Cost: the inversion, about 400 flops, once.
    ///
    /// ```
    /// use rayhit::{Instance, InstanceError, Sphere, glam::{Mat3, Vec3}};
    /// let ball = Sphere::new(Vec3::ZERO, 1.0).unwrap();
    /// let flat = Mat3::from_diagonal(Vec3::new(1.0, 1.0, 0.0));
    /// assert_eq!(Instance::new(ball, flat, Vec3::ZERO).err(), Some(InstanceError::NotInvertible));
    /// let nan = Mat3::from_diagonal(Vec3::new(1.0, f32::NAN, 1.0));
    /// assert_eq!(Instance::new(ball, nan, Vec3::ZERO).err(), Some(InstanceError::LinearNotFinite));
    /// let mirror = Mat3::from_diagonal(Vec3::new(-1.0, 1.0, 1.0));
    /// assert!(Instance::new(ball, mirror, Vec3::ZERO).is_ok());
    /// ```
    pub fn new(shape: S, linear: Mat3, translation: Vec3) -> Result<Self, InstanceError> {
        let m = from_mat3(linear);
        if !m.iter().flatten().all(|v| v.is_finite()) {
            return Err(InstanceError::LinearNotFinite);
        }
        if !translation.is_finite() {
            return Err(InstanceError::TranslationNotFinite);
        }
        if math::max_abs(translation) > MAX_COORD {
            return Err(InstanceError::TranslationTooFar);
        }
        if max_entry(&m) > MAX_SCALE {
            return Err(InstanceError::ScaleOutOfRange);
        }
        let (inverse, inverse_lo, kappa) = invert(&m)?;
        Ok(Instance {
            shape,
            linear: m,
            inverse,
            inverse_lo,
            compensate: kappa > COMPENSATE_ABOVE,
            translation,
            norm: frobenius_up(&m),
        })
    }

    /// The placed shape, in object space.
    #[inline]
    pub fn shape(&self) -> &S {
        &self.shape
    }

    /// The linear part M, as given.
    #[inline]
    pub fn linear(&self) -> Mat3 {
        to_mat3(&self.linear)
    }

    /// The stored inverse of M, its high part (refined: max |I − M·M⁻¹|
    /// about κ·u; the query also applies a low part that brings it to
    /// about u + (κu)²).
    #[inline]
    pub fn inverse(&self) -> Mat3 {
        to_mat3(&self.inverse)
    }

    /// The translation c.
    #[inline]
    pub fn translation(&self) -> Vec3 {
        self.translation
    }

    /// The world point of an object-space point, M·p + c (rounded).
    #[inline]
    pub fn to_world(&self, p: Vec3) -> Vec3 {
        Vec3::from(mul(&self.linear, p.to_array())) + self.translation
    }

    /// Steps 1–3 of the query: the object ray, the scale L = |M⁻¹d|, and
    /// the world t₀ of the object ray's origin, so that a world distance is
    /// t = t₀ + s/L for the object distance s. `None` if the line passes
    /// too far from the object.
    #[inline]
    fn object_ray(&self, ray: &Ray) -> Option<(Ray, f32, f32)> {
        let (o, d, c) = (
            ray.origin().to_array(),
            ray.direction().to_array(),
            self.translation.to_array(),
        );
        // 1. The line's point nearest c, at t₀ = (c − o)·d (any f32 value
        //    will do), and w = o + t₀·d − c accurately: o − c and t₀·dᵢ
        //    split exactly (TwoSum, TwoProduct), their leading parts summed
        //    exactly (TwoSum: they nearly cancel), the tails added.
        let mut t0 = 0.0;
        for i in 0..3 {
            t0 += (c[i] - o[i]) * d[i];
        }
        let mut w = [0.0; 3];
        for i in 0..3 {
            let (h, l) = math::two_sum(o[i], -c[i]);
            let (p, e) = math::two_product(t0, d[i]);
            let (s, f) = math::two_sum(h, p);
            w[i] = s + ((l + e) + f);
        }
        // o′ = X·w and d′ = X·d as compensated dot products: for an
        // ill-conditioned M the terms cancel by up to κ, and plain f32
        // would move the object line by κ·u (the fuzzer found a miss by
        // 6·10⁻⁵ of a box with κ = 957 reported as a hit).
        let (x, xl) = (&self.inverse, &self.inverse_lo);
        let (op, dp) = if self.compensate {
            // The low part's products are κu smaller: plain f32 suffices.
            (
                [0, 1, 2].map(|i| math::compensated_dot(x[i], w) + row_dot(xl[i], w)),
                [0, 1, 2].map(|i| math::compensated_dot(x[i], d) + row_dot(xl[i], d)),
            )
        } else {
            (mul(x, w), mul(x, d))
        };
        // 2. ê by `Ray::new`'s normalisation, and L = d′·ê: d′ and ê are
        //    parallel, so the three products have one sign and the dot
        //    product is within γ₃ of |d′|·|ê| (|ê| within u of 1), with no
        //    second square root.
        let dp = Vec3::from(dp);
        let object = Ray::new(Vec3::from(op), dp).ok()?;
        let e = object.direction();
        let len = dp.dot(e);
        if !(len > 0.0) {
            return None;
        }
        // 3. Move a too-distant origin to the line's point nearest the
        //    object's origin.
        let mut origin = object.origin();
        if math::max_abs(origin) > MAX_COORD {
            let shift = -origin.dot(e);
            origin += e * shift;
            t0 += shift / len;
            let object = Ray::new(origin, e).ok()?;
            return Some((object, len, t0));
        }
        Some((object, len, t0))
    }

    /// The world range as object distances (step 2), widened by the
    /// rounding of the conversion, γ₄·(|end| + |t₀|)·L, so that no crossing
    /// inside the world range is left out; the world t is checked again.
    #[inline]
    fn object_range(range: Interval, len: f32, t0: f32) -> Interval {
        let end = |t: f32| (t - t0) * len;
        let slack = |t: f32| (math::abs(t) + math::abs(t0)) * len * gamma(4);
        Interval::new(
            end(range.min) - slack(range.min),
            end(range.max) + slack(range.max),
        )
    }

    /// Steps 2–5 without the normal and the bound: the first object
    /// crossing whose world t = t₀ + s/L lies in the open `range`, and that
    /// t. Crossings that the widened object range admits but whose world t
    /// falls on or below `range.min` are skipped (at most
    /// `RETRIES` of them: more crossings within a few ULP of `range.min`
    /// than that are taken as a miss).
    #[inline]
    fn crossing(&self, ray: &Ray, range: Interval) -> Option<(Ray, Hit, f32)>
    where
        S: Surface,
    {
        if !(range.min < range.max) {
            return None;
        }
        let (object, len, t0) = self.object_ray(ray)?;
        let mut r = Self::object_range(range, len, t0);
        for _ in 0..RETRIES {
            let h = self.shape.closest_hit(&object, r)?;
            let t = t0 + h.t / len;
            if t >= range.max {
                return None;
            }
            if t > range.min {
                return Some((object, h, t));
            }
            r.min = h.t;
        }
        None
    }

    /// Steps 5–6: the object hit `h` (on `object`) as a world hit at `t`.
    fn world_hit(&self, ray: &Ray, object: &Ray, h: &Hit, t: f32) -> Hit {
        // 5. The normal through the inverse transpose.
        let n = mul_transpose(&self.inverse, h.normal.to_array());
        let normal = match math::normalize::<DefaultBackend>(Vec3::from(n)) {
            Some((u, _)) => u,
            None => h.normal,
        };
        if !t.is_finite() {
            // A span end at ±∞: no point, no error.
            return Hit {
                t,
                normal,
                error: 0.0,
                entering: h.entering,
            };
        }
        // 6. P = M·p′ + c and the bound.
        let p = h.point(object).to_array();
        let q = ray.at(t).to_array();
        let c = self.translation.to_array();
        let mut sum = 0.0;
        for i in 0..3 {
            let r = self.linear[i];
            let pi = row_dot(r, p) + c[i];
            let magnitude = (math::abs(r[0] * p[0]) + math::abs(r[1] * p[1]))
                + (math::abs(r[2] * p[2]) + math::abs(c[i]));
            sum += math::abs(q[i] - pi) + magnitude * POINT_ROUNDING;
        }
        let error = (sum + self.norm * h.error) * BOUND_INFLATE;
        Hit {
            t,
            normal,
            error,
            entering: h.entering,
        }
    }
}

#[cfg(feature = "box")]
impl Instance<Aabb> {
    /// The oriented box of centre `centre`, half extents `half_extents`
    /// along its own axes, and orientation `rotation`: the cube [−1, 1]³
    /// through M = R·diag(half_extents), R the rotation of the quaternion.
    ///
    /// The quaternion must be finite and of unit length to within 2⁻¹⁰
    /// ([`InstanceError::RotationNotUnit`]); it is normalised inside the
    /// matrix (each entry of R within about 4u of the exact rotation of
    /// the normalised quaternion). The half extents must be finite and
    /// positive ([`InstanceError::HalfExtentsInvalid`]); then the errors
    /// of [`Instance::new`] apply (a box with sides in a ratio beyond about
    /// 1 : 20 000 is refused as ill-conditioned).
    ///
    /// ```
    /// use rayhit::{Instance, Interval, OrientedBox, Ray, Solid, Spans, Surface, glam::{Quat, Vec3}};
    /// // A 2 × 1 × 1 box at (5, 0, 0), turned 45° about z.
    /// let turned = Quat::from_rotation_z(core::f32::consts::FRAC_PI_4);
    /// let b: OrientedBox = Instance::oriented_box(Vec3::new(5.0, 0.0, 0.0), Vec3::new(1.0, 0.5, 0.5), turned)?;
    /// let ray = Ray::new(Vec3::ZERO, Vec3::X)?;
    /// let hit = b.closest_hit(&ray, Interval::POSITIVE).expect("aimed at the centre");
    /// // Along x the ray meets the box's axes at 45°: the faces y′ = ±0.5
    /// // bound it, |s·sin 45°| ≤ 0.5 for s the distance from the centre.
    /// let half_chord = 0.5 * core::f32::consts::SQRT_2;
    /// assert!((hit.t - (5.0 - half_chord)).abs() < 1e-5);
    /// assert!(hit.entering && (hit.normal.length() - 1.0).abs() < 1e-6);
    /// let mut spans = Spans::<1>::new();
    /// b.spans(&ray, Interval::POSITIVE, &mut spans)?;
    /// assert!((spans[0].exit.t - (5.0 + half_chord)).abs() < 1e-5);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn oriented_box(
        centre: Vec3,
        half_extents: Vec3,
        rotation: Quat,
    ) -> Result<OrientedBox, InstanceError> {
        if !centre.is_finite() {
            return Err(InstanceError::TranslationNotFinite);
        }
        let h = half_extents.to_array();
        if !h.iter().all(|x| x.is_finite() && *x > 0.0) {
            return Err(InstanceError::HalfExtentsInvalid);
        }
        let r = rotation_rows(rotation).ok_or(InstanceError::RotationNotUnit)?;
        let m = r.map(|row| [row[0] * h[0], row[1] * h[1], row[2] * h[2]]);
        let cube = Aabb::new(Vec3::NEG_ONE, Vec3::ONE).map_err(|_| InstanceError::NotInvertible)?;
        Instance::new(cube, to_mat3(&m), centre)
    }
}

impl<S: Surface> Surface for Instance<S> {
    /// Steps 1–6: the object's closest hit, in world t, with the normal
    /// through M⁻ᵀ and the a-posteriori error bound.
    fn closest_hit(&self, ray: &Ray, range: Interval) -> Option<Hit> {
        let (object, h, t) = self.crossing(ray, range)?;
        Some(self.world_hit(ray, &object, &h, t))
    }

    /// The same decision as [`Surface::closest_hit`] (the object's closest
    /// hit, so that the world range is honoured exactly), without the
    /// normal and the bound.
    fn any_hit(&self, ray: &Ray, range: Interval) -> bool {
        self.crossing(ray, range).is_some()
    }

    /// The world box of the object's bound, by the centre and |M|·half-size
    /// (exactly the box of the transformed parallelepiped), each side
    /// widened by γ₈ of the magnitudes involved and one more f32 step
    /// outward. [`Bounds::EVERYTHING`] for an unbounded object.
    fn bounds(&self) -> Bounds {
        let b = self.shape.bounds();
        if !(b.min.is_finite() && b.max.is_finite()) {
            return Bounds::EVERYTHING;
        }
        let (lo, hi) = (b.min.to_array(), b.max.to_array());
        let mid = [0, 1, 2].map(|j| 0.5 * lo[j] + 0.5 * hi[j]);
        let half = [0, 1, 2].map(|j| 0.5 * hi[j] - 0.5 * lo[j]);
        let c = self.translation.to_array();
        let mut min = [0.0; 3];
        let mut max = [0.0; 3];
        for i in 0..3 {
            let r = self.linear[i];
            let centre = row_dot(r, mid) + c[i];
            let reach =
                (math::abs(r[0]) * half[0] + math::abs(r[1]) * half[1]) + math::abs(r[2]) * half[2];
            let magnitude = (math::abs(r[0]) * (math::abs(mid[0]) + half[0])
                + math::abs(r[1]) * (math::abs(mid[1]) + half[1]))
                + (math::abs(r[2]) * (math::abs(mid[2]) + half[2]) + math::abs(c[i]));
            let slack = reach + magnitude * gamma(8);
            min[i] = math::next_down(centre - slack);
            max[i] = math::next_up(centre + slack);
        }
        Bounds {
            min: Vec3::from(min),
            max: Vec3::from(max),
        }
    }
}

impl<S: Solid> Solid for Instance<S> {
    /// The object's spans on the object ray, each end mapped to world t
    /// (step 5, unclamped: the ends are not clipped to the range) with its
    /// normal and bound, as the object writes them; spans that no longer
    /// meet `range` after the conversion's rounding are dropped. Returns
    /// [`Full`] if `out` cannot take the spans that remain.
    fn spans<K: SpanSink + ?Sized>(
        &self,
        ray: &Ray,
        range: Interval,
        out: &mut K,
    ) -> Result<(), Full> {
        out.clear();
        if !(range.min < range.max) {
            return Ok(());
        }
        let Some((object, len, start)) = self.object_ray(ray) else {
            return Ok(());
        };
        // The widened object range, and the conversion filtered exactly in
        // `WorldSpans::push`, so that rounding cannot drop a span.
        let mut world = WorldSpans {
            instance: self,
            ray,
            object: &object,
            len,
            start,
            range,
            out,
        };
        self.shape
            .spans(&object, Self::object_range(range, len, start), &mut world)
    }

    fn spans_dyn(&self, ray: &Ray, range: Interval, out: &mut dyn SpanSink) -> Result<(), Full> {
        self.spans(ray, range, out)
    }
}

/// The sink an instance hands its object: each object span goes to world t
/// and on to `out` as it is written, so no second list is needed. Generic
/// over `out`'s type, so that the object's pushes inline.
struct WorldSpans<'a, S, K: ?Sized> {
    instance: &'a Instance<S>,
    ray: &'a Ray,
    object: &'a Ray,
    len: f32,
    start: f32,
    range: Interval,
    out: &'a mut K,
}

impl<S, K: SpanSink + ?Sized> SpanSink for WorldSpans<'_, S, K> {
    fn clear(&mut self) {
        self.out.clear();
    }

    fn push(&mut self, s: Span) -> Result<(), Full> {
        let t0 = self.start + s.enter.t / self.len;
        let t1 = self.start + s.exit.t / self.len;
        let t1 = if t1 < t0 { t0 } else { t1 };
        if !self.range.overlaps(t0, t1) {
            return Ok(());
        }
        let (ray, object) = (self.ray, self.object);
        self.out.push(Span {
            enter: self.instance.world_hit(ray, object, &s.enter, t0),
            exit: self.instance.world_hit(ray, object, &s.exit, t1),
        })
    }
}

#[cfg(feature = "defmt")]
impl<S: defmt::Format> defmt::Format for Instance<S> {
    fn format(&self, f: defmt::Formatter<'_>) {
        let m = &self.linear;
        let c = self.translation;
        defmt::write!(
            f,
            "Instance {{ shape: {}, linear: [[{=f32}, {=f32}, {=f32}], [{=f32}, {=f32}, {=f32}], [{=f32}, {=f32}, {=f32}]], translation: [{=f32}, {=f32}, {=f32}] }}",
            self.shape,
            m[0][0], m[0][1], m[0][2],
            m[1][0], m[1][1], m[1][2],
            m[2][0], m[2][1], m[2][2],
            c.x, c.y, c.z
        )
    }
}
