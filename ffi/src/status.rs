//! What every call returns: a hit, a miss, or why its input was refused.

use core::ffi::CStr;

/// The result of every call. `RH_OK` and `RH_MISS` are answers; every other
/// value is an error, and a call that returns one has written nothing.
///
/// The values are stable and grouped by what was refused: 2-15 the call's
/// own arguments, 16-31 the ray, 32-47 the shape record, then 16 values per
/// family of surfaces (48 spheres, 64 planes, 80 triangles, 96 boxes,
/// 112 slabs, 128 oriented boxes, 144 polygons, 160 polyhedra, 176
/// meshes, 192 CSG programs; later families take the next blocks). Each value of a family's
/// block is one of rayhit's typed constructor errors for that family (a
/// mesh's triangles give the triangle block's).
///
/// A call checks its inputs in a documented order (see `rh_intersect`) and
/// returns the status of the first refusal, so equal inputs give equal
/// statuses on every target.
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum rh_status {
    /// The query found a hit and wrote it to `*out_hit`; for `rh_any_hit`,
    /// some shape is crossed inside the range; for `rh_shape_check`, the
    /// record is valid.
    RH_OK = 0,
    /// The query ran on valid input and found no crossing inside the range.
    /// `*out_hit` is unchanged. Not an error.
    RH_MISS = 1,

    /// A required pointer is NULL. (`shapes` may be NULL only when `count`
    /// is 0.)
    RH_ERR_NULL_POINTER = 2,
    /// A pointer is not aligned for its type. Every record is 4-byte
    /// aligned on every target (its fields are `float`s and `uint32_t`s,
    /// and `rh_hit.entering` is padded), so every pointer must be a
    /// multiple of 4.
    RH_ERR_MISALIGNED = 3,
    /// `count` exceeds `RH_MAX_SHAPES`.
    RH_ERR_TOO_MANY_SHAPES = 4,
    /// `t_min` or `t_max` is NaN.
    RH_ERR_RANGE_NAN = 5,
    /// `t_min >= t_max`: the range (`t_min`, `t_max`) is empty or inverted.
    RH_ERR_RANGE_EMPTY = 6,

    /// A component of the ray's origin is NaN or infinite.
    RH_ERR_RAY_ORIGIN_NOT_FINITE = 16,
    /// A component of the ray's origin exceeds rayhit's `MAX_COORD` (2^40)
    /// in magnitude.
    RH_ERR_RAY_ORIGIN_TOO_FAR = 17,
    /// A component of the ray's direction is NaN or infinite.
    RH_ERR_RAY_DIRECTION_NOT_FINITE = 18,
    /// The ray's direction is the zero vector.
    RH_ERR_RAY_DIRECTION_ZERO = 19,

    /// The record's tag names no family of surfaces this header knows.
    RH_ERR_UNKNOWN_TAG = 32,
    /// The record's family (or the called function's) was left out of this
    /// build of the library by its cargo features.
    RH_ERR_NOT_COMPILED_IN = 33,
    /// A flag bit is set that is undefined, or that the shape's family does
    /// not take (`RH_FLAG_ONE_SIDED` on a sphere or a box).
    RH_ERR_BAD_FLAGS = 34,

    /// A component of the sphere's centre is NaN or infinite.
    RH_ERR_SPHERE_CENTRE_NOT_FINITE = 48,
    /// A component of the sphere's centre exceeds `MAX_COORD` in magnitude.
    RH_ERR_SPHERE_CENTRE_TOO_FAR = 49,
    /// The sphere's radius is NaN or infinite.
    RH_ERR_SPHERE_RADIUS_NOT_FINITE = 50,
    /// The sphere's radius is zero or negative.
    RH_ERR_SPHERE_RADIUS_NOT_POSITIVE = 51,
    /// The sphere's radius is below rayhit's `MIN_RADIUS` (2^-40).
    RH_ERR_SPHERE_RADIUS_TOO_SMALL = 52,
    /// The sphere's radius exceeds `MAX_COORD`.
    RH_ERR_SPHERE_RADIUS_TOO_LARGE = 53,

    /// A coefficient of the plane's normal (a, b, c) is NaN or infinite.
    RH_ERR_PLANE_NORMAL_NOT_FINITE = 64,
    /// The plane's normal (a, b, c) is the zero vector.
    RH_ERR_PLANE_NORMAL_ZERO = 65,
    /// The plane's offset d is NaN or infinite.
    RH_ERR_PLANE_OFFSET_NOT_FINITE = 66,
    /// The plane lies farther than `MAX_COORD` from the origin.
    RH_ERR_PLANE_OFFSET_TOO_FAR = 67,
    /// A non-zero coefficient of (a, b, c) is below 2^-100 of the largest:
    /// f32 cannot carry the tilt it gives the plane.
    RH_ERR_PLANE_NORMAL_SKEWED = 68,

    /// A component of a vertex of the triangle is NaN or infinite (the
    /// vertices are checked in order v0, v1, v2, each for this and then
    /// `RH_ERR_TRIANGLE_VERTEX_TOO_FAR`).
    RH_ERR_TRIANGLE_VERTEX_NOT_FINITE = 80,
    /// A component of a vertex of the triangle exceeds `MAX_COORD` in
    /// magnitude.
    RH_ERR_TRIANGLE_VERTEX_TOO_FAR = 81,
    /// Two vertices of the triangle are equal.
    RH_ERR_TRIANGLE_REPEATED_VERTEX = 82,
    /// Every edge of the triangle is shorter than rayhit's `MIN_EDGE`
    /// (2^-40) in its largest component.
    RH_ERR_TRIANGLE_TOO_SMALL = 83,
    /// The triangle's vertices are collinear, or so nearly that f32 cannot
    /// tell which way it faces: the sine of some corner's angle is below
    /// rayhit's `MIN_SINE` (2^-18).
    RH_ERR_TRIANGLE_COLLINEAR = 84,

    /// A component of the box's `min` corner is NaN or infinite.
    RH_ERR_BOX_MIN_NOT_FINITE = 96,
    /// A component of the box's `max` corner is NaN or infinite.
    RH_ERR_BOX_MAX_NOT_FINITE = 97,
    /// A component of `min` or `max` exceeds `MAX_COORD` in magnitude.
    RH_ERR_BOX_TOO_FAR = 98,
    /// `min` exceeds `max` on some axis (`min == max`, a flat box, is
    /// accepted).
    RH_ERR_BOX_INVERTED = 99,

    /// A component of the slab's normal is NaN or infinite.
    RH_ERR_SLAB_NORMAL_NOT_FINITE = 112,
    /// The slab's normal is the zero vector.
    RH_ERR_SLAB_NORMAL_ZERO = 113,
    /// The slab's `lo` or `hi` is NaN or infinite (`hi` is checked first).
    RH_ERR_SLAB_BOUND_NOT_FINITE = 114,
    /// A face of the slab, `normal . p = hi` or `= lo`, lies farther than
    /// `MAX_COORD` from the origin.
    RH_ERR_SLAB_FACE_TOO_FAR = 115,
    /// A non-zero component of the slab's normal is below 2^-100 of the
    /// largest: f32 cannot carry the tilt it gives the faces.
    RH_ERR_SLAB_NORMAL_SKEWED = 116,
    /// `lo > hi`: the slab would be empty (`lo == hi` is accepted).
    RH_ERR_SLAB_INVERTED = 117,

    /// A component of the oriented box's centre is NaN or infinite.
    RH_ERR_ORIENTED_BOX_CENTRE_NOT_FINITE = 128,
    /// A half extent of the oriented box is NaN, infinite, zero or negative.
    RH_ERR_ORIENTED_BOX_HALF_EXTENTS_INVALID = 129,
    /// The oriented box's quaternion is not finite, or its length is not 1
    /// to within 2^-10.
    RH_ERR_ORIENTED_BOX_ROTATION_NOT_UNIT = 130,
    /// A component of the oriented box's centre exceeds `MAX_COORD` in
    /// magnitude.
    RH_ERR_ORIENTED_BOX_CENTRE_TOO_FAR = 131,
    /// A half extent of the oriented box is beyond rayhit's `MAX_SCALE`
    /// (2^32), or so small that its inverse is (below about 2^-32).
    RH_ERR_ORIENTED_BOX_SIZE_OUT_OF_RANGE = 132,
    /// The oriented box's transform is singular in f32 (its determinant
    /// underflows).
    RH_ERR_ORIENTED_BOX_NOT_INVERTIBLE = 133,
    /// The oriented box is too thin for f32 to invert its transform: its
    /// sides are in a ratio beyond rayhit's `MAX_CONDITION` (2^16) or so.
    RH_ERR_ORIENTED_BOX_ILL_CONDITIONED = 134,

    /// The polygon has fewer than 3 vertices.
    RH_ERR_POLYGON_TOO_FEW_VERTICES = 144,
    /// The polygon has more than `RH_MAX_POLYGON_VERTICES` vertices.
    RH_ERR_POLYGON_TOO_MANY_VERTICES = 145,
    /// A component of a vertex of the polygon is NaN or infinite (every
    /// vertex is checked for this before any for
    /// `RH_ERR_POLYGON_VERTEX_TOO_FAR`).
    RH_ERR_POLYGON_VERTEX_NOT_FINITE = 146,
    /// A component of a vertex of the polygon exceeds `MAX_COORD` in
    /// magnitude.
    RH_ERR_POLYGON_VERTEX_TOO_FAR = 147,
    /// A vertex of the polygon equals the next one (the last, the first): an
    /// edge of zero length.
    RH_ERR_POLYGON_REPEATED_VERTEX = 148,
    /// The polygon's bounding box is below rayhit's `MIN_EXTENT` (2^-40) on
    /// every axis.
    RH_ERR_POLYGON_TOO_SMALL = 149,
    /// The polygon has zero area or collinear vertices, or so nearly that
    /// f32 cannot tell which way it faces (its area below 2^-18 of Newell's
    /// terms).
    RH_ERR_POLYGON_DEGENERATE = 150,
    /// A vertex of the polygon lies off its plane by more than rayhit's
    /// planarity tolerance (2^-16 of its extent, plus rounding).
    RH_ERR_POLYGON_NOT_PLANAR = 151,

    /// More planes than `RH_MAX_POLYHEDRON_PLANES`; from points, a hull with
    /// more faces than that.
    RH_ERR_POLYHEDRON_TOO_MANY_PLANES = 160,
    /// A plane coefficient or a point coordinate of the polyhedron is NaN or
    /// infinite (planes and points are checked in order).
    RH_ERR_POLYHEDRON_NOT_FINITE = 161,
    /// A plane of the polyhedron has the normal (a, b, c) = 0.
    RH_ERR_POLYHEDRON_NORMAL_ZERO = 162,
    /// A non-zero normal component of a plane of the polyhedron is below
    /// 2^-100 of the largest.
    RH_ERR_POLYHEDRON_NORMAL_SKEWED = 163,
    /// A plane of the polyhedron lies farther than `MAX_COORD` from the
    /// origin, or a point has a coordinate beyond it.
    RH_ERR_POLYHEDRON_TOO_FAR = 164,
    /// The half-spaces bound no finite region: fewer than four, or their
    /// normals leave a direction no face faces.
    RH_ERR_POLYHEDRON_UNBOUNDED = 165,
    /// The half-spaces have no common point.
    RH_ERR_POLYHEDRON_EMPTY = 166,
    /// Fewer than four points for a hull.
    RH_ERR_POLYHEDRON_TOO_FEW_POINTS = 167,
    /// A point of the hull equals an earlier one.
    RH_ERR_POLYHEDRON_REPEATED_POINT = 168,
    /// All points of the hull lie on one plane or line: they span no
    /// volume.
    RH_ERR_POLYHEDRON_COPLANAR = 169,
    /// More points than `RH_MAX_HULL_POINTS` for a hull.
    RH_ERR_POLYHEDRON_TOO_MANY_POINTS = 170,
    /// The `rh_polyhedron` was not made by `rh_polyhedron_build` or
    /// `rh_polyhedron_from_points`, or was changed since: its seal does not
    /// match its contents, or its count is out of range.
    RH_ERR_POLYHEDRON_NOT_BUILT = 171,

    /// A triangle of the mesh names a vertex index not below the vertex
    /// count (the triangles are checked in order, each for this and then
    /// the `RH_ERR_TRIANGLE_*` errors of its vertices).
    RH_ERR_MESH_INDEX_OUT_OF_RANGE = 176,
    /// The mesh's vertex count exceeds `RH_MAX_MESH_VERTICES`.
    RH_ERR_MESH_TOO_MANY_VERTICES = 177,

    /// A CSG program with no steps (`step_count` is 0).
    RH_ERR_CSG_EMPTY = 192,
    /// A CSG program of more steps than `RH_MAX_CSG_STEPS`.
    RH_ERR_CSG_TOO_MANY_STEPS = 193,
    /// A step whose `op` is none of the `RH_CSG_*` values, or an operator
    /// step whose `leaf` is not 0 (reserved).
    RH_ERR_CSG_UNKNOWN_STEP = 194,
    /// A leaf step names a shape index not below `shape_count`.
    RH_ERR_CSG_LEAF_OUT_OF_RANGE = 195,
    /// A program of more leaf steps than `RH_MAX_CSG_LEAVES`.
    RH_ERR_CSG_TOO_MANY_LEAVES = 196,
    /// A leaf step names a record that bounds no solid: a triangle, or a
    /// plane with `RH_FLAG_ONE_SIDED` (a culled face has no inside).
    RH_ERR_CSG_NOT_A_SOLID = 197,
    /// An operator step finds fewer than two results before it.
    RH_ERR_CSG_MISSING_OPERAND = 198,
    /// The steps leave more than one result: operators are missing.
    RH_ERR_CSG_UNFINISHED = 199,
}

