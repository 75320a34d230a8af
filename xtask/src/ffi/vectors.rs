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
use rayhit::{Aabb, Hit, Interval, Plane, Ray, Slab, Sphere, Surface, Triangle};

/// The C API's tags (`RH_SHAPE_*` in `ffi/include/rayhit.h`).
const TAG_SPHERE: u32 = 1;
const TAG_PLANE: u32 = 2;
const TAG_TRIANGLE: u32 = 3;
const TAG_BOX: u32 = 4;
const TAG_SLAB: u32 = 5;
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
    Triangle {
        vertices: [[f32; 3]; 3],
        one_sided: bool,
    },
    Box {
        min: [f32; 3],
        max: [f32; 3],
    },
    Slab {
        normal: [f32; 3],
        lo: f32,
        hi: f32,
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

    fn triangle(vertices: [[f32; 3]; 3], one_sided: bool) -> Shape {
        Shape::Triangle {
            vertices,
            one_sided,
        }
    }

    fn aabb(min: [f32; 3], max: [f32; 3]) -> Shape {
        Shape::Box { min, max }
    }

    fn slab(normal: [f32; 3], lo: f32, hi: f32) -> Shape {
        Shape::Slab { normal, lo, hi }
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
            Shape::Triangle {
                vertices,
                one_sided,
            } => {
                for (w, x) in words.iter_mut().zip(vertices.as_flattened()) {
                    *w = x.to_bits();
                }
                let flags = if one_sided { FLAG_ONE_SIDED } else { 0 };
                (TAG_TRIANGLE, flags, words)
            }
            Shape::Box { min, max } => {
                for (w, x) in words.iter_mut().zip(min.iter().chain(&max)) {
                    *w = x.to_bits();
                }
                (TAG_BOX, 0, words)
            }
            Shape::Slab { normal, lo, hi } => {
                for (w, x) in words.iter_mut().zip(normal.iter().chain([&lo, &hi])) {
                    *w = x.to_bits();
                }
                (TAG_SLAB, 0, words)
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
            Shape::Triangle {
                vertices: [v0, v1, v2],
                one_sided,
            } => {
                let triangle = Triangle::new(v0.into(), v1.into(), v2.into())
                    .map_err(|e| format!("test triangle {:?}: {e}", [v0, v1, v2]))?;
                Box::new(if one_sided {
                    triangle.one_sided()
                } else {
                    triangle
                })
            }
            Shape::Box { min, max } => Box::new(
                Aabb::new(min.into(), max.into())
                    .map_err(|e| format!("test box {min:?} {max:?}: {e}"))?,
            ),
            Shape::Slab { normal, lo, hi } => Box::new(
                Slab::new(normal.into(), lo, hi)
                    .map_err(|e| format!("test slab {normal:?} {lo} {hi}: {e}"))?,
            ),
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
            Shape::Triangle { vertices, .. } => {
                if rng.below(3) == 0 {
                    // Exactly a vertex or an edge's midpoint (exact for the
                    // scenes' dyadic vertices): where triangles meet.
                    self.corner(rng)
                } else {
                    // Barycentrics in [-0.1, 1.1]: mostly inside, some just
                    // outside an edge.
                    let (u, v) = (1.2 * rng.unit() - 0.1, 1.2 * rng.unit() - 0.1);
                    let [a, b, c] = vertices.map(Vec3::from);
                    a + (b - a) * u + (c - a) * v
                }
            }
            Shape::Slab { normal, lo, hi } => {
                // The foot of the origin on a level between the faces (or
                // exactly on one), moved within it.
                let n = Vec3::from(normal);
                let level = match rng.below(4) {
                    0 => lo,
                    1 => hi,
                    _ => lo + (hi - lo) * rng.unit(),
                };
                let foot = origin - n * ((n.dot(origin) - level) / n.dot(n));
                foot + rng.cube() * (1.0 + origin.length())
            }
            Shape::Box { min, max } => {
                if rng.below(3) == 0 {
                    self.corner(rng)
                } else {
                    let (lo, hi) = (Vec3::from(min), Vec3::from(max));
                    let (centre, half) = ((lo + hi) * 0.5, (hi - lo) * 0.5);
                    centre + rng.cube() * (half * 1.2 + Vec3::splat(1e-3))
                }
            }
        }
    }

    /// An exact point where faces meet: for a triangle a vertex or an edge's
    /// midpoint, for a box a corner or an edge's midpoint; any other shape
    /// gives its `target` from the origin.
    fn corner(&self, rng: &mut Rng) -> Vec3 {
        match *self {
            Shape::Triangle { vertices, .. } => {
                let i = rng.below(3);
                let a = Vec3::from(vertices[i]);
                if rng.below(2) == 0 {
                    a
                } else {
                    (a + Vec3::from(vertices[(i + 1) % 3])) * 0.5
                }
            }
            Shape::Box { min, max } => {
                let mut p = [0.0; 3];
                for (axis, x) in p.iter_mut().enumerate() {
                    *x = if rng.below(2) == 0 {
                        min[axis]
                    } else {
                        max[axis]
                    };
                }
                if rng.below(2) == 0 {
                    // The midpoint of the edge along one axis.
                    let axis = rng.below(3);
                    p[axis] = 0.5 * (min[axis] + max[axis]);
                }
                Vec3::from(p)
            }
            _ => self.target(Vec3::ZERO, rng),
        }
    }
}

