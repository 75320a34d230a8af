//! The plain data C passes in and gets back, and its validation through
//! rayhit's constructors.
//!
//! Every field is a `float` or a `uint32_t` (or, in the output, a `bool`
//! the library writes), so every record is 4-byte aligned on every target,
//! and any bits C stores in an input record are a valid value of it: a bad
//! value is a status, never undefined behaviour.

use crate::status::rh_status::{self, *};
use rayhit::glam::Vec3;
#[cfg(any(
    feature = "sphere",
    feature = "plane",
    feature = "triangle",
    feature = "box",
    feature = "slab",
    feature = "oriented_box"
))]
use rayhit::Surface;
use rayhit::{Hit, Interval, Ray};

/// The most shapes one call accepts: 1024.
///
/// A call validates and queries each shape in turn (a linear scan, each step
/// of constant worst-case time), so this bound is what makes the worst-case
/// time of every call a constant that firmware can budget for. Scenes larger
/// than this want a bounding-volume hierarchy rather than a scan. It also
/// keeps every shape index well inside `uint32_t`.
pub const RH_MAX_SHAPES: usize = 1024;

/// Tag of a sphere record: `rh_shape.data.sphere`. Tag 0 is no family, so a
/// zero-filled record is refused (`RH_ERR_UNKNOWN_TAG`).
pub const RH_SHAPE_SPHERE: u32 = 1;

/// Tag of a plane record: `rh_shape.data.plane`.
pub const RH_SHAPE_PLANE: u32 = 2;

/// Tag of a triangle record: `rh_shape.data.triangle`.
pub const RH_SHAPE_TRIANGLE: u32 = 3;

/// Tag of an axis-aligned box record: `rh_shape.data.box`.
pub const RH_SHAPE_BOX: u32 = 4;

/// Tag of a slab record: `rh_shape.data.slab`.
pub const RH_SHAPE_SLAB: u32 = 5;

/// Tag of an oriented box record: `rh_shape.data.oriented_box`.
pub const RH_SHAPE_ORIENTED_BOX: u32 = 6;

/// The family of polygons, for `rh_family_available`. Polygons are not
/// records: `rh_polygon_intersect` takes the vertices by pointer, and an
/// `rh_shape` with this tag is `RH_ERR_UNKNOWN_TAG`.
pub const RH_FAMILY_POLYGON: u32 = 7;

/// The family of convex polyhedra, for `rh_family_available`. Polyhedra are
/// not records either: `rh_polyhedron_build` fills an `rh_polyhedron`, and
/// an `rh_shape` with this tag is `RH_ERR_UNKNOWN_TAG`. (Triangle meshes,
/// `rh_mesh_intersect`, are the family `RH_SHAPE_TRIANGLE`.)
pub const RH_FAMILY_POLYHEDRON: u32 = 8;

/// The most vertices of one polygon: 65 536 (rayhit's `MAX_VERTICES`). A
/// polygon call costs O(count): its validation and its query are each one
/// pass over the vertices.
pub const RH_MAX_POLYGON_VERTICES: usize = 1 << 16;

/// The most vertices one mesh call accepts: 2^20. The vertex count bounds
/// only the memory the call may read (12 MiB, so that the slice is well
/// inside the address space of a 32-bit target); its time is bounded by
/// the triangle count, at most `RH_MAX_SHAPES`.
pub const RH_MAX_MESH_VERTICES: usize = 1 << 20;

/// The most planes of one polyhedron: 32. A built `rh_polyhedron` holds
/// this many, and a query on it takes 4,616 bytes of stack on the
/// Cortex-M4F (measured by the C firmware, whatever the count), most of it
/// rayhit's `ConvexPolyhedron<32>` and its query.
pub const RH_MAX_POLYHEDRON_PLANES: usize = 32;

/// The most points `rh_polyhedron_from_points` takes: 64. Its hull costs
/// O(count⁴) (each of the count³/6 triples tested against every point):
/// about 4·10⁶ dot products at 64, once, when the polyhedron is built.
pub const RH_MAX_HULL_POINTS: usize = 64;

