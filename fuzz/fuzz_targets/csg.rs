//! Fuzz target `csg`: CSG programs from bytes, malformed ones included:
//! construction's verdicts, the span lists' capacity, the agreement of the
//! single-hit and the span evaluators, and agreement with the f64
//! reference (point classification, `rayhit_reference::csg`).
//!
//! # Input
//!
//! Bytes past the end read as zero. In order:
//!
//! 1. the scale s = 2^k, k in [−20, 40] (1 byte);
//! 2. the pool: a count 1..=8 (1 byte); a layout byte (one time in four,
//!    a row: the leaves' centres 1.2·s apart along a random direction,
//!    from s·[−1, 1]³, 12 + 12 bytes); then per leaf a kind byte and its
//!    parameters at scale s, of size r = s·[0.05, 0.5], around a centre c
//!    in s·[−1, 1]³ (or at its place in the row, jittered by 0.05·s): a
//!    sphere, an axis-aligned box, a half-space (a plane through c, its
//!    normal random or, one time in two, made of zeros and powers of
//!    two), a slab, a convex polyhedron of 4–8 planes (tetrahedron or cube
//!    directions, jittered, plus random ones), an oriented box
//!    (`Instance::oriented_box`, a quaternion normalised in f64, half
//!    extents in a ratio ≤ 4.3). A leaf its constructor refuses is left
//!    out of the pool (an empty pool ends the case);
//! 3. the program: a mode byte. Raw ([`is_raw_mode`]): a count byte (255
//!    the empty program, else 1..=28 steps) and one byte per step, `b % 7`
//!    in 0..=3 a leaf (pool index `(b >> 3) % len`), 4, 5, 6 union,
//!    intersection, difference: most such programs are malformed.
//!    Otherwise a random well-formed tree of 1..=12 leaves (the split, the
//!    operator, union one time in two, and the leaves from the bytes), up
//!    to 23 steps;
//! 4. the ray: a mode byte; raw ([`is_raw_mode`]) origin and direction f32
//!    bits; for a row, one time in two, down the row (from two steps
//!    before its start, jittered by 0.02·s); else an origin at a leaf's
//!    anchor + 4s·[−1, 1]³ or + s/4·[−1, 1]³, behind one anchor as seen
//!    from another (a ray through both), or up to 2^10·s away, and a
//!    direction aimed at a leaf's anchor (jittered by 0.1·s), axis-aligned
//!    powers of two, random, or aimed with one component zeroed;
//! 5. the t range ([`Bytes::range`]);
//! 6. the nesting: a byte, nothing one time in four, else the operator
//!    and (1 byte) a pool leaf: the program is also the left operand of a
//!    three-step program (a `Csg` as a `Solid`).
//!
//! # Invariants
//!
//! - **Construction.** The postfix stack, simulated here independently of
//!   the core, predicts the exact [`CsgError`] (in the documented order:
//!   Empty, TooManySteps, MissingOperand at the first operator lacking an
//!   operand, Unfinished, TooDeep with the depth = the most span lists held
//!   at once, the stack plus a merge's output) of `Csg::new` for
//!   `P, D` = (16, 4) and (24, 16), and of `Expr::build` for well-formed
//!   programs (TooManySteps past `P`); on success `len` and `depth` match.
//! - **Evaluators.** For the valid program (`P, D, N` = 24, 16, 32, which
//!   cannot be full: a subtree has at most as many spans as leaves), on
//!   the decoded range and on (0, +∞): `closest_hit` (single hit),
//!   `closest_hit_spans` and `closest_hit_brute` agree bit for bit (t,
//!   normal, error, entering); a hit is in range with finite t and error
//!   and a unit normal; `Solid::spans` is sorted, entering at its entries
//!   and leaving at its exits, and regularised (no zero-length or
//!   touching spans) unless the root is a leaf or the core may have moved
//!   the ray's origin (a ray from afar: then local ends rounded to world t
//!   may coincide), every span meets the range (the `Solid` contract),
//!   and its first end in range is the hit; `inside_after` equals the
//!   span list's membership at the midpoints between its ends
//!   (and the range's) at least 16 f32 steps apart.
//! - **Capacity.** With the same program at `N` = 2 and 3: pruned
//!   (`closest_hit_spans`) `Err(Full)` implies some subtree (every
//!   subtree evaluated as its own program, `N` = 32, on the range widened
//!   by 2⁻²⁰ of its magnitudes, since the program evaluates on its local
//!   range widened by γ₂) has more than `N` spans, and no subtree with
//!   more than `N` implies `Ok`: both only when no program, the whole or
//!   a subtree's, may move its frame (a moved root drops spans that miss
//!   the world range, which its lists inside the whole program keep).
//!   Not "exactly when": a subtree the pruning skips may hold more than
//!   `N` without `Full`. `Ok` equals the `N` = 32 hit. Brute force: `Ok`
//!   equals the `N` = 32 brute hit, and `Ok` at 2 implies `Ok` at 3 (the
//!   brute lists of subtrees the pruned walk skips are not observable,
//!   so brute `Full` is not predicted).
//! - **Reference.** Over (0, +∞), on a valid ray, when the ray is
//!   well-conditioned by a cheap filter over the used leaves' crossings
//!   (of the reference line, [`Scene::leaf_crossings`]): with
//!   U(t) = |t| + max|origin| + s (the magnitudes rayhit's leaves
//!   round), no crossing within 10⁻⁴·U of t = 0, no two within 10⁻⁴·U
//!   of each other, none grazing (|n·d| < 0.05), no sphere
//!   missed or touched by less than 10⁻⁴·U, no plane of a plane leaf or a
//!   box within 10⁻⁴·U of the ray's origin, crossing points or the
//!   reference hit while nearly parallel to it (|n·d| < 0.05), and no two
//!   planes of one leaf crossed within 10⁻⁴·U of each other on the leaf
//!   (an edge, or a nearly empty sliver). Then the single hit and
//!   `Scene::closest` agree on hit/miss, entering, and t within
//!   2⁻¹⁶·U(t) (see [`T_TOLERANCE`]); `inside_after` agrees with
//!   `Scene::inside` at the midpoints between the crossings (t > 0).
//! - **Nesting.** The three-step program with the program as a leaf: its
//!   three evaluators agree bit for bit, its hit is in range, and it agrees
//!   with the reference of the inlined program as above.

