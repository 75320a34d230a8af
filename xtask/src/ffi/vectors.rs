//! The test vectors of the C programs: scenes of shapes and rays, with the
//! answers rayhit's Rust API gives for them, written as a C source file of
//! bit patterns (`vectors.c`, declared in `ffi/tests/c/checks.h`).
//!
//! The answers are computed here the plain way, each shape queried on the
//! whole range and the smallest t kept (the lowest index on equal t), so the
//! C API's single pass over a shrinking range is checked against an
//! independent formulation, bit for bit.

use std::fmt::Write as _;

use rayhit::glam::Vec3;
use rayhit::{Hit, Interval, Plane, Ray, Sphere, Surface};

/// The C API's tags (`RH_SHAPE_*` in `ffi/include/rayhit.h`).
const TAG_SPHERE: u32 = 1;
const TAG_PLANE: u32 = 2;
/// `RH_FLAG_ONE_SIDED`.
const FLAG_ONE_SIDED: u32 = 1;
/// `RH_SHAPE_PAYLOAD_WORDS`.
const PAYLOAD_WORDS: usize = 12;
/// `RH_MAX_SHAPES`: the largest scene has exactly this many shapes.
const MAX_SHAPES: usize = 1024;

/// A shape as both APIs see it: the C record's fields and rayhit's value.
#[derive(Clone, Copy)]
enum Shape {
    Sphere {
        centre: [f32; 3],
        radius: f32,
    },
    Plane {
        coefficients: [f32; 4],
        one_sided: bool,
    },
}

impl Shape {
    fn sphere(centre: [f32; 3], radius: f32) -> Shape {
        Shape::Sphere { centre, radius }
    }

    fn plane(coefficients: [f32; 4], one_sided: bool) -> Shape {
        Shape::Plane {
            coefficients,
            one_sided,
        }
    }

    /// (tag, flags, payload words) of the C record.
    fn record(&self) -> (u32, u32, [u32; PAYLOAD_WORDS]) {
        let mut words = [0; PAYLOAD_WORDS];
        match *self {
            Shape::Sphere { centre, radius } => {
                for (w, x) in words.iter_mut().zip(centre.iter().chain([&radius])) {
                    *w = x.to_bits();
                }
                (TAG_SPHERE, 0, words)
            }
            Shape::Plane {
                coefficients,
                one_sided,
            } => {
                for (w, x) in words.iter_mut().zip(coefficients) {
                    *w = x.to_bits();
                }
                (TAG_PLANE, if one_sided { FLAG_ONE_SIDED } else { 0 }, words)
            }
        }
    }

    /// rayhit's validated shape; every scene shape must be valid.
    fn surface(&self) -> Result<Box<dyn Surface>, String> {
        Ok(match *self {
            Shape::Sphere { centre, radius } => Box::new(
                Sphere::new(Vec3::from(centre), radius)
                    .map_err(|e| format!("test sphere {centre:?} r {radius}: {e}"))?,
            ),
            Shape::Plane {
                coefficients: [a, b, c, d],
                one_sided,
            } => {
                let plane = Plane::new(a, b, c, d)
                    .map_err(|e| format!("test plane {:?}: {e}", [a, b, c, d]))?;
                Box::new(if one_sided { plane.one_sided() } else { plane })
            }
        })
    }

    /// A point to aim a ray from `origin` at, near or on the shape.
    fn target(&self, origin: Vec3, rng: &mut Rng) -> Vec3 {
        match *self {
            Shape::Sphere { centre, radius } => {
                // The sphere's cube widened by a fifth: most aimed rays hit,
                // some graze or pass by.
                Vec3::from(centre) + rng.cube() * (1.2 * radius)
            }
            Shape::Plane {
                coefficients: [a, b, c, d],
                ..
            } => {
                // The foot of the origin on the plane, moved within it.
                let n = Vec3::new(a, b, c);
                let foot = origin - n * ((n.dot(origin) + d) / n.dot(n));
                foot + rng.cube() * (1.0 + origin.length())
            }
        }
    }
}

/// One query: a ray and a range over one scene.
struct Query {
    origin: Vec3,
    direction: Vec3,
    range: Interval,
}

