/*
 * The checks shared by the C host test and the C firmware (see checks.h).
 *
 * Expected statuses come from the header's documentation, not from the
 * library: each bad input below names the status the header promises for
 * it, and the order of the checks is tested by inputs with two faults.
 * Expected answers come from rayhit's Rust API through the vectors, and a
 * few exact ones (the README's) are written out.
 */
#include "checks.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* The layout the header promises, on every target. */
_Static_assert(sizeof(rh_vec3) == 12, "rh_vec3 is 12 bytes");
_Static_assert(sizeof(rh_ray) == 24, "rh_ray is 24 bytes");
_Static_assert(sizeof(rh_sphere) == 16, "rh_sphere is 16 bytes");
_Static_assert(sizeof(rh_plane) == 16, "rh_plane is 16 bytes");
_Static_assert(sizeof(rh_triangle) == 36, "rh_triangle is 36 bytes");
_Static_assert(sizeof(rh_box) == 24, "rh_box is 24 bytes");
_Static_assert(sizeof(rh_slab) == 20, "rh_slab is 20 bytes");
_Static_assert(sizeof(rh_quat) == 16, "rh_quat is 16 bytes");
_Static_assert(sizeof(rh_oriented_box) == 40, "rh_oriented_box is 40 bytes");
_Static_assert(offsetof(rh_oriented_box, rotation) == 24, "rh_oriented_box.rotation at 24");
_Static_assert(sizeof(rh_polyhedron) == 544, "rh_polyhedron is 544 bytes");
_Static_assert(offsetof(rh_polyhedron, planes) == 8 &&
                   offsetof(rh_polyhedron, bounds) == 8 + 16 * RH_MAX_POLYHEDRON_PLANES,
               "rh_polyhedron: count, seal, planes, bounds");
_Static_assert(_Alignof(rh_polyhedron) == 4, "rh_polyhedron is 4-byte aligned");
_Static_assert(sizeof(rh_box) <= sizeof(rh_shape_data) &&
                   sizeof(rh_triangle) <= sizeof(rh_shape_data) &&
                   sizeof(rh_slab) <= sizeof(rh_shape_data) &&
                   sizeof(rh_oriented_box) <= sizeof(rh_shape_data),
               "the new families fit in the payload");
_Static_assert(RH_SHAPE_SPHERE == 1 && RH_SHAPE_PLANE == 2 && RH_SHAPE_TRIANGLE == 3 &&
                   RH_SHAPE_BOX == 4 && RH_SHAPE_SLAB == 5 && RH_SHAPE_ORIENTED_BOX == 6,
               "the tags");
_Static_assert(RH_FAMILY_POLYGON == 7 && RH_FAMILY_POLYHEDRON == 8 && RH_FAMILY_CSG == 9,
               "the families by pointer");
_Static_assert(RH_CSG_LEAF == 1 && RH_CSG_UNION == 2 && RH_CSG_INTERSECTION == 3 &&
                   RH_CSG_DIFFERENCE == 4,
               "the CSG step operators");
_Static_assert(RH_MAX_CSG_STEPS == 16 && RH_MAX_CSG_LEAVES == 8, "the CSG limits");
_Static_assert(RH_MAX_CSG_STEPS == 2 * RH_MAX_CSG_LEAVES,
               "the CSG steps: a program of every leaf and its operators, and one to spare");
_Static_assert(sizeof(rh_csg_step) == 8 && offsetof(rh_csg_step, leaf) == 4 &&
                   _Alignof(rh_csg_step) == 4,
               "rh_csg_step is {op, leaf}, 8 bytes");
_Static_assert(RH_MAX_POLYGON_VERTICES == 65536 && RH_MAX_MESH_VERTICES == 1048576 &&
                   RH_MAX_POLYHEDRON_PLANES == 32 && RH_MAX_HULL_POINTS == 64,
               "the limits of the calls by pointer");
_Static_assert(sizeof(rh_shape_data) == 4 * RH_SHAPE_PAYLOAD_WORDS, "payload size");
_Static_assert(sizeof(rh_shape) == 56, "rh_shape is 56 bytes");
_Static_assert(offsetof(rh_shape, data) == 8, "payload at offset 8");
_Static_assert(_Alignof(rh_shape) == 4, "rh_shape is 4-byte aligned");
_Static_assert(sizeof(rh_hit) == 40, "rh_hit is 40 bytes");
_Static_assert(offsetof(rh_hit, point) == 4, "rh_hit.point at 4");
_Static_assert(offsetof(rh_hit, normal) == 16, "rh_hit.normal at 16");
_Static_assert(offsetof(rh_hit, error) == 28, "rh_hit.error at 28");
_Static_assert(offsetof(rh_hit, shape) == 32, "rh_hit.shape at 32");
_Static_assert(offsetof(rh_hit, entering) == 36, "rh_hit.entering at 36");
_Static_assert(sizeof(rh_status) == 4, "rh_status is a uint32_t");
_Static_assert(RH_OK == 0 && RH_MISS == 1, "the answers are 0 and 1");
_Static_assert(RH_MAX_SHAPES == 1024, "RH_MAX_SHAPES is 1024");

/* At most this many failures are printed; all are counted. */
#define MAX_REPORTS 30

static unsigned long reports;

static void tally(rh_tally *t, int ok, int line, const char *what, const char *detail)
{
    if (ok) {
        t->passed++;
        return;
    }
    t->failed++;
    if (reports++ < MAX_REPORTS) {
        printf("FAIL checks.c:%d: %s%s%s\n", line, what, detail[0] ? ": " : "", detail);
    }
}

/* A status check: `got` must be `want`. */
#define STATUS(t, got, want, what) status_is((t), __LINE__, (got), (want), (what))

static void status_is(rh_tally *t, int line, rh_status got, rh_status want, const char *what)
{
    char detail[160];
    detail[0] = '\0';
    if (got != want) {
        snprintf(detail, sizeof detail, "got %s (%lu), want %s", rh_status_name(got),
                 (unsigned long)got, rh_status_name(want));
    }
    tally(t, got == want, line, what, detail);
}

#define CHECK(t, cond, what) tally((t), (cond) != 0, __LINE__, (what), "")

/* ---- values ----------------------------------------------------------- */

static float from_bits(uint32_t bits)
{
    float x;
    memcpy(&x, &bits, sizeof x);
    return x;
}

static uint32_t to_bits(float x)
{
    uint32_t bits;
    memcpy(&bits, &x, sizeof bits);
    return bits;
}

/* 2^40, rayhit's MAX_COORD, and the next power of two past it. */
#define MAX_COORD 1099511627776.0f
#define PAST_MAX_COORD 2199023255552.0f

static int has_family(uint32_t tag)
{
    return tag < 32 && ((RH_TEST_FAMILIES >> tag) & 1u) != 0;
}

/* `status`, or RH_ERR_NOT_COMPILED_IN if the family `tag` is left out: for
 * the statuses decided at or after the family check. */
static rh_status in_family(uint32_t tag, rh_status status)
{
    return has_family(tag) ? status : RH_ERR_NOT_COMPILED_IN;
}

static rh_ray ray_of(float ox, float oy, float oz, float dx, float dy, float dz)
{
    rh_ray r;
    r.origin.x = ox;
    r.origin.y = oy;
    r.origin.z = oz;
    r.direction.x = dx;
    r.direction.y = dy;
    r.direction.z = dz;
    return r;
}

static rh_sphere sphere_of(float cx, float cy, float cz, float radius)
{
    rh_sphere s;
    s.centre.x = cx;
    s.centre.y = cy;
    s.centre.z = cz;
    s.radius = radius;
    return s;
}

static rh_plane plane_of(float a, float b, float c, float d)
{
    rh_plane p;
    p.a = a;
    p.b = b;
    p.c = c;
    p.d = d;
    return p;
}

static rh_vec3 vec_of(float x, float y, float z)
{
    rh_vec3 v;
    v.x = x;
    v.y = y;
    v.z = z;
    return v;
}

static rh_triangle triangle_of(rh_vec3 v0, rh_vec3 v1, rh_vec3 v2)
{
    rh_triangle tri;
    tri.v0 = v0;
    tri.v1 = v1;
    tri.v2 = v2;
    return tri;
}

static rh_box box_of(float x0, float y0, float z0, float x1, float y1, float z1)
{
    rh_box b;
    b.min = vec_of(x0, y0, z0);
    b.max = vec_of(x1, y1, z1);
    return b;
}

static rh_slab slab_of(float a, float b, float c, float lo, float hi)
{
    rh_slab s;
    s.normal = vec_of(a, b, c);
    s.lo = lo;
    s.hi = hi;
    return s;
}

static rh_oriented_box oriented_box_of(rh_vec3 centre, rh_vec3 half_extents, float qx, float qy,
                                       float qz, float qw)
{
    rh_oriented_box b;
    b.centre = centre;
    b.half_extents = half_extents;
    b.rotation.x = qx;
    b.rotation.y = qy;
    b.rotation.z = qz;
    b.rotation.w = qw;
    return b;
}

/* Records as C programs write them: zero-filled, then the named member. */
static rh_shape sphere_record(rh_sphere s)
{
    rh_shape shape;
    memset(&shape, 0, sizeof shape);
    shape.tag = RH_SHAPE_SPHERE;
    shape.data.sphere = s;
    return shape;
}

static rh_shape plane_record(rh_plane p, uint32_t flags)
{
    rh_shape shape;
    memset(&shape, 0, sizeof shape);
    shape.tag = RH_SHAPE_PLANE;
    shape.flags = flags;
    shape.data.plane = p;
    return shape;
}

static rh_shape triangle_record(rh_triangle tri, uint32_t flags)
{
    rh_shape shape;
    memset(&shape, 0, sizeof shape);
    shape.tag = RH_SHAPE_TRIANGLE;
    shape.flags = flags;
    shape.data.triangle = tri;
    return shape;
}

static rh_shape box_record(rh_box b)
{
    rh_shape shape;
    memset(&shape, 0, sizeof shape);
    shape.tag = RH_SHAPE_BOX;
    shape.data.box = b;
    return shape;
}

static rh_shape slab_record(rh_slab slab)
{
    rh_shape shape;
    memset(&shape, 0, sizeof shape);
    shape.tag = RH_SHAPE_SLAB;
    shape.data.slab = slab;
    return shape;
}

static rh_shape oriented_box_record(rh_oriented_box b)
{
    rh_shape shape;
    memset(&shape, 0, sizeof shape);
    shape.tag = RH_SHAPE_ORIENTED_BOX;
    shape.data.oriented_box = b;
    return shape;
}

/* The triangle (0, 0, 10) (4, 0, 10) (0, 4, 10), its normal +z. */
static rh_triangle screen(void)
{
    return triangle_of(vec_of(0.0f, 0.0f, 10.0f), vec_of(4.0f, 0.0f, 10.0f),
                       vec_of(0.0f, 4.0f, 10.0f));
}

static rh_shape tagged(uint32_t tag, uint32_t flags)
{
    rh_shape shape = sphere_record(sphere_of(0.0f, 0.0f, 10.0f, 2.0f));
    shape.tag = tag;
    shape.flags = flags;
    return shape;
}

/* ---- calls that must leave *out_hit alone unless RH_OK ------------------- */

/* Fills a hit with 0xA5 bytes: any write shows. By memset and byte by byte,
 * not by struct assignment, which need not copy the padding after
 * `entering`. */
#define SENTINEL 0xA5

static void fill_sentinel(rh_hit *h)
{
    memset(h, SENTINEL, sizeof *h);
}

static int untouched(const rh_hit *h)
{
    const unsigned char *b = (const unsigned char *)h;
    for (size_t i = 0; i < sizeof *h; i++) {
        if (b[i] != SENTINEL) {
            return 0;
        }
    }
    return 1;
}

/* rh_intersect with a sentinel output: the status, and (for any status
 * but RH_OK) that nothing was written. */
static rh_status intersect(rh_tally *t, const rh_shape *shapes, size_t count, const rh_ray *ray,
                           float t_min, float t_max, rh_hit *out)
{
    rh_hit local;
    fill_sentinel(&local);
    rh_status s = rh_intersect(shapes, count, ray, t_min, t_max, &local);
    if (s != RH_OK) {
        CHECK(t, untouched(&local), "rh_intersect wrote *out_hit without returning RH_OK");
    }
    if (out) {
        *out = local;
    }
    return s;
}

static rh_status sphere_intersect(rh_tally *t, const rh_sphere *sphere, const rh_ray *ray,
                                  float t_min, float t_max, rh_hit *out)
{
    rh_hit local;
    fill_sentinel(&local);
    rh_status s = rh_sphere_intersect(sphere, ray, t_min, t_max, &local);
    if (s != RH_OK) {
        CHECK(t, untouched(&local), "rh_sphere_intersect wrote *out_hit without RH_OK");
    }
    if (out) {
        *out = local;
    }
    return s;
}

static rh_status plane_intersect(rh_tally *t, const rh_plane *plane, uint32_t flags,
                                 const rh_ray *ray, float t_min, float t_max, rh_hit *out)
{
    rh_hit local;
    fill_sentinel(&local);
    rh_status s = rh_plane_intersect(plane, flags, ray, t_min, t_max, &local);
    if (s != RH_OK) {
        CHECK(t, untouched(&local), "rh_plane_intersect wrote *out_hit without RH_OK");
    }
    if (out) {
        *out = local;
    }
    return s;
}

static rh_status triangle_intersect(rh_tally *t, const rh_triangle *tri, uint32_t flags,
                                    const rh_ray *ray, float t_min, float t_max, rh_hit *out)
{
    rh_hit local;
    fill_sentinel(&local);
    rh_status s = rh_triangle_intersect(tri, flags, ray, t_min, t_max, &local);
    if (s != RH_OK) {
        CHECK(t, untouched(&local), "rh_triangle_intersect wrote *out_hit without RH_OK");
    }
    if (out) {
        *out = local;
    }
    return s;
}

static rh_status box_intersect(rh_tally *t, const rh_box *b, const rh_ray *ray, float t_min,
                               float t_max, rh_hit *out)
{
    rh_hit local;
    fill_sentinel(&local);
    rh_status s = rh_box_intersect(b, ray, t_min, t_max, &local);
    if (s != RH_OK) {
        CHECK(t, untouched(&local), "rh_box_intersect wrote *out_hit without RH_OK");
    }
    if (out) {
        *out = local;
    }
    return s;
}

static rh_status slab_intersect(rh_tally *t, const rh_slab *slab, const rh_ray *ray, float t_min,
                                float t_max, rh_hit *out)
{
    rh_hit local;
    fill_sentinel(&local);
    rh_status s = rh_slab_intersect(slab, ray, t_min, t_max, &local);
    if (s != RH_OK) {
        CHECK(t, untouched(&local), "rh_slab_intersect wrote *out_hit without RH_OK");
    }
    if (out) {
        *out = local;
    }
    return s;
}

static rh_status oriented_box_intersect(rh_tally *t, const rh_oriented_box *b, const rh_ray *ray,
                                        float t_min, float t_max, rh_hit *out)
{
    rh_hit local;
    fill_sentinel(&local);
    rh_status s = rh_oriented_box_intersect(b, ray, t_min, t_max, &local);
    if (s != RH_OK) {
        CHECK(t, untouched(&local), "rh_oriented_box_intersect wrote *out_hit without RH_OK");
    }
    if (out) {
        *out = local;
    }
    return s;
}

static rh_status polygon_intersect(rh_tally *t, const rh_vec3 *vertices, size_t count,
                                   uint32_t flags, const rh_ray *ray, float t_min, float t_max,
                                   rh_hit *out)
{
    rh_hit local;
    fill_sentinel(&local);
    rh_status s = rh_polygon_intersect(vertices, count, flags, ray, t_min, t_max, &local);
    if (s != RH_OK) {
        CHECK(t, untouched(&local), "rh_polygon_intersect wrote *out_hit without RH_OK");
    }
    if (out) {
        *out = local;
    }
    return s;
}

static rh_status mesh_intersect(rh_tally *t, const rh_vec3 *vertices, size_t vertex_count,
                                const uint32_t *indices, size_t triangle_count, uint32_t flags,
                                const rh_ray *ray, float t_min, float t_max, rh_hit *out)
{
    rh_hit local;
    fill_sentinel(&local);
    rh_status s = rh_mesh_intersect(vertices, vertex_count, indices, triangle_count, flags, ray,
                                    t_min, t_max, &local);
    if (s != RH_OK) {
        CHECK(t, untouched(&local), "rh_mesh_intersect wrote *out_hit without RH_OK");
    }
    if (out) {
        *out = local;
    }
    return s;
}

static rh_status polyhedron_intersect(rh_tally *t, const rh_polyhedron *p, const rh_ray *ray,
                                      float t_min, float t_max, rh_hit *out)
{
    rh_hit local;
    fill_sentinel(&local);
    rh_status s = rh_polyhedron_intersect(p, ray, t_min, t_max, &local);
    if (s != RH_OK) {
        CHECK(t, untouched(&local), "rh_polyhedron_intersect wrote *out_hit without RH_OK");
    }
    if (out) {
        *out = local;
    }
    return s;
}

/* Every query function on one shape record, which must give `want`. */
static void every_query(rh_tally *t, const rh_shape *shape, const rh_ray *ray, float t_min,
                        float t_max, rh_status want, const char *what)
{
    STATUS(t, intersect(t, shape, 1, ray, t_min, t_max, NULL), want, what);
    STATUS(t, rh_any_hit(shape, 1, ray, t_min, t_max), want, what);
    if (shape->tag == RH_SHAPE_SPHERE && shape->flags == 0) {
        STATUS(t, sphere_intersect(t, &shape->data.sphere, ray, t_min, t_max, NULL), want, what);
    }
    if (shape->tag == RH_SHAPE_PLANE) {
        STATUS(t, plane_intersect(t, &shape->data.plane, shape->flags, ray, t_min, t_max, NULL),
               want, what);
    }
    if (shape->tag == RH_SHAPE_TRIANGLE) {
        STATUS(t,
               triangle_intersect(t, &shape->data.triangle, shape->flags, ray, t_min, t_max,
                                  NULL),
               want, what);
    }
    if (shape->tag == RH_SHAPE_BOX && shape->flags == 0) {
        STATUS(t, box_intersect(t, &shape->data.box, ray, t_min, t_max, NULL), want, what);
    }
    if (shape->tag == RH_SHAPE_SLAB && shape->flags == 0) {
        STATUS(t, slab_intersect(t, &shape->data.slab, ray, t_min, t_max, NULL), want, what);
    }
    if (shape->tag == RH_SHAPE_ORIENTED_BOX && shape->flags == 0) {
        STATUS(t, oriented_box_intersect(t, &shape->data.oriented_box, ray, t_min, t_max, NULL),
               want, what);
    }
}

/* A bad record: every query refuses it, after the pointer, range and ray
 * checks, and so does rh_shape_check. */
static void bad_record(rh_tally *t, rh_shape shape, rh_status want, const char *what)
{
    rh_ray ray = ray_of(0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 1.0f);
    every_query(t, &shape, &ray, 0.0f, INFINITY, want, what);
    STATUS(t, rh_shape_check(&shape), want, what);
    /* The range and the ray are refused before the shape. */
    every_query(t, &shape, &ray, NAN, INFINITY, RH_ERR_RANGE_NAN, what);
    rh_ray bad = ray_of(0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f);
    every_query(t, &shape, &bad, 0.0f, INFINITY, RH_ERR_RAY_DIRECTION_ZERO, what);
}

/* ---- the checks ----------------------------------------------------------- */

static void check_names(rh_tally *t)
{
    static const struct {
        rh_status status;
        uint32_t value;
        const char *name;
    } names[] = {
        {RH_OK, 0, "RH_OK"},
        {RH_MISS, 1, "RH_MISS"},
        {RH_ERR_NULL_POINTER, 2, "RH_ERR_NULL_POINTER"},
        {RH_ERR_MISALIGNED, 3, "RH_ERR_MISALIGNED"},
        {RH_ERR_TOO_MANY_SHAPES, 4, "RH_ERR_TOO_MANY_SHAPES"},
        {RH_ERR_RANGE_NAN, 5, "RH_ERR_RANGE_NAN"},
        {RH_ERR_RANGE_EMPTY, 6, "RH_ERR_RANGE_EMPTY"},
        {RH_ERR_RAY_ORIGIN_NOT_FINITE, 16, "RH_ERR_RAY_ORIGIN_NOT_FINITE"},
        {RH_ERR_RAY_ORIGIN_TOO_FAR, 17, "RH_ERR_RAY_ORIGIN_TOO_FAR"},
        {RH_ERR_RAY_DIRECTION_NOT_FINITE, 18, "RH_ERR_RAY_DIRECTION_NOT_FINITE"},
        {RH_ERR_RAY_DIRECTION_ZERO, 19, "RH_ERR_RAY_DIRECTION_ZERO"},
        {RH_ERR_UNKNOWN_TAG, 32, "RH_ERR_UNKNOWN_TAG"},
        {RH_ERR_NOT_COMPILED_IN, 33, "RH_ERR_NOT_COMPILED_IN"},
        {RH_ERR_BAD_FLAGS, 34, "RH_ERR_BAD_FLAGS"},
        {RH_ERR_SPHERE_CENTRE_NOT_FINITE, 48, "RH_ERR_SPHERE_CENTRE_NOT_FINITE"},
        {RH_ERR_SPHERE_CENTRE_TOO_FAR, 49, "RH_ERR_SPHERE_CENTRE_TOO_FAR"},
        {RH_ERR_SPHERE_RADIUS_NOT_FINITE, 50, "RH_ERR_SPHERE_RADIUS_NOT_FINITE"},
        {RH_ERR_SPHERE_RADIUS_NOT_POSITIVE, 51, "RH_ERR_SPHERE_RADIUS_NOT_POSITIVE"},
        {RH_ERR_SPHERE_RADIUS_TOO_SMALL, 52, "RH_ERR_SPHERE_RADIUS_TOO_SMALL"},
        {RH_ERR_SPHERE_RADIUS_TOO_LARGE, 53, "RH_ERR_SPHERE_RADIUS_TOO_LARGE"},
        {RH_ERR_PLANE_NORMAL_NOT_FINITE, 64, "RH_ERR_PLANE_NORMAL_NOT_FINITE"},
        {RH_ERR_PLANE_NORMAL_ZERO, 65, "RH_ERR_PLANE_NORMAL_ZERO"},
        {RH_ERR_PLANE_OFFSET_NOT_FINITE, 66, "RH_ERR_PLANE_OFFSET_NOT_FINITE"},
        {RH_ERR_PLANE_OFFSET_TOO_FAR, 67, "RH_ERR_PLANE_OFFSET_TOO_FAR"},
        {RH_ERR_PLANE_NORMAL_SKEWED, 68, "RH_ERR_PLANE_NORMAL_SKEWED"},
        {RH_ERR_TRIANGLE_VERTEX_NOT_FINITE, 80, "RH_ERR_TRIANGLE_VERTEX_NOT_FINITE"},
        {RH_ERR_TRIANGLE_VERTEX_TOO_FAR, 81, "RH_ERR_TRIANGLE_VERTEX_TOO_FAR"},
        {RH_ERR_TRIANGLE_REPEATED_VERTEX, 82, "RH_ERR_TRIANGLE_REPEATED_VERTEX"},
        {RH_ERR_TRIANGLE_TOO_SMALL, 83, "RH_ERR_TRIANGLE_TOO_SMALL"},
        {RH_ERR_TRIANGLE_COLLINEAR, 84, "RH_ERR_TRIANGLE_COLLINEAR"},
        {RH_ERR_BOX_MIN_NOT_FINITE, 96, "RH_ERR_BOX_MIN_NOT_FINITE"},
        {RH_ERR_BOX_MAX_NOT_FINITE, 97, "RH_ERR_BOX_MAX_NOT_FINITE"},
        {RH_ERR_BOX_TOO_FAR, 98, "RH_ERR_BOX_TOO_FAR"},
        {RH_ERR_BOX_INVERTED, 99, "RH_ERR_BOX_INVERTED"},
        {RH_ERR_SLAB_NORMAL_NOT_FINITE, 112, "RH_ERR_SLAB_NORMAL_NOT_FINITE"},
        {RH_ERR_SLAB_NORMAL_ZERO, 113, "RH_ERR_SLAB_NORMAL_ZERO"},
        {RH_ERR_SLAB_BOUND_NOT_FINITE, 114, "RH_ERR_SLAB_BOUND_NOT_FINITE"},
        {RH_ERR_SLAB_FACE_TOO_FAR, 115, "RH_ERR_SLAB_FACE_TOO_FAR"},
        {RH_ERR_SLAB_NORMAL_SKEWED, 116, "RH_ERR_SLAB_NORMAL_SKEWED"},
        {RH_ERR_SLAB_INVERTED, 117, "RH_ERR_SLAB_INVERTED"},
        {RH_ERR_ORIENTED_BOX_CENTRE_NOT_FINITE, 128, "RH_ERR_ORIENTED_BOX_CENTRE_NOT_FINITE"},
        {RH_ERR_ORIENTED_BOX_HALF_EXTENTS_INVALID, 129,
         "RH_ERR_ORIENTED_BOX_HALF_EXTENTS_INVALID"},
        {RH_ERR_ORIENTED_BOX_ROTATION_NOT_UNIT, 130, "RH_ERR_ORIENTED_BOX_ROTATION_NOT_UNIT"},
        {RH_ERR_ORIENTED_BOX_CENTRE_TOO_FAR, 131, "RH_ERR_ORIENTED_BOX_CENTRE_TOO_FAR"},
        {RH_ERR_ORIENTED_BOX_SIZE_OUT_OF_RANGE, 132, "RH_ERR_ORIENTED_BOX_SIZE_OUT_OF_RANGE"},
        {RH_ERR_ORIENTED_BOX_NOT_INVERTIBLE, 133, "RH_ERR_ORIENTED_BOX_NOT_INVERTIBLE"},
        {RH_ERR_ORIENTED_BOX_ILL_CONDITIONED, 134, "RH_ERR_ORIENTED_BOX_ILL_CONDITIONED"},
        {RH_ERR_POLYGON_TOO_FEW_VERTICES, 144, "RH_ERR_POLYGON_TOO_FEW_VERTICES"},
        {RH_ERR_POLYGON_TOO_MANY_VERTICES, 145, "RH_ERR_POLYGON_TOO_MANY_VERTICES"},
        {RH_ERR_POLYGON_VERTEX_NOT_FINITE, 146, "RH_ERR_POLYGON_VERTEX_NOT_FINITE"},
        {RH_ERR_POLYGON_VERTEX_TOO_FAR, 147, "RH_ERR_POLYGON_VERTEX_TOO_FAR"},
        {RH_ERR_POLYGON_REPEATED_VERTEX, 148, "RH_ERR_POLYGON_REPEATED_VERTEX"},
        {RH_ERR_POLYGON_TOO_SMALL, 149, "RH_ERR_POLYGON_TOO_SMALL"},
        {RH_ERR_POLYGON_DEGENERATE, 150, "RH_ERR_POLYGON_DEGENERATE"},
        {RH_ERR_POLYGON_NOT_PLANAR, 151, "RH_ERR_POLYGON_NOT_PLANAR"},
        {RH_ERR_POLYHEDRON_TOO_MANY_PLANES, 160, "RH_ERR_POLYHEDRON_TOO_MANY_PLANES"},
        {RH_ERR_POLYHEDRON_NOT_FINITE, 161, "RH_ERR_POLYHEDRON_NOT_FINITE"},
        {RH_ERR_POLYHEDRON_NORMAL_ZERO, 162, "RH_ERR_POLYHEDRON_NORMAL_ZERO"},
        {RH_ERR_POLYHEDRON_NORMAL_SKEWED, 163, "RH_ERR_POLYHEDRON_NORMAL_SKEWED"},
        {RH_ERR_POLYHEDRON_TOO_FAR, 164, "RH_ERR_POLYHEDRON_TOO_FAR"},
        {RH_ERR_POLYHEDRON_UNBOUNDED, 165, "RH_ERR_POLYHEDRON_UNBOUNDED"},
        {RH_ERR_POLYHEDRON_EMPTY, 166, "RH_ERR_POLYHEDRON_EMPTY"},
        {RH_ERR_POLYHEDRON_TOO_FEW_POINTS, 167, "RH_ERR_POLYHEDRON_TOO_FEW_POINTS"},
        {RH_ERR_POLYHEDRON_REPEATED_POINT, 168, "RH_ERR_POLYHEDRON_REPEATED_POINT"},
        {RH_ERR_POLYHEDRON_COPLANAR, 169, "RH_ERR_POLYHEDRON_COPLANAR"},
        {RH_ERR_POLYHEDRON_TOO_MANY_POINTS, 170, "RH_ERR_POLYHEDRON_TOO_MANY_POINTS"},
        {RH_ERR_POLYHEDRON_NOT_BUILT, 171, "RH_ERR_POLYHEDRON_NOT_BUILT"},
        {RH_ERR_MESH_INDEX_OUT_OF_RANGE, 176, "RH_ERR_MESH_INDEX_OUT_OF_RANGE"},
        {RH_ERR_MESH_TOO_MANY_VERTICES, 177, "RH_ERR_MESH_TOO_MANY_VERTICES"},
        {RH_ERR_CSG_EMPTY, 192, "RH_ERR_CSG_EMPTY"},
        {RH_ERR_CSG_TOO_MANY_STEPS, 193, "RH_ERR_CSG_TOO_MANY_STEPS"},
        {RH_ERR_CSG_UNKNOWN_STEP, 194, "RH_ERR_CSG_UNKNOWN_STEP"},
        {RH_ERR_CSG_LEAF_OUT_OF_RANGE, 195, "RH_ERR_CSG_LEAF_OUT_OF_RANGE"},
        {RH_ERR_CSG_TOO_MANY_LEAVES, 196, "RH_ERR_CSG_TOO_MANY_LEAVES"},
        {RH_ERR_CSG_NOT_A_SOLID, 197, "RH_ERR_CSG_NOT_A_SOLID"},
        {RH_ERR_CSG_MISSING_OPERAND, 198, "RH_ERR_CSG_MISSING_OPERAND"},
        {RH_ERR_CSG_UNFINISHED, 199, "RH_ERR_CSG_UNFINISHED"},
    };
    size_t known = 0;
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        CHECK(t, (uint32_t)names[i].status == names[i].value, names[i].name);
        CHECK(t, strcmp(rh_status_name(names[i].value), names[i].name) == 0, names[i].name);
    }
    /* Every other value up to 255, and a few beyond, has no name. */
    for (uint32_t v = 0; v < 256; v++) {
        known += strcmp(rh_status_name(v), "RH_UNKNOWN_STATUS") != 0;
    }
    CHECK(t, known == sizeof names / sizeof names[0], "rh_status_name names only the statuses");
    CHECK(t, strcmp(rh_status_name(1000), "RH_UNKNOWN_STATUS") == 0, "rh_status_name(1000)");
    CHECK(t, strcmp(rh_status_name(UINT32_MAX), "RH_UNKNOWN_STATUS") == 0,
          "rh_status_name(UINT32_MAX)");
}