/// Flag: cull back faces. A ray crossing the surface along its normal (from
/// the inside of the half-space, for a plane; from behind the winding, for a
/// triangle) does not hit it. Taken by planes and triangles; any other
/// family (spheres, boxes, slabs) refuses it with `RH_ERR_BAD_FLAGS`.
pub const RH_FLAG_ONE_SIDED: u32 = 1 << 0;

/// The size of a shape record's payload in 32-bit words: 12 (48 bytes).
///
/// The payload is sized for the largest fixed-size closed form planned (a
/// quadric's ten coefficients), with room to spare, so that families added
/// later fit in the same 56-byte record (a triangle takes 9 words, an
/// oriented box 10, a box 6, a slab 5). Families with variable-size data
/// (polygons, meshes, polyhedra) are not records: a pointer would make the
/// record 8-byte aligned on 64-bit hosts, so they have calls of their own.
pub const RH_SHAPE_PAYLOAD_WORDS: usize = 12;

/// A point or a vector.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct rh_vec3 {
    /// The x component.
    pub x: f32,
    /// The y component.
    pub y: f32,
    /// The z component.
    pub z: f32,
}

/// A ray `origin + t * direction`.
///
/// The direction need not be unit length: the library normalises it, so
/// every t it reports is a distance along the ray. Validated on every call:
/// the origin must be finite and within 2^40 of zero in each component, the
/// direction finite and not zero.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct rh_ray {
    /// Where the ray starts.
    pub origin: rh_vec3,
    /// Which way it goes; any non-zero finite length.
    pub direction: rh_vec3,
}

/// A solid ball: the points within `radius` of `centre`.
///
/// Validated on every call: the centre finite and within 2^40 of zero in
/// each component, the radius finite, in [2^-40, 2^40].
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct rh_sphere {
    /// The centre.
    pub centre: rh_vec3,
    /// The radius.
    pub radius: f32,
}

/// The plane `a*x + b*y + c*z + d = 0`, and the half-space
/// `a*x + b*y + c*z + d <= 0` below it. (a, b, c) is the outward normal, of
/// any non-zero length.
///
/// Validated on every call: all four finite, (a, b, c) not zero and no
/// non-zero component below 2^-100 of the largest, and the plane within 2^40
/// of the origin.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct rh_plane {
    /// The normal's x coefficient.
    pub a: f32,
    /// The normal's y coefficient.
    pub b: f32,
    /// The normal's z coefficient.
    pub c: f32,
    /// The offset.
    pub d: f32,
}

/// A triangle `v0 v1 v2`, two-sided unless `RH_FLAG_ONE_SIDED`.
///
/// The winding gives the front face: the normal is (v1 - v0) x (v2 - v0)
/// normalised, and a ray crossing against it is `entering`. Validated on
/// every call: each vertex finite and within 2^40 of zero in each component
/// (v0 first, then v1, then v2), no two vertices equal, the longest edge at
/// least 2^-40 in its largest component, and the vertices not collinear
/// (the sine of every corner's angle at least 2^-18). Shared edges
/// and vertices of a mesh are watertight: a ray through one hits exactly
/// one of the triangles that meet there (rayhit's robust test).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct rh_triangle {
    /// The first vertex.
    pub v0: rh_vec3,
    /// The second vertex.
    pub v1: rh_vec3,
    /// The third vertex.
    pub v2: rh_vec3,
}

/// The solid axis-aligned box `min <= p <= max` (componentwise). Takes no
/// flags.
///
/// Validated on every call: `min` finite, then `max` finite, each component
/// of both within 2^40 of zero, and `min <= max` on every axis (equal on an
/// axis is a flat box, a rectangle, which is accepted). A ray through an
/// edge or a corner is never lost; a ray starting inside hits the face it
/// leaves by.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct rh_box {
    /// The lower corner.
    pub min: rh_vec3,
    /// The upper corner.
    pub max: rh_vec3,
}

