//! Fuzz target `ffi`: the C API of `rayhit-ffi` driven with arbitrary
//! bytes as shape records, rays, ranges, counts and pointer faults, checked
//! against an oracle written from the header's documentation and rayhit's
//! Rust API.
//!
//! # Input
//!
//! Byte 0 selects raw or structured geometry (see the crate docs); then:
//!
//! 1. the scale s = 2^k, k in [−20, 40] (1 byte), and the number of records
//!    n in [0, 8] (1 byte);
//! 2. each record's kind (1 byte) and contents: all 56 bytes raw (tag and
//!    flags too); a tag among 0–6 and `u32::MAX` with raw flags and payload;
//!    a plausible sphere (centre in s·[−1, 1]³, radius s·2^−j·[1, 2]),
//!    plane (a normal in [−1, 1]³ through a point in s·[−1, 1]³), triangle
//!    (vertices in a cube of side s·2^−j somewhere in s·[−1, 1]³, or, one
//!    time in three, sharing an edge with the previous triangle, reversed,
//!    as a mesh does), box (centre in s·[−1, 1]³, half-sizes
//!    s·2^−j·[0, 1], one axis flat one time in eight), or slab (a normal in
//!    [−1, 1]³ around a point in s·[−1, 1]³, thickness s·2^−j·[0, 1]),
//!    each with flags 0
//!    three times in four, else `RH_FLAG_ONE_SIDED` or raw;
//! 3. the ray: raw f32 bits in raw mode, else an origin in 2s·[−1, 1]³ aimed
//!    at a record's point (one time in two: a sphere's centre, a point of a
//!    plane, a triangle's vertex, edge midpoint or inside, a box's corner,
//!    edge midpoint or centre), random, or along an axis;
//! 4. the t range ([`Bytes::range`]);
//! 5. a fault byte: one time in eight, its next byte's bits make each
//!    pointer NULL or misaligned; one time in sixteen the count becomes
//!    `RH_MAX_SHAPES` + 1 or more (the array still holds n records).
//!
//! # Invariants
//!
//! For `rh_intersect`, `rh_any_hit`, `rh_shape_check` and, on each record,
//! `rh_sphere_intersect`, `rh_plane_intersect`, `rh_triangle_intersect`,
//! `rh_box_intersect` or `rh_slab_intersect` (by its tag; any other tag's
//! payload read as a sphere):
//!
//! - the status is the oracle's: the first refusal in the documented order
//!   (pointers, count, range, ray, then each record's tag, flags and
//!   constructor error, mapped by a table written here from the header), or
//!   `RH_OK`/`RH_MISS` from rayhit's own queries on the same validated
//!   shapes;
//! - on `RH_OK` the hit is bit for bit the closest of rayhit's hits over
//!   the shapes (each queried on the whole range, the lowest index on equal
//!   t), its t is finite and strictly inside the range, its normal finite
//!   and unit, its error finite and ≥ 0, `ray.at(t)` within that error of
//!   the exact surface (the f64 reference), and its index is below n;
//! - on any other status the output buffer is untouched;
//! - `rh_any_hit` says `RH_OK` exactly when `rh_intersect` does;
//! - every status returned has a name.
//!
//! The library never reads past the n records (AddressSanitizer), even when
//! told the count is larger.

#![no_main]

use core::ffi::CStr;
use core::ptr;

use libfuzzer_sys::fuzz_target;
use rayhit::glam::Vec3;
use rayhit::math::Libm;
use rayhit::{
    normal_tolerance, Aabb, AabbError, Hit, Interval, Plane, PlaneError, Ray, RayError, Slab,
    SlabError, Sphere, SphereError, Surface, Triangle, TriangleError,
};
use rayhit_ffi::{
    rh_any_hit, rh_box, rh_box_intersect, rh_family_available, rh_hit, rh_intersect, rh_plane,
    rh_plane_intersect, rh_ray, rh_shape, rh_shape_check, rh_slab, rh_slab_intersect, rh_sphere,
    rh_sphere_intersect, rh_status, rh_status_name, rh_triangle, rh_triangle_intersect, rh_vec3,
    RH_FLAG_ONE_SIDED, RH_MAX_SHAPES, RH_SHAPE_BOX, RH_SHAPE_PAYLOAD_WORDS, RH_SHAPE_PLANE,
    RH_SHAPE_SLAB, RH_SHAPE_SPHERE, RH_SHAPE_TRIANGLE,
};
use rayhit_fuzz::{check_hit, is_raw_mode, position3, pow2, Bytes};
use rayhit_reference::{
    boxes as box_reference, plane as plane_reference, slab as slab_reference,
    sphere as sphere_reference, triangle as triangle_reference,
};

use rh_status::*;

/// The most records an input makes.
const MAX_RECORDS: usize = 8;

/// The bytes every output buffer starts as: a write shows.
const SENTINEL: u8 = 0xA5;