static void check_families(rh_tally *t)
{
    CHECK(t, rh_family_available(RH_SHAPE_SPHERE) == has_family(RH_SHAPE_SPHERE),
          "rh_family_available(RH_SHAPE_SPHERE) matches RH_TEST_FAMILIES");
    CHECK(t, rh_family_available(RH_SHAPE_PLANE) == has_family(RH_SHAPE_PLANE),
          "rh_family_available(RH_SHAPE_PLANE) matches RH_TEST_FAMILIES");
    CHECK(t, rh_family_available(RH_SHAPE_TRIANGLE) == has_family(RH_SHAPE_TRIANGLE),
          "rh_family_available(RH_SHAPE_TRIANGLE) matches RH_TEST_FAMILIES");
    CHECK(t, rh_family_available(RH_SHAPE_BOX) == has_family(RH_SHAPE_BOX),
          "rh_family_available(RH_SHAPE_BOX) matches RH_TEST_FAMILIES");
    CHECK(t, rh_family_available(RH_SHAPE_SLAB) == has_family(RH_SHAPE_SLAB),
          "rh_family_available(RH_SHAPE_SLAB) matches RH_TEST_FAMILIES");
    CHECK(t, rh_family_available(RH_SHAPE_ORIENTED_BOX) == has_family(RH_SHAPE_ORIENTED_BOX),
          "rh_family_available(RH_SHAPE_ORIENTED_BOX) matches RH_TEST_FAMILIES");
    CHECK(t, rh_family_available(RH_FAMILY_POLYGON) == has_family(RH_FAMILY_POLYGON),
          "rh_family_available(RH_FAMILY_POLYGON) matches RH_TEST_FAMILIES");
    CHECK(t, rh_family_available(RH_FAMILY_POLYHEDRON) == has_family(RH_FAMILY_POLYHEDRON),
          "rh_family_available(RH_FAMILY_POLYHEDRON) matches RH_TEST_FAMILIES");
    CHECK(t, rh_family_available(RH_FAMILY_CSG) == has_family(RH_FAMILY_CSG),
          "rh_family_available(RH_FAMILY_CSG) matches RH_TEST_FAMILIES");
    CHECK(t, !rh_family_available(0), "rh_family_available(0)");
    CHECK(t, !rh_family_available(10), "rh_family_available(10)");
    CHECK(t, !rh_family_available(32), "rh_family_available(32)");
    CHECK(t, !rh_family_available(UINT32_MAX), "rh_family_available(UINT32_MAX)");
}

/* The README's answers, exactly: a ball ahead, the ground below. */
static void check_exact_answers(rh_tally *t)
{
    rh_ray ahead = ray_of(0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 2.0f);
    rh_sphere ball = sphere_of(0.0f, 0.0f, 10.0f, 2.0f);
    rh_shape shapes[2];
    rh_hit h;
    rh_status want = in_family(RH_SHAPE_SPHERE, RH_OK);

    STATUS(t, sphere_intersect(t, &ball, &ahead, 0.0f, INFINITY, &h), want, "ball ahead");
    if (want == RH_OK) {
        CHECK(t, h.t == 8.0f && h.normal.x == 0.0f && h.normal.y == 0.0f &&
                     h.normal.z == -1.0f && h.entering && h.shape == 0,
              "ball ahead: t = 8, normal -z, entering");
        CHECK(t, h.point.x == 0.0f && h.point.y == 0.0f && h.point.z == 8.0f,
              "ball ahead: point (0, 0, 8)");
        CHECK(t, isfinite(h.error) && h.error >= 0.0f && h.error < 1e-5f, "ball ahead: error");
    }
    shapes[0] = sphere_record(ball);
    STATUS(t, intersect(t, shapes, 1, &ahead, 0.0f, INFINITY, &h), want, "ball ahead, array");
    if (want == RH_OK) {
        CHECK(t, h.t == 8.0f && h.entering && h.shape == 0, "ball ahead, array: t = 8");
    }
    /* The range is open: (0, 8) excludes the entry; (8, inf) finds the exit. */
    STATUS(t, sphere_intersect(t, &ball, &ahead, 0.0f, 8.0f, NULL),
           in_family(RH_SHAPE_SPHERE, RH_MISS), "ball ahead, range (0, 8)");
    STATUS(t, sphere_intersect(t, &ball, &ahead, 8.0f, INFINITY, &h), want,
           "ball ahead, range (8, inf)");
    if (want == RH_OK) {
        CHECK(t, h.t == 12.0f && h.normal.z == 1.0f && !h.entering, "ball exit: t = 12");
    }
    /* From the centre, the exit. */
    rh_ray inside = ray_of(0.0f, 0.0f, 10.0f, 0.0f, 0.0f, 1.0f);
    STATUS(t, sphere_intersect(t, &ball, &inside, 0.0f, INFINITY, &h), want, "from inside");
    if (want == RH_OK) {
        CHECK(t, h.t == 2.0f && !h.entering, "from inside: t = 2, leaving");
    }
    /* Pointing away: a miss, and no hit for the any-hit test either. */
    rh_ray away = ray_of(0.0f, 0.0f, 0.0f, 0.0f, 0.0f, -1.0f);
    STATUS(t, rh_any_hit(shapes, 1, &away, 0.0f, INFINITY), in_family(RH_SHAPE_SPHERE, RH_MISS),
           "ball behind: any hit");
    STATUS(t, rh_any_hit(shapes, 1, &ahead, 0.0f, INFINITY), want, "ball ahead: any hit");

    /* The ground y = 0 written 0x + 2y + 0z + 0: the normal is normalised. */
    rh_plane ground = plane_of(0.0f, 2.0f, 0.0f, 0.0f);
    rh_ray down = ray_of(1.0f, 3.0f, 0.0f, 0.0f, -1.0f, 0.0f);
    rh_ray up = ray_of(1.0f, -3.0f, 0.0f, 0.0f, 1.0f, 0.0f);
    rh_status plane_ok = in_family(RH_SHAPE_PLANE, RH_OK);
    STATUS(t, plane_intersect(t, &ground, 0, &down, 0.0f, INFINITY, &h), plane_ok, "ground");
    if (plane_ok == RH_OK) {
        CHECK(t, h.t == 3.0f && h.normal.x == 0.0f && h.normal.y == 1.0f && h.normal.z == 0.0f &&
                     h.entering,
              "ground: t = 3, normal +y, entering");
    }
    STATUS(t, plane_intersect(t, &ground, 0, &up, 0.0f, INFINITY, &h), plane_ok,
           "ground from below, two-sided");
    if (plane_ok == RH_OK) {
        CHECK(t, h.t == 3.0f && !h.entering, "ground from below: t = 3, leaving");
    }
    STATUS(t, plane_intersect(t, &ground, RH_FLAG_ONE_SIDED, &up, 0.0f, INFINITY, NULL),
           in_family(RH_SHAPE_PLANE, RH_MISS), "ground from below, one-sided: culled");
    shapes[0] = plane_record(ground, RH_FLAG_ONE_SIDED);
    STATUS(t, rh_any_hit(shapes, 1, &up, 0.0f, INFINITY), in_family(RH_SHAPE_PLANE, RH_MISS),
           "ground from below, one-sided: any hit");

    /* A triangle seen from below, along +z: a back face at t = 10, culled
     * when one-sided; its normal is the winding's, +z. */
    rh_triangle tri = screen();
    rh_ray below = ray_of(1.0f, 1.0f, 0.0f, 0.0f, 0.0f, 1.0f);
    rh_status tri_ok = in_family(RH_SHAPE_TRIANGLE, RH_OK);
    STATUS(t, triangle_intersect(t, &tri, 0, &below, 0.0f, INFINITY, &h), tri_ok, "triangle");
    if (tri_ok == RH_OK) {
        CHECK(t, h.t == 10.0f && h.normal.x == 0.0f && h.normal.y == 0.0f &&
                     h.normal.z == 1.0f && !h.entering && h.shape == 0,
              "triangle: t = 10, normal +z, leaving");
        CHECK(t, h.point.x == 1.0f && h.point.y == 1.0f && h.point.z == 10.0f,
              "triangle: point (1, 1, 10)");
    }
    STATUS(t, triangle_intersect(t, &tri, RH_FLAG_ONE_SIDED, &below, 0.0f, INFINITY, NULL),
           in_family(RH_SHAPE_TRIANGLE, RH_MISS), "triangle from behind, one-sided: culled");
    rh_ray above = ray_of(1.0f, 1.0f, 20.0f, 0.0f, 0.0f, -1.0f);
    STATUS(t, triangle_intersect(t, &tri, RH_FLAG_ONE_SIDED, &above, 0.0f, INFINITY, &h),
           tri_ok, "triangle from the front, one-sided");
    if (tri_ok == RH_OK) {
        CHECK(t, h.t == 10.0f && h.entering, "triangle from the front: t = 10, entering");
    }
    rh_ray beside = ray_of(3.0f, 3.0f, 0.0f, 0.0f, 0.0f, 1.0f);
    STATUS(t, triangle_intersect(t, &tri, 0, &beside, 0.0f, INFINITY, NULL),
           in_family(RH_SHAPE_TRIANGLE, RH_MISS), "past the triangle's long edge");
    /* The square (0, 0)-(4, 4) at z = 10 as two triangles sharing the
     * diagonal: a ray exactly through a point of the diagonal inside the
     * square hits exactly one of them. */
    if (has_family(RH_SHAPE_TRIANGLE)) {
        rh_shape square[2];
        square[0] = triangle_record(tri, 0);
        square[1] = triangle_record(triangle_of(vec_of(4.0f, 0.0f, 10.0f),
                                                vec_of(4.0f, 4.0f, 10.0f),
                                                vec_of(0.0f, 4.0f, 10.0f)),
                                    0);
        static const float through[4][2] = {
            {2.0f, 2.0f}, {1.0f, 3.0f}, {3.0f, 1.0f}, {0.25f, 3.75f}};
        for (size_t i = 0; i < 4; i++) {
            rh_ray r = ray_of(through[i][0], through[i][1], 0.0f, 0.0f, 0.0f, 1.0f);
            int hits = (rh_any_hit(&square[0], 1, &r, 0.0f, INFINITY) == RH_OK) +
                       (rh_any_hit(&square[1], 1, &r, 0.0f, INFINITY) == RH_OK);
            CHECK(t, hits == 1, "a ray through the shared diagonal hits exactly one triangle");
            STATUS(t, intersect(t, square, 2, &r, 0.0f, INFINITY, &h), RH_OK,
                   "the square through its diagonal");
            CHECK(t, h.t == 10.0f, "the square through its diagonal: t = 10");
        }
    }

    /* A box ahead: the face z = 4, then from inside the exit face. */
    rh_box crate = box_of(-1.0f, -1.0f, 4.0f, 1.0f, 1.0f, 6.0f);
    rh_status box_ok = in_family(RH_SHAPE_BOX, RH_OK);
    STATUS(t, box_intersect(t, &crate, &ahead, 0.0f, INFINITY, &h), box_ok, "box ahead");
    if (box_ok == RH_OK) {
        CHECK(t, h.t == 4.0f && h.normal.x == 0.0f && h.normal.y == 0.0f &&
                     h.normal.z == -1.0f && h.entering && h.shape == 0,
              "box ahead: t = 4, normal -z, entering");
    }
    rh_ray in_box = ray_of(0.0f, 0.0f, 5.0f, 1.0f, 0.0f, 0.0f);
    STATUS(t, box_intersect(t, &crate, &in_box, 0.0f, INFINITY, &h), box_ok, "box from inside");
    if (box_ok == RH_OK) {
        CHECK(t, h.t == 1.0f && h.normal.x == 1.0f && h.normal.y == 0.0f &&
                     h.normal.z == 0.0f && !h.entering,
              "box from inside: t = 1, normal +x, leaving");
    }
    /* Along an edge (in two faces' planes) and through a corner: hits. */
    rh_ray edge = ray_of(1.0f, 1.0f, 0.0f, 0.0f, 0.0f, 1.0f);
    STATUS(t, box_intersect(t, &crate, &edge, 0.0f, INFINITY, &h), box_ok, "box along an edge");
    if (box_ok == RH_OK) {
        CHECK(t, h.t == 4.0f && h.entering, "box along an edge: t = 4");
    }
    rh_ray corner = ray_of(2.0f, 2.0f, 3.0f, -1.0f, -1.0f, 1.0f);
    STATUS(t, box_intersect(t, &crate, &corner, 0.0f, INFINITY, NULL), box_ok,
           "box through a corner");
    rh_ray off = ray_of(1.5f, 0.0f, 0.0f, 0.0f, 0.0f, 1.0f);
    STATUS(t, box_intersect(t, &crate, &off, 0.0f, INFINITY, NULL),
           in_family(RH_SHAPE_BOX, RH_MISS), "beside the box");
    shapes[0] = box_record(crate);
    STATUS(t, rh_any_hit(shapes, 1, &off, 0.0f, INFINITY), in_family(RH_SHAPE_BOX, RH_MISS),
           "beside the box: any hit");
    STATUS(t, rh_any_hit(shapes, 1, &edge, 0.0f, INFINITY), box_ok, "box along an edge: any hit");

    /* A slab ahead, 4 <= z <= 6: its lower face, the same with the normal
     * scaled, from inside the face it leaves by, parallel from inside a
     * miss, and a slab of zero thickness. */
    rh_slab shelf = slab_of(0.0f, 0.0f, 1.0f, 4.0f, 6.0f);
    rh_status slab_ok = in_family(RH_SHAPE_SLAB, RH_OK);
    STATUS(t, slab_intersect(t, &shelf, &ahead, 0.0f, INFINITY, &h), slab_ok, "slab ahead");
    if (slab_ok == RH_OK) {
        CHECK(t, h.t == 4.0f && h.normal.x == 0.0f && h.normal.y == 0.0f &&
                     h.normal.z == -1.0f && h.entering && h.shape == 0,
              "slab ahead: t = 4, normal -z, entering");
    }
    rh_slab scaled = slab_of(0.0f, 0.0f, 2.0f, 8.0f, 12.0f);
    STATUS(t, slab_intersect(t, &scaled, &ahead, 0.0f, INFINITY, &h), slab_ok,
           "slab with a normal of length 2");
    if (slab_ok == RH_OK) {
        CHECK(t, h.t == 4.0f && h.normal.z == -1.0f && h.entering,
              "slab with a normal of length 2: t = 4, normal -z");
    }
    rh_ray up_inside = ray_of(0.0f, 0.0f, 5.0f, 0.0f, 0.0f, 1.0f);
    STATUS(t, slab_intersect(t, &shelf, &up_inside, 0.0f, INFINITY, &h), slab_ok,
           "slab from inside");
    if (slab_ok == RH_OK) {
        CHECK(t, h.t == 1.0f && h.normal.z == 1.0f && !h.entering,
              "slab from inside: t = 1, normal +z, leaving");
    }
    STATUS(t, slab_intersect(t, &shelf, &in_box, 0.0f, INFINITY, NULL),
           in_family(RH_SHAPE_SLAB, RH_MISS), "parallel inside the slab");
    shapes[0] = slab_record(shelf);
    STATUS(t, rh_any_hit(shapes, 1, &in_box, 0.0f, INFINITY), in_family(RH_SHAPE_SLAB, RH_MISS),
           "parallel inside the slab: any hit");
    STATUS(t, rh_any_hit(shapes, 1, &ahead, 0.0f, INFINITY), slab_ok, "slab ahead: any hit");
    rh_slab sheet = slab_of(0.0f, 0.0f, 1.0f, 5.0f, 5.0f);
    STATUS(t, slab_intersect(t, &sheet, &ahead, 0.0f, INFINITY, &h), slab_ok,
           "slab of zero thickness");
    if (slab_ok == RH_OK) {
        CHECK(t, h.t == 5.0f, "slab of zero thickness: t = 5");
    }

    /* An empty array is a miss, with or without a pointer. */
    STATUS(t, intersect(t, NULL, 0, &ahead, 0.0f, INFINITY, NULL), RH_MISS, "no shapes, NULL");
    STATUS(t, intersect(t, shapes, 0, &ahead, 0.0f, INFINITY, NULL), RH_MISS, "no shapes");
    STATUS(t, rh_any_hit(NULL, 0, &ahead, 0.0f, INFINITY), RH_MISS, "no shapes, any hit");

    /* The closest of several, and its index; on equal t the lowest index. */
    if (has_family(RH_SHAPE_SPHERE) && has_family(RH_SHAPE_PLANE)) {
        rh_shape scene[4];
        scene[0] = sphere_record(sphere_of(0.0f, 0.0f, 20.0f, 1.0f));
        scene[1] = plane_record(plane_of(0.0f, 0.0f, -1.0f, 30.0f), 0);
        scene[2] = sphere_record(ball);
        scene[3] = sphere_record(sphere_of(0.0f, 3.0f, 5.0f, 1.0f));
        STATUS(t, intersect(t, scene, 4, &ahead, 0.0f, INFINITY, &h), RH_OK, "closest of four");
        CHECK(t, h.t == 8.0f && h.shape == 2, "closest of four: the ball, index 2");
        scene[3] = plane_record(plane_of(0.0f, 0.0f, 1.0f, -8.0f), 0);
        STATUS(t, intersect(t, scene, 4, &ahead, 0.0f, INFINITY, &h), RH_OK, "tie");
        CHECK(t, h.t == 8.0f && h.shape == 2, "tie between 2 and 3: index 2");
        scene[1] = scene[3];
        STATUS(t, intersect(t, scene, 4, &ahead, 0.0f, INFINITY, &h), RH_OK, "tie");
        CHECK(t, h.t == 8.0f && h.shape == 1, "tie between 1, 2 and 3: index 1");
    }

    /* Only the member the tag names is read: the rest may hold anything. */
    rh_shape garbage;
    memset(&garbage, 0xFF, sizeof garbage);
    garbage.tag = RH_SHAPE_SPHERE;
    garbage.flags = 0;
    garbage.data.sphere = ball;
    STATUS(t, rh_shape_check(&garbage), in_family(RH_SHAPE_SPHERE, RH_OK),
           "sphere in a record of 0xFF bytes");
    memset(&garbage, 0xFF, sizeof garbage);
    garbage.tag = RH_SHAPE_BOX;
    garbage.flags = 0;
    garbage.data.box = crate;
    STATUS(t, rh_shape_check(&garbage), box_ok, "box in a record of 0xFF bytes");
    memset(&garbage, 0xFF, sizeof garbage);
    garbage.tag = RH_SHAPE_SLAB;
    garbage.flags = 0;
    garbage.data.slab = shelf;
    STATUS(t, rh_shape_check(&garbage), slab_ok, "slab in a record of 0xFF bytes");
    memset(&garbage, 0xFF, sizeof garbage);
    garbage.tag = RH_SHAPE_TRIANGLE;
    garbage.flags = RH_FLAG_ONE_SIDED;
    garbage.data.triangle = tri;
    STATUS(t, rh_shape_check(&garbage), tri_ok, "triangle in a record of 0xFF bytes");
}

/* Bytes for misaligned pointers to records holding valid data, so that a
 * library that read them anyway would not be refused for another reason.
 * (Such pointers are what a cast of a byte buffer produces; the library
 * must refuse them rather than read them.) */
static union {
    rh_shape shapes[2];
    rh_polyhedron polyhedron;
    unsigned char bytes[sizeof(rh_polyhedron) + 8];
} misaligned_buffer;

static const void *misaligned_copy(const void *record, size_t size)
{
    memcpy(misaligned_buffer.bytes + 1, record, size);
    return misaligned_buffer.bytes + 1;
}

static void check_pointers(rh_tally *t)
{
    rh_ray ray = ray_of(0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 1.0f);
    rh_sphere ball = sphere_of(0.0f, 0.0f, 10.0f, 2.0f);
    rh_plane wall = plane_of(0.0f, 0.0f, -1.0f, 10.0f);
    rh_triangle tri = screen();
    rh_box crate = box_of(-1.0f, -1.0f, 4.0f, 1.0f, 1.0f, 6.0f);
    rh_slab shelf = slab_of(0.0f, 0.0f, 1.0f, 4.0f, 6.0f);
    rh_shape shape = sphere_record(ball);
    rh_hit h;
    fill_sentinel(&h);
    unsigned char out_bytes[sizeof(rh_hit) + 8];
    rh_hit *misaligned_out = (rh_hit *)(void *)(out_bytes + 2);
    const float inf = INFINITY;

    /* NULL, each pointer of each function. */
    STATUS(t, intersect(t, NULL, 1, &ray, 0.0f, inf, NULL), RH_ERR_NULL_POINTER,
           "rh_intersect(shapes NULL, count 1)");
    STATUS(t, intersect(t, &shape, 1, NULL, 0.0f, inf, NULL), RH_ERR_NULL_POINTER,
           "rh_intersect(ray NULL)");
    STATUS(t, rh_intersect(&shape, 1, &ray, 0.0f, inf, NULL), RH_ERR_NULL_POINTER,
           "rh_intersect(out_hit NULL)");
    STATUS(t, rh_any_hit(NULL, 1, &ray, 0.0f, inf), RH_ERR_NULL_POINTER,
           "rh_any_hit(shapes NULL)");
    STATUS(t, rh_any_hit(&shape, 1, NULL, 0.0f, inf), RH_ERR_NULL_POINTER,
           "rh_any_hit(ray NULL)");
    STATUS(t, sphere_intersect(t, NULL, &ray, 0.0f, inf, NULL), RH_ERR_NULL_POINTER,
           "rh_sphere_intersect(sphere NULL)");
    STATUS(t, sphere_intersect(t, &ball, NULL, 0.0f, inf, NULL), RH_ERR_NULL_POINTER,
           "rh_sphere_intersect(ray NULL)");
    STATUS(t, rh_sphere_intersect(&ball, &ray, 0.0f, inf, NULL), RH_ERR_NULL_POINTER,
           "rh_sphere_intersect(out_hit NULL)");
    STATUS(t, plane_intersect(t, NULL, 0, &ray, 0.0f, inf, NULL), RH_ERR_NULL_POINTER,
           "rh_plane_intersect(plane NULL)");
    STATUS(t, plane_intersect(t, &wall, 0, NULL, 0.0f, inf, NULL), RH_ERR_NULL_POINTER,
           "rh_plane_intersect(ray NULL)");
    STATUS(t, rh_plane_intersect(&wall, 0, &ray, 0.0f, inf, NULL), RH_ERR_NULL_POINTER,
           "rh_plane_intersect(out_hit NULL)");
    STATUS(t, triangle_intersect(t, NULL, 0, &ray, 0.0f, inf, NULL), RH_ERR_NULL_POINTER,
           "rh_triangle_intersect(triangle NULL)");
    STATUS(t, triangle_intersect(t, &tri, 0, NULL, 0.0f, inf, NULL), RH_ERR_NULL_POINTER,
           "rh_triangle_intersect(ray NULL)");
    STATUS(t, rh_triangle_intersect(&tri, 0, &ray, 0.0f, inf, NULL), RH_ERR_NULL_POINTER,
           "rh_triangle_intersect(out_hit NULL)");
    STATUS(t, box_intersect(t, NULL, &ray, 0.0f, inf, NULL), RH_ERR_NULL_POINTER,
           "rh_box_intersect(box NULL)");
    STATUS(t, box_intersect(t, &crate, NULL, 0.0f, inf, NULL), RH_ERR_NULL_POINTER,
           "rh_box_intersect(ray NULL)");
    STATUS(t, rh_box_intersect(&crate, &ray, 0.0f, inf, NULL), RH_ERR_NULL_POINTER,
           "rh_box_intersect(out_hit NULL)");
    STATUS(t, slab_intersect(t, NULL, &ray, 0.0f, inf, NULL), RH_ERR_NULL_POINTER,
           "rh_slab_intersect(slab NULL)");
    STATUS(t, slab_intersect(t, &shelf, NULL, 0.0f, inf, NULL), RH_ERR_NULL_POINTER,
           "rh_slab_intersect(ray NULL)");
    STATUS(t, rh_slab_intersect(&shelf, &ray, 0.0f, inf, NULL), RH_ERR_NULL_POINTER,
           "rh_slab_intersect(out_hit NULL)");
    STATUS(t, rh_shape_check(NULL), RH_ERR_NULL_POINTER, "rh_shape_check(NULL)");

    /* Misaligned, each pointer of each function. */
    STATUS(t, intersect(t, misaligned_copy(&shape, sizeof shape), 1, &ray, 0.0f, inf, NULL),
           RH_ERR_MISALIGNED, "rh_intersect(shapes misaligned)");
    STATUS(t, intersect(t, &shape, 1, misaligned_copy(&ray, sizeof ray), 0.0f, inf, NULL),
           RH_ERR_MISALIGNED, "rh_intersect(ray misaligned)");
    STATUS(t, rh_intersect(&shape, 1, &ray, 0.0f, inf, misaligned_out), RH_ERR_MISALIGNED,
           "rh_intersect(out_hit misaligned)");
    STATUS(t, rh_any_hit(misaligned_copy(&shape, sizeof shape), 1, &ray, 0.0f, inf),
           RH_ERR_MISALIGNED, "rh_any_hit(shapes misaligned)");
    STATUS(t, rh_any_hit(&shape, 1, misaligned_copy(&ray, sizeof ray), 0.0f, inf),
           RH_ERR_MISALIGNED, "rh_any_hit(ray misaligned)");
    STATUS(t, sphere_intersect(t, misaligned_copy(&ball, sizeof ball), &ray, 0.0f, inf, NULL),
           RH_ERR_MISALIGNED, "rh_sphere_intersect(sphere misaligned)");
    STATUS(t, sphere_intersect(t, &ball, misaligned_copy(&ray, sizeof ray), 0.0f, inf, NULL),
           RH_ERR_MISALIGNED, "rh_sphere_intersect(ray misaligned)");
    STATUS(t, rh_sphere_intersect(&ball, &ray, 0.0f, inf, misaligned_out), RH_ERR_MISALIGNED,
           "rh_sphere_intersect(out_hit misaligned)");
    STATUS(t, plane_intersect(t, misaligned_copy(&wall, sizeof wall), 0, &ray, 0.0f, inf, NULL),
           RH_ERR_MISALIGNED, "rh_plane_intersect(plane misaligned)");
    STATUS(t, plane_intersect(t, &wall, 0, misaligned_copy(&ray, sizeof ray), 0.0f, inf, NULL),
           RH_ERR_MISALIGNED, "rh_plane_intersect(ray misaligned)");
    STATUS(t, rh_plane_intersect(&wall, 0, &ray, 0.0f, inf, misaligned_out), RH_ERR_MISALIGNED,
           "rh_plane_intersect(out_hit misaligned)");
    STATUS(t,
           triangle_intersect(t, misaligned_copy(&tri, sizeof tri), 0, &ray, 0.0f, inf, NULL),
           RH_ERR_MISALIGNED, "rh_triangle_intersect(triangle misaligned)");
    STATUS(t, triangle_intersect(t, &tri, 0, misaligned_copy(&ray, sizeof ray), 0.0f, inf, NULL),
           RH_ERR_MISALIGNED, "rh_triangle_intersect(ray misaligned)");
    STATUS(t, rh_triangle_intersect(&tri, 0, &ray, 0.0f, inf, misaligned_out), RH_ERR_MISALIGNED,
           "rh_triangle_intersect(out_hit misaligned)");
    STATUS(t, box_intersect(t, misaligned_copy(&crate, sizeof crate), &ray, 0.0f, inf, NULL),
           RH_ERR_MISALIGNED, "rh_box_intersect(box misaligned)");
    STATUS(t, box_intersect(t, &crate, misaligned_copy(&ray, sizeof ray), 0.0f, inf, NULL),
           RH_ERR_MISALIGNED, "rh_box_intersect(ray misaligned)");
    STATUS(t, rh_box_intersect(&crate, &ray, 0.0f, inf, misaligned_out), RH_ERR_MISALIGNED,
           "rh_box_intersect(out_hit misaligned)");
    STATUS(t, slab_intersect(t, misaligned_copy(&shelf, sizeof shelf), &ray, 0.0f, inf, NULL),
           RH_ERR_MISALIGNED, "rh_slab_intersect(slab misaligned)");
    STATUS(t, slab_intersect(t, &shelf, misaligned_copy(&ray, sizeof ray), 0.0f, inf, NULL),
           RH_ERR_MISALIGNED, "rh_slab_intersect(ray misaligned)");
    STATUS(t, rh_slab_intersect(&shelf, &ray, 0.0f, inf, misaligned_out), RH_ERR_MISALIGNED,
           "rh_slab_intersect(out_hit misaligned)");
    STATUS(t, rh_shape_check(misaligned_copy(&shape, sizeof shape)), RH_ERR_MISALIGNED,
           "rh_shape_check(misaligned)");
    /* A misaligned array is refused even when empty (it is not NULL). */
    STATUS(t, intersect(t, misaligned_copy(&shape, sizeof shape), 0, &ray, 0.0f, inf, NULL),
           RH_ERR_MISALIGNED, "rh_intersect(shapes misaligned, count 0)");

    /* The order: pointers in parameter order, before the count, the range
     * and the ray. */
    STATUS(t, intersect(t, misaligned_copy(&shape, sizeof shape), 1, NULL, 0.0f, inf, NULL),
           RH_ERR_MISALIGNED, "shapes misaligned before ray NULL");
    STATUS(t, rh_intersect(&shape, 1, misaligned_copy(&ray, sizeof ray), 0.0f, inf, NULL),
           RH_ERR_MISALIGNED, "ray misaligned before out_hit NULL");
    STATUS(t, rh_intersect(&shape, 1, NULL, 0.0f, inf, misaligned_out), RH_ERR_NULL_POINTER,
           "ray NULL before out_hit misaligned");
    STATUS(t, rh_intersect(&shape, RH_MAX_SHAPES + 1, &ray, NAN, inf, NULL),
           RH_ERR_NULL_POINTER, "out_hit NULL before the count and the range");
    STATUS(t, rh_sphere_intersect(&ball, NULL, NAN, inf, &h), RH_ERR_NULL_POINTER,
           "ray NULL before the range");
    STATUS(t, rh_triangle_intersect(&tri, 2, NULL, NAN, inf, &h), RH_ERR_NULL_POINTER,
           "triangle: ray NULL before the range and the flags");
    STATUS(t, rh_box_intersect(&crate, &ray, NAN, inf, misaligned_out), RH_ERR_MISALIGNED,
           "box: out_hit misaligned before the range");
    STATUS(t, rh_slab_intersect(&shelf, NULL, NAN, inf, &h), RH_ERR_NULL_POINTER,
           "slab: ray NULL before the range");
    CHECK(t, untouched(&h), "no write after RH_ERR_NULL_POINTER");
}

