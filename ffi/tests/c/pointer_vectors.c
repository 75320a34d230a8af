/*
 * The pointer calls against rayhit's own answers (pointer_vectors.h): each
 * polygon, mesh, polyhedron and CSG vector through its call, the status and
 * every field of the hit compared bit for bit. The expected answers are
 * rayhit's Rust API's, computed on the host by `cargo xtask ffi`; nothing
 * here is derived from the library under test.
 */
#include "pointer_vectors.h"

#include <stdio.h>
#include <string.h>

/* At most this many failures are printed; all are counted. */
#define MAX_REPORTS 20

static unsigned long reports;

static void check(rh_tally *t, int ok, const char *what, size_t index, const char *detail)
{
    if (ok) {
        t->passed++;
        return;
    }
    t->failed++;
    if (reports++ < MAX_REPORTS) {
        printf("FAIL pointer_vectors.c: %s %lu: %s\n", what, (unsigned long)index, detail);
    }
}

static int has_family(uint32_t tag)
{
    return tag < 32 && ((RH_TEST_FAMILIES >> tag) & 1u) != 0;
}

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

static rh_ray ray_from(const uint32_t bits[6])
{
    rh_ray ray;
    ray.origin.x = from_bits(bits[0]);
    ray.origin.y = from_bits(bits[1]);
    ray.origin.z = from_bits(bits[2]);
    ray.direction.x = from_bits(bits[3]);
    ray.direction.y = from_bits(bits[4]);
    ray.direction.z = from_bits(bits[5]);
    return ray;
}

/* Fills `h` with a pattern (a valid bool in `entering`) that a call must
 * leave as it is unless it answers RH_OK. */
static void poison(rh_hit *h)
{
    memset(h, 0x5a, sizeof *h);
    h->entering = true;
}

/* The status must be `want`; with RH_OK every field of `h` must have
 * `a`'s bits, and otherwise `h` must still equal `before`. */
static void compare(rh_tally *t, const char *what, size_t index, rh_status got, const rh_hit *h,
                    const rh_hit *before, rh_status want, const rh_vec_answer *a)
{
    char detail[320];
    if (got != want) {
        snprintf(detail, sizeof detail, "status %s (%lu), want %s (%lu)", rh_status_name(got),
                 (unsigned long)got, rh_status_name(want), (unsigned long)want);
        check(t, 0, what, index, detail);
        return;
    }
    check(t, 1, what, index, "");
    if (got != RH_OK) {
        check(t, memcmp(h, before, sizeof *h) == 0, what, index,
              "out_hit written without RH_OK");
        return;
    }
    int same = rh_vec_hit_matches(h, a, detail, sizeof detail);
    check(t, same, what, index, detail);
}

/* rayhit's status, or RH_ERR_NOT_COMPILED_IN for a library without the
 * family (every vector's pointers, counts, range and ray are valid, so the
 * family check is the first that can refuse). */
static rh_status expected(uint32_t family, uint32_t status)
{
    return has_family(family) ? status : RH_ERR_NOT_COMPILED_IN;
}

static unsigned long hits;

static void check_polygons(rh_tally *t)
{
    for (size_t c = 0; c < rh_pvec_polygon_case_count; c++) {
        const rh_pvec_polygon_case *v = &rh_pvec_polygon_cases[c];
        check(t, (size_t)v->first_vertex + v->vertex_count <= rh_pvec_point_count,
              "polygon vector in bounds", c, "");
        rh_ray ray = ray_from(v->ray);
        rh_hit h, before;
        poison(&h);
        memcpy(&before, &h, sizeof h);
        rh_status got = rh_polygon_intersect(rh_pvec_points + v->first_vertex, v->vertex_count,
                                             v->flags, &ray, from_bits(v->range[0]),
                                             from_bits(v->range[1]), &h);
        compare(t, "polygon vector", c, got, &h, &before,
                expected(RH_FAMILY_POLYGON, v->status), &v->hit);
        hits += got == RH_OK;
    }
}

static void check_meshes(rh_tally *t)
{
    for (size_t c = 0; c < rh_pvec_mesh_case_count; c++) {
        const rh_pvec_mesh_case *v = &rh_pvec_mesh_cases[c];
        check(t,
              (size_t)v->first_vertex + v->vertex_count <= rh_pvec_point_count &&
                  (size_t)v->first_index + 3 * (size_t)v->triangle_count <= rh_pvec_index_count,
              "mesh vector in bounds", c, "");
        rh_ray ray = ray_from(v->ray);
        rh_hit h, before;
        poison(&h);
        memcpy(&before, &h, sizeof h);
        rh_status got = rh_mesh_intersect(rh_pvec_points + v->first_vertex, v->vertex_count,
                                          rh_pvec_indices + v->first_index, v->triangle_count,
                                          v->flags, &ray, from_bits(v->range[0]),
                                          from_bits(v->range[1]), &h);
        compare(t, "mesh vector", c, got, &h, &before, expected(RH_SHAPE_TRIANGLE, v->status),
                &v->hit);
        hits += got == RH_OK;
    }
}

/* Static: 544 bytes each, kept off the firmware's stack. */
static rh_polyhedron built, untouched;

