//! The sphere family: [`QUERIES`] rays against spheres, in eight kinds taken
//! in turn (query `i` is of kind `KINDS[i % 8]`).
//!
//! | kind | what | answer |
//! |---|---|---|
//! | `aimed` | at a point up to 1.5 r off the centre, D/r = 1 … 2²¹ | ⅔ hit |
//! | `away` | the same geometry, pointing away | miss (the early rejection) |
//! | `inside` | origin inside, any direction | the exit |
//! | `grazing` | at the silhouette, 2⁻²⁴ … 2⁻⁸ r inside or outside it | half |
//! | `surface` | origin on the surface (rounded), any direction | half |
//! | `range` | aimed, with a range that starts past the entry, ends before it, or takes the whole line | mixed |
//! | `ground` | a huge sphere (r = 2¹⁰ … 2²¹) whose top is y = 0, the origin 2⁻¹⁰ … 2⁴ above that | mostly hit |
//! | `tiny` | r = 2⁻²⁰ … 2⁻¹⁰, D/r = 2¹⁰ … 2²¹, aimed within r of the centre | hit |
//!
//! D is the distance from the origin to the centre; the ratio D/r is drawn
//! log-uniformly, so every decade from 1 to 10⁶ is present. Directions
//! towards a point are `target − origin` in f32, unnormalised, as a user
//! would write them; grazing ones are built as unit vectors directly, since
//! that subtraction would round away the tangency.

use crate::rng::{pow2, ray_or_axis, Rng};
use crate::{Answer, Family, Variant, SPAN_CAPACITY};
use rayhit::glam::Vec3;
use rayhit::math::{self, Backend, Fast, Libm};
use rayhit::{Interval, Ray, Solid, Spans, Sphere, Surface};

/// The number of sphere queries.
pub const QUERIES: u32 = 1024;

/// The query kinds, in the order they take turns.
pub const KINDS: [&str; 8] = [
    "aimed", "away", "inside", "grazing", "surface", "range", "ground", "tiny",
];

/// The family's seed (the first bytes of "sphere").
const SEED: u64 = 0x7370_6865_7265;

/// One sphere query: the arguments of every variant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SphereQuery {
    /// Which row of the table in the module documentation built it.
    pub kind: &'static str,
    /// The sphere.
    pub sphere: Sphere,
    /// The ray.
    pub ray: Ray,
    /// The t interval.
    pub range: Interval,
}

/// The sphere family: its corpus and its variants.
pub const FAMILY: Family<SphereQuery> = Family {
    name: "sphere",
    len: QUERIES,
    query,
    variants: &VARIANTS,
};

/// Every public sphere query, under its report name.
pub const VARIANTS: [Variant<SphereQuery>; 6] = [
    Variant {
        name: "naive",
        run: naive,
    },
    Variant {
        name: "early_reject",
        run: early_reject,
    },
    Variant {
        name: "robust",
        run: robust,
    },
    Variant {
        name: "fast_math",
        run: fast_math,
    },
    Variant {
        name: "any_hit",
        run: any_hit,
    },
    Variant {
        name: "spans",
        run: spans,
    },
];

fn naive(q: &SphereQuery) -> Answer {
    Answer::Closest(q.sphere.closest_hit_naive(&q.ray, q.range))
}

fn early_reject(q: &SphereQuery) -> Answer {
    Answer::Closest(q.sphere.closest_hit_early_reject(&q.ray, q.range))
}

fn robust(q: &SphereQuery) -> Answer {
    Answer::Closest(q.sphere.closest_hit(&q.ray, q.range))
}

fn fast_math(q: &SphereQuery) -> Answer {
    Answer::Closest(q.sphere.closest_hit_with::<Fast>(&q.ray, q.range))
}

fn any_hit(q: &SphereQuery) -> Answer {
    Answer::Any(q.sphere.any_hit(&q.ray, q.range))
}

fn spans(q: &SphereQuery) -> Answer {
    let mut out = Spans::<SPAN_CAPACITY>::new();
    Answer::Spans(q.sphere.spans(&q.ray, q.range, &mut out).map(|()| out))
}

