//! Constructive solid geometry: union, intersection and difference of any
//! solids, as a postfix program evaluated in fixed memory.
//!
//! A [`Csg`] is a postfix sequence of [`Step`]s (slides 18–20 of the
//! notes: the tree walked leaves first), each leaf a `&dyn` [`Solid`] of
//! any type (a sphere, an [`Instance`](crate::Instance) of a box, another
//! `Csg`), asked for its spans through [`Solid::spans_dyn`]. [`Expr`]
//! builds one in the order it reads:
//! `Expr::leaf(&cube).difference(Expr::leaf(&hole))`. Construction
//! validates the program once (arity, the stack depth, the capacity) and
//! computes a conservative bound for every subtree.
//!
//! # The rule for coincident surfaces
//!
//! Every operator's result is *regularised* along the ray: the ray is
//! inside the result on the open stretches between crossings where the
//! operator says so, and a crossing is a boundary of the result only if
//! the result's state differs on its two sides. So two spans that touch
//! merge, a span of zero length vanishes, and coincident faces that cancel
//! (a box minus a box that shares a face, from outside) leave no sliver.
//! Where several crossings share one t, the boundary's [`Hit`] is the left
//! operand's if its own state changed there in the direction that changed
//! the result, otherwise the right operand's (its normal negated for the
//! right side of a difference, which it bounds from outside). Both
//! evaluators apply this rule, so they agree.
//!
//! # Two evaluators
//!
//! 1. **Spans** ([`Solid::spans`], [`Csg::closest_hit_spans`], and
//!    [`Surface::any_hit`], which falls back to the single-hit evaluator
//!    on [`Full`]): the postfix walk on a stack of `D` span lists of `N`
//!    spans each (`D·(48·N + 4)` bytes on a 32-bit target), merging the
//!    top two lists in one linear pass at each operator; the root's merge
//!    writes to the caller's list. A list that would overflow is the error
//!    [`Full`], never a truncation. It skips every subtree whose bound the
//!    ray misses, and the right side of an intersection or a difference
//!    whose left side is empty.
//! 2. **Single hit** ([`Surface::closest_hit`]): in the manner of Kensler's
//!    single-hit CSG, each subtree answers only its first boundary after t
//!    and whether the ray is inside just after t; an operator advances the
//!    child whose boundary comes first, strictly past it (the next query's
//!    open range starts at that t, no epsilon), until its own state
//!    changes. Memory is O(height): one frame of a few hits per level, so
//!    it cannot run out, and it stops at the first boundary. Its state
//!    after a crossing is read from the child's next query, never guessed
//!    from the crossing's flag, so a grazing leaf (a span of zero length)
//!    cannot desynchronise it.
//!
//! # The single-hit table, derived
//!
//! Kensler's formulation tabulates an action (return a's crossing, advance
//! a, advance b, ...) for each operator and each pair of crossing kinds;
//! published tables have errata. Here the actions follow from one rule on
//! the operands' states just after t (inside or not), so there is no table
//! to get wrong:
//!
//! | operator | inside the result when | no boundary can follow when |
//! |---|---|---|
//! | a ∪ b | a or b | an operand is inside with no crossing left |
//! | a ∩ b | a and b | an operand is outside with no crossing left |
//! | a − b | a and not b | a is outside, or b inside, with no crossing left |
//!
//! Each step advances the operand whose crossing is nearer (both, on a
//! tie), reads its new state from its next query, and returns that t as a
//! boundary if the result's state changed; the right column stops the walk
//! early. The tests check it against the span evaluator ray by ray.
//!
//! # Spans outside the range
//!
//! A program asks its leaves for the spans that meet the query's range, so
//! its result is exact inside the range; a span end outside the range may
//! be a leaf's end where the whole line's result would continue (a span
//! can start earlier than reported). Closest hits, inside tests and nested
//! programs only look inside the range.

use crate::hit::{Full, Hit, Span, SpanSink, Spans};
use crate::math::{self, gamma};
use crate::ray::{Interval, Ray, MAX_COORD};
use crate::shape::{Bounds, Solid, Surface};
use glam::Vec3;

/// One step of a postfix CSG program.
#[derive(Clone, Copy)]
pub enum Step<'a> {
    /// Push the spans of a solid (any type, including another program).
    Leaf(&'a dyn Solid),
    /// Pop b, pop a, push a ∪ b.
    Union,
    /// Pop b, pop a, push a ∩ b.
    Intersection,
    /// Pop b, pop a, push a − b.
    Difference,
}

impl core::fmt::Debug for Step<'_> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Step::Leaf(s) => f.debug_tuple("Leaf").field(&s.bounds()).finish(),
            Step::Union => f.write_str("Union"),
            Step::Intersection => f.write_str("Intersection"),
            Step::Difference => f.write_str("Difference"),
        }
    }
}