static void check_polyhedra(rh_tally *t)
{
    for (size_t p = 0; p < rh_pvec_polyhedron_count; p++) {
        const rh_pvec_polyhedron *v = &rh_pvec_polyhedra[p];
        char detail[160];
        memset(&built, 0x5a, sizeof built);
        memcpy(&untouched, &built, sizeof built);
        rh_status got;
        if (v->from_points) {
            check(t, (size_t)v->first + v->count <= rh_pvec_point_count,
                  "polyhedron points in bounds", p, "");
            got = rh_polyhedron_from_points(rh_pvec_points + v->first, v->count, &built);
        } else {
            check(t, (size_t)v->first + v->count <= rh_pvec_plane_count,
                  "polyhedron planes in bounds", p, "");
            got = rh_polyhedron_build(rh_pvec_planes + v->first, v->count, &built);
        }
        rh_status want = expected(RH_FAMILY_POLYHEDRON, v->status);
        snprintf(detail, sizeof detail, "status %s (%lu), want %s (%lu)", rh_status_name(got),
                 (unsigned long)got, rh_status_name(want), (unsigned long)want);
        check(t, got == want, "polyhedron build", p, detail);
        if (got != RH_OK) {
            check(t, memcmp(&built, &untouched, sizeof built) == 0, "polyhedron build", p,
                  "record written without RH_OK");
        } else {
            /* The record's faces are rayhit's planes, bit for bit: the
             * faces rh_hit.shape names. */
            int same = built.count == v->face_count &&
                       (size_t)v->first_face + v->face_count <= rh_pvec_face_count;
            for (uint32_t i = 0; same && i < v->face_count; i++) {
                const uint32_t *f = rh_pvec_faces[v->first_face + i];
                const rh_plane *q = &built.planes[i];
                same = to_bits(q->a) == f[0] && to_bits(q->b) == f[1] && to_bits(q->c) == f[2] &&
                       to_bits(q->d) == f[3];
            }
            snprintf(detail, sizeof detail, "count %lu, want %lu faces of rayhit's bits",
                     (unsigned long)built.count, (unsigned long)v->face_count);
            check(t, same, "polyhedron faces", p, same ? "" : detail);
        }
        for (size_t c = 0; c < rh_pvec_polyhedron_case_count; c++) {
            const rh_pvec_polyhedron_case *q = &rh_pvec_polyhedron_cases[c];
            if (q->polyhedron != p) {
                continue;
            }
            rh_ray ray = ray_from(q->ray);
            rh_hit h, before;
            poison(&h);
            memcpy(&before, &h, sizeof h);
            got = rh_polyhedron_intersect(&built, &ray, from_bits(q->range[0]),
                                          from_bits(q->range[1]), &h);
            compare(t, "polyhedron vector", c, got, &h, &before,
                    expected(RH_FAMILY_POLYHEDRON, q->status), &q->hit);
            hits += got == RH_OK;
        }
    }
}

/* A program's records, as C fills them in (at most RH_MAX_CSG_LEAVES per
 * program in the tables, and a few spare). */
static rh_shape csg_records[2 * RH_MAX_CSG_LEAVES];

static unsigned long csg_hits;

static void check_csg(rh_tally *t)
{
    for (size_t p = 0; p < rh_pvec_csg_program_count; p++) {
        const rh_pvec_csg_program *v = &rh_pvec_csg_programs[p];
        char detail[160];
        int in_bounds = v->shape_count <= sizeof csg_records / sizeof csg_records[0] &&
                        (size_t)v->first_shape + v->shape_count <= rh_pvec_csg_shape_count &&
                        (size_t)v->first_step + v->step_count <= rh_pvec_csg_step_count;
        check(t, in_bounds, "csg program in bounds", p, "");
        if (!in_bounds) {
            continue;
        }
        for (uint32_t i = 0; i < v->shape_count; i++) {
            const rh_vec_shape *s = &rh_pvec_csg_shapes[v->first_shape + i];
            csg_records[i].tag = s->tag;
            csg_records[i].flags = s->flags;
            memcpy(csg_records[i].data.words, s->words, sizeof s->words);
        }
        const rh_csg_step *steps = rh_pvec_csg_steps + v->first_step;
        rh_status got = rh_csg_check(csg_records, v->shape_count, steps, v->step_count);
        rh_status want = expected(RH_FAMILY_CSG, v->status);
        snprintf(detail, sizeof detail, "status %s (%lu), want %s (%lu)", rh_status_name(got),
                 (unsigned long)got, rh_status_name(want), (unsigned long)want);
        check(t, got == want, "csg program check", p, detail);
        for (size_t c = 0; c < rh_pvec_csg_case_count; c++) {
            const rh_pvec_csg_case *q = &rh_pvec_csg_cases[c];
            if (q->program != p) {
                continue;
            }
            rh_ray ray = ray_from(q->ray);
            rh_hit h, before;
            poison(&h);
            memcpy(&before, &h, sizeof h);
            got = rh_csg_intersect(csg_records, v->shape_count, steps, v->step_count, &ray,
                                   from_bits(q->range[0]), from_bits(q->range[1]), &h);
            compare(t, "csg vector", c, got, &h, &before, expected(RH_FAMILY_CSG, q->status),
                    &q->hit);
            csg_hits += got == RH_OK;
        }
    }
}

void rh_check_pointer_vectors(rh_tally *t)
{
    hits = 0;
    csg_hits = 0;
    check_polygons(t);
    check_meshes(t);
    check_polyhedra(t);
    check_csg(t);
    printf("pointer vectors: %lu polygon, %lu mesh, %lu polyhedron cases over %lu polyhedra "
           "(%lu hits)\n",
           (unsigned long)rh_pvec_polygon_case_count, (unsigned long)rh_pvec_mesh_case_count,
           (unsigned long)rh_pvec_polyhedron_case_count, (unsigned long)rh_pvec_polyhedron_count,
           hits);
    printf("csg vectors: %lu cases over %lu programs (%lu hits)\n",
           (unsigned long)rh_pvec_csg_case_count, (unsigned long)rh_pvec_csg_program_count,
           csg_hits);
}
