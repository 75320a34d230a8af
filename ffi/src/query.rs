//! The functions C calls.
//!
//! Each checks its inputs in one order, the same for all of them: the
//! pointers in parameter order (NULL, then alignment), the count, the t
//! range, the ray, then each shape in index order (tag, family compiled in,
//! flags, parameters). The first refusal is the status; only `RH_OK` writes
//! the output. Every shape is validated on every call, before or while it
//! is queried, so an invalid shape anywhere fails the call whatever the ray.

use core::ffi::c_char;

use crate::csg::RH_FAMILY_CSG;
#[cfg(any(feature = "polygon", feature = "triangle"))]
use crate::record::{check_flags, RH_FLAG_ONE_SIDED};
use crate::record::{
    rh_box, rh_hit, rh_oriented_box, rh_plane, rh_polyhedron, rh_ray, rh_shape, rh_slab, rh_sphere,
    rh_triangle, rh_vec3, validate_range, Shape, RH_FAMILY_POLYGON, RH_FAMILY_POLYHEDRON,
    RH_MAX_HULL_POINTS, RH_MAX_MESH_VERTICES, RH_MAX_POLYGON_VERTICES, RH_MAX_POLYHEDRON_PLANES,
    RH_MAX_SHAPES, RH_SHAPE_BOX, RH_SHAPE_ORIENTED_BOX, RH_SHAPE_PLANE, RH_SHAPE_SLAB,
    RH_SHAPE_SPHERE, RH_SHAPE_TRIANGLE,
};
use crate::status::rh_status::{self, *};
#[cfg(any(feature = "polygon", feature = "triangle", feature = "polyhedron"))]
use rayhit::glam::Vec3;
#[cfg(any(feature = "polygon", feature = "polyhedron"))]
use rayhit::Surface;
use rayhit::{Interval, Ray};

/// The input records read by value: plain data, every field an `f32`.
trait Input: Copy {}
impl Input for rh_ray {}
impl Input for rh_sphere {}
impl Input for rh_plane {}
impl Input for rh_triangle {}
impl Input for rh_box {}
impl Input for rh_slab {}
impl Input for rh_oriented_box {}

/// `RH_ERR_NULL_POINTER` or `RH_ERR_MISALIGNED` for a pointer the call
/// dereferences.
pub(crate) fn check_pointer<T>(p: *const T) -> Result<(), rh_status> {
    if p.is_null() {
        Err(RH_ERR_NULL_POINTER)
    } else if !p.is_aligned() {
        Err(RH_ERR_MISALIGNED)
    } else {
        Ok(())
    }
}

/// [`check_pointer`] for an array, which may be NULL when empty.
pub(crate) fn check_array<T>(array: *const T, count: usize) -> Result<(), rh_status> {
    if array.is_null() && count == 0 {
        Ok(())
    } else {
        check_pointer(array)
    }
}

/// `RH_ERR_TOO_MANY_SHAPES` past [`RH_MAX_SHAPES`].
pub(crate) fn check_count(count: usize) -> Result<(), rh_status> {
    if count > RH_MAX_SHAPES {
        Err(RH_ERR_TOO_MANY_SHAPES)
    } else {
        Ok(())
    }
}

/// Copies `*p` out of C's memory.
///
/// # Safety
///
/// `p` has passed [`check_pointer`] and is valid for reads of a `T`.
unsafe fn read<T: Input>(p: *const T) -> T {
    // SAFETY: non-null and aligned (checked), valid for reads (the caller's
    // contract); `T` is an input record, whose every initialised bit pattern
    // is a valid value.
    unsafe { p.read() }
}

/// A C array as a slice of `U`, a type of the same layout as `T` (the
/// array's own type, or the rayhit type it is read as: `rh_vec3` as glam's
/// `Vec3`, `rh_plane` as `[f32; 4]`, `uint32_t` triples as `[u32; 3]`).
///
/// # Safety
///
/// `array` has passed [`check_array`]; it points to `count` values of `T`
/// (`count * size_of::<T>()` a multiple of `size_of::<U>()`, the values
/// `count * size_of::<T>() / size_of::<U>()` values of `U`), readable, at
/// most 12 MiB and unmodified while the slice lives; `U` has `T`'s
/// alignment (4) and every initialised bit pattern of its size is a valid
/// `U`.
pub(crate) unsafe fn slice_of<'a, T, U>(array: *const T, count: usize) -> &'a [U] {
    let len = count * size_of::<T>() / size_of::<U>();
    if len == 0 {
        return &[];
    }
    // SAFETY: non-null and aligned for `U` (checked, and `U`'s alignment is
    // `T`'s); `len` values readable and unmodified during the call (the
    // caller's contract); at most 12 MiB (the callers' count bounds), far
    // below `isize::MAX` on every target; every bit pattern valid.
    unsafe { core::slice::from_raw_parts(array.cast::<U>(), len) }
}

/// The shape array as a slice.
///
/// # Safety
///
/// `shapes` has passed [`check_array`], `count` [`check_count`], and
/// `shapes` points to `count` records that nothing modifies while the slice
/// lives.
pub(crate) unsafe fn shape_slice<'a>(shapes: *const rh_shape, count: usize) -> &'a [rh_shape] {
    // SAFETY: forwarded; `count` <= 1024, so the slice spans at most
    // 56 KiB. The records' tag and flags are `u32`s and their payload a
    // union, so any initialised tag and flags make a valid `rh_shape`.
    unsafe { slice_of(shapes, count) }
}