use rh_status::*;

impl rh_status {
    /// The status whose value is `code`, if there is one.
    pub fn from_code(code: u32) -> Option<rh_status> {
        Some(match code {
            0 => RH_OK,
            1 => RH_MISS,
            2 => RH_ERR_NULL_POINTER,
            3 => RH_ERR_MISALIGNED,
            4 => RH_ERR_TOO_MANY_SHAPES,
            5 => RH_ERR_RANGE_NAN,
            6 => RH_ERR_RANGE_EMPTY,
            16 => RH_ERR_RAY_ORIGIN_NOT_FINITE,
            17 => RH_ERR_RAY_ORIGIN_TOO_FAR,
            18 => RH_ERR_RAY_DIRECTION_NOT_FINITE,
            19 => RH_ERR_RAY_DIRECTION_ZERO,
            32 => RH_ERR_UNKNOWN_TAG,
            33 => RH_ERR_NOT_COMPILED_IN,
            34 => RH_ERR_BAD_FLAGS,
            48 => RH_ERR_SPHERE_CENTRE_NOT_FINITE,
            49 => RH_ERR_SPHERE_CENTRE_TOO_FAR,
            50 => RH_ERR_SPHERE_RADIUS_NOT_FINITE,
            51 => RH_ERR_SPHERE_RADIUS_NOT_POSITIVE,
            52 => RH_ERR_SPHERE_RADIUS_TOO_SMALL,
            53 => RH_ERR_SPHERE_RADIUS_TOO_LARGE,
            64 => RH_ERR_PLANE_NORMAL_NOT_FINITE,
            65 => RH_ERR_PLANE_NORMAL_ZERO,
            66 => RH_ERR_PLANE_OFFSET_NOT_FINITE,
            67 => RH_ERR_PLANE_OFFSET_TOO_FAR,
            68 => RH_ERR_PLANE_NORMAL_SKEWED,
            80 => RH_ERR_TRIANGLE_VERTEX_NOT_FINITE,
            81 => RH_ERR_TRIANGLE_VERTEX_TOO_FAR,
            82 => RH_ERR_TRIANGLE_REPEATED_VERTEX,
            83 => RH_ERR_TRIANGLE_TOO_SMALL,
            84 => RH_ERR_TRIANGLE_COLLINEAR,
            96 => RH_ERR_BOX_MIN_NOT_FINITE,
            97 => RH_ERR_BOX_MAX_NOT_FINITE,
            98 => RH_ERR_BOX_TOO_FAR,
            99 => RH_ERR_BOX_INVERTED,
            112 => RH_ERR_SLAB_NORMAL_NOT_FINITE,
            113 => RH_ERR_SLAB_NORMAL_ZERO,
            114 => RH_ERR_SLAB_BOUND_NOT_FINITE,
            115 => RH_ERR_SLAB_FACE_TOO_FAR,
            116 => RH_ERR_SLAB_NORMAL_SKEWED,
            117 => RH_ERR_SLAB_INVERTED,
            128 => RH_ERR_ORIENTED_BOX_CENTRE_NOT_FINITE,
            129 => RH_ERR_ORIENTED_BOX_HALF_EXTENTS_INVALID,
            130 => RH_ERR_ORIENTED_BOX_ROTATION_NOT_UNIT,
            131 => RH_ERR_ORIENTED_BOX_CENTRE_TOO_FAR,
            132 => RH_ERR_ORIENTED_BOX_SIZE_OUT_OF_RANGE,
            133 => RH_ERR_ORIENTED_BOX_NOT_INVERTIBLE,
            134 => RH_ERR_ORIENTED_BOX_ILL_CONDITIONED,
            144 => RH_ERR_POLYGON_TOO_FEW_VERTICES,
            145 => RH_ERR_POLYGON_TOO_MANY_VERTICES,
            146 => RH_ERR_POLYGON_VERTEX_NOT_FINITE,
            147 => RH_ERR_POLYGON_VERTEX_TOO_FAR,
            148 => RH_ERR_POLYGON_REPEATED_VERTEX,
            149 => RH_ERR_POLYGON_TOO_SMALL,
            150 => RH_ERR_POLYGON_DEGENERATE,
            151 => RH_ERR_POLYGON_NOT_PLANAR,
            160 => RH_ERR_POLYHEDRON_TOO_MANY_PLANES,
            161 => RH_ERR_POLYHEDRON_NOT_FINITE,
            162 => RH_ERR_POLYHEDRON_NORMAL_ZERO,
            163 => RH_ERR_POLYHEDRON_NORMAL_SKEWED,
            164 => RH_ERR_POLYHEDRON_TOO_FAR,
            165 => RH_ERR_POLYHEDRON_UNBOUNDED,
            166 => RH_ERR_POLYHEDRON_EMPTY,
            167 => RH_ERR_POLYHEDRON_TOO_FEW_POINTS,
            168 => RH_ERR_POLYHEDRON_REPEATED_POINT,
            169 => RH_ERR_POLYHEDRON_COPLANAR,
            170 => RH_ERR_POLYHEDRON_TOO_MANY_POINTS,
            171 => RH_ERR_POLYHEDRON_NOT_BUILT,
            176 => RH_ERR_MESH_INDEX_OUT_OF_RANGE,
            177 => RH_ERR_MESH_TOO_MANY_VERTICES,
            192 => RH_ERR_CSG_EMPTY,
            193 => RH_ERR_CSG_TOO_MANY_STEPS,
            194 => RH_ERR_CSG_UNKNOWN_STEP,
            195 => RH_ERR_CSG_LEAF_OUT_OF_RANGE,
            196 => RH_ERR_CSG_TOO_MANY_LEAVES,
            197 => RH_ERR_CSG_NOT_A_SOLID,
            198 => RH_ERR_CSG_MISSING_OPERAND,
            199 => RH_ERR_CSG_UNFINISHED,
            _ => return None,
        })
    }