#![no_main]

use libfuzzer_sys::fuzz_target;
use rayhit::glam::{Quat, Vec3};
use rayhit::math::Libm;
use rayhit::{
    normal_tolerance, Aabb, Bounds, ConvexPolyhedron, Csg, CsgError, Expr, Full, Hit, Instance,
    Interval, OrientedBox, Plane, Ray, Slab, Solid, Spans, Sphere, Step, Surface,
};
use rayhit_fuzz::{aim, is_positive, is_raw_mode, make_ray, max_abs, position, position3, Bytes};
use rayhit_reference::csg::{Leaf, LeafCrossing, Scene, Step as RefStep};
use rayhit_reference::ray::RefRay;
use rayhit_reference::ulp::f32_spacing;

/// The evaluated program's capacities: room for the longest decoded
/// well-formed program (23 steps) and its deepest stack (13 lists), and
/// span lists that cannot overflow (at most one span per leaf step).
type Big<'a> = Csg<'a, 24, 16, 32>;
/// Small capacities, so that `TooManySteps` and `TooDeep` happen.
type Small<'a> = Csg<'a, 16, 4, 8>;
/// Span lists small enough to overflow.
type Tight2<'a> = Csg<'a, 24, 16, 2>;
type Tight3<'a> = Csg<'a, 24, 16, 3>;

/// The filter's relative separation: crossings closer than this times
/// U(t) make the classification (and rayhit's leaf t's) ambiguous.
const SEPARATION: f64 = 1e-4;
/// The cosine below which a crossing (or a nearly parallel plane) grazes.
const GRAZING: f64 = 0.05;
/// The allowed |t − t_ref|, relative to U(t) = |t| + max|origin| + s.
///
/// A CSG never computes a t of its own: every hit is one of its leaves'
/// crossings, so a wrong choice (the CSG logic's failure) is off by at
/// least the filter's 10⁻⁴·U, while the leaves' own accuracy (64 ULPs of
/// t, checked by the per-shape targets) and the reference's rounding of
/// the oriented box's and the planes' coefficients to f32 (about u·U/cos,
/// cos ≥ 0.05: under 20u·U) stay far below 2⁻¹⁶·U ≈ 1.5·10⁻⁵·U.
const T_TOLERANCE: f64 = 1.0 / 65536.0;

/// One decoded step, by pool index: the reference's step and ours.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Op {
    Leaf(usize),
    Union,
    Intersection,
    Difference,
}

/// A constructed leaf.
enum Made {
    Sphere(Sphere),
    Box(Aabb),
    Plane(Plane),
    Slab(Slab),
    Poly(ConvexPolyhedron<8>),
    OBox(OrientedBox),
}

impl Made {
    fn solid(&self) -> &dyn Solid {
        match self {
            Made::Sphere(s) => s,
            Made::Box(s) => s,
            Made::Plane(s) => s,
            Made::Slab(s) => s,
            Made::Poly(s) => s,
            Made::OBox(s) => s,
        }
    }
}

#[derive(Debug)]
struct Case {
    /// The scale s: the leaves' coordinates and sizes are about s.
    scale: f64,
    leaves: Vec<Leaf>,
    /// Per leaf, a point inside it (or on it), to aim at.
    #[allow(dead_code)]
    anchors: Vec<[f64; 3]>,
    program: Vec<Op>,
    origin: [f32; 3],
    direction: [f32; 3],
    range: Interval,
    /// The program nested as the left operand of `op` with a pool leaf.
    nest: Option<(usize, Op)>,
}

fn add(a: [f64; 3], k: f64, b: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| a[i] + k * b[i])
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

/// A plane normal: random, or (one time in two) zeros and powers of two.
fn normal(b: &mut Bytes) -> [f32; 3] {
    if b.flag() {
        b.signed3().map(|x| x as f32)
    } else {
        b.pow2_vector()
    }
}