/* RH_MAX_SHAPES spheres in a row along z, the first nearest. */
static rh_shape crowd[RH_MAX_SHAPES];

static void check_count(rh_tally *t)
{
    rh_ray ray = ray_of(0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 1.0f);
    rh_shape one = sphere_record(sphere_of(0.0f, 0.0f, 10.0f, 2.0f));
    rh_hit h;

    /* Larger counts are refused before the array is read: `one` holds a
     * single record, which AddressSanitizer would catch overrunning. */
    STATUS(t, intersect(t, &one, RH_MAX_SHAPES + 1, &ray, 0.0f, INFINITY, NULL),
           RH_ERR_TOO_MANY_SHAPES, "count RH_MAX_SHAPES + 1");
    STATUS(t, intersect(t, &one, SIZE_MAX, &ray, 0.0f, INFINITY, NULL), RH_ERR_TOO_MANY_SHAPES,
           "count SIZE_MAX");
    STATUS(t, rh_any_hit(&one, SIZE_MAX, &ray, 0.0f, INFINITY), RH_ERR_TOO_MANY_SHAPES,
           "rh_any_hit count SIZE_MAX");
    STATUS(t, intersect(t, &one, RH_MAX_SHAPES + 1, &ray, NAN, INFINITY, NULL),
           RH_ERR_TOO_MANY_SHAPES, "the count before the range");

    for (size_t i = 0; i < RH_MAX_SHAPES; i++) {
        crowd[i] = sphere_record(sphere_of(0.0f, 0.0f, 10.0f + (float)i, 0.25f));
    }
    rh_status want = in_family(RH_SHAPE_SPHERE, RH_OK);
    STATUS(t, intersect(t, crowd, RH_MAX_SHAPES, &ray, 0.0f, INFINITY, &h), want,
           "count RH_MAX_SHAPES");
    if (want == RH_OK) {
        CHECK(t, h.t == 9.75f && h.shape == 0, "count RH_MAX_SHAPES: the first, t = 9.75");
    }
    STATUS(t, intersect(t, crowd, RH_MAX_SHAPES, &ray, 600.0f, INFINITY, &h), want,
           "count RH_MAX_SHAPES beyond t = 600");
    if (want == RH_OK) {
        CHECK(t, h.t == 600.25f && h.shape == 590 && !h.entering,
              "beyond t = 600: leaving sphere 590");
    }
    STATUS(t, rh_any_hit(crowd, RH_MAX_SHAPES, &ray, 0.0f, INFINITY), want,
           "rh_any_hit count RH_MAX_SHAPES");
}

static void check_ranges(rh_tally *t)
{
    static const struct {
        float t_min, t_max;
        rh_status want;
        const char *what;
    } ranges[] = {
        {NAN, INFINITY, RH_ERR_RANGE_NAN, "range (NaN, inf)"},
        {0.0f, NAN, RH_ERR_RANGE_NAN, "range (0, NaN)"},
        {NAN, NAN, RH_ERR_RANGE_NAN, "range (NaN, NaN)"},
        {-NAN, 1.0f, RH_ERR_RANGE_NAN, "range (-NaN, 1)"},
        {1.0f, 1.0f, RH_ERR_RANGE_EMPTY, "range (1, 1)"},
        {2.0f, 1.0f, RH_ERR_RANGE_EMPTY, "range (2, 1)"},
        {0.0f, -0.0f, RH_ERR_RANGE_EMPTY, "range (0, -0)"},
        {INFINITY, INFINITY, RH_ERR_RANGE_EMPTY, "range (inf, inf)"},
        {-INFINITY, -INFINITY, RH_ERR_RANGE_EMPTY, "range (-inf, -inf)"},
        {INFINITY, -INFINITY, RH_ERR_RANGE_EMPTY, "range (inf, -inf)"},
        {-INFINITY, INFINITY, RH_OK, "range (-inf, inf)"},
        {-1.0f, 100.0f, RH_OK, "range (-1, 100)"},
    };
    rh_ray ray = ray_of(0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 1.0f);
    rh_shape ball = sphere_record(sphere_of(0.0f, 0.0f, 10.0f, 2.0f));
    rh_shape wall = plane_record(plane_of(0.0f, 0.0f, -1.0f, 10.0f), RH_FLAG_ONE_SIDED);
    /* Both ahead within (-1, 100): a triangle faced from the front, a box. */
    rh_shape tri = triangle_record(triangle_of(vec_of(-1.0f, -1.0f, 10.0f),
                                               vec_of(0.0f, 1.0f, 10.0f),
                                               vec_of(1.0f, -1.0f, 10.0f)),
                                   RH_FLAG_ONE_SIDED);
    rh_shape crate = box_record(box_of(-1.0f, -1.0f, 4.0f, 1.0f, 1.0f, 6.0f));
    rh_shape shelf = slab_record(slab_of(0.0f, 0.0f, 1.0f, 4.0f, 6.0f));
    /* The crate as an oriented box, turned 90 degrees about z. */
    rh_shape turned = oriented_box_record(oriented_box_of(
        vec_of(0.0f, 0.0f, 5.0f), vec_of(1.0f, 1.0f, 1.0f), 0.0f, 0.0f, 0.70710678f, 0.70710678f));
    for (size_t i = 0; i < sizeof ranges / sizeof ranges[0]; i++) {
        rh_status want = ranges[i].want;
        every_query(t, &ball, &ray, ranges[i].t_min, ranges[i].t_max,
                    want == RH_OK ? in_family(RH_SHAPE_SPHERE, RH_OK) : want, ranges[i].what);
        every_query(t, &wall, &ray, ranges[i].t_min, ranges[i].t_max,
                    want == RH_OK ? in_family(RH_SHAPE_PLANE, RH_OK) : want, ranges[i].what);
        every_query(t, &tri, &ray, ranges[i].t_min, ranges[i].t_max,
                    want == RH_OK ? in_family(RH_SHAPE_TRIANGLE, RH_OK) : want, ranges[i].what);
        every_query(t, &crate, &ray, ranges[i].t_min, ranges[i].t_max,
                    want == RH_OK ? in_family(RH_SHAPE_BOX, RH_OK) : want, ranges[i].what);
        every_query(t, &shelf, &ray, ranges[i].t_min, ranges[i].t_max,
                    want == RH_OK ? in_family(RH_SHAPE_SLAB, RH_OK) : want, ranges[i].what);
        every_query(t, &turned, &ray, ranges[i].t_min, ranges[i].t_max,
                    want == RH_OK ? in_family(RH_SHAPE_ORIENTED_BOX, RH_OK) : want,
                    ranges[i].what);
    }
}

static void check_rays(rh_tally *t)
{
    const float big = PAST_MAX_COORD;
    static rh_ray rays[13];
    static const rh_status wants[13] = {
        RH_ERR_RAY_ORIGIN_NOT_FINITE,    RH_ERR_RAY_ORIGIN_NOT_FINITE,
        RH_ERR_RAY_ORIGIN_NOT_FINITE,    RH_ERR_RAY_ORIGIN_TOO_FAR,
        RH_ERR_RAY_ORIGIN_TOO_FAR,       RH_ERR_RAY_DIRECTION_NOT_FINITE,
        RH_ERR_RAY_DIRECTION_NOT_FINITE, RH_ERR_RAY_DIRECTION_ZERO,
        RH_ERR_RAY_DIRECTION_ZERO,       RH_ERR_RAY_ORIGIN_NOT_FINITE,
        RH_OK,                           RH_OK,
        RH_OK,
    };
    static const char *const whats[13] = {
        "origin x NaN",
        "origin y inf",
        "origin z -inf",
        "origin x 2^41",
        "origin z -2^41",
        "direction NaN",
        "direction -inf",
        "direction zero",
        "direction -0",
        "origin NaN before direction zero",
        "origin 2^40 (MAX_COORD) is accepted",
        "tiny direction is accepted",
        "huge direction is accepted",
    };
    rays[0] = ray_of(NAN, 0.0f, 0.0f, 0.0f, 0.0f, 1.0f);
    rays[1] = ray_of(0.0f, INFINITY, 0.0f, 0.0f, 0.0f, 1.0f);
    rays[2] = ray_of(0.0f, 0.0f, -INFINITY, 0.0f, 0.0f, 1.0f);
    rays[3] = ray_of(big, 0.0f, 0.0f, 0.0f, 0.0f, 1.0f);
    rays[4] = ray_of(0.0f, 0.0f, -big, 0.0f, 0.0f, 1.0f);
    rays[5] = ray_of(0.0f, 0.0f, 0.0f, 0.0f, NAN, 1.0f);
    rays[6] = ray_of(0.0f, 0.0f, 0.0f, -INFINITY, 0.0f, 1.0f);
    rays[7] = ray_of(0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f);
    rays[8] = ray_of(0.0f, 0.0f, 0.0f, -0.0f, -0.0f, -0.0f);
    rays[9] = ray_of(NAN, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f);
    rays[10] = ray_of(0.0f, 0.0f, -MAX_COORD, 0.0f, 0.0f, 1.0f);
    rays[11] = ray_of(0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 1e-38f);
    rays[12] = ray_of(0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 3e38f);
    rh_shape ball = sphere_record(sphere_of(0.0f, 0.0f, 10.0f, 2.0f));
    rh_shape wall = plane_record(plane_of(0.0f, 0.0f, -1.0f, 10.0f), 0);
    rh_shape bad = sphere_record(sphere_of(0.0f, 0.0f, 10.0f, -1.0f));
    rh_shape tri = triangle_record(triangle_of(vec_of(-1.0f, -1.0f, 10.0f),
                                               vec_of(1.0f, -1.0f, 10.0f),
                                               vec_of(0.0f, 1.0f, 10.0f)),
                                   0);
    rh_shape crate = box_record(box_of(-1.0f, -1.0f, 4.0f, 1.0f, 1.0f, 6.0f));
    rh_shape bad_tri = triangle_record(triangle_of(vec_of(0.0f, 0.0f, 1.0f),
                                                   vec_of(0.0f, 0.0f, 1.0f),
                                                   vec_of(0.0f, 1.0f, 1.0f)),
                                       0);
    rh_shape bad_box = box_record(box_of(1.0f, 0.0f, 0.0f, 0.0f, 1.0f, 1.0f));
    rh_shape shelf = slab_record(slab_of(0.0f, 0.0f, 1.0f, 4.0f, 6.0f));
    rh_shape bad_slab = slab_record(slab_of(0.0f, 0.0f, 1.0f, 6.0f, 4.0f));
    rh_shape turned = oriented_box_record(oriented_box_of(
        vec_of(0.0f, 0.0f, 5.0f), vec_of(1.0f, 1.0f, 1.0f), 0.0f, 0.0f, 0.70710678f, 0.70710678f));
    rh_shape bad_turned = oriented_box_record(oriented_box_of(
        vec_of(0.0f, 0.0f, 5.0f), vec_of(1.0f, 1.0f, 1.0f), 0.0f, 0.0f, 0.70710678f, 0.0f));
    for (size_t i = 0; i < 13; i++) {
        rh_status want = wants[i];
        every_query(t, &ball, &rays[i], 0.0f, INFINITY,
                    want == RH_OK ? in_family(RH_SHAPE_SPHERE, RH_OK) : want, whats[i]);
        every_query(t, &wall, &rays[i], 0.0f, INFINITY,
                    want == RH_OK ? in_family(RH_SHAPE_PLANE, RH_OK) : want, whats[i]);
        every_query(t, &tri, &rays[i], 0.0f, INFINITY,
                    want == RH_OK ? in_family(RH_SHAPE_TRIANGLE, RH_OK) : want, whats[i]);
        every_query(t, &crate, &rays[i], 0.0f, INFINITY,
                    want == RH_OK ? in_family(RH_SHAPE_BOX, RH_OK) : want, whats[i]);
        every_query(t, &shelf, &rays[i], 0.0f, INFINITY,
                    want == RH_OK ? in_family(RH_SHAPE_SLAB, RH_OK) : want, whats[i]);
        every_query(t, &turned, &rays[i], 0.0f, INFINITY,
                    want == RH_OK ? in_family(RH_SHAPE_ORIENTED_BOX, RH_OK) : want, whats[i]);
        /* The ray is refused before the shapes. */
        if (want != RH_OK) {
            every_query(t, &bad, &rays[i], 0.0f, INFINITY, want, whats[i]);
            every_query(t, &bad_tri, &rays[i], 0.0f, INFINITY, want, whats[i]);
            every_query(t, &bad_box, &rays[i], 0.0f, INFINITY, want, whats[i]);
            every_query(t, &bad_slab, &rays[i], 0.0f, INFINITY, want, whats[i]);
            every_query(t, &bad_turned, &rays[i], 0.0f, INFINITY, want, whats[i]);
            /* The calls by pointer too, on a bad polygon and a bad mesh. */
            static const rh_vec3 line[3] = {{0, 0, 1}, {1, 0, 1}, {2, 0, 1}};
            static const uint32_t corners[3] = {0, 1, 2};
            STATUS(t, polygon_intersect(t, line, 3, 0, &rays[i], 0.0f, INFINITY, NULL), want,
                   whats[i]);
            STATUS(t, mesh_intersect(t, line, 3, corners, 1, 0, &rays[i], 0.0f, INFINITY, NULL),
                   want, whats[i]);
        }
    }
}

static void check_records(rh_tally *t)
{
    const uint32_t S = RH_SHAPE_SPHERE, P = RH_SHAPE_PLANE, T = RH_SHAPE_TRIANGLE,
                   B = RH_SHAPE_BOX, L = RH_SHAPE_SLAB;

    /* Tags, then the family, then flags, then the parameters. */
    bad_record(t, tagged(0, 0), RH_ERR_UNKNOWN_TAG, "tag 0 (a zero-filled record)");
    /* Polygons and polyhedra are families without records. */
    bad_record(t, tagged(RH_FAMILY_POLYGON, 0), RH_ERR_UNKNOWN_TAG, "tag 7 (RH_FAMILY_POLYGON)");
    bad_record(t, tagged(RH_FAMILY_POLYHEDRON, 0), RH_ERR_UNKNOWN_TAG,
               "tag 8 (RH_FAMILY_POLYHEDRON)");
    bad_record(t, tagged(RH_SHAPE_ORIENTED_BOX + 1, RH_FLAG_ONE_SIDED), RH_ERR_UNKNOWN_TAG,
               "tag after the last family");
    bad_record(t, tagged(9, 0), RH_ERR_UNKNOWN_TAG, "tag 9");
    bad_record(t, tagged(UINT32_MAX, 0), RH_ERR_UNKNOWN_TAG, "tag UINT32_MAX");
    bad_record(t, tagged(7, 0xFF), RH_ERR_UNKNOWN_TAG, "unknown tag before flags");
    bad_record(t, tagged(S, RH_FLAG_ONE_SIDED), in_family(S, RH_ERR_BAD_FLAGS),
               "one-sided sphere");
    bad_record(t, tagged(S, 2), in_family(S, RH_ERR_BAD_FLAGS), "sphere flag 2");
    rh_shape flagged = sphere_record(sphere_of(0.0f, 0.0f, 10.0f, -1.0f));
    flagged.flags = RH_FLAG_ONE_SIDED;
    bad_record(t, flagged, in_family(S, RH_ERR_BAD_FLAGS), "sphere flags before radius");
    rh_plane wall = plane_of(0.0f, 0.0f, -1.0f, 10.0f);
    bad_record(t, plane_record(wall, 2), in_family(P, RH_ERR_BAD_FLAGS), "plane flag 2");
    bad_record(t, plane_record(wall, RH_FLAG_ONE_SIDED | 4), in_family(P, RH_ERR_BAD_FLAGS),
               "plane flags 5");
    bad_record(t, plane_record(wall, 0x80000000u), in_family(P, RH_ERR_BAD_FLAGS),
               "plane flag 31");
    bad_record(t, plane_record(plane_of(0.0f, 0.0f, 0.0f, 1.0f), 2),
               in_family(P, RH_ERR_BAD_FLAGS), "plane flags before normal");
    rh_triangle tri = screen();
    bad_record(t, triangle_record(tri, 2), in_family(T, RH_ERR_BAD_FLAGS), "triangle flag 2");
    bad_record(t, triangle_record(tri, RH_FLAG_ONE_SIDED | 8), in_family(T, RH_ERR_BAD_FLAGS),
               "triangle flags 9");
    bad_record(t, triangle_record(tri, 0x80000000u), in_family(T, RH_ERR_BAD_FLAGS),
               "triangle flag 31");
    rh_triangle degenerate = triangle_of(vec_of(NAN, 0.0f, 0.0f), vec_of(NAN, 0.0f, 0.0f),
                                         vec_of(NAN, 0.0f, 0.0f));
    bad_record(t, triangle_record(degenerate, 4), in_family(T, RH_ERR_BAD_FLAGS),
               "triangle flags before vertices");
    rh_box crate = box_of(-1.0f, -1.0f, 4.0f, 1.0f, 1.0f, 6.0f);
    rh_shape flagged_box = box_record(crate);
    flagged_box.flags = RH_FLAG_ONE_SIDED;
    bad_record(t, flagged_box, in_family(B, RH_ERR_BAD_FLAGS), "one-sided box");
    flagged_box.flags = 2;
    bad_record(t, flagged_box, in_family(B, RH_ERR_BAD_FLAGS), "box flag 2");
    flagged_box = box_record(box_of(NAN, 0.0f, 0.0f, -1.0f, 0.0f, 0.0f));
    flagged_box.flags = RH_FLAG_ONE_SIDED;
    bad_record(t, flagged_box, in_family(B, RH_ERR_BAD_FLAGS), "box flags before corners");
    rh_shape flagged_slab = slab_record(slab_of(0.0f, 0.0f, 1.0f, 4.0f, 6.0f));
    flagged_slab.flags = RH_FLAG_ONE_SIDED;
    bad_record(t, flagged_slab, in_family(L, RH_ERR_BAD_FLAGS), "one-sided slab");
    flagged_slab.flags = 0x80000000u;
    bad_record(t, flagged_slab, in_family(L, RH_ERR_BAD_FLAGS), "slab flag 31");
    flagged_slab = slab_record(slab_of(NAN, 0.0f, 0.0f, 1.0f, 0.0f));
    flagged_slab.flags = 2;
    bad_record(t, flagged_slab, in_family(L, RH_ERR_BAD_FLAGS), "slab flags before normal");

    /* Spheres: every SphereError. */
    static const struct {
        float cx, cy, cz, r;
        rh_status want;
        const char *what;
    } spheres[] = {
        {NAN, 0.0f, 0.0f, 1.0f, RH_ERR_SPHERE_CENTRE_NOT_FINITE, "centre x NaN"},
        {0.0f, INFINITY, 0.0f, 1.0f, RH_ERR_SPHERE_CENTRE_NOT_FINITE, "centre y inf"},
        {0.0f, 0.0f, -INFINITY, 1.0f, RH_ERR_SPHERE_CENTRE_NOT_FINITE, "centre z -inf"},
        {NAN, 0.0f, 0.0f, -1.0f, RH_ERR_SPHERE_CENTRE_NOT_FINITE, "centre before radius"},
        {PAST_MAX_COORD, 0.0f, 0.0f, 1.0f, RH_ERR_SPHERE_CENTRE_TOO_FAR, "centre x 2^41"},
        {0.0f, 0.0f, -PAST_MAX_COORD, 1.0f, RH_ERR_SPHERE_CENTRE_TOO_FAR, "centre z -2^41"},
        {0.0f, 0.0f, 10.0f, NAN, RH_ERR_SPHERE_RADIUS_NOT_FINITE, "radius NaN"},
        {0.0f, 0.0f, 10.0f, INFINITY, RH_ERR_SPHERE_RADIUS_NOT_FINITE, "radius inf"},
        {0.0f, 0.0f, 10.0f, -INFINITY, RH_ERR_SPHERE_RADIUS_NOT_FINITE, "radius -inf"},
        {0.0f, 0.0f, 10.0f, 0.0f, RH_ERR_SPHERE_RADIUS_NOT_POSITIVE, "radius 0"},
        {0.0f, 0.0f, 10.0f, -0.0f, RH_ERR_SPHERE_RADIUS_NOT_POSITIVE, "radius -0"},
        {0.0f, 0.0f, 10.0f, -1.0f, RH_ERR_SPHERE_RADIUS_NOT_POSITIVE, "radius -1"},
        {0.0f, 0.0f, 10.0f, 1e-45f, RH_ERR_SPHERE_RADIUS_TOO_SMALL, "radius subnormal"},
        {0.0f, 0.0f, 10.0f, 1.0f / PAST_MAX_COORD, RH_ERR_SPHERE_RADIUS_TOO_SMALL,
         "radius 2^-41"},
        {0.0f, 0.0f, 10.0f, PAST_MAX_COORD, RH_ERR_SPHERE_RADIUS_TOO_LARGE, "radius 2^41"},
        {MAX_COORD, 0.0f, 0.0f, 1.0f / MAX_COORD, RH_OK, "centre 2^40, radius 2^-40"},
        {0.0f, 0.0f, 0.0f, MAX_COORD, RH_OK, "radius 2^40"},
    };
    for (size_t i = 0; i < sizeof spheres / sizeof spheres[0]; i++) {
        rh_shape shape =
            sphere_record(sphere_of(spheres[i].cx, spheres[i].cy, spheres[i].cz, spheres[i].r));
        rh_status want = in_family(S, spheres[i].want);
        if (want == RH_OK) {
            STATUS(t, rh_shape_check(&shape), RH_OK, spheres[i].what);
        } else {
            bad_record(t, shape, want, spheres[i].what);
        }
    }

    /* Planes: every PlaneError. */
    static const struct {
        float a, b, c, d;
        rh_status want;
        const char *what;
    } planes[] = {
        {NAN, 1.0f, 0.0f, 0.0f, RH_ERR_PLANE_NORMAL_NOT_FINITE, "a NaN"},
        {0.0f, INFINITY, 0.0f, 0.0f, RH_ERR_PLANE_NORMAL_NOT_FINITE, "b inf"},
        {0.0f, 1.0f, -INFINITY, 0.0f, RH_ERR_PLANE_NORMAL_NOT_FINITE, "c -inf"},
        {0.0f, 0.0f, 0.0f, 1.0f, RH_ERR_PLANE_NORMAL_ZERO, "normal zero"},
        {-0.0f, 0.0f, -0.0f, 0.0f, RH_ERR_PLANE_NORMAL_ZERO, "normal -0"},
        {0.0f, 1.0f, 0.0f, NAN, RH_ERR_PLANE_OFFSET_NOT_FINITE, "d NaN"},
        {0.0f, 1.0f, 0.0f, INFINITY, RH_ERR_PLANE_OFFSET_NOT_FINITE, "d inf"},
        {0.0f, 1.0f, 0.0f, -PAST_MAX_COORD, RH_ERR_PLANE_OFFSET_TOO_FAR, "d -2^41"},
        {0.0f, 1e-30f, 0.0f, 1e-17f, RH_ERR_PLANE_OFFSET_TOO_FAR, "tiny normal, far plane"},
        {1e-35f, 1.0f, 0.0f, 0.0f, RH_ERR_PLANE_NORMAL_SKEWED, "a 1e-35 of b"},
        {0.0f, 1.0f, 0.0f, -MAX_COORD, RH_OK, "d 2^40"},
        {1e-20f, 1.0f, 1e-10f, 5.0f, RH_OK, "a 1e-20 of b"},
        {1e-30f, 0.0f, 0.0f, 0.0f, RH_OK, "tiny normal through the origin"},
    };
    for (size_t i = 0; i < sizeof planes / sizeof planes[0]; i++) {
        rh_plane p = plane_of(planes[i].a, planes[i].b, planes[i].c, planes[i].d);
        rh_status want = in_family(P, planes[i].want);
        for (uint32_t flags = 0; flags <= RH_FLAG_ONE_SIDED; flags++) {
            if (want == RH_OK) {
                rh_shape shape = plane_record(p, flags);
                STATUS(t, rh_shape_check(&shape), RH_OK, planes[i].what);
            } else {
                bad_record(t, plane_record(p, flags), want, planes[i].what);
            }
        }
    }

    /* Triangles: every TriangleError, vertex by vertex in order. */
    static const struct {
        float v[3][3];
        rh_status want;
        const char *what;
    } triangles[] = {
        {{{NAN, 0, 0}, {1, 0, 0}, {0, 1, 0}}, RH_ERR_TRIANGLE_VERTEX_NOT_FINITE, "v0 x NaN"},
        {{{0, 0, 0}, {1, INFINITY, 0}, {0, 1, 0}}, RH_ERR_TRIANGLE_VERTEX_NOT_FINITE, "v1 y inf"},
        {{{0, 0, 0}, {1, 0, 0}, {0, 1, -INFINITY}}, RH_ERR_TRIANGLE_VERTEX_NOT_FINITE,
         "v2 z -inf"},
        {{{0, 0, PAST_MAX_COORD}, {1, 0, 0}, {0, 1, 0}}, RH_ERR_TRIANGLE_VERTEX_TOO_FAR,
         "v0 z 2^41"},
        {{{0, 0, 0}, {-PAST_MAX_COORD, 0, 0}, {0, 1, 0}}, RH_ERR_TRIANGLE_VERTEX_TOO_FAR,
         "v1 x -2^41"},
        {{{0, 0, 0}, {1, 0, 0}, {0, PAST_MAX_COORD, 0}}, RH_ERR_TRIANGLE_VERTEX_TOO_FAR,
         "v2 y 2^41"},
        {{{0, 0, PAST_MAX_COORD}, {NAN, 0, 0}, {0, 1, 0}}, RH_ERR_TRIANGLE_VERTEX_TOO_FAR,
         "v0 too far before v1 NaN"},
        {{{NAN, 0, 0}, {0, 0, 0}, {0, 0, 0}}, RH_ERR_TRIANGLE_VERTEX_NOT_FINITE,
         "vertices before repetition"},
        {{{0, 0, 0}, {0, 0, 0}, {0, 1, 0}}, RH_ERR_TRIANGLE_REPEATED_VERTEX, "v0 = v1"},
        {{{0, 0, 0}, {1, 0, 0}, {1, 0, 0}}, RH_ERR_TRIANGLE_REPEATED_VERTEX, "v1 = v2"},
        {{{0, 1, 0}, {1, 0, 0}, {0, 1, 0}}, RH_ERR_TRIANGLE_REPEATED_VERTEX, "v2 = v0"},
        {{{-0.0f, 0, 0}, {0, 0, 0}, {1, 1, 1}}, RH_ERR_TRIANGLE_REPEATED_VERTEX, "-0 = 0"},
        {{{0, 0, 0}, {1, 1, 1}, {2, 2, 2}}, RH_ERR_TRIANGLE_COLLINEAR, "collinear"},
        {{{0, 0, 0}, {1, 0, 0}, {2, 1e-7f, 0}}, RH_ERR_TRIANGLE_COLLINEAR, "nearly collinear"},
        {{{0, 0, 0}, {1, 0, 0}, {0.5f, 1e-3f, 0}}, RH_OK, "thin, not collinear"},
        {{{-MAX_COORD, 0, 0}, {MAX_COORD, 0, 0}, {0, MAX_COORD, MAX_COORD}}, RH_OK,
         "vertices at 2^40"},
        {{{0, 0, 0}, {1e-30f, 0, 0}, {0, 1e-30f, 0}}, RH_ERR_TRIANGLE_TOO_SMALL, "edges 1e-30"},
        {{{1, 1, 1}, {1, 1, 1.0000001f}, {1, 1.0000001f, 1}}, RH_OK, "edges of 1 ulp at 1"},
        {{{0, 0, 0}, {1.0f / PAST_MAX_COORD, 0, 0}, {0, 1.0f / PAST_MAX_COORD, 0}},
         RH_ERR_TRIANGLE_TOO_SMALL, "edges 2^-41"},
        {{{0, 0, 0}, {1e-30f, 0, 0}, {2e-30f, 0, 0}}, RH_ERR_TRIANGLE_TOO_SMALL,
         "too small before collinear"},
        {{{0, 0, 0}, {1.0f / MAX_COORD, 0, 0}, {0, 1.0f / MAX_COORD, 0}}, RH_OK, "edges 2^-40"},
    };
    for (size_t i = 0; i < sizeof triangles / sizeof triangles[0]; i++) {
        const float(*v)[3] = triangles[i].v;
        rh_triangle x = triangle_of(vec_of(v[0][0], v[0][1], v[0][2]),
                                    vec_of(v[1][0], v[1][1], v[1][2]),
                                    vec_of(v[2][0], v[2][1], v[2][2]));
        rh_status want = in_family(T, triangles[i].want);
        for (uint32_t flags = 0; flags <= RH_FLAG_ONE_SIDED; flags++) {
            if (want == RH_OK) {
                rh_shape shape = triangle_record(x, flags);
                STATUS(t, rh_shape_check(&shape), RH_OK, triangles[i].what);
            } else {
                bad_record(t, triangle_record(x, flags), want, triangles[i].what);
            }
        }
    }

    /* Boxes: every AabbError, in the order min, max, range, inversion. */
    static const struct {
        float lo[3], hi[3];
        rh_status want;
        const char *what;
    } boxes[] = {
        {{NAN, 0, 0}, {1, 1, 1}, RH_ERR_BOX_MIN_NOT_FINITE, "min x NaN"},
        {{0, 0, -INFINITY}, {1, 1, 1}, RH_ERR_BOX_MIN_NOT_FINITE, "min z -inf"},
        {{NAN, 0, 0}, {NAN, 1, 1}, RH_ERR_BOX_MIN_NOT_FINITE, "min before max"},
        {{0, 0, 0}, {1, INFINITY, 1}, RH_ERR_BOX_MAX_NOT_FINITE, "max y inf"},
        {{PAST_MAX_COORD, 0, 0}, {1, NAN, 1}, RH_ERR_BOX_MAX_NOT_FINITE,
         "max not finite before min too far"},
        {{-PAST_MAX_COORD, 0, 0}, {1, 1, 1}, RH_ERR_BOX_TOO_FAR, "min x -2^41"},
        {{0, 0, 0}, {1, 1, PAST_MAX_COORD}, RH_ERR_BOX_TOO_FAR, "max z 2^41"},
        {{0, PAST_MAX_COORD, 0}, {1, 1, 1}, RH_ERR_BOX_TOO_FAR, "too far before inverted"},
        {{1, 0, 0}, {0, 1, 1}, RH_ERR_BOX_INVERTED, "min x > max x"},
        {{0, 0, 2}, {1, 1, 1}, RH_ERR_BOX_INVERTED, "min z > max z"},
        {{0, 0, 0}, {1, 1, 1}, RH_OK, "unit box"},
        {{0, 0, 2}, {1, 1, 2}, RH_OK, "flat box"},
        {{1, 1, 1}, {1, 1, 1}, RH_OK, "a point"},
        {{-MAX_COORD, -MAX_COORD, -MAX_COORD}, {MAX_COORD, MAX_COORD, MAX_COORD}, RH_OK,
         "corners at 2^40"},
    };
    for (size_t i = 0; i < sizeof boxes / sizeof boxes[0]; i++) {
        rh_shape shape = box_record(box_of(boxes[i].lo[0], boxes[i].lo[1], boxes[i].lo[2],
                                           boxes[i].hi[0], boxes[i].hi[1], boxes[i].hi[2]));
        rh_status want = in_family(B, boxes[i].want);
        if (want == RH_OK) {
            STATUS(t, rh_shape_check(&shape), RH_OK, boxes[i].what);
        } else {
            bad_record(t, shape, want, boxes[i].what);
        }
    }

    /* Slabs: every SlabError, its faces' plane errors included, in the
     * order normal finite, hi finite, normal zero, skew, the hi face's
     * distance, lo finite, the lo face's distance, inversion. */
    static const struct {
        float n[3], lo, hi;
        rh_status want;
        const char *what;
    } slabs[] = {
        {{NAN, 0, 1}, 0, 1, RH_ERR_SLAB_NORMAL_NOT_FINITE, "normal x NaN"},
        {{0, 0, INFINITY}, 0, 1, RH_ERR_SLAB_NORMAL_NOT_FINITE, "normal z inf"},
        {{NAN, 0, 0}, NAN, NAN, RH_ERR_SLAB_NORMAL_NOT_FINITE, "normal before bounds"},
        {{0, 1, 0}, 0, NAN, RH_ERR_SLAB_BOUND_NOT_FINITE, "hi NaN"},
        {{0, 1, 0}, -INFINITY, 1, RH_ERR_SLAB_BOUND_NOT_FINITE, "lo -inf"},
        {{0, 1, 0}, 2, INFINITY, RH_ERR_SLAB_BOUND_NOT_FINITE, "hi inf before inverted"},
        {{0, 0, 0}, 0, NAN, RH_ERR_SLAB_BOUND_NOT_FINITE, "hi NaN before normal zero"},
        {{0, 0, 0}, NAN, 1, RH_ERR_SLAB_NORMAL_ZERO, "normal zero before lo NaN"},
        {{-0.0f, 0, -0.0f}, 0, 1, RH_ERR_SLAB_NORMAL_ZERO, "normal -0"},
        {{1e-35f, 1, 0}, 0, 1, RH_ERR_SLAB_NORMAL_SKEWED, "x 1e-35 of y"},
        {{0, 1, 0}, 0, PAST_MAX_COORD, RH_ERR_SLAB_FACE_TOO_FAR, "hi face at 2^41"},
        {{0, 1, 0}, -PAST_MAX_COORD, 0, RH_ERR_SLAB_FACE_TOO_FAR, "lo face at -2^41"},
        {{0, 1, 0}, PAST_MAX_COORD, 1, RH_ERR_SLAB_FACE_TOO_FAR, "lo face too far before inverted"},
        {{0, 1e-30f, 0}, 0, 1e-17f, RH_ERR_SLAB_FACE_TOO_FAR, "tiny normal, far face"},
        {{0, 1, 0}, 2, 1, RH_ERR_SLAB_INVERTED, "lo > hi"},
        {{0, 0, -3}, 0, -0.5f, RH_ERR_SLAB_INVERTED, "lo > hi, normal -z"},
        {{0, 1, 0}, 1, 1, RH_OK, "zero thickness"},
        {{0, 1, 0}, -MAX_COORD, MAX_COORD, RH_OK, "faces at 2^40"},
        {{1e-20f, 1, 1e-10f}, -1, 5, RH_OK, "x 1e-20 of y"},
        {{1e-30f, 0, 0}, 0, 0, RH_OK, "tiny normal through the origin"},
    };
    for (size_t i = 0; i < sizeof slabs / sizeof slabs[0]; i++) {
        rh_shape shape = slab_record(
            slab_of(slabs[i].n[0], slabs[i].n[1], slabs[i].n[2], slabs[i].lo, slabs[i].hi));
        rh_status want = in_family(L, slabs[i].want);
        if (want == RH_OK) {
            STATUS(t, rh_shape_check(&shape), RH_OK, slabs[i].what);
        } else {
            bad_record(t, shape, want, slabs[i].what);
        }
    }

    /* In an array, the first bad record in index order decides, whatever
     * the ray hits first, and rh_any_hit validates past its first hit. */
    rh_ray ray = ray_of(0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 1.0f);
    rh_shape scene[3];
    scene[0] = sphere_record(sphere_of(0.0f, 0.0f, 10.0f, 2.0f));
    scene[1] = tagged(9, 0);
    scene[2] = sphere_record(sphere_of(0.0f, 0.0f, 10.0f, -1.0f));
    STATUS(t, intersect(t, scene, 3, &ray, 0.0f, INFINITY, NULL),
           in_family(S, RH_ERR_UNKNOWN_TAG), "first bad record: tag at 1");
    STATUS(t, rh_any_hit(scene, 3, &ray, 0.0f, INFINITY), in_family(S, RH_ERR_UNKNOWN_TAG),
           "rh_any_hit, first bad record: tag at 1");
    scene[1] = scene[2];
    STATUS(t, intersect(t, scene, 3, &ray, 0.0f, INFINITY, NULL),
           in_family(S, RH_ERR_SPHERE_RADIUS_NOT_POSITIVE), "first bad record: radius at 1");
    scene[1] = sphere_record(sphere_of(0.0f, 0.0f, 100.0f, 1.0f));
    scene[2] = sphere_record(sphere_of(0.0f, 0.0f, 100.0f, NAN));
    STATUS(t, intersect(t, scene, 3, &ray, 0.0f, INFINITY, NULL),
           in_family(S, RH_ERR_SPHERE_RADIUS_NOT_FINITE), "bad record after the hit");
    STATUS(t, rh_any_hit(scene, 3, &ray, 0.0f, INFINITY),
           in_family(S, RH_ERR_SPHERE_RADIUS_NOT_FINITE), "rh_any_hit: bad record after a hit");
    scene[2] = plane_record(plane_of(0.0f, 0.0f, 0.0f, 0.0f), 0);
    STATUS(t, rh_any_hit(scene, 3, &ray, 0.0f, INFINITY),
           has_family(S) ? in_family(P, RH_ERR_PLANE_NORMAL_ZERO) : RH_ERR_NOT_COMPILED_IN,
           "rh_any_hit: bad plane after a hit");
    scene[2] = triangle_record(triangle_of(vec_of(0, 0, 0), vec_of(1, 1, 1), vec_of(2, 2, 2)), 0);
    STATUS(t, intersect(t, scene, 3, &ray, 0.0f, INFINITY, NULL),
           has_family(S) ? in_family(T, RH_ERR_TRIANGLE_COLLINEAR) : RH_ERR_NOT_COMPILED_IN,
           "bad triangle after the hit");
    STATUS(t, rh_any_hit(scene, 3, &ray, 0.0f, INFINITY),
           has_family(S) ? in_family(T, RH_ERR_TRIANGLE_COLLINEAR) : RH_ERR_NOT_COMPILED_IN,
           "rh_any_hit: bad triangle after a hit");
    scene[2] = box_record(box_of(0, 0, 0, 1, -1, 1));
    STATUS(t, intersect(t, scene, 3, &ray, 0.0f, INFINITY, NULL),
           has_family(S) ? in_family(B, RH_ERR_BOX_INVERTED) : RH_ERR_NOT_COMPILED_IN,
           "bad box after the hit");
    STATUS(t, rh_any_hit(scene, 3, &ray, 0.0f, INFINITY),
           has_family(S) ? in_family(B, RH_ERR_BOX_INVERTED) : RH_ERR_NOT_COMPILED_IN,
           "rh_any_hit: bad box after a hit");
    scene[2] = slab_record(slab_of(0.0f, 1.0f, 0.0f, 2.0f, 1.0f));
    STATUS(t, intersect(t, scene, 3, &ray, 0.0f, INFINITY, NULL),
           has_family(S) ? in_family(L, RH_ERR_SLAB_INVERTED) : RH_ERR_NOT_COMPILED_IN,
           "bad slab after the hit");
    STATUS(t, rh_any_hit(scene, 3, &ray, 0.0f, INFINITY),
           has_family(S) ? in_family(L, RH_ERR_SLAB_INVERTED) : RH_ERR_NOT_COMPILED_IN,
           "rh_any_hit: bad slab after a hit");
    /* A bad record after a triangle or box is hit, and a triangle or box
     * before a bad sphere. */
    scene[0] = box_record(crate);
    scene[1] = triangle_record(tri, 0);
    scene[2] = sphere_record(sphere_of(0.0f, 0.0f, 100.0f, 0.0f));
    rh_status first = !has_family(B) ? RH_ERR_NOT_COMPILED_IN
                      : !has_family(T) ? RH_ERR_NOT_COMPILED_IN
                                       : in_family(S, RH_ERR_SPHERE_RADIUS_NOT_POSITIVE);
    STATUS(t, intersect(t, scene, 3, &ray, 0.0f, INFINITY, NULL), first,
           "box, triangle, bad sphere");
    STATUS(t, rh_any_hit(scene, 3, &ray, 0.0f, INFINITY), first,
           "rh_any_hit: box, triangle, bad sphere");
}