/// The solid slab `lo <= normal . p <= hi` between two parallel planes
/// (`normal` of any non-zero length; `lo == hi` is a single plane, as a
/// solid of zero thickness). Takes no flags.
///
/// A ray from outside hits the face it enters by (normal -normal at `lo`,
/// +normal at `hi`), one from inside the face it leaves by; a ray parallel
/// to the faces misses. Validated on every call, in this order: `normal`
/// finite, `hi` finite, `normal` not zero and no non-zero component below
/// 2^-100 of the largest, the face `normal . p = hi` within 2^40 of the
/// origin, `lo` finite, the face `normal . p = lo` within 2^40, and
/// `lo <= hi`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct rh_slab {
    /// The normal n, pointing from the `lo` face to the `hi` face.
    pub normal: rh_vec3,
    /// The lower bound of n . p.
    pub lo: f32,
    /// The upper bound of n . p.
    pub hi: f32,
}

/// A rotation as a unit quaternion `w + x i + y j + z k`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct rh_quat {
    /// The i component.
    pub x: f32,
    /// The j component.
    pub y: f32,
    /// The k component.
    pub z: f32,
    /// The real part.
    pub w: f32,
}

/// The solid box of half extents `half_extents` along its own axes, turned
/// by `rotation` and centred at `centre`: the points
/// `centre + R * (u * h.x, v * h.y, s * h.z)` with `|u|, |v|, |s| <= 1`.
/// Takes no flags.
///
/// rayhit intersects it as the cube [-1, 1]^3 placed by an affine instance
/// (the ray taken into the cube's space, t and the normal brought back), so
/// the hit is the face the ray enters by or, from inside, leaves by, and
/// rays through edges and corners are never lost. Validated on every call,
/// in this order: `centre` finite, each half extent finite and positive,
/// `rotation` finite and of unit length within 2^-10 (it is normalised),
/// the box not too large (half extents up to 2^32), `centre` within 2^40
/// of zero, and the box not so thin that f32 cannot invert its transform
/// (sides in a ratio beyond about 1 : 20 000).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct rh_oriented_box {
    /// The centre.
    pub centre: rh_vec3,
    /// Half the side along each of the box's own axes, before the rotation.
    pub half_extents: rh_vec3,
    /// The box's orientation.
    pub rotation: rh_quat,
}

/// A convex polyhedron made by `rh_polyhedron_build` or
/// `rh_polyhedron_from_points`: up to `RH_MAX_POLYHEDRON_PLANES`
/// half-spaces `a*x + b*y + c*z + d <= 0`, their bounds, and a seal over
/// both (544 bytes, 4-byte aligned).
///
/// Building does the expensive validation once (boundedness, emptiness and
/// the bounds of the vertices, O(count^4)); a query checks the seal and
/// each plane again (O(count)). Treat the record as read-only: it may be
/// copied (even into flash) but a record not made by the build calls, or
/// changed since, is `RH_ERR_POLYHEDRON_NOT_BUILT` (the seal is a 32-bit
/// checksum, so a change is missed with odds of about 2^-32; the answers
/// on such a record are then still finite and never a crash, but not
/// rayhit's).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct rh_polyhedron {
    /// The number of planes, 4 to `RH_MAX_POLYHEDRON_PLANES`.
    pub count: u32,
    /// The checksum of `count`, `planes[0 .. count)` and `bounds`.
    pub seal: u32,
    /// The planes; `planes[i]` is face i, which `rh_hit.shape` names. From
    /// points, the hull's face planes (each scaled by a power of two).
    pub planes: [rh_plane; RH_MAX_POLYHEDRON_PLANES],
    /// A box around the vertices, rounded outward (infinite for a sliver
    /// whose vertices f32 cannot place).
    pub bounds: rh_box,
}