#[cfg(feature = "defmt")]
impl defmt::Format for Step<'_> {
    fn format(&self, f: defmt::Formatter<'_>) {
        match self {
            Step::Leaf(s) => defmt::write!(f, "Leaf({})", s.bounds()),
            Step::Union => defmt::write!(f, "Union"),
            Step::Intersection => defmt::write!(f, "Intersection"),
            Step::Difference => defmt::write!(f, "Difference"),
        }
    }
}

/// Why a program was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum CsgError {
    /// The program has no steps.
    Empty,
    /// More steps than the capacity `P` (an [`Expr`] that grew past it).
    TooManySteps {
        /// The capacity `P`.
        capacity: usize,
    },
    /// The operator at this step has fewer than two operands before it.
    MissingOperand {
        /// The step's index.
        step: usize,
    },
    /// The program leaves this many results (more than one) on the stack.
    Unfinished {
        /// The number of results left.
        results: usize,
    },
    /// The evaluation would hold more span lists at once than `D`.
    TooDeep {
        /// The lists the program needs.
        depth: usize,
        /// The capacity `D`.
        capacity: usize,
    },
}

impl core::fmt::Display for CsgError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            CsgError::Empty => f.write_str("the CSG program has no steps"),
            CsgError::TooManySteps { capacity } => {
                write!(f, "the CSG program has more than {capacity} steps")
            }
            CsgError::MissingOperand { step } => {
                write!(f, "the CSG operator at step {step} lacks an operand")
            }
            CsgError::Unfinished { results } => {
                write!(f, "the CSG program leaves {results} results")
            }
            CsgError::TooDeep { depth, capacity } => write!(
                f,
                "the CSG program needs {depth} span lists, more than {capacity}"
            ),
        }
    }
}

impl core::error::Error for CsgError {}

/// A boundary of a program and the leaf it lies on.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct CsgHit {
    /// The hit, its normal facing out of the program's solid (a subtracted
    /// leaf's turned inside out).
    pub hit: Hit,
    /// The step index of the leaf whose surface the hit is on (a nested
    /// program counts as one leaf).
    pub leaf: usize,
}

/// "No step": the root's parent.
const NONE: u16 = u16::MAX;

/// A validated CSG program over borrowed solids.
///
/// - `P`: the most steps (leaves and operators); the program stores, per
///   step, the step (16 bytes on a 64-bit host, 8 on a 32-bit target), its
///   subtree's bound (24 bytes) and three indices.
/// - `D`: the most span lists the span evaluator holds at once (its stack
///   and a merge's output), validated at construction.
/// - `N`: the capacity of each of the evaluator's span lists. The root's
///   result goes to the caller's list ([`Solid::spans`]) or to one more
///   list of `N` ([`closest_hit_spans`](Csg::closest_hit_spans)); a list
///   that would overflow is [`Full`].
///
/// ```
/// use rayhit::{Aabb, Csg, Expr, Interval, Ray, Solid, Spans, Sphere, Surface, glam::Vec3};
/// // A unit box with a ball-shaped bite out of its +z face.
/// let cube = Aabb::new(Vec3::splat(-1.0), Vec3::splat(1.0))?;
/// let bite = Sphere::new(Vec3::new(0.0, 0.0, 1.0), 0.5)?;
/// let part: Csg<'_, 4> = Expr::leaf(&cube).difference(Expr::leaf(&bite)).build()?;
///
/// // Straight down the axis: through the bite's bottom, not the top face.
/// let ray = Ray::new(Vec3::new(0.0, 0.0, 5.0), -Vec3::Z)?;
/// let hit = part.closest_hit(&ray, Interval::POSITIVE).expect("it hits");
/// assert!((hit.t - 4.5).abs() < 1e-6 && hit.entering);
/// assert!((hit.normal - Vec3::Z).length() < 1e-6); // the bite's, flipped
///
/// // Beside the axis: the top face.
/// let beside = Ray::new(Vec3::new(0.8, 0.0, 5.0), -Vec3::Z)?;
/// assert_eq!(part.closest_hit(&beside, Interval::POSITIVE).map(|h| h.t), Some(4.0));
///
/// // The spans agree: the box from z = 0.5 down to z = -1.
/// let mut spans = Spans::<2>::new();
/// part.spans(&ray, Interval::POSITIVE, &mut spans)?;
/// assert_eq!(spans.len(), 1);
/// assert_eq!(spans[0].exit.t, 6.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone)]
pub struct Csg<'a, const P: usize, const D: usize = 4, const N: usize = 8> {
    steps: heapless::Vec<Step<'a>, P>,
    /// Per step, its subtree's bound.
    bounds: heapless::Vec<Bounds, P>,
    /// Per step, the first step of its subtree (itself for a leaf).
    first: heapless::Vec<u16, P>,
    /// Per step, the operator it is an operand of ([`NONE`] for the root).
    parent: heapless::Vec<u16, P>,
    /// Per step, the last step of the largest subtree that starts there.
    largest: heapless::Vec<u16, P>,
    /// The most span lists the evaluation holds at once.
    depth: usize,
}

