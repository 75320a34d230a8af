//! Constructive solid geometry: unions, intersections and differences of
//! spheres, boxes and convex plane sets, by point-membership classification
//! along the ray; its test scenes, cases and inside/outside samples.
//!
//! # Method
//!
//! Independent of any span merging. For a ray, every leaf's surface is
//! crossed by the ray's whole line at the ends of the leaf's interval (each
//! leaf is convex), computed by this crate's own leaf references
//! ([`sphere::spans`], [`polyhedron::interval`]; a box is its six planes,
//! exactly): relative error of t about 2u (u = 2⁻⁵³), t being the distance
//! along the unit direction, as everywhere in this crate. The crossings are
//! sorted and equal t's merged; between consecutive distinct crossings (and
//! before the first and after the last) one point, the midpoint, is
//! classified against every leaf ([`Leaf::contains`], closed solids) and
//! the booleans are evaluated in postfix order ([`Scene::evaluate`]). A
//! crossing is a boundary of the result only if the result's membership
//! differs on its two sides: regularised set semantics, so touching spans,
//! zero-length spans and coincident faces that cancel give no hit.
//!
//! The classification of a midpoint is exact-enough (double-double level
//! tests) unless the midpoint lies within about u·|point| of a leaf's
//! surface, i.e. unless two crossings of different leaves are that close
//! without being equal: such rays are ill-conditioned (the ±2-ULP
//! perturbation test sees them), and are counted apart.
//!
//! # Normals and ties
//!
//! The normal of a boundary is the outward unit normal of the leaf whose
//! crossing it is, negated when that leaf's crossing goes the other way to
//! the result's (the leaf is entered where the result is left, or the
//! reverse: the leaf is subtracted an odd number of times), so that it
//! points out of the result. When several leaves cross at exactly the same
//! t the rule is: leaves that both enter and leave there are skipped (a
//! touch); of the rest, the lowest leaf index whose own crossing goes the
//! same way as the result's (entered where the result is entered, left
//! where it is left) wins; failing that, the lowest index (its normal
//! negated). Within a plane leaf, ties go to the lower plane index (as in
//! [`polyhedron`]).

use std::sync::OnceLock;

use crate::conditioning::{is_fragile, PERTURBATIONS, PERTURBATION_ULPS, THRESHOLD_ULPS};
use crate::hit::RefHit;
use crate::measure::Case;
use crate::ray::RefRay;
use crate::ulp::f32_spacing;
use crate::vec3::{dot, sub};
use crate::{boxes, polyhedron, sphere};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

/// A convex primitive solid, as the f32 values a user passes.
#[derive(Clone, Debug, PartialEq)]
pub enum Leaf {
    /// The closed ball `|x − centre| ≤ radius` (radius > 0).
    Sphere {
        /// The centre.
        centre: [f32; 3],
        /// The radius.
        radius: f32,
    },
    /// The closed axis-aligned box `min ≤ x ≤ max`.
    Box {
        /// The least corner.
        min: [f32; 3],
        /// The greatest corner.
        max: [f32; 3],
    },
    /// The intersection of the closed half-spaces `a·x + b·y + c·z + d ≤ 0`
    /// given as `[a, b, c, d]`: one is a half-space, two parallel ones a
    /// slab, more a convex polyhedron or prism.
    Planes(Vec<[f32; 4]>),
}

/// One step of a scene's postfix program.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Step {
    /// Push leaf `i`'s membership.
    Leaf(usize),
    /// Pop b, pop a, push a ∪ b.
    Union,
    /// Pop b, pop a, push a ∩ b.
    Intersection,
    /// Pop b, pop a, push a ∖ b (a and not b).
    Difference,
}

/// A CSG solid: leaves and a postfix program combining them.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The scene's name (unique in [`scenes`]).
    pub name: &'static str,
    /// The primitive solids.
    pub leaves: Vec<Leaf>,
    /// The postfix program; it must leave exactly one value.
    pub steps: Vec<Step>,
}

/// One crossing of a leaf's surface by the ray's line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LeafCrossing {
    /// The distance along the unit direction (negative behind the origin).
    pub t: f64,
    /// The leaf's index.
    pub leaf: usize,
    /// The leaf's outward unit normal there.
    pub normal: [f64; 3],
    /// Whether the line enters the leaf here.
    pub entering: bool,
}

impl Leaf {
    /// Whether `point` is in the closed solid: the sphere and plane tests in
    /// double-double ([`sphere::contains`], [`polyhedron::signed_distance`]),
    /// the box by exact comparisons.
    pub fn contains(&self, point: [f64; 3]) -> bool {
        match self {
            Leaf::Sphere { centre, radius } => sphere::contains(point, *centre, *radius),
            Leaf::Box { min, max } => boxes::contains(point, *min, *max),
            Leaf::Planes(planes) => planes
                .iter()
                .all(|p| polyhedron::signed_distance(point, p) <= 0.0),
        }
    }

    /// The leaf's crossings by the whole line of the ray (entry, then
    /// exit; none on a miss, for a line inside an unbounded leaf without
    /// end, or for invalid input). t within about 2u relative.
    pub fn crossings(
        &self,
        index: usize,
        origin: [f32; 3],
        direction: [f32; 3],
    ) -> Vec<LeafCrossing> {
        let mut out = Vec::new();
        match self {
            Leaf::Sphere { centre, radius } => {
                let Some(ray) = RefRay::from_f32(origin, direction) else {
                    return out;
                };
                let c = centre.map(f64::from);
                let r = f64::from(*radius);
                let normal = |t: f64| sub(ray.at(t), c).map(|x| x / r);
                let spans = sphere::spans(
                    origin,
                    direction,
                    *centre,
                    *radius,
                    f64::NEG_INFINITY,
                    f64::INFINITY,
                );
                for s in spans {
                    for (t, entering) in [(s.t_enter, true), (s.t_exit, false)] {
                        let n = normal(t);
                        let l = dot(n, n).sqrt();
                        out.push(LeafCrossing {
                            t,
                            leaf: index,
                            normal: n.map(|x| x / l),
                            entering,
                        });
                    }
                }
            }
            Leaf::Box { min, max } => {
                return Leaf::Planes(box_planes(*min, *max)).crossings(index, origin, direction)
            }
            Leaf::Planes(planes) => {
                if let Some(iv) = polyhedron::interval(origin, direction, planes) {
                    for (c, entering) in [(iv.enter, true), (iv.exit, false)] {
                        if c.face != usize::MAX {
                            out.push(LeafCrossing {
                                t: c.t,
                                leaf: index,
                                normal: c.normal,
                                entering,
                            });
                        }
                    }
                }
            }
        }
        out
    }