/// The parameters of a shape: the member named by `rh_shape.tag`.
///
/// Only that member is read, so only it need be initialised. `words` fixes
/// the payload's size for every family to come (`RH_SHAPE_PAYLOAD_WORDS`).
#[repr(C)]
#[derive(Clone, Copy)]
pub union rh_shape_data {
    /// With `RH_SHAPE_SPHERE`.
    pub sphere: rh_sphere,
    /// With `RH_SHAPE_PLANE`.
    pub plane: rh_plane,
    /// With `RH_SHAPE_TRIANGLE`.
    pub triangle: rh_triangle,
    /// With `RH_SHAPE_BOX`.
    pub r#box: rh_box,
    /// With `RH_SHAPE_SLAB`.
    pub slab: rh_slab,
    /// With `RH_SHAPE_ORIENTED_BOX`.
    pub oriented_box: rh_oriented_box,
    /// The payload as raw words; no family reads it.
    pub words: [u32; RH_SHAPE_PAYLOAD_WORDS],
}

/// One shape: a family tag, flags and the family's parameters (56 bytes,
/// 4-byte aligned, on every target).
///
/// Set `tag` to an `RH_SHAPE_*` value and fill the union member it names.
/// Every call validates every record it reads, so a record needs no setup
/// and may be changed between calls (not during one).
#[repr(C)]
#[derive(Clone, Copy)]
pub struct rh_shape {
    /// `RH_SHAPE_SPHERE`, `RH_SHAPE_PLANE`, `RH_SHAPE_TRIANGLE`,
    /// `RH_SHAPE_BOX`, `RH_SHAPE_SLAB`, `RH_SHAPE_ORIENTED_BOX`: which
    /// member of `data`.
    /// Any other value is `RH_ERR_UNKNOWN_TAG`.
    pub tag: u32,
    /// `RH_FLAG_*` bits the family takes; 0 for none. Others are
    /// `RH_ERR_BAD_FLAGS`.
    pub flags: u32,
    /// The parameters.
    pub data: rh_shape_data,
}

/// A crossing of the ray with a shape.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct rh_hit {
    /// The distance along the ray, strictly inside (`t_min`, `t_max`);
    /// always finite.
    pub t: f32,
    /// The hit point `origin + t * unit_direction` as the library computes
    /// it (one product and one sum per component, no fused multiply-add,
    /// with the direction it normalised): the point `error` speaks of.
    pub point: rh_vec3,
    /// The unit geometric normal, facing out of the solid (for a plane,
    /// along (a, b, c)) whichever side the ray came from. Unit to within
    /// 6 * 2^-24.
    pub normal: rh_vec3,
    /// A conservative bound on the distance from `point` to the exact
    /// surface: `point` moved by more than `error` along `normal` (or
    /// against it) is strictly outside (or inside), so a secondary ray
    /// started there does not hit the surface again at t = 0. Finite and
    /// >= 0.
    pub error: f32,
    /// The index of the shape hit in the array passed in: the record for
    /// `rh_intersect`, the triangle for `rh_mesh_intersect`, the face (its
    /// plane's index) for `rh_polyhedron_intersect`, 0 for the other
    /// one-shape calls. On equal t the lowest index wins.
    pub shape: u32,
    /// Whether the ray enters the solid here (crosses against the normal).
    pub entering: bool,
}

