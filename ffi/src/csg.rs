//! CSG programs from C: a postfix list of steps over an array of shape
//! records, validated on every call and answered by rayhit's single-hit
//! evaluator (`Csg::closest_leaf_hit`), which cannot run out of room.
//!
//! A program is the array `steps[0 .. step_count)` read in postfix order:
//! a leaf step pushes the solid of the record `shapes[leaf]`, an operator
//! pops two results and pushes their union, intersection or difference
//! (the first popped is the right operand). `box ball −` is
//! `{LEAF 0} {LEAF 1} {DIFFERENCE}` over `shapes = {box, ball}`.

use crate::query::{check_array, check_count, check_pointer, range_and_ray, respond};
#[cfg(feature = "csg")]
use crate::query::{shape_slice, slice_of};
#[cfg(feature = "csg")]
use crate::record::Shape;
use crate::record::{rh_hit, rh_ray, rh_shape};
use crate::status::rh_status::{self, *};

/// The family of CSG programs, for `rh_family_available`. A program is not
/// a record: `rh_csg_intersect` takes its steps and its shapes by pointer,
/// and an `rh_shape` with this tag is `RH_ERR_UNKNOWN_TAG`.
pub const RH_FAMILY_CSG: u32 = 9;

/// The most steps of one CSG program: 16 (up to 8 leaves and their 7
/// operators, with one step to spare for a program whose leaf count is
/// refused first).
pub const RH_MAX_CSG_STEPS: usize = 16;

/// The most leaf steps of one CSG program: 8. The bound is the call's stack:
/// it holds every leaf's validated solid (up to 152 bytes, an oriented box),
/// the program with its subtree bounds, and the single-hit evaluator's
/// recursion, one frame per level of the tree. Measured on the Cortex-M4F
/// (the C firmware's stack paint): `rh_csg_intersect` takes 6,128 bytes
/// at capacity with the tree 8 levels deep, 5,232 with it balanced, 4,260
/// for two leaves; `rh_csg_check` 3,608. (At 16 leaves it took 10,664.)
pub const RH_MAX_CSG_LEAVES: usize = 8;

/// Step `op`: push the solid of `shapes[leaf]`. Tag 0 is no step, so a
/// zero-filled step is refused (`RH_ERR_CSG_UNKNOWN_STEP`).
pub const RH_CSG_LEAF: u32 = 1;

/// Step `op`: pop b, then a, and push a ∪ b (inside either).
pub const RH_CSG_UNION: u32 = 2;

/// Step `op`: pop b, then a, and push a ∩ b (inside both).
pub const RH_CSG_INTERSECTION: u32 = 3;

/// Step `op`: pop b, then a, and push a − b (inside a, outside b; where
/// b's surface bounds the result, a hit's normal is b's turned inward,
/// which is the result's outward normal).
pub const RH_CSG_DIFFERENCE: u32 = 4;

/// One step of a CSG program: an operator (`leaf` must then be 0), or a
/// leaf naming a shape record by its index in the call's `shapes` array.
///
/// A leaf's record must bound a solid: a sphere, a box, a slab, an
/// oriented box, or a plane (its half-space `a*x + b*y + c*z + d <= 0`)
/// without `RH_FLAG_ONE_SIDED`. Records may be named by several leaves.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct rh_csg_step {
    /// `RH_CSG_LEAF`, `RH_CSG_UNION`, `RH_CSG_INTERSECTION` or
    /// `RH_CSG_DIFFERENCE`.
    pub op: u32,
    /// For `RH_CSG_LEAF`, the index of its record in `shapes`; else 0.
    pub leaf: u32,
}

impl rh_csg_step {
    /// The leaf step naming `shapes[index]`.
    pub const fn leaf(index: u32) -> rh_csg_step {
        rh_csg_step {
            op: RH_CSG_LEAF,
            leaf: index,
        }
    }

    /// An operator step: `op` is `RH_CSG_UNION`, `RH_CSG_INTERSECTION` or
    /// `RH_CSG_DIFFERENCE`.
    pub const fn operator(op: u32) -> rh_csg_step {
        rh_csg_step { op, leaf: 0 }
    }
}

/// The program type behind the C calls: a stack of span lists as deep as
/// the longest program, so that rayhit's `TooDeep` cannot arise (the
/// single-hit evaluator the calls use holds no span lists anyway).
#[cfg(feature = "csg")]
type Program<'a> = rayhit::Csg<'a, RH_MAX_CSG_STEPS, RH_MAX_CSG_STEPS>;