impl<const P: usize, const D: usize, const N: usize> core::fmt::Debug for Csg<'_, P, D, N> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Csg")
            .field("steps", &self.steps)
            .field("depth", &self.depth)
            .finish()
    }
}

#[cfg(feature = "defmt")]
impl<const P: usize, const D: usize, const N: usize> defmt::Format for Csg<'_, P, D, N> {
    fn format(&self, f: defmt::Formatter<'_>) {
        defmt::write!(
            f,
            "Csg {{ steps: {=usize}, depth: {=usize} }}",
            self.steps.len(),
            self.depth
        )
    }
}

/// Which operand of its parent a subtree is, and the parent's operator.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Operator {
    Union,
    Intersection,
    Difference,
}

impl Operator {
    /// The result's state from its operands'.
    #[inline]
    fn apply(self, a: bool, b: bool) -> bool {
        match self {
            Operator::Union => a || b,
            Operator::Intersection => a && b,
            Operator::Difference => a && !b,
        }
    }

    /// Whether the result is empty whenever the left operand is: the right
    /// side need not be evaluated.
    #[inline]
    fn empty_with_empty_left(self) -> bool {
        !matches!(self, Operator::Union)
    }
}

impl<'a, const P: usize, const D: usize, const N: usize> Csg<'a, P, D, N> {
    /// The program `steps`, validated: not empty, at most `P` steps, every
    /// operator with two operands, one result, and at most `D` span lists
    /// held at once by the span evaluator (a leaf's list, its stack, and
    /// a merge's output: `a b ∪ c ∪` needs 3, a right-leaning chain of k
    /// leaves k + 1). Errors, in that order: [`CsgError::Empty`],
    /// [`TooManySteps`](CsgError::TooManySteps),
    /// [`MissingOperand`](CsgError::MissingOperand) (at the first such
    /// step), [`Unfinished`](CsgError::Unfinished),
    /// [`TooDeep`](CsgError::TooDeep). Leaves are solids by their type.
    ///
    /// Every subtree gets a conservative bound: a leaf's own, the union of
    /// a union's operands', the intersection of an intersection's, a
    /// difference's left operand's. Cost: one pass over the steps.
    pub fn new(steps: &[Step<'a>]) -> Result<Self, CsgError> {
        if steps.is_empty() {
            return Err(CsgError::Empty);
        }
        let too_many = CsgError::TooManySteps { capacity: P };
        if steps.len() > P || steps.len() > usize::from(NONE) {
            return Err(too_many);
        }
        let mut csg = Csg {
            steps: heapless::Vec::new(),
            bounds: heapless::Vec::new(),
            first: heapless::Vec::new(),
            parent: heapless::Vec::new(),
            largest: heapless::Vec::new(),
            depth: 0,
        };
        // The postfix walk with a stack of subtree roots (at most P deep).
        let mut stack: heapless::Vec<u16, P> = heapless::Vec::new();
        for (i, step) in steps.iter().enumerate() {
            let index = i as u16;
            let (first, bounds) = match step {
                Step::Leaf(solid) => (index, solid.bounds()),
                op => {
                    let (Some(b), Some(a)) = (stack.pop(), stack.pop()) else {
                        return Err(CsgError::MissingOperand { step: i });
                    };
                    // The merge's output is one list more than the stack
                    // held with both operands on it.
                    csg.depth = csg.depth.max(stack.len() + 3);
                    let (ba, bb) = (csg.bounds[usize::from(a)], csg.bounds[usize::from(b)]);
                    csg.parent[usize::from(a)] = index;
                    csg.parent[usize::from(b)] = index;
                    let bounds = match op {
                        Step::Union => ba.union(&bb),
                        Step::Intersection => ba.intersection(&bb),
                        _ => ba,
                    };
                    (csg.first[usize::from(a)], bounds)
                }
            };
            // Capacities are checked above: P steps fit each list.
            let _ = csg.steps.push(*step);
            let _ = csg.bounds.push(bounds);
            let _ = csg.first.push(first);
            let _ = csg.parent.push(NONE);
            let _ = csg.largest.push(index);
            csg.largest[usize::from(first)] = index;
            let _ = stack.push(index);
            csg.depth = csg.depth.max(stack.len());
        }
        if stack.len() != 1 {
            return Err(CsgError::Unfinished {
                results: stack.len(),
            });
        }
        if csg.depth > D {
            return Err(CsgError::TooDeep {
                depth: csg.depth,
                capacity: D,
            });
        }
        Ok(csg)
    }

    /// The number of steps.
    pub fn len(&self) -> usize {
        self.steps.len()
    }

    /// Whether the program has no steps (never, once validated).
    pub fn is_empty(&self) -> bool {
        self.steps.is_empty()
    }

    /// The most span lists the span evaluator holds at once (≤ `D`).
    pub fn depth(&self) -> usize {
        self.depth
    }

    /// The steps, in postfix order.
    pub fn steps(&self) -> &[Step<'a>] {
        &self.steps
    }

    /// The root's index.
    #[inline]
    fn root(&self) -> usize {
        self.steps.len() - 1
    }

    /// The operator of step `j`, `None` for a leaf.
    #[inline]
    fn operator(&self, j: usize) -> Option<Operator> {
        match self.steps.get(j)? {
            Step::Leaf(_) => None,
            Step::Union => Some(Operator::Union),
            Step::Intersection => Some(Operator::Intersection),
            Step::Difference => Some(Operator::Difference),
        }
    }

    /// The left operand of operator `j`: the subtree that ends just before
    /// the right operand (which ends at j − 1) starts.
    #[inline]
    fn left(&self, j: usize) -> usize {
        usize::from(self.first[j - 1]) - 1
    }

    /// Whether the ray can meet subtree `j` in `range`.
    #[inline]
    fn reachable(&self, j: usize, ray: &Ray, range: Interval) -> bool {
        !self.bounds[j].misses(ray, range)
    }

    // ----------------------------------------------------------------
    // The span evaluator.
    // ----------------------------------------------------------------

    /// The program's spans that meet `range` into `out`, with the bounds
    /// and the empty-left rule skipping what they can (`prune`), or every
    /// step evaluated (the report's `brute`).
    fn eval_spans<S: SpanSink + ?Sized>(
        &self,
        ray: &Ray,
        range: Interval,
        prune: bool,
        out: &mut S,
    ) -> Result<(), Full> {
        let root = self.root();
        if let Step::Leaf(solid) = self.steps[root] {
            if prune && !self.reachable(root, ray, range) {
                out.clear();
                return Ok(());
            }
            return solid.spans_dyn(ray, range, &mut DynSink(out));
        }
        // D physical lists; `slot[k]` is the list at stack position k, so
        // that a merge's output takes the freed operands' place by an index
        // swap, not a copy.
        let mut lists: [Spans<N>; D] = core::array::from_fn(|_| Spans::new());
        let mut slot: [usize; D] = core::array::from_fn(|k| k);
        let mut top = 0;
        let mut i = 0;
        while i < self.steps.len() {
            // The end of the subtree this step completes (a leaf, a
            // skipped subtree, or an operator).
            let done = match self.steps[i] {
                Step::Leaf(solid) => {
                    let skipped = if prune {
                        self.unreachable_from(i, ray, range)
                    } else {
                        None
                    };
                    match skipped {
                        Some(end) => {
                            lists[slot[top]].clear();
                            top += 1;
                            end
                        }
                        None => {
                            solid.spans_dyn(ray, range, &mut lists[slot[top]])?;
                            top += 1;
                            i
                        }
                    }
                }
                _ => {
                    let op = self.operator(i).unwrap_or(Operator::Union);
                    let (a, b) = (slot[top - 2], slot[top - 1]);
                    if i == root {
                        return merge(op, &lists[a], &lists[b], range, out);
                    }
                    let output = slot[top];
                    // Distinct slots: a permutation, and `top` < D by the
                    // depth checked at construction.
                    let (la, lb, result) = operands(&mut lists, a, b, output).ok_or(Full)?;
                    merge(op, la, lb, range, result)?;
                    slot[top] = a;
                    slot[top - 2] = output;
                    slot[top - 1] = b;
                    top -= 1;
                    i
                }
            };
            // An empty left operand of an intersection or a difference
            // empties its parent: skip the right side (and repeat upward).
            let mut end = done;
            while prune && lists[slot[top - 1]].is_empty() {
                let p = self.parent[end];
                if p == NONE {
                    break;
                }
                let p = usize::from(p);
                let is_left = self.left(p) == end;
                if !(is_left
                    && self
                        .operator(p)
                        .is_some_and(Operator::empty_with_empty_left))
                {
                    break;
                }
                if p == root {
                    out.clear();
                    return Ok(());
                }
                end = p;
            }
            i = end + 1;
        }
        // Only a leaf root ends the loop without a merge, and it returned.
        out.clear();
        Ok(())
    }

    /// If the largest subtree starting at leaf `i` that the ray cannot
    /// reach (or the leaf itself) exists, its last step: it is skipped.
    #[inline]
    fn unreachable_from(&self, i: usize, ray: &Ray, range: Interval) -> Option<usize> {
        let mut j = usize::from(self.largest[i]);
        loop {
            if !self.reachable(j, ray, range) {
                return Some(j);
            }
            if j == i {
                return None;
            }
            j = self.left(j);
        }
    }

    /// The closest hit in `range` by the span evaluator: the first span end
    /// inside it. [`Full`] if a list overflows.
    pub fn closest_hit_spans(&self, ray: &Ray, range: Interval) -> Result<Option<Hit>, Full> {
        let mut spans = Spans::<N>::new();
        self.spans_with(ray, range, true, &mut spans)?;
        Ok(spans.first_hit(range))
    }

    /// The spans that meet `range` (world t), evaluated in the ray's
    /// frame ([`Frame`]). Not inlined: in a caller that then moves its
    /// list (`spans(..).map(|()| out)`) the inlined evaluator cost one more
    /// copy of the list (+150 instructions a query on the M4F).
    #[inline(never)]
    fn spans_with<S: SpanSink + ?Sized>(
        &self,
        ray: &Ray,
        range: Interval,
        prune: bool,
        out: &mut S,
    ) -> Result<(), Full> {
        if range.is_empty() {
            out.clear();
            return Ok(());
        }
        let frame = Frame::new(ray, &self.bounds());
        if !frame.moved {
            return self.eval_spans(ray, range, prune, out);
        }
        let mut world = WorldSpans {
            frame: &frame,
            ray,
            range,
            out,
        };
        self.eval_spans(&frame.ray, frame.local(range), prune, &mut world)
    }

    /// [`closest_hit_spans`](Self::closest_hit_spans) with nothing
    /// skipped: every leaf and every operator evaluated. The report's
    /// baseline (`brute`), and a check of the pruning.
    pub fn closest_hit_brute(&self, ray: &Ray, range: Interval) -> Result<Option<Hit>, Full> {
        let mut spans = Spans::<N>::new();
        self.spans_with(ray, range, false, &mut spans)?;
        Ok(spans.first_hit(range))
    }

    /// The first boundary in `range` and the leaf whose surface it is on,
    /// by the single-hit evaluator ([`Surface::closest_hit`] is this hit).
    pub fn closest_leaf_hit(&self, ray: &Ray, range: Interval) -> Option<CsgHit> {
        if range.is_empty() {
            return None;
        }
        let frame = Frame::new(ray, &self.bounds());
        let mut local = frame.local(range);
        // The widened local range may hold boundaries before the world
        // range: step past them (each step strictly past the last).
        loop {
            let (h, leaf) = self.walk(self.root(), &frame.ray, local).0?;
            let hit = frame.world(ray, h);
            if hit.t <= range.min {
                local.min = h.t;
                continue;
            }
            return (hit.t < range.max).then_some(CsgHit {
                hit,
                leaf: usize::from(leaf),
            });
        }
    }

    /// Whether the ray is inside the solid just after `t` (so a boundary
    /// at `t` counts as the side the ray goes on to), by the single-hit
    /// evaluator: O(height) memory, never [`Full`].
    pub fn inside_after(&self, ray: &Ray, t: f32) -> bool {
        let frame = Frame::new(ray, &self.bounds());
        let s = if frame.moved { t - frame.t0 } else { t };
        self.walk(self.root(), &frame.ray, Interval::new(s, f32::INFINITY))
            .1
    }

    // ----------------------------------------------------------------
    // The single-hit evaluator.
    // ----------------------------------------------------------------

    /// Subtree `j`'s first boundary in `range` and whether the ray is inside
    /// it just after `range.min`. Recursion depth: the subtree's height,
    /// below `P`.
    fn walk(&self, j: usize, ray: &Ray, range: Interval) -> (Option<(Hit, u16)>, bool) {
        if !self.reachable(j, ray, range) {
            return (None, false);
        }
        let Some(op) = self.operator(j) else {
            return match self.steps[j] {
                Step::Leaf(solid) => {
                    let (hit, inside) = leaf_walk(solid, ray, range);
                    (hit.map(|h| (h, j as u16)), inside)
                }
                _ => (None, false),
            };
        };
        let (left, right) = (self.left(j), j - 1);
        let (mut ha, mut in_a) = self.walk(left, ray, range);
        if ha.is_none() && !in_a && op.empty_with_empty_left() {
            return (None, false);
        }
        let (mut hb, mut in_b) = self.walk(right, ray, range);
        let start = op.apply(in_a, in_b);
        let mut inside = start;
        loop {
            let t = match (ha, hb) {
                (None, None) => return (None, start),
                (Some((a, _)), None) => a.t,
                (None, Some((b, _))) => b.t,
                (Some((a, _)), Some((b, _))) => {
                    if b.t < a.t {
                        b.t
                    } else {
                        a.t
                    }
                }
            };
            let after = Interval::new(t, range.max);
            let at_a = ha.filter(|(h, _)| h.t == t);
            let at_b = hb.filter(|(h, _)| h.t == t);
            let (was_a, was_b) = (in_a, in_b);
            if at_a.is_some() {
                (ha, in_a) = self.walk(left, ray, after);
            }
            if at_b.is_some() {
                (hb, in_b) = self.walk(right, ray, after);
            }
            let now = op.apply(in_a, in_b);
            if now != inside {
                let hit = boundary(op, now, (was_a, in_a, at_a), (was_b, in_b, at_b));
                return (hit, start);
            }
            inside = now;
            // Nothing left that could change the state.
            let settled = match op {
                Operator::Union => (ha.is_none() && in_a) || (hb.is_none() && in_b),
                Operator::Intersection => (ha.is_none() && !in_a) || (hb.is_none() && !in_b),
                Operator::Difference => (ha.is_none() && !in_a) || (hb.is_none() && in_b),
            };
            if settled {
                return (None, start);
            }
        }
    }
}

/// A leaf's first crossing in `range` and whether the ray is inside it just
/// after `range.min`: inside if that crossing is an exit; with no crossing,
/// inside if a span covers the range (a span meeting the range with no end
/// in it covers it, so one span of room suffices).
fn leaf_walk(solid: &dyn Solid, ray: &Ray, range: Interval) -> (Option<Hit>, bool) {
    match solid.closest_hit(ray, range) {
        Some(h) => (Some(h), !h.entering),
        None => {
            let mut one = Spans::<1>::new();
            // Two spans meeting the range with no crossing in it cannot
            // both cover it; `Full` would mean a solid whose spans and
            // closest hit disagree, and is read as inside (the spans say
            // the ray is in something there).
            let inside = match solid.spans_dyn(ray, range, &mut one) {
                Ok(()) => !one.is_empty(),
                Err(Full) => true,
            };
            (None, inside)
        }
    }
}

/// The boundary's hit where the result's state became `now`: the left
/// operand's crossing if its state moved the same way as the result's,
/// else the right operand's (turned inside out for a difference). Each
/// operand is (state before, state after, its crossing at this t with what
/// the evaluator carries along: the leaf, for the single-hit evaluator).
#[inline]
fn boundary<T: Copy>(
    op: Operator,
    now: bool,
    (was_a, in_a, at_a): (bool, bool, Option<(Hit, T)>),
    (was_b, in_b, at_b): (bool, bool, Option<(Hit, T)>),
) -> Option<(Hit, T)> {
    // The result rose (now) or fell (!now); a rose or fell with it; b moved
    // with it, except for a difference, where b moves against it.
    let a_with = was_a != in_a && in_a == now;
    let b_with = was_b != in_b && (in_b == now) != (op == Operator::Difference);
    let (hit, flip) = if a_with {
        (at_a, false)
    } else if b_with {
        (at_b, op == Operator::Difference)
    } else {
        // Unreachable for a monotone operator (some operand moved the
        // result); kept total: any crossing at this t.
        (at_a.or(at_b), false)
    };
    hit.map(|(h, tag)| {
        (
            Hit {
                normal: if flip { -h.normal } else { h.normal },
                entering: now,
                ..h
            },
            tag,
        )
    })
}

/// `&v[a]`, `&v[b]` and `&mut v[c]`, for a and b other than c.
fn operands<T>(v: &mut [T], a: usize, b: usize, c: usize) -> Option<(&T, &T, &mut T)> {
    let (lo, hi) = v.split_at_mut(c);
    let (out, hi) = hi.split_first_mut()?;
    let (lo, hi): (&[T], &[T]) = (lo, hi);
    let get = |k: usize| {
        if k < c {
            lo.get(k)
        } else {
            hi.get(k.checked_sub(c + 1)?)
        }
    };
    Some((get(a)?, get(b)?, out))
}

/// One operand's crossings in order: each span's entry, then its exit.
struct Crossings<'s> {
    spans: &'s [Span],
    /// Twice the span index, plus one for the exit.
    next: usize,
}

