//! The test vectors of the C programs: scenes of shapes and rays, with the
//! answers rayhit's Rust API gives for them, written as a C source file of
//! bit patterns (`vectors.c`, declared in `ffi/tests/c/checks.h`).
//!
//! The pointer calls have tables of their own (declared in
//! `ffi/tests/c/pointer_vectors.h`, in the same file): polygons, triangle
//! meshes and convex polyhedra (from planes and from points) with rays and
//! rayhit's `Polygon`, `TriangleMesh` and `ConvexPolyhedron::<32>` answers,
//! and the statuses of invalid ones; and CSG programs (records and
//! `{op, leaf}` steps) with rays and rayhit's `Csg::closest_leaf_hit`
//! answers, the program built here from rayhit's own types.
//!
//! The answers are computed here the plain way, each shape queried on the
//! whole range and the smallest t kept (the lowest index on equal t), so the
//! C API's single pass over a shrinking range is checked against an
//! independent formulation, bit for bit.

use std::fmt::Write as _;

use rayhit::glam::{Quat, Vec3};
use rayhit::{
    Aabb, ConvexPolyhedron, Csg, CsgError, Hit, Instance, Interval, MeshError, Plane, Polygon,
    PolygonError, PolyhedronError, Ray, Slab, Solid, Sphere, Step, Surface, Triangle,
    TriangleError, TriangleMesh,
};