// The layout the header promises, on every target.
const _: () = {
    use core::mem::{align_of, size_of};
    assert!(size_of::<rh_vec3>() == 12 && align_of::<rh_vec3>() == 4);
    assert!(size_of::<rh_ray>() == 24 && align_of::<rh_ray>() == 4);
    assert!(size_of::<rh_sphere>() == 16 && align_of::<rh_sphere>() == 4);
    assert!(size_of::<rh_plane>() == 16 && align_of::<rh_plane>() == 4);
    assert!(size_of::<rh_triangle>() == 36 && align_of::<rh_triangle>() == 4);
    assert!(size_of::<rh_box>() == 24 && align_of::<rh_box>() == 4);
    assert!(size_of::<rh_slab>() == 20 && align_of::<rh_slab>() == 4);
    assert!(size_of::<rh_quat>() == 16 && align_of::<rh_quat>() == 4);
    assert!(size_of::<rh_oriented_box>() == 40 && align_of::<rh_oriented_box>() == 4);
    assert!(size_of::<rh_polyhedron>() == 544 && align_of::<rh_polyhedron>() == 4);
    // The slices the pointer calls borrow in place: a vertex array as
    // glam's `Vec3` (`#[repr(C)]`, three f32s), a plane array as rayhit's
    // `[f32; 4]`, an index array as `[u32; 3]` triples.
    assert!(size_of::<rh_vec3>() == size_of::<Vec3>() && align_of::<Vec3>() == 4);
    assert!(size_of::<rh_plane>() == size_of::<[f32; 4]>() && align_of::<[f32; 4]>() == 4);
    assert!(size_of::<rh_shape_data>() == 4 * RH_SHAPE_PAYLOAD_WORDS);
    assert!(size_of::<rh_shape>() == 56 && align_of::<rh_shape>() == 4);
    assert!(size_of::<rh_hit>() == 40 && align_of::<rh_hit>() == 4);
    assert!(RH_MAX_SHAPES <= u32::MAX as usize);
};

impl rh_vec3 {
    /// The vector from its components.
    pub const fn new(x: f32, y: f32, z: f32) -> rh_vec3 {
        rh_vec3 { x, y, z }
    }
}

impl From<rh_vec3> for Vec3 {
    fn from(v: rh_vec3) -> Vec3 {
        Vec3::new(v.x, v.y, v.z)
    }
}

impl From<Vec3> for rh_vec3 {
    fn from(v: Vec3) -> rh_vec3 {
        rh_vec3::new(v.x, v.y, v.z)
    }
}

impl rh_ray {
    /// The validated ray, or the status of [`Ray::new`]'s error.
    pub fn validate(&self) -> Result<Ray, rh_status> {
        Ok(Ray::new(self.origin.into(), self.direction.into())?)
    }
}

impl rh_shape {
    /// A sphere record, its payload's other words zero.
    pub fn sphere(sphere: rh_sphere) -> rh_shape {
        let mut data = rh_shape_data {
            words: [0; RH_SHAPE_PAYLOAD_WORDS],
        };
        data.sphere = sphere;
        rh_shape {
            tag: RH_SHAPE_SPHERE,
            flags: 0,
            data,
        }
    }

    /// A plane record with `flags`, its payload's other words zero.
    pub fn plane(plane: rh_plane, flags: u32) -> rh_shape {
        let mut data = rh_shape_data {
            words: [0; RH_SHAPE_PAYLOAD_WORDS],
        };
        data.plane = plane;
        rh_shape {
            tag: RH_SHAPE_PLANE,
            flags,
            data,
        }
    }

    /// A triangle record with `flags`, its payload's other words zero.
    pub fn triangle(triangle: rh_triangle, flags: u32) -> rh_shape {
        let mut data = rh_shape_data {
            words: [0; RH_SHAPE_PAYLOAD_WORDS],
        };
        data.triangle = triangle;
        rh_shape {
            tag: RH_SHAPE_TRIANGLE,
            flags,
            data,
        }
    }

    /// A box record, its payload's other words zero.
    pub fn aabb(aabb: rh_box) -> rh_shape {
        let mut data = rh_shape_data {
            words: [0; RH_SHAPE_PAYLOAD_WORDS],
        };
        data.r#box = aabb;
        rh_shape {
            tag: RH_SHAPE_BOX,
            flags: 0,
            data,
        }
    }

    /// A slab record, its payload's other words zero.
    pub fn slab(slab: rh_slab) -> rh_shape {
        let mut data = rh_shape_data {
            words: [0; RH_SHAPE_PAYLOAD_WORDS],
        };
        data.slab = slab;
        rh_shape {
            tag: RH_SHAPE_SLAB,
            flags: 0,
            data,
        }
    }

    /// An oriented box record, its payload's other words zero.
    pub fn oriented_box(oriented_box: rh_oriented_box) -> rh_shape {
        let mut data = rh_shape_data {
            words: [0; RH_SHAPE_PAYLOAD_WORDS],
        };
        data.oriented_box = oriented_box;
        rh_shape {
            tag: RH_SHAPE_ORIENTED_BOX,
            flags: 0,
            data,
        }
    }