    /// The leaf's f32 values, in the order [`Leaf::with_values`] reads them:
    /// centre and radius (4), min and max (6), or each plane's four.
    pub fn values(&self) -> Vec<f32> {
        match self {
            Leaf::Sphere { centre, radius } => vec![centre[0], centre[1], centre[2], *radius],
            Leaf::Box { min, max } => [*min, *max].concat(),
            Leaf::Planes(planes) => planes.concat(),
        }
    }

    /// A leaf of the same kind (and plane count) with the values taken from
    /// the front of `v`; returns it and how many values it used.
    ///
    /// # Panics
    ///
    /// If `v` is too short.
    pub fn with_values(&self, v: &[f32]) -> (Leaf, usize) {
        let v3 = |i: usize| [v[i], v[i + 1], v[i + 2]];
        match self {
            Leaf::Sphere { .. } => (
                Leaf::Sphere {
                    centre: v3(0),
                    radius: v[3],
                },
                4,
            ),
            Leaf::Box { .. } => (
                Leaf::Box {
                    min: v3(0),
                    max: v3(3),
                },
                6,
            ),
            Leaf::Planes(p) => {
                let n = 4 * p.len();
                let planes = v[..n]
                    .chunks_exact(4)
                    .map(|c| [c[0], c[1], c[2], c[3]])
                    .collect();
                (Leaf::Planes(planes), n)
            }
        }
    }

    /// The leaf's axis-aligned bound in f64 (infinite where unbounded; a
    /// plane leaf's bound is the box of its vertices, unbounded if it has
    /// none).
    pub fn bound(&self) -> ([f64; 3], [f64; 3]) {
        match self {
            Leaf::Sphere { centre, radius } => {
                let r = f64::from(*radius);
                (
                    centre.map(|c| f64::from(c) - r),
                    centre.map(|c| f64::from(c) + r),
                )
            }
            Leaf::Box { min, max } => (min.map(f64::from), max.map(f64::from)),
            Leaf::Planes(planes) => {
                let v = polyhedron::vertices(planes);
                if v.is_empty() {
                    return ([f64::NEG_INFINITY; 3], [f64::INFINITY; 3]);
                }
                let lo = [0, 1, 2].map(|i| v.iter().map(|p| p[i]).fold(f64::INFINITY, f64::min));
                let hi =
                    [0, 1, 2].map(|i| v.iter().map(|p| p[i]).fold(f64::NEG_INFINITY, f64::max));
                (lo, hi)
            }
        }
    }
}

/// The six planes of a box, exactly (each coefficient is ±1, 0 or a corner
/// value), in the order −x, +x, −y, +y, −z, +z.
fn box_planes(min: [f32; 3], max: [f32; 3]) -> Vec<[f32; 4]> {
    let mut out = Vec::with_capacity(6);
    for i in 0..3 {
        let mut lo = [0.0; 4];
        lo[i] = -1.0;
        lo[3] = min[i];
        let mut hi = [0.0; 4];
        hi[i] = 1.0;
        hi[3] = -max[i];
        out.push(lo);
        out.push(hi);
    }
    out
}

impl Scene {
    /// The result's membership given every leaf's (`inside[i]` for leaf i),
    /// by running the postfix program.
    ///
    /// # Panics
    ///
    /// If the program is malformed (stack underflow, or not one value left)
    /// or names a leaf out of range.
    pub fn evaluate(&self, inside: &[bool]) -> bool {
        let mut stack: Vec<bool> = Vec::with_capacity(self.steps.len());
        for step in &self.steps {
            if let Step::Leaf(i) = step {
                stack.push(inside[*i]);
                continue;
            }
            let b = stack.pop().expect("malformed CSG program");
            let a = stack.pop().expect("malformed CSG program");
            stack.push(match step {
                Step::Union => a || b,
                Step::Intersection => a && b,
                _ => a && !b,
            });
        }
        assert_eq!(stack.len(), 1, "a CSG program leaves one value");
        stack[0]
    }

    /// Whether `point` is in the solid (each leaf closed; see the module
    /// documentation for the precision).
    pub fn contains(&self, point: [f64; 3]) -> bool {
        let inside: Vec<bool> = self.leaves.iter().map(|l| l.contains(point)).collect();
        self.evaluate(&inside)
    }

    /// Every crossing of every leaf's surface by the ray's line, sorted by t
    /// then leaf, with normals.
    pub fn leaf_crossings(&self, origin: [f32; 3], direction: [f32; 3]) -> Vec<LeafCrossing> {
        let mut all: Vec<LeafCrossing> = self
            .leaves
            .iter()
            .enumerate()
            .flat_map(|(i, l)| l.crossings(i, origin, direction))
            .collect();
        all.sort_by(|a, b| a.t.total_cmp(&b.t).then(a.leaf.cmp(&b.leaf)));
        all
    }

    /// Every crossing `(t, leaf)` of every leaf's surface by the ray's line
    /// (t the distance along the unit direction, within about 2u relative),
    /// sorted.
    pub fn crossings(&self, origin: [f32; 3], direction: [f32; 3]) -> Vec<(f64, usize)> {
        self.leaf_crossings(origin, direction)
            .into_iter()
            .map(|c| (c.t, c.leaf))
            .collect()
    }

    /// The ray's line classified: the distinct crossing t's, ascending, and
    /// the result's membership on the `n + 1` intervals they bound.
    fn classify(&self, ray: &RefRay, crossings: &[LeafCrossing]) -> (Vec<f64>, Vec<Vec<bool>>) {
        let mut ts: Vec<f64> = crossings.iter().map(|c| c.t).collect();
        ts.dedup();
        let pad = match (ts.first(), ts.last()) {
            (Some(a), Some(b)) => (b - a).max(1.0),
            _ => 1.0,
        };
        let mut mids = Vec::with_capacity(ts.len() + 1);
        mids.push(ts.first().map_or(0.0, |t| t - pad));
        mids.extend(ts.windows(2).map(|w| 0.5 * (w[0] + w[1])));
        if let Some(t) = ts.last() {
            mids.push(t + pad);
        }
        let leaf_inside = mids
            .iter()
            .map(|&m| {
                let p = ray.at(m);
                self.leaves.iter().map(|l| l.contains(p)).collect()
            })
            .collect();
        (ts, leaf_inside)
    }

