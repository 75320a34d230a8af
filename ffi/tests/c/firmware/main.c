/*
 * The C firmware: links the thumbv7em-none-eabihf librayhit_ffi.a into a
 * newlib program for mps2-an386 (Cortex-M4F, hardware single-precision
 * floats), runs every check of checks.c (bad inputs, exact answers, and the
 * vectors: rayhit's own answers computed on the host, compared bit for
 * bit), measures the stack of a few calls, prints the tally over
 * semihosting and exits with status 0 only if every check passed. Its last
 * line is "firmware: N passed, M failed".
 *
 * Run by `cargo xtask ffi` under
 *   qemu-system-arm -machine mps2-an386 -cpu cortex-m4 -nographic
 *     -semihosting-config enable=on,target=native -kernel firmware.elf
 */
#define _DEFAULT_SOURCE /* sbrk, in <unistd.h> */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "checks.h"
#include "pointer_vectors.h"

/* ---- stack use ----------------------------------------------------------------
 *
 * The words below the stack pointer are painted with a pattern, the call
 * runs, and the deepest word no longer holding the pattern is as far as
 * the call reached. The figure counts everything below the measuring
 * function's frame: the thunk that makes the call (its saved registers and
 * the arguments passed on the stack, a few words) and the library's frames.
 */

#define PAINT 0xC5A3E11Du
#define PAINT_BYTES 24576u

static const rh_shape *stack_shapes;
static size_t stack_shape_count;
static const rh_csg_step *stack_steps;
static size_t stack_step_count;
static const rh_polyhedron *stack_polyhedron;
static rh_ray stack_ray;
static rh_hit stack_hit;
static volatile rh_status stack_status;

/* A known use, to check the measurement: a 1 KiB local array. */
__attribute__((noinline)) static void call_kib(void)
{
    volatile uint32_t words[256];
    for (size_t i = 0; i < 256; i++) {
        words[i] = (uint32_t)i;
    }
    stack_status = (rh_status)words[255];
}

__attribute__((noinline)) static void call_csg(void)
{
    stack_status = rh_csg_intersect(stack_shapes, stack_shape_count, stack_steps,
                                    stack_step_count, &stack_ray, 0.0f, INFINITY, &stack_hit);
}

__attribute__((noinline)) static void call_csg_check(void)
{
    stack_status = rh_csg_check(stack_shapes, stack_shape_count, stack_steps, stack_step_count);
}

__attribute__((noinline)) static void call_intersect(void)
{
    stack_status =
        rh_intersect(stack_shapes, stack_shape_count, &stack_ray, 0.0f, INFINITY, &stack_hit);
}

__attribute__((noinline)) static void call_polyhedron(void)
{
    stack_status = rh_polyhedron_intersect(stack_polyhedron, &stack_ray, 0.0f, INFINITY,
                                           &stack_hit);
}

/* The bytes of stack `call` used below this function's frame, or 0 if the
 * painted area would reach the heap (or the call went past it). */
__attribute__((noinline)) static size_t stack_used(void (*call)(void))
{
    uint32_t *sp;
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    /* Leave a few words below sp for this function's own calls' spills. */
    volatile uint32_t *top = sp - 4;
    volatile uint32_t *bottom = top - PAINT_BYTES / 4;
    if ((uintptr_t)bottom <= (uintptr_t)sbrk(0) + 1024u) {
        return 0;
    }
    for (volatile uint32_t *p = bottom; p < top; p++) {
        *p = PAINT;
    }
    call();
    volatile uint32_t *p = bottom;
    while (p < top && *p == PAINT) {
        p++;
    }
    if (p == bottom) {
        return 0;
    }
    return (size_t)((uintptr_t)sp - (uintptr_t)p);
}

static rh_shape capacity_shapes[RH_MAX_CSG_LEAVES];
static rh_csg_step capacity_steps[2 * RH_MAX_CSG_LEAVES - 1];
static rh_polyhedron crate;
static rh_polyhedron prism;

/* RH_MAX_CSG_LEAVES (8) leaves along the x axis: with `all_oriented`, every
 * one an oriented box (the largest solid); otherwise every other one (4),
 * the rest a ball and a box in turn. The ray along the axis crosses them
 * all. */
static void capacity_leaves(int all_oriented)
{
    for (uint32_t i = 0; i < RH_MAX_CSG_LEAVES; i++) {
        rh_shape *s = &capacity_shapes[i];
        float x = 2.0f * (float)i;
        memset(s, 0, sizeof *s);
        switch (all_oriented ? 0 : i % 4) {
        case 0:
        case 2:
            s->tag = RH_SHAPE_ORIENTED_BOX;
            s->data.oriented_box.centre.x = x;
            s->data.oriented_box.half_extents.x = 0.75f;
            s->data.oriented_box.half_extents.y = 0.5f;
            s->data.oriented_box.half_extents.z = 0.5f;
            /* A turn of 0.5 rad about (1, 1, 1)/sqrt(3). */
            s->data.oriented_box.rotation.x = 0.14283875f;
            s->data.oriented_box.rotation.y = 0.14283875f;
            s->data.oriented_box.rotation.z = 0.14283875f;
            s->data.oriented_box.rotation.w = 0.96891242f;
            break;
        case 1:
            s->tag = RH_SHAPE_SPHERE;
            s->data.sphere.centre.x = x;
            s->data.sphere.radius = 0.8f;
            break;
        default:
            s->tag = RH_SHAPE_BOX;
            s->data.box.min.x = x - 0.5f;
            s->data.box.min.y = -0.5f;
            s->data.box.min.z = -0.5f;
            s->data.box.max.x = x + 0.5f;
            s->data.box.max.y = 0.5f;
            s->data.box.max.z = 0.5f;
            break;
        }
    }
}

