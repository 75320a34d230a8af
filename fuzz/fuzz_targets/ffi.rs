//! Fuzz target `ffi`: the C API of `rayhit-ffi` driven with arbitrary
//! bytes as shape records, vertex, index, plane and point arrays, rays,
//! ranges, counts and pointer faults, checked against an oracle written
//! from the header's documentation and rayhit's Rust API.
//!
//! # Input
//!
//! Byte 0 selects raw or structured geometry (see the crate docs) and the
//! mode: 192 and above fuzz the pointer calls (polygon, mesh, polyhedron),
//! 160 to 191 the CSG calls, anything below the record calls. Bytes past
//! the end read as zero.
//!
//! ## Record mode
//!
//! 1. the scale s = 2^k, k in [−20, 40] (1 byte), and the number of records
//!    n in [0, 8] (1 byte);
//! 2. each record's kind (1 byte) and contents: all 56 bytes raw (tag and
//!    flags too); a tag among 0–8 and `u32::MAX` with raw flags and payload
//!    (7 and 8 are the family ids of polygons and polyhedra, which are not
//!    record tags); a plausible sphere (centre in s·[−1, 1]³, radius
//!    s·2^−j·[1, 2]), plane (a normal in [−1, 1]³ through a point in
//!    s·[−1, 1]³), triangle (vertices in a cube of side s·2^−j somewhere in
//!    s·[−1, 1]³, or, one time in three, sharing an edge with the previous
//!    triangle, reversed, as a mesh does), box (centre in s·[−1, 1]³,
//!    half-sizes s·2^−j·[0, 1], one axis flat one time in eight), slab (a
//!    normal in [−1, 1]³ around a point in s·[−1, 1]³, thickness
//!    s·2^−j·[0, 1]), or oriented box (centre in s·[−1, 1]³, half extents
//!    s·2^−j·[0, 1], one of them zero, negative or NaN one time in eight, a
//!    quaternion of 4 signed bytes, normalised seven times in eight; one
//!    time in sixteen the centre beyond `MAX_COORD`), each
//!    with flags 0 three times in four, else `RH_FLAG_ONE_SIDED` or raw;
//! 3. the ray: raw f32 bits in raw mode, else an origin in 2s·[−1, 1]³ aimed
//!    at a record's point (one time in two: a sphere's centre, a point of a
//!    plane, a triangle's vertex, edge midpoint or inside, a box's corner,
//!    edge midpoint or centre, an oriented box's centre or corner), random,
//!    or along an axis;
//! 4. the t range ([`Bytes::range`]);
//! 5. a fault byte: one time in eight, its next byte's bits make each
//!    pointer NULL or misaligned; one time in sixteen the count becomes
//!    `RH_MAX_SHAPES` + 1 or more (the array still holds n records).
//!
//! ## Pointer mode
//!
//! 1. the scale (1 byte), the call (1 byte: `rh_polygon_intersect`,
//!    `rh_mesh_intersect`, `rh_polyhedron_build` or
//!    `rh_polyhedron_from_points`, the last two followed by
//!    `rh_polyhedron_intersect`), and a ball every shape is made in: a
//!    centre in s·[−1, 1]³ and a radius r = s·2^−j·[1/2, 1];
//! 2. the array: a polygon of n in [0, 12] vertices, raw one time in four
//!    (always in raw mode), else a regular or star polygon of radius r
//!    around the centre in a random plane, one time in four jittered off
//!    it by r·2^−m, sometimes reversed, one time in eight with a vertex
//!    repeated; a mesh of up to 12 vertices (raw one time in eight, else in
//!    the centre's cube of half-side r) and up to 8 index triples (three
//!    distinct indices in range, else one time in sixteen raw indices,
//!    often repeated or out of range); up to 12 planes (raw one time in
//!    eight, else tangent to the ball, the first four near a regular
//!    tetrahedron's one time in two, one in sixteen turned inside out) or
//!    33; 1 to 19 points in the ball (raw one time in sixteen, one time in
//!    sixteen a repeat of the previous one, all on one plane one time in
//!    eight) or 65; then, for a polygon or a mesh, flags as in record mode;
//! 3. the ray, as in record mode but aimed within r·2^−(2+i) (i in
//!    [0, 23]) of the polygon's centre, a vertex or an edge midpoint, a
//!    triangle's centroid, edge midpoint or vertex, or the ball's centre
//!    or a point in it; then the range;
//! 4. a tamper byte for the built polyhedron record: one time in eight a
//!    byte flipped; one in eight a word set (raw, a small count, or a
//!    small value) and the seal recomputed, a forged record; one in eight
//!    the record zeroed;
//! 5. a fault byte: one time in eight, a word whose 3-bit fields make each
//!    pointer (array, indices, polyhedron record, ray, output) NULL or
//!    misaligned, one time in eight each; one time in sixteen the count
//!    passed (for a mesh, the vertex or the triangle count) is beyond its
//!    bound (the array still holds what was decoded).
//!
//! ## CSG mode
//!
//! 1. the scale s (1 byte), a cluster every solid is made in (a centre c
//!    in s·[−1, 1]³, a size r = s·2^−j·[1/2, 1]), and the number of records
//!    n (1 to 8 or none three times in four, else up to 20);
//! 2. each record (1 byte of kind): a sphere (centre in c + r·[−1, 1]³,
//!    radius r·[1/8, 9/8]), a box (half-sizes r·[1/8, 9/8], one axis flat
//!    one time in sixteen), a slab (a normal in [−1, 1]³ through a point of
//!    the cluster), an oriented box (a quaternion of 4 signed bytes,
//!    normalised fifteen times in sixteen), a plane (a half-space through a
//!    point of the cluster; `RH_FLAG_ONE_SIDED` one time in eight, an
//!    undefined flag one in eight), each 4 to 6 in 32; a triangle (one- or
//!    two-sided) 2 in 32; a tag among the families', 0, `RH_FAMILY_CSG`
//!    and `u32::MAX` with raw payload, a wholly raw record, or a sphere with
//!    flags it refuses, 1 in 32 each;
//! 3. the steps: twelve times in sixteen a random well-formed postfix
//!    expression of 1 to `RH_MAX_CSG_LEAVES` leaves (one time in sixteen
//!    one more, past the leaf bound; each leaf a record index, one time in 32 at or past the end or
//!    `u32::MAX`), one time in four then changed one to three times (a step
//!    made raw, an operator given a non-zero `leaf`, a step deleted, a leaf
//!    or an operator inserted, the program cut short); two in sixteen
//!    `RH_MAX_CSG_LEAVES` + 1 to + 16 steps, seven in eight leaves (past
//!    the leaf bound); else 0 to 40
//!    raw steps (op 0, the four known ones, 5 to 8 or any word; leaf 0, a
//!    small index or any word);
//! 4. the ray: in raw mode one time in four raw bits (and a raw range),
//!    else an origin in c + 4r·[−1, 1]³, c + r/4·[−1, 1]³ or up to 2²³·r
//!    away, aimed at a leaf's point or c (jittered by r·2^−m), along an
//!    axis, or random; the range at scale r ([`Bytes::range`]);
//! 5. a fault byte: one time in eight a byte whose bits make each pointer
//!    (shapes, steps, ray, output) NULL or misaligned; independently (the
//!    byte's high bits), one in sixteen the shape count beyond
//!    `RH_MAX_SHAPES` or a prefix of the records, one in sixteen the step
//!    count beyond `RH_MAX_CSG_STEPS`, 0 or a prefix.
//!
//! # Invariants
//!
//! For `rh_intersect`, `rh_any_hit`, `rh_shape_check` and, on each record,
//! `rh_sphere_intersect`, `rh_plane_intersect`, `rh_triangle_intersect`,
//! `rh_box_intersect`, `rh_slab_intersect` or `rh_oriented_box_intersect`
//! (by its tag; any other tag's payload read as a sphere), and in pointer
//! mode for `rh_polygon_intersect`, `rh_mesh_intersect`,
//! `rh_polyhedron_build`, `rh_polyhedron_from_points` and
//! `rh_polyhedron_intersect`:
//!
//! - the status is the oracle's: the first refusal in the documented order
//!   (pointers, counts, range, ray, flags, then each record's tag, flags and
//!   constructor error or the array's constructor error, mapped by tables
//!   written here from the header), or `RH_OK`/`RH_MISS` from rayhit's own
//!   queries on the same validated shapes (`Instance::oriented_box`,
//!   `Polygon`, `TriangleMesh`, `ConvexPolyhedron::<32>`);
//! - on `RH_OK` the hit is bit for bit rayhit's (the closest over the
//!   shapes, each queried on the whole range, the lowest index on equal t;
//!   the mesh's triangle; the polyhedron's face), its t is finite and
//!   strictly inside the range, its normal finite and unit, its error
//!   finite and ≥ 0, `ray.at(t)` within that error of the exact surface
//!   (the f64 reference: the triangle's, polygon's or face's plane, the
//!   oriented box's faces), and its index is below the shape, triangle or
//!   face count;
//! - a built polyhedron record holds rayhit's faces and bounds, bit for
//!   bit, and a query on it is rayhit's `closest_face_hit` on the
//!   polyhedron built (so the rebuild from the record is exact); a record
//!   with a byte flipped is `RH_ERR_POLYHEDRON_NOT_BUILT` unless the byte
//!   is in an unused plane slot (then the answer is unchanged); a record
//!   changed and resealed answers as `from_planes_and_bounds` on its
//!   contents; a zeroed record, or one never built, is
//!   `RH_ERR_POLYHEDRON_NOT_BUILT`;
//! - on any other status the output buffer is untouched;
//! - `rh_any_hit` says `RH_OK` exactly when `rh_intersect` does;
//! - `rh_csg_intersect`'s status is the oracle's: the pointers (shapes,
//!   steps, ray, output), the counts (`RH_ERR_TOO_MANY_SHAPES`,
//!   `RH_ERR_CSG_EMPTY`, `RH_ERR_CSG_TOO_MANY_STEPS`), the range, the ray,
//!   every record in index order (as above), each step in order (unknown
//!   op or an operator with a non-zero leaf, then for a leaf its index,
//!   the 17th leaf, a record that bounds no solid: a triangle or a
//!   one-sided plane), then the structure by a stack simulated here
//!   (`RH_ERR_CSG_MISSING_OPERAND` at the first operator short of
//!   operands, then `RH_ERR_CSG_UNFINISHED`); on a valid program the same
//!   program built from rayhit's types (`Csg::<RH_MAX_CSG_STEPS,
//!   RH_MAX_CSG_STEPS>::new`, the C API's program type, which must
//!   accept it) gives `RH_OK` or `RH_MISS` by `closest_leaf_hit`, and the
//!   hit bit for bit with `shape` the leaf's record index; the hit's t is
//!   finite and strictly inside the range, its normal unit, `ray.at(t)`
//!   within its error of the named record's surface (a leaf's record);
//!   the output is untouched on any other status;
//! - `rh_csg_check` returns its own oracle's status (the same order
//!   without the ray, the range and the output), which is
//!   `rh_csg_intersect`'s (`RH_OK` for `RH_MISS`) whenever the ray, the
//!   range and the output pointer pass;
//! - `rh_family_available` holds tags 1–9 and no other;
//! - every status returned has a name.
//!
//! The library never reads past the arrays (AddressSanitizer: each is
//! placed in an allocation of exactly its size), even when told a count is
//! larger.