    /// Whether this is an error (neither `RH_OK` nor `RH_MISS`).
    pub fn is_error(self) -> bool {
        !matches!(self, RH_OK | RH_MISS)
    }

    /// The constant's name, as written in the header.
    pub fn name(self) -> &'static CStr {
        match self {
            RH_OK => c"RH_OK",
            RH_MISS => c"RH_MISS",
            RH_ERR_NULL_POINTER => c"RH_ERR_NULL_POINTER",
            RH_ERR_MISALIGNED => c"RH_ERR_MISALIGNED",
            RH_ERR_TOO_MANY_SHAPES => c"RH_ERR_TOO_MANY_SHAPES",
            RH_ERR_RANGE_NAN => c"RH_ERR_RANGE_NAN",
            RH_ERR_RANGE_EMPTY => c"RH_ERR_RANGE_EMPTY",
            RH_ERR_RAY_ORIGIN_NOT_FINITE => c"RH_ERR_RAY_ORIGIN_NOT_FINITE",
            RH_ERR_RAY_ORIGIN_TOO_FAR => c"RH_ERR_RAY_ORIGIN_TOO_FAR",
            RH_ERR_RAY_DIRECTION_NOT_FINITE => c"RH_ERR_RAY_DIRECTION_NOT_FINITE",
            RH_ERR_RAY_DIRECTION_ZERO => c"RH_ERR_RAY_DIRECTION_ZERO",
            RH_ERR_UNKNOWN_TAG => c"RH_ERR_UNKNOWN_TAG",
            RH_ERR_NOT_COMPILED_IN => c"RH_ERR_NOT_COMPILED_IN",
            RH_ERR_BAD_FLAGS => c"RH_ERR_BAD_FLAGS",
            RH_ERR_SPHERE_CENTRE_NOT_FINITE => c"RH_ERR_SPHERE_CENTRE_NOT_FINITE",
            RH_ERR_SPHERE_CENTRE_TOO_FAR => c"RH_ERR_SPHERE_CENTRE_TOO_FAR",
            RH_ERR_SPHERE_RADIUS_NOT_FINITE => c"RH_ERR_SPHERE_RADIUS_NOT_FINITE",
            RH_ERR_SPHERE_RADIUS_NOT_POSITIVE => c"RH_ERR_SPHERE_RADIUS_NOT_POSITIVE",
            RH_ERR_SPHERE_RADIUS_TOO_SMALL => c"RH_ERR_SPHERE_RADIUS_TOO_SMALL",
            RH_ERR_SPHERE_RADIUS_TOO_LARGE => c"RH_ERR_SPHERE_RADIUS_TOO_LARGE",
            RH_ERR_PLANE_NORMAL_NOT_FINITE => c"RH_ERR_PLANE_NORMAL_NOT_FINITE",
            RH_ERR_PLANE_NORMAL_ZERO => c"RH_ERR_PLANE_NORMAL_ZERO",
            RH_ERR_PLANE_OFFSET_NOT_FINITE => c"RH_ERR_PLANE_OFFSET_NOT_FINITE",
            RH_ERR_PLANE_OFFSET_TOO_FAR => c"RH_ERR_PLANE_OFFSET_TOO_FAR",
            RH_ERR_PLANE_NORMAL_SKEWED => c"RH_ERR_PLANE_NORMAL_SKEWED",
            RH_ERR_TRIANGLE_VERTEX_NOT_FINITE => c"RH_ERR_TRIANGLE_VERTEX_NOT_FINITE",
            RH_ERR_TRIANGLE_VERTEX_TOO_FAR => c"RH_ERR_TRIANGLE_VERTEX_TOO_FAR",
            RH_ERR_TRIANGLE_REPEATED_VERTEX => c"RH_ERR_TRIANGLE_REPEATED_VERTEX",
            RH_ERR_TRIANGLE_TOO_SMALL => c"RH_ERR_TRIANGLE_TOO_SMALL",
            RH_ERR_TRIANGLE_COLLINEAR => c"RH_ERR_TRIANGLE_COLLINEAR",
            RH_ERR_BOX_MIN_NOT_FINITE => c"RH_ERR_BOX_MIN_NOT_FINITE",
            RH_ERR_BOX_MAX_NOT_FINITE => c"RH_ERR_BOX_MAX_NOT_FINITE",
            RH_ERR_BOX_TOO_FAR => c"RH_ERR_BOX_TOO_FAR",
            RH_ERR_BOX_INVERTED => c"RH_ERR_BOX_INVERTED",
            RH_ERR_SLAB_NORMAL_NOT_FINITE => c"RH_ERR_SLAB_NORMAL_NOT_FINITE",
            RH_ERR_SLAB_NORMAL_ZERO => c"RH_ERR_SLAB_NORMAL_ZERO",
            RH_ERR_SLAB_BOUND_NOT_FINITE => c"RH_ERR_SLAB_BOUND_NOT_FINITE",
            RH_ERR_SLAB_FACE_TOO_FAR => c"RH_ERR_SLAB_FACE_TOO_FAR",
            RH_ERR_SLAB_NORMAL_SKEWED => c"RH_ERR_SLAB_NORMAL_SKEWED",
            RH_ERR_SLAB_INVERTED => c"RH_ERR_SLAB_INVERTED",
            RH_ERR_ORIENTED_BOX_CENTRE_NOT_FINITE => c"RH_ERR_ORIENTED_BOX_CENTRE_NOT_FINITE",
            RH_ERR_ORIENTED_BOX_HALF_EXTENTS_INVALID => c"RH_ERR_ORIENTED_BOX_HALF_EXTENTS_INVALID",
            RH_ERR_ORIENTED_BOX_ROTATION_NOT_UNIT => c"RH_ERR_ORIENTED_BOX_ROTATION_NOT_UNIT",
            RH_ERR_ORIENTED_BOX_CENTRE_TOO_FAR => c"RH_ERR_ORIENTED_BOX_CENTRE_TOO_FAR",
            RH_ERR_ORIENTED_BOX_SIZE_OUT_OF_RANGE => c"RH_ERR_ORIENTED_BOX_SIZE_OUT_OF_RANGE",
            RH_ERR_ORIENTED_BOX_NOT_INVERTIBLE => c"RH_ERR_ORIENTED_BOX_NOT_INVERTIBLE",
            RH_ERR_ORIENTED_BOX_ILL_CONDITIONED => c"RH_ERR_ORIENTED_BOX_ILL_CONDITIONED",
            RH_ERR_POLYGON_TOO_FEW_VERTICES => c"RH_ERR_POLYGON_TOO_FEW_VERTICES",
            RH_ERR_POLYGON_TOO_MANY_VERTICES => c"RH_ERR_POLYGON_TOO_MANY_VERTICES",
            RH_ERR_POLYGON_VERTEX_NOT_FINITE => c"RH_ERR_POLYGON_VERTEX_NOT_FINITE",
            RH_ERR_POLYGON_VERTEX_TOO_FAR => c"RH_ERR_POLYGON_VERTEX_TOO_FAR",
            RH_ERR_POLYGON_REPEATED_VERTEX => c"RH_ERR_POLYGON_REPEATED_VERTEX",
            RH_ERR_POLYGON_TOO_SMALL => c"RH_ERR_POLYGON_TOO_SMALL",
            RH_ERR_POLYGON_DEGENERATE => c"RH_ERR_POLYGON_DEGENERATE",
            RH_ERR_POLYGON_NOT_PLANAR => c"RH_ERR_POLYGON_NOT_PLANAR",
            RH_ERR_POLYHEDRON_TOO_MANY_PLANES => c"RH_ERR_POLYHEDRON_TOO_MANY_PLANES",
            RH_ERR_POLYHEDRON_NOT_FINITE => c"RH_ERR_POLYHEDRON_NOT_FINITE",
            RH_ERR_POLYHEDRON_NORMAL_ZERO => c"RH_ERR_POLYHEDRON_NORMAL_ZERO",
            RH_ERR_POLYHEDRON_NORMAL_SKEWED => c"RH_ERR_POLYHEDRON_NORMAL_SKEWED",
            RH_ERR_POLYHEDRON_TOO_FAR => c"RH_ERR_POLYHEDRON_TOO_FAR",
            RH_ERR_POLYHEDRON_UNBOUNDED => c"RH_ERR_POLYHEDRON_UNBOUNDED",
            RH_ERR_POLYHEDRON_EMPTY => c"RH_ERR_POLYHEDRON_EMPTY",
            RH_ERR_POLYHEDRON_TOO_FEW_POINTS => c"RH_ERR_POLYHEDRON_TOO_FEW_POINTS",
            RH_ERR_POLYHEDRON_REPEATED_POINT => c"RH_ERR_POLYHEDRON_REPEATED_POINT",
            RH_ERR_POLYHEDRON_COPLANAR => c"RH_ERR_POLYHEDRON_COPLANAR",
            RH_ERR_POLYHEDRON_TOO_MANY_POINTS => c"RH_ERR_POLYHEDRON_TOO_MANY_POINTS",
            RH_ERR_POLYHEDRON_NOT_BUILT => c"RH_ERR_POLYHEDRON_NOT_BUILT",
            RH_ERR_MESH_INDEX_OUT_OF_RANGE => c"RH_ERR_MESH_INDEX_OUT_OF_RANGE",
            RH_ERR_MESH_TOO_MANY_VERTICES => c"RH_ERR_MESH_TOO_MANY_VERTICES",
            RH_ERR_CSG_EMPTY => c"RH_ERR_CSG_EMPTY",
            RH_ERR_CSG_TOO_MANY_STEPS => c"RH_ERR_CSG_TOO_MANY_STEPS",
            RH_ERR_CSG_UNKNOWN_STEP => c"RH_ERR_CSG_UNKNOWN_STEP",
            RH_ERR_CSG_LEAF_OUT_OF_RANGE => c"RH_ERR_CSG_LEAF_OUT_OF_RANGE",
            RH_ERR_CSG_TOO_MANY_LEAVES => c"RH_ERR_CSG_TOO_MANY_LEAVES",
            RH_ERR_CSG_NOT_A_SOLID => c"RH_ERR_CSG_NOT_A_SOLID",
            RH_ERR_CSG_MISSING_OPERAND => c"RH_ERR_CSG_MISSING_OPERAND",
            RH_ERR_CSG_UNFINISHED => c"RH_ERR_CSG_UNFINISHED",
        }
    }
}