/// One leaf, its reference and its anchor; `None` if refused.
fn leaf(b: &mut Bytes, s: f64, at: Option<[f64; 3]>) -> Option<(Made, Leaf, [f64; 3])> {
    let kind = b.choice(6);
    let c = b.signed3().map(|x| x * s);
    let c = position3(at.map_or(c, |a| add(a, 0.05, c)));
    let cf = c.map(f64::from);
    let r = s * (0.05 + 0.45 * b.unit());
    match kind {
        0 => {
            let radius = r as f32;
            let made = Sphere::new(Vec3::from(c), radius).ok()?;
            Some((Made::Sphere(made), Leaf::Sphere { centre: c, radius }, cf))
        }
        1 => {
            let lo = position3([0, 1, 2].map(|i| cf[i] - r * (0.2 + b.unit())));
            let hi = position3([0, 1, 2].map(|i| cf[i] + r * (0.2 + b.unit())));
            let made = Aabb::new(Vec3::from(lo), Vec3::from(hi)).ok()?;
            Some((Made::Box(made), Leaf::Box { min: lo, max: hi }, cf))
        }
        2 => {
            let n = normal(b);
            let d = position(-dot(n.map(f64::from), cf));
            let made = Plane::new(n[0], n[1], n[2], d).ok()?;
            Some((
                Made::Plane(made),
                Leaf::Planes(vec![[n[0], n[1], n[2], d]]),
                cf,
            ))
        }
        3 => {
            let n = normal(b);
            let nf = n.map(f64::from);
            let mid = dot(nf, cf);
            let half = r * norm(nf) * (0.1 + b.unit());
            let (lo, hi) = (position(mid - half), position(mid + half));
            let made = Slab::new(Vec3::from(n), lo, hi).ok()?;
            Some((
                Made::Slab(made),
                Leaf::Planes(vec![[n[0], n[1], n[2], -hi], [-n[0], -n[1], -n[2], lo]]),
                cf,
            ))
        }
        4 => {
            let count = 4 + usize::from(b.choice(5));
            const TETRA: [[f64; 3]; 4] = [
                [1.0, 1.0, 1.0],
                [1.0, -1.0, -1.0],
                [-1.0, 1.0, -1.0],
                [-1.0, -1.0, 1.0],
            ];
            const CUBE: [[f64; 3]; 6] = [
                [1.0, 0.0, 0.0],
                [-1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [0.0, -1.0, 0.0],
                [0.0, 0.0, 1.0],
                [0.0, 0.0, -1.0],
            ];
            let jitter = 0.3 * b.unit();
            let planes: Vec<[f32; 4]> = (0..count)
                .map(|k| {
                    let base = if count < 6 {
                        TETRA.get(k).copied()
                    } else {
                        CUBE.get(k).copied()
                    };
                    let n = match base {
                        Some(v) => add(v, jitter, b.signed3()),
                        None => b.signed3(),
                    };
                    let n = n.map(|x| x as f32);
                    let nf = n.map(f64::from);
                    let d = position(-dot(nf, cf) - r * (0.5 + b.unit()) * norm(nf));
                    [n[0], n[1], n[2], d]
                })
                .collect();
            let made = ConvexPolyhedron::<8>::from_planes(&planes).ok()?;
            Some((Made::Poly(made), Leaf::Planes(planes), cf))
        }
        _ => {
            let q = b.signed3();
            let w = b.signed();
            let l = (dot(q, q) + w * w).sqrt();
            let q = if l > 1e-3 {
                [q[0] / l, q[1] / l, q[2] / l, w / l]
            } else {
                [0.0, 0.0, 0.0, 1.0]
            };
            let rotation = Quat::from_xyzw(q[0] as f32, q[1] as f32, q[2] as f32, q[3] as f32);
            let h = [0, 1, 2].map(|_| (r * (0.3 + b.unit())) as f32);
            let made = Instance::oriented_box(Vec3::from(c), Vec3::from(h), rotation).ok()?;
            let planes = oriented_box_planes(&made)?;
            Some((Made::OBox(made), Leaf::Planes(planes), cf))
        }
    }
}

/// The six faces of the parallelepiped c + M·[−1, 1]³ of the instance's
/// own (f32) M and c, as unit planes rounded once to f32: row j of M⁻¹
/// (in f64) w, |w·(x − c)| ≤ 1.
fn oriented_box_planes(b: &OrientedBox) -> Option<Vec<[f32; 4]>> {
    let m = b.linear();
    let a: [[f64; 3]; 3] = [0, 1, 2].map(|i| m.row(i).to_array().map(f64::from));
    let c = b.translation().to_array().map(f64::from);
    let cof =
        |r0: usize, r1: usize, c0: usize, c1: usize| a[r0][c0] * a[r1][c1] - a[r0][c1] * a[r1][c0];
    let det = a[0][0] * cof(1, 2, 1, 2) - a[0][1] * cof(1, 2, 0, 2) + a[0][2] * cof(1, 2, 0, 1);
    if !(det.abs() > 0.0 && det.is_finite()) {
        return None;
    }
    // The inverse's rows: the adjugate's rows over det.
    let inv = [
        [cof(1, 2, 1, 2), -cof(0, 2, 1, 2), cof(0, 1, 1, 2)],
        [-cof(1, 2, 0, 2), cof(0, 2, 0, 2), -cof(0, 1, 0, 2)],
        [cof(1, 2, 0, 1), -cof(0, 2, 0, 1), cof(0, 1, 0, 1)],
    ]
    .map(|row| row.map(|x| x / det));
    let mut out = Vec::with_capacity(6);
    for w in inv {
        let l = norm(w);
        for sign in [1.0, -1.0] {
            let n = w.map(|x| sign * x / l);
            let d = -dot(n, c) - 1.0 / l;
            out.push([n[0] as f32, n[1] as f32, n[2] as f32, d as f32]);
        }
    }
    Some(out)
}

/// A random well-formed tree of `leaves` leaves, in postfix order.
fn tree(b: &mut Bytes, leaves: usize, pool: usize, out: &mut Vec<Op>) {
    if leaves <= 1 {
        out.push(Op::Leaf(usize::from(b.byte()) % pool));
        return;
    }
    let left = 1 + usize::from(b.byte()) % (leaves - 1);
    tree(b, left, pool, out);
    tree(b, leaves - left, pool, out);
    out.push(match b.choice(4) {
        0 | 1 => Op::Union,
        2 => Op::Intersection,
        _ => Op::Difference,
    });
}

fn decode(data: &[u8]) -> Option<(Case, Vec<Made>)> {
    let mut b = Bytes::new(data);
    let s = b.scale();
    let count = 1 + usize::from(b.choice(8));
    // One time in four, the leaves in a row, 1.2·s apart, for programs
    // with many spans along a ray down the row.
    let row = (b.choice(4) == 0).then(|| {
        let base = b.signed3().map(|x| x * s);
        let d = b.signed3();
        let l = norm(d).max(1e-3);
        (base, d.map(|x| 1.2 * s * x / l))
    });
    let mut made = Vec::new();
    let mut leaves = Vec::new();
    let mut anchors = Vec::new();
    for k in 0..count {
        let at = row.map(|(base, step)| add(base, k as f64, step));
        if let Some((m, l, a)) = leaf(&mut b, s, at) {
            made.push(m);
            leaves.push(l);
            anchors.push(a);
        }
    }
    if made.is_empty() {
        return None;
    }
    let pool = made.len();
    let mut program = Vec::new();
    if is_raw_mode(b.byte()) {
        // 255 is the empty program; bytes past the end give one step.
        let x = b.byte();
        let steps = if x == 255 { 0 } else { 1 + usize::from(x % 28) };
        for _ in 0..steps {
            let x = b.byte();
            program.push(match x % 7 {
                0..=3 => Op::Leaf(usize::from(x >> 3) % pool),
                4 => Op::Union,
                5 => Op::Intersection,
                _ => Op::Difference,
            });
        }
    } else {
        let n = 1 + usize::from(b.choice(12));
        tree(&mut b, n, pool, &mut program);
    }
    let mode = b.byte();
    let (origin, direction) = if is_raw_mode(mode) {
        (b.raw3(), b.raw3())
    } else if let (Some((base, step)), true) = (row, mode & 2 == 2) {
        // Down the row.
        let origin = position3(add(add(base, -2.0, step), 0.02 * s, b.signed3()));
        let direction = add(step, 0.02 * s, b.signed3()).map(|x| x as f32);
        (origin, direction)
    } else {
        let at = anchors[usize::from(b.byte()) % pool];
        let target = anchors[usize::from(b.byte()) % pool];
        let origin = match b.choice(5) {
            0 | 1 => add(at, 4.0 * s, b.signed3()),
            2 => add(at, 0.25 * s, b.signed3()),
            // Behind `at` as seen from `target`: through both.
            3 => {
                let back = [0, 1, 2].map(|i| at[i] - target[i]);
                add(add(at, 2.0 + 4.0 * b.unit(), back), 0.01 * s, b.signed3())
            }
            _ => {
                let far = rayhit_fuzz::pow2(i32::from(b.choice(11)));
                add(at, far * s, b.signed3())
            }
        };
        let origin = position3(origin);
        let target = position3(add(target, 0.1 * s, b.signed3()));
        let direction = match b.choice(8) {
            0..=4 => aim(origin, target),
            5 => b.pow2_vector(),
            6 => b.signed3().map(|x| x as f32),
            _ => {
                let mut d = aim(origin, target);
                d[usize::from(b.choice(3))] = 0.0;
                d
            }
        };
        (origin, direction)
    };
    let range = b.range(s);
    let nest = match b.choice(4) {
        0 => None,
        k => Some((
            usize::from(b.byte()) % pool,
            [Op::Union, Op::Intersection, Op::Difference][usize::from(k - 1)],
        )),
    };
    Some((
        Case {
            scale: s,
            leaves,
            anchors,
            program,
            origin,
            direction,
            range,
            nest,
        },
        made,
    ))
}

/// The postfix stack, simulated: the first step of every subtree and the
/// most span lists held at once (the stack, and during a merge the output
/// too), or the error `Csg::new` must give for capacities `p`, `d`.
fn predict(ops: &[Op], p: usize, d: usize) -> Result<(Vec<usize>, usize), CsgError> {
    if ops.is_empty() {
        return Err(CsgError::Empty);
    }
    if ops.len() > p {
        return Err(CsgError::TooManySteps { capacity: p });
    }
    // The first step of each subtree on the stack.
    let mut stack: Vec<usize> = Vec::new();
    let mut first = Vec::with_capacity(ops.len());
    let mut depth = 0;
    for (i, op) in ops.iter().enumerate() {
        if let Op::Leaf(_) = op {
            stack.push(i);
            first.push(i);
        } else {
            if stack.len() < 2 {
                return Err(CsgError::MissingOperand { step: i });
            }
            // Both operands and the merge's output.
            depth = depth.max(stack.len() + 1);
            stack.pop();
            let a = stack[stack.len() - 1];
            first.push(a);
        }
        depth = depth.max(stack.len());
    }
    if stack.len() != 1 {
        return Err(CsgError::Unfinished {
            results: stack.len(),
        });
    }
    if depth > d {
        return Err(CsgError::TooDeep { depth, capacity: d });
    }
    Ok((first, depth))
}

/// Whether the program is well-formed apart from the capacities.
fn well_formed(ops: &[Op]) -> bool {
    let mut n = 0usize;
    for op in ops {
        match op {
            Op::Leaf(_) => n += 1,
            _ if n < 2 => return false,
            _ => n -= 1,
        }
    }
    n == 1
}

fn steps<'a>(ops: &[Op], made: &'a [Made]) -> Vec<Step<'a>> {
    ops.iter()
        .map(|op| match op {
            Op::Leaf(i) => Step::Leaf(made[*i].solid()),
            Op::Union => Step::Union,
            Op::Intersection => Step::Intersection,
            Op::Difference => Step::Difference,
        })
        .collect()
}