impl<'s> Crossings<'s> {
    fn new(spans: &'s [Span]) -> Self {
        Crossings { spans, next: 0 }
    }

    #[inline]
    fn peek(&self) -> Option<Hit> {
        let s = self.spans.get(self.next / 2)?;
        Some(if self.next % 2 == 0 { s.enter } else { s.exit })
    }

    /// Consumes every crossing at `t`: the first of them (the operand's
    /// hit there), and the state after the last.
    #[inline]
    fn take_at(&mut self, t: f32, state: &mut bool) -> Option<Hit> {
        let first = self.peek().filter(|h| h.t == t)?;
        while self.peek().is_some_and(|h| h.t == t) {
            *state = self.next % 2 == 0;
            self.next += 1;
        }
        Some(first)
    }
}

/// a `op` b in one pass over both lists' crossings in order of t, writing
/// the regularised result's spans that meet `range` (see the module's rule
/// for coincident surfaces) to `out`: a piece of the operands outside the
/// range (a − b where b covers the range but not all of a) is no span of
/// the query's. [`Full`] if `out` cannot take them.
fn merge<S: SpanSink + ?Sized>(
    op: Operator,
    a: &[Span],
    b: &[Span],
    range: Interval,
    out: &mut S,
) -> Result<(), Full> {
    out.clear();
    let (mut ca, mut cb) = (Crossings::new(a), Crossings::new(b));
    let (mut in_a, mut in_b, mut inside) = (false, false, false);
    let mut entry: Option<Hit> = None;
    loop {
        let t = match (ca.peek(), cb.peek()) {
            (None, None) => return Ok(()),
            (Some(x), None) => x.t,
            (None, Some(y)) => y.t,
            (Some(x), Some(y)) => {
                if y.t < x.t {
                    y.t
                } else {
                    x.t
                }
            }
        };
        let (was_a, was_b) = (in_a, in_b);
        let at_a = ca.take_at(t, &mut in_a).map(|h| (h, ()));
        let at_b = cb.take_at(t, &mut in_b).map(|h| (h, ()));
        let now = op.apply(in_a, in_b);
        if now == inside {
            continue;
        }
        inside = now;
        let Some((hit, ())) = boundary(op, now, (was_a, in_a, at_a), (was_b, in_b, at_b)) else {
            continue;
        };
        if now {
            entry = Some(hit);
        } else if let Some(enter) = entry.take() {
            if range.overlaps(enter.t, hit.t) {
                out.push(Span { enter, exit: hit })?;
            }
        }
    }
}

