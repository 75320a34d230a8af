//! The CSG family: [`QUERIES`] rays against four fixed CSG programs
//! ([`SCENES`]), in four kinds taken in turn (query `i` is of kind
//! `KINDS[i % 4]`, against scene `SCENES[(i / 4) % 4]`, so every pair of
//! scene and kind has 64 queries).
//!
//! | scene | program | where, r |
//! |---|---|---|
//! | `bite` | a box minus a ball (a bite out of its top face) | the origin, 1 |
//! | `lens` | a ball ∩ a ball | (1024, −512, 2048), 1 |
//! | `tree` | `A B ∪ C ∪ D − E F ∩ − G H − ∪`: a bar with rounded ends, a slot through it, a half-ball dimple whose flat face lies in the bar's top face, a half-ball bump; 8 leaves, all three operators | 2⁻⁶ scale, r = 3·2⁻⁶ |
//! | `flush` | a box minus a box sharing three of its faces (a slot), minus a box sharing its top face from outside | (−320, 64, 128), 256 |
//!
//! | kind | what | answer |
//! |---|---|---|
//! | `aimed` | at a point inside the solid, D/r = 2 … 2²¹ | hit |
//! | `inside` | origin at a point inside the solid, any direction | the exit |
//! | `general` | any direction from D/r = 2 … 2⁸ | mostly miss |
//! | `parallel` | along an axis, at an inside point's level, or with one coordinate at a face plane of a leaf (coincident faces, tangent planes) or outside | part |
//!
//! The points inside come from boxes that lie inside each solid by
//! construction. Every program uses rayhit's default capacities
//! (`Csg<'static, 16>`: 4 span lists of 8), which none of these queries
//! overflows: the corpus test checks that no variant answers
//! [`rayhit::Full`], so the `spans` and `brute` digests would show one.
//!
//! The leaves are corpus-local [`Leaf`]s (a ball or a box as plain
//! numbers, so that a scene can be a constant and the program can borrow
//! it for `'static`); each query of a leaf builds the rayhit [`Sphere`] or
//! [`Aabb`] (a few comparisons) and asks it.

use crate::rng::{ray_or_axis, Rng};
use crate::{Answer, Family, Variant, SPAN_LIST_CAPACITY};
use rayhit::glam::Vec3;
use rayhit::{
    Aabb, Bounds, Csg, Full, Hit, Interval, Ray, Solid, SpanSink, Spans, Sphere, Step, Surface,
};

/// The number of CSG queries.
pub const QUERIES: u32 = 1024;

/// The query kinds, in the order they take turns.
pub const KINDS: [&str; 4] = ["aimed", "inside", "general", "parallel"];

/// The most steps of a scene's program.
pub const STEPS: usize = 16;

/// A scene's program, with rayhit's default capacities `D` and `N`.
pub type Program = Csg<'static, STEPS>;

/// The family's seed (the bytes of "csg").
const SEED: u64 = 0x0063_7367;

/// A leaf of the corpus's programs: a ball or a box, as numbers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Leaf {
    /// The ball of this centre and radius ([`Sphere`]).
    Ball(Vec3, f32),
    /// The box between these corners ([`Aabb`]).
    Cube(Vec3, Vec3),
}

impl Leaf {
    /// The rayhit sphere, if the leaf is a valid ball.
    fn ball(&self) -> Option<Sphere> {
        match *self {
            Leaf::Ball(centre, radius) => Sphere::new(centre, radius).ok(),
            Leaf::Cube(..) => None,
        }
    }

    /// The rayhit box, if the leaf is a valid box.
    fn cube(&self) -> Option<Aabb> {
        match *self {
            Leaf::Cube(min, max) => Aabb::new(min, max).ok(),
            Leaf::Ball(..) => None,
        }
    }

    /// Whether rayhit accepts the leaf (the corpus test checks every one).
    pub fn is_valid(&self) -> bool {
        self.ball().is_some() || self.cube().is_some()
    }
}

impl Surface for Leaf {
    fn closest_hit(&self, ray: &Ray, range: Interval) -> Option<Hit> {
        match self {
            Leaf::Ball(..) => self.ball()?.closest_hit(ray, range),
            Leaf::Cube(..) => self.cube()?.closest_hit(ray, range),
        }
    }

    fn any_hit(&self, ray: &Ray, range: Interval) -> bool {
        match self {
            Leaf::Ball(..) => self.ball().is_some_and(|s| s.any_hit(ray, range)),
            Leaf::Cube(..) => self.cube().is_some_and(|b| b.any_hit(ray, range)),
        }
    }