    /// Every boundary of the result along the ray's whole line, ascending:
    /// each distinct crossing where the result's membership changes, with
    /// the chosen leaf's normal oriented out of the result (the tie rule of
    /// the module documentation).
    pub fn boundaries(&self, origin: [f32; 3], direction: [f32; 3]) -> Vec<RefHit> {
        let Some(ray) = RefRay::from_f32(origin, direction) else {
            return Vec::new();
        };
        let crossings = self.leaf_crossings(origin, direction);
        let (ts, leaf_inside) = self.classify(&ray, &crossings);
        let result: Vec<bool> = leaf_inside.iter().map(|m| self.evaluate(m)).collect();
        let mut out = Vec::new();
        for (k, &t) in ts.iter().enumerate() {
            if result[k] == result[k + 1] {
                continue;
            }
            let entering = result[k + 1];
            let here: Vec<&LeafCrossing> = crossings.iter().filter(|c| c.t == t).collect();
            // A leaf both entered and left at t (a touch) changes nothing.
            let moving: Vec<&LeafCrossing> = here
                .iter()
                .copied()
                .filter(|c| {
                    !here
                        .iter()
                        .any(|d| d.leaf == c.leaf && d.entering != c.entering)
                })
                .collect();
            let pool = if moving.is_empty() { &here } else { &moving };
            let chosen = pool
                .iter()
                .find(|c| c.entering == entering)
                .or_else(|| pool.first())
                .expect("a boundary has a crossing");
            let normal = if chosen.entering == entering {
                chosen.normal
            } else {
                chosen.normal.map(|x| -x)
            };
            out.push(RefHit {
                t,
                normal,
                entering,
            });
        }
        out
    }

    /// The first boundary of the result with `t_min < t < t_max` (open
    /// range): t within about 2u relative of the exact crossing of the f32
    /// leaves, the normal of unit length pointing out of the result,
    /// `entering` if the ray goes from outside to inside there. `None` if
    /// there is none, or for an invalid ray.
    pub fn closest(
        &self,
        origin: [f32; 3],
        direction: [f32; 3],
        t_min: f64,
        t_max: f64,
    ) -> Option<RefHit> {
        self.boundaries(origin, direction)
            .into_iter()
            .find(|h| t_min < h.t && h.t < t_max)
    }

    /// Whether the point at distance `t` along the ray (`origin + t·dir`,
    /// the unit direction, each component rounded once) is in the solid;
    /// false for an invalid ray.
    pub fn inside(&self, origin: [f32; 3], direction: [f32; 3], t: f64) -> bool {
        RefRay::from_f32(origin, direction).is_some_and(|ray| self.contains(ray.at(t)))
    }

    /// The solid's axis-aligned bound (union: the hull; intersection: the
    /// overlap; difference: the left operand's), infinite where unbounded.
    pub fn bound(&self) -> ([f64; 3], [f64; 3]) {
        let mut stack: Vec<([f64; 3], [f64; 3])> = Vec::new();
        for step in &self.steps {
            if let Step::Leaf(i) = step {
                stack.push(self.leaves[*i].bound());
                continue;
            }
            let b = stack.pop().expect("malformed CSG program");
            let a = stack.pop().expect("malformed CSG program");
            stack.push(match step {
                Step::Union => (
                    [0, 1, 2].map(|i| a.0[i].min(b.0[i])),
                    [0, 1, 2].map(|i| a.1[i].max(b.1[i])),
                ),
                Step::Intersection => (
                    [0, 1, 2].map(|i| a.0[i].max(b.0[i])),
                    [0, 1, 2].map(|i| a.1[i].min(b.1[i])),
                ),
                _ => a,
            });
        }
        stack.pop().expect("malformed CSG program")
    }

    /// The centre of [`Scene::bound`] and its half-diagonal (the scene's
    /// size r).
    pub fn centre_and_size(&self) -> ([f64; 3], f64) {
        let (lo, hi) = self.bound();
        let c = [0, 1, 2].map(|i| 0.5 * (lo[i] + hi[i]));
        let h = [0, 1, 2].map(|i| 0.5 * (hi[i] - lo[i]));
        (c, dot(h, h).sqrt())
    }

    /// Sample distances along the ray for the inside/outside bar, each an
    /// f32 value (so that the f32 side can query the same t): the midpoint of
    /// every interval between consecutive distinct crossings of t ≥ 0, plus
    /// `count` uniform t's over the part of the ray (t ≥ 0) inside the
    /// scene's bound, seeded by `seed`. Sorted; empty for an invalid ray.
    pub fn sample_ts(
        &self,
        origin: [f32; 3],
        direction: [f32; 3],
        count: usize,
        seed: u64,
    ) -> Vec<f64> {
        let Some(ray) = RefRay::from_f32(origin, direction) else {
            return Vec::new();
        };
        let mut ts: Vec<f64> = self
            .crossings(origin, direction)
            .into_iter()
            .map(|c| c.0)
            .collect();
        ts.dedup();
        let mut out: Vec<f64> = ts
            .windows(2)
            .map(|w| 0.5 * (w[0] + w[1]))
            .filter(|&t| t >= 0.0)
            .collect();
        // The ray's range inside the bound, by slabs in f64 (the range only
        // places samples; it need not be exact).
        let (lo, hi) = self.bound();
        let (mut a, mut b) = (0.0f64, f64::INFINITY);
        for i in 0..3 {
            if ray.dir[i] == 0.0 {
                if ray.origin[i] < lo[i] || ray.origin[i] > hi[i] {
                    b = -1.0;
                }
                continue;
            }
            let t0 = (lo[i] - ray.origin[i]) / ray.dir[i];
            let t1 = (hi[i] - ray.origin[i]) / ray.dir[i];
            a = a.max(t0.min(t1));
            b = b.min(t0.max(t1));
        }
        if a <= b && b.is_finite() {
            let mut rng = Pcg64::seed_from_u64(seed);
            out.extend((0..count).map(|_| a + (b - a) * rng.random::<f64>()));
        }
        let mut out: Vec<f64> = out.into_iter().map(|t| f64::from(t as f32)).collect();
        out.sort_by(f64::total_cmp);
        out
    }
}

/// The program `a op b` over two leaf indices.
fn pair(a: usize, b: usize, op: Step) -> Vec<Step> {
    vec![Step::Leaf(a), Step::Leaf(b), op]
}

fn sphere_at(c: [f64; 3], offset: [f64; 3], radius: f64) -> Leaf {
    Leaf::Sphere {
        centre: [0, 1, 2].map(|i| (c[i] + offset[i]) as f32),
        radius: radius as f32,
    }
}

fn box_at(c: [f64; 3], lo: [f64; 3], hi: [f64; 3]) -> Leaf {
    Leaf::Box {
        min: [0, 1, 2].map(|i| (c[i] + lo[i]) as f32),
        max: [0, 1, 2].map(|i| (c[i] + hi[i]) as f32),
    }
}