/// The line a program is evaluated on. For a ray from afar, its origin is
/// moved along the exact line (the given direction, not its f32 unit
/// rounding, which turns the line by up to u: 0.1 at 10⁶) to the point
/// nearest the centre of the program's bounds, error-free but for one
/// rounding (TwoProduct for τ·vⱼ, TwoSum with oⱼ, the direction's low part
/// times τ): the leaves then compute, and the merge orders, their
/// crossings at the resolution of the program's size instead of the
/// distance's. At D/r = 10⁶ one f32 step of t is 0.125 for a unit scene:
/// crossings of two leaves a hundredth apart would round to one t and look
/// coincident, and the sliver between them (the rim of a nut's hole) would
/// be lost; moved, they are ten thousand steps apart. A ray within four
/// sizes of the centre is not moved.
#[derive(Clone, Copy)]
struct Frame {
    /// The ray with its origin moved (or the ray itself).
    ray: Ray,
    /// The world t of the moved origin: t = t₀ + s for a local s.
    t0: f32,
    /// Whether the origin was moved.
    moved: bool,
}

impl Frame {
    fn new(ray: &Ray, bounds: &Bounds) -> Frame {
        let stay = Frame {
            ray: *ray,
            t0: 0.0,
            moved: false,
        };
        let (o, v) = (ray.origin(), ray.direction());
        let c = (bounds.min + bounds.max) * 0.5;
        let size = math::max_abs(bounds.max - bounds.min);
        let t0 = (c - o).dot(v);
        if !(size.is_finite() && t0.is_finite() && math::abs(t0) > 4.0 * size) {
            return stay;
        }
        // On the exact line: the unit direction's low part r, times t₀,
        // joins the error terms (|t₀·r| is about u·|t₀|: 0.1 at 10⁶, the
        // whole of the sliver it must not lose).
        let (o, w, r) = (
            o.to_array(),
            v.to_array(),
            ray.direction_residual().to_array(),
        );
        let moved = [0, 1, 2].map(|j| {
            let (p, pe) = math::two_product(t0, w[j]);
            let (s, se) = math::two_sum(o[j], p);
            s + ((se + pe) + t0 * r[j])
        });
        let origin = Vec3::from(moved);
        if math::max_abs(origin) > MAX_COORD {
            return stay;
        }
        Frame {
            ray: Ray::with_unit_direction(origin, v),
            t0,
            moved: true,
        }
    }