    fn bounds(&self) -> Bounds {
        let bounds = match self {
            Leaf::Ball(..) => self.ball().map(|s| s.bounds()),
            Leaf::Cube(..) => self.cube().map(|b| b.bounds()),
        };
        bounds.unwrap_or(Bounds::EVERYTHING)
    }
}

impl Solid for Leaf {
    fn spans<S: SpanSink + ?Sized>(
        &self,
        ray: &Ray,
        range: Interval,
        out: &mut S,
    ) -> Result<(), Full> {
        match self {
            Leaf::Ball(..) => match self.ball() {
                Some(s) => s.spans(ray, range, out),
                None => {
                    out.clear();
                    Ok(())
                }
            },
            Leaf::Cube(..) => match self.cube() {
                Some(b) => b.spans(ray, range, out),
                None => {
                    out.clear();
                    Ok(())
                }
            },
        }
    }

    fn spans_dyn(&self, ray: &Ray, range: Interval, out: &mut dyn SpanSink) -> Result<(), Full> {
        self.spans(ray, range, out)
    }
}

/// One fixed CSG scene.
pub struct Scene {
    /// Its name (the table in the module documentation).
    pub name: &'static str,
    /// Its postfix program.
    pub steps: &'static [Step<'static>],
    /// Its centre.
    pub centre: Vec3,
    /// Its size r: the solid lies within r of the centre in each coordinate.
    pub size: f32,
    /// Boxes (centre, half-size) that lie inside the solid.
    pub cores: &'static [(Vec3, Vec3)],
    /// Per axis, coordinates of leaves' face planes and tangent planes.
    pub levels: [&'static [f32]; 3],
}

/// `Vec3::new`, shorter.
const fn v(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::new(x, y, z)
}

// The bite: the cube [−1, 1]³ minus the ball of radius 3/4 at the middle
// of its top face.
const BITE_CUBE: Leaf = Leaf::Cube(v(-1.0, -1.0, -1.0), v(1.0, 1.0, 1.0));
const BITE_BALL: Leaf = Leaf::Ball(v(0.0, 0.0, 1.0), 0.75);

// The lens: two unit balls whose centres are 1 apart.
const LENS: Vec3 = v(1024.0, -512.0, 2048.0);
const LENS_A: Leaf = Leaf::Ball(v(LENS.x - 0.5, LENS.y, LENS.z), 1.0);
const LENS_B: Leaf = Leaf::Ball(v(LENS.x + 0.5, LENS.y, LENS.z), 1.0);

// The tree, in units of 2⁻⁶ about TREE (every coordinate exact).
const TREE: Vec3 = v(0.5, 0.25, -0.125);
const TREE_UNIT: f32 = 1.0 / 64.0;
const fn tree(x: f32, y: f32, z: f32) -> Vec3 {
    v(
        TREE.x + TREE_UNIT * x,
        TREE.y + TREE_UNIT * y,
        TREE.z + TREE_UNIT * z,
    )
}
/// The bar.
const TREE_A: Leaf = Leaf::Cube(tree(-2.0, -1.0, -1.0), tree(2.0, 1.0, 1.0));
/// Its rounded ends.
const TREE_B: Leaf = Leaf::Ball(tree(2.0, 0.0, 0.0), TREE_UNIT);
const TREE_C: Leaf = Leaf::Ball(tree(-2.0, 0.0, 0.0), TREE_UNIT);
/// The slot through it along y.
const TREE_D: Leaf = Leaf::Cube(tree(-0.5, -2.0, -0.25), tree(0.5, 2.0, 0.25));
/// The dimple: the lower half of a ball centred in the top face, its flat
/// face in the top face.
const TREE_E: Leaf = Leaf::Ball(tree(1.25, 0.0, 1.0), 0.75 * TREE_UNIT);
const TREE_F: Leaf = Leaf::Cube(tree(0.5, -2.0, -2.0), tree(2.0, 2.0, 1.0));
/// The bump: the lower half of a ball that sits half out of the top face.
const TREE_G: Leaf = Leaf::Ball(tree(-1.25, 0.0, 1.25), 0.5 * TREE_UNIT);
const TREE_H: Leaf = Leaf::Cube(tree(-2.0, -2.0, 1.25), tree(-0.5, 2.0, 2.0));

// The flush cuts, in units of 256 about FLUSH.
const FLUSH: Vec3 = v(-320.0, 64.0, 128.0);
const FLUSH_UNIT: f32 = 256.0;
const fn flush(x: f32, y: f32, z: f32) -> Vec3 {
    v(
        FLUSH.x + FLUSH_UNIT * x,
        FLUSH.y + FLUSH_UNIT * y,
        FLUSH.z + FLUSH_UNIT * z,
    )
}
const FLUSH_CUBE: Leaf = Leaf::Cube(flush(-1.0, -1.0, -1.0), flush(1.0, 1.0, 1.0));
/// The slot: shares the cube's +x face (in part) and both z faces.
const FLUSH_SLOT: Leaf = Leaf::Cube(flush(0.25, -0.5, -1.0), flush(1.0, 0.5, 1.0));
/// On the cube's top face, from outside.
const FLUSH_LID: Leaf = Leaf::Cube(flush(-1.0, -1.0, 1.0), flush(1.0, 1.0, 1.5));