/// Half-spaces n·(x − c) + d ≤ 0 in f32: n rounded first, then the offset
/// computed in f64 from the rounded n and rounded once.
fn planes_at(c: [f64; 3], planes: &[[f64; 4]]) -> Leaf {
    Leaf::Planes(
        planes
            .iter()
            .map(|p| {
                let n = [p[0], p[1], p[2]].map(|x| f64::from(x as f32));
                [
                    n[0] as f32,
                    n[1] as f32,
                    n[2] as f32,
                    (p[3] - dot(n, c)) as f32,
                ]
            })
            .collect(),
    )
}

/// A prism along z: the k-gon of apothem `a` (one face normal along +x),
/// between z = −h and z = h, relative to its centre.
fn prism(k: usize, a: f64, h: f64) -> Vec<[f64; 4]> {
    let mut p: Vec<[f64; 4]> = (0..k)
        .map(|i| {
            let th = std::f64::consts::TAU * i as f64 / k as f64;
            [th.cos(), th.sin(), 0.0, -a]
        })
        .collect();
    p.push([0.0, 0.0, 1.0, -h]);
    p.push([0.0, 0.0, -1.0, -h]);
    p
}

/// A scene's leaves and program for a centre.
type Builder = fn([f64; 3]) -> (Vec<Leaf>, Vec<Step>);

/// `[−1, 1]³` minus the ball of radius 1.25 about the same centre: a cube
/// with its faces hollowed, eight corner pieces left.
fn box_minus_sphere(c: [f64; 3]) -> (Vec<Leaf>, Vec<Step>) {
    (
        vec![box_at(c, [-1.0; 3], [1.0; 3]), sphere_at(c, [0.0; 3], 1.25)],
        pair(0, 1, Step::Difference),
    )
}

/// The intersection of two unit balls with centres ±0.6 along x: a lens
/// from x = −0.4 to 0.4 about the centre.
fn lens(c: [f64; 3]) -> (Vec<Leaf>, Vec<Step>) {
    (
        vec![
            sphere_at(c, [-0.6, 0.0, 0.0], 1.0),
            sphere_at(c, [0.6, 0.0, 0.0], 1.0),
        ],
        pair(0, 1, Step::Intersection),
    )
}

/// A hexagonal prism (apothem 1, |z| ≤ 0.4) minus a 24-sided prism
/// (apothem 0.5, |z| ≤ 0.6) through it: 8 and 26 planes.
fn nut(c: [f64; 3]) -> (Vec<Leaf>, Vec<Step>) {
    (
        vec![
            planes_at(c, &prism(6, 1.0, 0.4)),
            planes_at(c, &prism(24, 0.5, 0.6)),
        ],
        pair(0, 1, Step::Difference),
    )
}

/// 17 leaves: four groups `(sphere ∪ box) ∖ (slab ∩ sphere)` at the corners
/// of a square, united in a balanced tree, the whole intersected with a
/// half-space that cuts a corner off.
fn deep(c: [f64; 3]) -> (Vec<Leaf>, Vec<Step>) {
    let mut leaves = Vec::new();
    let mut steps = Vec::new();
    for (g, (x, y)) in [(-0.5, -0.5), (0.5, -0.5), (-0.5, 0.5), (0.5, 0.5)]
        .into_iter()
        .enumerate()
    {
        let p = [c[0] + x, c[1] + y, c[2] + 0.25 * g as f64 - 0.375];
        let first = leaves.len();
        leaves.push(sphere_at(p, [0.0; 3], 0.5));
        leaves.push(box_at(p, [-0.1, -0.4, -0.3], [0.6, 0.3, 0.4]));
        leaves.push(planes_at(
            p,
            &[[0.0, 0.0, 1.0, -0.15], [0.0, 0.0, -1.0, -0.15]],
        ));
        leaves.push(sphere_at(p, [0.0, 0.3, 0.0], 0.45));
        steps.extend([
            Step::Leaf(first),
            Step::Leaf(first + 1),
            Step::Union,
            Step::Leaf(first + 2),
            Step::Leaf(first + 3),
            Step::Intersection,
            Step::Difference,
        ]);
        // Balance: unite groups pairwise, then the pairs.
        if g % 2 == 1 {
            steps.push(Step::Union);
        }
        if g == 3 {
            steps.push(Step::Union);
        }
    }
    let s = 1.0 / 3f64.sqrt();
    leaves.push(planes_at(c, &[[s, s, s, -0.9]]));
    steps.extend([Step::Leaf(16), Step::Intersection]);
    (leaves, steps)
}

/// Coincident faces: `[−1, 1]³` minus `[0, 1] × [−½, ½] × [−1, 1]`, which
/// shares parts of the faces x = 1 and z = ±1 (a notch, no sheet left).
fn box_minus_box_face(c: [f64; 3]) -> (Vec<Leaf>, Vec<Step>) {
    (
        vec![
            box_at(c, [-1.0; 3], [1.0; 3]),
            box_at(c, [0.0, -0.5, -1.0], [1.0, 0.5, 1.0]),
        ],
        pair(0, 1, Step::Difference),
    )
}

/// Coincident faces: `[−1, 0] × [−1, 1]²` ∪ `[0, 1] × [−1, 1]²`, sharing
/// the face x = 0 (the union is `[−1, 1]³`).
fn union_boxes_face(c: [f64; 3]) -> (Vec<Leaf>, Vec<Step>) {
    (
        vec![
            box_at(c, [-1.0; 3], [0.0, 1.0, 1.0]),
            box_at(c, [0.0, -1.0, -1.0], [1.0; 3]),
        ],
        pair(0, 1, Step::Union),
    )
}

/// Balls of radius ½ at ∓½ along x, united: they touch at the centre.
fn touching_spheres(c: [f64; 3]) -> (Vec<Leaf>, Vec<Step>) {
    (
        vec![
            sphere_at(c, [-0.5, 0.0, 0.0], 0.5),
            sphere_at(c, [0.5, 0.0, 0.0], 0.5),
        ],
        pair(0, 1, Step::Union),
    )
}

/// Coincident faces: `[−1, 1]³ ∩ [0, 1] × [−2, 2]²`, sharing the face
/// x = 1 (the result is `[0, 1] × [−1, 1]²`).
fn intersect_boxes_face(c: [f64; 3]) -> (Vec<Leaf>, Vec<Step>) {
    (
        vec![
            box_at(c, [-1.0; 3], [1.0; 3]),
            box_at(c, [0.0, -2.0, -2.0], [1.0, 2.0, 2.0]),
        ],
        pair(0, 1, Step::Intersection),
    )
}