/// A scene: its shapes, the box its ray origins come from, how many rays,
/// and whether each ray also records every shape's own answer.
struct Scene {
    name: &'static str,
    shapes: Vec<Shape>,
    origins: (Vec3, Vec3),
    rays: usize,
    singles: bool,
}

/// splitmix64: a fixed, dependency-free sequence, so the vectors are the
/// same on every run.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1), with 24 bits.
    fn unit(&mut self) -> f32 {
        (self.next() >> 40) as f32 / (1u64 << 24) as f32
    }

    /// Uniform in [−1, 1).
    fn signed(&mut self) -> f32 {
        2.0 * self.unit() - 1.0
    }

    /// Uniform in the cube [−1, 1)³.
    fn cube(&mut self) -> Vec3 {
        Vec3::new(self.signed(), self.signed(), self.signed())
    }

    /// One of `n` choices.
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }

    /// A point in the box (lo, hi).
    fn in_box(&mut self, (lo, hi): (Vec3, Vec3)) -> Vec3 {
        lo + (hi - lo) * Vec3::new(self.unit(), self.unit(), self.unit())
    }
}

/// The scenes: a room at unit scale (spheres, a two-sided floor and
/// one-sided walls with unnormalised coefficients), far and tiny spheres
/// with a huge ground sphere, exact ties between shapes, spheres alone at
/// many scales, and a scene of exactly `RH_MAX_SHAPES` shapes.
fn scenes(rng: &mut Rng) -> Vec<Scene> {
    let room = Scene {
        name: "room",
        shapes: vec![
            Shape::sphere([0.0, 1.0, 5.0], 1.0),
            Shape::sphere([-2.0, 0.5, 8.0], 0.5),
            Shape::sphere([3.0, 2.0, 12.0], 2.0),
            Shape::plane([0.0, 1.0, 0.0, 0.0], false),
            Shape::plane([0.0, 0.0, -1.0, 20.0], true),
            Shape::plane([0.0, -2.0, 0.0, 20.0], true),
            Shape::plane([3.0, 0.0, 4.0, 30.0], false),
        ],
        origins: (Vec3::new(-4.0, 0.1, -4.0), Vec3::new(4.0, 6.0, 4.0)),
        rays: 300,
        singles: true,
    };
    let far = Scene {
        name: "far",
        shapes: vec![
            Shape::sphere([3.0e5, 2.0e5, 1.0e6], 1.0),
            Shape::sphere([0.0, -1.0e6, 0.0], 1.0e6),
            Shape::sphere([0.0, 5.0, 1.0e3], 1.0e-3),
            Shape::sphere([-7.5e3, 40.0, 2.5e4], 3.0e2),
            Shape::plane([1.0e-20, 1.0, 1.0e-10, -7.0e3], false),
            Shape::plane([3.0, 4.0, 0.0, -1.0e5], true),
        ],
        origins: (Vec3::new(-10.0, 0.01, -10.0), Vec3::new(10.0, 2.0, 10.0)),
        rays: 300,
        singles: true,
    };
    let ties = Scene {
        name: "ties",
        // Along +z from the origin, shapes 1, 2 and 3 are all crossed at
        // exactly t = 8 (and 4 is culled, 0 behind): index 1 must win.
        shapes: vec![
            Shape::sphere([0.0, 0.0, -6.0], 2.0),
            Shape::sphere([0.0, 0.0, 10.0], 2.0),
            Shape::plane([0.0, 0.0, 1.0, -8.0], false),
            Shape::sphere([0.0, 0.0, 10.0], 2.0),
            Shape::plane([0.0, 0.0, 2.0, -16.0], true),
        ],
        origins: (Vec3::new(-1.0, -1.0, -1.0), Vec3::new(1.0, 1.0, 1.0)),
        rays: 100,
        singles: true,
    };
    // Spheres alone, from 10^-3 to 10^3, so that a library built with
    // spheres alone answers whole arrays too.
    let balls = Scene {
        name: "balls",
        shapes: (0..16)
            .map(|i| {
                let scale = 10f32.powi(i % 7 - 3);
                let c = rng.cube() * (20.0 * scale) + Vec3::new(0.0, 0.0, 30.0 * scale);
                Shape::sphere(c.to_array(), scale * (0.5 + rng.unit()))
            })
            .collect(),
        origins: (Vec3::splat(-1.0), Vec3::splat(1.0)),
        rays: 200,
        singles: true,
    };
    let crowd = Scene {
        name: "crowd",
        shapes: (0..MAX_SHAPES)
            .map(|i| {
                if i % 64 == 63 {
                    let n = rng.cube();
                    Shape::plane([n.x, n.y, n.z, 50.0 + 50.0 * rng.unit()], i % 128 == 127)
                } else {
                    let c = rng.cube() * 40.0;
                    Shape::sphere(c.to_array(), 0.1 + 2.0 * rng.unit())
                }
            })
            .collect(),
        origins: (Vec3::splat(-45.0), Vec3::splat(45.0)),
        rays: 40,
        singles: false,
    };
    vec![room, far, ties, balls, crowd]
}