    /// The world range as local distances, widened by the rounding of the
    /// conversion (γ₂ of |t| + |t₀|) so that no crossing inside the world
    /// range is left out; each world t is checked again.
    #[inline]
    fn local(&self, range: Interval) -> Interval {
        if !self.moved {
            return range;
        }
        let end = |t: f32, side: f32| {
            let s = t - self.t0;
            s + side * (math::abs(t) + math::abs(self.t0)) * gamma(2)
        };
        Interval::new(end(range.min, -1.0), end(range.max, 1.0))
    }

    /// A local hit as a world hit: t converted, and the error bound grown
    /// by the distance between `ray.at(t)` and the local ray's point at s,
    /// both as computed: the two evaluations' roundings, the moved
    /// origin's, and the conversion's, each within γ₄ of the magnitudes,
    /// and the f32 line's turn from the exact one (3·2u·|t|: |r| ≤ 2u per
    /// component, summed).
    #[inline]
    fn world(&self, ray: &Ray, h: Hit) -> Hit {
        if !self.moved {
            return h;
        }
        let t = self.t0 + h.t;
        let spread = math::sum_abs(ray.origin())
            + math::sum_abs(self.ray.origin())
            + 2.0 * (math::abs(t) + math::abs(h.t));
        // `ray.at(t)` is on the f32 line, which leaves the exact one by
        // |t|·|r| at t (r below 2u per component).
        let turn = 6.0 * math::UNIT_ROUNDOFF * math::abs(t);
        Hit {
            t,
            error: h.error + spread * gamma(4) + turn,
            ..h
        }
    }
}

