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
_Static_assert(sizeof(rh_box) <= sizeof(rh_shape_data) &&
                   sizeof(rh_triangle) <= sizeof(rh_shape_data) &&
                   sizeof(rh_slab) <= sizeof(rh_shape_data),
               "the new families fit in the payload");
_Static_assert(RH_SHAPE_SPHERE == 1 && RH_SHAPE_PLANE == 2 && RH_SHAPE_TRIANGLE == 3 &&
                   RH_SHAPE_BOX == 4 && RH_SHAPE_SLAB == 5,
               "the tags");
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

/* A hit whose bytes are all 0xA5: any write shows. */
static rh_hit sentinel(void)
{
    rh_hit h;
    memset(&h, 0xA5, sizeof h);
    return h;
}

static int untouched(const rh_hit *h)
{
    rh_hit s = sentinel();
    return memcmp(h, &s, sizeof s) == 0;
}

/* rh_intersect with a sentinel output: the status, and (for any status
 * but RH_OK) that nothing was written. */
static rh_status intersect(rh_tally *t, const rh_shape *shapes, size_t count, const rh_ray *ray,
                           float t_min, float t_max, rh_hit *out)
{
    rh_hit local = sentinel();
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
    rh_hit local = sentinel();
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
    rh_hit local = sentinel();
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
    rh_hit local = sentinel();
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
    rh_hit local = sentinel();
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
    rh_hit local = sentinel();
    rh_status s = rh_slab_intersect(slab, ray, t_min, t_max, &local);
    if (s != RH_OK) {
        CHECK(t, untouched(&local), "rh_slab_intersect wrote *out_hit without RH_OK");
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
    CHECK(t, !rh_family_available(0), "rh_family_available(0)");
    CHECK(t, !rh_family_available(6), "rh_family_available(6)");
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
    unsigned char bytes[2 * sizeof(rh_shape) + 8];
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
    rh_hit h = sentinel();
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
        /* The ray is refused before the shapes. */
        if (want != RH_OK) {
            every_query(t, &bad, &rays[i], 0.0f, INFINITY, want, whats[i]);
            every_query(t, &bad_tri, &rays[i], 0.0f, INFINITY, want, whats[i]);
            every_query(t, &bad_box, &rays[i], 0.0f, INFINITY, want, whats[i]);
            every_query(t, &bad_slab, &rays[i], 0.0f, INFINITY, want, whats[i]);
        }
    }
}

static void check_records(rh_tally *t)
{
    const uint32_t S = RH_SHAPE_SPHERE, P = RH_SHAPE_PLANE, T = RH_SHAPE_TRIANGLE,
                   B = RH_SHAPE_BOX, L = RH_SHAPE_SLAB;

    /* Tags, then the family, then flags, then the parameters. */
    bad_record(t, tagged(0, 0), RH_ERR_UNKNOWN_TAG, "tag 0 (a zero-filled record)");
    bad_record(t, tagged(6, 0), RH_ERR_UNKNOWN_TAG, "tag 6");
    bad_record(t, tagged(RH_SHAPE_SLAB + 1, RH_FLAG_ONE_SIDED), RH_ERR_UNKNOWN_TAG,
               "tag after the last family");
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
}

/* ---- the vectors ------------------------------------------------------------ */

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
    int same = to_bits(hit->t) == want->t && to_bits(hit->point.x) == want->point[0] &&
               to_bits(hit->point.y) == want->point[1] &&
               to_bits(hit->point.z) == want->point[2] &&
               to_bits(hit->normal.x) == want->normal[0] &&
               to_bits(hit->normal.y) == want->normal[1] &&
               to_bits(hit->normal.z) == want->normal[2] && to_bits(hit->error) == want->error &&
               hit->shape == want->shape && (uint32_t)hit->entering == want->entering;
    char detail[256];
    detail[0] = '\0';
    if (!same) {
        snprintf(detail, sizeof detail,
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
            } else {
                got = plane_intersect(t, &vector_scene[i].data.plane, vector_scene[i].flags, &ray, t_min, t_max,
                                      &h);
                compare(t, c, "rh_plane_intersect", got, &h, single, want);
            }
            got = intersect(t, &vector_scene[i], 1, &ray, t_min, t_max, &h);
            compare(t, c, "rh_intersect on one shape", got, &h, single, want);
            singles++;
        }
    }
    printf("vectors: %lu cases (%lu hits), %lu single-shape answers\n",
           (unsigned long)rh_vec_case_count, hits, singles);
}