/// A query on `scene`: an origin in its box (or inside one of its spheres),
/// a direction aimed at one of its shapes, random, or along an axis, and a
/// range that is usually (0, +∞).
fn query(scene: &Scene, rng: &mut Rng) -> Query {
    let shapes = &scene.shapes;
    let mut origin = rng.in_box(scene.origins);
    if rng.below(8) == 0 {
        if let Shape::Sphere { centre, radius } = shapes[rng.below(shapes.len())] {
            origin = Vec3::from(centre) + rng.cube() * (0.5 * radius);
        }
    }
    let mut direction = match rng.below(10) {
        0..=5 => shapes[rng.below(shapes.len())].target(origin, rng) - origin,
        6..=8 => rng.cube(),
        _ => {
            let mut axis = [0.0; 3];
            axis[rng.below(3)] = if rng.below(2) == 0 { 1.0 } else { -1.0 };
            Vec3::from(axis)
        }
    };
    if direction == Vec3::ZERO {
        direction = Vec3::Z;
    }
    let scale = 10.0 * (1.0 + origin.length());
    let range = match rng.below(10) {
        0..=5 => Interval::POSITIVE,
        6 => Interval::ALL,
        7 => Interval::new(0.0, scale * rng.unit() + f32::MIN_POSITIVE),
        8 => Interval::new(-scale * rng.unit(), f32::INFINITY),
        _ => {
            let (a, b) = (scale * rng.signed(), scale * rng.signed());
            if a < b {
                Interval::new(a, b)
            } else if b < a {
                Interval::new(b, a)
            } else {
                Interval::POSITIVE
            }
        }
    };
    // The exact tie: straight down the z axis from the origin.
    if scene.name == "ties" && rng.below(4) == 0 {
        return Query {
            origin: Vec3::ZERO,
            direction: Vec3::Z,
            range: Interval::POSITIVE,
        };
    }
    Query {
        origin,
        direction,
        range,
    }
}

/// The C initialiser of an answer: `{hit, t, {px, py, pz}, {nx, ny, nz},
/// error, shape, entering}`, as bits.
fn answer(hit: Option<(Hit, usize)>, ray: &Ray) -> String {
    let v = |v: Vec3| {
        format!(
            "{{0x{:08x}u, 0x{:08x}u, 0x{:08x}u}}",
            v.x.to_bits(),
            v.y.to_bits(),
            v.z.to_bits()
        )
    };
    match hit {
        Some((h, index)) => format!(
            "{{1u, 0x{:08x}u, {}, {}, 0x{:08x}u, {}u, {}u}}",
            h.t.to_bits(),
            v(h.point(ray)),
            v(h.normal),
            h.error.to_bits(),
            index,
            u32::from(h.entering)
        ),
        None => "{0u, 0u, {0u, 0u, 0u}, {0u, 0u, 0u}, 0u, 0u, 0u}".into(),
    }
}

/// What the C programs are told about the vectors, for the task's log.
pub struct Summary {
    pub cases: usize,
    pub shapes: usize,
    pub hits: usize,
    pub singles: usize,
    pub tied_hits: usize,
}