/// `Csg::new` and, for a well-formed program, `Expr::build` against the
/// prediction.
fn check_build<'a, const P: usize, const D: usize, const N: usize>(
    case: &Case,
    ops: &[Op],
    steps: &[Step<'a>],
) -> Option<Csg<'a, P, D, N>> {
    let predicted = predict(ops, P, D);
    let got = Csg::<'a, P, D, N>::new(steps);
    match (&predicted, &got) {
        (Err(e), Err(g)) => assert_eq!(e, g, "Csg::<{P}, {D}>::new's error on {case:?}"),
        (Ok((_, depth)), Ok(csg)) => {
            assert_eq!(csg.len(), ops.len(), "len on {case:?}");
            assert_eq!(csg.depth(), *depth, "depth on {case:?}");
            assert_eq!(csg.steps().len(), ops.len());
        }
        _ => panic!(
            "Csg::<{P}, {D}>::new gave {:?}, predicted {:?}, on {case:?}",
            got.as_ref().err(),
            predicted.as_ref().err()
        ),
    }
    if well_formed(ops) {
        let mut stack: Vec<Expr<'a, P>> = Vec::new();
        for step in steps {
            if let Step::Leaf(s) = step {
                stack.push(Expr::leaf(*s));
                continue;
            }
            let (Some(b), Some(a)) = (stack.pop(), stack.pop()) else {
                unreachable!("well-formed")
            };
            stack.push(match step {
                Step::Union => a.union(b),
                Step::Intersection => a.intersection(b),
                _ => a.difference(b),
            });
        }
        let built = stack[0].build::<D, N>();
        assert_eq!(
            built.as_ref().err(),
            predicted.as_ref().err(),
            "Expr::<{P}>::build::<{D}> on {case:?}"
        );
        if let Ok(csg) = &built {
            assert_eq!(csg.len(), ops.len(), "Expr's len on {case:?}");
        }
    }
    got.ok()
}