/// Where each pointer of a call points.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Pointer {
    Valid,
    Null,
    /// Misaligned by 1, 2 or 3 bytes.
    Misaligned(usize),
}

/// A decoded input.
#[derive(Clone)]
struct Case {
    records: Vec<rh_shape>,
    ray: rh_ray,
    range: Interval,
    count: usize,
    shapes_at: Pointer,
    ray_at: Pointer,
    out_at: Pointer,
}

/// `rh_shape` has no `Debug` (its union cannot tell which member is set);
/// the target's records always have every payload word set, so they show
/// as words read as f32.
impl core::fmt::Debug for Case {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let records: Vec<_> = self
            .records
            .iter()
            .map(|r| {
                // SAFETY: every record the target makes has all its payload
                // words initialised ([`blank`]).
                let words = unsafe { r.data.words };
                (r.tag, r.flags, words.map(f32::from_bits))
            })
            .collect();
        f.debug_struct("Case")
            .field("records (tag, flags, payload)", &records)
            .field("ray", &self.ray)
            .field("range", &self.range)
            .field("count", &self.count)
            .field("shapes_at", &self.shapes_at)
            .field("ray_at", &self.ray_at)
            .field("out_at", &self.out_at)
            .finish()
    }
}

/// A record with every payload word zero.
fn blank(tag: u32, flags: u32) -> rh_shape {
    let mut record = rh_shape::sphere(rh_sphere::default());
    record.tag = tag;
    record.flags = flags;
    record.data.words = [0; RH_SHAPE_PAYLOAD_WORDS];
    record
}

fn vec3(v: [f32; 3]) -> rh_vec3 {
    rh_vec3::new(v[0], v[1], v[2])
}

/// The flags of a structured record: 0 three times in four, else one-sided
/// or raw bits.
fn flags(b: &mut Bytes) -> u32 {
    match b.choice(8) {
        0..=5 => 0,
        6 => RH_FLAG_ONE_SIDED,
        _ => b.word(),
    }
}