/* ---- oriented boxes ------------------------------------------------------- */

static void check_oriented_boxes(rh_tally *t)
{
    const uint32_t O = RH_SHAPE_ORIENTED_BOX;
    rh_status ok = in_family(O, RH_OK), miss = in_family(O, RH_MISS);
    rh_hit h, hb;

    /* Unturned, the box (-1, -1, 4)-(1, 1, 6): with the identity transform
     * the arithmetic is exact, so t and the normal are the box's, bit for
     * bit. */
    rh_oriented_box cube = oriented_box_of(vec_of(0.0f, 0.0f, 5.0f), vec_of(1.0f, 1.0f, 1.0f),
                                           0.0f, 0.0f, 0.0f, 1.0f);
    rh_box crate = box_of(-1.0f, -1.0f, 4.0f, 1.0f, 1.0f, 6.0f);
    rh_ray ahead = ray_of(0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 2.0f);
    rh_ray in_box = ray_of(0.0f, 0.0f, 5.0f, 1.0f, 0.0f, 0.0f);
    STATUS(t, oriented_box_intersect(t, &cube, &ahead, 0.0f, INFINITY, &h), ok,
           "unturned oriented box ahead");
    if (ok == RH_OK) {
        CHECK(t, h.t == 4.0f && h.normal.x == 0.0f && h.normal.y == 0.0f &&
                     h.normal.z == -1.0f && h.entering && h.shape == 0,
              "unturned oriented box ahead: t = 4, normal -z, entering");
        CHECK(t, isfinite(h.error) && h.error >= 0.0f, "unturned oriented box: error finite");
        if (has_family(RH_SHAPE_BOX)) {
            STATUS(t, box_intersect(t, &crate, &ahead, 0.0f, INFINITY, &hb), RH_OK, "the box");
            CHECK(t, to_bits(h.t) == to_bits(hb.t) && to_bits(h.normal.x) == to_bits(hb.normal.x) &&
                         to_bits(h.normal.y) == to_bits(hb.normal.y) &&
                         to_bits(h.normal.z) == to_bits(hb.normal.z) && h.entering == hb.entering,
                  "unturned oriented box: the box's t and normal");
        }
    }
    STATUS(t, oriented_box_intersect(t, &cube, &in_box, 0.0f, INFINITY, &h), ok,
           "unturned oriented box from inside");
    if (ok == RH_OK) {
        CHECK(t, h.t == 1.0f && h.normal.x == 1.0f && h.normal.y == 0.0f &&
                     h.normal.z == 0.0f && !h.entering,
              "oriented box from inside: t = 1, normal +x, leaving");
        if (has_family(RH_SHAPE_BOX)) {
            STATUS(t, box_intersect(t, &crate, &in_box, 0.0f, INFINITY, &hb), RH_OK,
                   "the box from inside");
            CHECK(t, to_bits(h.t) == to_bits(hb.t) && to_bits(h.normal.x) == to_bits(hb.normal.x),
                  "oriented box from inside: the box's t and normal");
        }
    }
    STATUS(t, oriented_box_intersect(t, &cube, &ahead, 0.0f, 4.0f, NULL), miss,
           "oriented box, range (0, 4) open");
    rh_ray off = ray_of(1.5f, 0.0f, 0.0f, 0.0f, 0.0f, 1.0f);
    STATUS(t, oriented_box_intersect(t, &cube, &off, 0.0f, INFINITY, NULL), miss,
           "beside the oriented box");
    rh_shape record = oriented_box_record(cube);
    STATUS(t, intersect(t, &record, 1, &ahead, 0.0f, INFINITY, &h), ok, "oriented box record");
    if (ok == RH_OK) {
        CHECK(t, h.t == 4.0f && h.shape == 0, "oriented box record: t = 4");
    }
    STATUS(t, rh_any_hit(&record, 1, &off, 0.0f, INFINITY), miss, "beside: any hit");

    /* A 4 x 1 x 1 box turned 90 degrees about z: its long axis along y.
     * (0, 0, sqrt(1/2), sqrt(1/2)) in f32 gives |q|^2 = 1 - 2^-24 and,
     * normalised in the products, exactly the matrix ((0, -1, 0), (1, 0, 0),
     * (0, 0, 1)); so these answers are exact. */
    const float s = 0.70710678f;
    rh_oriented_box beam = oriented_box_of(vec_of(0.0f, 0.0f, 0.0f), vec_of(2.0f, 0.5f, 0.5f),
                                           0.0f, 0.0f, s, s);
    rh_ray along_x = ray_of(-10.0f, 0.0f, 0.0f, 1.0f, 0.0f, 0.0f);
    rh_ray along_y = ray_of(0.0f, -10.0f, 0.0f, 0.0f, 1.0f, 0.0f);
    rh_ray out_y = ray_of(0.0f, 0.0f, 0.0f, 0.0f, 1.0f, 0.0f);
    STATUS(t, oriented_box_intersect(t, &beam, &along_x, 0.0f, INFINITY, &h), ok,
           "turned box across");
    if (ok == RH_OK) {
        CHECK(t, h.t == 9.5f && h.normal.x == -1.0f && h.normal.y == 0.0f &&
                     h.normal.z == 0.0f && h.entering,
              "turned box across: t = 9.5, normal -x");
    }
    STATUS(t, oriented_box_intersect(t, &beam, &along_y, 0.0f, INFINITY, &h), ok,
           "turned box along its long axis");
    if (ok == RH_OK) {
        CHECK(t, h.t == 8.0f && h.normal.x == 0.0f && h.normal.y == -1.0f &&
                     h.normal.z == 0.0f && h.entering,
              "turned box along its long axis: t = 8, normal -y");
    }
    STATUS(t, oriented_box_intersect(t, &beam, &out_y, 0.0f, INFINITY, &h), ok,
           "turned box from its centre");
    if (ok == RH_OK) {
        CHECK(t, h.t == 2.0f && h.normal.y == 1.0f && !h.entering,
              "turned box from its centre: t = 2, normal +y, leaving");
    }
    /* Unturned, the same box is long along x. */
    rh_oriented_box bar = beam;
    bar.rotation.z = 0.0f;
    bar.rotation.w = 1.0f;
    STATUS(t, oriented_box_intersect(t, &bar, &along_x, 0.0f, INFINITY, &h), ok,
           "unturned beam along x");
    if (ok == RH_OK) {
        CHECK(t, h.t == 8.0f && h.normal.x == -1.0f && h.entering, "unturned beam: t = 8");
    }

    /* Flags: none taken, checked before the parameters. */
    record.flags = RH_FLAG_ONE_SIDED;
    bad_record(t, record, in_family(O, RH_ERR_BAD_FLAGS), "one-sided oriented box");
    record.flags = 0x80000000u;
    bad_record(t, record, in_family(O, RH_ERR_BAD_FLAGS), "oriented box flag 31");
    record = oriented_box_record(oriented_box_of(vec_of(NAN, 0.0f, 0.0f), vec_of(0, 0, 0), 0.0f,
                                                 0.0f, 0.0f, 0.0f));
    record.flags = 2;
    bad_record(t, record, in_family(O, RH_ERR_BAD_FLAGS), "oriented box flags before centre");

    /* Every status, in rayhit's order: centre finite, half extents, the
     * rotation, then Instance::new's centre range, size (2^32, and the
     * inverse's), invertibility and conditioning. */
    const float big = 8589934592.0f;  /* 2^33, past MAX_SCALE */
    const float scale = 4294967296.0f; /* 2^32, MAX_SCALE */
    static const struct {
        float c[3], e[3], q[4];
        rh_status want;
        const char *what;
    } boxes[] = {
        {{NAN, 0, 0}, {1, 1, 1}, {0, 0, 0, 1}, RH_ERR_ORIENTED_BOX_CENTRE_NOT_FINITE, "centre NaN"},
        {{0, INFINITY, 0}, {1, 1, 1}, {0, 0, 0, 1}, RH_ERR_ORIENTED_BOX_CENTRE_NOT_FINITE,
         "centre y inf"},
        {{NAN, 0, 0}, {0, 1, 1}, {0, 0, 0, 0}, RH_ERR_ORIENTED_BOX_CENTRE_NOT_FINITE,
         "centre before half extents"},
        {{0, 0, 0}, {0, 1, 1}, {0, 0, 0, 1}, RH_ERR_ORIENTED_BOX_HALF_EXTENTS_INVALID, "half x 0"},
        {{0, 0, 0}, {1, -1, 1}, {0, 0, 0, 1}, RH_ERR_ORIENTED_BOX_HALF_EXTENTS_INVALID,
         "half y -1"},
        {{0, 0, 0}, {1, 1, -0.0f}, {0, 0, 0, 1}, RH_ERR_ORIENTED_BOX_HALF_EXTENTS_INVALID,
         "half z -0"},
        {{0, 0, 0}, {NAN, 1, 1}, {0, 0, 0, 1}, RH_ERR_ORIENTED_BOX_HALF_EXTENTS_INVALID,
         "half NaN"},
        {{0, 0, 0}, {1, INFINITY, 1}, {0, 0, 0, 1}, RH_ERR_ORIENTED_BOX_HALF_EXTENTS_INVALID,
         "half inf"},
        {{PAST_MAX_COORD, 0, 0}, {0, 1, 1}, {0, 0, 0, 0}, RH_ERR_ORIENTED_BOX_HALF_EXTENTS_INVALID,
         "half extents before rotation and centre range"},
        {{0, 0, 0}, {1, 1, 1}, {0, 0, 0, 0}, RH_ERR_ORIENTED_BOX_ROTATION_NOT_UNIT, "q zero"},
        {{0, 0, 0}, {1, 1, 1}, {0, 0, 0, 1.001f}, RH_ERR_ORIENTED_BOX_ROTATION_NOT_UNIT,
         "|q|^2 = 1.002"},
        {{0, 0, 0}, {1, 1, 1}, {0, 0, 0, 0.999f}, RH_ERR_ORIENTED_BOX_ROTATION_NOT_UNIT,
         "|q|^2 = 0.998"},
        {{0, 0, 0}, {1, 1, 1}, {0, 0, 1, 1}, RH_ERR_ORIENTED_BOX_ROTATION_NOT_UNIT,
         "|q|^2 = 2"},
        {{0, 0, 0}, {1, 1, 1}, {NAN, 0, 0, 1}, RH_ERR_ORIENTED_BOX_ROTATION_NOT_UNIT, "q NaN"},
        {{0, 0, 0}, {1, 1, 1}, {0, INFINITY, 0, 1}, RH_ERR_ORIENTED_BOX_ROTATION_NOT_UNIT,
         "q inf"},
        {{0, 0, 0}, {1, 1, 1}, {3e38f, 3e38f, 0, 0}, RH_ERR_ORIENTED_BOX_ROTATION_NOT_UNIT,
         "|q|^2 overflows"},
        {{PAST_MAX_COORD, 0, 0}, {1, 1, 1}, {0, 0, 0, 2}, RH_ERR_ORIENTED_BOX_ROTATION_NOT_UNIT,
         "rotation before centre range"},
        {{PAST_MAX_COORD, 0, 0}, {1, 1, 1}, {0, 0, 0, 1}, RH_ERR_ORIENTED_BOX_CENTRE_TOO_FAR,
         "centre x 2^41"},
        {{0, 0, -PAST_MAX_COORD}, {1, 1, 1}, {0, 0, 0, 1}, RH_ERR_ORIENTED_BOX_CENTRE_TOO_FAR,
         "centre z -2^41"},
        {{0, PAST_MAX_COORD, 0}, {big, big, big}, {0, 0, 0, 1}, RH_ERR_ORIENTED_BOX_CENTRE_TOO_FAR,
         "centre range before size"},
        {{0, 0, 0}, {big, big, big}, {0, 0, 0, 1}, RH_ERR_ORIENTED_BOX_SIZE_OUT_OF_RANGE,
         "half extents 2^33"},
        {{0, 0, 0}, {big, 1, 1}, {0, 0, 0, 1}, RH_ERR_ORIENTED_BOX_SIZE_OUT_OF_RANGE,
         "size before conditioning"},
        {{0, 0, 0}, {1e-10f, 1e-10f, 1e-10f}, {0, 0, 0, 1}, RH_ERR_ORIENTED_BOX_SIZE_OUT_OF_RANGE,
         "half extents 1e-10: the inverse past 2^32"},
        {{0, 0, 0}, {1, 1e-30f, 1e-30f}, {0, 0, 0, 1}, RH_ERR_ORIENTED_BOX_NOT_INVERTIBLE,
         "determinant underflows"},
        {{0, 0, 0}, {1, 1e-6f, 1}, {0, 0, 0, 1}, RH_ERR_ORIENTED_BOX_ILL_CONDITIONED,
         "sides 1 : 1e6"},
        {{0, 0, 0}, {1e5f, 1, 1}, {0, 0.38268343f, 0, 0.92387953f},
         RH_ERR_ORIENTED_BOX_ILL_CONDITIONED, "sides 1e5 : 1, turned"},
        {{MAX_COORD, 0, -MAX_COORD}, {1, 1, 1}, {0, 0, 0, 1}, RH_OK, "centre 2^40"},
        {{0, 0, 0}, {1, 1, 1}, {0, 0, 0, 1.0004f}, RH_OK, "|q|^2 = 1.0008, within 2^-10"},
        {{0, 0, 0}, {1, 1, 1}, {0, 0, 0, -1}, RH_OK, "q = -1"},
        {{0, 0, 0}, {scale, scale, scale}, {0, 0, 0, 1}, RH_OK, "half extents 2^32"},
        {{0, 0, 0}, {1000, 1, 1}, {0, 0, 0.38268343f, 0.92387953f}, RH_OK, "sides 1000 : 1"},
    };
    for (size_t i = 0; i < sizeof boxes / sizeof boxes[0]; i++) {
        rh_shape shape = oriented_box_record(oriented_box_of(
            vec_of(boxes[i].c[0], boxes[i].c[1], boxes[i].c[2]),
            vec_of(boxes[i].e[0], boxes[i].e[1], boxes[i].e[2]), boxes[i].q[0], boxes[i].q[1],
            boxes[i].q[2], boxes[i].q[3]));
        rh_status want = in_family(O, boxes[i].want);
        if (want == RH_OK) {
            STATUS(t, rh_shape_check(&shape), RH_OK, boxes[i].what);
        } else {
            bad_record(t, shape, want, boxes[i].what);
        }
    }

    /* Only the member is read: the payload's last two words may hold
     * anything. */
    rh_shape garbage;
    memset(&garbage, 0xFF, sizeof garbage);
    garbage.tag = RH_SHAPE_ORIENTED_BOX;
    garbage.flags = 0;
    garbage.data.oriented_box = cube;
    STATUS(t, rh_shape_check(&garbage), ok, "oriented box in a record of 0xFF bytes");
    STATUS(t, intersect(t, &garbage, 1, &ahead, 0.0f, INFINITY, &h), ok,
           "oriented box in a record of 0xFF bytes, queried");

    /* A bad oriented box after the hit, and rh_any_hit past its hit. */
    rh_shape scene[3];
    scene[0] = sphere_record(sphere_of(0.0f, 0.0f, 10.0f, 2.0f));
    scene[1] = oriented_box_record(cube);
    scene[2] = oriented_box_record(oriented_box_of(vec_of(0.0f, 0.0f, 100.0f),
                                                   vec_of(1.0f, 1.0f, 1.0f), 0.0f, 0.0f, 0.0f,
                                                   0.5f));
    rh_status first = has_family(RH_SHAPE_SPHERE)
                          ? in_family(O, RH_ERR_ORIENTED_BOX_ROTATION_NOT_UNIT)
                          : RH_ERR_NOT_COMPILED_IN;
    STATUS(t, intersect(t, scene, 3, &ahead, 0.0f, INFINITY, NULL), first,
           "bad oriented box after the hit");
    STATUS(t, rh_any_hit(scene, 3, &ahead, 0.0f, INFINITY), first,
           "rh_any_hit: bad oriented box after a hit");
    scene[2] = sphere_record(sphere_of(0.0f, 0.0f, 20.0f, 1.0f));
    rh_status both = !has_family(RH_SHAPE_SPHERE) ? RH_ERR_NOT_COMPILED_IN : ok;
    STATUS(t, intersect(t, scene, 3, &ahead, 0.0f, INFINITY, &h), both,
           "sphere, oriented box, sphere");
    if (both == RH_OK) {
        CHECK(t, h.t == 4.0f && h.shape == 1, "sphere, oriented box, sphere: the box, t = 4");
    }

    /* The range and the ray before the box; pointers before all. */
    every_query(t, &scene[1], &ahead, NAN, 1.0f, RH_ERR_RANGE_NAN, "oriented box, range NaN");
    every_query(t, &scene[1], &ahead, 5.0f, 5.0f, RH_ERR_RANGE_EMPTY, "oriented box, range empty");
    rh_ray far_ray = ray_of(PAST_MAX_COORD, 0.0f, 0.0f, 0.0f, 0.0f, 1.0f);
    every_query(t, &scene[1], &far_ray, 0.0f, INFINITY, RH_ERR_RAY_ORIGIN_TOO_FAR,
                "oriented box, origin 2^41");
    rh_ray nan_ray = ray_of(0.0f, 0.0f, 0.0f, NAN, 0.0f, 1.0f);
    every_query(t, &scene[1], &nan_ray, 0.0f, INFINITY, RH_ERR_RAY_DIRECTION_NOT_FINITE,
                "oriented box, direction NaN");
    unsigned char out_bytes[sizeof(rh_hit) + 8];
    rh_hit *misaligned_out = (rh_hit *)(void *)(out_bytes + 2);
    fill_sentinel(&h);
    STATUS(t, oriented_box_intersect(t, NULL, &ahead, 0.0f, INFINITY, NULL), RH_ERR_NULL_POINTER,
           "rh_oriented_box_intersect(oriented_box NULL)");
    STATUS(t, oriented_box_intersect(t, &cube, NULL, 0.0f, INFINITY, NULL), RH_ERR_NULL_POINTER,
           "rh_oriented_box_intersect(ray NULL)");
    STATUS(t, rh_oriented_box_intersect(&cube, &ahead, 0.0f, INFINITY, NULL), RH_ERR_NULL_POINTER,
           "rh_oriented_box_intersect(out_hit NULL)");
    STATUS(t,
           oriented_box_intersect(t, misaligned_copy(&cube, sizeof cube), &ahead, 0.0f, INFINITY,
                                  NULL),
           RH_ERR_MISALIGNED, "rh_oriented_box_intersect(oriented_box misaligned)");
    STATUS(t,
           oriented_box_intersect(t, &cube, misaligned_copy(&ahead, sizeof ahead), 0.0f, INFINITY,
                                  NULL),
           RH_ERR_MISALIGNED, "rh_oriented_box_intersect(ray misaligned)");
    STATUS(t, rh_oriented_box_intersect(&cube, &ahead, 0.0f, INFINITY, misaligned_out),
           RH_ERR_MISALIGNED, "rh_oriented_box_intersect(out_hit misaligned)");
    STATUS(t,
           oriented_box_intersect(t, misaligned_copy(&cube, sizeof cube), NULL, 0.0f, INFINITY,
                                  NULL),
           RH_ERR_MISALIGNED, "oriented box misaligned before ray NULL");
    STATUS(t, rh_oriented_box_intersect(&cube, &ahead, NAN, INFINITY, NULL), RH_ERR_NULL_POINTER,
           "oriented box: out_hit NULL before the range");
    rh_oriented_box bad_box = cube;
    bad_box.half_extents.x = 0.0f;
    STATUS(t, rh_oriented_box_intersect(&bad_box, NULL, 0.0f, INFINITY, &h), RH_ERR_NULL_POINTER,
           "oriented box: ray NULL before the box");
    CHECK(t, untouched(&h), "oriented box: no write after RH_ERR_NULL_POINTER");
}