fn same(a: Option<Hit>, b: Option<Hit>) -> bool {
    let bits = |h: Hit| {
        (
            h.t.to_bits(),
            h.normal.to_array().map(f32::to_bits),
            h.error.to_bits(),
            h.entering,
        )
    };
    a.map(bits) == b.map(bits)
}

#[allow(clippy::too_many_arguments)]
fn check_queries(
    case: &Case,
    csg: &Big,
    tight2: &Tight2,
    tight3: &Tight3,
    subs: &[Big],
    ray: &Ray,
    range: Interval,
) {
    let tolerance = normal_tolerance::<Libm>();
    let single = csg.closest_hit(ray, range);
    let spans = csg
        .closest_hit_spans(ray, range)
        .unwrap_or_else(|_| panic!("N = 32 full on {case:?} / {range:?}"));
    let brute = csg
        .closest_hit_brute(ray, range)
        .unwrap_or_else(|_| panic!("brute N = 32 full on {case:?} / {range:?}"));
    assert!(
        same(single, spans) && same(single, brute),
        "evaluators disagree: single {single:?}, spans {spans:?}, brute {brute:?}, on \
         {case:?} / {range:?}"
    );
    if let Some(h) = single {
        assert!(
            range.min < h.t && h.t < range.max && h.t.is_finite(),
            "hit t out of range: {h:?} on {case:?} / {range:?}"
        );
        assert!(
            h.error.is_finite() && h.error >= 0.0,
            "error bound: {h:?} on {case:?} / {range:?}"
        );
        let defect = rayhit_fuzz::unit_defect(h.normal);
        assert!(
            h.normal.is_finite() && defect <= f64::from(tolerance),
            "normal not unit ({defect:e}): {h:?} on {case:?} / {range:?}"
        );
    }

    // The whole span list. A program evaluated in a moved frame (a ray
    // from afar, see the core's `Frame`) rounds its local span ends to
    // world t, which may make a short span or a short gap zero: strict
    // inequalities only where the frame cannot have moved.
    let t0 = frame_t0(csg.bounds(), ray);
    let strict = t0.is_none() && !matches!(case.program.last(), Some(Op::Leaf(_)));
    let mut list = Spans::<32>::new();
    csg.spans(ray, range, &mut list)
        .unwrap_or_else(|_| panic!("Solid::spans full on {case:?} / {range:?}"));
    for (k, sp) in list.iter().enumerate() {
        let ok = if strict {
            sp.enter.t < sp.exit.t
        } else {
            sp.enter.t <= sp.exit.t
        };
        assert!(
            ok && sp.enter.entering && !sp.exit.entering,
            "span {k} {sp:?} malformed in {list:?} on {case:?} / {range:?}"
        );
        // `Solid::spans`' contract: spans that meet the range (a nested
        // program's single-hit walk reads any span as "inside").
        assert!(
            range.is_empty() || range.overlaps(sp.enter.t, sp.exit.t),
            "span {k} {sp:?} does not meet the range, in {list:?} on {case:?} / {range:?}"
        );
        if let Some(next) = list.get(k + 1) {
            let ok = if strict {
                sp.exit.t < next.enter.t
            } else {
                sp.exit.t <= next.enter.t
            };
            assert!(
                ok,
                "spans {k}, {} unsorted or touching in {list:?} on {case:?} / {range:?}",
                k + 1
            );
        }
    }
    let first = if range.is_empty() {
        None
    } else {
        list.first_hit(range)
    };
    assert!(
        same(first, spans),
        "Solid::spans' first hit {first:?} vs closest_hit_spans {spans:?} on {case:?} / \
         {range:?}"
    );

    // inside_after against the span list, between its ends (and the
    // range's), at least 8 f32 steps of t (and of the frame's t0) from
    // either.
    if !range.is_empty() {
        let mut ends: Vec<f32> = vec![range.min, range.max];
        for sp in list.iter() {
            ends.extend([sp.enter.t, sp.exit.t]);
        }
        ends.retain(|t| t.is_finite() && range.min <= *t && *t <= range.max);
        ends.sort_by(f32::total_cmp);
        ends.dedup();
        if let Some(&last) = ends.last() {
            let beyond = 2.0 * last.abs() + 1.0;
            if range.contains(beyond) {
                ends.push(beyond);
            }
        }
        let far = t0.unwrap_or(0.0).abs();
        for w in ends.windows(2).take(12) {
            let (a, b) = (f64::from(w[0]), f64::from(w[1]));
            let mid = ((a + b) / 2.0) as f32;
            if b - a <= 16.0 * f32_spacing(a.abs().max(b.abs()).max(far)) || !range.contains(mid) {
                continue;
            }
            let inside = csg.inside_after(ray, mid);
            let listed = list.contains(mid);
            assert_eq!(
                inside, listed,
                "inside_after({mid:e}) = {inside} but the spans {list:?} say {listed}, on \
                 {case:?} / {range:?}"
            );
        }
    }

    // Capacity. Each subtree's spans, as its own program, over the range
    // widened by 2⁻²⁰ of its magnitudes: at least the spans its list holds
    // inside the whole program (which evaluates in its own frame, on a
    // range widened by γ₂).
    let pad = |t: f32| (f64::from(t).abs() + t0.unwrap_or(0.0).abs()) * (1.0 / 1_048_576.0);
    let wide = if range.is_empty() {
        range
    } else {
        Interval::new(
            (f64::from(range.min) - pad(range.min)) as f32,
            (f64::from(range.max) + pad(range.max)) as f32,
        )
    };
    let mut most = 0;
    let same_frame = t0.is_none() && subs.iter().all(|sub| frame_t0(sub.bounds(), ray).is_none());
    for sub in subs {
        let mut l = Spans::<32>::new();
        sub.spans(ray, wide, &mut l)
            .unwrap_or_else(|_| panic!("subtree full at 32 on {case:?} / {range:?}"));
        most = most.max(l.len());
    }
    let check_tight =
        |n: usize, pruned: Result<Option<Hit>, Full>, brute_n: Result<Option<Hit>, Full>| {
            if let Ok(h) = pruned {
                assert!(
                    same(h, spans),
                    "N = {n}: {h:?} vs N = 32: {spans:?} on {case:?} / {range:?}"
                );
            }
            // The counts are comparable only if no program moves its
            // frame (a moved root drops the spans that miss the world
            // range, which its lists inside the whole program keep).
            if same_frame && pruned.is_err() {
                assert!(
                    most > n,
                    "N = {n} full but no subtree has more than {n} spans (most {most}) on \
                     {case:?} / {range:?}"
                );
            }
            if same_frame && most <= n {
                assert!(
                    pruned.is_ok(),
                    "N = {n}: Full with at most {most} spans per subtree on {case:?} / {range:?}"
                );
            }
            if let Ok(h) = brute_n {
                assert!(
                    same(h, brute),
                    "brute N = {n}: {h:?} vs N = 32: {brute:?} on {case:?} / {range:?}"
                );
            }
        };
    let b2 = tight2.closest_hit_brute(ray, range);
    let b3 = tight3.closest_hit_brute(ray, range);
    check_tight(2, tight2.closest_hit_spans(ray, range), b2);
    check_tight(3, tight3.closest_hit_spans(ray, range), b3);
    assert!(
        b2.is_err() || b3.is_ok(),
        "brute fits in N = 2 but not 3 on {case:?} / {range:?}"
    );
}