/// Each of rayhit's ray errors has its status. The match has no wildcard,
/// so an error added to rayhit fails this build until it has one.
impl From<rayhit::RayError> for rh_status {
    fn from(error: rayhit::RayError) -> rh_status {
        use rayhit::RayError as E;
        match error {
            E::OriginNotFinite => RH_ERR_RAY_ORIGIN_NOT_FINITE,
            E::OriginTooFar => RH_ERR_RAY_ORIGIN_TOO_FAR,
            E::DirectionNotFinite => RH_ERR_RAY_DIRECTION_NOT_FINITE,
            E::DirectionZero => RH_ERR_RAY_DIRECTION_ZERO,
        }
    }
}

/// Each of rayhit's sphere errors has its status (no wildcard, as above).
#[cfg(feature = "sphere")]
impl From<rayhit::SphereError> for rh_status {
    fn from(error: rayhit::SphereError) -> rh_status {
        use rayhit::SphereError as E;
        match error {
            E::CentreNotFinite => RH_ERR_SPHERE_CENTRE_NOT_FINITE,
            E::CentreTooFar => RH_ERR_SPHERE_CENTRE_TOO_FAR,
            E::RadiusNotFinite => RH_ERR_SPHERE_RADIUS_NOT_FINITE,
            E::RadiusNotPositive => RH_ERR_SPHERE_RADIUS_NOT_POSITIVE,
            E::RadiusTooSmall => RH_ERR_SPHERE_RADIUS_TOO_SMALL,
            E::RadiusTooLarge => RH_ERR_SPHERE_RADIUS_TOO_LARGE,
        }
    }
}