    /// The validated shape, or why not: in this order, an unknown tag, a
    /// family not compiled in, flags the family does not take, and the
    /// family constructor's error.
    ///
    /// # Safety
    ///
    /// The member of `data` that `tag` names must be initialised (a record
    /// made by [`rh_shape::sphere`], [`rh_shape::plane`],
    /// [`rh_shape::triangle`], [`rh_shape::aabb`], [`rh_shape::slab`] or
    /// [`rh_shape::oriented_box`], or filled in by C as `rh_shape`
    /// documents).
    pub(crate) unsafe fn validate(&self) -> Result<Shape, rh_status> {
        match self.tag {
            // SAFETY: the tag names the sphere member, which the caller
            // initialised; its fields are f32, for which every initialised
            // bit pattern is valid.
            RH_SHAPE_SPHERE => unsafe { self.data.sphere }.validate(self.flags),
            // SAFETY: as above, for the plane member.
            RH_SHAPE_PLANE => unsafe { self.data.plane }.validate(self.flags),
            // SAFETY: as above, for the triangle member.
            RH_SHAPE_TRIANGLE => unsafe { self.data.triangle }.validate(self.flags),
            // SAFETY: as above, for the box member.
            RH_SHAPE_BOX => unsafe { self.data.r#box }.validate(self.flags),
            // SAFETY: as above, for the slab member.
            RH_SHAPE_SLAB => unsafe { self.data.slab }.validate(self.flags),
            // SAFETY: as above, for the oriented box member.
            RH_SHAPE_ORIENTED_BOX => unsafe { self.data.oriented_box }.validate(self.flags),
            _ => Err(RH_ERR_UNKNOWN_TAG),
        }
    }
}

/// `RH_ERR_BAD_FLAGS` unless `flags` uses only the bits in `allowed`.
#[cfg_attr(
    not(any(
        feature = "sphere",
        feature = "plane",
        feature = "triangle",
        feature = "box",
        feature = "slab",
        feature = "oriented_box"
    )),
    allow(dead_code)
)]
pub(crate) fn check_flags(flags: u32, allowed: u32) -> Result<(), rh_status> {
    if flags & !allowed == 0 {
        Ok(())
    } else {
        Err(RH_ERR_BAD_FLAGS)
    }
}

impl rh_sphere {
    /// The validated sphere (spheres take no flags), or the status of the
    /// refusal: `RH_ERR_NOT_COMPILED_IN` without the `sphere` feature.
    pub(crate) fn validate(&self, flags: u32) -> Result<Shape, rh_status> {
        #[cfg(feature = "sphere")]
        {
            check_flags(flags, 0)?;
            let sphere = rayhit::Sphere::new(self.centre.into(), self.radius)?;
            Ok(Shape::Sphere(sphere))
        }
        #[cfg(not(feature = "sphere"))]
        {
            let _ = (self, flags);
            Err(RH_ERR_NOT_COMPILED_IN)
        }
    }
}

impl rh_plane {
    /// The validated plane, one-sided if `flags` has `RH_FLAG_ONE_SIDED`, or
    /// the status of the refusal: `RH_ERR_NOT_COMPILED_IN` without the
    /// `plane` feature.
    pub(crate) fn validate(&self, flags: u32) -> Result<Shape, rh_status> {
        #[cfg(feature = "plane")]
        {
            check_flags(flags, RH_FLAG_ONE_SIDED)?;
            let plane = rayhit::Plane::new(self.a, self.b, self.c, self.d)?;
            Ok(Shape::Plane(if flags & RH_FLAG_ONE_SIDED != 0 {
                plane.one_sided()
            } else {
                plane
            }))
        }
        #[cfg(not(feature = "plane"))]
        {
            let _ = (self, flags);
            Err(RH_ERR_NOT_COMPILED_IN)
        }
    }
}