/// The world t of the point nearest the centre of the program's bounds,
/// if the core may evaluate in a moved frame (its origin farther than
/// about four sizes of the bounds from their centre); `None` otherwise.
fn frame_t0(b: Bounds, ray: &Ray) -> Option<f64> {
    let (lo, hi) = (
        b.min.to_array().map(f64::from),
        b.max.to_array().map(f64::from),
    );
    let size = (0..3).map(|i| hi[i] - lo[i]).fold(0.0, f64::max);
    let o = ray.origin().to_array().map(f64::from);
    let v = ray.direction().to_array().map(f64::from);
    let c = [0, 1, 2].map(|i| 0.5 * (lo[i] + hi[i]) - o[i]);
    let t0 = dot(c, v);
    (size.is_finite() && t0.is_finite() && t0.abs() > 3.9 * size).then_some(t0)
}

/// The cheap conditioning filter of the module documentation.
fn well_conditioned(case: &Case, program: &[Op], crossings: &[LeafCrossing], t_end: f64) -> bool {
    let Some(ray) = RefRay::from_f32(case.origin, case.direction) else {
        return false;
    };
    let o = f64::from(max_abs(case.origin)) + case.scale;
    let u = |t: f64| t.abs() + o;
    let mut ts: Vec<f64> = vec![0.0];
    for c in crossings {
        if !c.t.is_finite() || dot(c.normal, ray.dir).abs() < GRAZING {
            return false;
        }
        ts.push(c.t);
    }
    ts.sort_by(f64::total_cmp);
    if ts
        .windows(2)
        .any(|w| w[1] - w[0] <= SEPARATION * u(w[0]).max(u(w[1])))
    {
        return false;
    }
    // The points the answer depends on: the origin, the crossings ahead.
    let mut points: Vec<f64> = vec![0.0];
    points.extend(
        crossings
            .iter()
            .map(|c| c.t)
            .filter(|&t| t > 0.0 && t <= t_end),
    );
    if t_end.is_finite() {
        points.push(t_end);
    }
    let used: Vec<usize> = program
        .iter()
        .filter_map(|op| match op {
            Op::Leaf(i) => Some(*i),
            _ => None,
        })
        .collect();
    for &i in &used {
        match &case.leaves[i] {
            Leaf::Sphere { centre, radius } => {
                let c = centre.map(f64::from);
                let oc = [0, 1, 2].map(|k| c[k] - ray.origin[k]);
                let t = dot(oc, ray.dir);
                let p = add(ray.origin, t, ray.dir);
                let dist = norm([0, 1, 2].map(|k| p[k] - c[k]));
                if (dist - f64::from(*radius)).abs() <= SEPARATION * u(t) {
                    return false;
                }
            }
            Leaf::Box { min, max } => {
                let mut planes = Vec::new();
                for k in 0..3 {
                    let mut lo = [0.0f32; 4];
                    lo[k] = -1.0;
                    lo[3] = min[k];
                    let mut hi = [0.0f32; 4];
                    hi[k] = 1.0;
                    hi[3] = -max[k];
                    planes.extend([lo, hi]);
                }
                if !planes_clear(&planes, &ray, &points, u) {
                    return false;
                }
            }
            Leaf::Planes(planes) => {
                if !planes_clear(planes, &ray, &points, u) {
                    return false;
                }
            }
        }
    }
    true
}