/* ---- polygons -------------------------------------------------------------- */

/* The square (0, 0)-(4, 4) at z = 10, wound counter-clockwise seen from +z
 * (its normal +z) and clockwise (its normal -z). */
static const rh_vec3 square_ccw[4] = {{0, 0, 10}, {4, 0, 10}, {4, 4, 10}, {0, 4, 10}};
static const rh_vec3 square_cw[4] = {{0, 0, 10}, {0, 4, 10}, {4, 4, 10}, {4, 0, 10}};
/* An L: the square without its quarter (2, 2)-(4, 4). */
static const rh_vec3 ell[6] = {{0, 0, 10}, {4, 0, 10}, {4, 2, 10},
                               {2, 2, 10}, {2, 4, 10}, {0, 4, 10}};
/* Two quads sharing the edge x = 2. */
static const rh_vec3 quad_a[4] = {{0, 0, 10}, {2, 0, 10}, {2, 2, 10}, {0, 2, 10}};
static const rh_vec3 quad_b[4] = {{2, 0, 10}, {4, 0, 10}, {4, 2, 10}, {2, 2, 10}};

static void check_polygons(rh_tally *t)
{
    const uint32_t G = RH_FAMILY_POLYGON;
    rh_status ok = in_family(G, RH_OK), miss = in_family(G, RH_MISS);
    rh_hit h;
    rh_ray below = ray_of(1.0f, 1.0f, 0.0f, 0.0f, 0.0f, 1.0f);
    rh_ray above = ray_of(1.0f, 1.0f, 20.0f, 0.0f, 0.0f, -1.0f);

    /* The normal is the winding's, whichever side the ray comes from. */
    STATUS(t, polygon_intersect(t, square_ccw, 4, 0, &below, 0.0f, INFINITY, &h), ok,
           "square from below");
    if (ok == RH_OK) {
        CHECK(t, h.t == 10.0f && h.normal.x == 0.0f && h.normal.y == 0.0f &&
                     h.normal.z == 1.0f && !h.entering && h.shape == 0,
              "square from below: t = 10, normal +z, leaving");
        CHECK(t, h.point.x == 1.0f && h.point.y == 1.0f && h.point.z == 10.0f,
              "square from below: point (1, 1, 10)");
        CHECK(t, isfinite(h.error) && h.error >= 0.0f, "square: error finite");
    }
    STATUS(t, polygon_intersect(t, square_cw, 4, 0, &below, 0.0f, INFINITY, &h), ok,
           "clockwise square from below");
    if (ok == RH_OK) {
        CHECK(t, h.t == 10.0f && h.normal.x == 0.0f && h.normal.y == 0.0f &&
                     h.normal.z == -1.0f && h.entering,
              "clockwise square from below: t = 10, normal -z, entering");
    }
    /* One-sided: only crossings against the normal. */
    STATUS(t, polygon_intersect(t, square_ccw, 4, RH_FLAG_ONE_SIDED, &below, 0.0f, INFINITY, NULL),
           miss, "one-sided square from behind: culled");
    STATUS(t, polygon_intersect(t, square_ccw, 4, RH_FLAG_ONE_SIDED, &above, 0.0f, INFINITY, &h),
           ok, "one-sided square from the front");
    if (ok == RH_OK) {
        CHECK(t, h.t == 10.0f && h.normal.z == 1.0f && h.entering,
              "one-sided square from the front: t = 10, entering");
    }
    STATUS(t, polygon_intersect(t, square_cw, 4, RH_FLAG_ONE_SIDED, &above, 0.0f, INFINITY, NULL),
           miss, "one-sided clockwise square from above: culled");
    STATUS(t, polygon_intersect(t, square_cw, 4, RH_FLAG_ONE_SIDED, &below, 0.0f, INFINITY, &h), ok,
           "one-sided clockwise square from below");
    if (ok == RH_OK) {
        CHECK(t, h.t == 10.0f && h.normal.z == -1.0f && h.entering,
              "one-sided clockwise square from below: t = 10, normal -z");
    }
    STATUS(t, polygon_intersect(t, square_ccw, 4, 0, &below, 0.0f, 10.0f, NULL), miss,
           "square, range (0, 10) open");
    rh_ray beside = ray_of(5.0f, 5.0f, 0.0f, 0.0f, 0.0f, 1.0f);
    STATUS(t, polygon_intersect(t, square_ccw, 4, 0, &beside, 0.0f, INFINITY, NULL), miss,
           "beside the square");
    rh_ray parallel = ray_of(-1.0f, 1.0f, 10.0f, 1.0f, 0.0f, 0.0f);
    STATUS(t, polygon_intersect(t, square_ccw, 4, 0, &parallel, 0.0f, INFINITY, NULL), miss,
           "in the square's plane");

    /* Concave: the notch misses, the arms hit. */
    rh_ray notch = ray_of(3.0f, 3.0f, 0.0f, 0.0f, 0.0f, 1.0f);
    STATUS(t, polygon_intersect(t, ell, 6, 0, &notch, 0.0f, INFINITY, NULL), miss,
           "the L's notch");
    static const float arms[3][2] = {{1.0f, 3.0f}, {3.0f, 1.0f}, {1.0f, 1.0f}};
    for (size_t i = 0; i < 3; i++) {
        rh_ray r = ray_of(arms[i][0], arms[i][1], 0.0f, 0.0f, 0.0f, 1.0f);
        STATUS(t, polygon_intersect(t, ell, 6, 0, &r, 0.0f, INFINITY, &h), ok, "the L's arm");
        if (ok == RH_OK) {
            CHECK(t, h.t == 10.0f && h.normal.z == 1.0f, "the L's arm: t = 10, normal +z");
        }
    }

    /* Watertight: a ray through the shared edge hits exactly one quad (and
     * the other misses, not refuses). */
    if (has_family(G)) {
        /* Inside the union: its ends (2, 0) and (2, 2) are on its boundary,
         * where a ray may miss both. */
        static const float edge[4][2] = {
            {2.0f, 0.5f}, {2.0f, 1.0f}, {2.0f, 1.5f}, {2.0f, 0.0625f}};
        for (size_t i = 0; i < 4; i++) {
            rh_ray r = ray_of(edge[i][0], edge[i][1], 0.0f, 0.0f, 0.0f, 1.0f);
            rh_status a = polygon_intersect(t, quad_a, 4, 0, &r, 0.0f, INFINITY, NULL);
            rh_status b = polygon_intersect(t, quad_b, 4, 0, &r, 0.0f, INFINITY, NULL);
            CHECK(t, (a == RH_OK && b == RH_MISS) || (a == RH_MISS && b == RH_OK),
                  "a ray through the quads' shared edge hits exactly one");
        }
    }

    /* Every status, in rayhit's order. */
    static const struct {
        rh_vec3 v[5];
        size_t count;
        rh_status want;
        const char *what;
    } polygons[] = {
        {{{0, 0, 0}, {1, 0, 0}}, 2, RH_ERR_POLYGON_TOO_FEW_VERTICES, "two vertices"},
        {{{0, 0, 0}}, 0, RH_ERR_POLYGON_TOO_FEW_VERTICES, "no vertices"},
        {{{NAN, 0, 0}, {1, 0, 0}}, 2, RH_ERR_POLYGON_TOO_FEW_VERTICES,
         "too few before not finite"},
        {{{NAN, 0, 0}, {1, 0, 0}, {0, 1, 0}}, 3, RH_ERR_POLYGON_VERTEX_NOT_FINITE, "v0 x NaN"},
        {{{0, 0, 0}, {1, INFINITY, 0}, {0, 1, 0}}, 3, RH_ERR_POLYGON_VERTEX_NOT_FINITE,
         "v1 y inf"},
        {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 1, -INFINITY}}, 4,
         RH_ERR_POLYGON_VERTEX_NOT_FINITE, "v3 z -inf"},
        {{{0, 0, 0}, {NAN, 0, 0}, {PAST_MAX_COORD, 0, 0}}, 3, RH_ERR_POLYGON_VERTEX_NOT_FINITE,
         "v1 NaN before v2 too far"},
        /* Every vertex is checked for finiteness before any for range. */
        {{{0, 0, PAST_MAX_COORD}, {NAN, 0, 0}, {0, 1, 0}}, 3, RH_ERR_POLYGON_VERTEX_NOT_FINITE,
         "v1 NaN before v0 too far"},
        {{{0, 0, PAST_MAX_COORD}, {1, 0, 0}, {0, 1, 0}}, 3, RH_ERR_POLYGON_VERTEX_TOO_FAR,
         "v0 z 2^41"},
        {{{0, 0, 0}, {1, 0, 0}, {0, -PAST_MAX_COORD, 0}}, 3, RH_ERR_POLYGON_VERTEX_TOO_FAR,
         "v2 y -2^41"},
        {{{0, 0, 0}, {0, 0, 0}, {PAST_MAX_COORD, 0, 0}}, 3, RH_ERR_POLYGON_VERTEX_TOO_FAR,
         "too far before repeated"},
        {{{0, 0, 0}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, 4, RH_ERR_POLYGON_REPEATED_VERTEX,
         "v0 = v1"},
        {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 0}}, 4, RH_ERR_POLYGON_REPEATED_VERTEX,
         "last = first"},
        {{{-0.0f, 0, 0}, {0, 0, 0}, {1, 1, 0}}, 3, RH_ERR_POLYGON_REPEATED_VERTEX, "-0 = 0"},
        {{{0, 0, 0}, {1e-30f, 1e-30f, 0}, {1e-30f, 1e-30f, 0}}, 3,
         RH_ERR_POLYGON_REPEATED_VERTEX, "repeated before too small"},
        {{{0, 0, 0}, {1.0f / PAST_MAX_COORD, 0, 0}, {0, 1.0f / PAST_MAX_COORD, 0}}, 3,
         RH_ERR_POLYGON_TOO_SMALL, "extent 2^-41"},
        {{{0, 0, 0}, {1e-30f, 0, 0}, {2e-30f, 0, 0}}, 3, RH_ERR_POLYGON_TOO_SMALL,
         "too small before degenerate"},
        {{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, 3, RH_ERR_POLYGON_DEGENERATE, "collinear"},
        {{{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}}, 4, RH_ERR_POLYGON_DEGENERATE,
         "four collinear"},
        {{{0, 0, 0}, {2, 2, 0}, {2, 0, 0}, {0, 2, 0}}, 4, RH_ERR_POLYGON_DEGENERATE,
         "a bow tie: zero area"},
        {{{0, 0, 10}, {4, 0, 10}, {4, 4, 11}, {0, 4, 10}}, 4, RH_ERR_POLYGON_NOT_PLANAR,
         "a vertex 1 off the plane"},
        {{{0, 0, 0}, {4, 0, 0}, {4, 4, 0.01f}, {0, 4, 0}}, 4, RH_ERR_POLYGON_NOT_PLANAR,
         "a vertex 1/400 of the extent off the plane"},
        {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, 3, RH_OK, "a triangle"},
        {{{0, 0, 0}, {1.0f / MAX_COORD, 0, 0}, {0, 1.0f / MAX_COORD, 0}}, 3, RH_OK,
         "extent 2^-40"},
        {{{-MAX_COORD, 0, 0}, {MAX_COORD, 0, 0}, {0, MAX_COORD, MAX_COORD}}, 3, RH_OK,
         "vertices at 2^40"},
        {{{0, 0, 0}, {1, 0, 0}, {0.5f, 1e-3f, 0}}, 3, RH_OK, "thin, not degenerate"},
    };
    rh_ray ray = ray_of(0.25f, 0.25f, -5.0f, 0.0f, 0.0f, 1.0f);
    rh_ray zero = ray_of(0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f);
    for (size_t i = 0; i < sizeof polygons / sizeof polygons[0]; i++) {
        const rh_vec3 *v = polygons[i].v;
        size_t n = polygons[i].count;
        rh_status want = in_family(G, polygons[i].want);
        for (uint32_t flags = 0; flags <= RH_FLAG_ONE_SIDED; flags++) {
            rh_status got = polygon_intersect(t, v, n, flags, &ray, 0.0f, INFINITY, NULL);
            if (want == RH_OK) {
                CHECK(t, got == RH_OK || got == RH_MISS, polygons[i].what);
                continue;
            }
            STATUS(t, got, want, polygons[i].what);
            /* The range and the ray are refused before the vertices, and
             * the flags too. */
            STATUS(t, polygon_intersect(t, v, n, flags, &ray, NAN, INFINITY, NULL),
                   RH_ERR_RANGE_NAN, polygons[i].what);
            STATUS(t, polygon_intersect(t, v, n, flags, &zero, 0.0f, INFINITY, NULL),
                   RH_ERR_RAY_DIRECTION_ZERO, polygons[i].what);
            STATUS(t, polygon_intersect(t, v, n, flags | 2, &ray, 0.0f, INFINITY, NULL),
                   in_family(G, RH_ERR_BAD_FLAGS), polygons[i].what);
        }
    }

    /* Flags: 0 and RH_FLAG_ONE_SIDED only; after the range and the ray. */
    STATUS(t, polygon_intersect(t, square_ccw, 4, 2, &below, 0.0f, INFINITY, NULL),
           in_family(G, RH_ERR_BAD_FLAGS), "polygon flag 2");
    STATUS(t, polygon_intersect(t, square_ccw, 4, 0x80000000u, &below, 0.0f, INFINITY, NULL),
           in_family(G, RH_ERR_BAD_FLAGS), "polygon flag 31");
    STATUS(t, polygon_intersect(t, square_ccw, 4, 2, &below, 1.0f, 1.0f, NULL),
           RH_ERR_RANGE_EMPTY, "polygon: range before flags");
    STATUS(t, polygon_intersect(t, square_ccw, 4, 2, &zero, 0.0f, INFINITY, NULL),
           RH_ERR_RAY_DIRECTION_ZERO, "polygon: ray before flags");

    /* The count is checked before any vertex is read, so these calls are
     * safe with a 4-vertex array only because they are refused first (a
     * library that read past it would show under AddressSanitizer). */
    STATUS(t,
           polygon_intersect(t, square_ccw, (size_t)RH_MAX_POLYGON_VERTICES + 1, 0, &below, 0.0f,
                             INFINITY, NULL),
           RH_ERR_POLYGON_TOO_MANY_VERTICES, "RH_MAX_POLYGON_VERTICES + 1 vertices");
    STATUS(t, polygon_intersect(t, square_ccw, SIZE_MAX, 0, &below, 0.0f, INFINITY, NULL),
           RH_ERR_POLYGON_TOO_MANY_VERTICES, "SIZE_MAX vertices");
    STATUS(t,
           polygon_intersect(t, square_ccw, (size_t)RH_MAX_POLYGON_VERTICES + 1, 2, &zero, NAN,
                             INFINITY, NULL),
           RH_ERR_POLYGON_TOO_MANY_VERTICES, "polygon: count before range, ray and flags");

    /* Pointers: in parameter order, each NULL then misaligned, before the
     * count; NULL vertices are allowed only with count 0, which is then
     * too few (after the range and the ray). */
    unsigned char out_bytes[sizeof(rh_hit) + 8];
    rh_hit *misaligned_out = (rh_hit *)(void *)(out_bytes + 2);
    fill_sentinel(&h);
    STATUS(t, polygon_intersect(t, NULL, 3, 0, &below, 0.0f, INFINITY, NULL), RH_ERR_NULL_POINTER,
           "rh_polygon_intersect(vertices NULL, count 3)");
    STATUS(t, polygon_intersect(t, NULL, SIZE_MAX, 0, &below, 0.0f, INFINITY, NULL),
           RH_ERR_NULL_POINTER, "vertices NULL before the count");
    STATUS(t, polygon_intersect(t, square_ccw, 4, 0, NULL, 0.0f, INFINITY, NULL),
           RH_ERR_NULL_POINTER, "rh_polygon_intersect(ray NULL)");
    STATUS(t, rh_polygon_intersect(square_ccw, 4, 0, &below, 0.0f, INFINITY, NULL),
           RH_ERR_NULL_POINTER, "rh_polygon_intersect(out_hit NULL)");
    STATUS(t, polygon_intersect(t, NULL, 0, 0, &below, 0.0f, INFINITY, NULL),
           in_family(G, RH_ERR_POLYGON_TOO_FEW_VERTICES), "vertices NULL, count 0");
    STATUS(t, polygon_intersect(t, NULL, 0, 0, &below, NAN, INFINITY, NULL), RH_ERR_RANGE_NAN,
           "vertices NULL, count 0: the range first");
    STATUS(t, polygon_intersect(t, NULL, 0, 0, &zero, 0.0f, INFINITY, NULL),
           RH_ERR_RAY_DIRECTION_ZERO, "vertices NULL, count 0: the ray first");
    STATUS(t, polygon_intersect(t, NULL, 0, 2, &below, 0.0f, INFINITY, NULL),
           in_family(G, RH_ERR_BAD_FLAGS), "vertices NULL, count 0: the flags first");
    STATUS(t,
           polygon_intersect(t, misaligned_copy(square_ccw, sizeof square_ccw), 4, 0, &below, 0.0f,
                             INFINITY, NULL),
           RH_ERR_MISALIGNED, "rh_polygon_intersect(vertices misaligned)");
    STATUS(t,
           polygon_intersect(t, misaligned_copy(square_ccw, sizeof square_ccw), 0, 0, &below, 0.0f,
                             INFINITY, NULL),
           RH_ERR_MISALIGNED, "rh_polygon_intersect(vertices misaligned, count 0)");
    STATUS(t,
           polygon_intersect(t, square_ccw, 4, 0, misaligned_copy(&below, sizeof below), 0.0f,
                             INFINITY, NULL),
           RH_ERR_MISALIGNED, "rh_polygon_intersect(ray misaligned)");
    STATUS(t, rh_polygon_intersect(square_ccw, 4, 0, &below, 0.0f, INFINITY, misaligned_out),
           RH_ERR_MISALIGNED, "rh_polygon_intersect(out_hit misaligned)");
    STATUS(t,
           polygon_intersect(t, misaligned_copy(square_ccw, sizeof square_ccw), 4, 0, NULL, 0.0f,
                             INFINITY, NULL),
           RH_ERR_MISALIGNED, "vertices misaligned before ray NULL");
    STATUS(t, rh_polygon_intersect(square_ccw, 4, 0, NULL, 0.0f, INFINITY, misaligned_out),
           RH_ERR_NULL_POINTER, "polygon: ray NULL before out_hit misaligned");
    STATUS(t, rh_polygon_intersect(square_ccw, SIZE_MAX, 0, &below, NAN, INFINITY, NULL),
           RH_ERR_NULL_POINTER, "polygon: out_hit NULL before the count and the range");
    STATUS(t, rh_polygon_intersect(square_ccw, 4, 0, NULL, 0.0f, INFINITY, &h),
           RH_ERR_NULL_POINTER, "polygon: ray NULL");
    CHECK(t, untouched(&h), "polygon: no write after RH_ERR_NULL_POINTER");
}

/* ---- meshes ----------------------------------------------------------------- */

/* The square (0, 0)-(4, 4) at z = 10 as two triangles, counter-clockwise
 * seen from +z, sharing the diagonal (0, 0)-(4, 4): triangle 0 below it
 * (x > y), triangle 1 above. */
static const uint32_t square_indices[6] = {0, 1, 2, 0, 2, 3};
/* Vertices for bad triangles: 0-2 collinear, 3 NaN, 4 too far, 5 off the
 * line, 6 and 7 within 1e-30 of 0. */
static const rh_vec3 odd_vertices[8] = {
    {0, 0, 0},   {1, 0, 0}, {2, 0, 0},     {NAN, 0, 0}, {0, 0, PAST_MAX_COORD},
    {0, 1, 0},   {1e-30f, 0, 0}, {0, 1e-30f, 0}};

static void check_meshes(rh_tally *t)
{
    const uint32_t T = RH_SHAPE_TRIANGLE;
    rh_status ok = in_family(T, RH_OK), miss = in_family(T, RH_MISS);
    rh_hit h;
    rh_ray below = ray_of(3.0f, 1.0f, 0.0f, 0.0f, 0.0f, 1.0f);

    STATUS(t, mesh_intersect(t, square_ccw, 4, square_indices, 2, 0, &below, 0.0f, INFINITY, &h),
           ok, "mesh: under triangle 0");
    if (ok == RH_OK) {
        CHECK(t, h.t == 10.0f && h.normal.x == 0.0f && h.normal.y == 0.0f &&
                     h.normal.z == 1.0f && !h.entering && h.shape == 0,
              "mesh: triangle 0, t = 10, normal +z, leaving");
        CHECK(t, h.point.x == 3.0f && h.point.y == 1.0f && h.point.z == 10.0f,
              "mesh: point (3, 1, 10)");
    }
    rh_ray upper = ray_of(1.0f, 3.0f, 0.0f, 0.0f, 0.0f, 1.0f);
    STATUS(t, mesh_intersect(t, square_ccw, 4, square_indices, 2, 0, &upper, 0.0f, INFINITY, &h),
           ok, "mesh: under triangle 1");
    if (ok == RH_OK) {
        CHECK(t, h.t == 10.0f && h.shape == 1, "mesh: triangle 1, t = 10");
    }
    /* The same answer as the triangle record. */
    if (ok == RH_OK) {
        rh_triangle tri1 = triangle_of(square_ccw[0], square_ccw[2], square_ccw[3]);
        rh_hit ht;
        STATUS(t, triangle_intersect(t, &tri1, 0, &upper, 0.0f, INFINITY, &ht), RH_OK,
               "triangle 1 as a record");
        CHECK(t, memcmp(&h.t, &ht.t, sizeof h.t) == 0 &&
                     memcmp(&h.normal, &ht.normal, sizeof h.normal) == 0 &&
                     memcmp(&h.error, &ht.error, sizeof h.error) == 0,
              "mesh triangle 1: the record's t, normal and error");
    }
    rh_ray above = ray_of(1.0f, 3.0f, 20.0f, 0.0f, 0.0f, -1.0f);
    STATUS(t,
           mesh_intersect(t, square_ccw, 4, square_indices, 2, RH_FLAG_ONE_SIDED, &upper, 0.0f,
                          INFINITY, NULL),
           miss, "one-sided mesh from behind: culled");
    STATUS(t,
           mesh_intersect(t, square_ccw, 4, square_indices, 2, RH_FLAG_ONE_SIDED, &above, 0.0f,
                          INFINITY, &h),
           ok, "one-sided mesh from the front");
    if (ok == RH_OK) {
        CHECK(t, h.t == 10.0f && h.entering && h.shape == 1, "one-sided mesh: t = 10, entering");
    }
    rh_ray beside = ray_of(5.0f, 5.0f, 0.0f, 0.0f, 0.0f, 1.0f);
    STATUS(t, mesh_intersect(t, square_ccw, 4, square_indices, 2, 0, &beside, 0.0f, INFINITY, NULL),
           miss, "beside the mesh");
    STATUS(t, mesh_intersect(t, square_ccw, 4, square_indices, 2, 0, &below, 0.0f, 10.0f, NULL),
           miss, "mesh, range (0, 10) open");

    /* Watertight: through the shared diagonal, the mesh hits once and
     * exactly one of its triangles on its own does. */
    if (has_family(T)) {
        static const float diagonal[4][2] = {{2.0f, 2.0f}, {1.0f, 1.0f}, {3.0f, 3.0f},
                                             {0.25f, 0.25f}};
        for (size_t i = 0; i < 4; i++) {
            rh_ray r = ray_of(diagonal[i][0], diagonal[i][1], 0.0f, 0.0f, 0.0f, 1.0f);
            rh_status a = mesh_intersect(t, square_ccw, 4, square_indices, 1, 0, &r, 0.0f,
                                         INFINITY, NULL);
            rh_status b = mesh_intersect(t, square_ccw, 4, square_indices + 3, 1, 0, &r, 0.0f,
                                         INFINITY, NULL);
            CHECK(t, (a == RH_OK && b == RH_MISS) || (a == RH_MISS && b == RH_OK),
                  "a ray through the mesh's diagonal hits exactly one triangle");
            STATUS(t,
                   mesh_intersect(t, square_ccw, 4, square_indices, 2, 0, &r, 0.0f, INFINITY, &h),
                   RH_OK, "the mesh through its diagonal");
            CHECK(t, h.t == 10.0f && h.shape == (a == RH_OK ? 0u : 1u),
                  "the mesh through its diagonal: t = 10, the triangle that hits alone");
        }
    }

    /* Empty meshes miss, with or without pointers; a vertex array with no
     * triangles too. */
    STATUS(t, mesh_intersect(t, NULL, 0, NULL, 0, 0, &below, 0.0f, INFINITY, NULL), miss,
           "mesh of nothing, NULL arrays");
    STATUS(t, mesh_intersect(t, square_ccw, 4, NULL, 0, 0, &below, 0.0f, INFINITY, NULL), miss,
           "mesh of no triangles");
    STATUS(t, mesh_intersect(t, NULL, 0, square_indices, 1, 0, &below, 0.0f, INFINITY, NULL),
           in_family(T, RH_ERR_MESH_INDEX_OUT_OF_RANGE), "a triangle over no vertices");

    /* Each triangle in order: its indices, then its vertices' errors. */
    static const struct {
        uint32_t idx[6];
        size_t triangles;
        rh_status want;
        const char *what;
    } meshes[] = {
        {{0, 1, 8}, 1, RH_ERR_MESH_INDEX_OUT_OF_RANGE, "index 8 of 8 vertices"},
        {{UINT32_MAX, 1, 5}, 1, RH_ERR_MESH_INDEX_OUT_OF_RANGE, "index UINT32_MAX"},
        {{0, 0, 1}, 1, RH_ERR_TRIANGLE_REPEATED_VERTEX, "an index repeated"},
        {{0, 1, 2}, 1, RH_ERR_TRIANGLE_COLLINEAR, "collinear"},
        {{0, 6, 7}, 1, RH_ERR_TRIANGLE_TOO_SMALL, "edges 1e-30"},
        {{0, 1, 3}, 1, RH_ERR_TRIANGLE_VERTEX_NOT_FINITE, "a NaN vertex"},
        {{4, 1, 5}, 1, RH_ERR_TRIANGLE_VERTEX_TOO_FAR, "a vertex at 2^41"},
        {{4, 3, 5}, 1, RH_ERR_TRIANGLE_VERTEX_TOO_FAR, "v0 too far before v1 NaN"},
        {{0, 0, 9}, 1, RH_ERR_MESH_INDEX_OUT_OF_RANGE, "indices before vertices"},
        {{0, 1, 2, 0, 1, 9}, 2, RH_ERR_TRIANGLE_COLLINEAR, "triangle 0 before triangle 1"},
        {{0, 1, 5, 0, 1, 9}, 2, RH_ERR_MESH_INDEX_OUT_OF_RANGE, "a bad index in triangle 1"},
        {{0, 1, 5, 3, 1, 5}, 2, RH_ERR_TRIANGLE_VERTEX_NOT_FINITE, "a NaN in triangle 1"},
        {{0, 1, 5, 1, 2, 5}, 2, RH_OK, "unused NaN and far vertices are not read"},
    };
    rh_ray ray = ray_of(0.25f, 0.25f, -5.0f, 0.0f, 0.0f, 1.0f);
    rh_ray zero = ray_of(0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f);
    for (size_t i = 0; i < sizeof meshes / sizeof meshes[0]; i++) {
        const uint32_t *idx = meshes[i].idx;
        size_t n = meshes[i].triangles;
        rh_status want = in_family(T, meshes[i].want);
        for (uint32_t flags = 0; flags <= RH_FLAG_ONE_SIDED; flags++) {
            rh_status got = mesh_intersect(t, odd_vertices, 8, idx, n, flags, &ray, 0.0f, INFINITY,
                                           &h);
            if (want == RH_OK) {
                /* From behind the winding: one-sided culls it. */
                STATUS(t, got, flags ? RH_MISS : RH_OK, meshes[i].what);
                CHECK(t, flags || (h.t == 5.0f && h.shape == 0), meshes[i].what);
                continue;
            }
            STATUS(t, got, want, meshes[i].what);
            STATUS(t, mesh_intersect(t, odd_vertices, 8, idx, n, flags, &ray, NAN, 1.0f, NULL),
                   RH_ERR_RANGE_NAN, meshes[i].what);
            STATUS(t, mesh_intersect(t, odd_vertices, 8, idx, n, flags, &zero, 0.0f, 1.0f, NULL),
                   RH_ERR_RAY_DIRECTION_ZERO, meshes[i].what);
            STATUS(t, mesh_intersect(t, odd_vertices, 8, idx, n, flags | 4, &ray, 0.0f, 1.0f, NULL),
                   in_family(T, RH_ERR_BAD_FLAGS), meshes[i].what);
        }
    }
    STATUS(t, mesh_intersect(t, square_ccw, 4, square_indices, 2, 2, &below, 0.0f, INFINITY, NULL),
           in_family(T, RH_ERR_BAD_FLAGS), "mesh flag 2");

    /* The counts are checked before either array is read, so a 4-vertex,
     * 2-triangle mesh is safe here only because it is refused first. */
    STATUS(t,
           mesh_intersect(t, square_ccw, RH_MAX_MESH_VERTICES + 1, square_indices, 2, 0, &below,
                          0.0f, INFINITY, NULL),
           RH_ERR_MESH_TOO_MANY_VERTICES, "RH_MAX_MESH_VERTICES + 1 vertices");
    STATUS(t,
           mesh_intersect(t, square_ccw, SIZE_MAX, square_indices, 2, 0, &below, 0.0f, INFINITY,
                          NULL),
           RH_ERR_MESH_TOO_MANY_VERTICES, "SIZE_MAX vertices");
    STATUS(t,
           mesh_intersect(t, square_ccw, 4, square_indices, RH_MAX_SHAPES + 1, 0, &below, 0.0f,
                          INFINITY, NULL),
           RH_ERR_TOO_MANY_SHAPES, "RH_MAX_SHAPES + 1 triangles");
    STATUS(t,
           mesh_intersect(t, square_ccw, 4, square_indices, SIZE_MAX, 0, &below, 0.0f, INFINITY,
                          NULL),
           RH_ERR_TOO_MANY_SHAPES, "SIZE_MAX triangles");
    STATUS(t,
           mesh_intersect(t, square_ccw, RH_MAX_MESH_VERTICES + 1, square_indices,
                          RH_MAX_SHAPES + 1, 0, &below, 0.0f, INFINITY, NULL),
           RH_ERR_MESH_TOO_MANY_VERTICES, "vertex count before triangle count");
    STATUS(t,
           mesh_intersect(t, square_ccw, 4, square_indices, RH_MAX_SHAPES + 1, 2, &zero, NAN,
                          INFINITY, NULL),
           RH_ERR_TOO_MANY_SHAPES, "triangle count before range, ray and flags");

    /* Pointers in parameter order, each NULL then misaligned, before the
     * counts. */
    unsigned char out_bytes[sizeof(rh_hit) + 8];
    rh_hit *misaligned_out = (rh_hit *)(void *)(out_bytes + 2);
    fill_sentinel(&h);
    STATUS(t, mesh_intersect(t, NULL, 4, square_indices, 2, 0, &below, 0.0f, INFINITY, NULL),
           RH_ERR_NULL_POINTER, "rh_mesh_intersect(vertices NULL, count 4)");
    STATUS(t, mesh_intersect(t, square_ccw, 4, NULL, 2, 0, &below, 0.0f, INFINITY, NULL),
           RH_ERR_NULL_POINTER, "rh_mesh_intersect(indices NULL, 2 triangles)");
    STATUS(t, mesh_intersect(t, square_ccw, 4, square_indices, 2, 0, NULL, 0.0f, INFINITY, NULL),
           RH_ERR_NULL_POINTER, "rh_mesh_intersect(ray NULL)");
    STATUS(t, rh_mesh_intersect(square_ccw, 4, square_indices, 2, 0, &below, 0.0f, INFINITY, NULL),
           RH_ERR_NULL_POINTER, "rh_mesh_intersect(out_hit NULL)");
    STATUS(t,
           mesh_intersect(t, misaligned_copy(square_ccw, sizeof square_ccw), 4, square_indices, 2,
                          0, &below, 0.0f, INFINITY, NULL),
           RH_ERR_MISALIGNED, "rh_mesh_intersect(vertices misaligned)");
    STATUS(t,
           mesh_intersect(t, square_ccw, 4, misaligned_copy(square_indices, sizeof square_indices),
                          2, 0, &below, 0.0f, INFINITY, NULL),
           RH_ERR_MISALIGNED, "rh_mesh_intersect(indices misaligned)");
    STATUS(t,
           mesh_intersect(t, square_ccw, 4, misaligned_copy(square_indices, sizeof square_indices),
                          0, 0, &below, 0.0f, INFINITY, NULL),
           RH_ERR_MISALIGNED, "rh_mesh_intersect(indices misaligned, no triangles)");
    STATUS(t,
           mesh_intersect(t, square_ccw, 4, square_indices, 2, 0,
                          misaligned_copy(&below, sizeof below), 0.0f, INFINITY, NULL),
           RH_ERR_MISALIGNED, "rh_mesh_intersect(ray misaligned)");
    STATUS(t,
           rh_mesh_intersect(square_ccw, 4, square_indices, 2, 0, &below, 0.0f, INFINITY,
                             misaligned_out),
           RH_ERR_MISALIGNED, "rh_mesh_intersect(out_hit misaligned)");
    STATUS(t,
           mesh_intersect(t, misaligned_copy(square_ccw, sizeof square_ccw), 4, NULL, 2, 0, &below,
                          0.0f, INFINITY, NULL),
           RH_ERR_MISALIGNED, "vertices misaligned before indices NULL");
    STATUS(t,
           mesh_intersect(t, square_ccw, 4, misaligned_copy(square_indices, sizeof square_indices),
                          2, 0, NULL, 0.0f, INFINITY, NULL),
           RH_ERR_MISALIGNED, "indices misaligned before ray NULL");
    STATUS(t,
           rh_mesh_intersect(square_ccw, SIZE_MAX, square_indices, SIZE_MAX, 0, &below, NAN,
                             INFINITY, NULL),
           RH_ERR_NULL_POINTER, "mesh: out_hit NULL before the counts and the range");
    STATUS(t, rh_mesh_intersect(square_ccw, 4, square_indices, 2, 0, NULL, 0.0f, INFINITY, &h),
           RH_ERR_NULL_POINTER, "mesh: ray NULL");
    CHECK(t, untouched(&h), "mesh: no write after RH_ERR_NULL_POINTER");
}