fn decode(data: &[u8]) -> Case {
    let mut b = Bytes::new(data);
    let raw = is_raw_mode(b.byte());
    let scale = b.scale();
    let n = usize::from(b.choice(MAX_RECORDS as u8 + 1));
    let mut records = Vec::with_capacity(n);
    let mut points = Vec::with_capacity(n);
    // The last structured triangle's vertices, for a neighbour to share an
    // edge with.
    let mut last_triangle: Option<[[f32; 3]; 3]> = None;
    for _ in 0..n {
        let (record, point) = match b.choice(13) {
            0 => {
                let mut r = blank(b.word(), b.word());
                r.data.words = [(); RH_SHAPE_PAYLOAD_WORDS].map(|()| b.word());
                (r, None)
            }
            1 => {
                const TAGS: [u32; 8] = [
                    0,
                    RH_SHAPE_SPHERE,
                    RH_SHAPE_PLANE,
                    RH_SHAPE_TRIANGLE,
                    RH_SHAPE_BOX,
                    RH_SHAPE_SLAB,
                    6,
                    u32::MAX,
                ];
                let tag = TAGS[usize::from(b.choice(8))];
                let mut r = blank(tag, u32::from(b.choice(4)));
                r.data.words = [(); RH_SHAPE_PAYLOAD_WORDS].map(|()| b.word());
                (r, None)
            }
            2..=3 => {
                let centre = position3(b.signed3().map(|x| x * scale));
                let radius = (scale * pow2(-i32::from(b.choice(21))) * (1.0 + b.unit())) as f32;
                let mut r = rh_shape::sphere(rh_sphere {
                    centre: vec3(centre),
                    radius,
                });
                r.flags = flags(&mut b);
                (r, Some(Vec3::from(centre)))
            }
            4..=5 => {
                let normal = Vec3::from(b.signed3().map(|x| x as f32));
                let p0 = Vec3::from(position3(b.signed3().map(|x| x * scale)));
                let d = -normal.dot(p0);
                let plane = rh_plane {
                    a: normal.x,
                    b: normal.y,
                    c: normal.z,
                    d,
                };
                (rh_shape::plane(plane, flags(&mut b)), Some(p0))
            }
            6..=8 => {
                let size = scale * pow2(-i32::from(b.choice(21)));
                let base = b.signed3().map(|x| x * scale);
                let vertex = |b: &mut Bytes| {
                    let offset = b.signed3();
                    position3([0, 1, 2].map(|i| base[i] + offset[i] * size))
                };
                let vertices = match last_triangle {
                    // The previous triangle's edge v0 v1 as v1 v0: a
                    // consistently wound neighbour.
                    Some(last) if b.choice(3) == 0 => {
                        let far = vertex(&mut b);
                        [last[1], last[0], far]
                    }
                    _ => [vertex(&mut b), vertex(&mut b), vertex(&mut b)],
                };
                last_triangle = Some(vertices);
                let [v0, v1, v2] = vertices.map(Vec3::from);
                let point = match b.choice(4) {
                    0 => v0,
                    1 => (v0 + v1) * 0.5,
                    _ => {
                        let (u, v) = (b.unit() as f32, b.unit() as f32);
                        v0 + (v1 - v0) * u * (1.0 - v) + (v2 - v0) * v * (1.0 - u)
                    }
                };
                let triangle = rh_triangle {
                    v0: vec3(vertices[0]),
                    v1: vec3(vertices[1]),
                    v2: vec3(vertices[2]),
                };
                (rh_shape::triangle(triangle, flags(&mut b)), Some(point))
            }
            12 => {
                let normal = Vec3::from(b.signed3().map(|x| x as f32));
                let p0 = Vec3::from(position3(b.signed3().map(|x| x * scale)));
                let level = normal.dot(p0);
                let half = (scale * pow2(-i32::from(b.choice(21))) * b.unit()) as f32
                    * rayhit::math::max_abs(normal);
                let mut record = rh_shape::slab(rh_slab {
                    normal: vec3(normal.to_array()),
                    lo: level - half,
                    hi: level + half,
                });
                record.flags = flags(&mut b);
                (record, Some(p0))
            }
            _ => {
                let centre = b.signed3().map(|x| x * scale);
                let size = scale * pow2(-i32::from(b.choice(21)));
                let flat = usize::from(b.choice(24));
                let half: [f64; 3] =
                    core::array::from_fn(|i| if i == flat { 0.0 } else { size * b.unit() });
                let min = position3([0, 1, 2].map(|i| centre[i] - half[i]));
                let max = position3([0, 1, 2].map(|i| centre[i] + half[i]));
                let (lo, hi) = (Vec3::from(min), Vec3::from(max));
                let point = match b.choice(4) {
                    0 => Vec3::new(
                        if b.flag() { lo.x } else { hi.x },
                        if b.flag() { lo.y } else { hi.y },
                        if b.flag() { lo.z } else { hi.z },
                    ),
                    1 => Vec3::new(lo.x, hi.y, (lo.z + hi.z) * 0.5),
                    _ => (lo + hi) * 0.5,
                };
                let mut record = rh_shape::aabb(rh_box {
                    min: vec3(min),
                    max: vec3(max),
                });
                record.flags = flags(&mut b);
                (record, Some(point))
            }
        };
        records.push(record);
        points.push(point);
    }

    let ray = if raw {
        rh_ray {
            origin: vec3(b.raw3()),
            direction: vec3(b.raw3()),
        }
    } else {
        let origin = Vec3::from(position3(b.signed3().map(|x| 2.0 * x * scale)));
        let target = points
            .get(usize::from(b.choice(MAX_RECORDS as u8)))
            .copied()
            .flatten();
        let direction = match (b.choice(4), target) {
            (0 | 1, Some(p)) => p + Vec3::from(b.signed3().map(|x| (x * scale) as f32)) - origin,
            (2, _) => {
                let mut axis = [0.0; 3];
                axis[usize::from(b.choice(3))] = if b.flag() { 1.0 } else { -1.0 };
                Vec3::from(axis)
            }
            _ => Vec3::from(b.signed3().map(|x| x as f32)),
        };
        rh_ray {
            origin: vec3(origin.to_array()),
            direction: vec3(direction.to_array()),
        }
    };
    let range = if raw {
        Interval::new(b.raw(), b.raw())
    } else {
        b.range(scale)
    };

    let (mut shapes_at, mut ray_at, mut out_at) = (Pointer::Valid, Pointer::Valid, Pointer::Valid);
    let mut count = n;
    let fault = b.byte();
    if fault.is_multiple_of(8) {
        let bits = b.byte();
        let pointer = |null: u8, misaligned: u8, offset: u8| {
            if bits & null != 0 {
                Pointer::Null
            } else if bits & misaligned != 0 {
                Pointer::Misaligned(usize::from(offset % 3) + 1)
            } else {
                Pointer::Valid
            }
        };
        let offset = b.byte();
        shapes_at = pointer(1, 8, offset);
        ray_at = pointer(2, 16, offset / 3);
        out_at = pointer(4, 32, offset / 9);
    }
    if fault % 16 == 1 {
        count = match b.choice(3) {
            0 => RH_MAX_SHAPES + 1,
            1 => usize::MAX,
            _ => RH_MAX_SHAPES + 1 + b.word() as usize,
        };
    }
    Case {
        records,
        ray,
        range,
        count,
        shapes_at,
        ray_at,
        out_at,
    }
}

// ---- the oracle -------------------------------------------------------------

/// The header's status for each of rayhit's ray errors.
fn ray_status(e: RayError) -> rh_status {
    match e {
        RayError::OriginNotFinite => RH_ERR_RAY_ORIGIN_NOT_FINITE,
        RayError::OriginTooFar => RH_ERR_RAY_ORIGIN_TOO_FAR,
        RayError::DirectionNotFinite => RH_ERR_RAY_DIRECTION_NOT_FINITE,
        RayError::DirectionZero => RH_ERR_RAY_DIRECTION_ZERO,
    }
}