/// A plane leaf's part of the filter: no plane nearly parallel to the
/// ray within 10⁻⁴·U of the points the answer depends on, and no two
/// planes crossed within 10⁻⁴·U of each other where the crossings are on
/// (or within 10⁻³·U of) the leaf: an edge, or a sliver that is nearly
/// empty (whose crossings the reference's interval does not show).
fn planes_clear(planes: &[[f32; 4]], ray: &RefRay, points: &[f64], u: impl Fn(f64) -> f64) -> bool {
    let unit: Vec<([f64; 3], f64)> = planes
        .iter()
        .map(|pl| {
            let n = [pl[0], pl[1], pl[2]].map(f64::from);
            let l = norm(n);
            (n.map(|x| x / l), f64::from(pl[3]) / l)
        })
        .collect();
    let mut ts = Vec::new();
    for &(n, d) in &unit {
        let cos = dot(n, ray.dir);
        if cos.abs() < GRAZING {
            for &t in points {
                if (dot(n, ray.at(t)) + d).abs() <= SEPARATION * u(t) {
                    return false;
                }
            }
            continue;
        }
        let t = -(dot(n, ray.origin) + d) / cos;
        let p = ray.at(t);
        if unit
            .iter()
            .all(|&(m, e)| dot(m, p) + e <= 10.0 * SEPARATION * u(t))
        {
            ts.push(t);
        }
    }
    ts.sort_by(f64::total_cmp);
    !ts.windows(2)
        .any(|w| w[1] - w[0] <= SEPARATION * u(w[0]).max(u(w[1])))
}