/// The range and the ray, validated in that order.
///
/// # Safety
///
/// `ray` has passed [`check_pointer`] and is valid for reads.
pub(crate) unsafe fn range_and_ray(
    ray: *const rh_ray,
    t_min: f32,
    t_max: f32,
) -> Result<(Interval, Ray), rh_status> {
    let range = validate_range(t_min, t_max)?;
    // SAFETY: forwarded from this function's contract.
    let ray = unsafe { read(ray) }.validate()?;
    Ok((range, ray))
}

/// The closest hit over `shapes`: each is validated, then queried on the
/// range shrunk to the best hit so far, so an equal t later loses.
///
/// # Safety
///
/// In each record the union member its tag names is initialised.
unsafe fn closest_over(
    shapes: &[rh_shape],
    ray: &Ray,
    range: Interval,
) -> Result<Option<rh_hit>, rh_status> {
    let mut best = None;
    let mut within = range;
    for (index, record) in (0u32..).zip(shapes) {
        // SAFETY: forwarded from this function's contract.
        let shape = unsafe { record.validate() }?;
        if let Some(hit) = shape.closest_hit(ray, within) {
            within.max = hit.t;
            best = Some(rh_hit::new(hit, ray, index));
        }
    }
    Ok(best)
}

/// Whether any of `shapes` is crossed in `range`; every shape is validated
/// even after a hit is found.
///
/// # Safety
///
/// As [`closest_over`].
unsafe fn any_over(shapes: &[rh_shape], ray: &Ray, range: Interval) -> Result<bool, rh_status> {
    let mut found = false;
    for record in shapes {
        // SAFETY: forwarded from this function's contract.
        let shape = unsafe { record.validate() }?;
        found = found || shape.any_hit(ray, range);
    }
    Ok(found)
}

/// The body of every single-shape call (`rh_sphere_intersect`, ...): the
/// pointers in parameter order, the range, the ray, then the record's own
/// checks (`validate`); the answer is `rh_intersect`'s on a one-element
/// array.
///
/// # Safety
///
/// Pointers that pass [`check_pointer`] are valid: `record` and `ray` for
/// reading, `out_hit` for writing and not overlapping them.
unsafe fn intersect_one<R: Input>(
    record: *const R,
    ray: *const rh_ray,
    t_min: f32,
    t_max: f32,
    out_hit: *mut rh_hit,
    validate: impl FnOnce(&R) -> Result<Shape, rh_status>,
) -> rh_status {
    let outcome = (|| {
        check_pointer(record)?;
        check_pointer(ray)?;
        check_pointer(out_hit)?;
        // SAFETY: each pointer checked above, and valid by this function's
        // contract.
        let (range, ray, record) = unsafe {
            let (range, ray) = range_and_ray(ray, t_min, t_max)?;
            (range, ray, read(record))
        };
        let shape = validate(&record)?;
        Ok(shape
            .closest_hit(&ray, range)
            .map(|hit| rh_hit::new(hit, &ray, 0)))
    })();
    // SAFETY: `out_hit` is written only after passing `check_pointer`, and
    // is valid by this function's contract.
    unsafe { respond(outcome, out_hit) }
}

/// The status of a query's outcome, writing a hit to `out_hit`.
///
/// # Safety
///
/// `out_hit` has passed [`check_pointer`] and is valid for writes of an
/// `rh_hit`, and overlaps no input the outcome was computed from while it
/// was being read.
pub(crate) unsafe fn respond(
    outcome: Result<Option<rh_hit>, rh_status>,
    out_hit: *mut rh_hit,
) -> rh_status {
    match outcome {
        Ok(Some(hit)) => {
            // SAFETY: non-null, aligned and valid for writes (checked, and
            // the caller's contract); no reference to that memory is live.
            unsafe { out_hit.write(hit) };
            RH_OK
        }
        Ok(None) => RH_MISS,
        Err(status) => status,
    }
}