#![no_main]

use core::ffi::CStr;
use core::marker::PhantomData;
use core::ptr;

use libfuzzer_sys::fuzz_target;
use rayhit::glam::{Quat, Vec3};
use rayhit::math::Libm;
use rayhit::{
    normal_tolerance, Aabb, AabbError, Bounds, ConvexPolyhedron, Csg, Hit, Instance, InstanceError,
    Interval, MeshError, OrientedBox, Plane, PlaneError, Polygon, PolygonError, PolyhedronError,
    Ray, RayError, Slab, SlabError, Solid, Sphere, SphereError, Step, Surface, Triangle,
    TriangleError, TriangleMesh,
};
use rayhit_ffi::{
    rh_any_hit, rh_box, rh_box_intersect, rh_csg_check, rh_csg_intersect, rh_csg_step,
    rh_family_available, rh_hit, rh_intersect, rh_mesh_intersect, rh_oriented_box,
    rh_oriented_box_intersect, rh_plane, rh_plane_intersect, rh_polygon_intersect, rh_polyhedron,
    rh_polyhedron_build, rh_polyhedron_from_points, rh_polyhedron_intersect, rh_quat, rh_ray,
    rh_shape, rh_shape_check, rh_slab, rh_slab_intersect, rh_sphere, rh_sphere_intersect,
    rh_status, rh_status_name, rh_triangle, rh_triangle_intersect, rh_vec3, RH_CSG_DIFFERENCE,
    RH_CSG_INTERSECTION, RH_CSG_LEAF, RH_CSG_UNION, RH_FAMILY_CSG, RH_FAMILY_POLYGON,
    RH_FAMILY_POLYHEDRON, RH_FLAG_ONE_SIDED, RH_MAX_CSG_LEAVES, RH_MAX_CSG_STEPS,
    RH_MAX_HULL_POINTS, RH_MAX_MESH_VERTICES, RH_MAX_POLYGON_VERTICES, RH_MAX_POLYHEDRON_PLANES,
    RH_MAX_SHAPES, RH_SHAPE_BOX, RH_SHAPE_ORIENTED_BOX, RH_SHAPE_PAYLOAD_WORDS, RH_SHAPE_PLANE,
    RH_SHAPE_SLAB, RH_SHAPE_SPHERE, RH_SHAPE_TRIANGLE,
};
use rayhit_fuzz::{check_hit, is_raw_mode, normalise, perpendicular_basis, position3, pow2, Bytes};
use rayhit_reference::{
    boxes as box_reference, instance as instance_reference, plane as plane_reference,
    polygon as polygon_reference, polyhedron as polyhedron_reference, slab as slab_reference,
    sphere as sphere_reference, triangle as triangle_reference,
};

use rh_status::*;

/// The most records an input makes.
const MAX_RECORDS: usize = 8;

/// The bytes every output buffer starts as: a write shows.
const SENTINEL: u8 = 0xA5;

/// The polyhedron rayhit-ffi builds: its capacity is the record's.
type Polyhedron = ConvexPolyhedron<RH_MAX_POLYHEDRON_PLANES>;

/// Where each pointer of a call points.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Pointer {
    Valid,
    Null,
    /// Misaligned by 1, 2 or 3 bytes.
    Misaligned(usize),
}

// ---- record mode: decoding --------------------------------------------------

/// A decoded record-mode input.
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
        f.debug_struct("Case")
            .field(
                "records (tag, flags, payload)",
                &shown_records(&self.records),
            )
            .field("ray", &self.ray)
            .field("range", &self.range)
            .field("count", &self.count)
            .field("shapes_at", &self.shapes_at)
            .field("ray_at", &self.ray_at)
            .field("out_at", &self.out_at)
            .finish()
    }
}