impl rh_triangle {
    /// The validated triangle, one-sided if `flags` has
    /// `RH_FLAG_ONE_SIDED`, or the status of the refusal:
    /// `RH_ERR_NOT_COMPILED_IN` without the `triangle` feature.
    pub(crate) fn validate(&self, flags: u32) -> Result<Shape, rh_status> {
        #[cfg(feature = "triangle")]
        {
            check_flags(flags, RH_FLAG_ONE_SIDED)?;
            let triangle = rayhit::Triangle::new(self.v0.into(), self.v1.into(), self.v2.into())?;
            Ok(Shape::Triangle(if flags & RH_FLAG_ONE_SIDED != 0 {
                triangle.one_sided()
            } else {
                triangle
            }))
        }
        #[cfg(not(feature = "triangle"))]
        {
            let _ = (self, flags);
            Err(RH_ERR_NOT_COMPILED_IN)
        }
    }
}

impl rh_box {
    /// The validated box (boxes take no flags), or the status of the
    /// refusal: `RH_ERR_NOT_COMPILED_IN` without the `box` feature.
    pub(crate) fn validate(&self, flags: u32) -> Result<Shape, rh_status> {
        #[cfg(feature = "box")]
        {
            check_flags(flags, 0)?;
            let aabb = rayhit::Aabb::new(self.min.into(), self.max.into())?;
            Ok(Shape::Aabb(aabb))
        }
        #[cfg(not(feature = "box"))]
        {
            let _ = (self, flags);
            Err(RH_ERR_NOT_COMPILED_IN)
        }
    }
}

impl rh_slab {
    /// The validated slab (slabs take no flags), or the status of the
    /// refusal: `RH_ERR_NOT_COMPILED_IN` without the `slab` feature.
    pub(crate) fn validate(&self, flags: u32) -> Result<Shape, rh_status> {
        #[cfg(feature = "slab")]
        {
            check_flags(flags, 0)?;
            let slab = rayhit::Slab::new(self.normal.into(), self.lo, self.hi)?;
            Ok(Shape::Slab(slab))
        }
        #[cfg(not(feature = "slab"))]
        {
            let _ = (self, flags);
            Err(RH_ERR_NOT_COMPILED_IN)
        }
    }
}

impl rh_oriented_box {
    /// The validated oriented box (oriented boxes take no flags), or the
    /// status of the refusal: `RH_ERR_NOT_COMPILED_IN` without the
    /// `oriented_box` feature.
    pub(crate) fn validate(&self, flags: u32) -> Result<Shape, rh_status> {
        #[cfg(feature = "oriented_box")]
        {
            check_flags(flags, 0)?;
            let q = self.rotation;
            let rotation = rayhit::glam::Quat::from_xyzw(q.x, q.y, q.z, q.w);
            let oriented_box = rayhit::Instance::oriented_box(
                self.centre.into(),
                self.half_extents.into(),
                rotation,
            )?;
            Ok(Shape::OrientedBox(oriented_box))
        }
        #[cfg(not(feature = "oriented_box"))]
        {
            let _ = (self, flags);
            Err(RH_ERR_NOT_COMPILED_IN)
        }
    }
}

/// A validated shape of any family compiled in.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Shape {
    /// A sphere.
    #[cfg(feature = "sphere")]
    Sphere(rayhit::Sphere),
    /// A plane, possibly one-sided.
    #[cfg(feature = "plane")]
    Plane(rayhit::Plane),
    /// A triangle, possibly one-sided.
    #[cfg(feature = "triangle")]
    Triangle(rayhit::Triangle),
    /// An axis-aligned box.
    #[cfg(feature = "box")]
    Aabb(rayhit::Aabb),
    /// A slab.
    #[cfg(feature = "slab")]
    Slab(rayhit::Slab),
    /// An oriented box.
    #[cfg(feature = "oriented_box")]
    OrientedBox(rayhit::OrientedBox),
}