/// The sink a moved frame hands the evaluator: each local span goes to
/// world t and on to `out`, if it still meets the world range.
struct WorldSpans<'s, S: ?Sized> {
    frame: &'s Frame,
    ray: &'s Ray,
    range: Interval,
    out: &'s mut S,
}

impl<S: SpanSink + ?Sized> SpanSink for WorldSpans<'_, S> {
    fn clear(&mut self) {
        self.out.clear();
    }

    fn push(&mut self, s: Span) -> Result<(), Full> {
        let (enter, exit) = (
            self.frame.world(self.ray, s.enter),
            self.frame.world(self.ray, s.exit),
        );
        if !self.range.overlaps(enter.t, exit.t) {
            return Ok(());
        }
        self.out.push(Span { enter, exit })
    }
}

/// A generic sink as a sized one, so that it coerces to `&mut dyn
/// SpanSink` for a leaf's [`Solid::spans_dyn`].
struct DynSink<'s, S: ?Sized>(&'s mut S);

impl<S: SpanSink + ?Sized> SpanSink for DynSink<'_, S> {
    #[inline]
    fn clear(&mut self) {
        self.0.clear();
    }

    #[inline]
    fn push(&mut self, span: Span) -> Result<(), Full> {
        self.0.push(span)
    }
}