static void set_step(size_t i, uint32_t op, uint32_t leaf)
{
    capacity_steps[i].op = op;
    capacity_steps[i].leaf = leaf;
}

/* The deepest tree: all 8 leaves, then 7 operators (a right-deep chain, 8
 * levels, 7 operators deep): unions and differences in turn. */
static size_t right_deep(void)
{
    for (uint32_t i = 0; i < RH_MAX_CSG_LEAVES; i++) {
        set_step(i, RH_CSG_LEAF, i);
    }
    for (uint32_t i = 0; i + 1 < RH_MAX_CSG_LEAVES; i++) {
        set_step(RH_MAX_CSG_LEAVES + i, i % 2 ? RH_CSG_DIFFERENCE : RH_CSG_UNION, 0);
    }
    return 2 * RH_MAX_CSG_LEAVES - 1;
}

/* A left-deep chain: leaf, leaf, op, leaf, op, ... (8 levels). */
static size_t left_deep(void)
{
    set_step(0, RH_CSG_LEAF, 0);
    for (uint32_t i = 1; i < RH_MAX_CSG_LEAVES; i++) {
        set_step(2 * i - 1, RH_CSG_LEAF, i);
        set_step(2 * i, i % 2 ? RH_CSG_UNION : RH_CSG_DIFFERENCE, 0);
    }
    return 2 * RH_MAX_CSG_LEAVES - 1;
}

/* A balanced tree: 4 levels (after leaf i, one operator per trailing zero
 * of i + 1; unions, differences, then a union at the root). */
static size_t balanced_tree(void)
{
    size_t n = 0;
    for (uint32_t i = 0; i < RH_MAX_CSG_LEAVES; i++) {
        set_step(n++, RH_CSG_LEAF, i);
        uint32_t level = 1;
        for (uint32_t k = i + 1; k % 2 == 0; k /= 2, level++) {
            set_step(n++, level % 2 ? RH_CSG_UNION : RH_CSG_DIFFERENCE, 0);
        }
    }
    return n;
}

/* What the measurements found: every figure plausible (the 1 KiB check
 * within a word or so of 1 KiB, every other figure non-zero), and every
 * measured call answering RH_OK. */
typedef struct stack_checks {
    int measured;
    int answered;
} stack_checks;

/* Measures `call`'s stack, prints it as "stack: <name> N bytes (<what>;
 * <status>)" and records its figure and status in `c`. */
static void report_stack(stack_checks *c, const char *name, const char *what,
                         void (*call)(void))
{
    size_t used = stack_used(call);
    rh_status status = stack_status;
    printf("stack: %s %lu bytes (%s; %s)\n", name, (unsigned long)used, what,
           rh_status_name(status));
    c->measured &= used > 0;
    c->answered &= status == RH_OK;
}