/* ---- polyhedra -------------------------------------------------------------- */

/* The box -1 <= x, y <= 1, 4 <= z <= 6 as six half-spaces (face i is plane
 * i: -x, +x, -y, +y, -z, +z) and as its eight corners. */
static const rh_plane crate_planes[6] = {{-1, 0, 0, -1}, {1, 0, 0, -1}, {0, -1, 0, -1},
                                         {0, 1, 0, -1},  {0, 0, -1, 4}, {0, 0, 1, -6}};
static const rh_vec3 crate_corners[8] = {{-1, -1, 4}, {1, -1, 4}, {-1, 1, 4}, {1, 1, 4},
                                         {-1, -1, 6}, {1, -1, 6}, {-1, 1, 6}, {1, 1, 6}};

/* At most two polyhedra, static (544 bytes each; the firmware's stack is
 * small): one built, one to copy, change or fill with a pattern. */
static rh_polyhedron built_crate, scratch;

/* The bytes of the pattern that a refused build must leave alone. */
#define PATTERN 0x5A

static void fill_pattern(rh_polyhedron *p)
{
    memset(p, PATTERN, sizeof *p);
}

static int pattern_kept(const rh_polyhedron *p)
{
    const unsigned char *b = (const unsigned char *)p;
    for (size_t i = 0; i < sizeof *p; i++) {
        if (b[i] != PATTERN) {
            return 0;
        }
    }
    return 1;
}

/* 32 points on each of two circles: a prism of 34 faces, two more than
 * RH_MAX_POLYHEDRON_PLANES. */
static rh_vec3 prism[2 * 32];

static void check_polyhedron_queries(rh_tally *t, const rh_polyhedron *p, int from_points,
                                     const char *what)
{
    rh_status ok = in_family(RH_FAMILY_POLYHEDRON, RH_OK);
    rh_status miss = in_family(RH_FAMILY_POLYHEDRON, RH_MISS);
    rh_hit h;
    char detail[96];
    /* Axis rays: the face entered, or left from inside, exactly; built from
     * planes, the face index is the plane's; from points, the face's plane
     * (a power-of-two multiple of the unit one) is the one hit. */
    static const struct {
        float ray[6];
        float t, normal[3];
        int entering;
        uint32_t face;
    } axes[] = {
        {{0, 0, 0, 0, 0, 2}, 4, {0, 0, -1}, 1, 4},
        {{0, 5, 5, 0, -1, 0}, 4, {0, 1, 0}, 1, 3},
        {{-3, 0.5f, 4.5f, 1, 0, 0}, 2, {-1, 0, 0}, 1, 0},
        {{0, 0, 5, 1, 0, 0}, 1, {1, 0, 0}, 0, 1},
        {{0.5f, 0.5f, 5, 0, -3, 0}, 1.5f, {0, -1, 0}, 0, 2},
        {{0, 0, 5, 0, 0, 1}, 1, {0, 0, 1}, 0, 5},
    };
    for (size_t i = 0; i < sizeof axes / sizeof axes[0]; i++) {
        const float *r = axes[i].ray;
        rh_ray ray = ray_of(r[0], r[1], r[2], r[3], r[4], r[5]);
        snprintf(detail, sizeof detail, "%s, axis ray %lu", what, (unsigned long)i);
        STATUS(t, polyhedron_intersect(t, p, &ray, 0.0f, INFINITY, &h), ok, detail);
        if (ok != RH_OK) {
            continue;
        }
        CHECK(t, h.t == axes[i].t && h.normal.x == axes[i].normal[0] &&
                     h.normal.y == axes[i].normal[1] && h.normal.z == axes[i].normal[2] &&
                     h.entering == (axes[i].entering != 0),
              detail);
        CHECK(t, isfinite(h.error) && h.error >= 0.0f, detail);
        if (!from_points) {
            CHECK(t, h.shape == axes[i].face, detail);
        } else if (h.shape < p->count) {
            const rh_plane *f = &p->planes[h.shape];
            const float *n = axes[i].normal;
            float k = fabsf(f->a) + fabsf(f->b) + fabsf(f->c);
            CHECK(t, f->a == k * n[0] && f->b == k * n[1] && f->c == k * n[2] && k > 0.0f,
                  detail);
        } else {
            CHECK(t, 0, detail);
        }
    }
    rh_ray beside = ray_of(1.5f, 0.0f, 0.0f, 0.0f, 0.0f, 1.0f);
    STATUS(t, polyhedron_intersect(t, p, &beside, 0.0f, INFINITY, NULL), miss, what);
    rh_ray away = ray_of(0.0f, 0.0f, 0.0f, 0.0f, 0.0f, -1.0f);
    STATUS(t, polyhedron_intersect(t, p, &away, 0.0f, INFINITY, NULL), miss, what);
    rh_ray ahead = ray_of(0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 1.0f);
    STATUS(t, polyhedron_intersect(t, p, &ahead, 0.0f, 4.0f, NULL), miss, what);
    STATUS(t, polyhedron_intersect(t, p, &ahead, NAN, 4.0f, NULL), RH_ERR_RANGE_NAN, what);
    rh_ray zero = ray_of(0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f);
    STATUS(t, polyhedron_intersect(t, p, &zero, 0.0f, 4.0f, NULL), RH_ERR_RAY_DIRECTION_ZERO, what);
}

static void check_polyhedra(rh_tally *t)
{
    const uint32_t F = RH_FAMILY_POLYHEDRON;
    rh_status ok = in_family(F, RH_OK);
    rh_hit h, h2;
    rh_ray ahead = ray_of(0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 2.0f);
    rh_ray zero = ray_of(0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f);

    /* From planes: unit normals and exact offsets are kept as given. */
    memset(&built_crate, 0, sizeof built_crate);
    STATUS(t, rh_polyhedron_build(crate_planes, 6, &built_crate), ok, "build the crate");
    if (ok == RH_OK) {
        CHECK(t, built_crate.count == 6, "the crate: 6 planes");
        CHECK(t, memcmp(built_crate.planes, crate_planes, sizeof crate_planes) == 0,
              "the crate: its planes as given");
        CHECK(t, built_crate.bounds.min.x <= -1.0f && built_crate.bounds.max.z >= 6.0f,
              "the crate: its bounds around its corners");
        check_polyhedron_queries(t, &built_crate, 0, "the crate from planes");
        /* A copy is the same polyhedron, bit for bit. */
        memcpy(&scratch, &built_crate, sizeof scratch);
        STATUS(t, polyhedron_intersect(t, &built_crate, &ahead, 0.0f, INFINITY, &h), RH_OK,
               "the crate");
        STATUS(t, polyhedron_intersect(t, &scratch, &ahead, 0.0f, INFINITY, &h2), RH_OK,
               "a copy of the crate");
        CHECK(t, memcmp(&h, &h2, offsetof(rh_hit, entering)) == 0 && h.entering == h2.entering,
              "a copy of the crate answers the same bits");
    }

    /* From points: the same box (the faces' order is the hull's). */
    fill_pattern(&scratch);
    STATUS(t, rh_polyhedron_from_points(crate_corners, 8, &scratch), ok, "the crate's corners");
    if (ok == RH_OK) {
        CHECK(t, scratch.count == 6, "the crate's corners: 6 faces");
        check_polyhedron_queries(t, &scratch, 1, "the crate from corners");
    }

    /* Not built: zero-filled, or changed in any word the seal covers. */
    memset(&scratch, 0, sizeof scratch);
    STATUS(t, polyhedron_intersect(t, &scratch, &ahead, 0.0f, INFINITY, NULL),
           in_family(F, RH_ERR_POLYHEDRON_NOT_BUILT), "a zero-filled polyhedron");
    STATUS(t, polyhedron_intersect(t, &scratch, &ahead, NAN, INFINITY, NULL), RH_ERR_RANGE_NAN,
           "a zero-filled polyhedron: the range first");
    STATUS(t, polyhedron_intersect(t, &scratch, &zero, 0.0f, INFINITY, NULL),
           RH_ERR_RAY_DIRECTION_ZERO, "a zero-filled polyhedron: the ray first");
    fill_pattern(&scratch);
    STATUS(t, polyhedron_intersect(t, &scratch, &ahead, 0.0f, INFINITY, NULL),
           in_family(F, RH_ERR_POLYHEDRON_NOT_BUILT), "a polyhedron of 0x5A bytes");
    if (ok == RH_OK) {
        static const struct {
            size_t offset;
            const char *what;
        } changes[] = {
            {offsetof(rh_polyhedron, planes[0].a), "plane 0's a changed"},
            {offsetof(rh_polyhedron, planes[4].d), "plane 4's d changed"},
            {offsetof(rh_polyhedron, planes[5].c), "the last plane's c changed"},
            {offsetof(rh_polyhedron, bounds.min.x), "the bounds changed"},
            {offsetof(rh_polyhedron, bounds.max.z), "the bounds' last word changed"},
            {offsetof(rh_polyhedron, seal), "the seal changed"},
        };
        for (size_t i = 0; i < sizeof changes / sizeof changes[0]; i++) {
            memcpy(&scratch, &built_crate, sizeof scratch);
            unsigned char *b = (unsigned char *)&scratch + changes[i].offset;
            b[0] ^= 1; /* the lowest bit of the word */
            STATUS(t, polyhedron_intersect(t, &scratch, &ahead, 0.0f, INFINITY, NULL),
                   RH_ERR_POLYHEDRON_NOT_BUILT, changes[i].what);
        }
        static const uint32_t counts[] = {0, 3, 5, 7, RH_MAX_POLYHEDRON_PLANES,
                                          RH_MAX_POLYHEDRON_PLANES + 1, UINT32_MAX};
        for (size_t i = 0; i < sizeof counts / sizeof counts[0]; i++) {
            memcpy(&scratch, &built_crate, sizeof scratch);
            scratch.count = counts[i];
            STATUS(t, polyhedron_intersect(t, &scratch, &ahead, 0.0f, INFINITY, NULL),
                   RH_ERR_POLYHEDRON_NOT_BUILT, "the count changed");
        }
        /* Words past the count are not sealed: they may hold anything. */
        memcpy(&scratch, &built_crate, sizeof scratch);
        memset(&scratch.planes[6], 0xFF, sizeof scratch.planes[6]);
        STATUS(t, polyhedron_intersect(t, &scratch, &ahead, 0.0f, INFINITY, &h2), RH_OK,
               "unused planes of 0xFF bytes");
        CHECK(t, h2.t == 4.0f && h2.shape == 4, "unused planes of 0xFF bytes: the same hit");
    }

    /* Every build status, and nothing written with any of them. */
    static const struct {
        rh_plane p[6];
        size_t count;
        rh_status want;
        const char *what;
    } builds[] = {
        {{{-1, 0, 0, -1}, {1, 0, 0, -1}, {0, -1, 0, -1}}, 3, RH_ERR_POLYHEDRON_UNBOUNDED,
         "three planes"},
        {{{-1, 0, 0, -1}, {1, 0, 0, -1}, {0, -1, 0, -1}, {0, 1, 0, -1}, {0, 0, -1, 4}}, 5,
         RH_ERR_POLYHEDRON_UNBOUNDED, "five planes of a box"},
        {{{-1, 0, 0, -1}, {1, 0, 0, -1}, {0, -1, 0, -1}, {0, 1, 0, -1}, {0, 0, -1, 4},
          {0, 0, -1, 5}},
         6, RH_ERR_POLYHEDRON_UNBOUNDED, "no face facing +z"},
        {{{0, 0, 0, 0}}, 0, RH_ERR_POLYHEDRON_UNBOUNDED, "no planes"},
        {{{1, 0, 0, 0}, {-1, 0, 0, 1}, {0, -1, 0, -1}, {0, 1, 0, -1}, {0, 0, -1, 4},
          {0, 0, 1, -6}},
         6, RH_ERR_POLYHEDRON_EMPTY, "x <= 0 and x >= 1"},
        {{{-1, 0, 0, -1}, {1, 0, 0, -1}, {NAN, -1, 0, -1}, {0, 1, 0, -1}, {0, 0, -1, 4},
          {0, 0, 1, -6}},
         6, RH_ERR_POLYHEDRON_NOT_FINITE, "a NaN coefficient"},
        {{{-1, 0, 0, -1}, {1, 0, 0, INFINITY}}, 2, RH_ERR_POLYHEDRON_NOT_FINITE,
         "d inf, before the count of four"},
        {{{-1, 0, 0, -1}, {0, 0, 0, -1}, {0, -1, 0, -1}, {0, 1, 0, -1}, {0, 0, -1, 4},
          {0, 0, 1, -6}},
         6, RH_ERR_POLYHEDRON_NORMAL_ZERO, "a zero normal"},
        {{{-1, 0, 0, -1}, {1, 0, 0, -1}, {0, -1, 0, -1}, {1e-35f, 1, 0, -1}, {0, 0, -1, 4},
          {0, 0, 1, -6}},
         6, RH_ERR_POLYHEDRON_NORMAL_SKEWED, "a normal component 1e-35 of the largest"},
        {{{-1, 0, 0, -1}, {1, 0, 0, -PAST_MAX_COORD}, {0, -1, 0, -1}, {0, 1, 0, -1},
          {0, 0, -1, 4}, {0, 0, 1, -6}},
         6, RH_ERR_POLYHEDRON_TOO_FAR, "d = -2^41"},
        {{{-1, 0, 0, -PAST_MAX_COORD}, {1, 0, 0, NAN}, {0, -1, 0, -1}, {0, 1, 0, -1},
          {0, 0, -1, 4}, {0, 0, 1, -6}},
         6, RH_ERR_POLYHEDRON_TOO_FAR, "plane 0 too far before plane 1 NaN"},
        {{{0, 0, 0, NAN}}, 1, RH_ERR_POLYHEDRON_NOT_FINITE, "not finite before normal zero"},
        {{{-1, 0, 0, -1}, {1, 0, 0, -1}, {0, -1, 0, -1}, {0, 1, 0, -1}, {0, 0, -2, 8},
          {0, 0, 1, -6}},
         6, RH_OK, "a normal of length 2"},
    };
    for (size_t i = 0; i < sizeof builds / sizeof builds[0]; i++) {
        rh_status want = in_family(F, builds[i].want);
        fill_pattern(&scratch);
        STATUS(t, rh_polyhedron_build(builds[i].p, builds[i].count, &scratch), want,
               builds[i].what);
        if (want != RH_OK) {
            CHECK(t, pattern_kept(&scratch), "a refused build wrote *out");
        }
    }
    /* The count is checked before any plane is read: 6 planes passed as 33
     * are safe only because the call refuses before reading. */
    fill_pattern(&scratch);
    STATUS(t, rh_polyhedron_build(crate_planes, RH_MAX_POLYHEDRON_PLANES + 1, &scratch),
           RH_ERR_POLYHEDRON_TOO_MANY_PLANES, "33 planes");
    STATUS(t, rh_polyhedron_build(crate_planes, SIZE_MAX, &scratch),
           RH_ERR_POLYHEDRON_TOO_MANY_PLANES, "SIZE_MAX planes");
    CHECK(t, pattern_kept(&scratch), "too many planes: nothing written");

    /* Points: every status, in rayhit's order. */
    static const struct {
        rh_vec3 p[8];
        size_t count;
        rh_status want;
        const char *what;
    } hulls[] = {
        {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, 3, RH_ERR_POLYHEDRON_TOO_FEW_POINTS, "three points"},
        {{{0, 0, 0}}, 0, RH_ERR_POLYHEDRON_TOO_FEW_POINTS, "no points"},
        {{{NAN, 0, 0}, {1, 0, 0}, {0, 1, 0}}, 3, RH_ERR_POLYHEDRON_TOO_FEW_POINTS,
         "too few before not finite"},
        {{{0, 0, 0}, {1, 0, 0}, {0, NAN, 0}, {0, 0, 1}}, 4, RH_ERR_POLYHEDRON_NOT_FINITE,
         "a NaN point"},
        {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, -INFINITY}}, 4, RH_ERR_POLYHEDRON_NOT_FINITE,
         "a point at -inf"},
        {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, PAST_MAX_COORD}}, 4, RH_ERR_POLYHEDRON_TOO_FAR,
         "a point at 2^41"},
        {{{PAST_MAX_COORD, 0, 0}, {NAN, 0, 0}, {0, 1, 0}, {0, 0, 1}}, 4,
         RH_ERR_POLYHEDRON_TOO_FAR, "point 0 too far before point 1 NaN"},
        {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, 1}}, 5,
         RH_ERR_POLYHEDRON_REPEATED_POINT, "point 3 repeats point 1"},
        {{{0, 0, 0}, {0, 0, 0}, {NAN, 1, 0}, {0, 0, 1}}, 4, RH_ERR_POLYHEDRON_REPEATED_POINT,
         "point 1 repeated before point 2 NaN"},
        {{{0, 0, 4}, {1, 0, 4}, {0, 1, 4}, {1, 1, 4}, {0.5f, 0.25f, 4}}, 5,
         RH_ERR_POLYHEDRON_COPLANAR, "five points on z = 4"},
        {{{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}}, 4, RH_ERR_POLYHEDRON_COPLANAR,
         "four points on a line"},
        {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, 4, RH_OK, "a tetrahedron"},
        {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.25f, 0.25f, 0.25f}}, 5, RH_OK,
         "a tetrahedron and a point inside"},
    };
    for (size_t i = 0; i < sizeof hulls / sizeof hulls[0]; i++) {
        rh_status want = in_family(F, hulls[i].want);
        fill_pattern(&scratch);
        STATUS(t, rh_polyhedron_from_points(hulls[i].p, hulls[i].count, &scratch), want,
               hulls[i].what);
        if (want != RH_OK) {
            CHECK(t, pattern_kept(&scratch), "a refused hull wrote *out");
        }
    }
    for (size_t i = 0; i < 32; i++) {
        float a = (float)i * (6.2831853f / 32.0f);
        prism[i] = vec_of(10.0f * cosf(a), 10.0f * sinf(a), 0.0f);
        prism[32 + i] = vec_of(prism[i].x, prism[i].y, 5.0f);
    }
    fill_pattern(&scratch);
    STATUS(t, rh_polyhedron_from_points(prism, 64, &scratch),
           in_family(F, RH_ERR_POLYHEDRON_TOO_MANY_PLANES), "a hull of 34 faces");
    /* As for planes, the count before any point is read. */
    STATUS(t, rh_polyhedron_from_points(crate_corners, RH_MAX_HULL_POINTS + 1, &scratch),
           RH_ERR_POLYHEDRON_TOO_MANY_POINTS, "65 points");
    STATUS(t, rh_polyhedron_from_points(crate_corners, SIZE_MAX, &scratch),
           RH_ERR_POLYHEDRON_TOO_MANY_POINTS, "SIZE_MAX points");
    CHECK(t, pattern_kept(&scratch), "hulls refused: nothing written");

    /* Pointers: in parameter order, each NULL then misaligned, before the
     * count; NULL input only with count 0. */
    static union {
        rh_polyhedron p;
        unsigned char bytes[sizeof(rh_polyhedron) + 8];
    } out_buffer;
    rh_polyhedron *misaligned_out = (rh_polyhedron *)(void *)(out_buffer.bytes + 2);
    fill_pattern(&scratch);
    STATUS(t, rh_polyhedron_build(NULL, 6, &scratch), RH_ERR_NULL_POINTER,
           "rh_polyhedron_build(planes NULL, count 6)");
    STATUS(t, rh_polyhedron_build(NULL, SIZE_MAX, &scratch), RH_ERR_NULL_POINTER,
           "rh_polyhedron_build(planes NULL) before the count");
    STATUS(t, rh_polyhedron_build(NULL, 0, &scratch), in_family(F, RH_ERR_POLYHEDRON_UNBOUNDED),
           "rh_polyhedron_build(planes NULL, count 0)");
    STATUS(t, rh_polyhedron_build(crate_planes, 6, NULL), RH_ERR_NULL_POINTER,
           "rh_polyhedron_build(out NULL)");
    STATUS(t, rh_polyhedron_build(crate_planes, SIZE_MAX, NULL), RH_ERR_NULL_POINTER,
           "rh_polyhedron_build(out NULL) before the count");
    STATUS(t, rh_polyhedron_build(misaligned_copy(crate_planes, sizeof crate_planes), 6, &scratch),
           RH_ERR_MISALIGNED, "rh_polyhedron_build(planes misaligned)");
    STATUS(t, rh_polyhedron_build(misaligned_copy(crate_planes, sizeof crate_planes), 0, &scratch),
           RH_ERR_MISALIGNED, "rh_polyhedron_build(planes misaligned, count 0)");
    STATUS(t, rh_polyhedron_build(misaligned_copy(crate_planes, sizeof crate_planes), 6, NULL),
           RH_ERR_MISALIGNED, "build: planes misaligned before out NULL");
    STATUS(t, rh_polyhedron_build(crate_planes, 6, misaligned_out), RH_ERR_MISALIGNED,
           "rh_polyhedron_build(out misaligned)");
    STATUS(t, rh_polyhedron_from_points(NULL, 8, &scratch), RH_ERR_NULL_POINTER,
           "rh_polyhedron_from_points(points NULL, count 8)");
    STATUS(t, rh_polyhedron_from_points(NULL, 0, &scratch),
           in_family(F, RH_ERR_POLYHEDRON_TOO_FEW_POINTS),
           "rh_polyhedron_from_points(points NULL, count 0)");
    STATUS(t, rh_polyhedron_from_points(crate_corners, 8, NULL), RH_ERR_NULL_POINTER,
           "rh_polyhedron_from_points(out NULL)");
    STATUS(t, rh_polyhedron_from_points(crate_corners, SIZE_MAX, NULL), RH_ERR_NULL_POINTER,
           "rh_polyhedron_from_points(out NULL) before the count");
    STATUS(t,
           rh_polyhedron_from_points(misaligned_copy(crate_corners, sizeof crate_corners), 8,
                                     &scratch),
           RH_ERR_MISALIGNED, "rh_polyhedron_from_points(points misaligned)");
    STATUS(t,
           rh_polyhedron_from_points(misaligned_copy(crate_corners, sizeof crate_corners), 8,
                                     NULL),
           RH_ERR_MISALIGNED, "from points: points misaligned before out NULL");
    STATUS(t, rh_polyhedron_from_points(crate_corners, 8, misaligned_out), RH_ERR_MISALIGNED,
           "rh_polyhedron_from_points(out misaligned)");
    CHECK(t, pattern_kept(&scratch), "pointers refused: nothing written");

    /* The query's pointers, before the range and the seal. */
    fill_sentinel(&h);
    STATUS(t, polyhedron_intersect(t, NULL, &ahead, 0.0f, INFINITY, NULL), RH_ERR_NULL_POINTER,
           "rh_polyhedron_intersect(polyhedron NULL)");
    STATUS(t, polyhedron_intersect(t, &built_crate, NULL, 0.0f, INFINITY, NULL),
           RH_ERR_NULL_POINTER, "rh_polyhedron_intersect(ray NULL)");
    STATUS(t, rh_polyhedron_intersect(&built_crate, &ahead, 0.0f, INFINITY, NULL),
           RH_ERR_NULL_POINTER, "rh_polyhedron_intersect(out_hit NULL)");
    STATUS(t,
           polyhedron_intersect(t, misaligned_copy(&built_crate, sizeof built_crate), &ahead, 0.0f,
                                INFINITY, NULL),
           RH_ERR_MISALIGNED, "rh_polyhedron_intersect(polyhedron misaligned)");
    STATUS(t,
           polyhedron_intersect(t, &built_crate, misaligned_copy(&ahead, sizeof ahead), 0.0f,
                                INFINITY, NULL),
           RH_ERR_MISALIGNED, "rh_polyhedron_intersect(ray misaligned)");
    STATUS(t,
           rh_polyhedron_intersect(&built_crate, &ahead, 0.0f, INFINITY,
                                   (rh_hit *)(void *)(out_buffer.bytes + 1)),
           RH_ERR_MISALIGNED, "rh_polyhedron_intersect(out_hit misaligned)");
    STATUS(t,
           polyhedron_intersect(t, misaligned_copy(&built_crate, sizeof built_crate), NULL, 0.0f,
                                INFINITY, NULL),
           RH_ERR_MISALIGNED, "polyhedron misaligned before ray NULL");
    memset(&scratch, 0, sizeof scratch);
    STATUS(t, rh_polyhedron_intersect(&scratch, &ahead, NAN, INFINITY, NULL), RH_ERR_NULL_POINTER,
           "polyhedron: out_hit NULL before the range and the seal");
    STATUS(t, rh_polyhedron_intersect(&scratch, NULL, 0.0f, INFINITY, &h), RH_ERR_NULL_POINTER,
           "polyhedron: ray NULL");
    CHECK(t, untouched(&h), "polyhedron: no write after RH_ERR_NULL_POINTER");
}

/* ---- CSG programs ------------------------------------------------------------ */

/* rh_csg_intersect with a sentinel output: the status, and (for any status
 * but RH_OK) that nothing was written. */
static rh_status csg_intersect(rh_tally *t, const rh_shape *shapes, size_t shape_count,
                               const rh_csg_step *steps, size_t step_count, const rh_ray *ray,
                               float t_min, float t_max, rh_hit *out)
{
    rh_hit local;
    fill_sentinel(&local);
    rh_status s =
        rh_csg_intersect(shapes, shape_count, steps, step_count, ray, t_min, t_max, &local);
    if (s != RH_OK) {
        CHECK(t, untouched(&local), "rh_csg_intersect wrote *out_hit without returning RH_OK");
    }
    if (out) {
        *out = local;
    }
    return s;
}

/* A program both calls must refuse (or accept) alike: rh_csg_intersect on
 * a valid ray and range, and rh_csg_check. */