/// The closest hit of `ray` over the array `shapes[0 .. count)` within the
/// open range (`t_min`, `t_max`).
///
/// Returns `RH_OK` and writes `*out_hit` (with `out_hit->shape` the index of
/// the shape hit; on equal t the lowest index), `RH_MISS` if no shape is
/// crossed strictly inside the range, or the first error, in this order:
///
/// 1. `shapes` NULL with `count` > 0, `ray` or `out_hit` NULL:
///    `RH_ERR_NULL_POINTER`; a pointer not 4-byte aligned:
///    `RH_ERR_MISALIGNED` (checked in parameter order);
/// 2. `count` > `RH_MAX_SHAPES`: `RH_ERR_TOO_MANY_SHAPES`;
/// 3. `t_min` or `t_max` NaN: `RH_ERR_RANGE_NAN`; `t_min >= t_max`:
///    `RH_ERR_RANGE_EMPTY` (infinite bounds are fine: (0, INFINITY) is the
///    usual range);
/// 4. the ray: `RH_ERR_RAY_*`;
/// 5. each shape in index order: `RH_ERR_UNKNOWN_TAG`,
///    `RH_ERR_NOT_COMPILED_IN`, `RH_ERR_BAD_FLAGS`, then the family's
///    `RH_ERR_SPHERE_*`, `RH_ERR_PLANE_*`, `RH_ERR_TRIANGLE_*`,
///    `RH_ERR_BOX_*` or `RH_ERR_SLAB_*`.
///
/// Every shape is validated on every call, so an invalid one fails the call
/// whatever the ray; `rh_shape_check` finds which. `count` = 0 is a miss.
/// The result is bit-for-bit rayhit's `closest_hit` on the same shape, ray
/// and range, on every target. Time: at most `count` constant-time shape
/// queries. Reentrant: no global state, nothing allocated.
///
/// # Safety
///
/// Pointers that pass the checks above must be valid: `shapes` for reading
/// `count` records (in each, the member of `data` its tag names
/// initialised), `ray` for reading an `rh_ray`, `out_hit` for writing an
/// `rh_hit`; none may be modified during the call, and `out_hit` must not
/// overlap the inputs.
#[no_mangle]
pub unsafe extern "C" fn rh_intersect(
    shapes: *const rh_shape,
    count: usize,
    ray: *const rh_ray,
    t_min: f32,
    t_max: f32,
    out_hit: *mut rh_hit,
) -> rh_status {
    let outcome = (|| {
        check_array(shapes, count)?;
        check_pointer(ray)?;
        check_pointer(out_hit)?;
        check_count(count)?;
        // SAFETY: each pointer checked above, and valid by this function's
        // contract; the slice lives only inside this closure, before
        // `out_hit` is written.
        unsafe {
            let (range, ray) = range_and_ray(ray, t_min, t_max)?;
            closest_over(shape_slice(shapes, count), &ray, range)
        }
    })();
    // SAFETY: `out_hit` is written only after passing `check_pointer`
    // (any other outcome is an error and writes nothing), and is valid by
    // this function's contract.
    unsafe { respond(outcome, out_hit) }
}

/// Whether `ray` crosses any of `shapes[0 .. count)` strictly inside
/// (`t_min`, `t_max`): a shadow or occlusion test.
///
/// Returns `RH_OK` if it does, `RH_MISS` if not, or the first error, checked
/// as `rh_intersect` checks them (without `out_hit`). The answer is
/// rayhit's `any_hit`, which may skip the work of the normal and the error
/// bound; every shape is still validated.
///
/// # Safety
///
/// As `rh_intersect`, for `shapes` and `ray`.
#[no_mangle]
pub unsafe extern "C" fn rh_any_hit(
    shapes: *const rh_shape,
    count: usize,
    ray: *const rh_ray,
    t_min: f32,
    t_max: f32,
) -> rh_status {
    let outcome = (|| {
        check_array(shapes, count)?;
        check_pointer(ray)?;
        check_count(count)?;
        // SAFETY: each pointer checked above, and valid by this function's
        // contract.
        unsafe {
            let (range, ray) = range_and_ray(ray, t_min, t_max)?;
            any_over(shape_slice(shapes, count), &ray, range)
        }
    })();
    match outcome {
        Ok(true) => RH_OK,
        Ok(false) => RH_MISS,
        Err(status) => status,
    }
}

/// The closest hit of `ray` on one sphere within (`t_min`, `t_max`).
///
/// Returns `RH_OK` and writes `*out_hit` (`out_hit->shape` = 0), `RH_MISS`,
/// or the first error, checked as `rh_intersect` checks them: the pointers
/// in parameter order, the range, the ray, then `RH_ERR_NOT_COMPILED_IN`
/// (a library built without spheres) and the `RH_ERR_SPHERE_*` errors.
/// The same answer as `rh_intersect` on a one-element array.
///
/// # Safety
///
/// Pointers that pass the checks must be valid: `sphere` and `ray` for
/// reading, `out_hit` for writing and not overlapping them.
#[no_mangle]
pub unsafe extern "C" fn rh_sphere_intersect(
    sphere: *const rh_sphere,
    ray: *const rh_ray,
    t_min: f32,
    t_max: f32,
    out_hit: *mut rh_hit,
) -> rh_status {
    // SAFETY: forwarded from this function's contract.
    unsafe { intersect_one(sphere, ray, t_min, t_max, out_hit, |s| s.validate(0)) }
}

/// The closest hit of `ray` on one plane within (`t_min`, `t_max`);
/// `flags` is 0 or `RH_FLAG_ONE_SIDED` (back faces culled).
///
/// Returns `RH_OK` and writes `*out_hit` (`out_hit->shape` = 0), `RH_MISS`,
/// or the first error, checked as `rh_intersect` checks them: the pointers
/// in parameter order, the range, the ray, then `RH_ERR_NOT_COMPILED_IN`
/// (a library built without planes), `RH_ERR_BAD_FLAGS` and the
/// `RH_ERR_PLANE_*` errors. The same answer as `rh_intersect` on a
/// one-element array.
///
/// # Safety
///
/// Pointers that pass the checks must be valid: `plane` and `ray` for
/// reading, `out_hit` for writing and not overlapping them.
#[no_mangle]
pub unsafe extern "C" fn rh_plane_intersect(
    plane: *const rh_plane,
    flags: u32,
    ray: *const rh_ray,
    t_min: f32,
    t_max: f32,
    out_hit: *mut rh_hit,
) -> rh_status {
    // SAFETY: forwarded from this function's contract.
    unsafe { intersect_one(plane, ray, t_min, t_max, out_hit, |p| p.validate(flags)) }
}