/// Records as (tag, flags, payload words read as f32).
fn shown_records(records: &[rh_shape]) -> Vec<(u32, u32, [f32; RH_SHAPE_PAYLOAD_WORDS])> {
    records
        .iter()
        .map(|r| {
            // SAFETY: every record the target makes has all its payload
            // words initialised ([`blank`]).
            let words = unsafe { r.data.words };
            (r.tag, r.flags, words.map(f32::from_bits))
        })
        .collect()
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

fn glam3(v: rh_vec3) -> Vec3 {
    Vec3::new(v.x, v.y, v.z)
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

/// A plausible oriented box around a centre in s·[−1, 1]³, and a point to
/// aim at (its centre or a corner).
fn oriented_box(b: &mut Bytes, scale: f64) -> (rh_oriented_box, Vec3) {
    let mut centre = position3(b.signed3().map(|x| x * scale));
    // Now and then a centre beyond `MAX_COORD`, refused after every other
    // check.
    if b.choice(16) == 15 {
        centre[usize::from(b.choice(3))] = 2.0 * rayhit::MAX_COORD;
    }
    let size = scale * pow2(-i32::from(b.choice(21)));
    let mut half = [(); 3].map(|()| (size * b.unit()) as f32);
    // Now and then a half extent the constructor refuses.
    if b.choice(8) == 7 {
        half[usize::from(b.choice(3))] = match b.choice(3) {
            0 => 0.0,
            1 => -half[0].max(f32::MIN_POSITIVE),
            _ => f32::NAN,
        };
    }
    let q = [(); 4].map(|()| f32::from(b.byte() as i8));
    let length = q.iter().map(|x| x * x).sum::<f32>().sqrt();
    let q = if b.choice(8) == 7 || length == 0.0 {
        // Not normalised: the bytes as they are, or a unit one slightly off.
        match b.choice(2) {
            0 => q.map(|x| x / 127.0),
            _ => q.map(|x| x / length * (1.0 + (b.signed() as f32) / 256.0)),
        }
    } else {
        q.map(|x| x / length)
    };
    let rotation = rh_quat {
        x: q[0],
        y: q[1],
        z: q[2],
        w: q[3],
    };
    let c = Vec3::from(centre);
    let point = if b.flag() {
        let signs = Vec3::new(
            if b.flag() { 1.0 } else { -1.0 },
            if b.flag() { 1.0 } else { -1.0 },
            if b.flag() { 1.0 } else { -1.0 },
        );
        let corner =
            c + Quat::from_xyzw(q[0], q[1], q[2], q[3]).normalize() * (Vec3::from(half) * signs);
        if corner.is_finite() {
            corner
        } else {
            c
        }
    } else {
        c
    };
    let record = rh_oriented_box {
        centre: vec3(centre),
        half_extents: vec3(half),
        rotation,
    };
    (record, point)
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
        let (record, point) = match b.choice(15) {
            0 => {
                let mut r = blank(b.word(), b.word());
                r.data.words = [(); RH_SHAPE_PAYLOAD_WORDS].map(|()| b.word());
                (r, None)
            }
            1 => {
                const TAGS: [u32; 10] = [
                    0,
                    RH_SHAPE_SPHERE,
                    RH_SHAPE_PLANE,
                    RH_SHAPE_TRIANGLE,
                    RH_SHAPE_BOX,
                    RH_SHAPE_SLAB,
                    RH_SHAPE_ORIENTED_BOX,
                    RH_FAMILY_POLYGON,
                    RH_FAMILY_POLYHEDRON,
                    u32::MAX,
                ];
                let tag = TAGS[usize::from(b.choice(10))];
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
            13..=14 => {
                let (ob, point) = oriented_box(&mut b, scale);
                let mut record = rh_shape::oriented_box(ob);
                record.flags = flags(&mut b);
                (record, Some(point))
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

    let ray = decode_ray(&mut b, raw, scale, scale, &points);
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
    // The byte's high bits, so that a count fault can come with a pointer
    // fault and the order of their checks is exercised.
    if (fault >> 3) % 16 == 1 {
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

/// The ray: raw bits in raw mode, else an origin in 2s·[−1, 1]³ aimed
/// within `spread`·[−1, 1]³ of one of `targets` (chosen by a byte; none past
/// the end), along an axis, or in a random direction.
fn decode_ray(
    b: &mut Bytes,
    raw: bool,
    scale: f64,
    spread: f64,
    targets: &[Option<Vec3>],
) -> rh_ray {
    if raw {
        return rh_ray {
            origin: vec3(b.raw3()),
            direction: vec3(b.raw3()),
        };
    }
    let origin = Vec3::from(position3(b.signed3().map(|x| 2.0 * x * scale)));
    let target = targets
        .get(usize::from(b.choice(MAX_RECORDS as u8)))
        .copied()
        .flatten();
    let direction = match (b.choice(4), target) {
        (0 | 1, Some(p)) => p + Vec3::from(b.signed3().map(|x| (x * spread) as f32)) - origin,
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
}

// ---- pointer mode: decoding -------------------------------------------------

/// The array a pointer-mode call takes.
#[derive(Clone, Debug)]
enum Call {
    Polygon {
        vertices: Vec<rh_vec3>,
        flags: u32,
    },
    Mesh {
        vertices: Vec<rh_vec3>,
        indices: Vec<u32>,
        flags: u32,
    },
    Planes(Vec<rh_plane>),
    Points(Vec<rh_vec3>),
}

/// What happens to a built polyhedron record before it is queried.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Tamper {
    None,
    /// Byte `offset` of the record xor `mask` (non-zero).
    Flip {
        offset: usize,
        mask: u8,
    },
    /// Word `word` of the record set to `bits`, then the seal recomputed.
    Reseal {
        word: usize,
        bits: u32,
    },
    /// The record zeroed.
    Zero,
}

/// A decoded pointer-mode input.
#[derive(Clone, Debug)]
struct PointerCase {
    call: Call,
    /// The count passed with the array (vertices, planes or points).
    count: usize,
    /// The mesh's triangle count passed.
    triangles: usize,
    ray: rh_ray,
    range: Interval,
    tamper: Tamper,
    /// The array (vertices, planes, points).
    array_at: Pointer,
    /// The mesh's indices.
    indices_at: Pointer,
    /// `rh_polyhedron_build`'s output and `rh_polyhedron_intersect`'s
    /// record.
    record_at: Pointer,
    ray_at: Pointer,
    out_at: Pointer,
}

/// A plausible polygon: a regular or star polygon of n vertices in a random
/// plane, sometimes jittered, reversed or with a vertex repeated; and the
/// points to aim at.
fn polygon(
    b: &mut Bytes,
    raw: bool,
    centre: [f64; 3],
    radius: f64,
    n: usize,
) -> (Vec<rh_vec3>, Vec<Option<Vec3>>) {
    if raw || b.choice(4) == 3 {
        let vertices: Vec<_> = (0..n).map(|_| vec3(b.raw3())).collect();
        let targets = vertices.iter().map(|v| Some(glam3(*v))).collect();
        return (vertices, targets);
    }
    let normal = normalise(b.signed3()).unwrap_or([0.0, 0.0, 1.0]);
    let (e1, e2) = perpendicular_basis(normal);
    let star = b.flag();
    let inner = 0.2 + 0.6 * b.unit();
    let phase = b.unit() * core::f64::consts::TAU;
    // Jitter of 2^−m of the radius, in the plane and off it.
    let jitter = match b.choice(4) {
        3 => radius * pow2(-i32::from(b.choice(40))),
        _ => 0.0,
    };
    let mut points: Vec<[f64; 3]> = (0..n)
        .map(|i| {
            let angle = phase + core::f64::consts::TAU * i as f64 / n as f64;
            let r = if star && i % 2 == 1 {
                radius * inner
            } else {
                radius
            };
            let (c, s) = (r * angle.cos(), r * angle.sin());
            let wobble = if jitter > 0.0 {
                b.signed3().map(|x| x * jitter)
            } else {
                [0.0; 3]
            };
            [0, 1, 2].map(|k| centre[k] + c * e1[k] + s * e2[k] + wobble[k])
        })
        .collect();
    if b.flag() {
        points.reverse();
    }
    let mut vertices: Vec<[f32; 3]> = points.into_iter().map(position3).collect();
    if n > 1 && b.choice(8) == 7 {
        let k = usize::from(b.byte()) % (n - 1);
        vertices[k + 1] = vertices[k];
    }
    let mut targets = vec![Some(Vec3::from(position3(centre)))];
    targets.extend(vertices.iter().map(|v| Some(Vec3::from(*v))));
    if n > 1 {
        targets.push(Some(
            (Vec3::from(vertices[0]) + Vec3::from(vertices[1])) * 0.5,
        ));
    }
    (vertices.into_iter().map(vec3).collect(), targets)
}

/// A small mesh: vertices raw or in the cube of half-side `size` around
/// `centre`, index triples from bytes (distinct and in range, or one time in
/// sixteen raw); and the points to aim at.
fn mesh(
    b: &mut Bytes,
    raw: bool,
    centre: [f64; 3],
    size: f64,
) -> (Vec<rh_vec3>, Vec<u32>, Vec<Option<Vec3>>) {
    let nv = usize::from(b.choice(13));
    let nt = usize::from(b.choice(9));
    let vertices: Vec<[f32; 3]> = if raw || b.choice(8) == 7 {
        (0..nv).map(|_| b.raw3()).collect()
    } else {
        (0..nv)
            .map(|_| {
                let offset = b.signed3();
                position3([0, 1, 2].map(|i| centre[i] + offset[i] * size))
            })
            .collect()
    };
    // Each triangle: three distinct indices in range, or (one time in
    // sixteen, or without three vertices) bytes that may repeat or be out
    // of range.
    let mut indices = Vec::with_capacity(3 * nt);
    for _ in 0..nt {
        let n = nv as u32;
        if n >= 3 && b.choice(16) != 15 {
            let first = u32::from(b.byte()) % n;
            let second = (first + 1 + u32::from(b.byte()) % (n - 1)) % n;
            let third = (0..n)
                .filter(|&i| i != first && i != second)
                .nth(usize::from(b.byte()) % (nv - 2))
                .expect("n - 2 candidates");
            indices.extend([first, second, third]);
        } else {
            for _ in 0..3 {
                indices.push(match b.choice(4) {
                    0 => u32::from(b.byte()) % (n + 1),
                    1 => n,
                    2 => u32::MAX,
                    _ => b.word(),
                });
            }
        }
    }
    let vertex = |i: u32| vertices.get(i as usize).map(|v| Vec3::from(*v));
    let mut targets = Vec::new();
    for t in indices.chunks_exact(3) {
        if let (Some(a), Some(c), Some(d)) = (vertex(t[0]), vertex(t[1]), vertex(t[2])) {
            targets.push(Some((a + c + d) / 3.0));
            targets.push(Some((a + c) * 0.5));
            targets.push(Some(a));
        }
    }
    (vertices.into_iter().map(vec3).collect(), indices, targets)
}

/// Up to 12 half-spaces: raw one time in eight, else tangent planes of the
/// ball of `radius` around `centre`, the first four near a tetrahedron's one
/// time in two, now and then one turned inside out; or 33 of them.
fn planes(b: &mut Bytes, raw: bool, centre: [f64; 3], radius: f64) -> Vec<rh_plane> {
    let n = match b.choice(16) {
        15 => RH_MAX_POLYHEDRON_PLANES + 1,
        k => usize::from(k % 13),
    };
    let tetrahedron = b.flag();
    (0..n)
        .map(|i| {
            if raw || b.choice(8) == 7 {
                let [a, bb, c] = b.raw3();
                return rh_plane {
                    a,
                    b: bb,
                    c,
                    d: b.raw(),
                };
            }
            const CORNERS: [[f64; 3]; 4] = [
                [1.0, 1.0, 1.0],
                [1.0, -1.0, -1.0],
                [-1.0, 1.0, -1.0],
                [-1.0, -1.0, 1.0],
            ];
            let wobble = b.signed3();
            let n = if tetrahedron && i < 4 {
                [0, 1, 2].map(|k| CORNERS[i][k] + 0.25 * wobble[k])
            } else {
                wobble
            };
            let n32 = n.map(|x| x as f32);
            let n = n32.map(f64::from);
            let length = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
            let inside_out = if b.choice(16) == 15 { -1.0 } else { 1.0 };
            let d = -(n[0] * centre[0] + n[1] * centre[1] + n[2] * centre[2]) - radius * length;
            rh_plane {
                a: n32[0] * inside_out,
                b: n32[1] * inside_out,
                c: n32[2] * inside_out,
                d: d as f32 * inside_out,
            }
        })
        .collect()
}

/// 1 to 19 points in the ball (raw one time in sixteen, a repeat of the
/// previous one one time in sixteen, all on one plane one time in eight), or
/// 65.
fn points(b: &mut Bytes, raw: bool, centre: [f64; 3], radius: f64) -> Vec<rh_vec3> {
    let n = match b.choice(16) {
        15 => RH_MAX_HULL_POINTS + 1,
        k => usize::from(k) + 4 * usize::from(b.choice(2)) + 1,
    };
    let flat = b.choice(8) == 7;
    let mut points: Vec<rh_vec3> = Vec::with_capacity(n);
    for _ in 0..n {
        let p = match (raw, b.choice(16), points.last()) {
            (true, ..) | (_, 15, _) => vec3(b.raw3()),
            (_, 14, Some(&last)) => last,
            _ => {
                let mut offset = b.signed3();
                if flat {
                    offset[2] = 0.0;
                }
                vec3(position3([0, 1, 2].map(|k| centre[k] + radius * offset[k])))
            }
        };
        points.push(p);
    }
    points
}

fn decode_pointers(data: &[u8]) -> PointerCase {
    let mut b = Bytes::new(data);
    let raw = is_raw_mode(b.byte());
    let scale = b.scale();
    let kind = b.choice(8);
    // The ball the shapes are made in.
    let centre = b.signed3().map(|x| x * scale);
    let radius = scale * pow2(-i32::from(b.choice(21))) * (0.5 + 0.5 * b.unit());
    let ball = |b: &mut Bytes| {
        let o = b.signed3();
        Some(Vec3::from(position3(
            [0, 1, 2].map(|k| centre[k] + radius * o[k]),
        )))
    };
    let (call, targets) = match kind {
        0..=2 => {
            let n = usize::from(b.choice(13));
            let (vertices, targets) = polygon(&mut b, raw, centre, radius, n);
            let flags = flags(&mut b);
            (Call::Polygon { vertices, flags }, targets)
        }
        3..=4 => {
            let (vertices, indices, targets) = mesh(&mut b, raw, centre, radius);
            let flags = flags(&mut b);
            let call = Call::Mesh {
                vertices,
                indices,
                flags,
            };
            (call, targets)
        }
        5..=6 => {
            let planes = planes(&mut b, raw, centre, radius);
            let c = Some(Vec3::from(position3(centre)));
            (Call::Planes(planes), vec![c, ball(&mut b)])
        }
        _ => {
            let points = points(&mut b, raw, centre, radius);
            let c = Some(Vec3::from(position3(centre)));
            (Call::Points(points), vec![c, ball(&mut b)])
        }
    };
    // Aimed within a small part of the shape's size: most rays then hit.
    let spread = radius * pow2(-i32::from(b.choice(24)) - 2);
    let ray = decode_ray(&mut b, raw, scale, spread, &targets);
    let range = if raw {
        Interval::new(b.raw(), b.raw())
    } else {
        b.range(scale)
    };
    let words = size_of::<rh_polyhedron>() / 4;
    let tamper = match b.choice(8) {
        5 => Tamper::Flip {
            offset: b.word() as usize % (4 * words),
            mask: b.byte().max(1),
        },
        6 => {
            let word = b.word() as usize % words;
            let bits = match b.choice(4) {
                0 => b.word(),
                // A small count, so that the record may still be used.
                1 => u32::from(b.choice(36)),
                _ => b.word() & 0xff,
            };
            Tamper::Reseal { word, bits }
        }
        7 => Tamper::Zero,
        _ => Tamper::None,
    };

    let (mut count, mut triangles) = match &call {
        Call::Polygon { vertices, .. } => (vertices.len(), 0),
        Call::Mesh {
            vertices, indices, ..
        } => (vertices.len(), indices.len() / 3),
        Call::Planes(planes) => (planes.len(), 0),
        Call::Points(points) => (points.len(), 0),
    };
    let mut at = [Pointer::Valid; 5];
    let fault = b.byte();
    if fault.is_multiple_of(8) {
        let bits = b.word();
        for (k, slot) in at.iter_mut().enumerate() {
            let field = bits >> (3 * k);
            // Short inputs read zeros: those leave the pointers valid.
            *slot = match field & 7 {
                7 => Pointer::Null,
                6 => Pointer::Misaligned((field as usize >> 3) % 3 + 1),
                _ => Pointer::Valid,
            };
        }
    }
    // The byte's high bits, so that a count fault can come with a pointer
    // fault and the order of their checks is exercised.
    if (fault >> 3) % 16 == 1 {
        let beyond = |b: &mut Bytes, max: usize| match b.choice(3) {
            0 => max + 1,
            1 => usize::MAX,
            _ => max + 1 + b.word() as usize,
        };
        match &call {
            Call::Polygon { .. } => count = beyond(&mut b, RH_MAX_POLYGON_VERTICES),
            Call::Mesh { .. } if b.flag() => count = beyond(&mut b, RH_MAX_MESH_VERTICES),
            Call::Mesh { .. } => triangles = beyond(&mut b, RH_MAX_SHAPES),
            Call::Planes(_) => count = beyond(&mut b, RH_MAX_POLYHEDRON_PLANES),
            Call::Points(_) => count = beyond(&mut b, RH_MAX_HULL_POINTS),
        }
    }
    let [array_at, indices_at, record_at, ray_at, out_at] = at;
    PointerCase {
        call,
        count,
        triangles,
        ray,
        range,
        tamper,
        array_at,
        indices_at,
        record_at,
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

/// The header's status for each of rayhit's oriented box errors (an
/// oriented box is an instance of the cube).
fn oriented_box_status(e: InstanceError) -> rh_status {
    match e {
        InstanceError::TranslationNotFinite => RH_ERR_ORIENTED_BOX_CENTRE_NOT_FINITE,
        InstanceError::HalfExtentsInvalid => RH_ERR_ORIENTED_BOX_HALF_EXTENTS_INVALID,
        InstanceError::RotationNotUnit => RH_ERR_ORIENTED_BOX_ROTATION_NOT_UNIT,
        InstanceError::TranslationTooFar => RH_ERR_ORIENTED_BOX_CENTRE_TOO_FAR,
        // M's entries are products of the half extents and a rotation's:
        // not finite only for half extents beyond f32, so a size error.
        InstanceError::LinearNotFinite | InstanceError::ScaleOutOfRange => {
            RH_ERR_ORIENTED_BOX_SIZE_OUT_OF_RANGE
        }
        InstanceError::NotInvertible => RH_ERR_ORIENTED_BOX_NOT_INVERTIBLE,
        InstanceError::IllConditioned => RH_ERR_ORIENTED_BOX_ILL_CONDITIONED,
    }
}

/// The header's status for each of rayhit's polygon errors.
fn polygon_status(e: PolygonError) -> rh_status {
    match e {
        PolygonError::TooFewVertices => RH_ERR_POLYGON_TOO_FEW_VERTICES,
        PolygonError::TooManyVertices => RH_ERR_POLYGON_TOO_MANY_VERTICES,
        PolygonError::VertexNotFinite(_) => RH_ERR_POLYGON_VERTEX_NOT_FINITE,
        PolygonError::VertexTooFar(_) => RH_ERR_POLYGON_VERTEX_TOO_FAR,
        PolygonError::RepeatedVertex(_) => RH_ERR_POLYGON_REPEATED_VERTEX,
        PolygonError::TooSmall => RH_ERR_POLYGON_TOO_SMALL,
        PolygonError::Degenerate => RH_ERR_POLYGON_DEGENERATE,
        PolygonError::NotPlanar(_) => RH_ERR_POLYGON_NOT_PLANAR,
    }
}

/// The header's status for each of rayhit's polyhedron errors; bounds that
/// `from_planes_and_bounds` refuses can only come from a record not built
/// by the library.
fn polyhedron_status(e: PolyhedronError) -> rh_status {
    match e {
        PolyhedronError::TooManyPlanes { .. } => RH_ERR_POLYHEDRON_TOO_MANY_PLANES,
        PolyhedronError::NotFinite { .. } => RH_ERR_POLYHEDRON_NOT_FINITE,
        PolyhedronError::NormalZero { .. } => RH_ERR_POLYHEDRON_NORMAL_ZERO,
        PolyhedronError::NormalSkewed { .. } => RH_ERR_POLYHEDRON_NORMAL_SKEWED,
        PolyhedronError::TooFar { .. } => RH_ERR_POLYHEDRON_TOO_FAR,
        PolyhedronError::Unbounded => RH_ERR_POLYHEDRON_UNBOUNDED,
        PolyhedronError::Empty => RH_ERR_POLYHEDRON_EMPTY,
        PolyhedronError::TooFewPoints => RH_ERR_POLYHEDRON_TOO_FEW_POINTS,
        PolyhedronError::RepeatedPoint { .. } => RH_ERR_POLYHEDRON_REPEATED_POINT,
        PolyhedronError::Coplanar => RH_ERR_POLYHEDRON_COPLANAR,
        PolyhedronError::BoundsInvalid => RH_ERR_POLYHEDRON_NOT_BUILT,
    }
}

/// The header's status for each of rayhit's mesh errors: a triangle's own
/// errors are the triangle block's.
fn mesh_status(e: MeshError) -> rh_status {
    match e {
        MeshError::IndexOutOfRange { .. } => RH_ERR_MESH_INDEX_OUT_OF_RANGE,
        MeshError::Triangle { error, .. } => triangle_status(error),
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
    /// With the linear part (columns) and translation rayhit stores.
    OrientedBox(OrientedBox, [f32; 9], [f32; 3]),
}

impl Valid {
    fn surface(&self) -> &dyn Surface {
        match self {
            Valid::Sphere(s, ..) => s,
            Valid::Plane(p, _) => p,
            Valid::Triangle(t, _) => t,
            Valid::Box(b, ..) => b,
            Valid::Slab(s, ..) => s,
            Valid::OrientedBox(o, ..) => o,
        }
    }

    /// The solid a CSG leaf reads: every family's but the triangle's (a
    /// plane's half-space below it, one-sided or not).
    fn solid(&self) -> Option<&dyn Solid> {
        match self {
            Valid::Sphere(s, ..) => Some(s),
            Valid::Plane(p, _) => Some(p),
            Valid::Triangle(..) => None,
            Valid::Box(b, ..) => Some(b),
            Valid::Slab(s, ..) => Some(s),
            Valid::OrientedBox(o, ..) => Some(o),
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
            Valid::OrientedBox(_, linear, centre) => {
                instance_reference::box_distance_to_surface(p, linear, centre)
            }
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

/// The oriented box of a record's payload (whatever its tag).
fn oriented_box_of(record: &rh_shape) -> rh_oriented_box {
    // SAFETY: as in `sphere_of`.
    unsafe { record.data.oriented_box }
}

fn make_oriented_box(o: &rh_oriented_box) -> Result<Valid, rh_status> {
    let q = o.rotation;
    let rotation = Quat::from_xyzw(q.x, q.y, q.z, q.w);
    Instance::oriented_box(glam3(o.centre), glam3(o.half_extents), rotation)
        .map(|ob| {
            let (linear, centre) = (ob.linear().to_cols_array(), ob.translation().to_array());
            Valid::OrientedBox(ob, linear, centre)
        })
        .map_err(oriented_box_status)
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
        RH_SHAPE_ORIENTED_BOX if record.flags != 0 => Err(RH_ERR_BAD_FLAGS),
        RH_SHAPE_ORIENTED_BOX => make_oriented_box(&oriented_box_of(record)),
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
    array_status(case.shapes_at, case.count)?;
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
    range_and_ray(case.range, &case.ray)
}

/// The range, then the ray.
fn range_and_ray(range: Interval, ray: &rh_ray) -> Result<Ray, rh_status> {
    range_status(range)?;
    Ray::new(glam3(ray.origin), glam3(ray.direction)).map_err(ray_status)
}

/// The status of an array pointer, which may be NULL when empty.
fn array_status(at: Pointer, count: usize) -> Result<(), rh_status> {
    if at == Pointer::Null && count == 0 {
        Ok(())
    } else {
        pointer_status(at)
    }
}

/// The `rh_hit` a call must write for rayhit's `hit` of `ray` on shape
/// (triangle, face) `index`: the point as `Hit::point` computes it.
fn expected_hit(hit: Hit, ray: &Ray, index: usize) -> rh_hit {
    let point = hit.point(ray);
    rh_hit {
        t: hit.t,
        point: vec3(point.to_array()),
        normal: vec3(hit.normal.to_array()),
        error: hit.error,
        shape: u32::try_from(index).expect("an index below the count"),
        entering: hit.entering,
    }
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

/// An output buffer of a `T` and a word of slack, full of [`SENTINEL`]
/// bytes, and the pointer a call gets into it.
struct Out<T> {
    buffer: Vec<u32>,
    at: Pointer,
    of: PhantomData<T>,
}

impl<T> Out<T> {
    fn new(at: Pointer) -> Out<T> {
        // Every output type is made of 4-byte fields.
        assert_eq!(size_of::<T>() % 4, 0);
        Out {
            buffer: vec![u32::from_ne_bytes([SENTINEL; 4]); size_of::<T>() / 4 + 1],
            at,
            of: PhantomData,
        }
    }

    fn pointer(&mut self) -> *mut T {
        let start = self.buffer.as_mut_ptr().cast::<u8>();
        match self.at {
            Pointer::Null => ptr::null_mut(),
            Pointer::Valid => start.cast(),
            // Inside the buffer: `offset` < 4, the slack word.
            Pointer::Misaligned(offset) => start.wrapping_add(offset).cast(),
        }
    }

    fn untouched(&self) -> bool {
        self.buffer
            .iter()
            .all(|&w| w == u32::from_ne_bytes([SENTINEL; 4]))
    }

    /// The value the call wrote (after `RH_OK`, at an aligned pointer).
    fn value(&self) -> T {
        assert_eq!(self.at, Pointer::Valid, "RH_OK through a refused pointer");
        // SAFETY: the buffer is 4-byte aligned and large enough, and the
        // library wrote a whole valid `T` there (it returned RH_OK); every
        // output type is plain `u32`s, `f32`s and a padded `bool`.
        unsafe { ptr::read(self.buffer.as_ptr().cast::<T>()) }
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

/// The hit returned through the C API as `got`: the range, finiteness,
/// unit normal and error-bound checks of the family targets, against the
/// f64 reference's `distance` to the surface.
fn check_invariants(
    what: &str,
    case: &dyn core::fmt::Debug,
    ray: &Ray,
    got: &rh_hit,
    range: Interval,
    distance: impl Fn([f64; 3]) -> f64,
) {
    let hit = Hit {
        t: got.t,
        normal: glam3(got.normal),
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
        distance,
    );
}

/// The status must have a name.
fn check_named(what: &str, status: rh_status) {
    // SAFETY: rh_status_name returns a static NUL-terminated string.
    let name = unsafe { CStr::from_ptr(rh_status_name(status as u32)) };
    assert_ne!(
        name.to_bytes(),
        b"RH_UNKNOWN_STATUS",
        "{what}: status {status:?} has no name"
    );
}

/// Checks a status and the output against the oracle's outcome (rayhit's
/// hit as a record), bit for bit; on `RH_OK` also the hit's invariants.
fn check_answer(
    what: &str,
    case: &dyn core::fmt::Debug,
    status: rh_status,
    out: &Out<rh_hit>,
    expected: Result<Option<rh_hit>, rh_status>,
    invariants: impl Fn(&rh_hit),
) {
    check_named(what, status);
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
    let hit = out.value();
    assert_eq!(
        bits(&hit),
        bits(&rust),
        "{what}: {hit:?} differs from rayhit's {rust:?} on {case:?}"
    );
    invariants(&hit);
}

/// An array as a case places it: NULL; its values in an allocation of
/// exactly their size (so that AddressSanitizer sees any overread; a
/// dangling pointer for none); or copied 1 to 3 bytes past a 4-byte
/// boundary. The second value owns the memory.
fn place_slice<T: Copy>(values: &[T], at: Pointer) -> (*const T, Vec<u32>) {
    // Every array type is made of 4-byte fields.
    assert_eq!(size_of::<T>() % 4, 0);
    let words = core::mem::size_of_val(values) / 4;
    match at {
        Pointer::Null => (ptr::null(), Vec::new()),
        Pointer::Valid if values.is_empty() => (ptr::NonNull::dangling().as_ptr(), Vec::new()),
        Pointer::Valid => {
            let mut exact = vec![0u32; words];
            // SAFETY: `exact` holds exactly the values' bytes, u32-aligned
            // like `T`, and does not overlap them.
            unsafe {
                ptr::copy_nonoverlapping(
                    values.as_ptr(),
                    exact.as_mut_ptr().cast::<T>(),
                    values.len(),
                )
            };
            (exact.as_ptr().cast(), exact)
        }
        Pointer::Misaligned(offset) => {
            let mut slack = vec![0u32; words + 1];
            let start = slack.as_mut_ptr().cast::<u8>().wrapping_add(offset);
            // SAFETY: `offset` < 4, so the copy ends inside the one word of
            // slack; bytes need no alignment; no overlap.
            unsafe { ptr::copy_nonoverlapping(values.as_ptr().cast::<u8>(), start, words * 4) };
            (start.cast_const().cast(), slack)
        }
    }
}

/// Whether the library holds `tag`'s family: every family, in this build.
fn available(tag: u32) -> bool {
    matches!(
        tag,
        RH_SHAPE_SPHERE
            | RH_SHAPE_PLANE
            | RH_SHAPE_TRIANGLE
            | RH_SHAPE_BOX
            | RH_SHAPE_SLAB
            | RH_SHAPE_ORIENTED_BOX
            | RH_FAMILY_POLYGON
            | RH_FAMILY_POLYHEDRON
            | RH_FAMILY_CSG
    )
}

/// Every record-mode invariant of the module docs on one case.
fn check(case: &Case) {
    let shown = case;
    let range = case.range;
    let (shapes, _memory) = place_slice(&case.records, case.shapes_at);
    let mut ray_buffer = Aligned([0u8; core::mem::size_of::<rh_ray>() + 4]);
    let ray = place(&case.ray, case.ray_at, &mut ray_buffer);

    // rh_intersect.
    let oracle = array_oracle(case, true);
    let answer = oracle
        .as_ref()
        .map(|(ray, shapes)| closest(shapes, ray, range).map(|(h, i)| expected_hit(h, ray, i)))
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
        let shape = &valid[index];
        check_invariants("rh_intersect", &shown, ray, hit, range, |p| {
            shape.distance(p)
        });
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
    check_named("rh_any_hit", any);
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
            available(record.tag),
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
        } else if record.tag == RH_SHAPE_ORIENTED_BOX {
            // The one-shape call takes no flags: the record's are not
            // passed.
            let ob = oriented_box_of(record);
            let oracle = oracle.and_then(|ray| Ok((ray, make_oriented_box(&ob)?)));
            // SAFETY: as above.
            let status =
                unsafe { rh_oriented_box_intersect(&ob, ray, range.min, range.max, out.pointer()) };
            ("rh_oriented_box_intersect", status, oracle)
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
                hit.map(|h| expected_hit(h, ray, 0))
            })
            .map_err(|e| *e);
        check_answer(what, &shown, status, &out, answer, |hit| {
            let (ray, shape) = oracle.as_ref().expect("RH_OK only on valid input");
            check_invariants(what, &shown, ray, hit, range, |p| shape.distance(p));
        });
    }
}

// ---- pointer mode: the calls ------------------------------------------------

/// The seal of a polyhedron record as `ffi/src/query.rs` computes it
/// (FNV-1a over a version word, the count, the used planes and the bounds),
/// so that a changed record can be resealed: a forged record, whose answer
/// must then be `from_planes_and_bounds` on its contents.
fn seal(record: &rh_polyhedron) -> u32 {
    const VERSION: u32 = 0x7268_5031;
    let planes = record
        .planes
        .iter()
        .take(record.count as usize)
        .flat_map(|p| [p.a, p.b, p.c, p.d]);
    let b = record.bounds;
    let bounds = [b.min.x, b.min.y, b.min.z, b.max.x, b.max.y, b.max.z];
    [VERSION, record.count]
        .into_iter()
        .chain(planes.chain(bounds).map(f32::to_bits))
        .flat_map(u32::to_le_bytes)
        .fold(0x811c_9dc5, |h, byte| {
            (h ^ u32::from(byte)).wrapping_mul(0x0100_0193)
        })
}

/// A record of zeros: never built.
fn zeroed() -> rh_polyhedron {
    rh_polyhedron {
        count: 0,
        seal: 0,
        planes: [rh_plane::default(); RH_MAX_POLYHEDRON_PLANES],
        bounds: rh_box::default(),
    }
}

/// The record's bytes, to flip or change one.
fn record_bytes(record: &mut rh_polyhedron) -> &mut [u8] {
    // SAFETY: `rh_polyhedron` is `u32`s and `f32`s with no padding (544
    // bytes, asserted by the library), for which every byte pattern is
    // valid; the slice borrows `record` exclusively.
    unsafe {
        core::slice::from_raw_parts_mut(
            (record as *mut rh_polyhedron).cast::<u8>(),
            size_of::<rh_polyhedron>(),
        )
    }
}

fn plane_array(p: &rh_plane) -> [f32; 4] {
    [p.a, p.b, p.c, p.d]
}

/// What `rh_polyhedron_intersect` rebuilds from a record with a valid
/// seal.
fn rebuild(record: &rh_polyhedron) -> Result<Polyhedron, rh_status> {
    let count = record.count as usize;
    if !(4..=RH_MAX_POLYHEDRON_PLANES).contains(&count) {
        return Err(RH_ERR_POLYHEDRON_NOT_BUILT);
    }
    let planes: Vec<[f32; 4]> = record.planes[..count].iter().map(plane_array).collect();
    let bounds = Bounds {
        min: glam3(record.bounds.min),
        max: glam3(record.bounds.max),
    };
    Polyhedron::from_planes_and_bounds(&planes, bounds).map_err(polyhedron_status)
}

/// The built record must hold rayhit's faces and bounds, bit for bit.
fn check_record(case: &PointerCase, record: &rh_polyhedron, p: &Polyhedron) {
    assert_eq!(record.count as usize, p.len(), "record count on {case:?}");
    for i in 0..p.len() {
        assert_eq!(
            plane_array(&record.planes[i]).map(f32::to_bits),
            p.plane(i).expect("a face below len").map(f32::to_bits),
            "record plane {i} on {case:?}"
        );
    }
    let (b, want) = (record.bounds, p.bounds());
    assert_eq!(
        [b.min.x, b.min.y, b.min.z, b.max.x, b.max.y, b.max.z].map(f32::to_bits),
        [want.min.to_array(), want.max.to_array()]
            .concat()
            .iter()
            .map(|x| x.to_bits())
            .collect::<Vec<_>>()[..],
        "record bounds on {case:?}"
    );
}

/// Every pointer-mode invariant of the module docs on one case.
fn check_pointers(case: &PointerCase) {
    let range = case.range;
    let mut ray_buffer = Aligned([0u8; size_of::<rh_ray>() + 4]);
    let ray = place(&case.ray, case.ray_at, &mut ray_buffer);
    // The pointers of the query calls after the array's, then the range and
    // the ray.
    let tail = || {
        pointer_status(case.ray_at)?;
        pointer_status(case.out_at)
    };
    let mut out = Out::new(case.out_at);
    match &case.call {
        Call::Polygon { vertices, flags } => {
            let (array, _memory) = place_slice(vertices, case.array_at);
            let corners: Vec<[f32; 3]> = vertices.iter().map(|v| [v.x, v.y, v.z]).collect();
            let oracle = (|| {
                array_status(case.array_at, case.count)?;
                tail()?;
                if case.count > RH_MAX_POLYGON_VERTICES {
                    return Err(RH_ERR_POLYGON_TOO_MANY_VERTICES);
                }
                let ray = range_and_ray(range, &case.ray)?;
                if flags & !RH_FLAG_ONE_SIDED != 0 {
                    return Err(RH_ERR_BAD_FLAGS);
                }
                let points: Vec<Vec3> = vertices.iter().copied().map(glam3).collect();
                let polygon = Polygon::new(&points).map_err(polygon_status)?;
                let polygon = if flags & RH_FLAG_ONE_SIDED != 0 {
                    polygon.one_sided()
                } else {
                    polygon
                };
                Ok((ray, polygon.closest_hit(&ray, range)))
            })();
            // SAFETY: each non-NULL, aligned pointer points to what the call
            // reads or writes (a count beyond the array is refused before
            // it is read).
            let status = unsafe {
                rh_polygon_intersect(
                    array,
                    case.count,
                    *flags,
                    ray,
                    range.min,
                    range.max,
                    out.pointer(),
                )
            };
            let answer = oracle.map(|(ray, hit)| hit.map(|h| expected_hit(h, &ray, 0)));
            check_answer("rh_polygon_intersect", case, status, &out, answer, |hit| {
                let (ray, _) = oracle.expect("RH_OK only on valid input");
                check_invariants("rh_polygon_intersect", case, &ray, hit, range, |p| {
                    polygon_reference::distance_to_plane(p, &corners)
                });
            });
        }
        Call::Mesh {
            vertices,
            indices,
            flags,
        } => {
            let (array, _memory) = place_slice(vertices, case.array_at);
            let (index_array, _index_memory) = place_slice(indices, case.indices_at);
            let points: Vec<Vec3> = vertices.iter().copied().map(glam3).collect();
            let triples: Vec<[u32; 3]> = indices
                .chunks_exact(3)
                .map(|t| [t[0], t[1], t[2]])
                .collect();
            let oracle = (|| {
                array_status(case.array_at, case.count)?;
                array_status(case.indices_at, case.triangles)?;
                tail()?;
                if case.count > RH_MAX_MESH_VERTICES {
                    return Err(RH_ERR_MESH_TOO_MANY_VERTICES);
                }
                if case.triangles > RH_MAX_SHAPES {
                    return Err(RH_ERR_TOO_MANY_SHAPES);
                }
                let ray = range_and_ray(range, &case.ray)?;
                if flags & !RH_FLAG_ONE_SIDED != 0 {
                    return Err(RH_ERR_BAD_FLAGS);
                }
                let mesh = TriangleMesh::new(&points, &triples).map_err(mesh_status)?;
                let mesh = if flags & RH_FLAG_ONE_SIDED != 0 {
                    mesh.one_sided()
                } else {
                    mesh
                };
                Ok((ray, mesh.closest_hit(&ray, range)))
            })();
            // SAFETY: as for the polygon.
            let status = unsafe {
                rh_mesh_intersect(
                    array,
                    case.count,
                    index_array,
                    case.triangles,
                    *flags,
                    ray,
                    range.min,
                    range.max,
                    out.pointer(),
                )
            };
            let answer =
                oracle.map(|(ray, hit)| hit.map(|h| expected_hit(h.hit.hit, &ray, h.triangle)));
            check_answer("rh_mesh_intersect", case, status, &out, answer, |hit| {
                let (ray, _) = oracle.expect("RH_OK only on valid input");
                let triangle = hit.shape as usize;
                assert!(
                    triangle < triples.len(),
                    "triangle {triangle} beyond the count on {case:?}"
                );
                let v = triples[triangle].map(|i| {
                    let p = points[i as usize];
                    [p.x, p.y, p.z]
                });
                check_invariants("rh_mesh_intersect", case, &ray, hit, range, |p| {
                    triangle_reference::distance_to_plane(p, v)
                });
            });
        }
        Call::Planes(_) | Call::Points(_) => check_polyhedron(case, ray, &mut out),
    }
}

/// `rh_polyhedron_build` or `rh_polyhedron_from_points`, then
/// `rh_polyhedron_intersect` on the record (tampered with, or not built).
fn check_polyhedron(case: &PointerCase, ray: *const rh_ray, out: &mut Out<rh_hit>) {
    let range = case.range;
    let mut built = Out::<rh_polyhedron>::new(case.record_at);
    let (what, status, made) = match &case.call {
        Call::Planes(planes) => {
            let (array, _memory) = place_slice(planes, case.array_at);
            let made = (|| {
                array_status(case.array_at, case.count)?;
                pointer_status(case.record_at)?;
                if case.count > RH_MAX_POLYHEDRON_PLANES {
                    return Err(RH_ERR_POLYHEDRON_TOO_MANY_PLANES);
                }
                let planes: Vec<[f32; 4]> = planes.iter().map(plane_array).collect();
                Polyhedron::from_planes(&planes).map_err(polyhedron_status)
            })();
            // SAFETY: as for the polygon.
            let status = unsafe { rh_polyhedron_build(array, case.count, built.pointer()) };
            ("rh_polyhedron_build", status, made)
        }
        Call::Points(points) => {
            let (array, _memory) = place_slice(points, case.array_at);
            let made = (|| {
                array_status(case.array_at, case.count)?;
                pointer_status(case.record_at)?;
                if case.count > RH_MAX_HULL_POINTS {
                    return Err(RH_ERR_POLYHEDRON_TOO_MANY_POINTS);
                }
                let points: Vec<Vec3> = points.iter().copied().map(glam3).collect();
                Polyhedron::from_points(&points).map_err(polyhedron_status)
            })();
            // SAFETY: as for the polygon.
            let status = unsafe { rh_polyhedron_from_points(array, case.count, built.pointer()) };
            ("rh_polyhedron_from_points", status, made)
        }
        _ => unreachable!("only polyhedron calls"),
    };
    check_named(what, status);
    assert_eq!(
        status,
        made.as_ref().map_or_else(|e| *e, |_| RH_OK),
        "{what}: wrong status on {case:?}"
    );
    let record = match &made {
        Ok(p) => {
            let record = built.value();
            check_record(case, &record, p);
            Some(record)
        }
        Err(_) => {
            assert!(
                built.untouched(),
                "{what}: wrote the record with status {status:?} on {case:?}"
            );
            None
        }
    };

    // The record queried and what it must answer as.
    let (record, verdict) = match (record, case.tamper, made) {
        (Some(record), Tamper::None, Ok(p)) => (record, Ok(p)),
        (Some(mut record), Tamper::Flip { offset, mask }, Ok(p)) => {
            record_bytes(&mut record)[offset] ^= mask;
            let planes = 8 + 16 * p.len()..8 + 16 * RH_MAX_POLYHEDRON_PLANES;
            let verdict = if planes.contains(&offset) {
                Ok(p)
            } else {
                Err(RH_ERR_POLYHEDRON_NOT_BUILT)
            };
            (record, verdict)
        }
        (Some(mut record), Tamper::Reseal { word, bits }, _) => {
            record_bytes(&mut record)[4 * word..4 * word + 4].copy_from_slice(&bits.to_ne_bytes());
            record.seal = seal(&record);
            let verdict = rebuild(&record);
            (record, verdict)
        }
        _ => (zeroed(), Err(RH_ERR_POLYHEDRON_NOT_BUILT)),
    };
    let mut record_buffer = Aligned([0u8; size_of::<rh_polyhedron>() + 4]);
    let at = place(&record, case.record_at, &mut record_buffer);
    let oracle = (|| {
        pointer_status(case.record_at)?;
        pointer_status(case.ray_at)?;
        pointer_status(case.out_at)?;
        let ray = range_and_ray(range, &case.ray)?;
        let p = verdict?;
        Ok((ray, p))
    })();
    // SAFETY: each non-NULL, aligned pointer points to what the call reads
    // or writes.
    let status = unsafe { rh_polyhedron_intersect(at, ray, range.min, range.max, out.pointer()) };
    let answer = oracle
        .as_ref()
        .map(|(ray, p)| {
            p.closest_face_hit(ray, range)
                .map(|h| expected_hit(h.hit, ray, h.face))
        })
        .map_err(|e| *e);
    let shown = (case, &record);
    check_answer(
        "rh_polyhedron_intersect",
        &shown,
        status,
        out,
        answer,
        |hit| {
            let (ray, p) = oracle.as_ref().expect("RH_OK only on valid input");
            let face = hit.shape as usize;
            let plane = p.plane(face).expect("a face below the count");
            check_invariants("rh_polyhedron_intersect", &shown, ray, hit, range, |q| {
                polyhedron_reference::signed_distance(q, &plane).abs()
            });
        },
    );
}

// ---- CSG mode ---------------------------------------------------------------

/// The most records a CSG input makes.
const MAX_CSG_RECORDS: u8 = 20;

/// A decoded CSG-mode input: `rh_csg_intersect` and `rh_csg_check` on the
/// first `shape_count` records and `step_count` steps (each at most the
/// array's length, or beyond the call's bound so that it is refused
/// before it is read).
#[derive(Clone)]
struct CsgCase {
    records: Vec<rh_shape>,
    steps: Vec<rh_csg_step>,
    shape_count: usize,
    step_count: usize,
    ray: rh_ray,
    range: Interval,
    shapes_at: Pointer,
    steps_at: Pointer,
    ray_at: Pointer,
    out_at: Pointer,
}

impl core::fmt::Debug for CsgCase {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let steps: Vec<_> = self.steps.iter().map(|s| (s.op, s.leaf)).collect();
        f.debug_struct("CsgCase")
            .field(
                "records (tag, flags, payload)",
                &shown_records(&self.records),
            )
            .field("steps (op, leaf)", &steps)
            .field("shape_count", &self.shape_count)
            .field("step_count", &self.step_count)
            .field("ray", &self.ray)
            .field("range", &self.range)
            .field("shapes_at", &self.shapes_at)
            .field("steps_at", &self.steps_at)
            .field("ray_at", &self.ray_at)
            .field("out_at", &self.out_at)
            .finish()
    }
}

/// A point in the cube of half-side `r` around `c`.
fn around(b: &mut Bytes, c: [f64; 3], r: f64) -> [f32; 3] {
    let o = b.signed3();
    position3([0, 1, 2].map(|i| c[i] + r * o[i]))
}

/// A normal from bytes: in [−1, 1]³, as f32 (zero now and then).
fn csg_normal(b: &mut Bytes) -> Vec3 {
    Vec3::from(b.signed3().map(|x| x as f32))
}

/// One record of a CSG input, made around the cluster (centre `c`, size
/// `r`) so that the solids overlap, and the point a ray may aim at: mostly
/// valid solids of every family (sphere, box, slab, oriented box, plane
/// two-sided or, one time in four, one-sided), sometimes a triangle, a raw
/// or half-raw record, or a solid with flags its family refuses.
fn csg_record(b: &mut Bytes, c: [f64; 3], r: f64) -> (rh_shape, Option<Vec3>) {
    let size = |b: &mut Bytes| r * (0.125 + b.unit());
    match b.choice(32) {
        29 => {
            const TAGS: [u32; 9] = [
                0,
                RH_SHAPE_SPHERE,
                RH_SHAPE_PLANE,
                RH_SHAPE_TRIANGLE,
                RH_SHAPE_BOX,
                RH_SHAPE_SLAB,
                RH_SHAPE_ORIENTED_BOX,
                RH_FAMILY_CSG,
                u32::MAX,
            ];
            let tag = TAGS[usize::from(b.choice(9))];
            let mut record = blank(tag, u32::from(b.choice(4)));
            record.data.words = [(); RH_SHAPE_PAYLOAD_WORDS].map(|()| b.word());
            (record, None)
        }
        30 => {
            let mut record = blank(b.word(), b.word());
            record.data.words = [(); RH_SHAPE_PAYLOAD_WORDS].map(|()| b.word());
            (record, None)
        }
        27..=28 => {
            let v = [around(b, c, r), around(b, c, r), around(b, c, r)];
            let flags = if b.flag() { RH_FLAG_ONE_SIDED } else { 0 };
            let triangle = rh_triangle {
                v0: vec3(v[0]),
                v1: vec3(v[1]),
                v2: vec3(v[2]),
            };
            (rh_shape::triangle(triangle, flags), Some(Vec3::from(v[0])))
        }
        kind @ (0..=5 | 31) => {
            let bad = kind == 31;
            let centre = around(b, c, r);
            let radius = size(b) as f32;
            let mut record = rh_shape::sphere(rh_sphere {
                centre: vec3(centre),
                radius,
            });
            if bad {
                record.flags = match b.choice(3) {
                    0 => RH_FLAG_ONE_SIDED,
                    1 => 2,
                    _ => b.word() | (1 << 31),
                };
            }
            (record, Some(Vec3::from(centre)))
        }
        6..=10 => {
            let centre = around(b, c, r).map(f64::from);
            let flat = usize::from(b.choice(48));
            let half: [f64; 3] = core::array::from_fn(|i| if i == flat { 0.0 } else { size(b) });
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
            let record = rh_shape::aabb(rh_box {
                min: vec3(min),
                max: vec3(max),
            });
            (record, Some(point))
        }
        11..=14 => {
            let normal = csg_normal(b);
            let p0 = Vec3::from(around(b, c, r));
            let level = normal.dot(p0);
            let half = size(b) as f32 * rayhit::math::max_abs(normal);
            let record = rh_shape::slab(rh_slab {
                normal: vec3(normal.to_array()),
                lo: level - half,
                hi: level + half,
            });
            (record, Some(p0))
        }
        15..=20 => {
            let centre = around(b, c, r);
            let half = [(); 3].map(|()| size(b) as f32);
            let q = [(); 4].map(|()| f32::from(b.byte() as i8));
            let length = q.iter().map(|x| x * x).sum::<f32>().sqrt();
            let q = if length == 0.0 {
                [0.0, 0.0, 0.0, 1.0]
            } else if b.choice(16) == 15 {
                // Not normalised, as the bytes are: refused.
                q.map(|x| x / 127.0)
            } else {
                q.map(|x| x / length)
            };
            let record = rh_shape::oriented_box(rh_oriented_box {
                centre: vec3(centre),
                half_extents: vec3(half),
                rotation: rh_quat {
                    x: q[0],
                    y: q[1],
                    z: q[2],
                    w: q[3],
                },
            });
            (record, Some(Vec3::from(centre)))
        }
        _ => {
            let normal = csg_normal(b);
            let p0 = Vec3::from(around(b, c, r));
            let plane = rh_plane {
                a: normal.x,
                b: normal.y,
                c: normal.z,
                d: -normal.dot(p0),
            };
            let flags = match b.choice(8) {
                0..=5 => 0,
                6 => RH_FLAG_ONE_SIDED,
                _ => 2 | u32::from(b.choice(2)),
            };
            (rh_shape::plane(plane, flags), Some(p0))
        }
    }
}

/// A leaf's record index: in the array (0 for none) thirty-one times in
/// thirty-two, else at or past its end.
fn leaf_index(b: &mut Bytes, n: usize) -> u32 {
    let n = n as u32;
    match b.choice(32) {
        31 => match b.choice(3) {
            0 => n + u32::from(b.choice(4)),
            1 => u32::MAX,
            _ => b.word(),
        },
        _ => u32::from(b.byte()) % n.max(1),
    }
}

/// A random operator step.
fn operator(b: &mut Bytes) -> rh_csg_step {
    const OPS: [u32; 3] = [RH_CSG_UNION, RH_CSG_INTERSECTION, RH_CSG_DIFFERENCE];
    rh_csg_step::operator(OPS[usize::from(b.choice(3))])
}

/// A well-formed postfix program of `leaves` leaves over `n` records: a
/// random split, each side's program, an operator.
fn expression(b: &mut Bytes, leaves: usize, n: usize, out: &mut Vec<rh_csg_step>) {
    if leaves <= 1 {
        out.push(rh_csg_step::leaf(leaf_index(b, n)));
        return;
    }
    let left = 1 + usize::from(b.byte()) % (leaves - 1);
    expression(b, left, n, out);
    expression(b, leaves - left, n, out);
    out.push(operator(b));
}

/// A raw `op`: no step, each known one, past them, or any word.
fn raw_op(b: &mut Bytes) -> u32 {
    match b.choice(8) {
        0 => 0,
        1..=2 => RH_CSG_LEAF,
        3 => RH_CSG_UNION,
        4 => RH_CSG_INTERSECTION,
        5 => RH_CSG_DIFFERENCE,
        6 => RH_CSG_DIFFERENCE + 1 + u32::from(b.choice(4)),
        _ => b.word(),
    }
}

/// A raw step: a raw op, and a leaf field that is 0, a small index or any
/// word.
fn raw_step(b: &mut Bytes, n: usize) -> rh_csg_step {
    let op = raw_op(b);
    let leaf = match b.choice(4) {
        0 => 0,
        1..=2 => u32::from(b.byte()) % (n as u32 + 2),
        _ => b.word(),
    };
    rh_csg_step { op, leaf }
}

/// The program over `n` records: mostly a well-formed expression of 1 to
/// `RH_MAX_CSG_LEAVES` leaves (one time in sixteen one more, past the leaf
/// bound), one time in four changed (a step replaced by a raw one, an
/// operator given a leaf, a step deleted, a leaf or an operator inserted,
/// the program cut short); else `RH_MAX_CSG_LEAVES` + 1 to + 16 steps,
/// mostly leaves (past the leaf bound), or 0 to 40 raw steps.
fn program(b: &mut Bytes, n: usize) -> Vec<rh_csg_step> {
    match b.choice(16) {
        0..=11 => {
            let leaves = match b.choice(16) {
                0..=7 => 1 + usize::from(b.choice(6)),
                15 => RH_MAX_CSG_LEAVES + 1,
                _ => 1 + usize::from(b.choice(RH_MAX_CSG_LEAVES as u8)),
            };
            let mut steps = Vec::with_capacity(2 * leaves);
            expression(b, leaves, n, &mut steps);
            if b.choice(4) == 3 {
                for _ in 0..1 + b.choice(3) {
                    let at = usize::from(b.byte()) % (steps.len() + 1);
                    match b.choice(6) {
                        0 if at < steps.len() => steps[at] = raw_step(b, n),
                        1 if at < steps.len() => {
                            steps[at] = operator(b);
                            steps[at].leaf = 1 + u32::from(b.choice(4));
                        }
                        2 if at < steps.len() => {
                            steps.remove(at);
                        }
                        3 => steps.insert(at, rh_csg_step::leaf(leaf_index(b, n))),
                        4 => steps.insert(at, operator(b)),
                        _ => steps.truncate(at),
                    }
                }
            }
            steps
        }
        12..=13 => {
            let count = RH_MAX_CSG_LEAVES + 1 + usize::from(b.choice(16));
            (0..count)
                .map(|_| match b.choice(8) {
                    7 => operator(b),
                    _ => rh_csg_step::leaf(leaf_index(b, n)),
                })
                .collect()
        }
        _ => {
            let count = usize::from(b.choice(41));
            (0..count).map(|_| raw_step(b, n)).collect()
        }
    }
}

fn decode_csg(data: &[u8]) -> CsgCase {
    let mut b = Bytes::new(data);
    // Raw rays and ranges one time in four of raw mode: most cases reach
    // the evaluator.
    let raw = is_raw_mode(b.byte()) && b.choice(4) == 3;
    let scale = b.scale();
    // The cluster the solids are made in.
    let c = b.signed3().map(|x| x * scale);
    let r = scale * pow2(-i32::from(b.choice(21))) * (0.5 + 0.5 * b.unit());
    let n = match b.choice(4) {
        // 1 to 8, or none (so that zero bytes make one record).
        0..=2 => usize::from(1 + b.choice(9)) % 9,
        _ => usize::from(b.choice(MAX_CSG_RECORDS + 1)),
    };
    let mut records = Vec::with_capacity(n);
    let mut points = Vec::with_capacity(n);
    for _ in 0..n {
        let (record, point) = csg_record(&mut b, c, r);
        records.push(record);
        points.push(point);
    }
    let steps = program(&mut b, n);

    // The ray: raw bits in raw mode, else from around the cluster (near,
    // at its size, or up to 2^23 sizes away), aimed at a leaf's point
    // (within 2^−m of the size) or the centre, along an axis, or anywhere.
    let ray = if raw {
        rh_ray {
            origin: vec3(b.raw3()),
            direction: vec3(b.raw3()),
        }
    } else {
        let origin = match b.choice(4) {
            0..=1 => around(&mut b, c, 4.0 * r),
            2 => {
                let far = r * pow2(i32::from(b.choice(24)));
                around(&mut b, c, far)
            }
            _ => around(&mut b, c, 0.25 * r),
        };
        let origin = Vec3::from(origin);
        let mut targets: Vec<Vec3> = steps
            .iter()
            .filter(|s| s.op == RH_CSG_LEAF)
            .filter_map(|s| points.get(s.leaf as usize).copied().flatten())
            .collect();
        targets.push(Vec3::from(position3(c)));
        let direction = match b.choice(4) {
            0..=1 => {
                let target = targets[usize::from(b.byte()) % targets.len()];
                let jitter = r * pow2(-i32::from(b.choice(24)));
                target + Vec3::from(b.signed3().map(|x| (x * jitter) as f32)) - origin
            }
            2 => {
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
        b.range(r)
    };

    let mut at = [Pointer::Valid; 4];
    let (mut shape_count, mut step_count) = (n, steps.len());
    let fault = b.byte();
    if fault.is_multiple_of(8) {
        let bits = b.byte();
        let offsets = b.word();
        for (k, slot) in at.iter_mut().enumerate() {
            *slot = if bits & (1 << k) != 0 {
                Pointer::Null
            } else if bits & (16 << k) != 0 {
                Pointer::Misaligned((offsets >> (8 * k)) as usize % 3 + 1)
            } else {
                Pointer::Valid
            };
        }
    }
    // From the byte's other bits, so that a count fault and a pointer
    // fault can meet (the count is checked after the pointers).
    match (fault >> 3) % 16 {
        1 => {
            shape_count = match b.choice(4) {
                0 => RH_MAX_SHAPES + 1,
                1 => usize::MAX,
                2 => RH_MAX_SHAPES + 1 + b.word() as usize,
                // A prefix of the records: leaves past it are out of range.
                _ => usize::from(b.byte()) % (n + 1),
            }
        }
        2 => {
            step_count = match b.choice(4) {
                0 => RH_MAX_CSG_STEPS + 1,
                1 => usize::MAX,
                2 => 0,
                _ => usize::from(b.byte()) % (steps.len() + 1),
            }
        }
        _ => {}
    }
    let [shapes_at, steps_at, ray_at, out_at] = at;
    CsgCase {
        records,
        steps,
        shape_count,
        step_count,
        ray,
        range,
        shapes_at,
        steps_at,
        ray_at,
        out_at,
    }
}

/// The counts' verdict: the records', then the steps'.
fn csg_counts(shape_count: usize, step_count: usize) -> Result<(), rh_status> {
    if shape_count > RH_MAX_SHAPES {
        Err(RH_ERR_TOO_MANY_SHAPES)
    } else if step_count == 0 {
        Err(RH_ERR_CSG_EMPTY)
    } else if step_count > RH_MAX_CSG_STEPS {
        Err(RH_ERR_CSG_TOO_MANY_STEPS)
    } else {
        Ok(())
    }
}

/// The program's verdict after the pointers, counts, range and ray, from
/// the header's order: every record in index order, each step in order
/// (its op; for a leaf, its index, the leaf count, a solid), then the
/// structure by a stack simulated here. The validated records.
fn csg_program(records: &[rh_shape], steps: &[rh_csg_step]) -> Result<Vec<Valid>, rh_status> {
    let valid = records
        .iter()
        .map(validate)
        .collect::<Result<Vec<_>, _>>()?;
    let mut leaves = 0;
    for step in steps {
        match (step.op, step.leaf) {
            (RH_CSG_LEAF, leaf) => {
                let index = leaf as usize;
                if index >= records.len() {
                    return Err(RH_ERR_CSG_LEAF_OUT_OF_RANGE);
                }
                if leaves == RH_MAX_CSG_LEAVES {
                    return Err(RH_ERR_CSG_TOO_MANY_LEAVES);
                }
                let record = &records[index];
                let one_sided =
                    record.tag == RH_SHAPE_PLANE && record.flags & RH_FLAG_ONE_SIDED != 0;
                if one_sided || valid[index].solid().is_none() {
                    return Err(RH_ERR_CSG_NOT_A_SOLID);
                }
                leaves += 1;
            }
            (RH_CSG_UNION | RH_CSG_INTERSECTION | RH_CSG_DIFFERENCE, 0) => {}
            _ => return Err(RH_ERR_CSG_UNKNOWN_STEP),
        }
    }
    let mut depth = 0usize;
    for step in steps {
        if step.op == RH_CSG_LEAF {
            depth += 1;
        } else if depth < 2 {
            return Err(RH_ERR_CSG_MISSING_OPERAND);
        } else {
            depth -= 1;
        }
    }
    if depth != 1 {
        return Err(RH_ERR_CSG_UNFINISHED);
    }
    Ok(valid)
}

/// What `rh_csg_intersect` must do: the first refusal, or the validated
/// ray and records.
fn csg_intersect_oracle(case: &CsgCase) -> Result<(Ray, Vec<Valid>), rh_status> {
    array_status(case.shapes_at, case.shape_count)?;
    array_status(case.steps_at, case.step_count)?;
    pointer_status(case.ray_at)?;
    pointer_status(case.out_at)?;
    csg_counts(case.shape_count, case.step_count)?;
    let ray = range_and_ray(case.range, &case.ray)?;
    let valid = csg_program(
        &case.records[..case.shape_count],
        &case.steps[..case.step_count],
    )?;
    Ok((ray, valid))
}

/// What `rh_csg_check` must return: as `rh_csg_intersect` without the ray,
/// the range and the output.
fn csg_check_oracle(case: &CsgCase) -> rh_status {
    let verdict = (|| {
        array_status(case.shapes_at, case.shape_count)?;
        array_status(case.steps_at, case.step_count)?;
        csg_counts(case.shape_count, case.step_count)?;
        csg_program(
            &case.records[..case.shape_count],
            &case.steps[..case.step_count],
        )
    })();
    verdict.map_or_else(|e| e, |_| RH_OK)
}

/// rayhit's answer on a valid program, built here from rayhit's types:
/// `closest_leaf_hit` as the record of the leaf's record index.
fn csg_expected(
    case: &CsgCase,
    ray: &Ray,
    valid: &[Valid],
    shown: &dyn core::fmt::Debug,
) -> Option<rh_hit> {
    let steps = &case.steps[..case.step_count];
    let program: Vec<Step<'_>> = steps
        .iter()
        .map(|s| match s.op {
            RH_CSG_LEAF => Step::Leaf(valid[s.leaf as usize].solid().expect("a solid leaf")),
            RH_CSG_UNION => Step::Union,
            RH_CSG_INTERSECTION => Step::Intersection,
            _ => Step::Difference,
        })
        .collect();
    let csg = match Csg::<RH_MAX_CSG_STEPS, RH_MAX_CSG_STEPS>::new(&program) {
        Ok(csg) => csg,
        Err(e) => panic!("Csg::new refuses {e:?} a program the oracle passed: {shown:?}"),
    };
    csg.closest_leaf_hit(ray, case.range)
        .map(|h| expected_hit(h.hit, ray, steps[h.leaf].leaf as usize))
}

/// Every CSG-mode invariant of the module docs on one case.
fn check_csg(case: &CsgCase) {
    let shown = case;
    let range = case.range;
    let (shapes, _shape_memory) = place_slice(&case.records, case.shapes_at);
    let (steps, _step_memory) = place_slice(&case.steps, case.steps_at);
    let mut ray_buffer = Aligned([0u8; size_of::<rh_ray>() + 4]);
    let ray = place(&case.ray, case.ray_at, &mut ray_buffer);

    let oracle = csg_intersect_oracle(case);
    let answer = oracle
        .as_ref()
        .map(|(ray, valid)| csg_expected(case, ray, valid, &shown))
        .map_err(|e| *e);
    let mut out = Out::new(case.out_at);
    // SAFETY: each non-NULL, aligned pointer points to what the call reads
    // or writes: the records and steps (a count beyond an array is beyond
    // the call's bound, refused before it is read), the ray, the output.
    let status = unsafe {
        rh_csg_intersect(
            shapes,
            case.shape_count,
            steps,
            case.step_count,
            ray,
            range.min,
            range.max,
            out.pointer(),
        )
    };
    check_answer("rh_csg_intersect", &shown, status, &out, answer, |hit| {
        let (ray, valid) = oracle.as_ref().expect("RH_OK only on valid input");
        let index = hit.shape as usize;
        assert!(
            case.steps[..case.step_count]
                .iter()
                .any(|s| s.op == RH_CSG_LEAF && s.leaf == hit.shape),
            "rh_csg_intersect: hit record {index} is no leaf's on {shown:?}"
        );
        let shape = &valid[index];
        check_invariants("rh_csg_intersect", &shown, ray, hit, range, |p| {
            shape.distance(p)
        });
    });

    // rh_csg_check: its own oracle, and the intersect's status on the
    // same program when the ray's checks pass.
    // SAFETY: as for rh_csg_intersect.
    let checked = unsafe { rh_csg_check(shapes, case.shape_count, steps, case.step_count) };
    check_named("rh_csg_check", checked);
    assert_eq!(
        checked,
        csg_check_oracle(case),
        "rh_csg_check: wrong status on {shown:?}"
    );
    let ray_ok = case.ray_at == Pointer::Valid
        && case.out_at == Pointer::Valid
        && range_and_ray(range, &case.ray).is_ok();
    if ray_ok {
        let want = if status.is_error() { status } else { RH_OK };
        assert_eq!(
            checked, want,
            "rh_csg_check disagrees with rh_csg_intersect's {status:?} on {shown:?}"
        );
    }
}

/// Every input: the mode byte picks the record, the CSG or the pointer
/// calls.
fn check_input(data: &[u8]) {
    for tag in (0..=9).chain([u32::MAX]) {
        assert_eq!(
            rh_family_available(tag),
            available(tag),
            "rh_family_available({tag})"
        );
    }
    match data.first() {
        Some(192..) => check_pointers(&decode_pointers(data)),
        Some(160..=191) => check_csg(&decode_csg(data)),
        _ => check(&decode(data)),
    }
}

fuzz_target!(|data: &[u8]| {
    check_input(data);
});