/// The scenes: (name near the origin, name far from it, builder).
const BUILDERS: [(&str, &str, Builder); 8] = [
    ("box_minus_sphere", "far_box_minus_sphere", box_minus_sphere),
    ("lens", "far_lens", lens),
    ("nut", "far_nut", nut),
    ("deep", "far_deep", deep),
    (
        "box_minus_box_face",
        "far_box_minus_box_face",
        box_minus_box_face,
    ),
    ("union_boxes_face", "far_union_boxes_face", union_boxes_face),
    ("touching_spheres", "far_touching_spheres", touching_spheres),
    (
        "intersect_boxes_face",
        "far_intersect_boxes_face",
        intersect_boxes_face,
    ),
];

/// The near centre: dyadic, so that boxes and sphere centres at dyadic
/// offsets stay exact in f32 (coincident faces stay coincident).
const NEAR: [f64; 3] = [0.75, -1.5, 2.25];
/// The far centre, at about 10³ (as polyhedron's `far_from_origin`), so
/// that every level cancels; also dyadic.
const FAR: [f64; 3] = [1000.5, -750.25, 625.75];

/// The test scenes, all of size r of about 1 to 2 (see
/// [`Scene::centre_and_size`]): the eight of the issue centred at
/// (0.75, −1.5, 2.25), then the same eight centred at about 10³
/// (`far_*`). Deterministic; [`CsgCase::scene`] indexes this list.
///
/// Leaf counts: `box_minus_sphere` 2, `lens` 2, `nut` 2 (8 and 26 planes),
/// `deep` 17, and the coincident-face scenes `box_minus_box_face`,
/// `union_boxes_face`, `touching_spheres`, `intersect_boxes_face` 2 each.
///
/// Conditioning (±2-ULP test, 100 rays of [`csg_cases`] each): the near
/// scenes are mostly well-conditioned at D/r = 10² and 10⁴ (0–6 %, 16 % for
/// `box_minus_box_face`, whose notch edges many rays graze), 7–39 % at
/// D/r = 1 (rays starting inside, near faces) and 30–90 % at 10⁶ (2 ULPs of
/// an origin at 10⁶ move it by 0.12, a tenth of the scene). The `far_*`
/// scenes, at 10³, are mostly ill-conditioned below D/r = 10⁴ (2 ULPs of a
/// level near 10³ move a face by 10⁻⁴, more than 16 ULPs of a t of 10²).
pub fn scenes() -> &'static [Scene] {
    static SCENES: OnceLock<Vec<Scene>> = OnceLock::new();
    SCENES.get_or_init(|| {
        let near = BUILDERS.iter().map(|&(name, _, b)| (name, b(NEAR)));
        let far = BUILDERS.iter().map(|&(_, name, b)| (name, b(FAR)));
        near.chain(far)
            .map(|(name, (leaves, steps))| Scene {
                name,
                leaves,
                steps,
            })
            .collect()
    })
}

/// The index in [`scenes`] of the scene named `name`.
pub fn scene_index(name: &str) -> Option<usize> {
    scenes().iter().position(|s| s.name == name)
}

/// A ray and a scene of [`scenes`] (with its leaves' values, which the
/// conditioning test perturbs), as the f32 values a user passes.
#[derive(Clone, Debug, PartialEq)]
pub struct CsgCase {
    /// The index of the scene in [`scenes`]: its program and leaf kinds.
    pub scene: usize,
    /// The ray's origin.
    pub origin: [f32; 3],
    /// The ray's direction (nonzero, not normalised).
    pub direction: [f32; 3],
    /// The leaves (of the scene's kinds, possibly perturbed values).
    pub leaves: Vec<Leaf>,
}

impl CsgCase {
    /// The scene with this case's leaves.
    pub fn solid(&self) -> Scene {
        let base = &scenes()[self.scene];
        Scene {
            name: base.name,
            leaves: self.leaves.clone(),
            steps: base.steps.clone(),
        }
    }
}

impl Case for CsgCase {
    /// Origin, direction, every leaf's [`Leaf::values`] in order, then the
    /// scene index as an f32 (read back rounded to the nearest integer, so a
    /// ±2-ULP perturbation leaves the structure alone).
    fn inputs(&self) -> Vec<f32> {
        let mut v = Vec::new();
        v.extend_from_slice(&self.origin);
        v.extend_from_slice(&self.direction);
        for l in &self.leaves {
            v.extend(l.values());
        }
        v.push(self.scene as f32);
        v
    }
    /// # Panics
    ///
    /// If the length does not match the scene named by the last input.
    fn from_inputs(inputs: &[f32]) -> Self {
        let scene = inputs.last().expect("a CSG case has inputs").round() as usize;
        let base = &scenes()[scene];
        let mut at = 6;
        let leaves = base
            .leaves
            .iter()
            .map(|l| {
                let (leaf, used) = l.with_values(&inputs[at..]);
                at += used;
                leaf
            })
            .collect();
        assert_eq!(
            at + 1,
            inputs.len(),
            "CSG case inputs do not fit scene {scene}"
        );
        CsgCase {
            scene,
            origin: [inputs[0], inputs[1], inputs[2]],
            direction: [inputs[3], inputs[4], inputs[5]],
            leaves,
        }
    }
    fn reference(&self, t_min: f64, t_max: f64) -> Option<RefHit> {
        self.solid()
            .closest(self.origin, self.direction, t_min, t_max)
    }
}

/// Uniform on the unit sphere, by rejection from the cube.
fn unit_vector(rng: &mut Pcg64) -> [f64; 3] {
    loop {
        let p: [f64; 3] = [(); 3].map(|_| rng.random_range(-1.0..1.0));
        let l2 = dot(p, p);
        if (1e-4..=1.0).contains(&l2) {
            return p.map(|x| x / l2.sqrt());
        }
    }
}

fn cases(scene: usize, scale: f64, spread: f64, count: usize, seed: u64) -> Vec<CsgCase> {
    let s = &scenes()[scene];
    let (c, r) = s.centre_and_size();
    let (lo, hi) = s.bound();
    let mut rng = Pcg64::seed_from_u64(seed);
    (0..count)
        .map(|_| loop {
            let distance = scale * r * (1.0 + rng.random::<f64>());
            let w = unit_vector(&mut rng);
            let origin = [0, 1, 2].map(|i| (c[i] + distance * w[i]) as f32);
            let target = [0, 1, 2].map(|i| {
                let h = 0.5 * (hi[i] - lo[i]) * spread;
                (c[i] + h * rng.random_range(-1.0..1.0)) as f32
            });
            let direction = [0, 1, 2].map(|i| target[i] - origin[i]);
            if direction.iter().any(|&x| x != 0.0) {
                break CsgCase {
                    scene,
                    origin,
                    direction,
                    leaves: s.leaves.clone(),
                };
            }
        })
        .collect()
}