/// The closest hit of `ray` on one triangle within (`t_min`, `t_max`);
/// `flags` is 0 or `RH_FLAG_ONE_SIDED` (back faces culled: only crossings
/// against the winding's normal count).
///
/// Returns `RH_OK` and writes `*out_hit` (`out_hit->shape` = 0), `RH_MISS`,
/// or the first error, checked as `rh_intersect` checks them: the pointers
/// in parameter order, the range, the ray, then `RH_ERR_NOT_COMPILED_IN`
/// (a library built without triangles), `RH_ERR_BAD_FLAGS` and the
/// `RH_ERR_TRIANGLE_*` errors. The same answer as `rh_intersect` on a
/// one-element array. `out_hit->error` bounds the distance of the point
/// from the triangle's plane.
///
/// # Safety
///
/// Pointers that pass the checks must be valid: `triangle` and `ray` for
/// reading, `out_hit` for writing and not overlapping them.
#[no_mangle]
pub unsafe extern "C" fn rh_triangle_intersect(
    triangle: *const rh_triangle,
    flags: u32,
    ray: *const rh_ray,
    t_min: f32,
    t_max: f32,
    out_hit: *mut rh_hit,
) -> rh_status {
    // SAFETY: forwarded from this function's contract.
    unsafe { intersect_one(triangle, ray, t_min, t_max, out_hit, |t| t.validate(flags)) }
}