/// The scenes, in the order the queries take them.
pub const SCENES: [Scene; 4] = [
    Scene {
        name: "bite",
        steps: &[
            Step::Leaf(&BITE_CUBE),
            Step::Leaf(&BITE_BALL),
            Step::Difference,
        ],
        centre: Vec3::ZERO,
        size: 1.0,
        // z ≤ 1/8: farther than 3/4 from the ball's centre.
        cores: &[(v(0.0, 0.0, -0.375), v(0.875, 0.875, 0.5))],
        levels: [&[-1.0, 1.0, 0.75], &[-1.0, 1.0, -0.75], &[-1.0, 1.0, 0.25]],
    },
    Scene {
        name: "lens",
        steps: &[Step::Leaf(&LENS_A), Step::Leaf(&LENS_B), Step::Intersection],
        centre: LENS,
        size: 1.0,
        // Its farthest corner is √(0.75² + 2·0.375²) < 1 from either centre.
        cores: &[(LENS, v(0.25, 0.375, 0.375))],
        levels: [
            &[LENS.x - 0.5, LENS.x + 0.5],
            &[LENS.y + 0.75, LENS.y - 1.0],
            &[LENS.z - 0.75, LENS.z + 1.0],
        ],
    },
    Scene {
        name: "tree",
        steps: &[
            Step::Leaf(&TREE_A),
            Step::Leaf(&TREE_B),
            Step::Union,
            Step::Leaf(&TREE_C),
            Step::Union,
            Step::Leaf(&TREE_D),
            Step::Difference,
            Step::Leaf(&TREE_E),
            Step::Leaf(&TREE_F),
            Step::Intersection,
            Step::Difference,
            Step::Leaf(&TREE_G),
            Step::Leaf(&TREE_H),
            Step::Difference,
            Step::Union,
        ],
        centre: TREE,
        size: 3.0 * TREE_UNIT,
        // Left of the slot and the bump's reach below the top face; right
        // of the slot and below the dimple.
        cores: &[
            (
                tree(-1.25, 0.0, 0.0),
                v(0.5 * TREE_UNIT, 0.875 * TREE_UNIT, 0.875 * TREE_UNIT),
            ),
            (
                tree(1.25, 0.0, -0.5),
                v(0.5 * TREE_UNIT, 0.875 * TREE_UNIT, 0.375 * TREE_UNIT),
            ),
        ],
        levels: [
            &[
                TREE.x - 2.0 * TREE_UNIT,
                TREE.x + 2.0 * TREE_UNIT,
                TREE.x - 0.5 * TREE_UNIT,
                TREE.x + 0.5 * TREE_UNIT,
            ],
            &[TREE.y - TREE_UNIT, TREE.y + TREE_UNIT],
            &[
                TREE.z - TREE_UNIT,
                TREE.z + TREE_UNIT,
                TREE.z - 0.25 * TREE_UNIT,
                TREE.z + 0.25 * TREE_UNIT,
                TREE.z + 1.25 * TREE_UNIT,
            ],
        ],
    },
    Scene {
        name: "flush",
        steps: &[
            Step::Leaf(&FLUSH_CUBE),
            Step::Leaf(&FLUSH_SLOT),
            Step::Difference,
            Step::Leaf(&FLUSH_LID),
            Step::Difference,
        ],
        centre: FLUSH,
        size: FLUSH_UNIT,
        // Left of the slot.
        cores: &[(flush(-0.375, 0.0, 0.0), v(128.0, 224.0, 224.0))],
        levels: [
            &[
                FLUSH.x - FLUSH_UNIT,
                FLUSH.x + FLUSH_UNIT,
                FLUSH.x + 0.25 * FLUSH_UNIT,
            ],
            &[
                FLUSH.y - FLUSH_UNIT,
                FLUSH.y + FLUSH_UNIT,
                FLUSH.y - 0.5 * FLUSH_UNIT,
                FLUSH.y + 0.5 * FLUSH_UNIT,
            ],
            &[
                FLUSH.z - FLUSH_UNIT,
                FLUSH.z + FLUSH_UNIT,
                FLUSH.z + 1.5 * FLUSH_UNIT,
            ],
        ],
    },
];