impl<const P: usize, const D: usize, const N: usize> Surface for Csg<'_, P, D, N> {
    /// The first boundary in `range`, by the single-hit evaluator: exact
    /// where the leaves are, O(height) memory, never out of capacity.
    fn closest_hit(&self, ray: &Ray, range: Interval) -> Option<Hit> {
        self.closest_leaf_hit(ray, range).map(|h| h.hit)
    }

    /// The span evaluator (a third of the single-hit walk's cost on the
    /// M4F), or the single-hit one, which agrees, if a list is [`Full`].
    fn any_hit(&self, ray: &Ray, range: Interval) -> bool {
        match self.closest_hit_spans(ray, range) {
            Ok(hit) => hit.is_some(),
            Err(Full) => self.closest_hit(ray, range).is_some(),
        }
    }

    /// The root's bound: leaves' bounds combined by the operators.
    fn bounds(&self) -> Bounds {
        self.bounds[self.root()]
    }
}

impl<const P: usize, const D: usize, const N: usize> Solid for Csg<'_, P, D, N> {
    /// The span evaluator's result: the program's spans meeting `range`
    /// (exact inside it; see the module's note on ends outside it).
    /// [`Full`] if a list of the evaluator (`N`) or `out` overflows.
    fn spans<S: SpanSink + ?Sized>(
        &self,
        ray: &Ray,
        range: Interval,
        out: &mut S,
    ) -> Result<(), Full> {
        self.spans_with(ray, range, true, out)
    }

    fn spans_dyn(&self, ray: &Ray, range: Interval, out: &mut dyn SpanSink) -> Result<(), Full> {
        self.spans(ray, range, out)
    }
}

/// A CSG expression under construction, for a program that reads as it is
/// built: `Expr::leaf(&a).difference(Expr::leaf(&b)).union(Expr::leaf(&c))`
/// is the postfix program `a b − c ∪`. Capacity `P` as [`Csg`]'s; a step
/// past it is remembered and refused by [`build`](Self::build).
#[derive(Clone)]
pub struct Expr<'a, const P: usize> {
    steps: heapless::Vec<Step<'a>, P>,
    overflow: bool,
}

#[cfg(feature = "defmt")]
impl<const P: usize> defmt::Format for Expr<'_, P> {
    fn format(&self, f: defmt::Formatter<'_>) {
        defmt::write!(
            f,
            "Expr {{ steps: {=usize}, overflow: {=bool} }}",
            self.steps.len(),
            self.overflow
        )
    }
}

impl<'a, const P: usize> Expr<'a, P> {
    /// The expression of one solid.
    pub fn leaf(solid: &'a dyn Solid) -> Self {
        let mut steps = heapless::Vec::new();
        let overflow = steps.push(Step::Leaf(solid)).is_err();
        Expr { steps, overflow }
    }

    /// `self` ∪ `other`.
    pub fn union(self, other: Self) -> Self {
        self.then(other, Step::Union)
    }

    /// `self` ∩ `other`.
    pub fn intersection(self, other: Self) -> Self {
        self.then(other, Step::Intersection)
    }

    /// `self` − `other`.
    pub fn difference(self, other: Self) -> Self {
        self.then(other, Step::Difference)
    }

    fn then(mut self, other: Self, op: Step<'a>) -> Self {
        let fits = self.steps.extend_from_slice(&other.steps).is_ok();
        let fits = fits && self.steps.push(op).is_ok();
        self.overflow |= other.overflow || !fits;
        self
    }

    /// The validated program ([`Csg::new`]): [`CsgError::TooManySteps`] if
    /// the expression outgrew `P`.
    pub fn build<const D: usize, const N: usize>(&self) -> Result<Csg<'a, P, D, N>, CsgError> {
        if self.overflow {
            return Err(CsgError::TooManySteps { capacity: P });
        }
        Csg::new(&self.steps)
    }
}