static void csg_status(rh_tally *t, const rh_shape *shapes, size_t shape_count,
                       const rh_csg_step *steps, size_t step_count, rh_status want,
                       const char *what)
{
    rh_ray ray = ray_of(-1.0f, 2.0f, 2.0f, 1.0f, 0.0f, 0.0f);
    rh_status got = csg_intersect(t, shapes, shape_count, steps, step_count, &ray, 0.0f,
                                  INFINITY, NULL);
    /* A valid program: RH_OK or RH_MISS for this ray. */
    STATUS(t, want == RH_OK && got == RH_MISS ? RH_OK : got, want, what);
    STATUS(t, rh_csg_check(shapes, shape_count, steps, step_count), want, what);
    /* Whatever the program, the call and the check agree. */
    rh_status check = rh_csg_check(shapes, shape_count, steps, step_count);
    CHECK(t, check == got || (check == RH_OK && (got == RH_OK || got == RH_MISS)),
          "rh_csg_check agrees with rh_csg_intersect");
}

/* One exact answer of a program: t, the point, the normal, entering and
 * the record index, or RH_MISS (shape UINT32_MAX). */
typedef struct csg_answer {
    float ray[6];
    float t_min, t_max;
    float t, normal[3];
    int entering;
    uint32_t shape;
} csg_answer;

#define CSG_MISS UINT32_MAX

static void csg_answers(rh_tally *t, const rh_shape *shapes, size_t shape_count,
                        const rh_csg_step *steps, size_t step_count, const csg_answer *answers,
                        size_t answer_count, const char *what)
{
    char detail[160];
    for (size_t i = 0; i < answer_count; i++) {
        const csg_answer *a = &answers[i];
        const float *r = a->ray;
        rh_ray ray = ray_of(r[0], r[1], r[2], r[3], r[4], r[5]);
        rh_hit h;
        /* The unit direction, exact for the axis rays here. */
        float len = sqrtf(r[3] * r[3] + r[4] * r[4] + r[5] * r[5]);
        float u[3] = {r[3] / len, r[4] / len, r[5] / len};
        rh_status want = in_family(RH_FAMILY_CSG, a->shape == CSG_MISS ? RH_MISS : RH_OK);
        rh_status got =
            csg_intersect(t, shapes, shape_count, steps, step_count, &ray, a->t_min, a->t_max, &h);
        snprintf(detail, sizeof detail, "%s, answer %lu", what, (unsigned long)i);
        STATUS(t, got, want, detail);
        if (got != RH_OK || want != RH_OK) {
            continue;
        }
        int same = h.t == a->t && h.normal.x == a->normal[0] && h.normal.y == a->normal[1] &&
                   h.normal.z == a->normal[2] && h.entering == (a->entering != 0) &&
                   h.shape == a->shape && h.point.x == r[0] + a->t * u[0] &&
                   h.point.y == r[1] + a->t * u[1] && h.point.z == r[2] + a->t * u[2];
        if (!same) {
            snprintf(detail, sizeof detail,
                     "%s, answer %lu: got t %g n (%g %g %g) entering %d shape %lu", what,
                     (unsigned long)i, (double)h.t, (double)h.normal.x, (double)h.normal.y,
                     (double)h.normal.z, (int)h.entering, (unsigned long)h.shape);
        }
        CHECK(t, same, detail);
        CHECK(t, isfinite(h.error) && h.error >= 0.0f, detail);
    }
}

/* Records: the box [0,4]^3, the box [1,3]x[1,3]x[-1,5] through it, and
 * more for the other checks. */
static rh_shape csg_shapes[20];
static rh_csg_step csg_steps[RH_MAX_CSG_STEPS + 2];

/* A second misaligned buffer, for two misaligned pointers at once. */
static union {
    rh_shape shapes[2];
    rh_csg_step steps[8];
    unsigned char bytes[2 * sizeof(rh_shape) + 8];
} csg_misaligned;

static const void *csg_misaligned_copy(const void *record, size_t size)
{
    memcpy(csg_misaligned.bytes + 1, record, size);
    return csg_misaligned.bytes + 1;
}

static rh_csg_step leaf_step(uint32_t leaf)
{
    rh_csg_step s;
    s.op = RH_CSG_LEAF;
    s.leaf = leaf;
    return s;
}

static rh_csg_step op_step(uint32_t op)
{
    rh_csg_step s;
    s.op = op;
    s.leaf = 0;
    return s;
}

static void check_csg_statuses(rh_tally *t)
{
    const uint32_t F = RH_FAMILY_CSG;
    rh_shape shapes[4];
    shapes[0] = box_record(box_of(0, 0, 0, 4, 4, 4));
    shapes[1] = box_record(box_of(1, 1, -1, 3, 3, 5));
    shapes[2] = triangle_record(triangle_of(vec_of(0, 0, 1), vec_of(1, 0, 1), vec_of(0, 1, 1)), 0);
    shapes[3] = plane_record(plane_of(0, 0, 1, -2), RH_FLAG_ONE_SIDED);
    rh_shape bad_sphere = sphere_record(sphere_of(0, 0, 0, -1.0f));
    rh_shape bad_box = box_record(box_of(1, 0, 0, 0, 1, 1));
    const rh_status sphere_bad = in_family(F, RH_ERR_SPHERE_RADIUS_NOT_POSITIVE);
    const rh_status box_bad = in_family(F, RH_ERR_BOX_INVERTED);
    const rh_csg_step diff[3] = {leaf_step(0), leaf_step(1), op_step(RH_CSG_DIFFERENCE)};
    rh_csg_step s[8];
    rh_shape r[4];

    /* A valid program. */
    csg_status(t, shapes, 2, diff, 3, in_family(F, RH_OK), "box minus box");
    csg_status(t, shapes, 1, diff, 1, in_family(F, RH_OK), "a single leaf");

    /* 192: no steps, whether steps is NULL or not. */
    csg_status(t, shapes, 2, NULL, 0, RH_ERR_CSG_EMPTY, "steps NULL, step_count 0");
    csg_status(t, shapes, 2, diff, 0, RH_ERR_CSG_EMPTY, "step_count 0");
    csg_status(t, NULL, 0, NULL, 0, RH_ERR_CSG_EMPTY, "nothing at all");
    /* 193: more than RH_MAX_CSG_STEPS, refused before the steps are read
     * (`diff` holds 3). */
    csg_status(t, shapes, 2, diff, RH_MAX_CSG_STEPS + 1, RH_ERR_CSG_TOO_MANY_STEPS,
               "step_count RH_MAX_CSG_STEPS + 1");
    csg_status(t, shapes, 2, diff, SIZE_MAX, RH_ERR_CSG_TOO_MANY_STEPS, "step_count SIZE_MAX");
    /* 194: op 0 (a zero-filled step), op 5, op UINT32_MAX, an operator
     * with a leaf. */
    memset(s, 0, sizeof s);
    csg_status(t, shapes, 2, s, 1, in_family(F, RH_ERR_CSG_UNKNOWN_STEP), "op 0");
    s[0] = leaf_step(0);
    s[1] = leaf_step(1);
    s[2] = op_step(5);
    csg_status(t, shapes, 2, s, 3, in_family(F, RH_ERR_CSG_UNKNOWN_STEP), "op 5");
    s[2] = op_step(UINT32_MAX);
    csg_status(t, shapes, 2, s, 3, in_family(F, RH_ERR_CSG_UNKNOWN_STEP), "op UINT32_MAX");
    for (uint32_t op = RH_CSG_UNION; op <= RH_CSG_DIFFERENCE; op++) {
        s[2] = op_step(op);
        csg_status(t, shapes, 2, s, 3, in_family(F, RH_OK), "each operator");
        s[2].leaf = 1;
        csg_status(t, shapes, 2, s, 3, in_family(F, RH_ERR_CSG_UNKNOWN_STEP),
                   "an operator with leaf 1");
        s[2].leaf = UINT32_MAX;
        csg_status(t, shapes, 2, s, 3, in_family(F, RH_ERR_CSG_UNKNOWN_STEP),
                   "an operator with leaf UINT32_MAX");
    }
    /* 195: a leaf past shape_count, or into no shapes at all. */
    s[0] = leaf_step(0);
    s[1] = leaf_step(2);
    s[2] = op_step(RH_CSG_UNION);
    csg_status(t, shapes, 2, s, 3, in_family(F, RH_ERR_CSG_LEAF_OUT_OF_RANGE), "leaf 2 of 2");
    s[1] = leaf_step(UINT32_MAX);
    csg_status(t, shapes, 2, s, 3, in_family(F, RH_ERR_CSG_LEAF_OUT_OF_RANGE),
               "leaf UINT32_MAX");
    csg_status(t, NULL, 0, diff, 1, in_family(F, RH_ERR_CSG_LEAF_OUT_OF_RANGE),
               "leaf 0 of no shapes (shapes NULL)");
    csg_status(t, shapes, 0, diff, 1, in_family(F, RH_ERR_CSG_LEAF_OUT_OF_RANGE),
               "leaf 0 of no shapes");
    /* 197: a triangle, a one-sided plane. */
    s[0] = leaf_step(0);
    s[1] = leaf_step(2);
    s[2] = op_step(RH_CSG_UNION);
    csg_status(t, shapes, 4, s, 3, in_family(F, RH_ERR_CSG_NOT_A_SOLID), "a triangle leaf");
    s[1] = leaf_step(3);
    csg_status(t, shapes, 4, s, 3, in_family(F, RH_ERR_CSG_NOT_A_SOLID),
               "a one-sided plane leaf");
    r[0] = triangle_record(shapes[2].data.triangle, RH_FLAG_ONE_SIDED);
    csg_status(t, r, 1, diff, 1, in_family(F, RH_ERR_CSG_NOT_A_SOLID),
               "a one-sided triangle leaf");
    /* The triangle and the one-sided plane are fine records, unreferenced. */
    csg_status(t, shapes, 4, diff, 3, in_family(F, RH_OK), "unreferenced triangle and plane");
    /* 198: an operator short of operands. */
    s[0] = op_step(RH_CSG_UNION);
    csg_status(t, shapes, 2, s, 1, in_family(F, RH_ERR_CSG_MISSING_OPERAND), "an operator alone");
    s[0] = leaf_step(0);
    s[1] = op_step(RH_CSG_INTERSECTION);
    csg_status(t, shapes, 2, s, 2, in_family(F, RH_ERR_CSG_MISSING_OPERAND),
               "an operator with one operand");
    s[0] = leaf_step(0);
    s[1] = leaf_step(1);
    s[2] = op_step(RH_CSG_UNION);
    s[3] = op_step(RH_CSG_DIFFERENCE);
    csg_status(t, shapes, 2, s, 4, in_family(F, RH_ERR_CSG_MISSING_OPERAND),
               "two operators, two leaves");
    /* 199: results left over. */
    csg_status(t, shapes, 2, diff, 2, in_family(F, RH_ERR_CSG_UNFINISHED), "two leaves");
    s[0] = leaf_step(0);
    s[1] = leaf_step(1);
    s[2] = leaf_step(0);
    s[3] = op_step(RH_CSG_UNION);
    csg_status(t, shapes, 2, s, 4, in_family(F, RH_ERR_CSG_UNFINISHED), "three leaves, one op");

    /* Records: every record is validated, named by a leaf or not, in index
     * order, and before any step. */
    r[0] = shapes[0];
    r[1] = shapes[1];
    r[2] = bad_sphere;
    csg_status(t, r, 3, diff, 3, sphere_bad, "an unreferenced invalid record");
    r[0] = bad_box;
    csg_status(t, r, 3, diff, 3, box_bad, "two invalid records: the first");
    r[0] = shapes[0];
    r[1] = tagged(RH_FAMILY_CSG, 0);
    csg_status(t, r, 2, diff, 3, in_family(F, RH_ERR_UNKNOWN_TAG), "a record tagged RH_FAMILY_CSG");
    r[1] = tagged(0, 0);
    csg_status(t, r, 2, diff, 3, in_family(F, RH_ERR_UNKNOWN_TAG), "a record tagged 0");
    r[1] = box_record(box_of(1, 1, -1, 3, 3, 5));
    r[1].flags = RH_FLAG_ONE_SIDED;
    csg_status(t, r, 2, diff, 3, in_family(F, RH_ERR_BAD_FLAGS), "a one-sided box leaf");
    r[1] = bad_sphere;
    memset(s, 0, sizeof s);
    csg_status(t, r, 2, s, 3, sphere_bad, "a record error before an unknown step");
    s[0] = leaf_step(7);
    csg_status(t, r, 2, s, 1, sphere_bad, "a record error before a leaf out of range");
    s[0] = op_step(RH_CSG_UNION);
    csg_status(t, r, 2, s, 1, sphere_bad, "a record error before a missing operand");
    csg_status(t, r, 2, diff, 2, sphere_bad, "a record error before unfinished");
    r[1] = shapes[2];
    r[0] = bad_sphere;
    s[0] = leaf_step(1);
    csg_status(t, r, 2, s, 1, sphere_bad, "a record error before not a solid");

    /* The steps in order, each with its checks in order. */
    s[0] = op_step(0);
    s[1] = leaf_step(9);
    csg_status(t, shapes, 2, s, 2, in_family(F, RH_ERR_CSG_UNKNOWN_STEP),
               "unknown step, then a leaf out of range");
    s[0] = leaf_step(9);
    s[1] = op_step(0);
    csg_status(t, shapes, 2, s, 2, in_family(F, RH_ERR_CSG_LEAF_OUT_OF_RANGE),
               "a leaf out of range, then an unknown step");
    s[0] = leaf_step(2);
    s[1] = leaf_step(9);
    csg_status(t, shapes, 4, s, 2, in_family(F, RH_ERR_CSG_NOT_A_SOLID),
               "not a solid, then a leaf out of range");
    s[0] = leaf_step(0);
    s[1] = leaf_step(3);
    s[2] = op_step(6);
    csg_status(t, shapes, 4, s, 3, in_family(F, RH_ERR_CSG_NOT_A_SOLID),
               "not a solid, then an unknown step");
    /* The steps before the structure. */
    s[0] = op_step(RH_CSG_UNION);
    s[1] = leaf_step(9);
    csg_status(t, shapes, 2, s, 2, in_family(F, RH_ERR_CSG_LEAF_OUT_OF_RANGE),
               "a leaf out of range after a missing operand");
    s[1] = leaf_step(2);
    csg_status(t, shapes, 4, s, 2, in_family(F, RH_ERR_CSG_NOT_A_SOLID),
               "not a solid after a missing operand");
    s[0] = leaf_step(0);
    s[1] = leaf_step(0);
    s[2] = op_step(7);
    csg_status(t, shapes, 2, s, 3, in_family(F, RH_ERR_CSG_UNKNOWN_STEP),
               "an unknown step where the program is unfinished");
    s[0] = leaf_step(3);
    csg_status(t, shapes, 4, s, 2, in_family(F, RH_ERR_CSG_NOT_A_SOLID),
               "not a solid where the program is unfinished");
    /* The structure: the first operator short of operands before the
     * results left over. */
    s[0] = leaf_step(0);
    s[1] = op_step(RH_CSG_UNION);
    s[2] = leaf_step(1);
    s[3] = leaf_step(0);
    csg_status(t, shapes, 2, s, 4, in_family(F, RH_ERR_CSG_MISSING_OPERAND),
               "a missing operand, then unfinished");

    /* The counts: shapes, then steps, before the range. */
    STATUS(t, rh_csg_check(shapes, RH_MAX_SHAPES + 1, diff, 3), RH_ERR_TOO_MANY_SHAPES,
           "rh_csg_check: shape_count RH_MAX_SHAPES + 1");
    csg_status(t, shapes, RH_MAX_SHAPES + 1, diff, 3, RH_ERR_TOO_MANY_SHAPES,
               "shape_count RH_MAX_SHAPES + 1");
    csg_status(t, shapes, SIZE_MAX, diff, 3, RH_ERR_TOO_MANY_SHAPES, "shape_count SIZE_MAX");
    csg_status(t, shapes, RH_MAX_SHAPES + 1, diff, 0, RH_ERR_TOO_MANY_SHAPES,
               "too many shapes before no steps");
    csg_status(t, shapes, RH_MAX_SHAPES + 1, diff, RH_MAX_CSG_STEPS + 1, RH_ERR_TOO_MANY_SHAPES,
               "too many shapes before too many steps");
    rh_ray ray = ray_of(-1.0f, 2.0f, 2.0f, 1.0f, 0.0f, 0.0f);
    rh_ray far = ray_of(PAST_MAX_COORD, 2.0f, 2.0f, 1.0f, 0.0f, 0.0f);
    rh_ray zero = ray_of(-1.0f, 2.0f, 2.0f, 0.0f, 0.0f, 0.0f);
    STATUS(t, csg_intersect(t, shapes, 2, diff, 0, &ray, NAN, INFINITY, NULL), RH_ERR_CSG_EMPTY,
           "no steps before the range");
    STATUS(t,
           csg_intersect(t, shapes, 2, diff, RH_MAX_CSG_STEPS + 1, &ray, NAN, INFINITY, NULL),
           RH_ERR_CSG_TOO_MANY_STEPS, "too many steps before the range");
    STATUS(t,
           csg_intersect(t, shapes, RH_MAX_SHAPES + 1, diff, 3, &ray, 1.0f, 0.0f, NULL),
           RH_ERR_TOO_MANY_SHAPES, "too many shapes before the range");
    /* The range, then the ray, then the family, the records and steps. */
    STATUS(t, csg_intersect(t, shapes, 2, diff, 3, &ray, NAN, INFINITY, NULL), RH_ERR_RANGE_NAN,
           "the range NaN");
    STATUS(t, csg_intersect(t, shapes, 2, diff, 3, &ray, 1.0f, 1.0f, NULL), RH_ERR_RANGE_EMPTY,
           "the range empty");
    STATUS(t, csg_intersect(t, shapes, 2, diff, 3, &zero, NAN, INFINITY, NULL), RH_ERR_RANGE_NAN,
           "the range before the ray");
    STATUS(t, csg_intersect(t, shapes, 2, diff, 3, &zero, 0.0f, INFINITY, NULL),
           RH_ERR_RAY_DIRECTION_ZERO, "the ray direction zero");
    STATUS(t, csg_intersect(t, shapes, 2, diff, 3, &far, 0.0f, INFINITY, NULL),
           RH_ERR_RAY_ORIGIN_TOO_FAR, "the ray origin too far");
    r[0] = bad_sphere;
    STATUS(t, csg_intersect(t, r, 1, diff, 1, &zero, 0.0f, INFINITY, NULL),
           RH_ERR_RAY_DIRECTION_ZERO, "the ray before the records");
    memset(s, 0, sizeof s);
    STATUS(t, csg_intersect(t, shapes, 2, s, 1, &zero, 0.0f, INFINITY, NULL),
           RH_ERR_RAY_DIRECTION_ZERO, "the ray before the steps");
    STATUS(t, csg_intersect(t, shapes, 2, s, 1, &ray, 0.0f, INFINITY, NULL),
           in_family(F, RH_ERR_CSG_UNKNOWN_STEP), "a valid ray, an unknown step");
    /* A valid program in a library without CSG: RH_ERR_NOT_COMPILED_IN,
     * after the ray, before the records. */
    STATUS(t, csg_intersect(t, shapes, 2, diff, 3, &ray, 0.0f, INFINITY, NULL),
           in_family(F, RH_OK), "the family");
}

static void check_csg_pointers(rh_tally *t)
{
    rh_shape shapes[2];
    shapes[0] = box_record(box_of(0, 0, 0, 4, 4, 4));
    shapes[1] = box_record(box_of(1, 1, -1, 3, 3, 5));
    const rh_csg_step diff[3] = {leaf_step(0), leaf_step(1), op_step(RH_CSG_DIFFERENCE)};
    rh_ray ray = ray_of(-1.0f, 2.0f, 2.0f, 1.0f, 0.0f, 0.0f);
    rh_hit h;
    const float inf = INFINITY;
    const rh_status ok = in_family(RH_FAMILY_CSG, RH_OK);

    /* Each pointer NULL, then misaligned, in parameter order. */
    STATUS(t, csg_intersect(t, NULL, 2, diff, 3, &ray, 0.0f, inf, NULL), RH_ERR_NULL_POINTER,
           "csg: shapes NULL");
    STATUS(t, rh_csg_check(NULL, 2, diff, 3), RH_ERR_NULL_POINTER, "rh_csg_check: shapes NULL");
    STATUS(t, csg_intersect(t, shapes, 2, NULL, 3, &ray, 0.0f, inf, NULL), RH_ERR_NULL_POINTER,
           "csg: steps NULL");
    STATUS(t, rh_csg_check(shapes, 2, NULL, 3), RH_ERR_NULL_POINTER, "rh_csg_check: steps NULL");
    STATUS(t, csg_intersect(t, shapes, 2, diff, 3, NULL, 0.0f, inf, NULL), RH_ERR_NULL_POINTER,
           "csg: ray NULL");
    STATUS(t, rh_csg_intersect(shapes, 2, diff, 3, &ray, 0.0f, inf, NULL), RH_ERR_NULL_POINTER,
           "csg: out_hit NULL");
    const rh_shape *mis_shapes = misaligned_copy(shapes, sizeof shapes);
    STATUS(t, csg_intersect(t, mis_shapes, 2, diff, 3, &ray, 0.0f, inf, NULL), RH_ERR_MISALIGNED,
           "csg: shapes misaligned");
    STATUS(t, rh_csg_check(mis_shapes, 2, diff, 3), RH_ERR_MISALIGNED,
           "rh_csg_check: shapes misaligned");
    STATUS(t, csg_intersect(t, mis_shapes, 0, diff, 3, &ray, 0.0f, inf, NULL), RH_ERR_MISALIGNED,
           "csg: shapes misaligned with shape_count 0");
    const rh_csg_step *mis_steps = csg_misaligned_copy(diff, sizeof diff);
    STATUS(t, csg_intersect(t, shapes, 2, mis_steps, 3, &ray, 0.0f, inf, NULL),
           RH_ERR_MISALIGNED, "csg: steps misaligned");
    STATUS(t, rh_csg_check(shapes, 2, mis_steps, 3), RH_ERR_MISALIGNED,
           "rh_csg_check: steps misaligned");
    STATUS(t, csg_intersect(t, shapes, 2, mis_steps, 0, &ray, 0.0f, inf, NULL), RH_ERR_MISALIGNED,
           "csg: steps misaligned with step_count 0");
    const rh_ray *mis_ray = misaligned_copy(&ray, sizeof ray);
    STATUS(t, csg_intersect(t, shapes, 2, diff, 3, mis_ray, 0.0f, inf, NULL), RH_ERR_MISALIGNED,
           "csg: ray misaligned");
    rh_hit *mis_out = (rh_hit *)(void *)(csg_misaligned.bytes + 1);
    STATUS(t, rh_csg_intersect(shapes, 2, diff, 3, &ray, 0.0f, inf, mis_out), RH_ERR_MISALIGNED,
           "csg: out_hit misaligned");

    /* Adjacent pairs: the earlier parameter wins. */
    STATUS(t, csg_intersect(t, NULL, 2, NULL, 3, NULL, 0.0f, inf, NULL), RH_ERR_NULL_POINTER,
           "csg: everything NULL");
    STATUS(t, csg_intersect(t, mis_shapes, 2, NULL, 3, &ray, 0.0f, inf, NULL),
           RH_ERR_MISALIGNED, "csg: shapes misaligned before steps NULL");
    STATUS(t, csg_intersect(t, NULL, 2, mis_steps, 3, &ray, 0.0f, inf, NULL),
           RH_ERR_NULL_POINTER, "csg: shapes NULL before steps misaligned");
    STATUS(t, rh_csg_check(mis_shapes, 2, NULL, 3), RH_ERR_MISALIGNED,
           "rh_csg_check: shapes misaligned before steps NULL");
    STATUS(t, rh_csg_check(NULL, 2, mis_steps, 3), RH_ERR_NULL_POINTER,
           "rh_csg_check: shapes NULL before steps misaligned");
    STATUS(t, csg_intersect(t, shapes, 2, mis_steps, 3, NULL, 0.0f, inf, NULL),
           RH_ERR_MISALIGNED, "csg: steps misaligned before ray NULL");
    STATUS(t, csg_intersect(t, shapes, 2, NULL, 3, mis_ray, 0.0f, inf, NULL),
           RH_ERR_NULL_POINTER, "csg: steps NULL before ray misaligned");
    STATUS(t, rh_csg_intersect(shapes, 2, diff, 3, mis_ray, 0.0f, inf, NULL), RH_ERR_MISALIGNED,
           "csg: ray misaligned before out_hit NULL");
    STATUS(t, rh_csg_intersect(shapes, 2, diff, 3, NULL, 0.0f, inf, mis_out),
           RH_ERR_NULL_POINTER, "csg: ray NULL before out_hit misaligned");
    STATUS(t, rh_csg_intersect(shapes, RH_MAX_SHAPES + 1, diff, 0, &ray, NAN, inf, mis_out),
           RH_ERR_MISALIGNED, "csg: out_hit misaligned before the counts");
    STATUS(t, rh_csg_intersect(shapes, 2, diff, 3, &ray, NAN, inf, NULL), RH_ERR_NULL_POINTER,
           "csg: out_hit NULL before the range");
    STATUS(t, rh_csg_check(NULL, 1, diff, 0), RH_ERR_NULL_POINTER,
           "rh_csg_check: shapes NULL before no steps");
    STATUS(t, rh_csg_check(shapes, 2, NULL, RH_MAX_CSG_STEPS + 1), RH_ERR_NULL_POINTER,
           "rh_csg_check: steps NULL before too many steps");
    STATUS(t, rh_csg_check(NULL, RH_MAX_SHAPES + 1, diff, 3), RH_ERR_NULL_POINTER,
           "rh_csg_check: shapes NULL before too many shapes");

    /* `shapes` NULL with shape_count 0 is allowed: a program of no leaves
     * is then refused by its steps. `steps` NULL with step_count 0 is no
     * program. */
    const rh_csg_step union_alone[1] = {op_step(RH_CSG_UNION)};
    STATUS(t, csg_intersect(t, NULL, 0, union_alone, 1, &ray, 0.0f, inf, NULL),
           in_family(RH_FAMILY_CSG, RH_ERR_CSG_MISSING_OPERAND), "csg: shapes NULL, count 0");
    STATUS(t, rh_csg_check(NULL, 0, union_alone, 1),
           in_family(RH_FAMILY_CSG, RH_ERR_CSG_MISSING_OPERAND),
           "rh_csg_check: shapes NULL, count 0");
    STATUS(t, csg_intersect(t, shapes, 2, NULL, 0, &ray, 0.0f, inf, NULL), RH_ERR_CSG_EMPTY,
           "csg: steps NULL, count 0");
    STATUS(t, rh_csg_check(shapes, 2, NULL, 0), RH_ERR_CSG_EMPTY,
           "rh_csg_check: steps NULL, count 0");

    /* No write on an error or a miss; a write on a hit. */
    fill_sentinel(&h);
    STATUS(t, rh_csg_intersect(shapes, 2, NULL, 3, &ray, 0.0f, inf, &h), RH_ERR_NULL_POINTER,
           "csg: steps NULL");
    CHECK(t, untouched(&h), "csg: no write after RH_ERR_NULL_POINTER");
    rh_ray hole = ray_of(2.0f, 2.0f, -5.0f, 0.0f, 0.0f, 1.0f);
    fill_sentinel(&h);
    STATUS(t, rh_csg_intersect(shapes, 2, diff, 3, &hole, 0.0f, inf, &h),
           in_family(RH_FAMILY_CSG, RH_MISS), "csg: down the hole");
    CHECK(t, untouched(&h), "csg: no write after RH_MISS");
    fill_sentinel(&h);
    STATUS(t, rh_csg_intersect(shapes, 2, diff, 3, &ray, 0.0f, inf, &h), ok, "csg: a hit");
    CHECK(t, (ok == RH_OK) == !untouched(&h), "csg: written on RH_OK only");
}

/* RH_MAX_CSG_LEAVES (8) unit cubes in a row along x, [2i, 2i + 1] x [0, 1]
 * x [0, 1], joined by 7 unions: the largest program, 2 * RH_MAX_CSG_LEAVES
 * - 1 = 15 steps. */
static size_t csg_row(rh_shape *shapes, rh_csg_step *steps, size_t leaves)
{
    size_t n = 0;
    for (size_t i = 0; i < leaves; i++) {
        float x = 2.0f * (float)i;
        shapes[i] = box_record(box_of(x, 0, 0, x + 1.0f, 1, 1));
        steps[n++] = leaf_step((uint32_t)i);
        if (i > 0) {
            steps[n++] = op_step(RH_CSG_UNION);
        }
    }
    return n;
}

/* The row's last cube, [CSG_ROW_LAST, CSG_ROW_LAST + 1] (14 to 15), and a
 * cube in its middle, [CSG_ROW_MID, CSG_ROW_MID + 1] (10 to 11). */
#define CSG_ROW_LAST (2 * (RH_MAX_CSG_LEAVES - 1))
#define CSG_ROW_MID (2 * (RH_MAX_CSG_LEAVES / 2 + 1))