/// Rays toward scene `scene` of [`scenes`] at distance-to-size ratio
/// `scale` (the report uses 1, 10², 10⁴, 10⁶): origin at distance
/// `scale·r·(1 + u)` from the bound's centre (r its half-diagonal) in a
/// uniform direction (every octant; at scale 1 it may start inside), aimed
/// at a uniform point of the bound; direction `target − origin` in f32.
/// Most rays hit, depending on how much of the bound the solid fills.
pub fn csg_cases(scene: usize, scale: f64, count: usize, seed: u64) -> Vec<CsgCase> {
    cases(scene, scale, 1.0, count, seed)
}

/// As [`csg_cases`] but aimed at a uniform point of the bound grown 10×
/// about its centre: most rays miss (for the bounding bar).
pub fn csg_miss_cases(scene: usize, scale: f64, count: usize, seed: u64) -> Vec<CsgCase> {
    cases(scene, scale, 10.0, count, seed)
}

/// One sample of the inside/outside bar.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InsideSample {
    /// The distance along the ray (an f32 value).
    pub t: f64,
    /// Whether the point at t is in the solid ([`Scene::inside`]).
    pub inside: bool,
    /// Whether the answer is fragile: t lies within
    /// [`THRESHOLD_ULPS`] f32 ULPs of t of a leaf crossing, or moving every
    /// input by ±[`PERTURBATION_ULPS`] ULPs (in [`PERTURBATIONS`] random
    /// trials) flips it.
    pub ill_conditioned: bool,
}