/// Each of rayhit's plane errors has its status (no wildcard, as above).
#[cfg(feature = "plane")]
impl From<rayhit::PlaneError> for rh_status {
    fn from(error: rayhit::PlaneError) -> rh_status {
        use rayhit::PlaneError as E;
        match error {
            E::NormalNotFinite => RH_ERR_PLANE_NORMAL_NOT_FINITE,
            E::NormalZero => RH_ERR_PLANE_NORMAL_ZERO,
            E::OffsetNotFinite => RH_ERR_PLANE_OFFSET_NOT_FINITE,
            E::OffsetTooFar => RH_ERR_PLANE_OFFSET_TOO_FAR,
            E::NormalSkewed => RH_ERR_PLANE_NORMAL_SKEWED,
        }
    }
}

/// Each of rayhit's triangle errors has its status (no wildcard, as above).
/// The vertex a `VertexNotFinite` or `VertexTooFar` names is not part of
/// the status: the vertices are checked in order, so it is the first bad
/// one.
#[cfg(feature = "triangle")]
impl From<rayhit::TriangleError> for rh_status {
    fn from(error: rayhit::TriangleError) -> rh_status {
        use rayhit::TriangleError as E;
        match error {
            E::VertexNotFinite(_) => RH_ERR_TRIANGLE_VERTEX_NOT_FINITE,
            E::VertexTooFar(_) => RH_ERR_TRIANGLE_VERTEX_TOO_FAR,
            E::RepeatedVertex => RH_ERR_TRIANGLE_REPEATED_VERTEX,
            E::TooSmall => RH_ERR_TRIANGLE_TOO_SMALL,
            E::Collinear => RH_ERR_TRIANGLE_COLLINEAR,
        }
    }
}