static void check_csg_limits(rh_tally *t)
{
    const uint32_t F = RH_FAMILY_CSG;
    size_t n = csg_row(csg_shapes, csg_steps, RH_MAX_CSG_LEAVES);
    CHECK(t, n == 2 * RH_MAX_CSG_LEAVES - 1 && n < RH_MAX_CSG_STEPS, "the row: 15 steps");
    csg_status(t, csg_shapes, RH_MAX_CSG_LEAVES, csg_steps, n, in_family(F, RH_OK),
               "8 leaves, 15 steps");
    /* Along the row from x = -1 (t = x + 1), from x = 100 back (t = 100 -
     * x), from inside the middle cube, and down the gap after it. */
    static const csg_answer row[] = {
        {{-1, 0.5f, 0.5f, 1, 0, 0}, 0, INFINITY, 1, {-1, 0, 0}, 1, 0},
        {{-1, 0.5f, 0.5f, 1, 0, 0}, 1, INFINITY, 2, {1, 0, 0}, 0, 0},
        {{-1, 0.5f, 0.5f, 1, 0, 0}, 2, INFINITY, 3, {-1, 0, 0}, 1, 1},
        {{-1, 0.5f, 0.5f, 1, 0, 0}, CSG_ROW_LAST, INFINITY, CSG_ROW_LAST + 1, {-1, 0, 0}, 1,
         RH_MAX_CSG_LEAVES - 1},
        {{-1, 0.5f, 0.5f, 1, 0, 0}, CSG_ROW_LAST + 1, INFINITY, CSG_ROW_LAST + 2, {1, 0, 0}, 0,
         RH_MAX_CSG_LEAVES - 1},
        {{-1, 0.5f, 0.5f, 1, 0, 0}, CSG_ROW_LAST + 2, INFINITY, 0, {0}, 0, CSG_MISS},
        {{100, 0.5f, 0.5f, -1, 0, 0}, 0, INFINITY, 100 - (CSG_ROW_LAST + 1), {1, 0, 0}, 1,
         RH_MAX_CSG_LEAVES - 1},
        {{CSG_ROW_MID + 0.5f, 0.5f, 0.5f, 1, 0, 0}, 0, INFINITY, 0.5f, {1, 0, 0}, 0,
         CSG_ROW_MID / 2},
        {{CSG_ROW_MID + 1.5f, 0.5f, -3, 0, 0, 1}, 0, INFINITY, 0, {0}, 0, CSG_MISS},
    };
    _Static_assert(CSG_ROW_LAST == 14 && 100 - (CSG_ROW_LAST + 1) == 85 && CSG_ROW_MID == 10,
                   "the row's answers: the last cube [14, 15], the middle one [10, 11]");
    csg_answers(t, csg_shapes, RH_MAX_CSG_LEAVES, csg_steps, n, row, sizeof row / sizeof row[0],
                "the row of 8");
    /* A balanced tree of the same 8 leaves (3 levels of unions, as a binary
     * counter: after leaf i, one union per trailing zero of i + 1): the
     * same answers. */
    n = 0;
    for (uint32_t i = 0; i < RH_MAX_CSG_LEAVES; i++) {
        csg_steps[n++] = leaf_step(i);
        for (uint32_t k = i + 1; k % 2 == 0; k /= 2) {
            csg_steps[n++] = op_step(RH_CSG_UNION);
        }
    }
    CHECK(t, n == 2 * RH_MAX_CSG_LEAVES - 1, "the balanced tree: 15 steps");
    CHECK(t, csg_steps[2].op == RH_CSG_UNION && csg_steps[5].op == RH_CSG_UNION &&
                 csg_steps[6].op == RH_CSG_UNION && csg_steps[7].op == RH_CSG_LEAF &&
                 csg_steps[12].op == RH_CSG_UNION && csg_steps[13].op == RH_CSG_UNION &&
                 csg_steps[14].op == RH_CSG_UNION,
          "the balanced tree: 0 1 | 2 3 | | 4 5 | 6 7 | | |");
    csg_answers(t, csg_shapes, RH_MAX_CSG_LEAVES, csg_steps, n, row, sizeof row / sizeof row[0],
                "the balanced tree of 8");

    /* 9 leaves: refused at the 9th, in 16 steps or fewer. */
    n = csg_row(csg_shapes, csg_steps, RH_MAX_CSG_LEAVES + 1);
    CHECK(t, n == RH_MAX_CSG_STEPS + 1, "9 leaves, 8 unions: 17 steps");
    csg_status(t, csg_shapes, RH_MAX_CSG_LEAVES + 1, csg_steps, n, RH_ERR_CSG_TOO_MANY_STEPS,
               "17 steps");
    csg_status(t, csg_shapes, RH_MAX_CSG_LEAVES + 1, csg_steps, RH_MAX_CSG_STEPS,
               in_family(F, RH_ERR_CSG_TOO_MANY_LEAVES), "9 leaves in 16 steps");
    csg_status(t, csg_shapes, RH_MAX_CSG_LEAVES + 1, csg_steps, RH_MAX_CSG_STEPS - 1,
               in_family(F, RH_OK), "the first 15 of them: 8 leaves");
    /* 9 leaves then one operator: leaves first. */
    for (uint32_t i = 0; i <= RH_MAX_CSG_LEAVES; i++) {
        csg_steps[i] = leaf_step(i);
    }
    csg_steps[RH_MAX_CSG_LEAVES + 1] = op_step(RH_CSG_UNION);
    csg_status(t, csg_shapes, RH_MAX_CSG_LEAVES + 1, csg_steps, RH_MAX_CSG_LEAVES + 2,
               in_family(F, RH_ERR_CSG_TOO_MANY_LEAVES), "9 leaves in a row");
    csg_status(t, csg_shapes, RH_MAX_CSG_LEAVES + 1, csg_steps, RH_MAX_CSG_LEAVES,
               in_family(F, RH_ERR_CSG_UNFINISHED), "8 leaves and no operator");
    /* The 9th leaf's checks: out of range before too many; too many before
     * not a solid. */
    csg_shapes[RH_MAX_CSG_LEAVES + 1] =
        triangle_record(triangle_of(vec_of(0, 0, 1), vec_of(1, 0, 1), vec_of(0, 1, 1)), 0);
    csg_steps[RH_MAX_CSG_LEAVES] = leaf_step(RH_MAX_CSG_LEAVES + 2);
    csg_status(t, csg_shapes, RH_MAX_CSG_LEAVES + 2, csg_steps, RH_MAX_CSG_LEAVES + 2,
               in_family(F, RH_ERR_CSG_LEAF_OUT_OF_RANGE), "9th leaf out of range");
    csg_steps[RH_MAX_CSG_LEAVES] = leaf_step(RH_MAX_CSG_LEAVES + 1);
    csg_status(t, csg_shapes, RH_MAX_CSG_LEAVES + 2, csg_steps, RH_MAX_CSG_LEAVES + 2,
               in_family(F, RH_ERR_CSG_TOO_MANY_LEAVES), "9th leaf a triangle");
    csg_steps[RH_MAX_CSG_LEAVES] = op_step(0);
    csg_status(t, csg_shapes, RH_MAX_CSG_LEAVES + 2, csg_steps, RH_MAX_CSG_LEAVES + 2,
               in_family(F, RH_ERR_CSG_UNKNOWN_STEP), "9th step unknown");
    /* The same record named by all 8 leaves: one cube. */
    csg_steps[0] = leaf_step(3);
    for (uint32_t i = 1; i < RH_MAX_CSG_LEAVES; i++) {
        csg_steps[2 * i - 1] = leaf_step(3);
        csg_steps[2 * i] = op_step(i % 2 ? RH_CSG_UNION : RH_CSG_INTERSECTION);
    }
    static const csg_answer cube3[] = {
        {{-1, 0.5f, 0.5f, 1, 0, 0}, 0, INFINITY, 7, {-1, 0, 0}, 1, 3},
        {{-1, 0.5f, 0.5f, 1, 0, 0}, 7, INFINITY, 8, {1, 0, 0}, 0, 3},
        {{-1, 0.5f, 0.5f, 1, 0, 0}, 8, INFINITY, 0, {0}, 0, CSG_MISS},
    };
    csg_answers(t, csg_shapes, 4, csg_steps, 2 * RH_MAX_CSG_LEAVES - 1, cube3,
                sizeof cube3 / sizeof cube3[0], "record 3 named by 8 leaves");

    /* RH_MAX_SHAPES records, the program naming the last and the first. */
    for (size_t i = 0; i < RH_MAX_SHAPES; i++) {
        crowd[i] = sphere_record(sphere_of(0.0f, 0.0f, 10.0f + (float)i, 0.25f));
    }
    crowd[RH_MAX_SHAPES - 1] = box_record(box_of(-1, -1, 5, 1, 1, 7));
    rh_csg_step two[3] = {leaf_step(RH_MAX_SHAPES - 1), leaf_step(0), op_step(RH_CSG_UNION)};
    static const csg_answer crowded[] = {
        {{0, 0, 0, 0, 0, 1}, 0, INFINITY, 5, {0, 0, -1}, 1, RH_MAX_SHAPES - 1},
        {{0, 0, 0, 0, 0, 1}, 7, INFINITY, 9.75f, {0, 0, -1}, 1, 0},
    };
    csg_answers(t, crowd, RH_MAX_SHAPES, two, 3, crowded, sizeof crowded / sizeof crowded[0],
                "RH_MAX_SHAPES records");
    two[0] = leaf_step(RH_MAX_SHAPES);
    csg_status(t, crowd, RH_MAX_SHAPES, two, 3, in_family(F, RH_ERR_CSG_LEAF_OUT_OF_RANGE),
               "leaf RH_MAX_SHAPES");
}

static void check_csg_answers(rh_tally *t)
{
    rh_shape shapes[4];
    rh_csg_step s[8];
    /* The box [0,4]^3 minus the box [1,3]x[1,3]x[-1,5]: a square tube
     * along z. Its faces from the hole are the subtracted box's, normals
     * turned inward, record 1. */
    shapes[0] = box_record(box_of(0, 0, 0, 4, 4, 4));
    shapes[1] = box_record(box_of(1, 1, -1, 3, 3, 5));
    s[0] = leaf_step(0);
    s[1] = leaf_step(1);
    s[2] = op_step(RH_CSG_DIFFERENCE);
    static const csg_answer tube[] = {
        /* Across the hole along +x: in, out into the hole, in, out. */
        {{-1, 2, 2, 1, 0, 0}, 0, INFINITY, 1, {-1, 0, 0}, 1, 0},
        {{-1, 2, 2, 1, 0, 0}, 1, INFINITY, 2, {1, 0, 0}, 0, 1},
        {{-1, 2, 2, 1, 0, 0}, 2, INFINITY, 4, {-1, 0, 0}, 1, 1},
        {{-1, 2, 2, 1, 0, 0}, 4, INFINITY, 5, {1, 0, 0}, 0, 0},
        {{-1, 2, 2, 1, 0, 0}, 5, INFINITY, 0, {0}, 0, CSG_MISS},
        /* The range: open, so t_max at the first hit misses it. */
        {{-1, 2, 2, 1, 0, 0}, 0, 1, 0, {0}, 0, CSG_MISS},
        {{-1, 2, 2, 1, 0, 0}, 1, 2, 0, {0}, 0, CSG_MISS},
        {{-1, 2, 2, 1, 0, 0}, 0.5f, 3, 1, {-1, 0, 0}, 1, 0},
        {{-1, 2, 2, 1, 0, 0}, 1.5f, 3, 2, {1, 0, 0}, 0, 1},
        {{-1, 2, 2, 1, 0, 0}, -INFINITY, INFINITY, 1, {-1, 0, 0}, 1, 0},
        /* Along -y, and with longer directions (t is a distance). */
        {{2, 10, 2, 0, -1, 0}, 0, INFINITY, 6, {0, 1, 0}, 1, 0},
        {{2, 10, 2, 0, -1, 0}, 6, INFINITY, 7, {0, -1, 0}, 0, 1},
        {{2, 10, 2, 0, -2, 0}, 0, INFINITY, 6, {0, 1, 0}, 1, 0},
        {{2, 2, 2, 0, -4, 0}, 0, INFINITY, 1, {0, 1, 0}, 1, 1},
        /* From inside the hole: the hole's wall, entering. */
        {{2, 2, 2, 1, 0, 0}, 0, INFINITY, 1, {-1, 0, 0}, 1, 1},
        {{2, 2, 2, -1, 0, 0}, 0, INFINITY, 1, {1, 0, 0}, 1, 1},
        /* From inside the material: leaving into the hole or out. */
        {{0.5f, 2, 2, 1, 0, 0}, 0, INFINITY, 0.5f, {1, 0, 0}, 0, 1},
        {{0.5f, 2, 2, -1, 0, 0}, 0, INFINITY, 0.5f, {-1, 0, 0}, 0, 0},
        {{0.5f, 0.5f, 2, 0, 0, 1}, 0, INFINITY, 2, {0, 0, 1}, 0, 0},
        /* Down the hole, and beside the tube: misses. */
        {{2, 2, -5, 0, 0, 1}, 0, INFINITY, 0, {0}, 0, CSG_MISS},
        {{2, 2, 10, 0, 0, -1}, 0, INFINITY, 0, {0}, 0, CSG_MISS},
        {{5, 2, -5, 0, 0, 1}, 0, INFINITY, 0, {0}, 0, CSG_MISS},
        /* Through the material along z: the box's faces. */
        {{0.5f, 0.5f, -1, 0, 0, 1}, 0, INFINITY, 1, {0, 0, -1}, 1, 0},
        {{3.5f, 2, 10, 0, 0, -1}, 0, INFINITY, 6, {0, 0, 1}, 1, 0},
        /* Far: at 1e3 along x, the t exact. */
        {{-1024, 2, 2, 1, 0, 0}, 0, INFINITY, 1024, {-1, 0, 0}, 1, 0},
        {{-1024, 2, 2, 1, 0, 0}, 1024, INFINITY, 1025, {1, 0, 0}, 0, 1},
    };
    csg_answers(t, shapes, 2, s, 3, tube, sizeof tube / sizeof tube[0], "box minus box");

    /* The same difference, its records the other way round. */
    shapes[2] = shapes[0];
    s[0] = leaf_step(2);
    static const csg_answer swapped[] = {
        {{-1, 2, 2, 1, 0, 0}, 0, INFINITY, 1, {-1, 0, 0}, 1, 2},
        {{-1, 2, 2, 1, 0, 0}, 1, INFINITY, 2, {1, 0, 0}, 0, 1},
    };
    csg_answers(t, shapes, 3, s, 3, swapped, sizeof swapped / sizeof swapped[0],
                "box minus box, the box as record 2");

    /* Union and intersection of the box [0,4]^3 and the bar
     * [2,6]x[1,3]x[1,3]. */
    shapes[1] = box_record(box_of(2, 1, 1, 6, 3, 3));
    s[0] = leaf_step(0);
    s[1] = leaf_step(1);
    s[2] = op_step(RH_CSG_UNION);
    static const csg_answer joined[] = {
        {{-1, 2, 2, 1, 0, 0}, 0, INFINITY, 1, {-1, 0, 0}, 1, 0},
        {{-1, 2, 2, 1, 0, 0}, 1, INFINITY, 7, {1, 0, 0}, 0, 1},
        {{10, 2, 2, -1, 0, 0}, 0, INFINITY, 4, {1, 0, 0}, 1, 1},
        {{10, 2, 2, -1, 0, 0}, 4, INFINITY, 10, {-1, 0, 0}, 0, 0},
        {{3, 2, 2, 1, 0, 0}, 0, INFINITY, 3, {1, 0, 0}, 0, 1},
        {{3, 2, 2, -1, 0, 0}, 0, INFINITY, 3, {-1, 0, 0}, 0, 0},
        {{5, 2, 10, 0, 0, -1}, 0, INFINITY, 7, {0, 0, 1}, 1, 1},
        {{5, 5, 2, 0, 0, -1}, 0, INFINITY, 0, {0}, 0, CSG_MISS},
    };
    csg_answers(t, shapes, 2, s, 3, joined, sizeof joined / sizeof joined[0], "box union bar");
    s[2] = op_step(RH_CSG_INTERSECTION);
    static const csg_answer common[] = {
        {{-1, 2, 2, 1, 0, 0}, 0, INFINITY, 3, {-1, 0, 0}, 1, 1},
        {{-1, 2, 2, 1, 0, 0}, 3, INFINITY, 5, {1, 0, 0}, 0, 0},
        {{10, 2, 2, -1, 0, 0}, 0, INFINITY, 6, {1, 0, 0}, 1, 0},
        {{3, 2, 2, 0, 1, 0}, 0, INFINITY, 1, {0, 1, 0}, 0, 1},
        {{3, 2, 10, 0, 0, -1}, 0, INFINITY, 7, {0, 0, 1}, 1, 1},
        {{1, 2, 2, 0, 0, 1}, 0, INFINITY, 0, {0}, 0, CSG_MISS},
        {{5, 2, 2, 0, 0, 1}, 0, INFINITY, 0, {0}, 0, CSG_MISS},
    };
    csg_answers(t, shapes, 2, s, 3, common, sizeof common / sizeof common[0],
                "box intersection bar");

    /* Coincident faces. The box [0,4]^3 minus [2,4]x[0,4]x[0,4], which
     * shares its faces x = 4, y = 0, 4 and z = 0, 4: from +x the shared
     * face x = 4 is no boundary (inside both: outside the result), so the
     * first hit is the cut at x = 2, on record 1, turned inward. */
    shapes[1] = box_record(box_of(2, 0, 0, 4, 4, 4));
    s[2] = op_step(RH_CSG_DIFFERENCE);
    static const csg_answer cut[] = {
        {{10, 2, 2, -1, 0, 0}, 0, INFINITY, 8, {1, 0, 0}, 1, 1},
        {{10, 2, 2, -1, 0, 0}, 8, INFINITY, 10, {-1, 0, 0}, 0, 0},
        {{-1, 2, 2, 1, 0, 0}, 0, INFINITY, 1, {-1, 0, 0}, 1, 0},
        {{-1, 2, 2, 1, 0, 0}, 1, INFINITY, 3, {1, 0, 0}, 0, 1},
        {{-1, 2, 2, 1, 0, 0}, 3, INFINITY, 0, {0}, 0, CSG_MISS},
        {{3, 2, -1, 0, 0, 1}, 0, INFINITY, 0, {0}, 0, CSG_MISS},
        {{3, 2, 10, 0, 0, -1}, 0, INFINITY, 0, {0}, 0, CSG_MISS},
        {{1, 2, 10, 0, 0, -1}, 0, INFINITY, 6, {0, 0, 1}, 1, 0},
    };
    csg_answers(t, shapes, 2, s, 3, cut, sizeof cut / sizeof cut[0],
                "box minus a box sharing a face");
    /* A tie: the union of two boxes sharing the face x = 0, entered there
     * at once: the left operand's surface, whichever record it is. */
    shapes[1] = box_record(box_of(0, 1, 1, 2, 3, 3));
    s[2] = op_step(RH_CSG_UNION);
    static const csg_answer tie_left0[] = {
        {{-1, 2, 2, 1, 0, 0}, 0, INFINITY, 1, {-1, 0, 0}, 1, 0},
    };
    csg_answers(t, shapes, 2, s, 3, tie_left0, 1, "a tie in a union: the left operand");
    s[2] = op_step(RH_CSG_INTERSECTION);
    csg_answers(t, shapes, 2, s, 3, tie_left0, 1, "a tie in an intersection: the left operand");
    s[0] = leaf_step(1);
    s[1] = leaf_step(0);
    static const csg_answer tie_left1[] = {
        {{-1, 2, 2, 1, 0, 0}, 0, INFINITY, 1, {-1, 0, 0}, 1, 1},
    };
    csg_answers(t, shapes, 2, s, 3, tie_left1, 1, "a tie, operands swapped: the left operand");
    s[2] = op_step(RH_CSG_UNION);
    csg_answers(t, shapes, 2, s, 3, tie_left1, 1, "a tie, union swapped: the left operand");
    /* Two copies of one box, intersected: the left's faces both ways. */
    s[0] = leaf_step(0);
    s[1] = leaf_step(0);
    s[2] = op_step(RH_CSG_INTERSECTION);
    static const csg_answer same_box[] = {
        {{-1, 2, 2, 1, 0, 0}, 0, INFINITY, 1, {-1, 0, 0}, 1, 0},
        {{-1, 2, 2, 1, 0, 0}, 1, INFINITY, 5, {1, 0, 0}, 0, 0},
    };
    csg_answers(t, shapes, 1, s, 3, same_box, 2, "a box intersected with itself");
    /* A box minus itself: nothing (every face cancels). */
    s[2] = op_step(RH_CSG_DIFFERENCE);
    static const csg_answer nothing[] = {
        {{-1, 2, 2, 1, 0, 0}, 0, INFINITY, 0, {0}, 0, CSG_MISS},
        {{2, 2, 2, 0, 0, 1}, 0, INFINITY, 0, {0}, 0, CSG_MISS},
    };
    csg_answers(t, shapes, 1, s, 3, nothing, 2, "a box minus itself");

    /* A two-sided plane leaf is its half-space z - 2 <= 0: alone, and
     * cutting the box [0,4]^3 at z = 2. */
    shapes[1] = plane_record(plane_of(0, 0, 1, -2), 0);
    static const csg_answer half_space[] = {
        {{0, 0, 10, 0, 0, -1}, 0, INFINITY, 8, {0, 0, 1}, 1, 1},
        {{0, 0, 0, 0, 0, 1}, 0, INFINITY, 2, {0, 0, 1}, 0, 1},
        {{0, 0, 0, 0, 0, -1}, 0, INFINITY, 0, {0}, 0, CSG_MISS},
        {{0, 0, 10, 0, 0, 1}, 0, INFINITY, 0, {0}, 0, CSG_MISS},
        {{0, 0, 10, 1, 0, 0}, 0, INFINITY, 0, {0}, 0, CSG_MISS},
    };
    const rh_csg_step plane_leaf[1] = {leaf_step(1)};
    csg_answers(t, shapes, 2, plane_leaf, 1, half_space, 5, "a two-sided plane leaf");
    s[0] = leaf_step(0);
    s[1] = leaf_step(1);
    s[2] = op_step(RH_CSG_INTERSECTION);
    static const csg_answer lower[] = {
        {{2, 2, 10, 0, 0, -1}, 0, INFINITY, 8, {0, 0, 1}, 1, 1},
        {{2, 2, 10, 0, 0, -1}, 8, INFINITY, 10, {0, 0, -1}, 0, 0},
        {{-1, 2, 3, 1, 0, 0}, 0, INFINITY, 0, {0}, 0, CSG_MISS},
        {{-1, 2, 1, 1, 0, 0}, 0, INFINITY, 1, {-1, 0, 0}, 1, 0},
    };
    csg_answers(t, shapes, 2, s, 3, lower, 4, "the box cut by a half-space");
    s[2] = op_step(RH_CSG_DIFFERENCE);
    static const csg_answer upper[] = {
        {{2, 2, 10, 0, 0, -1}, 0, INFINITY, 6, {0, 0, 1}, 1, 0},
        {{2, 2, 10, 0, 0, -1}, 6, INFINITY, 8, {0, 0, -1}, 0, 1},
        {{2, 2, -10, 0, 0, 1}, 0, INFINITY, 12, {0, 0, -1}, 1, 1},
        {{-1, 2, 1, 1, 0, 0}, 0, INFINITY, 0, {0}, 0, CSG_MISS},
    };
    csg_answers(t, shapes, 2, s, 3, upper, 4, "the box minus a half-space");

    /* A ball minus a box, on the axis where f32 is exact. */
    shapes[0] = sphere_record(sphere_of(0, 0, 0, 2));
    shapes[1] = box_record(box_of(-1, -1, -1, 1, 1, 1));
    s[0] = leaf_step(0);
    s[1] = leaf_step(1);
    s[2] = op_step(RH_CSG_DIFFERENCE);
    static const csg_answer hollow[] = {
        {{-4, 0, 0, 1, 0, 0}, 0, INFINITY, 2, {-1, 0, 0}, 1, 0},
        {{-4, 0, 0, 1, 0, 0}, 2, INFINITY, 3, {1, 0, 0}, 0, 1},
        {{0, 0, 0, 0, 0, 1}, 0, INFINITY, 1, {0, 0, -1}, 1, 1},
        {{0, 0, 8, 0, 0, -1}, 0, INFINITY, 6, {0, 0, 1}, 1, 0},
    };
    csg_answers(t, shapes, 2, s, 3, hollow, 4, "a ball minus a box");
}

static void check_csg(rh_tally *t)
{
    check_csg_statuses(t);
    check_csg_pointers(t);
    check_csg_limits(t);
    check_csg_answers(t);
}

void rh_check_statuses(rh_tally *t)
{
    check_names(t);
    check_families(t);
    check_exact_answers(t);
    check_pointers(t);
    check_count(t);
    check_ranges(t);
    check_rays(t);
    check_records(t);
    check_oriented_boxes(t);
    check_polygons(t);
    check_meshes(t);
    check_polyhedra(t);
    check_csg(t);
}

/* ---- the vectors ------------------------------------------------------------ */

int rh_vec_hit_matches(const rh_hit *hit, const rh_vec_answer *want, char *detail, size_t size)
{
    int same = to_bits(hit->t) == want->t && to_bits(hit->point.x) == want->point[0] &&
               to_bits(hit->point.y) == want->point[1] &&
               to_bits(hit->point.z) == want->point[2] &&
               to_bits(hit->normal.x) == want->normal[0] &&
               to_bits(hit->normal.y) == want->normal[1] &&
               to_bits(hit->normal.z) == want->normal[2] && to_bits(hit->error) == want->error &&
               hit->shape == want->shape && (uint32_t)hit->entering == want->entering;
    detail[0] = '\0';
    if (!same) {
        snprintf(detail, size,
                 "got t %08lx p %08lx %08lx %08lx n %08lx %08lx %08lx e %08lx shape %lu in %d, "
                 "want t %08lx p %08lx %08lx %08lx n %08lx %08lx %08lx e %08lx shape %lu in %lu",
                 (unsigned long)to_bits(hit->t), (unsigned long)to_bits(hit->point.x),
                 (unsigned long)to_bits(hit->point.y), (unsigned long)to_bits(hit->point.z),
                 (unsigned long)to_bits(hit->normal.x), (unsigned long)to_bits(hit->normal.y),
                 (unsigned long)to_bits(hit->normal.z), (unsigned long)to_bits(hit->error),
                 (unsigned long)hit->shape, hit->entering, (unsigned long)want->t,
                 (unsigned long)want->point[0], (unsigned long)want->point[1],
                 (unsigned long)want->point[2], (unsigned long)want->normal[0],
                 (unsigned long)want->normal[1], (unsigned long)want->normal[2],
                 (unsigned long)want->error, (unsigned long)want->shape,
                 (unsigned long)want->entering);
    }
    return same;
}

/* Compares a returned status and hit with rayhit's answer, bit for bit. */
static void compare(rh_tally *t, size_t index, const char *call, rh_status got,
                    const rh_hit *hit, const rh_vec_answer *want, rh_status want_status)
{
    char what[96];
    snprintf(what, sizeof what, "vector %lu, %s", (unsigned long)index, call);
    STATUS(t, got, want_status, what);
    if (got != RH_OK || want_status != RH_OK) {
        return;
    }
    char detail[256];
    int same = rh_vec_hit_matches(hit, want, detail, sizeof detail);
    tally(t, same, __LINE__, what, detail);
}

/* The records of one vector, as C fills them in. */
static rh_shape vector_scene[RH_MAX_SHAPES];

void rh_check_vectors(rh_tally *t)
{
    unsigned long hits = 0, singles = 0;
    for (size_t c = 0; c < rh_vec_case_count; c++) {
        const rh_vec_case *v = &rh_vec_cases[c];
        int all_present = 1;
        CHECK(t, v->shape_count <= RH_MAX_SHAPES &&
                     v->first_shape + v->shape_count <= rh_vec_shape_count,
              "vector shapes in bounds");
        for (uint32_t i = 0; i < v->shape_count && i < RH_MAX_SHAPES; i++) {
            const rh_vec_shape *s = &rh_vec_shapes[v->first_shape + i];
            vector_scene[i].tag = s->tag;
            vector_scene[i].flags = s->flags;
            memcpy(vector_scene[i].data.words, s->words, sizeof s->words);
            all_present = all_present && has_family(s->tag);
        }
        rh_ray ray = ray_of(from_bits(v->ray[0]), from_bits(v->ray[1]), from_bits(v->ray[2]),
                            from_bits(v->ray[3]), from_bits(v->ray[4]), from_bits(v->ray[5]));
        float t_min = from_bits(v->range[0]), t_max = from_bits(v->range[1]);

        rh_hit h;
        rh_status want = !all_present ? RH_ERR_NOT_COMPILED_IN : v->closest.hit ? RH_OK : RH_MISS;
        rh_status got = intersect(t, vector_scene, v->shape_count, &ray, t_min, t_max, &h);
        compare(t, c, "rh_intersect", got, &h, &v->closest, want);
        hits += got == RH_OK;
        want = !all_present ? RH_ERR_NOT_COMPILED_IN : v->any ? RH_OK : RH_MISS;
        STATUS(t, rh_any_hit(vector_scene, v->shape_count, &ray, t_min, t_max), want,
               "vector: rh_any_hit");

        if (v->first_single == RH_VEC_NO_SINGLES) {
            continue;
        }
        for (uint32_t i = 0; i < v->shape_count; i++) {
            const rh_vec_answer *single = &rh_vec_singles[v->first_single + i];
            want = !has_family(vector_scene[i].tag) ? RH_ERR_NOT_COMPILED_IN
                   : single->hit             ? RH_OK
                                             : RH_MISS;
            if (vector_scene[i].tag == RH_SHAPE_SPHERE) {
                got = sphere_intersect(t, &vector_scene[i].data.sphere, &ray, t_min, t_max, &h);
                compare(t, c, "rh_sphere_intersect", got, &h, single, want);
            } else if (vector_scene[i].tag == RH_SHAPE_TRIANGLE) {
                got = triangle_intersect(t, &vector_scene[i].data.triangle,
                                         vector_scene[i].flags, &ray, t_min, t_max, &h);
                compare(t, c, "rh_triangle_intersect", got, &h, single, want);
            } else if (vector_scene[i].tag == RH_SHAPE_BOX) {
                got = box_intersect(t, &vector_scene[i].data.box, &ray, t_min, t_max, &h);
                compare(t, c, "rh_box_intersect", got, &h, single, want);
            } else if (vector_scene[i].tag == RH_SHAPE_SLAB) {
                got = slab_intersect(t, &vector_scene[i].data.slab, &ray, t_min, t_max, &h);
                compare(t, c, "rh_slab_intersect", got, &h, single, want);
            } else if (vector_scene[i].tag == RH_SHAPE_ORIENTED_BOX) {
                got = oriented_box_intersect(t, &vector_scene[i].data.oriented_box, &ray, t_min,
                                             t_max, &h);
                compare(t, c, "rh_oriented_box_intersect", got, &h, single, want);
            } else if (vector_scene[i].tag == RH_SHAPE_PLANE) {
                got = plane_intersect(t, &vector_scene[i].data.plane, vector_scene[i].flags, &ray,
                                      t_min, t_max, &h);
                compare(t, c, "rh_plane_intersect", got, &h, single, want);
            } else {
                /* A tag the vectors should not hold: no one-shape call to
                 * compare, so it is a failure rather than a guess. */
                CHECK(t, 0, "vector shape with a tag that has no one-shape call");
            }
            got = intersect(t, &vector_scene[i], 1, &ray, t_min, t_max, &h);
            compare(t, c, "rh_intersect on one shape", got, &h, single, want);
            singles++;
        }
    }
    printf("vectors: %lu cases (%lu hits), %lu single-shape answers\n",
           (unsigned long)rh_vec_case_count, hits, singles);
}