/// The header's status for each of rayhit's sphere errors.
fn sphere_status(e: SphereError) -> rh_status {
    match e {
        SphereError::CentreNotFinite => RH_ERR_SPHERE_CENTRE_NOT_FINITE,
        SphereError::CentreTooFar => RH_ERR_SPHERE_CENTRE_TOO_FAR,
        SphereError::RadiusNotFinite => RH_ERR_SPHERE_RADIUS_NOT_FINITE,
        SphereError::RadiusNotPositive => RH_ERR_SPHERE_RADIUS_NOT_POSITIVE,
        SphereError::RadiusTooSmall => RH_ERR_SPHERE_RADIUS_TOO_SMALL,
        SphereError::RadiusTooLarge => RH_ERR_SPHERE_RADIUS_TOO_LARGE,
    }
}

/// The header's status for each of rayhit's plane errors.
fn plane_status(e: PlaneError) -> rh_status {
    match e {
        PlaneError::NormalNotFinite => RH_ERR_PLANE_NORMAL_NOT_FINITE,
        PlaneError::NormalZero => RH_ERR_PLANE_NORMAL_ZERO,
        PlaneError::OffsetNotFinite => RH_ERR_PLANE_OFFSET_NOT_FINITE,
        PlaneError::OffsetTooFar => RH_ERR_PLANE_OFFSET_TOO_FAR,
        PlaneError::NormalSkewed => RH_ERR_PLANE_NORMAL_SKEWED,
    }
}

/// The header's status for each of rayhit's triangle errors.
fn triangle_status(e: TriangleError) -> rh_status {
    match e {
        TriangleError::VertexNotFinite(_) => RH_ERR_TRIANGLE_VERTEX_NOT_FINITE,
        TriangleError::VertexTooFar(_) => RH_ERR_TRIANGLE_VERTEX_TOO_FAR,
        TriangleError::RepeatedVertex => RH_ERR_TRIANGLE_REPEATED_VERTEX,
        TriangleError::TooSmall => RH_ERR_TRIANGLE_TOO_SMALL,
        TriangleError::Collinear => RH_ERR_TRIANGLE_COLLINEAR,
    }
}

/// The header's status for each of rayhit's box errors.
fn box_status(e: AabbError) -> rh_status {
    match e {
        AabbError::MinNotFinite => RH_ERR_BOX_MIN_NOT_FINITE,
        AabbError::MaxNotFinite => RH_ERR_BOX_MAX_NOT_FINITE,
        AabbError::TooFar => RH_ERR_BOX_TOO_FAR,
        AabbError::Inverted => RH_ERR_BOX_INVERTED,
    }
}

/// The header's status for each of rayhit's slab errors, its faces' plane
/// errors included.
fn slab_status(e: SlabError) -> rh_status {
    match e {
        SlabError::Inverted => RH_ERR_SLAB_INVERTED,
        SlabError::Plane(PlaneError::NormalNotFinite) => RH_ERR_SLAB_NORMAL_NOT_FINITE,
        SlabError::Plane(PlaneError::NormalZero) => RH_ERR_SLAB_NORMAL_ZERO,
        SlabError::Plane(PlaneError::OffsetNotFinite) => RH_ERR_SLAB_BOUND_NOT_FINITE,
        SlabError::Plane(PlaneError::OffsetTooFar) => RH_ERR_SLAB_FACE_TOO_FAR,
        SlabError::Plane(PlaneError::NormalSkewed) => RH_ERR_SLAB_NORMAL_SKEWED,
    }
}

/// A record validated by rayhit's constructors, with the raw parameters the
/// reference measures distances from.
enum Valid {
    Sphere(Sphere, [f32; 3], f32),
    Plane(Plane, [f32; 4]),
    Triangle(Triangle, [[f32; 3]; 3]),
    Box(Aabb, [f32; 3], [f32; 3]),
    Slab(Slab, [f32; 3], f32, f32),
}

impl Valid {
    fn surface(&self) -> &dyn Surface {
        match self {
            Valid::Sphere(s, ..) => s,
            Valid::Plane(p, _) => p,
            Valid::Triangle(t, _) => t,
            Valid::Box(b, ..) => b,
            Valid::Slab(s, ..) => s,
        }
    }

    /// The reference's distance from `p` to the exact surface.
    fn distance(&self, p: [f64; 3]) -> f64 {
        match *self {
            Valid::Sphere(_, centre, radius) => {
                sphere_reference::distance_to_surface(p, centre, radius)
            }
            Valid::Plane(_, coefficients) => plane_reference::distance_to_surface(p, coefficients),
            // The bound speaks of the triangle's plane (the barycentrics say
            // how far inside the point is).
            Valid::Triangle(_, vertices) => triangle_reference::distance_to_plane(p, vertices),
            Valid::Box(_, min, max) => box_reference::distance_to_surface(p, min, max),
            Valid::Slab(_, n, lo, hi) => slab_reference::distance_to_surface(p, n, lo, hi),
        }
    }
}