/// Each of rayhit's box errors has its status (no wildcard, as above).
#[cfg(feature = "box")]
impl From<rayhit::AabbError> for rh_status {
    fn from(error: rayhit::AabbError) -> rh_status {
        use rayhit::AabbError as E;
        match error {
            E::MinNotFinite => RH_ERR_BOX_MIN_NOT_FINITE,
            E::MaxNotFinite => RH_ERR_BOX_MAX_NOT_FINITE,
            E::TooFar => RH_ERR_BOX_TOO_FAR,
            E::Inverted => RH_ERR_BOX_INVERTED,
        }
    }
}

/// Each of rayhit's slab errors has its status, the face planes' errors
/// included (no wildcard at either level, as above). Which face a plane
/// error came from is not part of the status: the `hi` face is checked
/// before the `lo` face.
#[cfg(feature = "slab")]
impl From<rayhit::SlabError> for rh_status {
    fn from(error: rayhit::SlabError) -> rh_status {
        use rayhit::PlaneError as P;
        use rayhit::SlabError as E;
        match error {
            E::Inverted => RH_ERR_SLAB_INVERTED,
            E::Plane(plane) => match plane {
                P::NormalNotFinite => RH_ERR_SLAB_NORMAL_NOT_FINITE,
                P::NormalZero => RH_ERR_SLAB_NORMAL_ZERO,
                P::OffsetNotFinite => RH_ERR_SLAB_BOUND_NOT_FINITE,
                P::OffsetTooFar => RH_ERR_SLAB_FACE_TOO_FAR,
                P::NormalSkewed => RH_ERR_SLAB_NORMAL_SKEWED,
            },
        }
    }
}