/// `RH_ERR_CSG_EMPTY` for no steps, `RH_ERR_CSG_TOO_MANY_STEPS` past
/// [`RH_MAX_CSG_STEPS`].
fn check_step_count(count: usize) -> Result<(), rh_status> {
    match count {
        0 => Err(RH_ERR_CSG_EMPTY),
        n if n > RH_MAX_CSG_STEPS => Err(RH_ERR_CSG_TOO_MANY_STEPS),
        _ => Ok(()),
    }
}

/// Validates the program and runs `query` on it: every record in index
/// order (as every call over an array does), then each step in order (its
/// `op`; for a leaf its index, the leaf count, and a record that bounds a
/// solid), then the structure, by rayhit's `Csg::new`.
///
/// A leaf's record is validated a second time, into the slot its solid is
/// read from: at most [`RH_MAX_CSG_LEAVES`] more validations, where keeping
/// every record's validated shape would take a slot per record.
///
/// # Safety
///
/// In each record the union member its tag names is initialised.
#[cfg(feature = "csg")]
unsafe fn with_program<R>(
    shapes: &[rh_shape],
    steps: &[rh_csg_step],
    query: impl FnOnce(&Program<'_>) -> R,
) -> Result<R, rh_status> {
    use rayhit::Step;

    for record in shapes {
        // SAFETY: forwarded from this function's contract.
        unsafe { record.validate() }?;
    }

    let mut leaves: [Option<Shape>; RH_MAX_CSG_LEAVES] = [None; RH_MAX_CSG_LEAVES];
    let mut count = 0;
    for step in steps {
        match step.op {
            RH_CSG_LEAF => {
                let record = shapes
                    .get(step.leaf as usize)
                    .ok_or(RH_ERR_CSG_LEAF_OUT_OF_RANGE)?;
                let slot = leaves.get_mut(count).ok_or(RH_ERR_CSG_TOO_MANY_LEAVES)?;
                // SAFETY: forwarded; this record passed above.
                let shape = unsafe { record.validate() }?;
                if shape.as_solid().is_none() {
                    return Err(RH_ERR_CSG_NOT_A_SOLID);
                }
                *slot = Some(shape);
                count += 1;
            }
            RH_CSG_UNION | RH_CSG_INTERSECTION | RH_CSG_DIFFERENCE if step.leaf == 0 => {}
            _ => return Err(RH_ERR_CSG_UNKNOWN_STEP),
        }
    }

    // The leaves' solids in step order: one per leaf step, each checked
    // above to be a solid.
    let mut solids = leaves.iter().flatten().filter_map(Shape::as_solid);
    let mut program = [Step::Union; RH_MAX_CSG_STEPS];
    for (out, step) in program.iter_mut().zip(steps) {
        *out = match step.op {
            RH_CSG_LEAF => Step::Leaf(solids.next().ok_or(RH_ERR_CSG_NOT_A_SOLID)?),
            RH_CSG_UNION => Step::Union,
            RH_CSG_INTERSECTION => Step::Intersection,
            _ => Step::Difference,
        };
    }
    let csg = Program::new(&program[..steps.len()])?;
    Ok(query(&csg))
}

/// The closest boundary of the CSG program `steps[0 .. step_count)` over
/// the records `shapes[0 .. shape_count)` crossed by `ray` within the open
/// range (`t_min`, `t_max`).
///
/// Returns `RH_OK` and writes `*out_hit`, `RH_MISS` if the ray crosses no
/// boundary of the solid strictly inside the range, or the first error, in
/// this order:
///
/// 1. the pointers in parameter order, NULL then misaligned (`shapes` may
///    be NULL only when `shape_count` is 0);
/// 2. `shape_count` above `RH_MAX_SHAPES` (`RH_ERR_TOO_MANY_SHAPES`);
///    `step_count` 0 (`RH_ERR_CSG_EMPTY`) or above `RH_MAX_CSG_STEPS`
///    (`RH_ERR_CSG_TOO_MANY_STEPS`);
/// 3. the range; the ray; `RH_ERR_NOT_COMPILED_IN` (a library built
///    without CSG);
/// 4. each record in index order, as `rh_intersect` checks them (every
///    record, named by a leaf or not);
/// 5. each step in order: `RH_ERR_CSG_UNKNOWN_STEP`, then for a leaf
///    `RH_ERR_CSG_LEAF_OUT_OF_RANGE`, `RH_ERR_CSG_TOO_MANY_LEAVES`,
///    `RH_ERR_CSG_NOT_A_SOLID`;
/// 6. the structure: `RH_ERR_CSG_MISSING_OPERAND` (at the first operator
///    short of operands), then `RH_ERR_CSG_UNFINISHED`.
///
/// `out_hit->shape` is the index in `shapes` of the record whose surface
/// was hit (the leaf step's `leaf`), `out_hit->normal` the solid's outward
/// normal there (a subtracted solid's turned inward) and
/// `out_hit->entering` whether the ray enters the solid. Surfaces that
/// coincide follow rayhit's rule: every result is regularised along the
/// ray (touching pieces merge, pieces of no length vanish), and on a tie
/// the left operand's surface is the one reported.
///
/// The answer is bit-for-bit rayhit's `Csg::closest_leaf_hit` (its
/// single-hit evaluator) on the same solids. Time: the records'
/// validation, at most `RH_MAX_CSG_LEAVES` more, and the evaluator's
/// leaf queries, a few per leaf for each boundary it steps past; no
/// capacity to run out of. Stack: see `RH_MAX_CSG_LEAVES`.
///
/// # Safety
///
/// Pointers that pass the checks must be valid: `shapes` for reading
/// `shape_count` records (in each, the member of `data` its tag names
/// initialised), `steps` for reading `step_count` steps, `ray` for
/// reading, `out_hit` for writing and not overlapping them; none modified
/// during the call.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn rh_csg_intersect(
    shapes: *const rh_shape,
    shape_count: usize,
    steps: *const rh_csg_step,
    step_count: usize,
    ray: *const rh_ray,
    t_min: f32,
    t_max: f32,
    out_hit: *mut rh_hit,
) -> rh_status {
    let outcome = (|| {
        check_array(shapes, shape_count)?;
        check_array(steps, step_count)?;
        check_pointer(ray)?;
        check_pointer(out_hit)?;
        check_count(shape_count)?;
        check_step_count(step_count)?;
        // SAFETY: each pointer checked above, and valid by this function's
        // contract.
        let (range, ray) = unsafe { range_and_ray(ray, t_min, t_max)? };
        #[cfg(feature = "csg")]
        {
            // SAFETY: checked above; readable and initialised (the
            // contract); at most 56 KiB of records and 256 bytes of steps,
            // two `u32`s each.
            let (shapes, steps): (&[rh_shape], &[rh_csg_step]) = unsafe {
                (
                    shape_slice(shapes, shape_count),
                    slice_of(steps, step_count),
                )
            };
            // SAFETY: the records' members are initialised (the contract).
            unsafe {
                with_program(shapes, steps, |csg| {
                    csg.closest_leaf_hit(&ray, range)
                        .map(|h| rh_hit::new(h.hit, &ray, steps[h.leaf].leaf))
                })
            }
        }
        #[cfg(not(feature = "csg"))]
        {
            let _ = (range, ray);
            Err(RH_ERR_NOT_COMPILED_IN)
        }
    })();
    // SAFETY: `out_hit` is written only after passing `check_pointer`, and
    // is valid by this function's contract.
    unsafe { respond(outcome, out_hit) }
}