/// The closest hit of `ray` on one axis-aligned box within (`t_min`,
/// `t_max`): the face it enters by, or (from inside) the face it leaves by.
///
/// Returns `RH_OK` and writes `*out_hit` (`out_hit->shape` = 0), `RH_MISS`,
/// or the first error, checked as `rh_intersect` checks them: the pointers
/// in parameter order, the range, the ray, then `RH_ERR_NOT_COMPILED_IN`
/// (a library built without boxes) and the `RH_ERR_BOX_*` errors. The same
/// answer as `rh_intersect` on a one-element array.
///
/// # Safety
///
/// Pointers that pass the checks must be valid: `box` and `ray` for
/// reading, `out_hit` for writing and not overlapping them.
#[no_mangle]
pub unsafe extern "C" fn rh_box_intersect(
    r#box: *const rh_box,
    ray: *const rh_ray,
    t_min: f32,
    t_max: f32,
    out_hit: *mut rh_hit,
) -> rh_status {
    // SAFETY: forwarded from this function's contract.
    unsafe { intersect_one(r#box, ray, t_min, t_max, out_hit, |b| b.validate(0)) }
}

/// The closest hit of `ray` on one slab within (`t_min`, `t_max`): the
/// face it enters by, or (from inside) the face it leaves by.
///
/// Returns `RH_OK` and writes `*out_hit` (`out_hit->shape` = 0), `RH_MISS`,
/// or the first error, checked as `rh_intersect` checks them: the pointers
/// in parameter order, the range, the ray, then `RH_ERR_NOT_COMPILED_IN`
/// (a library built without slabs) and the `RH_ERR_SLAB_*` errors in the
/// order `rh_slab` documents. The same answer as `rh_intersect` on a
/// one-element array.
///
/// # Safety
///
/// Pointers that pass the checks must be valid: `slab` and `ray` for
/// reading, `out_hit` for writing and not overlapping them.
#[no_mangle]
pub unsafe extern "C" fn rh_slab_intersect(
    slab: *const rh_slab,
    ray: *const rh_ray,
    t_min: f32,
    t_max: f32,
    out_hit: *mut rh_hit,
) -> rh_status {
    // SAFETY: forwarded from this function's contract.
    unsafe { intersect_one(slab, ray, t_min, t_max, out_hit, |s| s.validate(0)) }
}

/// The closest hit of `ray` on one oriented box within (`t_min`, `t_max`):
/// the face it enters by, or (from inside) the face it leaves by.
///
/// Returns `RH_OK` and writes `*out_hit` (`out_hit->shape` = 0), `RH_MISS`,
/// or the first error, checked as `rh_intersect` checks them: the pointers
/// in parameter order, the range, the ray, then `RH_ERR_NOT_COMPILED_IN`
/// (a library built without oriented boxes) and the
/// `RH_ERR_ORIENTED_BOX_*` errors in the order `rh_oriented_box`
/// documents. The same answer as `rh_intersect` on a one-element array.
///
/// # Safety
///
/// Pointers that pass the checks must be valid: `oriented_box` and `ray`
/// for reading, `out_hit` for writing and not overlapping them.
#[no_mangle]
pub unsafe extern "C" fn rh_oriented_box_intersect(
    oriented_box: *const rh_oriented_box,
    ray: *const rh_ray,
    t_min: f32,
    t_max: f32,
    out_hit: *mut rh_hit,
) -> rh_status {
    // SAFETY: forwarded from this function's contract.
    unsafe { intersect_one(oriented_box, ray, t_min, t_max, out_hit, |b| b.validate(0)) }
}

/// `too_many` past `max`.
pub(crate) fn check_at_most(
    count: usize,
    max: usize,
    too_many: rh_status,
) -> Result<(), rh_status> {
    if count > max {
        Err(too_many)
    } else {
        Ok(())
    }
}

/// The closest hit of `ray` on the planar polygon `vertices[0 .. count)`
/// within (`t_min`, `t_max`); `flags` is 0 or `RH_FLAG_ONE_SIDED` (back
/// faces culled: only crossings against the winding's normal count).
///
/// The polygon may be convex or concave; its front face is the one its
/// vertices wind counter-clockwise around (Newell's normal), and the hit's
/// normal is that unit normal whichever side the ray came from. The test
/// is watertight: polygons that share an edge or a vertex (a mesh of
/// quads) answer a ray through it exactly once between them.
///
/// Returns `RH_OK` and writes `*out_hit` (`out_hit->shape` = 0), `RH_MISS`,
/// or the first error, in this order: each pointer in parameter order,
/// NULL (`RH_ERR_NULL_POINTER`; `vertices` may be NULL when `count` is 0)
/// then misaligned (`RH_ERR_MISALIGNED`); `count` above
/// `RH_MAX_POLYGON_VERTICES` (`RH_ERR_POLYGON_TOO_MANY_VERTICES`); the
/// range; the ray; `RH_ERR_NOT_COMPILED_IN` (a library built without
/// polygons); `RH_ERR_BAD_FLAGS`; then the `RH_ERR_POLYGON_*` errors in
/// rayhit's order (too few vertices; any vertex not finite; any vertex too
/// far; a repeated vertex; too small; degenerate; not planar).
///
/// The polygon is validated on every call, in one pass over its vertices
/// (Newell's normal and the planarity check), and the query is another:
/// time O(count), no copy of the vertices. The result is bit-for-bit
/// rayhit's `Polygon` on the same vertices.
///
/// # Safety
///
/// Pointers that pass the checks must be valid: `vertices` for reading
/// `count` vectors, `ray` for reading, `out_hit` for writing and not
/// overlapping them; none modified during the call.
#[no_mangle]
pub unsafe extern "C" fn rh_polygon_intersect(
    vertices: *const rh_vec3,
    count: usize,
    flags: u32,
    ray: *const rh_ray,
    t_min: f32,
    t_max: f32,
    out_hit: *mut rh_hit,
) -> rh_status {
    let outcome = (|| {
        check_array(vertices, count)?;
        check_pointer(ray)?;
        check_pointer(out_hit)?;
        check_at_most(
            count,
            RH_MAX_POLYGON_VERTICES,
            RH_ERR_POLYGON_TOO_MANY_VERTICES,
        )?;
        // SAFETY: each pointer checked above, and valid by this function's
        // contract.
        let (range, ray) = unsafe { range_and_ray(ray, t_min, t_max)? };
        #[cfg(feature = "polygon")]
        {
            check_flags(flags, RH_FLAG_ONE_SIDED)?;
            // SAFETY: checked above; `count` vectors readable (the
            // contract), at most 768 KiB; `Vec3` is `rh_vec3`'s layout
            // (asserted in record.rs), three f32s.
            let vertices: &[Vec3] = unsafe { slice_of(vertices, count) };
            let polygon = rayhit::Polygon::new(vertices)?;
            let polygon = if flags & RH_FLAG_ONE_SIDED != 0 {
                polygon.one_sided()
            } else {
                polygon
            };
            Ok(polygon
                .closest_hit(&ray, range)
                .map(|hit| rh_hit::new(hit, &ray, 0)))
        }
        #[cfg(not(feature = "polygon"))]
        {
            let _ = (flags, range, ray);
            Err(RH_ERR_NOT_COMPILED_IN)
        }
    })();
    // SAFETY: `out_hit` is written only after passing `check_pointer`, and
    // is valid by this function's contract.
    unsafe { respond(outcome, out_hit) }
}

/// The closest hit of `ray` on the triangle mesh within (`t_min`,
/// `t_max`): triangle i has the vertices `vertices[indices[3i]]`,
/// `vertices[indices[3i + 1]]`, `vertices[indices[3i + 2]]`, for i below
/// `triangle_count`; `flags` is 0 or `RH_FLAG_ONE_SIDED`.
///
/// Returns `RH_OK` and writes `*out_hit` (`out_hit->shape` = the triangle's
/// i; on equal t the lowest), `RH_MISS`, or the first error, in this
/// order: the pointers in parameter order (`vertices` and `indices` may be
/// NULL only when their count is 0); `vertex_count` above
/// `RH_MAX_MESH_VERTICES` (`RH_ERR_MESH_TOO_MANY_VERTICES`);
/// `triangle_count` above `RH_MAX_SHAPES` (`RH_ERR_TOO_MANY_SHAPES`); the
/// range; the ray; `RH_ERR_NOT_COMPILED_IN` (a library built without
/// triangles); `RH_ERR_BAD_FLAGS`; then each triangle in order:
/// `RH_ERR_MESH_INDEX_OUT_OF_RANGE`, then its vertices' `RH_ERR_TRIANGLE_*`
/// error as `rh_triangle` documents. `triangle_count` = 0 is a miss.
///
/// Watertight: a ray through an edge or vertex that triangles share hits
/// exactly one of them. The mesh is validated on every call (one pass over
/// the triangles) and the ray prepared once for all of them: time
/// O(triangle_count), about the cost of the same triangles as records
/// passed to `rh_intersect`. The result is bit-for-bit rayhit's
/// `TriangleMesh`.
///
/// # Safety
///
/// Pointers that pass the checks must be valid: `vertices` for reading
/// `vertex_count` vectors, `indices` for reading `3 * triangle_count`
/// `uint32_t`s, `ray` for reading, `out_hit` for writing and not
/// overlapping them; none modified during the call.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn rh_mesh_intersect(
    vertices: *const rh_vec3,
    vertex_count: usize,
    indices: *const u32,
    triangle_count: usize,
    flags: u32,
    ray: *const rh_ray,
    t_min: f32,
    t_max: f32,
    out_hit: *mut rh_hit,
) -> rh_status {
    let outcome = (|| {
        check_array(vertices, vertex_count)?;
        check_array(indices, triangle_count)?;
        check_pointer(ray)?;
        check_pointer(out_hit)?;
        check_at_most(
            vertex_count,
            RH_MAX_MESH_VERTICES,
            RH_ERR_MESH_TOO_MANY_VERTICES,
        )?;
        check_count(triangle_count)?;
        // SAFETY: each pointer checked above, and valid by this function's
        // contract.
        let (range, ray) = unsafe { range_and_ray(ray, t_min, t_max)? };
        #[cfg(feature = "triangle")]
        {
            check_flags(flags, RH_FLAG_ONE_SIDED)?;
            // SAFETY: checked above; readable (the contract); at most
            // 12 MiB of vertices and 12 KiB of indices; `Vec3` is
            // `rh_vec3`'s layout and `[u32; 3]` three `uint32_t`s.
            let (vertices, indices): (&[Vec3], &[[u32; 3]]) = unsafe {
                (
                    slice_of(vertices, vertex_count),
                    slice_of(indices, 3 * triangle_count),
                )
            };
            let mesh = rayhit::TriangleMesh::new(vertices, indices)?;
            let mesh = if flags & RH_FLAG_ONE_SIDED != 0 {
                mesh.one_sided()
            } else {
                mesh
            };
            Ok(mesh.closest_hit(&ray, range).map(|hit| {
                // At most `RH_MAX_SHAPES` triangles, so the index fits.
                let triangle = u32::try_from(hit.triangle).unwrap_or(u32::MAX);
                rh_hit::new(hit.hit.hit, &ray, triangle)
            }))
        }
        #[cfg(not(feature = "triangle"))]
        {
            let _ = (vertices, indices, flags, range, ray);
            Err(RH_ERR_NOT_COMPILED_IN)
        }
    })();
    // SAFETY: `out_hit` is written only after passing `check_pointer`, and
    // is valid by this function's contract.
    unsafe { respond(outcome, out_hit) }
}

/// The seal of a polyhedron record: FNV-1a over a version word, the count,
/// the used planes' bits and the bounds' bits. It guards against records
/// that were not built, or were changed since (zero-filled, overwritten,
/// half-copied), not against forgery: what it protects is that a query's
/// rebuild may trust the stored bounds.
fn seal(record: &rh_polyhedron) -> u32 {
    const VERSION: u32 = 0x7268_5031; // "rhP1"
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

/// The record of a built polyhedron, sealed.
#[cfg(feature = "polyhedron")]
fn polyhedron_record(p: &Polyhedron) -> rh_polyhedron {
    let mut record = rh_polyhedron {
        count: 0,
        seal: 0,
        planes: [rh_plane::default(); RH_MAX_POLYHEDRON_PLANES],
        bounds: rh_box::default(),
    };
    for (i, slot) in record.planes.iter_mut().enumerate().take(p.len()) {
        let [a, b, c, d] = p.plane(i).unwrap_or_default();
        *slot = rh_plane { a, b, c, d };
    }
    // At most `RH_MAX_POLYHEDRON_PLANES` faces, so the count fits.
    record.count = p.len() as u32;
    let bounds = p.bounds();
    record.bounds = rh_box {
        min: bounds.min.into(),
        max: bounds.max.into(),
    };
    record.seal = seal(&record);
    record
}

/// rayhit's polyhedron of the C API's capacity.
#[cfg(feature = "polyhedron")]
type Polyhedron = rayhit::ConvexPolyhedron<RH_MAX_POLYHEDRON_PLANES>;

/// The body of both build calls: the pointers in parameter order, the
/// count, then the library's family and `build`'s errors; only `RH_OK`
/// writes `*out`.
///
/// # Safety
///
/// Pointers that pass [`check_array`] and [`check_pointer`] are valid:
/// `input` for reading `count` values, `out` for writing an
/// `rh_polyhedron` and not overlapping `input`.
unsafe fn build_polyhedron<T>(
    input: *const T,
    count: usize,
    max: usize,
    too_many: rh_status,
    out: *mut rh_polyhedron,
    build: impl FnOnce(*const T, usize) -> Result<rh_polyhedron, rh_status>,
) -> rh_status {
    let outcome = (|| {
        check_array(input, count)?;
        check_pointer(out)?;
        check_at_most(count, max, too_many)?;
        build(input, count)
    })();
    match outcome {
        Ok(record) => {
            // SAFETY: non-null, aligned and valid for writes (checked, and
            // the caller's contract); no reference to that memory is live.
            unsafe { out.write(record) };
            RH_OK
        }
        Err(status) => status,
    }
}

/// Builds the convex polyhedron of the half-spaces
/// `planes[i].a * x + planes[i].b * y + planes[i].c * z + planes[i].d <= 0`
/// for i below `count`, into `*out`, for `rh_polyhedron_intersect`.
///
/// Returns `RH_OK` and writes `*out`, or the first error (writing
/// nothing): each pointer in parameter order, NULL (`planes` may be NULL
/// when `count` is 0) then misaligned; `count` above `RH_MAX_POLYHEDRON_PLANES`
/// (`RH_ERR_POLYHEDRON_TOO_MANY_PLANES`); `RH_ERR_NOT_COMPILED_IN` (a
/// library built without polyhedra); each plane in order not finite, with
/// a zero or skewed normal, or too far; fewer than four planes or an
/// unbounded intersection (`RH_ERR_POLYHEDRON_UNBOUNDED`); an empty one
/// (`RH_ERR_POLYHEDRON_EMPTY`). Redundant planes are kept.
///
/// Time: O(count^4), about 4·10^5 dot products at 32 planes; once, where
/// the scene is made. The record it writes is rayhit's
/// `ConvexPolyhedron::from_planes` of these planes, which every query
/// rebuilds bit for bit in O(count).
///
/// # Safety
///
/// Pointers that pass the checks must be valid: `planes` for reading
/// `count` planes, `out` for writing an `rh_polyhedron` and not
/// overlapping `planes`.
#[no_mangle]
pub unsafe extern "C" fn rh_polyhedron_build(
    planes: *const rh_plane,
    count: usize,
    out: *mut rh_polyhedron,
) -> rh_status {
    let build = |p: *const rh_plane, n: usize| {
        #[cfg(feature = "polyhedron")]
        {
            // SAFETY: checked by `build_polyhedron`, readable by the
            // contract; `[f32; 4]` is `rh_plane`'s layout (asserted in
            // record.rs); at most 512 bytes.
            let planes: &[[f32; 4]] = unsafe { slice_of(p, n) };
            Ok(polyhedron_record(&Polyhedron::from_planes(planes)?))
        }
        #[cfg(not(feature = "polyhedron"))]
        {
            let _ = (p, n);
            Err(RH_ERR_NOT_COMPILED_IN)
        }
    };
    let (max, too_many) = (RH_MAX_POLYHEDRON_PLANES, RH_ERR_POLYHEDRON_TOO_MANY_PLANES);
    // SAFETY: forwarded from this function's contract.
    unsafe { build_polyhedron(planes, count, max, too_many, out, build) }
}

/// Builds the convex hull of `points[0 .. count)` into `*out`, for
/// `rh_polyhedron_intersect`: the intersection of the hull's face planes
/// (coplanar faces merged, points inside the hull allowed).
///
/// Returns `RH_OK` and writes `*out`, or the first error (writing
/// nothing): the pointers as `rh_polyhedron_build` checks them; `count`
/// above `RH_MAX_HULL_POINTS` (`RH_ERR_POLYHEDRON_TOO_MANY_POINTS`);
/// `RH_ERR_NOT_COMPILED_IN`; fewer than four points; each point in order
/// not finite, too far or repeating an earlier one; all points on a plane
/// (`RH_ERR_POLYHEDRON_COPLANAR`); more than `RH_MAX_POLYHEDRON_PLANES`
/// hull faces; then `rh_polyhedron_build`'s errors on those planes.
///
/// Time: O(count^4), about 4·10^6 dot products at 64 points; once. The
/// record is rayhit's `ConvexPolyhedron::from_points`.
///
/// # Safety
///
/// As `rh_polyhedron_build`, with `points` valid for reading `count`
/// vectors.
#[no_mangle]
pub unsafe extern "C" fn rh_polyhedron_from_points(
    points: *const rh_vec3,
    count: usize,
    out: *mut rh_polyhedron,
) -> rh_status {
    let build = |p: *const rh_vec3, n: usize| {
        #[cfg(feature = "polyhedron")]
        {
            // SAFETY: checked by `build_polyhedron`, readable by the
            // contract; `Vec3` is `rh_vec3`'s layout; at most 768 bytes.
            let points: &[Vec3] = unsafe { slice_of(p, n) };
            Ok(polyhedron_record(&Polyhedron::from_points(points)?))
        }
        #[cfg(not(feature = "polyhedron"))]
        {
            let _ = (p, n);
            Err(RH_ERR_NOT_COMPILED_IN)
        }
    };
    let (max, too_many) = (RH_MAX_HULL_POINTS, RH_ERR_POLYHEDRON_TOO_MANY_POINTS);
    // SAFETY: forwarded from this function's contract.
    unsafe { build_polyhedron(points, count, max, too_many, out, build) }
}

/// The closest hit of `ray` on a built convex polyhedron within (`t_min`,
/// `t_max`): the face it enters by, or (from inside) the face it leaves by.
///
/// Returns `RH_OK` and writes `*out_hit` (`out_hit->shape` = the face, an
/// index into `polyhedron->planes`), `RH_MISS`, or the first error: the
/// pointers in parameter order, the range, the ray,
/// `RH_ERR_NOT_COMPILED_IN`, then `RH_ERR_POLYHEDRON_NOT_BUILT` for a
/// record whose count is out of range or whose seal does not match.
///
/// Rays through edges and vertices are never lost, and the face is decided
/// exactly where rounding could not tell. Time: O(count), the seal, the
/// planes' rebuild and the query, each one pass over the faces; 4,616
/// bytes of stack on the Cortex-M4F. The result is bit-for-bit rayhit's
/// `ConvexPolyhedron::closest_face_hit` on the polyhedron built.
///
/// # Safety
///
/// Pointers that pass the checks must be valid: `polyhedron` and `ray` for
/// reading, `out_hit` for writing and not overlapping them; none modified
/// during the call.
#[no_mangle]
pub unsafe extern "C" fn rh_polyhedron_intersect(
    polyhedron: *const rh_polyhedron,
    ray: *const rh_ray,
    t_min: f32,
    t_max: f32,
    out_hit: *mut rh_hit,
) -> rh_status {
    let outcome = (|| {
        check_pointer(polyhedron)?;
        check_pointer(ray)?;
        check_pointer(out_hit)?;
        // SAFETY: each pointer checked above, and valid by this function's
        // contract; `rh_polyhedron` holds only `u32`s and `f32`s, so any
        // initialised bits are a valid record.
        let (range, ray, record) = unsafe {
            let (range, ray) = range_and_ray(ray, t_min, t_max)?;
            (range, ray, &*polyhedron)
        };
        #[cfg(feature = "polyhedron")]
        {
            let count = record.count as usize;
            if !(4..=RH_MAX_POLYHEDRON_PLANES).contains(&count) || seal(record) != record.seal {
                return Err(RH_ERR_POLYHEDRON_NOT_BUILT);
            }
            // SAFETY: the record's own array, `count` of its 32 planes
            // (checked above), read in place as `[f32; 4]`, `rh_plane`'s
            // layout (asserted in record.rs): no copy on the query's stack.
            let planes: &[[f32; 4]] = unsafe { slice_of(record.planes.as_ptr(), count) };
            let bounds = rayhit::Bounds {
                min: record.bounds.min.into(),
                max: record.bounds.max.into(),
            };
            let p = Polyhedron::from_planes_and_bounds(planes, bounds)?;
            Ok(p.closest_face_hit(&ray, range).map(|h| {
                // At most `RH_MAX_POLYHEDRON_PLANES` faces.
                rh_hit::new(h.hit, &ray, h.face as u32)
            }))
        }
        #[cfg(not(feature = "polyhedron"))]
        {
            let _ = (range, ray, record, seal);
            Err(RH_ERR_NOT_COMPILED_IN)
        }
    })();
    // SAFETY: `out_hit` is written only after passing `check_pointer`, and
    // is valid by this function's contract.
    unsafe { respond(outcome, out_hit) }
}

/// Validates one shape record as every query does: `RH_OK` if it is valid,
/// else `RH_ERR_NULL_POINTER`, `RH_ERR_MISALIGNED`, `RH_ERR_UNKNOWN_TAG`,
/// `RH_ERR_NOT_COMPILED_IN`, `RH_ERR_BAD_FLAGS` or the family's error, in
/// that order. For finding which record of an array a query refused, or for
/// checking records once when they are made.
///
/// # Safety
///
/// A `shape` that passes the pointer checks must be valid for reading an
/// `rh_shape` whose member named by its tag is initialised.
#[no_mangle]
pub unsafe extern "C" fn rh_shape_check(shape: *const rh_shape) -> rh_status {
    if let Err(status) = check_pointer(shape) {
        return status;
    }
    // SAFETY: checked above; valid and initialised by this function's
    // contract.
    match unsafe { shape_slice(shape, 1)[0].validate() } {
        Ok(_) => RH_OK,
        Err(status) => status,
    }
}

/// Whether this build of the library holds the family of shapes `tag`
/// (`RH_SHAPE_SPHERE`, ..., `RH_FAMILY_POLYGON`, `RH_FAMILY_POLYHEDRON`,
/// `RH_FAMILY_CSG`;
/// meshes are `RH_SHAPE_TRIANGLE`'s): false for an unknown tag, or for a family left
/// out by the library's cargo features, whose records and calls then answer
/// `RH_ERR_NOT_COMPILED_IN`.
#[no_mangle]
pub extern "C" fn rh_family_available(tag: u32) -> bool {
    (tag == RH_SHAPE_SPHERE && cfg!(feature = "sphere"))
        || (tag == RH_SHAPE_PLANE && cfg!(feature = "plane"))
        || (tag == RH_SHAPE_TRIANGLE && cfg!(feature = "triangle"))
        || (tag == RH_SHAPE_BOX && cfg!(feature = "box"))
        || (tag == RH_SHAPE_SLAB && cfg!(feature = "slab"))
        || (tag == RH_SHAPE_ORIENTED_BOX && cfg!(feature = "oriented_box"))
        || (tag == RH_FAMILY_POLYGON && cfg!(feature = "polygon"))
        || (tag == RH_FAMILY_POLYHEDRON && cfg!(feature = "polyhedron"))
        || (tag == RH_FAMILY_CSG && cfg!(feature = "csg"))
}

/// The name of the status whose value is `status`, as the header spells it
/// (`"RH_OK"`, `"RH_ERR_RANGE_NAN"`, ...), or `"RH_UNKNOWN_STATUS"` for a
/// value that is none. Never NULL; a static NUL-terminated string.
#[no_mangle]
pub extern "C" fn rh_status_name(status: u32) -> *const c_char {
    match rh_status::from_code(status) {
        Some(known) => known.name().as_ptr(),
        None => c"RH_UNKNOWN_STATUS".as_ptr(),
    }
}