/// Each of rayhit's instance errors that an oriented box can give has its
/// status (no wildcard, as above). A non-finite matrix can only come from
/// half extents whose product with the rotation overflows, so it is a size
/// out of range, as is a matrix or inverse beyond `MAX_SCALE`.
#[cfg(feature = "oriented_box")]
impl From<rayhit::InstanceError> for rh_status {
    fn from(error: rayhit::InstanceError) -> rh_status {
        use rayhit::InstanceError as E;
        match error {
            E::TranslationNotFinite => RH_ERR_ORIENTED_BOX_CENTRE_NOT_FINITE,
            E::HalfExtentsInvalid => RH_ERR_ORIENTED_BOX_HALF_EXTENTS_INVALID,
            E::RotationNotUnit => RH_ERR_ORIENTED_BOX_ROTATION_NOT_UNIT,
            E::TranslationTooFar => RH_ERR_ORIENTED_BOX_CENTRE_TOO_FAR,
            E::LinearNotFinite | E::ScaleOutOfRange => RH_ERR_ORIENTED_BOX_SIZE_OUT_OF_RANGE,
            E::NotInvertible => RH_ERR_ORIENTED_BOX_NOT_INVERTIBLE,
            E::IllConditioned => RH_ERR_ORIENTED_BOX_ILL_CONDITIONED,
        }
    }
}