/// The twelve triangles of the closed, consistently wound surface of the box
/// (lo, hi), wound counter-clockwise seen from outside: each face split
/// along a diagonal, so rays through the face's centre cross a shared edge.
fn cube_mesh(lo: [f32; 3], hi: [f32; 3]) -> Vec<Shape> {
    let corner = |i: usize| {
        [
            if i & 1 == 0 { lo[0] } else { hi[0] },
            if i & 2 == 0 { lo[1] } else { hi[1] },
            if i & 4 == 0 { lo[2] } else { hi[2] },
        ]
    };
    // Each face's corners counter-clockwise from outside (by the bits of
    // x, y, z).
    const FACES: [[usize; 4]; 6] = [
        [0, 4, 6, 2], // x = lo
        [1, 3, 7, 5], // x = hi
        [0, 1, 5, 4], // y = lo
        [2, 6, 7, 3], // y = hi
        [0, 2, 3, 1], // z = lo
        [4, 5, 7, 6], // z = hi
    ];
    FACES
        .iter()
        .flat_map(|&[a, b, c, d]| {
            [
                Shape::triangle([corner(a), corner(b), corner(c)], false),
                Shape::triangle([corner(a), corner(c), corner(d)], false),
            ]
        })
        .collect()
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
/// many scales, a scene of exactly `RH_MAX_SHAPES` shapes, closed triangle
/// meshes, boxes, every family together, slabs, and every family with a
/// slab.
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
    // Closed meshes: a cube of twelve triangles and a tetrahedron whose
    // apex projects inside its base, both wound outward; rays aimed exactly
    // at their shared edges and vertices (`query`); one-sided and tilted
    // triangles beside them.
    let mut mesh_shapes = cube_mesh([-2.0, -2.0, 8.0], [2.0, 2.0, 12.0]);
    mesh_shapes.extend([
        Shape::triangle([[4.0, 0.0, 6.0], [4.0, 4.0, 6.0], [8.0, 0.0, 6.0]], false),
        Shape::triangle([[4.0, 0.0, 6.0], [8.0, 0.0, 6.0], [5.0, 1.0, 10.0]], false),
        Shape::triangle([[8.0, 0.0, 6.0], [4.0, 4.0, 6.0], [5.0, 1.0, 10.0]], false),
        Shape::triangle([[4.0, 4.0, 6.0], [4.0, 0.0, 6.0], [5.0, 1.0, 10.0]], false),
        Shape::triangle(
            [[-6.0, -3.0, 5.0], [-3.0, -3.0, 5.0], [-6.0, 3.0, 7.0]],
            true,
        ),
        Shape::triangle(
            [[-5.0, 4.0, 20.0], [5.0, 4.5, 21.0], [0.0, -4.0, 19.0]],
            true,
        ),
        Shape::triangle(
            [[1.0e-3, 0.0, 3.0], [2.0e-3, 0.0, 3.0], [0.0, 1.0e-3, 3.001]],
            false,
        ),
    ]);
    let mesh = Scene {
        name: "mesh",
        shapes: mesh_shapes,
        origins: (Vec3::new(-6.0, -6.0, -4.0), Vec3::new(6.0, 6.0, 4.0)),
        rays: 400,
        singles: true,
    };
    // Boxes: solid, flat, far, tiny, and two that share a face; rays aimed
    // exactly at corners and edges, along axes in their faces' planes, and
    // from inside.
    let boxes = Scene {
        name: "boxes",
        shapes: vec![
            Shape::aabb([-1.0, -1.0, 4.0], [1.0, 1.0, 6.0]),
            Shape::aabb([2.0, 0.0, 3.0], [3.0, 5.0, 4.0]),
            Shape::aabb([-3.0, -1.0, 8.0], [-1.0, 1.0, 8.0]),
            Shape::aabb([-100.0, -100.0, 50.0], [100.0, 100.0, 60.0]),
            Shape::aabb([0.499, 0.499, 2.499], [0.501, 0.501, 2.501]),
            Shape::aabb([-1.0, -1.0, 10.0], [0.0, 1.0, 11.0]),
            Shape::aabb([0.0, -1.0, 10.0], [1.0, 1.0, 11.0]),
            Shape::aabb([-4.0, 2.0, 5.0], [-2.0, 2.0, 7.0]),
        ],
        origins: (Vec3::new(-4.0, -4.0, -2.0), Vec3::new(4.0, 4.0, 2.0)),
        rays: 400,
        singles: true,
    };
    // Every family together, with an exact tie along +z from the origin at
    // t = 8: a box face, a triangle, a plane and a sphere (the box, index 1,
    // must win), and a one-sided triangle seen from behind.
    let mixed = Scene {
        name: "mixed",
        shapes: vec![
            Shape::triangle([[-1.0, -1.0, 9.0], [1.0, -1.0, 9.0], [0.0, 1.0, 9.0]], true),
            Shape::aabb([-1.0, -1.0, 8.0], [1.0, 1.0, 9.0]),
            Shape::triangle(
                [[-1.0, -1.0, 8.0], [0.0, 1.0, 8.0], [1.0, -1.0, 8.0]],
                false,
            ),
            Shape::plane([0.0, 0.0, -1.0, 8.0], false),
            Shape::sphere([0.0, 0.0, 10.0], 2.0),
            Shape::aabb([-5.0, -5.0, 30.0], [5.0, 5.0, 31.0]),
            Shape::triangle(
                [[3.0, 0.0, 12.0], [3.0, 3.0, 12.0], [6.0, 0.0, 14.0]],
                false,
            ),
        ],
        origins: (Vec3::new(-2.0, -2.0, -2.0), Vec3::new(2.0, 2.0, 2.0)),
        rays: 200,
        singles: true,
    };
    // Slabs: axis-aligned and tilted, with unnormalised normals, thin and
    // thick, one of zero thickness, one far off, and two that share a
    // face; origins inside some of them, rays parallel to the axis-aligned
    // ones (`query`'s axis directions).
    let slabs = Scene {
        name: "slabs",
        shapes: vec![
            Shape::slab([0.0, 0.0, 1.0], 4.0, 6.0),
            Shape::slab([0.0, 2.0, 0.0], -1.0, 1.0),
            Shape::slab([3.0, 0.0, 4.0], 20.0, 25.0),
            Shape::slab([1.0, 1.0, 1.0], -30.0, -29.999),
            Shape::slab([0.0, 0.0, -1.0], -8.0, -8.0),
            Shape::slab([1.0e-3, 0.0, 0.0], 2.0e-3, 3.0e-3),
            Shape::slab([0.0, 0.0, 1.0], 6.0, 7.0),
            Shape::slab([-0.25, 0.5, 1.0], 1.0e4, 1.1e4),
        ],
        origins: (Vec3::new(-4.0, -3.0, -2.0), Vec3::new(4.0, 3.0, 5.0)),
        rays: 300,
        singles: true,
    };
    // Every family together, slabs too: along +z from the origin a slab's
    // face at t = 8 ties with the box (index 1 still wins).
    let mixed_slab = Scene {
        name: "mixed_slab",
        shapes: vec![
            Shape::sphere([0.0, 0.0, 20.0], 2.0),
            Shape::aabb([-1.0, -1.0, 8.0], [1.0, 1.0, 9.0]),
            Shape::slab([0.0, 0.0, 1.0], 8.0, 12.0),
            Shape::triangle(
                [[-1.0, -1.0, 8.0], [0.0, 1.0, 8.0], [1.0, -1.0, 8.0]],
                false,
            ),
            Shape::plane([0.0, 1.0, 0.0, 3.0], false),
        ],
        origins: (Vec3::new(-2.0, -2.0, -2.0), Vec3::new(2.0, 2.0, 2.0)),
        rays: 120,
        singles: true,
    };
    vec![
        room, far, ties, balls, crowd, mesh, boxes, mixed, slabs, mixed_slab,
    ]
}

