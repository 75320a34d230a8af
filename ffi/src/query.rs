//! The functions C calls.
//!
//! Each checks its inputs in one order, the same for all of them: the
//! pointers in parameter order (NULL, then alignment), the count, the t
//! range, the ray, then each shape in index order (tag, family compiled in,
//! flags, parameters). The first refusal is the status; only `RH_OK` writes
//! the output. Every shape is validated on every call, before or while it
//! is queried, so an invalid shape anywhere fails the call whatever the ray.

use core::ffi::c_char;

use crate::record::{
    rh_box, rh_hit, rh_plane, rh_ray, rh_shape, rh_slab, rh_sphere, rh_triangle, validate_range,
    Shape, RH_MAX_SHAPES, RH_SHAPE_BOX, RH_SHAPE_PLANE, RH_SHAPE_SLAB, RH_SHAPE_SPHERE,
    RH_SHAPE_TRIANGLE,
};
use crate::status::rh_status::{self, *};
use rayhit::{Interval, Ray};

/// The input records read by value: plain data, every field an `f32`.
trait Input: Copy {}
impl Input for rh_ray {}
impl Input for rh_sphere {}
impl Input for rh_plane {}
impl Input for rh_triangle {}
impl Input for rh_box {}
impl Input for rh_slab {}

/// `RH_ERR_NULL_POINTER` or `RH_ERR_MISALIGNED` for a pointer the call
/// dereferences.
fn check_pointer<T>(p: *const T) -> Result<(), rh_status> {
    if p.is_null() {
        Err(RH_ERR_NULL_POINTER)
    } else if !p.is_aligned() {
        Err(RH_ERR_MISALIGNED)
    } else {
        Ok(())
    }
}

/// [`check_pointer`] for the shape array, which may be NULL when empty.
fn check_shapes(shapes: *const rh_shape, count: usize) -> Result<(), rh_status> {
    if shapes.is_null() && count == 0 {
        Ok(())
    } else {
        check_pointer(shapes)
    }
}

/// `RH_ERR_TOO_MANY_SHAPES` past [`RH_MAX_SHAPES`].
fn check_count(count: usize) -> Result<(), rh_status> {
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

/// The shape array as a slice.
///
/// # Safety
///
/// `shapes` has passed [`check_shapes`], `count` [`check_count`], and
/// `shapes` points to `count` records that nothing modifies while the slice
/// lives.
unsafe fn shape_slice<'a>(shapes: *const rh_shape, count: usize) -> &'a [rh_shape] {
    if count == 0 {
        return &[];
    }
    // SAFETY: non-null and aligned (checked); `count` records readable and
    // unmodified during the call (the caller's contract); `count` <= 1024,
    // so the slice spans at most 56 KiB, far below `isize::MAX`. The
    // records' tag and flags are `u32`s and their payload a union, so any
    // initialised tag and flags make a valid `rh_shape`.
    unsafe { core::slice::from_raw_parts(shapes, count) }
}

/// The range and the ray, validated in that order.
///
/// # Safety
///
/// `ray` has passed [`check_pointer`] and is valid for reads.
unsafe fn range_and_ray(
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
unsafe fn respond(outcome: Result<Option<rh_hit>, rh_status>, out_hit: *mut rh_hit) -> rh_status {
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
        check_shapes(shapes, count)?;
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
        check_shapes(shapes, count)?;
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
/// (`RH_SHAPE_SPHERE`, ...): false for an unknown tag, or for a family left
/// out by the library's cargo features, whose records and calls then answer
/// `RH_ERR_NOT_COMPILED_IN`.
#[no_mangle]
pub extern "C" fn rh_family_available(tag: u32) -> bool {
    (tag == RH_SHAPE_SPHERE && cfg!(feature = "sphere"))
        || (tag == RH_SHAPE_PLANE && cfg!(feature = "plane"))
        || (tag == RH_SHAPE_TRIANGLE && cfg!(feature = "triangle"))
        || (tag == RH_SHAPE_BOX && cfg!(feature = "box"))
        || (tag == RH_SHAPE_SLAB && cfg!(feature = "slab"))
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