/// The sphere of a record's payload (whatever its tag).
fn sphere_of(record: &rh_shape) -> rh_sphere {
    // SAFETY: every record the target makes has all its words initialised,
    // and every initialised bit pattern is a valid `rh_sphere`.
    unsafe { record.data.sphere }
}

/// The plane of a record's payload (whatever its tag).
fn plane_of(record: &rh_shape) -> rh_plane {
    // SAFETY: as in `sphere_of`.
    unsafe { record.data.plane }
}

/// The triangle of a record's payload (whatever its tag).
fn triangle_of(record: &rh_shape) -> rh_triangle {
    // SAFETY: as in `sphere_of`.
    unsafe { record.data.triangle }
}

/// The box of a record's payload (whatever its tag).
fn box_of(record: &rh_shape) -> rh_box {
    // SAFETY: as in `sphere_of`.
    unsafe { record.data.r#box }
}

/// The slab of a record's payload (whatever its tag).
fn slab_of(record: &rh_shape) -> rh_slab {
    // SAFETY: as in `sphere_of`.
    unsafe { record.data.slab }
}

fn make_slab(s: &rh_slab) -> Result<Valid, rh_status> {
    let n = [s.normal.x, s.normal.y, s.normal.z];
    Slab::new(n.into(), s.lo, s.hi)
        .map(|slab| Valid::Slab(slab, n, s.lo, s.hi))
        .map_err(slab_status)
}

fn make_sphere(s: &rh_sphere) -> Result<Valid, rh_status> {
    let c = [s.centre.x, s.centre.y, s.centre.z];
    Sphere::new(Vec3::from(c), s.radius)
        .map(|sphere| Valid::Sphere(sphere, c, s.radius))
        .map_err(sphere_status)
}

fn make_plane(p: &rh_plane, flags: u32) -> Result<Valid, rh_status> {
    if flags & !RH_FLAG_ONE_SIDED != 0 {
        return Err(RH_ERR_BAD_FLAGS);
    }
    let plane = Plane::new(p.a, p.b, p.c, p.d).map_err(plane_status)?;
    let plane = if flags & RH_FLAG_ONE_SIDED != 0 {
        plane.one_sided()
    } else {
        plane
    };
    Ok(Valid::Plane(plane, [p.a, p.b, p.c, p.d]))
}

fn make_triangle(t: &rh_triangle, flags: u32) -> Result<Valid, rh_status> {
    if flags & !RH_FLAG_ONE_SIDED != 0 {
        return Err(RH_ERR_BAD_FLAGS);
    }
    let v = [t.v0, t.v1, t.v2].map(|p| [p.x, p.y, p.z]);
    let triangle = Triangle::new(v[0].into(), v[1].into(), v[2].into()).map_err(triangle_status)?;
    let triangle = if flags & RH_FLAG_ONE_SIDED != 0 {
        triangle.one_sided()
    } else {
        triangle
    };
    Ok(Valid::Triangle(triangle, v))
}

fn make_box(b: &rh_box) -> Result<Valid, rh_status> {
    let (min, max) = ([b.min.x, b.min.y, b.min.z], [b.max.x, b.max.y, b.max.z]);
    Aabb::new(min.into(), max.into())
        .map(|aabb| Valid::Box(aabb, min, max))
        .map_err(box_status)
}

/// The verdict on one record: tag, then flags, then the constructor.
fn validate(record: &rh_shape) -> Result<Valid, rh_status> {
    match record.tag {
        RH_SHAPE_SPHERE if record.flags != 0 => Err(RH_ERR_BAD_FLAGS),
        RH_SHAPE_SPHERE => make_sphere(&sphere_of(record)),
        RH_SHAPE_PLANE => make_plane(&plane_of(record), record.flags),
        RH_SHAPE_TRIANGLE => make_triangle(&triangle_of(record), record.flags),
        RH_SHAPE_BOX if record.flags != 0 => Err(RH_ERR_BAD_FLAGS),
        RH_SHAPE_BOX => make_box(&box_of(record)),
        RH_SHAPE_SLAB if record.flags != 0 => Err(RH_ERR_BAD_FLAGS),
        RH_SHAPE_SLAB => make_slab(&slab_of(record)),
        _ => Err(RH_ERR_UNKNOWN_TAG),
    }
}

/// The status of a pointer the call checks.
fn pointer_status(at: Pointer) -> Result<(), rh_status> {
    match at {
        Pointer::Valid => Ok(()),
        Pointer::Null => Err(RH_ERR_NULL_POINTER),
        Pointer::Misaligned(_) => Err(RH_ERR_MISALIGNED),
    }
}

/// The range's verdict.
fn range_status(range: Interval) -> Result<(), rh_status> {
    if range.min.is_nan() || range.max.is_nan() {
        Err(RH_ERR_RANGE_NAN)
    } else if range.min >= range.max {
        Err(RH_ERR_RANGE_EMPTY)
    } else {
        Ok(())
    }
}

/// What the array calls must do: the first refusal, or the validated ray
/// and shapes. `with_out` includes the output pointer's checks.
fn array_oracle(case: &Case, with_out: bool) -> Result<(Ray, Vec<Valid>), rh_status> {
    if !(case.shapes_at == Pointer::Null && case.count == 0) {
        pointer_status(case.shapes_at)?;
    }
    pointer_status(case.ray_at)?;
    if with_out {
        pointer_status(case.out_at)?;
    }
    if case.count > RH_MAX_SHAPES {
        return Err(RH_ERR_TOO_MANY_SHAPES);
    }
    let ray = one_ray_oracle(case)?;
    let shapes = case.records[..case.count]
        .iter()
        .map(validate)
        .collect::<Result<Vec<_>, _>>()?;
    Ok((ray, shapes))
}

/// The range, then the ray.
fn one_ray_oracle(case: &Case) -> Result<Ray, rh_status> {
    range_status(case.range)?;
    let (o, d) = (case.ray.origin, case.ray.direction);
    Ray::new(Vec3::new(o.x, o.y, o.z), Vec3::new(d.x, d.y, d.z)).map_err(ray_status)
}

/// rayhit's closest hit over `shapes`, computed the plain way: every shape
/// on the whole range, the smallest t, the lowest index on equal t.
fn closest(shapes: &[Valid], ray: &Ray, range: Interval) -> Option<(Hit, usize)> {
    let mut best: Option<(Hit, usize)> = None;
    for (index, shape) in shapes.iter().enumerate() {
        if let Some(hit) = shape.surface().closest_hit(ray, range) {
            if best.is_none_or(|(b, _)| hit.t < b.t) {
                best = Some((hit, index));
            }
        }
    }
    best
}

// ---- calling the C API ------------------------------------------------------

/// A 4-byte-aligned buffer with room for a misaligned copy of a `T`.
#[repr(C, align(4))]
struct Aligned<const N: usize>([u8; N]);

/// `value`'s bytes at offset `at` in `buffer`, and the pointer the call gets.
fn place<T: Copy, const N: usize>(value: &T, at: Pointer, buffer: &mut Aligned<N>) -> *const T {
    let size = core::mem::size_of::<T>();
    match at {
        Pointer::Null => ptr::null(),
        Pointer::Valid => value,
        Pointer::Misaligned(offset) => {
            assert!(offset + size <= N);
            // SAFETY: `offset + size <= N` bytes of `buffer`, which does not
            // overlap `value`; copying bytes needs no alignment.
            unsafe {
                ptr::copy_nonoverlapping(
                    (value as *const T).cast::<u8>(),
                    buffer.0.as_mut_ptr().add(offset),
                    size,
                )
            };
            buffer.0[offset..].as_ptr().cast()
        }
    }
}

/// An output buffer full of [`SENTINEL`] bytes and the `rh_hit` pointer a
/// call gets into it.
struct Out {
    buffer: Aligned<{ core::mem::size_of::<rh_hit>() + 4 }>,
    at: Pointer,
}

impl Out {
    fn new(at: Pointer) -> Out {
        Out {
            buffer: Aligned([SENTINEL; core::mem::size_of::<rh_hit>() + 4]),
            at,
        }
    }

    fn pointer(&mut self) -> *mut rh_hit {
        match self.at {
            Pointer::Null => ptr::null_mut(),
            Pointer::Valid => self.buffer.0.as_mut_ptr().cast(),
            Pointer::Misaligned(offset) => self.buffer.0[offset..].as_mut_ptr().cast(),
        }
    }

    fn untouched(&self) -> bool {
        self.buffer.0.iter().all(|&b| b == SENTINEL)
    }

    /// The hit the call wrote (after `RH_OK`, at an aligned pointer).
    fn hit(&self) -> rh_hit {
        assert_eq!(self.at, Pointer::Valid, "RH_OK through a refused pointer");
        // SAFETY: the buffer is 4-byte aligned and large enough, and the
        // library wrote a whole valid `rh_hit` there (it returned RH_OK).
        unsafe { ptr::read(self.buffer.0.as_ptr().cast::<rh_hit>()) }
    }
}

/// The bits of an `rh_hit`, to compare two bit for bit.
fn bits(h: &rh_hit) -> [u32; 10] {
    [
        h.t.to_bits(),
        h.point.x.to_bits(),
        h.point.y.to_bits(),
        h.point.z.to_bits(),
        h.normal.x.to_bits(),
        h.normal.y.to_bits(),
        h.normal.z.to_bits(),
        h.error.to_bits(),
        h.shape,
        u32::from(h.entering),
    ]
}

/// rayhit's `hit` on `shape`, returned through the C API as `got`: the
/// range, finiteness, unit normal and error-bound checks of the sphere and
/// plane targets, against the f64 reference's distance.
fn check_invariants(
    what: &str,
    case: &dyn core::fmt::Debug,
    ray: &Ray,
    got: &rh_hit,
    shape: &Valid,
    range: Interval,
) {
    let hit = Hit {
        t: got.t,
        normal: Vec3::new(got.normal.x, got.normal.y, got.normal.z),
        error: got.error,
        entering: got.entering,
    };
    check_hit(
        what,
        case,
        ray,
        &hit,
        range,
        normal_tolerance::<Libm>(),
        |p| shape.distance(p),
    );
}

/// Checks a status and the output against the oracle's outcome (rayhit's
/// hit as a record), bit for bit; on `RH_OK` also the hit's invariants.
fn check_answer(
    what: &str,
    case: &dyn core::fmt::Debug,
    status: rh_status,
    out: &Out,
    expected: Result<Option<rh_hit>, rh_status>,
    invariants: impl Fn(&rh_hit),
) {
    // SAFETY: rh_status_name returns a static NUL-terminated string.
    let name = unsafe { CStr::from_ptr(rh_status_name(status as u32)) };
    assert_ne!(
        name.to_bytes(),
        b"RH_UNKNOWN_STATUS",
        "{what}: status {status:?} has no name"
    );
    let want = match expected {
        Ok(Some(_)) => RH_OK,
        Ok(None) => RH_MISS,
        Err(status) => status,
    };
    assert_eq!(status, want, "{what}: wrong status on {case:?}");
    let Ok(Some(rust)) = expected else {
        assert!(
            out.untouched(),
            "{what}: wrote the output with status {status:?} on {case:?}"
        );
        return;
    };
    let hit = out.hit();
    assert_eq!(
        bits(&hit),
        bits(&rust),
        "{what}: {hit:?} differs from rayhit's {rust:?} on {case:?}"
    );
    invariants(&hit);
}

/// The array as the case places it: NULL; its records in an allocation of
/// exactly their size (so that AddressSanitizer sees any overread; a
/// dangling pointer for none); or copied 1 to 3 bytes past a 4-byte
/// boundary. The second value owns the memory.
fn place_array(case: &Case) -> (*const rh_shape, Vec<u32>) {
    let words = case.records.len() * core::mem::size_of::<rh_shape>() / 4;
    match case.shapes_at {
        Pointer::Null => (ptr::null(), Vec::new()),
        Pointer::Valid if case.records.is_empty() => {
            (ptr::NonNull::dangling().as_ptr(), Vec::new())
        }
        Pointer::Valid => {
            let mut exact = vec![0u32; words];
            // SAFETY: `exact` holds exactly the records' bytes, u32-aligned
            // like `rh_shape`, and does not overlap them.
            unsafe {
                ptr::copy_nonoverlapping(
                    case.records.as_ptr(),
                    exact.as_mut_ptr().cast::<rh_shape>(),
                    case.records.len(),
                )
            };
            (exact.as_ptr().cast(), exact)
        }
        Pointer::Misaligned(offset) => {
            let mut slack = vec![0u32; words + 1];
            let start = slack.as_mut_ptr().cast::<u8>().wrapping_add(offset);
            // SAFETY: `offset` < 4, so the copy ends inside the one word of
            // slack; bytes need no alignment; no overlap.
            unsafe {
                ptr::copy_nonoverlapping(case.records.as_ptr().cast::<u8>(), start, words * 4)
            };
            (start.cast_const().cast(), slack)
        }
    }
}

/// Every invariant of the module docs on one case.
fn check(case: &Case) {
    let shown = case;
    let range = case.range;
    let (shapes, _memory) = place_array(case);
    let mut ray_buffer = Aligned([0u8; core::mem::size_of::<rh_ray>() + 4]);
    let ray = place(&case.ray, case.ray_at, &mut ray_buffer);

    // rh_intersect.
    let oracle = array_oracle(case, true);
    let answer = oracle
        .as_ref()
        .map(|(ray, shapes)| {
            closest(shapes, ray, range).map(|(h, i)| rh_hit::new(h, ray, i as u32))
        })
        .map_err(|e| *e);
    let mut out = Out::new(case.out_at);
    // SAFETY: each non-NULL, aligned pointer points to what the call reads
    // or writes: the n records (a larger count is refused before they are
    // read), the ray, the output buffer.
    let status =
        unsafe { rh_intersect(shapes, case.count, ray, range.min, range.max, out.pointer()) };
    check_answer("rh_intersect", &shown, status, &out, answer, |hit| {
        let (ray, valid) = oracle.as_ref().expect("RH_OK only on valid input");
        let index = hit.shape as usize;
        assert!(
            index < valid.len(),
            "hit index {index} beyond the count on {shown:?}"
        );
        check_invariants("rh_intersect", &shown, ray, hit, &valid[index], range);
    });

    // rh_any_hit: the oracle without the output pointer, rayhit's any_hit,
    // and agreement with rh_intersect when both see the same input.
    let any_want = match array_oracle(case, false) {
        Ok((ray, valid)) if valid.iter().any(|s| s.surface().any_hit(&ray, range)) => RH_OK,
        Ok(_) => RH_MISS,
        Err(status) => status,
    };
    // SAFETY: as for rh_intersect.
    let any = unsafe { rh_any_hit(shapes, case.count, ray, range.min, range.max) };
    assert_eq!(any, any_want, "rh_any_hit: wrong status on {shown:?}");
    if case.out_at == Pointer::Valid {
        assert_eq!(
            any == RH_OK,
            status == RH_OK,
            "rh_any_hit {any:?} disagrees with rh_intersect {status:?} on {shown:?}"
        );
    }

    // Each record alone: rh_shape_check, rh_family_available, and the
    // one-shape call of its family (any other tag's payload read as a
    // sphere), with the case's ray and output pointers.
    for (index, record) in case.records.iter().enumerate() {
        // SAFETY: `record` is a readable, fully initialised record.
        let checked = unsafe { rh_shape_check(record) };
        assert_eq!(
            checked,
            validate(record).map_or_else(|e| e, |_| RH_OK),
            "rh_shape_check on record {index} of {shown:?}"
        );
        assert_eq!(
            rh_family_available(record.tag),
            matches!(
                record.tag,
                RH_SHAPE_SPHERE | RH_SHAPE_PLANE | RH_SHAPE_TRIANGLE | RH_SHAPE_BOX | RH_SHAPE_SLAB
            ),
            "rh_family_available({})",
            record.tag
        );
        let oracle = pointer_status(case.ray_at)
            .and_then(|()| pointer_status(case.out_at))
            .and_then(|()| one_ray_oracle(case));
        let mut out = Out::new(case.out_at);
        let (what, status, oracle) = if record.tag == RH_SHAPE_TRIANGLE {
            let triangle = triangle_of(record);
            let oracle = oracle.and_then(|ray| Ok((ray, make_triangle(&triangle, record.flags)?)));
            // SAFETY: `triangle` is readable; the ray and output pointers
            // are valid wherever they are not NULL or misaligned.
            let status = unsafe {
                rh_triangle_intersect(
                    &triangle,
                    record.flags,
                    ray,
                    range.min,
                    range.max,
                    out.pointer(),
                )
            };
            ("rh_triangle_intersect", status, oracle)
        } else if record.tag == RH_SHAPE_BOX {
            let aabb = box_of(record);
            let oracle = oracle.and_then(|ray| Ok((ray, make_box(&aabb)?)));
            // SAFETY: as above.
            let status =
                unsafe { rh_box_intersect(&aabb, ray, range.min, range.max, out.pointer()) };
            ("rh_box_intersect", status, oracle)
        } else if record.tag == RH_SHAPE_SLAB {
            let slab = slab_of(record);
            let oracle = oracle.and_then(|ray| Ok((ray, make_slab(&slab)?)));
            // SAFETY: as above.
            let status =
                unsafe { rh_slab_intersect(&slab, ray, range.min, range.max, out.pointer()) };
            ("rh_slab_intersect", status, oracle)
        } else if record.tag == RH_SHAPE_PLANE {
            let plane = plane_of(record);
            let oracle = oracle.and_then(|ray| Ok((ray, make_plane(&plane, record.flags)?)));
            // SAFETY: `plane` is readable; the ray and output pointers are
            // valid wherever they are not NULL or misaligned.
            let status = unsafe {
                rh_plane_intersect(
                    &plane,
                    record.flags,
                    ray,
                    range.min,
                    range.max,
                    out.pointer(),
                )
            };
            ("rh_plane_intersect", status, oracle)
        } else {
            let sphere = sphere_of(record);
            let oracle = oracle.and_then(|ray| Ok((ray, make_sphere(&sphere)?)));
            // SAFETY: as above.
            let status =
                unsafe { rh_sphere_intersect(&sphere, ray, range.min, range.max, out.pointer()) };
            ("rh_sphere_intersect", status, oracle)
        };
        let answer = oracle
            .as_ref()
            .map(|(ray, shape)| {
                let hit = shape.surface().closest_hit(ray, range);
                hit.map(|h| rh_hit::new(h, ray, 0))
            })
            .map_err(|e| *e);
        check_answer(what, &shown, status, &out, answer, |hit| {
            let (ray, shape) = oracle.as_ref().expect("RH_OK only on valid input");
            check_invariants(what, &shown, ray, hit, shape, range);
        });
    }
}

fuzz_target!(|data: &[u8]| {
    check(&decode(data));
});