/// Validates a CSG program as `rh_csg_intersect` does, without a ray:
/// `RH_OK` if it is valid, else the first error in that call's order (the
/// pointers, the counts, `RH_ERR_NOT_COMPILED_IN`, the records, the steps,
/// the structure). For checking a program once when it is made.
///
/// # Safety
///
/// As `rh_csg_intersect`, for `shapes` and `steps`.
#[no_mangle]
pub unsafe extern "C" fn rh_csg_check(
    shapes: *const rh_shape,
    shape_count: usize,
    steps: *const rh_csg_step,
    step_count: usize,
) -> rh_status {
    let outcome = (|| {
        check_array(shapes, shape_count)?;
        check_array(steps, step_count)?;
        check_count(shape_count)?;
        check_step_count(step_count)?;
        #[cfg(feature = "csg")]
        {
            // SAFETY: checked above; readable and initialised (the
            // contract).
            unsafe {
                let steps: &[rh_csg_step] = slice_of(steps, step_count);
                with_program(shape_slice(shapes, shape_count), steps, |_| ())
            }
        }
        #[cfg(not(feature = "csg"))]
        {
            Err(RH_ERR_NOT_COMPILED_IN)
        }
    })();
    match outcome {
        Ok(()) => RH_OK,
        Err(status) => status,
    }
}