impl Shape {
    /// rayhit's closest hit of this shape.
    #[cfg_attr(
        not(any(
            feature = "sphere",
            feature = "plane",
            feature = "triangle",
            feature = "box",
            feature = "slab",
            feature = "oriented_box"
        )),
        allow(unused_variables)
    )]
    pub(crate) fn closest_hit(&self, ray: &Ray, range: Interval) -> Option<Hit> {
        match *self {
            #[cfg(feature = "sphere")]
            Shape::Sphere(s) => s.closest_hit(ray, range),
            #[cfg(feature = "plane")]
            Shape::Plane(p) => p.closest_hit(ray, range),
            #[cfg(feature = "triangle")]
            Shape::Triangle(t) => t.closest_hit(ray, range),
            #[cfg(feature = "box")]
            Shape::Aabb(b) => b.closest_hit(ray, range),
            #[cfg(feature = "slab")]
            Shape::Slab(s) => s.closest_hit(ray, range),
            #[cfg(feature = "oriented_box")]
            Shape::OrientedBox(b) => b.closest_hit(ray, range),
        }
    }

    /// rayhit's any-hit test of this shape.
    #[cfg_attr(
        not(any(
            feature = "sphere",
            feature = "plane",
            feature = "triangle",
            feature = "box",
            feature = "slab",
            feature = "oriented_box"
        )),
        allow(unused_variables)
    )]
    pub(crate) fn any_hit(&self, ray: &Ray, range: Interval) -> bool {
        match *self {
            #[cfg(feature = "sphere")]
            Shape::Sphere(s) => s.any_hit(ray, range),
            #[cfg(feature = "plane")]
            Shape::Plane(p) => p.any_hit(ray, range),
            #[cfg(feature = "triangle")]
            Shape::Triangle(t) => t.any_hit(ray, range),
            #[cfg(feature = "box")]
            Shape::Aabb(b) => b.any_hit(ray, range),
            #[cfg(feature = "slab")]
            Shape::Slab(s) => s.any_hit(ray, range),
            #[cfg(feature = "oriented_box")]
            Shape::OrientedBox(b) => b.any_hit(ray, range),
        }
    }
}

impl Shape {
    /// The shape as a solid for a CSG leaf: `None` for a triangle (which
    /// encloses nothing) and a one-sided plane (whose culled face has no
    /// inside). A two-sided plane is its half-space below.
    #[cfg(feature = "csg")]
    pub(crate) fn as_solid(&self) -> Option<&dyn rayhit::Solid> {
        match *self {
            #[cfg(feature = "sphere")]
            Shape::Sphere(ref s) => Some(s),
            #[cfg(feature = "plane")]
            Shape::Plane(ref p) if !p.is_one_sided() => Some(p),
            #[cfg(feature = "plane")]
            Shape::Plane(_) => None,
            #[cfg(feature = "triangle")]
            Shape::Triangle(_) => None,
            #[cfg(feature = "box")]
            Shape::Aabb(ref b) => Some(b),
            #[cfg(feature = "slab")]
            Shape::Slab(ref s) => Some(s),
            #[cfg(feature = "oriented_box")]
            Shape::OrientedBox(ref b) => Some(b),
        }
    }
}

impl rh_hit {
    /// The record of rayhit's `hit` of `ray` on shape number `shape`.
    pub fn new(hit: Hit, ray: &Ray, shape: u32) -> rh_hit {
        rh_hit {
            t: hit.t,
            point: hit.point(ray).into(),
            normal: hit.normal.into(),
            error: hit.error,
            shape,
            entering: hit.entering,
        }
    }
}

/// The validated range (`t_min`, `t_max`): `RH_ERR_RANGE_NAN` if either is
/// NaN, `RH_ERR_RANGE_EMPTY` unless `t_min < t_max`. Infinite bounds are
/// allowed.
pub fn validate_range(t_min: f32, t_max: f32) -> Result<Interval, rh_status> {
    if t_min.is_nan() || t_max.is_nan() {
        Err(RH_ERR_RANGE_NAN)
    } else if t_min >= t_max {
        Err(RH_ERR_RANGE_EMPTY)
    } else {
        Ok(Interval::new(t_min, t_max))
    }
}