/// Scene `scene`'s program (its steps validated by [`Csg::new`]).
pub fn program(scene: &Scene) -> Program {
    Csg::new(scene.steps).unwrap_or_else(|_| unreachable!("the scenes are valid programs"))
}

/// One CSG query: the arguments of every variant.
#[derive(Clone, Debug)]
pub struct CsgQuery {
    /// Which row of the kinds' table built it.
    pub kind: &'static str,
    /// Which scene it asks.
    pub scene: &'static str,
    /// The scene's program.
    pub csg: Program,
    /// The ray.
    pub ray: Ray,
    /// The t interval.
    pub range: Interval,
}

/// The CSG family: its corpus and its variants.
pub const FAMILY: Family<CsgQuery> = Family {
    name: "csg",
    len: QUERIES,
    query,
    variants: &VARIANTS,
};

/// Every public CSG query, under its report name.
pub const VARIANTS: [Variant<CsgQuery>; 5] = [
    Variant {
        name: "single_hit",
        run: single_hit,
    },
    Variant {
        name: "spans",
        run: spans,
    },
    Variant {
        name: "brute",
        run: brute,
    },
    Variant {
        name: "any_hit",
        run: any_hit,
    },
    Variant {
        name: "span_list",
        run: span_list,
    },
];

/// `closest_hit`: the single-hit evaluator.
fn single_hit(q: &CsgQuery) -> Answer {
    Answer::Closest(q.csg.closest_hit(&q.ray, q.range))
}

/// A span evaluator's closest hit, its [`Full`] as a full span list.
fn fallible(answer: Result<Option<Hit>, Full>) -> Answer {
    match answer {
        Ok(hit) => Answer::Closest(hit),
        Err(full) => Answer::Spans(Err(full)),
    }
}

/// `closest_hit_spans`: the span evaluator, pruning.
fn spans(q: &CsgQuery) -> Answer {
    fallible(q.csg.closest_hit_spans(&q.ray, q.range))
}

/// `closest_hit_brute`: the span evaluator, every step evaluated.
fn brute(q: &CsgQuery) -> Answer {
    fallible(q.csg.closest_hit_brute(&q.ray, q.range))
}

fn any_hit(q: &CsgQuery) -> Answer {
    Answer::Any(q.csg.any_hit(&q.ray, q.range))
}

/// `Solid::spans` into a list of [`SPAN_LIST_CAPACITY`].
fn span_list(q: &CsgQuery) -> Answer {
    let mut out = Spans::<SPAN_LIST_CAPACITY>::new();
    Answer::SpanList(q.csg.spans(&q.ray, q.range, &mut out).map(|()| out))
}

/// ±1, evenly.
fn sign(rng: &mut Rng) -> f32 {
    if rng.chance(1, 2) {
        1.0
    } else {
        -1.0
    }
}

/// Query `i` (any `i`; the corpus is `0..QUERIES`).
pub fn query(i: u32) -> CsgQuery {
    let mut rng = Rng::new(SEED, i);
    let kind = KINDS[i as usize % KINDS.len()];
    let scene = &SCENES[(i as usize / KINDS.len()) % SCENES.len()];
    let r = scene.size;
    let (core, half) = scene.cores[rng.below(scene.cores.len() as u32) as usize];
    let point = core + rng.cube() * half;
    let (origin, direction) = match kind {
        "aimed" => {
            let origin = point + rng.unit_vector() * (r * rng.log_uniform(1, 21));
            (origin, point - origin)
        }
        "inside" => (point, rng.direction()),
        "general" => (
            scene.centre + rng.unit_vector() * (r * rng.log_uniform(1, 8)),
            rng.direction(),
        ),
        _ => {
            // "parallel": along axis j, from 2 … 2¹² r before the solid,
            // at the inside point's level on the other axes, but for axis
            // k: half the time at a face plane's level or outside.
            let j = rng.below(3) as usize;
            let k = (j + 1 + rng.below(2) as usize) % 3;
            let s = sign(&mut rng);
            let mut origin = point;
            origin[j] = scene.centre[j] - s * (r * rng.log_uniform(1, 12));
            if rng.chance(1, 2) {
                let levels = scene.levels[k];
                origin[k] = if rng.chance(3, 4) {
                    levels[rng.below(levels.len() as u32) as usize]
                } else {
                    scene.centre[k] + sign(&mut rng) * (r * (1.5 + rng.unit()))
                };
            }
            let mut direction = Vec3::ZERO;
            direction[j] = s;
            (origin, direction)
        }
    };
    CsgQuery {
        kind,
        scene: scene.name,
        csg: program(scene),
        ray: ray_or_axis(origin, direction),
        range: Interval::POSITIVE,
    }
}