static void measure_stack(rh_tally *t)
{
    static const rh_plane planes[6] = {{-1, 0, 0, -1}, {1, 0, 0, -1}, {0, -1, 0, -1},
                                       {0, 1, 0, -1},  {0, 0, -1, 4}, {0, 0, 1, -6}};
    /* RH_MAX_POLYHEDRON_PLANES (32): a 30-sided prism, its sides
     * (round(8 cos), round(8 sin)) of 12-degree turns, between z = 4 and 6. */
    static const signed char sides[30][2] = {
        {8, 0},   {8, 2},   {7, 3},   {6, 5},   {5, 6},   {4, 7},   {2, 8},   {1, 8},
        {-1, 8},  {-2, 8},  {-4, 7},  {-5, 6},  {-6, 5},  {-7, 3},  {-8, 2},  {-8, 0},
        {-8, -2}, {-7, -3}, {-6, -5}, {-5, -6}, {-4, -7}, {-2, -8}, {-1, -8}, {1, -8},
        {2, -8},  {4, -7},  {5, -6},  {6, -5},  {7, -3},  {8, -2}};
    static rh_plane prism_planes[RH_MAX_POLYHEDRON_PLANES];
    for (size_t i = 0; i < 30; i++) {
        prism_planes[i].a = (float)sides[i][0];
        prism_planes[i].b = (float)sides[i][1];
        prism_planes[i].c = 0.0f;
        prism_planes[i].d = -8.0f;
    }
    prism_planes[30] = planes[4];
    prism_planes[31] = planes[5];
    /* A small program: a box minus a ball (2 leaves, 3 steps). */
    rh_shape small_shapes[2];
    memset(small_shapes, 0, sizeof small_shapes);
    small_shapes[0].tag = RH_SHAPE_BOX;
    small_shapes[0].data.box.min.x = -1.0f;
    small_shapes[0].data.box.min.y = -1.0f;
    small_shapes[0].data.box.min.z = -1.0f;
    small_shapes[0].data.box.max.x = 1.0f;
    small_shapes[0].data.box.max.y = 1.0f;
    small_shapes[0].data.box.max.z = 1.0f;
    small_shapes[1].tag = RH_SHAPE_SPHERE;
    small_shapes[1].data.sphere.centre.z = 1.0f;
    small_shapes[1].data.sphere.radius = 0.5f;
    static const rh_csg_step small_steps[3] = {
        {RH_CSG_LEAF, 0}, {RH_CSG_LEAF, 1}, {RH_CSG_DIFFERENCE, 0}};

    stack_shapes = capacity_shapes;
    stack_shape_count = RH_MAX_CSG_LEAVES;
    stack_steps = capacity_steps;
    stack_ray.origin.x = -5.0f;
    stack_ray.origin.y = 0.01f;
    stack_ray.origin.z = 0.02f;
    stack_ray.direction.x = 1.0f;
    stack_ray.direction.y = 0.0f;
    stack_ray.direction.z = 0.0f;

    size_t kib = stack_used(call_kib);
    printf("stack: a 1 KiB local array %lu bytes (the measurement's check)\n", (unsigned long)kib);
    stack_checks c = {kib >= 1024 && kib < 1024 + 64, 1};

    /* The mixed leaves (4 oriented boxes): right-deep, left-deep, balanced. */
    capacity_leaves(0);
    stack_step_count = right_deep();
    report_stack(&c, "rh_csg_intersect",
                 "8 leaves, 4 oriented boxes, 15 steps, right-deep, 8 levels", call_csg);
    report_stack(&c, "rh_csg_check", "the right-deep program, 4 oriented boxes", call_csg_check);
    stack_step_count = left_deep();
    report_stack(&c, "rh_csg_intersect", "the same leaves, a left-deep chain, 8 levels", call_csg);
    stack_step_count = balanced_tree();
    c.answered &= stack_step_count == 2 * RH_MAX_CSG_LEAVES - 1;
    report_stack(&c, "rh_csg_intersect", "the same leaves, a balanced tree, 4 levels", call_csg);
    /* rh_intersect over the same 8 records. */
    report_stack(&c, "rh_intersect", "the 8 mixed records", call_intersect);

    /* All 8 leaves oriented boxes: right-deep and left-deep. */
    capacity_leaves(1);
    stack_step_count = right_deep();
    report_stack(&c, "rh_csg_intersect", "8 oriented boxes, 15 steps, right-deep, 8 levels",
                 call_csg);
    report_stack(&c, "rh_csg_check", "the right-deep program, 8 oriented boxes", call_csg_check);
    stack_step_count = left_deep();
    report_stack(&c, "rh_csg_intersect", "8 oriented boxes, a left-deep chain, 8 levels",
                 call_csg);

    /* The small program. */
    stack_shapes = small_shapes;
    stack_shape_count = 2;
    stack_steps = small_steps;
    stack_step_count = 3;
    report_stack(&c, "rh_csg_intersect", "a box minus a ball, 2 leaves, 3 steps", call_csg);

    /* The polyhedra. */
    c.answered &= rh_polyhedron_build(planes, 6, &crate) == RH_OK;
    c.answered &= rh_polyhedron_build(prism_planes, RH_MAX_POLYHEDRON_PLANES, &prism) == RH_OK;
    stack_polyhedron = &crate;
    stack_ray.origin.x = 0.0f;
    stack_ray.origin.y = 0.0f;
    stack_ray.origin.z = 0.0f;
    stack_ray.direction.x = 0.0f;
    stack_ray.direction.z = 1.0f;
    report_stack(&c, "rh_polyhedron_intersect", "6 planes", call_polyhedron);
    stack_polyhedron = &prism;
    report_stack(&c, "rh_polyhedron_intersect", "32 planes", call_polyhedron);

    t->passed += c.measured;
    t->failed += !c.measured;
    if (!c.measured) {
        printf("FAIL main.c: a stack measurement failed\n");
    }
    t->passed += c.answered;
    t->failed += !c.answered;
    if (!c.answered) {
        printf("FAIL main.c: a measured call did not answer RH_OK\n");
    }
}

int main(void)
{
    rh_tally tally = {0, 0};
    printf("rayhit-ffi C firmware on Cortex-M4F (mps2-an386), families 0x%x\n",
           (unsigned)RH_TEST_FAMILIES);
    rh_check_statuses(&tally);
    printf("statuses: %lu checks\n", tally.passed + tally.failed);
    rh_check_vectors(&tally);
    rh_check_pointer_vectors(&tally);
    measure_stack(&tally);
    printf("firmware: %lu passed, %lu failed\n", tally.passed, tally.failed);
    return tally.failed == 0 ? 0 : 1;
}