/// The vectors as a C source file.
pub fn generate() -> Result<(String, Summary), String> {
    let mut rng = Rng(0x7261_7968_6974_0003);
    let scenes = scenes(&mut rng);
    let mut shapes_c = String::new();
    let mut cases_c = String::new();
    let mut singles_c = String::new();
    let mut summary = Summary {
        cases: 0,
        shapes: 0,
        hits: 0,
        singles: 0,
        tied_hits: 0,
    };
    for scene in &scenes {
        let first_shape = summary.shapes;
        let surfaces = scene
            .shapes
            .iter()
            .map(Shape::surface)
            .collect::<Result<Vec<_>, _>>()?;
        for shape in &scene.shapes {
            let (tag, flags, words) = shape.record();
            let words = words.map(|w| format!("0x{w:08x}u")).join(", ");
            writeln!(shapes_c, "    {{{tag}u, {flags}u, {{{words}}}}},").unwrap();
        }
        summary.shapes += scene.shapes.len();
        for _ in 0..scene.rays {
            let q = query(scene, &mut rng);
            let ray = Ray::new(q.origin, q.direction)
                .map_err(|e| format!("test ray {:?} {:?}: {e}", q.origin, q.direction))?;
            // Each shape on the whole range; the smallest t, the first
            // index on equal t.
            let each: Vec<Option<Hit>> = surfaces
                .iter()
                .map(|s| s.closest_hit(&ray, q.range))
                .collect();
            let mut closest: Option<(Hit, usize)> = None;
            for (index, hit) in each.iter().enumerate() {
                if let Some(h) = hit {
                    if closest.is_none_or(|(best, _)| h.t < best.t) {
                        closest = Some((*h, index));
                    }
                }
            }
            let any = surfaces.iter().any(|s| s.any_hit(&ray, q.range));
            summary.hits += usize::from(closest.is_some());
            if let Some((best, index)) = closest {
                let tied = each[..index]
                    .iter()
                    .chain(&each[index + 1..])
                    .flatten()
                    .any(|h| h.t == best.t);
                summary.tied_hits += usize::from(tied);
            }
            let first_single = if scene.singles {
                let first = summary.singles;
                for hit in &each {
                    writeln!(singles_c, "    {},", answer(hit.map(|h| (h, 0)), &ray)).unwrap();
                }
                summary.singles += each.len();
                first.to_string() + "u"
            } else {
                "RH_VEC_NO_SINGLES".into()
            };
            let bits = |v: Vec3| {
                format!(
                    "0x{:08x}u, 0x{:08x}u, 0x{:08x}u",
                    v.x.to_bits(),
                    v.y.to_bits(),
                    v.z.to_bits()
                )
            };
            writeln!(
                cases_c,
                "    {{{first_shape}u, {count}u, {{{o}, {d}}}, {{0x{min:08x}u, 0x{max:08x}u}}, \
                 {closest}, {any}u, {first_single}}}, /* {name} */",
                count = scene.shapes.len(),
                o = bits(q.origin),
                d = bits(q.direction),
                min = q.range.min.to_bits(),
                max = q.range.max.to_bits(),
                closest = answer(closest, &ray),
                any = u32::from(any),
                name = scene.name,
            )
            .unwrap();
            summary.cases += 1;
        }
    }
    let source = format!(
        "/* Generated by `cargo xtask ffi` from rayhit's Rust API: the answers of\n\
         \x20* Surface::closest_hit and any_hit, as bits. Do not edit. */\n\
         #include \"checks.h\"\n\n\
         const rh_vec_shape rh_vec_shapes[] = {{\n{shapes_c}}};\n\
         const size_t rh_vec_shape_count = {};\n\n\
         const rh_vec_case rh_vec_cases[] = {{\n{cases_c}}};\n\
         const size_t rh_vec_case_count = {};\n\n\
         const rh_vec_answer rh_vec_singles[] = {{\n{singles_c}}};\n\
         const size_t rh_vec_single_count = {};\n",
        summary.shapes, summary.cases, summary.singles
    );
    Ok((source, summary))
}