/// The C API's tags (`RH_SHAPE_*` in `ffi/include/rayhit.h`).
const TAG_SPHERE: u32 = 1;
const TAG_PLANE: u32 = 2;
const TAG_TRIANGLE: u32 = 3;
const TAG_BOX: u32 = 4;
const TAG_SLAB: u32 = 5;
const TAG_ORIENTED_BOX: u32 = 6;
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
    OrientedBox {
        centre: [f32; 3],
        half: [f32; 3],
        /// The quaternion (x, y, z, w), as the record holds it.
        rotation: [f32; 4],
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

    /// An oriented box turned by `angle` radians about `axis` (normalised
    /// here, in f32; the record and rayhit get the same quaternion bits).
    fn oriented(centre: [f32; 3], half: [f32; 3], axis: [f32; 3], angle: f32) -> Shape {
        let q = Quat::from_axis_angle(Vec3::from(axis).normalize(), angle);
        Shape::OrientedBox {
            centre,
            half,
            rotation: q.to_array(),
        }
    }

    /// An oriented box's local point `p` (in half extents) in world space,
    /// computed in f32 as rayhit's instance would place it.
    fn oriented_point(centre: [f32; 3], half: [f32; 3], rotation: [f32; 4], p: Vec3) -> Vec3 {
        Vec3::from(centre) + Quat::from_array(rotation) * (p * Vec3::from(half))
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
            Shape::OrientedBox {
                centre,
                half,
                rotation,
            } => {
                let fields = centre.iter().chain(&half).chain(&rotation);
                for (w, x) in words.iter_mut().zip(fields) {
                    *w = x.to_bits();
                }
                (TAG_ORIENTED_BOX, 0, words)
            }
        }
    }

    /// rayhit's validated shape; every scene shape must be valid.
    fn surface(&self) -> Result<Box<dyn Surface>, String> {
        Ok(match *self {
            Shape::Plane {
                coefficients: [a, b, c, d],
                one_sided: true,
            } => Box::new(
                Plane::new(a, b, c, d)
                    .map_err(|e| format!("plane {:?}: {e}", [a, b, c, d]))?
                    .one_sided(),
            ),
            Shape::Triangle {
                vertices: [v0, v1, v2],
                one_sided,
            } => {
                let triangle = Triangle::new(v0.into(), v1.into(), v2.into())
                    .map_err(|e| format!("triangle {:?}: {e}", [v0, v1, v2]))?;
                Box::new(if one_sided {
                    triangle.one_sided()
                } else {
                    triangle
                })
            }
            _ => Box::new(SolidSurface(self.solid()?)),
        })
    }

    /// rayhit's validated solid, also a CSG program's leaf: every shape
    /// but a triangle or a one-sided plane, as `ffi/src/record.rs`
    /// validates it.
    fn solid(&self) -> Result<Box<dyn Solid>, String> {
        Ok(match *self {
            Shape::Sphere { centre, radius } => Box::new(
                Sphere::new(Vec3::from(centre), radius)
                    .map_err(|e| format!("sphere {centre:?} r {radius}: {e}"))?,
            ),
            Shape::Plane {
                coefficients: [a, b, c, d],
                one_sided: false,
            } => Box::new(
                Plane::new(a, b, c, d).map_err(|e| format!("plane {:?}: {e}", [a, b, c, d]))?,
            ),
            Shape::Box { min, max } => Box::new(
                Aabb::new(min.into(), max.into())
                    .map_err(|e| format!("box {min:?} {max:?}: {e}"))?,
            ),
            Shape::Slab { normal, lo, hi } => Box::new(
                Slab::new(normal.into(), lo, hi)
                    .map_err(|e| format!("slab {normal:?} {lo} {hi}: {e}"))?,
            ),
            Shape::OrientedBox {
                centre,
                half,
                rotation: [x, y, z, w],
            } => Box::new(
                Instance::oriented_box(centre.into(), half.into(), Quat::from_xyzw(x, y, z, w))
                    .map_err(|e| format!("oriented box {centre:?} {half:?}: {e}"))?,
            ),
            _ => return Err("a shape that is not a solid".into()),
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
            Shape::OrientedBox {
                centre,
                half,
                rotation,
            } => {
                if rng.below(3) == 0 {
                    self.corner(rng)
                } else {
                    Shape::oriented_point(centre, half, rotation, rng.cube() * 1.2)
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
            Shape::OrientedBox {
                centre,
                half,
                rotation,
            } => {
                // A corner or an edge's midpoint of the cube [-1, 1]^3,
                // placed in f32: on the edge to within rounding.
                let mut p = [0.0; 3];
                for x in &mut p {
                    *x = if rng.below(2) == 0 { -1.0 } else { 1.0 };
                }
                if rng.below(2) == 0 {
                    p[rng.below(3)] = 0.0;
                }
                Shape::oriented_point(centre, half, rotation, Vec3::from(p))
            }
            _ => self.target(Vec3::ZERO, rng),
        }
    }
}

/// A solid as a surface: its three queries, forwarded. (Trait upcasting,
/// `Box<dyn Solid>` as `Box<dyn Surface>`, needs Rust 1.86; the workspace
/// declares 1.85.)
struct SolidSurface(Box<dyn Solid>);

impl Surface for SolidSurface {
    fn closest_hit(&self, ray: &Ray, range: Interval) -> Option<Hit> {
        self.0.closest_hit(ray, range)
    }

    fn any_hit(&self, ray: &Ray, range: Interval) -> bool {
        self.0.any_hit(ray, range)
    }

    fn bounds(&self) -> rayhit::Bounds {
        self.0.bounds()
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
/// meshes, boxes, every family together, slabs, every family with a
/// slab, oriented boxes, and oriented boxes with every family.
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
    // Oriented boxes from 10^-2 to 10^2, turned about several axes (one
    // not turned, whose corners are exact, and one a quarter turn, whose
    // matrix is not exactly a permutation in f32), thin and far; rays
    // through their corners and edges (`query`) and from inside.
    let oriented = Scene {
        name: "oriented",
        shapes: vec![
            Shape::oriented([0.0, 0.0, 6.0], [1.0, 0.5, 0.25], [0.0, 0.0, 1.0], 0.0),
            Shape::oriented(
                [2.0, 1.0, 5.0],
                [0.5, 1.0, 0.75],
                [0.0, 0.0, 1.0],
                std::f32::consts::FRAC_PI_4,
            ),
            Shape::oriented([-2.0, 0.0, 8.0], [1.0, 1.0, 1.0], [1.0, 1.0, 1.0], 0.6),
            Shape::oriented([0.0, -1.5, 4.0], [0.01, 0.02, 0.01], [1.0, -2.0, 0.5], 2.5),
            Shape::oriented(
                [1.0e2, -50.0, 3.0e2],
                [1.0e2, 20.0, 5.0],
                [0.3, 1.0, 0.0],
                -1.2,
            ),
            Shape::oriented(
                [-1.0, 2.0, 3.0],
                [2.0, 0.05, 2.0],
                [1.0, 0.0, 0.0],
                std::f32::consts::FRAC_PI_2,
            ),
            Shape::oriented(
                [3.0e4, 1.0e4, -2.0e4],
                [1.0e2, 1.0e2, 1.0e2],
                [0.0, 1.0, 1.0],
                3.0,
            ),
        ],
        origins: (Vec3::new(-4.0, -4.0, -2.0), Vec3::new(4.0, 4.0, 2.0)),
        rays: 300,
        singles: true,
    };
    // Oriented boxes with every other family: along +z from the origin an
    // unturned oriented box's face at t = 8 ties with the box's (index 1),
    // the slab's and the triangle's.
    let mixed_oriented = Scene {
        name: "mixed_oriented",
        shapes: vec![
            Shape::oriented([0.0, 0.0, 12.0], [1.0, 1.0, 1.0], [1.0, 2.0, 3.0], 0.9),
            Shape::aabb([-1.0, -1.0, 8.0], [1.0, 1.0, 9.0]),
            Shape::oriented([0.0, 0.0, 9.0], [1.0, 1.0, 1.0], [0.0, 1.0, 0.0], 0.0),
            Shape::slab([0.0, 0.0, 1.0], 8.0, 12.0),
            Shape::triangle(
                [[-1.0, -1.0, 8.0], [0.0, 1.0, 8.0], [1.0, -1.0, 8.0]],
                false,
            ),
            Shape::sphere([3.0, 0.0, 10.0], 1.5),
            Shape::plane([0.0, 1.0, 0.0, 3.0], true),
            Shape::oriented([-3.0, 1.0, 7.0], [0.5, 2.0, 0.5], [1.0, 0.0, 1.0], -0.4),
        ],
        origins: (Vec3::new(-2.0, -2.0, -2.0), Vec3::new(2.0, 2.0, 2.0)),
        rays: 150,
        singles: true,
    };
    vec![
        room,
        far,
        ties,
        balls,
        crowd,
        mesh,
        boxes,
        mixed,
        slabs,
        mixed_slab,
        oriented,
        mixed_oriented,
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
            Shape::OrientedBox {
                centre,
                half,
                rotation,
            } => {
                origin = Shape::oriented_point(centre, half, rotation, rng.cube() * 0.9);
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
    let through = matches!(scene.name, "mesh" | "boxes" | "oriented");
    if through && rng.below(3) == 0 {
        let point = shapes[rng.below(shapes.len())].corner(rng);
        let mut direction = [0.0; 3];
        direction[rng.below(3)] = if rng.below(2) == 0 { 1.0 } else { -1.0 };
        let mut direction = Vec3::from(direction);
        if scene.name != "mesh" && rng.below(2) == 0 {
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
    let tie = matches!(
        scene.name,
        "ties" | "mixed" | "mixed_slab" | "mixed_oriented"
    );
    if tie && rng.below(4) == 0 {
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
    pub pointer: PointerSummary,
    pub csg: CsgSummary,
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
        pointer: PointerSummary::default(),
        csg: CsgSummary::default(),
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
    let (pointer_source, pointer_summary) = pointer_tables(&mut rng)?;
    summary.pointer = pointer_summary;
    let (csg_source, csg_summary) = csg_tables()?;
    summary.csg = csg_summary;
    let source = format!(
        "/* Generated by `cargo xtask ffi` from rayhit's Rust API: the answers of\n\
         \x20* Surface::closest_hit and any_hit, as bits. Do not edit. */\n\
         #include <math.h>\n\n\
         #include \"checks.h\"\n\
         #include \"pointer_vectors.h\"\n\n\
         const rh_vec_shape rh_vec_shapes[] = {{\n{shapes_c}}};\n\
         const size_t rh_vec_shape_count = {};\n\n\
         const rh_vec_case rh_vec_cases[] = {{\n{cases_c}}};\n\
         const size_t rh_vec_case_count = {};\n\n\
         const rh_vec_answer rh_vec_singles[] = {{\n{singles_c}}};\n\
         const size_t rh_vec_single_count = {};\n{pointer_source}{csg_source}",
        summary.shapes, summary.cases, summary.singles
    );
    Ok((source, summary))
}

// ---- the pointer calls: polygons, meshes, polyhedra -----------------------

/// The C API's statuses that the pointer tables hold (`rh_status`).
const RH_OK: u32 = 0;
const RH_MISS: u32 = 1;

/// `RH_FAMILY_POLYGON`'s statuses for rayhit's polygon errors.
fn polygon_status(e: PolygonError) -> u32 {
    match e {
        PolygonError::TooFewVertices => 144,
        PolygonError::TooManyVertices => 145,
        PolygonError::VertexNotFinite(_) => 146,
        PolygonError::VertexTooFar(_) => 147,
        PolygonError::RepeatedVertex(_) => 148,
        PolygonError::TooSmall => 149,
        PolygonError::Degenerate => 150,
        PolygonError::NotPlanar(_) => 151,
    }
}

/// A mesh's statuses: its own block, or the triangle block.
fn mesh_status(e: MeshError) -> u32 {
    match e {
        MeshError::IndexOutOfRange { .. } => 176,
        MeshError::Triangle { error, .. } => match error {
            TriangleError::VertexNotFinite(_) => 80,
            TriangleError::VertexTooFar(_) => 81,
            TriangleError::RepeatedVertex => 82,
            TriangleError::TooSmall => 83,
            TriangleError::Collinear => 84,
        },
    }
}

/// The polyhedron block's statuses (`BoundsInvalid` cannot come from the
/// build calls: they pass no bounds).
fn polyhedron_status(e: PolyhedronError) -> Result<u32, String> {
    Ok(match e {
        PolyhedronError::TooManyPlanes { .. } => 160,
        PolyhedronError::NotFinite { .. } => 161,
        PolyhedronError::NormalZero { .. } => 162,
        PolyhedronError::NormalSkewed { .. } => 163,
        PolyhedronError::TooFar { .. } => 164,
        PolyhedronError::Unbounded => 165,
        PolyhedronError::Empty => 166,
        PolyhedronError::TooFewPoints => 167,
        PolyhedronError::RepeatedPoint { .. } => 168,
        PolyhedronError::Coplanar => 169,
        PolyhedronError::BoundsInvalid => return Err("a build refused its bounds".into()),
    })
}

/// `x` as an exact C literal: a hexadecimal float, or the `<math.h>` macro
/// of an infinity or a NaN (whose payload no status depends on).
fn c_float(x: f32) -> String {
    if x.is_nan() {
        return "NAN".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "INFINITY" } else { "-INFINITY" }.into();
    }
    let bits = x.to_bits();
    let sign = if bits >> 31 == 1 { "-" } else { "" };
    let exponent = ((bits >> 23) & 0xff) as i32;
    // 23 mantissa bits, shifted to fill six hexadecimal digits.
    let mantissa = (bits & 0x7f_ffff) << 1;
    match exponent {
        0 if mantissa == 0 => format!("{sign}0.0f"),
        0 => format!("{sign}0x0.{mantissa:06x}p-126f"),
        _ => format!("{sign}0x1.{mantissa:06x}p{}f", exponent - 127),
    }
}

fn c_vec3(v: Vec3) -> String {
    format!("{{{}, {}, {}}}", c_float(v.x), c_float(v.y), c_float(v.z))
}

/// A ray and range as the tables' bits: `{ray[6]}, {range[2]}`.
fn ray_bits(q: &Query) -> String {
    let [ox, oy, oz] = q.origin.to_array().map(f32::to_bits);
    let [dx, dy, dz] = q.direction.to_array().map(f32::to_bits);
    format!(
        "{{0x{ox:08x}u, 0x{oy:08x}u, 0x{oz:08x}u, 0x{dx:08x}u, 0x{dy:08x}u, 0x{dz:08x}u}}, \
         {{0x{:08x}u, 0x{:08x}u}}",
        q.range.min.to_bits(),
        q.range.max.to_bits()
    )
}

/// A random range, mostly (0, +∞); a bounded one scaled by `scale`.
fn pointer_range(rng: &mut Rng, scale: f32) -> Interval {
    match rng.below(8) {
        0..=4 => Interval::POSITIVE,
        5 => Interval::ALL,
        6 => Interval::new(0.0, scale * (0.5 + rng.unit())),
        _ => Interval::new(scale * (0.5 + rng.unit()), f32::INFINITY),
    }
}

/// What the C side is told about the pointer tables.
#[derive(Default)]
pub struct PointerSummary {
    pub polygon_cases: usize,
    pub polygon_hits: usize,
    pub mesh_cases: usize,
    pub mesh_hits: usize,
    pub polyhedra: usize,
    pub polyhedron_cases: usize,
    pub polyhedron_hits: usize,
}

/// The tables of the pointer calls, appended to `vectors.c`.
struct PointerTables {
    points: Vec<Vec3>,
    planes: Vec<[f32; 4]>,
    indices: Vec<u32>,
    faces: Vec<[f32; 4]>,
    polygon_cases: String,
    mesh_cases: String,
    polyhedra: String,
    polyhedron_cases: String,
    summary: PointerSummary,
}

impl PointerTables {
    /// Stores `points`, returning the index of the first.
    fn add_points(&mut self, points: &[Vec3]) -> usize {
        let first = self.points.len();
        self.points.extend_from_slice(points);
        first
    }

    /// A case record's answer and status.
    fn status_and_answer(status: u32, hit: Option<(Hit, usize)>, ray: &Ray) -> String {
        format!("{status}u, {}", answer(hit, ray))
    }

    /// One polygon with `rays` queries (or one, for an invalid polygon).
    fn polygon(&mut self, name: &str, vertices: &[Vec3], rays: usize, rng: &mut Rng) -> Outcome {
        let first = self.add_points(vertices);
        let built = Polygon::new(vertices);
        let rays = if built.is_ok() { rays } else { 1 };
        let (lo, hi) = vertices.iter().fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), v| (lo.min(*v), hi.max(*v)),
        );
        let (centre, size) = if lo.is_finite() && hi.is_finite() {
            ((lo + hi) * 0.5, (hi - lo).max_element().max(1e-6))
        } else {
            (Vec3::ZERO, 1.0)
        };
        let normal = match &built {
            Ok(p) => p.normal(),
            Err(_) => Vec3::Z,
        };
        for k in 0..rays {
            let one_sided = k % 4 == 3;
            // The aim: a vertex, an edge's midpoint (computed in f32), or a
            // point near the polygon.
            let aim = match rng.below(4) {
                0 if !vertices.is_empty() => vertices[rng.below(vertices.len())],
                1 if !vertices.is_empty() => {
                    let i = rng.below(vertices.len());
                    (vertices[i] + vertices[(i + 1) % vertices.len()]) * 0.5
                }
                _ => {
                    // In the polygon's plane (to rounding), within its
                    // extent: inside it, or in a star's notches.
                    let r = rng.cube() * (0.5 * size);
                    centre + (r - normal * normal.dot(r))
                }
            };
            let side = if rng.below(2) == 0 { 1.0 } else { -1.0 };
            let q = if built.is_err() {
                // A plain ray at the polygon's corner of the plane z = 1:
                // the status is the polygon's whatever the ray.
                Query {
                    origin: Vec3::new(0.25, 0.25, -5.0),
                    direction: Vec3::Z,
                    range: Interval::POSITIVE,
                }
            } else if rng.below(2) == 0 {
                // Straight along the normal (an axis, for the polygons in
                // an axis plane): the line holds the aim exactly.
                let back = size * (0.5 + 2.0 * rng.unit());
                let direction = normal * -side;
                Query {
                    origin: aim - direction * back,
                    direction,
                    range: pointer_range(rng, back),
                }
            } else {
                let origin = centre + normal * (side * size) + rng.cube() * (2.0 * size);
                let mut direction = aim - origin;
                if direction == Vec3::ZERO {
                    direction = normal;
                }
                Query {
                    origin,
                    direction,
                    range: pointer_range(rng, size),
                }
            };
            let ray = Ray::new(q.origin, q.direction)
                .map_err(|e| format!("polygon {name} ray {:?} {:?}: {e}", q.origin, q.direction))?;
            let (status, hit) = match &built {
                Ok(p) => {
                    let p = if one_sided { p.one_sided() } else { *p };
                    let hit = p.closest_hit(&ray, q.range);
                    (if hit.is_some() { RH_OK } else { RH_MISS }, hit)
                }
                Err(e) => (polygon_status(*e), None),
            };
            self.summary.polygon_hits += usize::from(hit.is_some());
            writeln!(
                self.polygon_cases,
                "    {{{first}u, {count}u, {flags}u, {ray}, {answer}}}, /* {name} */",
                count = vertices.len(),
                flags = u32::from(one_sided),
                ray = ray_bits(&q),
                answer = Self::status_and_answer(status, hit.map(|h| (h, 0)), &ray),
            )
            .unwrap();
            self.summary.polygon_cases += 1;
        }
        Ok(())
    }

    /// One mesh with `rays` queries (or one, for an invalid mesh): rays
    /// along the axes exactly through its vertices and the midpoints of its
    /// edges (computed in f32), and random ones.
    fn mesh(
        &mut self,
        name: &str,
        vertices: &[Vec3],
        triangles: &[[u32; 3]],
        rays: usize,
        rng: &mut Rng,
    ) -> Outcome {
        let first_vertex = self.add_points(vertices);
        let first_index = self.indices.len();
        self.indices.extend(triangles.as_flattened());
        let built = TriangleMesh::new(vertices, triangles);
        let rays = if built.is_ok() { rays } else { 1 };
        let (lo, hi) = vertices.iter().fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), v| (lo.min(*v), hi.max(*v)),
        );
        let (centre, size) = ((lo + hi) * 0.5, (hi - lo).max_element());
        for k in 0..rays {
            let one_sided = k % 5 == 4;
            let aim = if triangles.is_empty() || rng.below(4) == 0 {
                centre + rng.cube() * (0.6 * size)
            } else {
                let t = triangles[rng.below(triangles.len())];
                let i = rng.below(3);
                let a = vertices[t[i] as usize];
                if rng.below(2) == 0 {
                    a
                } else {
                    (a + vertices[t[(i + 1) % 3] as usize]) * 0.5
                }
            };
            let q = if rng.below(3) != 0 {
                let mut direction = [0.0; 3];
                direction[rng.below(3)] = if rng.below(2) == 0 { 1.0 } else { -1.0 };
                let direction = Vec3::from(direction);
                let back = [0.0, 0.25 * size, 3.0 * size][rng.below(3)];
                Query {
                    origin: aim - direction * back,
                    direction,
                    range: if back == 0.0 {
                        Interval::ALL
                    } else {
                        Interval::POSITIVE
                    },
                }
            } else {
                let origin = centre + rng.cube() * (2.0 * size);
                let mut direction = aim - origin;
                if direction == Vec3::ZERO {
                    direction = Vec3::Z;
                }
                Query {
                    origin,
                    direction,
                    range: pointer_range(rng, size),
                }
            };
            let ray = Ray::new(q.origin, q.direction)
                .map_err(|e| format!("mesh {name} ray {:?} {:?}: {e}", q.origin, q.direction))?;
            let (status, hit) = match &built {
                Ok(m) => {
                    let m = if one_sided { m.one_sided() } else { *m };
                    let hit = m
                        .closest_hit(&ray, q.range)
                        .map(|h| (h.hit.hit, h.triangle));
                    (if hit.is_some() { RH_OK } else { RH_MISS }, hit)
                }
                Err(e) => (mesh_status(*e), None),
            };
            self.summary.mesh_hits += usize::from(hit.is_some());
            writeln!(
                self.mesh_cases,
                "    {{{first_vertex}u, {vertex_count}u, {first_index}u, {triangle_count}u, \
                 {flags}u, {ray}, {answer}}}, /* {name} */",
                vertex_count = vertices.len(),
                triangle_count = triangles.len(),
                flags = u32::from(one_sided),
                ray = ray_bits(&q),
                answer = Self::status_and_answer(status, hit, &ray),
            )
            .unwrap();
            self.summary.mesh_cases += 1;
        }
        Ok(())
    }

    /// One polyhedron, from planes or from points, and (if rayhit builds
    /// it) `rays` queries: at `aims` exactly (corners, where it has exact
    /// ones), near its centre, and from inside.
    #[allow(clippy::too_many_arguments)]
    fn polyhedron(
        &mut self,
        name: &str,
        planes: &[[f32; 4]],
        points: &[Vec3],
        aims: &[Vec3],
        (centre, size): (Vec3, f32),
        rays: usize,
        rng: &mut Rng,
    ) -> Outcome {
        let from_points = planes.is_empty();
        let (first, count, built) = if from_points {
            let first = self.add_points(points);
            (
                first,
                points.len(),
                ConvexPolyhedron::<32>::from_points(points),
            )
        } else {
            let first = self.planes.len();
            self.planes.extend_from_slice(planes);
            (
                first,
                planes.len(),
                ConvexPolyhedron::<32>::from_planes(planes),
            )
        };
        let index = self.summary.polyhedra;
        let first_face = self.faces.len();
        let (status, faces) = match &built {
            Ok(p) => {
                for i in 0..p.len() {
                    self.faces
                        .push(p.plane(i).ok_or("a face below len() has no plane")?);
                }
                (RH_OK, p.len())
            }
            Err(e) => (polyhedron_status(*e)?, 0),
        };
        writeln!(
            self.polyhedra,
            "    {{{}u, {first}u, {count}u, {status}u, {faces}u, {first_face}u}}, /* {index}: {name} */",
            u32::from(from_points)
        )
        .unwrap();
        self.summary.polyhedra += 1;
        let Ok(p) = built else { return Ok(()) };
        for _ in 0..rays {
            let q = match rng.below(4) {
                0 if !aims.is_empty() => {
                    // Exactly through an exact corner along an axis or a
                    // diagonal.
                    let aim = aims[rng.below(aims.len())];
                    let mut d = [0.0; 3];
                    if rng.below(2) == 0 {
                        d[rng.below(3)] = 1.0;
                    } else {
                        d = [1.0, if rng.below(2) == 0 { 1.0 } else { -1.0 }, 1.0];
                    }
                    let s = if rng.below(2) == 0 { 1.0 } else { -1.0 };
                    let direction = Vec3::from(d) * s;
                    let back = [0.0, 2.0 * size][rng.below(2)];
                    Query {
                        origin: aim - direction * back,
                        direction,
                        range: if back == 0.0 {
                            Interval::ALL
                        } else {
                            Interval::POSITIVE
                        },
                    }
                }
                1 => Query {
                    // From inside.
                    origin: centre + rng.cube() * (0.2 * size),
                    direction: rng.cube() + Vec3::splat(1e-3),
                    range: pointer_range(rng, size),
                },
                _ => {
                    let origin = centre + rng.cube() * (3.0 * size);
                    let mut direction = centre + rng.cube() * (0.8 * size) - origin;
                    if direction == Vec3::ZERO {
                        direction = Vec3::Z;
                    }
                    Query {
                        origin,
                        direction,
                        range: pointer_range(rng, size),
                    }
                }
            };
            let ray = Ray::new(q.origin, q.direction).map_err(|e| {
                format!(
                    "polyhedron {name} ray {:?} {:?}: {e}",
                    q.origin, q.direction
                )
            })?;
            let hit = p.closest_face_hit(&ray, q.range).map(|h| (h.hit, h.face));
            let status = if hit.is_some() { RH_OK } else { RH_MISS };
            self.summary.polyhedron_hits += usize::from(hit.is_some());
            writeln!(
                self.polyhedron_cases,
                "    {{{index}u, {ray}, {answer}}}, /* {name} */",
                ray = ray_bits(&q),
                answer = Self::status_and_answer(status, hit, &ray),
            )
            .unwrap();
            self.summary.polyhedron_cases += 1;
        }
        Ok(())
    }
}

/// What the table builders return.
type Outcome<T = ()> = Result<T, String>;

/// `n` points around a circle of radius `r` in the plane z = 0 (radius `r2`
/// at the odd ones: a star when they differ), turned by `rotation` and
/// moved to `centre`, all in f32.
fn ring(n: usize, r: f32, r2: f32, rotation: Quat, centre: Vec3) -> Vec<Vec3> {
    (0..n)
        .map(|i| {
            let a = i as f32 * std::f32::consts::TAU / n as f32;
            let radius = if i % 2 == 0 { r } else { r2 };
            centre + rotation * Vec3::new(radius * a.cos(), radius * a.sin(), 0.0)
        })
        .collect()
}

/// The pointer tables: polygons, meshes and polyhedra with rayhit's
/// answers, as C.
fn pointer_tables(rng: &mut Rng) -> Outcome<(String, PointerSummary)> {
    let mut t = PointerTables {
        points: Vec::new(),
        planes: Vec::new(),
        indices: Vec::new(),
        faces: Vec::new(),
        polygon_cases: String::new(),
        mesh_cases: String::new(),
        polyhedra: String::new(),
        polyhedron_cases: String::new(),
        summary: PointerSummary::default(),
    };
    let v = Vec3::new;
    let tilt = Quat::from_axis_angle(v(1.0, 2.0, -0.5).normalize(), 0.7);

    // Polygons: convex and concave, in an axis plane (exact rays through
    // vertices) and tilted, from 10^-3 to 10^3, near and far.
    let square_notch = [
        v(0.0, 0.0, 2.0),
        v(2.0, 0.0, 2.0),
        v(2.0, 2.0, 2.0),
        v(1.0, 1.0, 2.0),
        v(0.0, 2.0, 2.0),
    ];
    t.polygon("notched square", &square_notch, 24, rng)?;
    let hexagon = ring(6, 1.5, 1.5, Quat::IDENTITY, v(0.5, -0.5, 4.0));
    t.polygon("hexagon", &hexagon, 24, rng)?;
    let star = ring(10, 1.0e-3, 0.4e-3, Quat::IDENTITY, v(1.0e-3, 0.0, 5.0e-3));
    t.polygon("star 1e-3", &star, 24, rng)?;
    let star = ring(10, 1.0e3, 0.35e3, tilt, v(2.0e4, -1.0e4, 3.0e4));
    t.polygon("tilted star 1e3, far", &star, 24, rng)?;
    let star = ring(14, 2.0, 0.8, tilt, v(-3.0, 1.0, 6.0));
    t.polygon("tilted star", &star, 24, rng)?;
    let triangle = [
        v(1.0e3, 1.0e3, 2.0e3),
        v(1.1e3, 1.0e3, 2.0e3),
        v(1.0e3, 1.1e3, 2.1e3),
    ];
    t.polygon("triangle far", &triangle, 16, rng)?;
    // Invalid polygons, each with one ray: rayhit's error.
    t.polygon(
        "two vertices",
        &[v(0.0, 0.0, 1.0), v(1.0, 0.0, 1.0)],
        1,
        rng,
    )?;
    t.polygon("no vertices", &[], 1, rng)?;
    let nan = [v(0.0, 0.0, 1.0), v(1.0, f32::NAN, 1.0), v(0.0, 1.0, 1.0)];
    t.polygon("NaN vertex", &nan, 1, rng)?;
    let far = [v(0.0, 0.0, 1.0), v(1.0, 0.0, 1.0), v(0.0, 2.2e12, 1.0)];
    t.polygon("vertex too far", &far, 1, rng)?;
    let repeated = [
        v(0.0, 0.0, 1.0),
        v(1.0, 0.0, 1.0),
        v(1.0, 0.0, 1.0),
        v(0.0, 1.0, 1.0),
    ];
    t.polygon("repeated vertex", &repeated, 1, rng)?;
    let tiny = [v(0.0, 0.0, 1.0), v(1.0e-13, 0.0, 1.0), v(0.0, 1.0e-13, 1.0)];
    t.polygon("too small", &tiny, 1, rng)?;
    let line = [v(0.0, 0.0, 1.0), v(1.0, 1.0, 1.0), v(2.0, 2.0, 1.0)];
    t.polygon("collinear", &line, 1, rng)?;
    let warped = [
        v(0.0, 0.0, 1.0),
        v(1.0, 0.0, 1.0),
        v(1.0, 1.0, 1.1),
        v(0.0, 1.0, 1.0),
    ];
    t.polygon("not planar", &warped, 1, rng)?;

    // Meshes: a closed octahedron (its vertices on the axes, so axis rays
    // through them and through its edges' midpoints are exact or nearly),
    // a closed cube of twelve triangles far from the origin, and an empty
    // and two invalid meshes.
    let octahedron = [
        v(2.0, 0.0, 6.0),
        v(-2.0, 0.0, 6.0),
        v(0.0, 2.0, 6.0),
        v(0.0, -2.0, 6.0),
        v(0.0, 0.0, 8.0),
        v(0.0, 0.0, 4.0),
    ];
    let octahedron_faces = [
        [0, 2, 4],
        [2, 1, 4],
        [1, 3, 4],
        [3, 0, 4],
        [2, 0, 5],
        [1, 2, 5],
        [3, 1, 5],
        [0, 3, 5],
    ];
    t.mesh("octahedron", &octahedron, &octahedron_faces, 60, rng)?;
    // The same octahedron at 10^-2, turned and moved in f32: its vertices
    // and edges' midpoints rounded, not on the axes.
    let turned: Vec<Vec3> = octahedron
        .iter()
        .map(|p| v(-3.0, 2.0, 9.0) + tilt * ((*p - v(0.0, 0.0, 6.0)) * 0.01))
        .collect();
    t.mesh(
        "turned octahedron 1e-2",
        &turned,
        &octahedron_faces,
        30,
        rng,
    )?;
    let cube_triangles = cube_mesh(
        [1.0e3, -2.5e2, 4.0e2],
        [1.0e3 + 0.75, -2.5e2 + 0.5, 4.0e2 + 1.25],
    );
    let mut cube_vertices: Vec<Vec3> = Vec::new();
    let mut cube_faces: Vec<[u32; 3]> = Vec::new();
    for shape in &cube_triangles {
        let Shape::Triangle { vertices, .. } = shape else {
            return Err("cube_mesh made a non-triangle".into());
        };
        let mut face = [0u32; 3];
        for (slot, p) in face.iter_mut().zip(vertices) {
            let p = Vec3::from(*p);
            let i = match cube_vertices.iter().position(|q| *q == p) {
                Some(i) => i,
                None => {
                    cube_vertices.push(p);
                    cube_vertices.len() - 1
                }
            };
            *slot = i as u32;
        }
        cube_faces.push(face);
    }
    t.mesh("cube far", &cube_vertices, &cube_faces, 40, rng)?;
    t.mesh("no triangles", &octahedron, &[], 2, rng)?;
    t.mesh(
        "index out of range",
        &octahedron,
        &[[0, 2, 4], [2, 1, 6]],
        1,
        rng,
    )?;
    t.mesh(
        "repeated vertex",
        &octahedron,
        &[[0, 2, 4], [2, 2, 4]],
        1,
        rng,
    )?;

    // Polyhedra from planes: a box (unnormalised coefficients), a gem of 14
    // planes (a cube cut by the octahedron's 8 planes), a tetrahedron, and
    // refusals; from points: a cube with a point inside, a tetrahedron, a
    // random cloud, and refusals.
    let box_planes = [
        [2.0, 0.0, 0.0, -2.0],
        [-1.0, 0.0, 0.0, -1.0],
        [0.0, 4.0, 0.0, -8.0],
        [0.0, -0.5, 0.0, -0.5],
        [0.0, 0.0, 1.0, -7.0],
        [0.0, 0.0, -3.0, 12.0],
    ];
    let box_corners: Vec<Vec3> = (0..8)
        .map(|i| {
            v(
                if i & 1 == 0 { -1.0 } else { 1.0 },
                if i & 2 == 0 { -1.0 } else { 2.0 },
                if i & 4 == 0 { 4.0 } else { 7.0 },
            )
        })
        .collect();
    t.polyhedron(
        "box",
        &box_planes,
        &[],
        &box_corners,
        (v(0.0, 0.5, 5.5), 2.0),
        30,
        rng,
    )?;
    let mut gem: Vec<[f32; 4]> = Vec::new();
    for axis in 0..3 {
        for s in [1.0, -1.0] {
            let mut n = [0.0; 4];
            n[axis] = s;
            n[3] = -1.0;
            gem.push(n);
        }
    }
    for i in 0..8 {
        let s = |bit: usize| if i & bit == 0 { 1.0 } else { -1.0 };
        gem.push([s(1), s(2), s(4), -1.5]);
    }
    // Moved to z = 10: d -= n . (0, 0, 10).
    for p in &mut gem {
        p[3] -= p[2] * 10.0;
    }
    let gem_vertices: Vec<Vec3> = [
        // Points on its edges: exact in f32.
        v(1.0, 0.5, 10.0),
        v(0.5, 0.0, 11.0),
        v(-1.0, 0.0, 9.5),
        v(0.5, 0.5, 10.5),
    ]
    .to_vec();
    t.polyhedron(
        "gem",
        &gem,
        &[],
        &gem_vertices,
        (v(0.0, 0.0, 10.0), 1.0),
        30,
        rng,
    )?;
    let tetrahedron = [
        [0.0, 0.0, -1.0, 0.0],
        [0.0, -1.0, 0.0, 0.0],
        [-1.0, 0.0, 0.0, 0.0],
        [1.0, 1.0, 1.0, -3.0],
    ];
    let tetra_corners = [
        v(0.0, 0.0, 0.0),
        v(3.0, 0.0, 0.0),
        v(0.0, 3.0, 0.0),
        v(0.0, 0.0, 3.0),
    ];
    t.polyhedron(
        "tetrahedron",
        &tetrahedron,
        &[],
        &tetra_corners,
        (v(0.75, 0.75, 0.75), 1.5),
        24,
        rng,
    )?;
    let none = (Vec3::ZERO, 1.0);
    t.polyhedron("three planes", &tetrahedron[..3], &[], &[], none, 0, rng)?;
    let mut empty = box_planes;
    empty[1] = [-1.0, 0.0, 0.0, 5.0]; // x >= 5, against the box's x <= 1
    t.polyhedron("empty", &empty, &[], &[], none, 0, rng)?;
    let mut zero = box_planes;
    zero[2] = [0.0, 0.0, 0.0, 1.0];
    t.polyhedron("zero normal", &zero, &[], &[], none, 0, rng)?;
    let mut nan = box_planes;
    nan[4][3] = f32::INFINITY;
    t.polyhedron("infinite offset", &nan, &[], &[], none, 0, rng)?;

    let mut cube_points = box_corners.clone();
    cube_points.insert(3, v(0.0, 0.5, 5.0));
    t.polyhedron(
        "hull of a box and an inner point",
        &[],
        &cube_points,
        &box_corners,
        (v(0.0, 0.5, 5.5), 2.0),
        24,
        rng,
    )?;
    t.polyhedron(
        "hull of a tetrahedron",
        &[],
        &tetra_corners,
        &tetra_corners,
        (v(0.75, 0.75, 0.75), 1.5),
        20,
        rng,
    )?;
    let cloud: Vec<Vec3> = (0..14)
        .map(|_| v(-5.0, 3.0, 20.0) + rng.cube() * 3.0)
        .collect();
    t.polyhedron(
        "hull of a cloud",
        &[],
        &cloud,
        &cloud,
        (v(-5.0, 3.0, 20.0), 3.0),
        24,
        rng,
    )?;
    t.polyhedron("three points", &[], &tetra_corners[..3], &[], none, 0, rng)?;
    let mut repeated = tetra_corners.to_vec();
    repeated.push(tetra_corners[1]);
    t.polyhedron("repeated point", &[], &repeated, &[], none, 0, rng)?;
    let flat = [
        v(0.0, 0.0, 1.0),
        v(1.0, 0.0, 1.0),
        v(0.0, 1.0, 1.0),
        v(1.0, 1.0, 1.0),
    ];
    t.polyhedron("coplanar points", &[], &flat, &[], none, 0, rng)?;

    let join = |items: Vec<String>| items.join(",\n    ");
    let points = join(t.points.iter().map(|p| c_vec3(*p)).collect());
    let planes = join(
        t.planes
            .iter()
            .map(|p| format!("{{{}}}", p.map(c_float).join(", ")))
            .collect(),
    );
    let indices = t
        .indices
        .chunks(12)
        .map(|c| {
            c.iter()
                .map(|i| format!("{i}u"))
                .collect::<Vec<_>>()
                .join(", ")
        })
        .collect::<Vec<_>>()
        .join(",\n    ");
    let faces = join(
        t.faces
            .iter()
            .map(|p| {
                let [a, b, c, d] = p.map(f32::to_bits);
                format!("{{0x{a:08x}u, 0x{b:08x}u, 0x{c:08x}u, 0x{d:08x}u}}")
            })
            .collect(),
    );
    let source = format!(
        "\n/* The pointer calls' tables (pointer_vectors.h): rayhit's Polygon,\n\
         \x20* TriangleMesh and ConvexPolyhedron::<32> answers, as bits. */\n\
         const rh_vec3 rh_pvec_points[] = {{\n    {points}\n}};\n\
         const size_t rh_pvec_point_count = {};\n\n\
         const rh_plane rh_pvec_planes[] = {{\n    {planes}\n}};\n\
         const size_t rh_pvec_plane_count = {};\n\n\
         const uint32_t rh_pvec_indices[] = {{\n    {indices}\n}};\n\
         const size_t rh_pvec_index_count = {};\n\n\
         const uint32_t rh_pvec_faces[][4] = {{\n    {faces}\n}};\n\
         const size_t rh_pvec_face_count = {};\n\n\
         const rh_pvec_polygon_case rh_pvec_polygon_cases[] = {{\n{}}};\n\
         const size_t rh_pvec_polygon_case_count = {};\n\n\
         const rh_pvec_mesh_case rh_pvec_mesh_cases[] = {{\n{}}};\n\
         const size_t rh_pvec_mesh_case_count = {};\n\n\
         const rh_pvec_polyhedron rh_pvec_polyhedra[] = {{\n{}}};\n\
         const size_t rh_pvec_polyhedron_count = {};\n\n\
         const rh_pvec_polyhedron_case rh_pvec_polyhedron_cases[] = {{\n{}}};\n\
         const size_t rh_pvec_polyhedron_case_count = {};\n",
        t.points.len(),
        t.planes.len(),
        t.indices.len(),
        t.faces.len(),
        t.polygon_cases,
        t.summary.polygon_cases,
        t.mesh_cases,
        t.summary.mesh_cases,
        t.polyhedra,
        t.summary.polyhedra,
        t.polyhedron_cases,
        t.summary.polyhedron_cases,
    );
    Ok((source, t.summary))
}

// ---- CSG programs -----------------------------------------------------------

/// `RH_CSG_*`: the step operators.
const CSG_LEAF: u32 = 1;
const CSG_UNION: u32 = 2;
const CSG_INTERSECTION: u32 = 3;
const CSG_DIFFERENCE: u32 = 4;
/// `RH_MAX_CSG_STEPS`: the C API's program type is `Csg<'_, 16, 16>`.
const MAX_CSG_STEPS: usize = 16;
/// `RH_MAX_CSG_LEAVES`: the program at capacity has this many leaves.
const MAX_CSG_LEAVES: usize = 8;

/// The C API's program type, as `ffi/src/csg.rs` declares it.
type CsgProgram<'a> = Csg<'a, MAX_CSG_STEPS, MAX_CSG_STEPS>;

/// A CSG program of the vectors: its records, its steps as the C API's
/// `{op, leaf}`, where its rays start, and how many.
struct CsgScene {
    name: &'static str,
    shapes: Vec<Shape>,
    steps: Vec<(u32, u32)>,
    /// A box around the solid: rays start in it, or far from its centre.
    around: (Vec3, Vec3),
    rays: usize,
}

/// The steps of a postfix program written as a string: a digit or a
/// letter a-f is a leaf (its record index, in hexadecimal), `|` union, `&`
/// intersection, `-` difference; spaces are ignored.
fn csg_steps(program: &str) -> Vec<(u32, u32)> {
    program
        .chars()
        .filter(|c| !c.is_whitespace())
        .map(|c| match c {
            '|' => (CSG_UNION, 0),
            '&' => (CSG_INTERSECTION, 0),
            '-' => (CSG_DIFFERENCE, 0),
            _ => (CSG_LEAF, c.to_digit(16).expect("a leaf digit")),
        })
        .collect()
}

/// rayhit's status for a program refused by `Csg::new`.
fn csg_status(e: CsgError) -> u32 {
    match e {
        CsgError::Empty => 192,
        CsgError::TooManySteps { .. } | CsgError::TooDeep { .. } => 193,
        CsgError::MissingOperand { .. } => 198,
        CsgError::Unfinished { .. } => 199,
    }
}

/// The programs: a box minus a ball, a lens, an oriented box cut by slabs,
/// half-space cuts, a program at capacity (8 leaves, 15 steps), coincident
/// faces, and two that `Csg::new` refuses.
fn csg_scenes() -> Vec<CsgScene> {
    let v = Vec3::new;
    let around = |c: Vec3, r: f32| (c - Vec3::splat(r), c + Vec3::splat(r));
    let mut scenes = vec![
        CsgScene {
            name: "box minus ball",
            shapes: vec![
                Shape::aabb([-1.0, -1.0, -1.0], [1.0, 1.0, 1.0]),
                Shape::sphere([0.0, 0.0, 1.0], 0.5),
                Shape::sphere([0.3, -0.2, 0.1], 1.2),
            ],
            steps: csg_steps("0 1 -"),
            around: around(Vec3::ZERO, 2.5),
            rays: 50,
        },
        CsgScene {
            name: "box minus a ball bigger than its faces",
            shapes: vec![
                Shape::aabb([-1.0, -1.0, -1.0], [1.0, 1.0, 1.0]),
                Shape::sphere([0.3, -0.2, 0.1], 1.2),
            ],
            steps: csg_steps("0 1 -"),
            around: around(Vec3::ZERO, 2.5),
            rays: 30,
        },
        CsgScene {
            name: "lens",
            shapes: vec![
                Shape::sphere([-0.5, 0.0, 0.0], 1.0),
                Shape::sphere([0.5, 0.0, 0.0], 1.0),
            ],
            steps: csg_steps("0 1 &"),
            around: around(Vec3::ZERO, 2.0),
            rays: 50,
        },
        CsgScene {
            name: "slab-cut oriented box",
            shapes: vec![
                Shape::oriented([0.2, 0.1, -0.3], [1.0, 0.7, 0.5], [1.0, 2.0, 3.0], 0.7),
                Shape::slab([1.0, 1.0, 0.0], -0.3, 0.4),
                Shape::slab([0.0, 0.0, 1.0], -0.1, 0.1),
            ],
            steps: csg_steps("0 1 & 2 -"),
            around: around(v(0.2, 0.1, -0.3), 2.0),
            rays: 50,
        },
        CsgScene {
            name: "half-space cut",
            shapes: vec![
                Shape::sphere([0.0, 0.0, 0.0], 1.5),
                Shape::plane([0.3, -0.5, 0.8, -0.2], false),
                Shape::aabb([-1.0, -1.0, -1.0], [1.0, 1.0, 1.0]),
                Shape::plane([0.0, 0.0, 2.0, -1.0], false),
            ],
            steps: csg_steps("0 1 & 2 3 - |"),
            around: around(Vec3::ZERO, 2.5),
            rays: 50,
        },
        CsgScene {
            name: "coincident faces",
            shapes: vec![
                Shape::aabb([0.0, 0.0, 0.0], [2.0, 2.0, 2.0]),
                Shape::aabb([1.0, 0.0, 0.0], [2.0, 2.0, 2.0]),
                Shape::aabb([0.0, 0.0, 0.0], [1.0, 1.0, 1.0]),
                Shape::aabb([1.0, 0.0, 0.0], [2.0, 1.0, 1.0]),
                Shape::aabb([0.0, 0.0, 0.0], [2.0, 2.0, 2.0]),
            ],
            // (box − its half sharing faces) ∪ (two cubes sharing a face)
            // ∪ (the box ∩ its copy).
            steps: csg_steps("0 1 - 2 3 | | 4 0 & |"),
            around: (Vec3::splat(-1.0), Vec3::splat(3.0)),
            rays: 60,
        },
        CsgScene {
            name: "box minus its copy",
            shapes: vec![
                Shape::aabb([0.0, 0.0, 0.0], [2.0, 2.0, 2.0]),
                Shape::aabb([0.0, 0.0, 0.0], [2.0, 2.0, 2.0]),
            ],
            steps: csg_steps("0 1 -"),
            around: (Vec3::splat(-1.0), Vec3::splat(3.0)),
            rays: 10,
        },
        CsgScene {
            name: "missing operand",
            shapes: vec![Shape::sphere([0.0, 0.0, 0.0], 1.0)],
            steps: csg_steps("0 |"),
            around: around(Vec3::ZERO, 2.0),
            rays: 2,
        },
        CsgScene {
            name: "unfinished",
            shapes: vec![Shape::sphere([0.0, 0.0, 0.0], 1.0)],
            steps: csg_steps("0 0"),
            around: around(Vec3::ZERO, 2.0),
            rays: 2,
        },
    ];
    // At capacity: 8 leaves (4 pairs: box − ball, oriented box ∩ slab,
    // ball − oriented box, box ∩ half-space) in 15 steps.
    let mut shapes = Vec::new();
    let mut steps = String::new();
    for pair in 0..MAX_CSG_LEAVES / 2 {
        let c = [
            pair as f32 * 1.5 - 2.25,
            0.25 * (pair % 3) as f32,
            -0.5 * (pair % 2) as f32,
        ];
        let (a, b, op) = match pair % 4 {
            0 => (
                Shape::aabb(
                    [c[0] - 0.6, c[1] - 0.6, c[2] - 0.6],
                    [c[0] + 0.6, c[1] + 0.6, c[2] + 0.6],
                ),
                Shape::sphere([c[0] + 0.3, c[1], c[2] + 0.4], 0.5),
                '-',
            ),
            1 => (
                Shape::oriented(c, [0.7, 0.5, 0.4], [0.3, 1.0, -0.5], 0.4 + pair as f32),
                Shape::slab([0.0, 1.0, 1.0], c[1] + c[2] - 0.3, c[1] + c[2] + 0.2),
                '&',
            ),
            2 => (
                Shape::sphere(c, 0.75),
                Shape::oriented(
                    [c[0], c[1] + 0.4, c[2]],
                    [0.3, 0.5, 0.9],
                    [1.0, 0.0, 1.0],
                    0.3 * pair as f32,
                ),
                '-',
            ),
            _ => (
                Shape::aabb(
                    [c[0] - 0.5, c[1] - 0.7, c[2] - 0.4],
                    [c[0] + 0.5, c[1] + 0.7, c[2] + 0.4],
                ),
                Shape::plane([1.0, -1.0, 0.5, -(c[0] - c[1] + 0.5 * c[2])], false),
                '&',
            ),
        };
        shapes.push(a);
        shapes.push(b);
        write!(steps, " {:x} {:x} {op}", 2 * pair, 2 * pair + 1).unwrap();
        if pair > 0 {
            steps.push_str(" |");
        }
    }
    let steps = csg_steps(&steps);
    assert_eq!(shapes.len(), MAX_CSG_LEAVES);
    assert_eq!(steps.len(), MAX_CSG_STEPS - 1);
    scenes.push(CsgScene {
        name: "capacity",
        shapes,
        steps,
        around: (v(-3.5, -1.5, -2.0), v(3.5, 2.0, 1.5)),
        rays: 80,
    });
    scenes
}

/// A query on a program: from inside its box or far (1e3 to 1e4) from it,
/// aimed at a leaf or its middle, along an axis from a dyadic point (through coincident
/// faces), grazing a ball, or random; the range mostly (0, +∞).
fn csg_query(scene: &CsgScene, rng: &mut Rng) -> Query {
    let (lo, hi) = scene.around;
    let centre = (lo + hi) * 0.5;
    let leaf = &scene.shapes[rng.below(scene.shapes.len())];
    let mut origin = rng.in_box(scene.around);
    let kind = rng.below(10);
    let mut direction = match kind {
        0 | 1 => leaf.target(origin, rng) - origin,
        // Towards the middle of the solid, where the leaves overlap.
        2 | 3 => centre + rng.cube() * ((hi - lo) * 0.15) - origin,
        4 => rng.cube(),
        5 | 6 => {
            // A dyadic origin (quarters) and an axis: exact on the faces
            // the coincident scenes share.
            origin = (origin * 4.0).round() * 0.25;
            let mut axis = [0.0; 3];
            axis[rng.below(3)] = if rng.below(2) == 0 { 1.0 } else { -1.0 };
            Vec3::from(axis)
        }
        7 => {
            // Grazing a ball (or a point near another leaf's surface).
            if let Shape::Sphere { centre: c, radius } = *leaf {
                let n = rng.cube().normalize_or(Vec3::X);
                let d = n.any_orthonormal_vector();
                origin = Vec3::from(c) + n * radius - d * (2.0 * radius);
                d
            } else {
                leaf.target(origin, rng) - origin
            }
        }
        _ => {
            // Far: 1e3 to 1e4 from the centre, aimed at a leaf.
            let distance = 1e3 + 9e3 * rng.unit();
            origin = centre + rng.cube().normalize_or(Vec3::Z) * distance;
            leaf.target(centre, rng) - origin
        }
    };
    if direction == Vec3::ZERO {
        direction = Vec3::Z;
    }
    let scale = (origin - centre).length() + (hi - lo).length();
    Query {
        origin,
        direction,
        range: pointer_range(rng, scale),
    }
}

/// What the C side is told about the CSG tables.
#[derive(Default)]
pub struct CsgSummary {
    pub programs: usize,
    pub cases: usize,
    pub hits: usize,
}

/// The CSG tables (pointer_vectors.h), appended to `vectors.c`: each
/// program's records and steps, rayhit's status for it, and rays with
/// rayhit's `Csg::closest_leaf_hit` answers (`shape` the leaf's record).
fn csg_tables() -> Outcome<(String, CsgSummary)> {
    let mut rng = Rng(0x7261_7968_6974_0c59);
    let mut shapes_c = String::new();
    let mut steps_c = String::new();
    let mut programs_c = String::new();
    let mut cases_c = String::new();
    let (mut shape_count, mut step_count) = (0, 0);
    let mut summary = CsgSummary::default();
    for scene in csg_scenes() {
        let solids = scene
            .shapes
            .iter()
            .map(Shape::solid)
            .collect::<Result<Vec<_>, _>>()?;
        let steps: Vec<Step<'_>> = scene
            .steps
            .iter()
            .map(|&(op, leaf)| match op {
                CSG_LEAF => Step::Leaf(&*solids[leaf as usize]),
                CSG_UNION => Step::Union,
                CSG_INTERSECTION => Step::Intersection,
                _ => Step::Difference,
            })
            .collect();
        let program = CsgProgram::new(&steps);
        let status = match &program {
            Ok(_) => RH_OK,
            Err(e) => csg_status(*e),
        };
        for shape in &scene.shapes {
            let (tag, flags, words) = shape.record();
            let words = words.map(|w| format!("0x{w:08x}u")).join(", ");
            writeln!(shapes_c, "    {{{tag}u, {flags}u, {{{words}}}}},").unwrap();
        }
        for (op, leaf) in &scene.steps {
            writeln!(steps_c, "    {{{op}u, {leaf}u}},").unwrap();
        }
        writeln!(
            programs_c,
            "    {{{shape_count}u, {}u, {step_count}u, {}u, {status}u}}, /* {} */",
            scene.shapes.len(),
            scene.steps.len(),
            scene.name
        )
        .unwrap();
        shape_count += scene.shapes.len();
        step_count += scene.steps.len();
        for _ in 0..scene.rays {
            let q = csg_query(&scene, &mut rng);
            let ray = Ray::new(q.origin, q.direction)
                .map_err(|e| format!("csg ray {:?} {:?}: {e}", q.origin, q.direction))?;
            let (status, hit) = match &program {
                Err(_) => (status, None),
                Ok(csg) => match csg.closest_leaf_hit(&ray, q.range) {
                    Some(h) => (RH_OK, Some((h.hit, scene.steps[h.leaf].1 as usize))),
                    None => (RH_MISS, None),
                },
            };
            summary.hits += usize::from(status == RH_OK);
            writeln!(
                cases_c,
                "    {{{}u, {}, {status}u, {}}}, /* {} */",
                summary.programs,
                ray_bits(&q),
                answer(hit, &ray),
                scene.name
            )
            .unwrap();
            summary.cases += 1;
        }
        summary.programs += 1;
    }
    let source = format!(
        "\n/* The CSG tables (pointer_vectors.h): rayhit's Csg::closest_leaf_hit\n\
         \x20* answers, as bits. */\n\
         const rh_vec_shape rh_pvec_csg_shapes[] = {{\n{shapes_c}}};\n\
         const size_t rh_pvec_csg_shape_count = {shape_count};\n\n\
         const rh_csg_step rh_pvec_csg_steps[] = {{\n{steps_c}}};\n\
         const size_t rh_pvec_csg_step_count = {step_count};\n\n\
         const rh_pvec_csg_program rh_pvec_csg_programs[] = {{\n{programs_c}}};\n\
         const size_t rh_pvec_csg_program_count = {};\n\n\
         const rh_pvec_csg_case rh_pvec_csg_cases[] = {{\n{cases_c}}};\n\
         const size_t rh_pvec_csg_case_count = {};\n",
        summary.programs, summary.cases
    );
    Ok((source, summary))
}