/// Query `i` (any `i`; the corpus is `0..QUERIES`).
pub fn query(i: u32) -> SphereQuery {
    let mut rng = Rng::new(SEED, i);
    let kind = KINDS[i as usize % KINDS.len()];
    let (sphere, origin, direction, range) = match kind {
        "aimed" => {
            let s = Scene::draw(&mut rng);
            let miss = 1.5 * rng.unit();
            let target = s.off_centre(&mut rng, miss);
            (s.sphere, s.origin, target - s.origin, Interval::POSITIVE)
        }
        "away" => {
            let s = Scene::draw(&mut rng);
            let miss = 1.5 * rng.unit();
            let target = s.off_centre(&mut rng, miss);
            // The reverse of the direction towards the target.
            (s.sphere, s.origin, s.origin - target, Interval::POSITIVE)
        }
        "inside" => {
            let r = rng.log_uniform(-8, 9);
            let centre = rng.cube() * rng.pow2(-4, 13);
            // |offset| ≤ 0.57·√3·r < r.
            let origin = centre + rng.cube() * (0.57 * r);
            let sphere = sphere_or_unit(centre, r);
            (sphere, origin, rng.direction(), Interval::POSITIVE)
        }
        "grazing" => {
            let s = Scene::draw(&mut rng);
            let miss = 1.0 + rng.signed() * rng.pow2(-24, -7);
            let direction = s.passing(&mut rng, miss);
            (s.sphere, s.origin, direction, Interval::POSITIVE)
        }
        "surface" => {
            let r = rng.log_uniform(-8, 9);
            let centre = rng.cube() * rng.pow2(-4, 13);
            let origin = centre + rng.unit_vector() * r;
            let sphere = sphere_or_unit(centre, r);
            (sphere, origin, rng.direction(), Interval::POSITIVE)
        }
        "range" => {
            let s = Scene::draw(&mut rng);
            let miss = rng.unit();
            let target = s.off_centre(&mut rng, miss);
            let (d, to) = (s.distance, target - s.origin);
            match rng.below(4) {
                // Starts past the entry: the exit, if the range reaches it.
                0 => (s.sphere, s.origin, to, Interval::new(d, f32::INFINITY)),
                // Ends before the entry.
                1 => (s.sphere, s.origin, to, Interval::new(0.0, 0.5 * d)),
                // The whole line, pointing away: both crossings are behind.
                2 => (s.sphere, s.origin, -to, Interval::ALL),
                // A window around the centre's distance.
                _ => (s.sphere, s.origin, to, Interval::new(0.5 * d, 1.5 * d)),
            }
        }
        "ground" => {
            let r = rng.log_uniform(10, 21);
            let centre = Vec3::new(4.0 * rng.signed(), -r, 4.0 * rng.signed());
            let height = rng.log_uniform(-10, 4);
            let origin = Vec3::new(8.0 * rng.signed(), height, 8.0 * rng.signed());
            // Mostly downwards (y < 0 for 5/8 of the rays).
            let d = Vec3::new(rng.signed(), rng.signed() - 0.25, rng.signed());
            (sphere_or_unit(centre, r), origin, d, Interval::POSITIVE)
        }
        _ => {
            // "tiny"
            let r = rng.log_uniform(-20, -10);
            let distance = r * rng.log_uniform(10, 21);
            let origin = rng.cube() * pow2(-4);
            let centre = origin + rng.unit_vector() * distance;
            let s = Scene {
                sphere: sphere_or_unit(centre, r),
                origin,
                distance,
            };
            let miss = rng.unit();
            let target = s.off_centre(&mut rng, miss);
            (s.sphere, origin, target - origin, Interval::POSITIVE)
        }
    };
    SphereQuery {
        kind,
        sphere,
        ray: ray_or_axis(origin, direction),
        range,
    }
}

/// A sphere at D/r = 1 … 2²¹ (2·10⁶) from an origin that lies up to 2¹²
/// radii from the coordinate origin.
struct Scene {
    sphere: Sphere,
    origin: Vec3,
    distance: f32,
}

impl Scene {
    fn draw(rng: &mut Rng) -> Scene {
        let r = rng.log_uniform(-8, 9);
        let ratio = rng.log_uniform(0, 21);
        let origin = rng.cube() * (r * rng.pow2(0, 13));
        let distance = ratio * r;
        let centre = origin + rng.unit_vector() * distance;
        Scene {
            sphere: sphere_or_unit(centre, r),
            origin,
            distance,
        }
    }

    /// A point `miss` radii from the centre, perpendicular to the line of
    /// sight: the ray towards it passes the centre at about that distance.
    fn off_centre(&self, rng: &mut Rng, miss: f32) -> Vec3 {
        let c = self.sphere.centre();
        let axis = c - self.origin;
        c + rng.perpendicular(axis) * (miss * self.sphere.radius())
    }

    /// A unit direction whose line passes `miss` radii from the centre:
    /// cos θ along the line of sight plus sin θ across it, sin θ = miss·r/D
    /// (clamped to 1 for an origin closer than that).
    fn passing(&self, rng: &mut Rng, miss: f32) -> Vec3 {
        let axis = self.sphere.centre() - self.origin;
        let across = rng.perpendicular(axis);
        let along = math::unit_vector::<Libm>(axis).unwrap_or(Vec3::X);
        let sin = (miss * self.sphere.radius() / self.distance).min(1.0);
        let cos = Libm::sqrt(1.0 - sin * sin);
        along * cos + across * sin
    }
}

/// `Sphere::new`, or the unit sphere at the origin if the draw was invalid
/// (it never is: the ranges above stay inside rayhit's limits; the fallback
/// keeps the generator total without a panic path in the firmware).
fn sphere_or_unit(centre: Vec3, r: f32) -> Sphere {
    Sphere::new(centre, r)
        .or_else(|_| Sphere::new(Vec3::ZERO, 1.0))
        .unwrap_or_else(|_| unreachable!("the unit sphere is valid"))
}