/// A query on `scene`: an origin in its box (or inside one of its spheres),
/// a direction aimed at one of its shapes, random, or along an axis, and a
/// range that is usually (0, +∞).
fn query(scene: &Scene, rng: &mut Rng) -> Query {
    let shapes = &scene.shapes;
    let mut origin = rng.in_box(scene.origins);
    if rng.below(8) == 0 {
        match shapes[rng.below(shapes.len())] {
            Shape::Sphere { centre, radius } => {
                origin = Vec3::from(centre) + rng.cube() * (0.5 * radius);
            }
            Shape::Box { min, max } => {
                // Inside the box (on a face, for a flat one).
                let (lo, hi) = (Vec3::from(min), Vec3::from(max));
                origin = rng.in_box((lo, hi));
            }
            Shape::Slab { normal, lo, hi } => {
                // Between the faces (or on one), moved along them.
                let n = Vec3::from(normal);
                let level = lo + (hi - lo) * rng.unit();
                origin -= n * ((n.dot(origin) - level) / n.dot(n));
            }
            _ => {}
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
    // Exactly through a point where faces meet: along an axis (so the
    // line holds the point exactly, and for a box lies in its faces'
    // planes) or, for a box, along a diagonal towards a corner.
    if (scene.name == "mesh" || scene.name == "boxes") && rng.below(3) == 0 {
        let point = shapes[rng.below(shapes.len())].corner(rng);
        let mut direction = [0.0; 3];
        direction[rng.below(3)] = if rng.below(2) == 0 { 1.0 } else { -1.0 };
        let mut direction = Vec3::from(direction);
        if scene.name == "boxes" && rng.below(2) == 0 {
            direction = Vec3::new(
                if rng.below(2) == 0 { 1.0 } else { -1.0 },
                if rng.below(2) == 0 { 1.0 } else { -1.0 },
                if rng.below(2) == 0 { 1.0 } else { -1.0 },
            );
        }
        let back = [0.0, 0.5, 16.0][rng.below(3)];
        return Query {
            origin: point - direction * back,
            direction,
            range: if back == 0.0 {
                Interval::ALL
            } else {
                Interval::POSITIVE
            },
        };
    }
    // The exact tie: straight down the z axis from the origin.
    if matches!(scene.name, "ties" | "mixed" | "mixed_slab") && rng.below(4) == 0 {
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