/// Agreement with the reference of `program` (its closest hit over
/// (0, +∞) and `inside_after`), on a well-conditioned ray.
fn check_reference(
    case: &Case,
    program: &[Op],
    closest: impl Fn() -> Option<Hit>,
    inside_after: impl Fn(f32) -> bool,
    ray: &Ray,
) {
    let scene = Scene {
        name: "fuzz",
        leaves: case.leaves.clone(),
        steps: program
            .iter()
            .map(|op| match op {
                Op::Leaf(i) => RefStep::Leaf(*i),
                Op::Union => RefStep::Union,
                Op::Intersection => RefStep::Intersection,
                Op::Difference => RefStep::Difference,
            })
            .collect(),
    };
    let used: Vec<bool> = (0..case.leaves.len())
        .map(|i| program.contains(&Op::Leaf(i)))
        .collect();
    let crossings: Vec<LeafCrossing> = scene
        .leaf_crossings(case.origin, case.direction)
        .into_iter()
        .filter(|c| used[c.leaf])
        .collect();
    let reference = scene.closest(case.origin, case.direction, 0.0, f64::INFINITY);
    let t_end = reference.map_or(f64::INFINITY, |r| r.t);
    if !well_conditioned(case, program, &crossings, t_end) {
        return;
    }
    let hit = closest();
    let o = f64::from(max_abs(case.origin)) + case.scale;
    match (hit, reference) {
        (None, None) => {}
        (Some(h), Some(r)) => {
            let err = (f64::from(h.t) - r.t).abs();
            assert!(
                err <= T_TOLERANCE * (r.t.abs() + o) && h.entering == r.entering,
                "rayhit {h:?} vs reference {r:?} (|Δt| = {err:e}) on a well-conditioned ray: \
                 {program:?} on {case:?}"
            );
            let nd = f64::from(h.normal.dot(ray.direction()));
            assert!(
                nd.abs() < 0.01 || (nd < 0.0) == h.entering,
                "normal {:?} points the wrong way for entering = {}: {case:?}",
                h.normal,
                h.entering
            );
        }
        _ => {
            panic!("rayhit {hit:?} vs reference {reference:?} on a well-conditioned ray: {case:?}")
        }
    }
    // Inside tests between the crossings ahead.
    let mut ts: Vec<f64> = crossings.iter().map(|c| c.t).filter(|&t| t > 0.0).collect();
    ts.dedup();
    let mut samples: Vec<f64> = ts.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect();
    if let (Some(a), Some(b)) = (ts.first(), ts.last()) {
        samples.push(0.5 * a);
        samples.push(2.0 * b);
    }
    for t in samples.into_iter().take(12) {
        let t32 = t as f32;
        if !(t32 > 0.0 && t32.is_finite()) {
            continue;
        }
        let a = inside_after(t32);
        let b = scene.inside(case.origin, case.direction, f64::from(t32));
        assert_eq!(
            a, b,
            "inside_after({t32:e}) = {a}, reference {b}, on a well-conditioned ray: \
             {program:?} on {case:?}"
        );
    }
}

fn check(case: &Case, made: &[Made]) {
    let ops = &case.program;
    let steps = steps(ops, made);
    let _: Option<Small> = check_build::<16, 4, 8>(case, ops, &steps);
    let big: Option<Big> = check_build::<24, 16, 32>(case, ops, &steps);
    let tight2: Option<Tight2> = check_build::<24, 16, 2>(case, ops, &steps);
    let tight3: Option<Tight3> = check_build::<24, 16, 3>(case, ops, &steps);
    let (Some(big), Some(tight2), Some(tight3)) = (big, tight2, tight3) else {
        return;
    };
    let Ok((first, _)) = predict(ops, 24, 16) else {
        unreachable!("built")
    };
    let subs: Vec<Big> = (0..ops.len())
        .map(|j| {
            Big::new(&steps[first[j]..=j])
                .unwrap_or_else(|e| panic!("subtree {j} refused ({e:?}) on {case:?}"))
        })
        .collect();
    let Some(ray) = make_ray(case, case.origin, case.direction) else {
        return;
    };
    check_queries(case, &big, &tight2, &tight3, &subs, &ray, case.range);
    if !is_positive(case.range) {
        check_queries(
            case,
            &big,
            &tight2,
            &tight3,
            &subs,
            &ray,
            Interval::POSITIVE,
        );
    }
    check_reference(
        case,
        &case.program,
        || big.closest_hit(&ray, Interval::POSITIVE),
        |t| big.inside_after(&ray, t),
        &ray,
    );

    // The program as the left operand of another: the nested `Solid`.
    let Some((leaf, op)) = case.nest else {
        return;
    };
    let outer_steps = [
        Step::Leaf(&big),
        Step::Leaf(made[leaf].solid()),
        match op {
            Op::Union => Step::Union,
            Op::Intersection => Step::Intersection,
            _ => Step::Difference,
        },
    ];
    let outer = Csg::<'_, 3, 4, 32>::new(&outer_steps)
        .unwrap_or_else(|e| panic!("nested program refused ({e:?}) on {case:?}"));
    let mut program = case.program.clone();
    program.extend([Op::Leaf(leaf), op]);
    for range in [case.range, Interval::POSITIVE] {
        let single = outer.closest_hit(&ray, range);
        let spans = outer.closest_hit_spans(&ray, range);
        let brute = outer.closest_hit_brute(&ray, range);
        assert!(
            matches!((spans, brute), (Ok(a), Ok(b)) if same(single, a) && same(single, b)),
            "nested evaluators disagree: single {single:?}, spans {spans:?}, brute \
             {brute:?}, on {program:?} / {range:?} / {case:?}"
        );
        if let Some(h) = single {
            assert!(
                range.min < h.t && h.t < range.max && h.t.is_finite(),
                "nested hit t out of range: {h:?} on {program:?} / {range:?} / {case:?}"
            );
        }
    }
    check_reference(
        case,
        &program,
        || outer.closest_hit(&ray, Interval::POSITIVE),
        |t| outer.inside_after(&ray, t),
        &ray,
    );
}

fuzz_target!(|data: &[u8]| {
    if let Some((case, made)) = decode(data) {
        check(&case, &made);
    }
});