/// The inside/outside samples of one case ([`Scene::sample_ts`] with
/// `count` uniform ones), each with its conditioning; deterministic for a
/// given `seed`.
pub fn inside_samples(case: &CsgCase, count: usize, seed: u64) -> Vec<InsideSample> {
    let solid = case.solid();
    let crossings = solid.crossings(case.origin, case.direction);
    let inputs = case.inputs();
    solid
        .sample_ts(case.origin, case.direction, count, seed)
        .into_iter()
        .enumerate()
        .map(|(k, t)| {
            let inside = solid.inside(case.origin, case.direction, t);
            let near = crossings
                .iter()
                .any(|&(tc, _)| (tc - t).abs() <= THRESHOLD_ULPS * f32_spacing(t));
            let query = |v: &[f32]| {
                let c = CsgCase::from_inputs(v);
                c.solid().inside(c.origin, c.direction, t).then_some(1.0)
            };
            let ill_conditioned = near
                || is_fragile(
                    &inputs,
                    PERTURBATIONS,
                    PERTURBATION_ULPS,
                    seed.wrapping_add(k as u64),
                    query,
                );
            InsideSample {
                t,
                inside,
                ill_conditioned,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::measure::truths;

    fn scene(name: &str) -> &'static Scene {
        &scenes()[scene_index(name).unwrap()]
    }

    /// The origin `NEAR + offset` in f32 (exact for dyadic offsets).
    fn at(offset: [f64; 3]) -> [f32; 3] {
        [0, 1, 2].map(|i| (NEAR[i] + offset[i]) as f32)
    }

    fn ts(hits: &[RefHit]) -> Vec<(f64, bool)> {
        hits.iter().map(|h| (h.t, h.entering)).collect()
    }

    #[test]
    fn box_minus_sphere_along_axes() {
        let s = scene("box_minus_sphere");
        // Along x through the centre: the ball covers the whole chord of the
        // box (1.25 > 1), so nothing is hit.
        assert!(s
            .boundaries(at([-4.0, 0.0, 0.0]), [1.0, 0.0, 0.0])
            .is_empty());
        // Along x at y = z = 0.9 (outside the ball: 0.81·2 + x² > 1.5625
        // for x² > −0.0575, always): the whole box chord, t = 3 and 5.
        let b = s.boundaries(at([-4.0, 0.9, 0.9]), [2.0, 0.0, 0.0]);
        assert_eq!(ts(&b), vec![(3.0, true), (5.0, false)]);
        assert_eq!(b[0].normal, [-1.0, 0.0, 0.0]);
        // At y = 0.9, z = 0: the ball spans |x| ≤ √(1.5625 − 0.81) = √0.7525;
        // the box is left there and re-entered.
        // y is the f32 value nearest −1.5 + 0.9, so use it exactly.
        let dy = f64::from(at([0.0, 0.9, 0.0])[1]) - NEAR[1];
        let h = (1.5625 - dy * dy).sqrt();
        let o = at([-4.0, 0.9, 0.0]);
        let b = s.boundaries(o, [1.0, 0.0, 0.0]);
        assert_eq!(b.len(), 4);
        assert_eq!((b[0].t, b[0].entering), (3.0, true));
        assert!((b[1].t - (4.0 - h)).abs() < 4e-15 && !b[1].entering);
        assert!((b[2].t - (4.0 + h)).abs() < 4e-15 && b[2].entering);
        assert_eq!((b[3].t, b[3].entering), (5.0, false));
        // Leaving the result into the ball: the normal points into the ball
        // (out of the result), towards +x.
        let n = b[1].normal;
        assert!(n[0] > 0.0 && (dot(n, n) - 1.0).abs() < 1e-15);
        assert!((n[0] - h / 1.25).abs() < 1e-15 && (n[1] + dy / 1.25).abs() < 1e-15);
        // closest respects the open range.
        assert_eq!(s.closest(o, [1.0, 0.0, 0.0], 3.0, 10.0).unwrap().t, b[1].t);
        assert!(s.closest(o, [1.0, 0.0, 0.0], 5.0, 10.0).is_none());
    }

    #[test]
    fn lens_along_its_axis() {
        let s = scene("lens");
        // The centres' x are the f32 values nearest 0.75 ∓ 0.6: exact here.
        let x0 = f64::from(at([-0.6, 0.0, 0.0])[0]);
        let x1 = f64::from(at([0.6, 0.0, 0.0])[0]);
        let ox = f64::from(at([-3.0, 0.0, 0.0])[0]);
        let b = s.boundaries(at([-3.0, 0.0, 0.0]), [1.0, 0.0, 0.0]);
        let (t0, t1) = (x1 - 1.0 - ox, x0 + 1.0 - ox);
        assert!((t0 - 2.6).abs() < 1e-7 && (t1 - 3.4).abs() < 1e-7);
        assert_eq!(ts(&b), vec![(t0, true), (t1, false)]);
        assert_eq!(b[0].normal, [-1.0, 0.0, 0.0]);
        assert_eq!(b[1].normal, [1.0, 0.0, 0.0]);
        // The entry is through the +0.6 ball (leaf 1), the exit the −0.6 one.
        let c = s.crossings(at([-3.0, 0.0, 0.0]), [1.0, 0.0, 0.0]);
        assert_eq!(c.len(), 4);
        assert_eq!((c[1], c[2]), ((t0, 1), (t1, 0)));
        // Across it at the centre, along y: the shorter of the balls'
        // chords, |y| ≤ √(1 − dx²) ≈ 0.8.
        let dx = (NEAR[0] - x0).max(x1 - NEAR[0]);
        let h = (1.0 - dx * dx).sqrt();
        let b = s.boundaries(at([0.0, -2.0, 0.0]), [0.0, 1.0, 0.0]);
        assert!((b[0].t - (2.0 - h)).abs() < 4e-16 && (b[1].t - (2.0 + h)).abs() < 8e-16);
    }

    #[test]
    fn nut_has_a_hole() {
        let s = scene("nut");
        assert_eq!(s.leaves.len(), 2);
        // Along x through the centre: the hexagon (apothem 1, a face normal
        // along x) and the 24-gon (apothem 0.5, likewise) give x = ±1, ±0.5.
        let b = s.boundaries(at([-3.0, 0.0, 0.0]), [1.0, 0.0, 0.0]);
        let want = [(2.0, true), (2.5, false), (3.5, true), (4.0, false)];
        assert_eq!(b.len(), 4);
        for (h, w) in b.iter().zip(want) {
            assert!((h.t - w.0).abs() < 1e-6 && h.entering == w.1, "{h:?}");
        }
        // Leaving into the hole: normal along +x (out of the result).
        assert!(b[1].normal[0] > 0.999);
        // Down the axis: through the hole, no hit.
        assert!(s
            .boundaries(at([0.0, 0.0, -3.0]), [0.0, 0.0, 1.0])
            .is_empty());
        // Down through the body: the caps at z = ±0.4.
        let b = s.boundaries(at([0.75, 0.0, -3.0]), [0.0, 0.0, 1.0]);
        assert!((b[0].t - 2.6).abs() < 1e-6 && (b[1].t - 3.4).abs() < 1e-6);
        assert_eq!(b[0].normal, [0.0, 0.0, -1.0]);
    }

    #[test]
    fn deep_tree_is_deep_and_consistent() {
        let s = scene("deep");
        assert!(s.leaves.len() >= 16);
        for op in [Step::Union, Step::Intersection, Step::Difference] {
            assert!(s.steps.contains(&op));
        }
        // Every boundary alternates and agrees with point classification
        // just either side of it.
        let mut seen = 0;
        for case in csg_cases(scene_index("deep").unwrap(), 1.0, 200, 4) {
            let b = s.boundaries(case.origin, case.direction);
            seen += b.len();
            for w in b.windows(2) {
                assert!(w[0].t < w[1].t && w[0].entering != w[1].entering);
            }
            for h in &b {
                let eps = 1e-9 * (1.0 + h.t.abs());
                assert_eq!(s.inside(case.origin, case.direction, h.t + eps), h.entering);
                assert_eq!(
                    s.inside(case.origin, case.direction, h.t - eps),
                    !h.entering
                );
            }
        }
        assert!(seen > 200);
    }

    #[test]
    fn coincident_box_minus_box_leaves_no_sheet() {
        let s = scene("box_minus_box_face");
        // Along x at the centre: in at x = −1, out into the notch at x = 0;
        // the shared face x = 1 is no boundary.
        let b = s.boundaries(at([-3.0, 0.0, 0.0]), [1.0, 0.0, 0.0]);
        assert_eq!(ts(&b), vec![(2.0, true), (3.0, false)]);
        // Out into the notch: the notch box's entry normal −x, negated.
        assert_eq!(b[1].normal, [1.0, 0.0, 0.0]);
        // Along z through the notch: both boxes entered and left at the same
        // t, so no zero-length span and no hit.
        assert!(s
            .boundaries(at([0.5, 0.0, -3.0]), [0.0, 0.0, 1.0])
            .is_empty());
        assert_eq!(s.crossings(at([0.5, 0.0, -3.0]), [0.0, 0.0, 1.0]).len(), 4);
    }

    #[test]
    fn coincident_union_and_intersection() {
        let s = scene("union_boxes_face");
        let b = s.boundaries(at([-3.0, 0.5, 0.5]), [1.0, 0.0, 0.0]);
        assert_eq!(ts(&b), vec![(2.0, true), (4.0, false)]);
        // Intersection sharing x = 1: both boxes leave at t = 4; the tie
        // goes to leaf 0 (lowest index going the result's way).
        let s = scene("intersect_boxes_face");
        let o = at([-3.0, 0.5, 0.5]);
        let b = s.boundaries(o, [1.0, 0.0, 0.0]);
        assert_eq!(ts(&b), vec![(3.0, true), (4.0, false)]);
        let c = s.crossings(o, [1.0, 0.0, 0.0]);
        assert_eq!(&c[2..], &[(4.0, 0), (4.0, 1)]);
        assert_eq!(b[1].normal, [1.0, 0.0, 0.0]);
    }

    #[test]
    fn touching_spheres_are_one_span_through_the_touch() {
        let s = scene("touching_spheres");
        // Along x through the touching point: the first ball is left and
        // the second entered at the same t (exactly, here), inside on both
        // sides: one span [2, 4], the touch is no boundary.
        let o = at([-3.0, 0.0, 0.0]);
        assert_eq!(s.crossings(o, [1.0, 0.0, 0.0])[1..3], [(3.0, 0), (3.0, 1)]);
        let b = s.boundaries(o, [1.0, 0.0, 0.0]);
        assert_eq!(ts(&b), vec![(2.0, true), (4.0, false)]);
        // Along y through the touching point: tangent to both, a point of
        // zero length: no hit.
        assert!(s
            .boundaries(at([0.0, -3.0, 0.0]), [0.0, 1.0, 0.0])
            .is_empty());
        assert!(s.inside(at([0.0, -3.0, 0.0]), [0.0, 1.0, 0.0], 3.0));
    }

    #[test]
    fn sampler_on_a_known_ray() {
        let s = scene("box_minus_box_face");
        let (o, d) = (at([-3.0, 0.0, 0.0]), [1.0, 0.0, 0.0]);
        let t = s.sample_ts(o, d, 100, 7);
        // Midpoints 2.5 and 3.5, plus 100 uniform in the bound, [2, 4].
        assert_eq!(t.len(), 102);
        assert!(t.contains(&2.5) && t.contains(&3.5));
        assert!(t.iter().all(|&t| (2.0..=4.0).contains(&t)));
        for &t in &t {
            assert_eq!(s.inside(o, d, t), t < 3.0, "t = {t}");
        }
        let case = CsgCase {
            scene: scene_index("box_minus_box_face").unwrap(),
            origin: o,
            direction: d,
            leaves: s.leaves.clone(),
        };
        let samples = inside_samples(&case, 20, 3);
        assert!(samples.iter().filter(|x| !x.ill_conditioned).count() >= 18);
        assert!(samples.iter().all(|x| x.inside == (x.t < 3.0)));
    }

    #[test]
    fn cases_round_trip_and_mostly_hit() {
        for (i, s) in scenes().iter().enumerate() {
            for scale in [1.0, 1e2, 1e4, 1e6] {
                let cases = csg_cases(i, scale, 64, 9);
                for c in &cases {
                    assert_eq!(&CsgCase::from_inputs(&c.inputs()), c);
                }
                let hits = cases
                    .iter()
                    .filter(|c| c.reference(0.0, f64::INFINITY).is_some())
                    .count();
                let misses = csg_miss_cases(i, scale, 64, 9)
                    .iter()
                    .filter(|c| c.reference(0.0, f64::INFINITY).is_none())
                    .count();
                assert!(hits >= 16, "{} at {scale}: {hits} hits", s.name);
                assert!(misses >= 32, "{} at {scale}: {misses} misses", s.name);
            }
        }
    }

    #[test]
    fn perturbed_inputs_keep_the_structure_and_few_are_fragile() {
        // Near the origin few rays are fragile; far from it (levels of
        // about 10³ perturbed by 2 ULPs) the plane leaves move by more
        // than 16 ULPs of t unless t is large.
        for (name, scale) in [
            ("nut", 1e2),
            ("deep", 1.0),
            ("far_nut", 1e4),
            ("far_lens", 1e4),
        ] {
            let cases = csg_cases(scene_index(name).unwrap(), scale, 40, 2);
            let t = truths(&cases, 5);
            let ill = t.iter().filter(|t| t.ill_conditioned).count();
            assert!(ill <= 8, "{name} at {scale}: {ill} of 40 ill-conditioned");
        }
        let i = scene_index("far_nut").unwrap();
        let cases = csg_cases(i, 1e2, 1, 2);
        let mut v = cases[0].inputs();
        let n = v.len();
        v[n - 1] = crate::ulp::step_f32(v[n - 1], 2);
        assert_eq!(CsgCase::from_inputs(&v).scene, i);
    }

    #[test]
    fn coincident_scenes_equal_their_single_box() {
        // The union and the intersection are single boxes with the leaves'
        // own f32 faces, so every closest hit must match the box reference.
        for (name, lo, hi) in [
            ("union_boxes_face", [-1.0; 3], [1.0; 3]),
            ("intersect_boxes_face", [0.0, -1.0, -1.0], [1.0; 3]),
            ("far_union_boxes_face", [-1.0; 3], [1.0; 3]),
        ] {
            let i = scene_index(name).unwrap();
            let c = if name.starts_with("far") { FAR } else { NEAR };
            let min = [0, 1, 2].map(|k| (c[k] + lo[k]) as f32);
            let max = [0, 1, 2].map(|k| (c[k] + hi[k]) as f32);
            for scale in [1.0, 1e2, 1e4] {
                for case in csg_cases(i, scale, 200, 21) {
                    let got = case.reference(0.0, f64::INFINITY);
                    let want = boxes::closest_hit(
                        case.origin,
                        case.direction,
                        min,
                        max,
                        0.0,
                        f64::INFINITY,
                    );
                    match (got, want) {
                        (None, None) => {}
                        (Some(g), Some(w)) => {
                            assert!((g.t - w.t).abs() <= 2e-16 * w.t, "{name}: {g:?} {w:?}");
                            assert_eq!(
                                (g.entering, g.normal),
                                (w.entering, w.normal),
                                "{name}: {case:?}"
                            );
                        }
                        _ => panic!("{name} at {scale}: {got:?} against {want:?} for {case:?}"),
                    }
                }
            }
        }
    }

    /// The result's boundaries for two convex leaves by interval
    /// arithmetic on their spans (independent of the classification).
    fn two_leaf_boundaries(
        a: Option<(f64, f64)>,
        b: Option<(f64, f64)>,
        op: Step,
    ) -> Vec<(f64, bool)> {
        let mut ends: Vec<f64> = a.into_iter().chain(b).flat_map(|(x, y)| [x, y]).collect();
        ends.sort_by(f64::total_cmp);
        ends.dedup();
        let within = |s: Option<(f64, f64)>, t: f64| s.is_some_and(|(x, y)| x < t && t < y);
        let member = |t: f64| {
            let (p, q) = (within(a, t), within(b, t));
            match op {
                Step::Union => p || q,
                Step::Intersection => p && q,
                _ => p && !q,
            }
        };
        let mut out = Vec::new();
        for (k, &t) in ends.iter().enumerate() {
            let before = if k == 0 {
                t - 1.0
            } else {
                0.5 * (ends[k - 1] + t)
            };
            let after = ends.get(k + 1).map_or(t + 1.0, |&u| 0.5 * (t + u));
            if member(before) != member(after) {
                out.push((t, member(after)));
            }
        }
        out
    }

    #[test]
    fn two_leaf_scenes_agree_with_span_arithmetic() {
        let span = |l: &Leaf, o: [f32; 3], d: [f32; 3]| {
            let c = l.crossings(0, o, d);
            (c.len() == 2).then(|| (c[0].t, c[1].t))
        };
        let mut compared = 0;
        for name in [
            "box_minus_sphere",
            "lens",
            "nut",
            "touching_spheres",
            "far_lens",
            "far_box_minus_sphere",
        ] {
            let i = scene_index(name).unwrap();
            let s = &scenes()[i];
            for scale in [1.0, 1e2, 1e4] {
                for case in csg_cases(i, scale, 300, 8) {
                    let (o, d) = (case.origin, case.direction);
                    // Skip rays whose crossings of different leaves nearly
                    // coincide: there the classification of a midpoint is
                    // fragile by design (ill-conditioned rays).
                    let c = s.crossings(o, d);
                    let close = c.windows(2).any(|w| {
                        w[0].1 != w[1].1 && (w[1].0 - w[0].0).abs() <= 1e-9 * (1.0 + w[0].0.abs())
                    });
                    if close {
                        continue;
                    }
                    let want = two_leaf_boundaries(
                        span(&s.leaves[0], o, d),
                        span(&s.leaves[1], o, d),
                        s.steps[2],
                    );
                    let got: Vec<(f64, bool)> = s
                        .boundaries(o, d)
                        .iter()
                        .map(|h| (h.t, h.entering))
                        .collect();
                    assert_eq!(got, want, "{name} at {scale}: {case:?}");
                    compared += 1;
                }
            }
        }
        assert!(compared > 5000);
    }
}