/// Each of rayhit's polygon errors has its status (no wildcard, as above);
/// the vertex index an error carries is not part of it.
#[cfg(feature = "polygon")]
impl From<rayhit::PolygonError> for rh_status {
    fn from(error: rayhit::PolygonError) -> rh_status {
        use rayhit::PolygonError as E;
        match error {
            E::TooFewVertices => RH_ERR_POLYGON_TOO_FEW_VERTICES,
            E::TooManyVertices => RH_ERR_POLYGON_TOO_MANY_VERTICES,
            E::VertexNotFinite(_) => RH_ERR_POLYGON_VERTEX_NOT_FINITE,
            E::VertexTooFar(_) => RH_ERR_POLYGON_VERTEX_TOO_FAR,
            E::RepeatedVertex(_) => RH_ERR_POLYGON_REPEATED_VERTEX,
            E::TooSmall => RH_ERR_POLYGON_TOO_SMALL,
            E::Degenerate => RH_ERR_POLYGON_DEGENERATE,
            E::NotPlanar(_) => RH_ERR_POLYGON_NOT_PLANAR,
        }
    }
}

/// Each of rayhit's polyhedron errors has its status (no wildcard, as
/// above). Bounds that are not finite and ordered come only from a record
/// that the build calls did not write: `RH_ERR_POLYHEDRON_NOT_BUILT`.
#[cfg(feature = "polyhedron")]
impl From<rayhit::PolyhedronError> for rh_status {
    fn from(error: rayhit::PolyhedronError) -> rh_status {
        use rayhit::PolyhedronError as E;
        match error {
            E::TooManyPlanes { .. } => RH_ERR_POLYHEDRON_TOO_MANY_PLANES,
            E::NotFinite { .. } => RH_ERR_POLYHEDRON_NOT_FINITE,
            E::NormalZero { .. } => RH_ERR_POLYHEDRON_NORMAL_ZERO,
            E::NormalSkewed { .. } => RH_ERR_POLYHEDRON_NORMAL_SKEWED,
            E::TooFar { .. } => RH_ERR_POLYHEDRON_TOO_FAR,
            E::Unbounded => RH_ERR_POLYHEDRON_UNBOUNDED,
            E::Empty => RH_ERR_POLYHEDRON_EMPTY,
            E::TooFewPoints => RH_ERR_POLYHEDRON_TOO_FEW_POINTS,
            E::RepeatedPoint { .. } => RH_ERR_POLYHEDRON_REPEATED_POINT,
            E::Coplanar => RH_ERR_POLYHEDRON_COPLANAR,
            E::BoundsInvalid => RH_ERR_POLYHEDRON_NOT_BUILT,
        }
    }
}

/// Each of rayhit's mesh errors has its status: a bad triangle's is the
/// triangle's (no wildcard, as above).
#[cfg(feature = "triangle")]
impl From<rayhit::MeshError> for rh_status {
    fn from(error: rayhit::MeshError) -> rh_status {
        match error {
            rayhit::MeshError::IndexOutOfRange { .. } => RH_ERR_MESH_INDEX_OUT_OF_RANGE,
            rayhit::MeshError::Triangle { error, .. } => error.into(),
        }
    }
}

/// Each of rayhit's CSG errors has its status (no wildcard, as above).
/// The C calls check the step count before rayhit sees the program, and
/// their stack of span lists is as deep as the program is long, so
/// `TooManySteps` and `TooDeep` cannot reach C; they map to the status of
/// a program too long.
#[cfg(feature = "csg")]
impl From<rayhit::CsgError> for rh_status {
    fn from(error: rayhit::CsgError) -> rh_status {
        use rayhit::CsgError as E;
        match error {
            E::Empty => RH_ERR_CSG_EMPTY,
            E::TooManySteps { .. } | E::TooDeep { .. } => RH_ERR_CSG_TOO_MANY_STEPS,
            E::MissingOperand { .. } => RH_ERR_CSG_MISSING_OPERAND,
            E::Unfinished { .. } => RH_ERR_CSG_UNFINISHED,
        }
    }
}
