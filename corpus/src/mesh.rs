//! The mesh family: [`QUERIES`] rays against closed octahedra, as a
//! [`TriangleMesh`] over vertex and index slices in flash ([`MESHES`],
//! [`INDICES`]), in eight kinds taken in turn (query `i` is of kind
//! `KINDS[i % 8]`, on mesh `i / 8 % 4`).
//!
//! | kind | what | answer |
//! |---|---|---|
//! | `aimed` | at a point of a face (barycentric weights in [0, 1)), D/r = 2 … 2²¹ | mostly hit; 0 or 2 crossings |
//! | `edge` | at the f32 point v_a + s·(v_b − v_a) of a shared edge | mostly hit; 0 or 2 crossings, never 1 or 3 (watertight) |
//! | `vertex` | at a vertex, where four faces meet | half (a line outside the vertex's cone only touches it); 0 or 2 crossings |
//! | `inside` | origin inside, any direction | hit; 1 crossing |
//! | `general` | any direction from D/r = 2 … 2⁸ | mostly miss |
//! | `one_sided` | back faces culled, aimed from outside or from inside | half |
//! | `range` | aimed, with a range that ends before the mesh, starts at its target, or takes the whole line pointing away | mixed |
//! | `edge_inside` | origin inside, aimed at a shared edge or a vertex | hit; exactly 1 crossing (watertight) |
//!
//! r is the mesh's circumradius. The four meshes: the regular octahedron
//! at the origin, an irregular one around (10³, −700, 300) (coordinates
//! near 10³, as the watertightness report's far meshes), a tiny one
//! (r = 2⁻⁶), and a skewed one (the regular octahedron through a linear
//! map with non-dyadic entries) off the origin.

use crate::rng::{ray_or_axis, Rng};
use crate::{Answer, Crossings, Family, Variant};
use rayhit::glam::Vec3;
use rayhit::{Interval, Ray, TriangleMesh};

/// The number of mesh queries.
pub const QUERIES: u32 = 1024;

/// The query kinds, in the order they take turns.
pub const KINDS: [&str; 8] = [
    "aimed",
    "edge",
    "vertex",
    "inside",
    "general",
    "one_sided",
    "range",
    "edge_inside",
];

/// The family's seed (the bytes of "mesh").
const SEED: u64 = 0x6d65_7368;

/// An octahedron: its six vertices (±a, ±b, ±c about the centre, in the
/// order +a, −a, +b, −b, +c, −c), its centre and circumradius.
pub struct Octahedron {
    /// The vertices, for [`INDICES`].
    pub vertices: [Vec3; 6],
    /// The centre.
    pub centre: Vec3,
    /// The circumradius, r (to within rounding).
    pub radius: f32,
}

/// The octahedron about `c` with half-axes `a`, `b`, `c`.
const fn octahedron(centre: Vec3, a: Vec3, b: Vec3, c: Vec3, radius: f32) -> Octahedron {
    Octahedron {
        vertices: [
            Vec3::new(centre.x + a.x, centre.y + a.y, centre.z + a.z),
            Vec3::new(centre.x - a.x, centre.y - a.y, centre.z - a.z),
            Vec3::new(centre.x + b.x, centre.y + b.y, centre.z + b.z),
            Vec3::new(centre.x - b.x, centre.y - b.y, centre.z - b.z),
            Vec3::new(centre.x + c.x, centre.y + c.y, centre.z + c.z),
            Vec3::new(centre.x - c.x, centre.y - c.y, centre.z - c.z),
        ],
        centre,
        radius,
    }
}

/// The eight faces, counter-clockwise seen from outside (for a
/// right-handed a, b, c): one per octant, (±a, ±b, ±c).
pub const INDICES: [[u32; 3]; 8] = [
    [0, 2, 4],
    [1, 4, 2],
    [0, 4, 3],
    [1, 3, 4],
    [0, 5, 2],
    [1, 2, 5],
    [0, 3, 5],
    [1, 5, 3],
];

/// The four meshes (vertices computed in f32 at compile time: the same bits
/// on every target).
pub const MESHES: [Octahedron; 4] = [
    octahedron(Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z, 1.0),
    octahedron(
        Vec3::new(1000.0, -700.0, 300.0),
        Vec3::new(3.0, 0.0, 0.0),
        Vec3::new(0.0, 0.5, 0.0),
        Vec3::new(0.0, 0.0, 1.25),
        3.0,
    ),
    octahedron(
        Vec3::new(0.1, 0.2, -0.3),
        Vec3::new(0.015_625, 0.0, 0.0),
        Vec3::new(0.0, 0.015_625, 0.0),
        Vec3::new(0.0, 0.0, 0.015_625),
        0.015_625,
    ),
    octahedron(
        Vec3::new(37.5, -12.25, 80.0),
        Vec3::new(2.3, 0.4, -0.7),
        Vec3::new(-0.3, 1.9, 0.6),
        Vec3::new(0.5, -0.2, 2.7),
        2.8,
    ),
];

/// One mesh query: the arguments of every variant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshQuery {
    /// Which row of the table in the module documentation built it.
    pub kind: &'static str,
    /// Which of [`MESHES`].
    pub index: usize,
    /// The mesh (one-sided if the kind is `one_sided`).
    pub mesh: TriangleMesh<'static>,
    /// The ray.
    pub ray: Ray,
    /// The t interval.
    pub range: Interval,
}

/// The mesh family: its corpus and its variants.
pub const FAMILY: Family<MeshQuery> = Family {
    name: "mesh",
    len: QUERIES,
    query,
    variants: &VARIANTS,
};

/// Every public mesh query, under its report name.
pub const VARIANTS: [Variant<MeshQuery>; 3] = [
    Variant {
        name: "robust",
        run: robust,
    },
    Variant {
        name: "any_hit",
        run: any_hit,
    },
    Variant {
        name: "for_each_hit",
        run: for_each_hit,
    },
];

fn robust(q: &MeshQuery) -> Answer {
    Answer::Mesh(q.mesh.closest_hit(&q.ray, q.range).map(|h| {
        // Eight triangles, so the cast cannot truncate.
        (h.triangle as u32, h.hit.hit, h.hit.barycentrics)
    }))
}

fn any_hit(q: &MeshQuery) -> Answer {
    Answer::Any(q.mesh.any_hit(&q.ray, q.range))
}

fn for_each_hit(q: &MeshQuery) -> Answer {
    let mut out = Crossings::default();
    let count = q
        .mesh
        .for_each_hit(&q.ray, q.range, |triangle, t, entering| {
            if let Some(slot) = out.list.get_mut(out.len as usize) {
                *slot = (triangle as u32, t, entering);
                out.len += 1;
            }
        });
    out.count = count as u32;
    Answer::Crossings(out)
}

/// Mesh `index` of [`MESHES`] (taken modulo 4), two-sided. The meshes are
/// valid, so this never falls back to the regular octahedron's first face
/// alone (the corpus test checks that).
pub fn mesh(index: usize) -> TriangleMesh<'static> {
    let m = &MESHES[index % MESHES.len()];
    TriangleMesh::new(&m.vertices, &INDICES)
        .or_else(|_| TriangleMesh::new(&MESHES[0].vertices, &INDICES[..1]))
        .unwrap_or_else(|_| unreachable!("the regular octahedron is valid"))
}

/// Query `i` (any `i`; the corpus is `0..QUERIES`).
pub fn query(i: u32) -> MeshQuery {
    let mut rng = Rng::new(SEED, i);
    let kind = KINDS[i as usize % KINDS.len()];
    let index = (i as usize / KINDS.len()) % MESHES.len();
    let m = &MESHES[index];
    let v = &m.vertices;
    let r = m.radius;
    let outside = |rng: &mut Rng, target: Vec3, lo: i32, hi: i32| {
        target + rng.unit_vector() * (r * rng.log_uniform(lo, hi))
    };
    let mut one_sided = false;
    let (origin, direction, range) = match kind {
        "aimed" | "range" => {
            let target = face_point(&mut rng, v);
            let origin = outside(&mut rng, target, 1, 21);
            let to = target - origin;
            if kind == "aimed" {
                (origin, to, Interval::POSITIVE)
            } else {
                let d = to.length();
                match rng.below(3) {
                    0 => (origin, to, Interval::new(0.0, 0.25 * d)),
                    1 => (origin, to, Interval::new(d, f32::INFINITY)),
                    _ => (origin, -to, Interval::ALL),
                }
            }
        }
        "edge" => {
            let (a, b) = edge(&mut rng);
            let target = v[a] + (v[b] - v[a]) * rng.unit();
            let origin = outside(&mut rng, target, 1, 21);
            (origin, target - origin, Interval::POSITIVE)
        }
        "edge_inside" => {
            let (a, b) = edge(&mut rng);
            // A quarter of them at the vertex itself.
            let s = if rng.chance(1, 4) { 0.0 } else { rng.unit() };
            let target = v[a] + (v[b] - v[a]) * s;
            let origin = inside(&mut rng, m);
            (origin, target - origin, Interval::POSITIVE)
        }
        "vertex" => {
            let target = v[rng.below(6) as usize];
            let origin = outside(&mut rng, target, 1, 21);
            (origin, target - origin, Interval::POSITIVE)
        }
        "inside" => (inside(&mut rng, m), rng.direction(), Interval::POSITIVE),
        "general" => (
            outside(&mut rng, m.centre, 1, 8),
            rng.direction(),
            Interval::POSITIVE,
        ),
        _ => {
            // "one_sided": from outside at a face (its front), or from
            // inside (every face seen from behind).
            one_sided = true;
            if rng.chance(1, 2) {
                let target = face_point(&mut rng, v);
                let origin = outside(&mut rng, target, 1, 12);
                (origin, target - origin, Interval::POSITIVE)
            } else {
                (inside(&mut rng, m), rng.direction(), Interval::POSITIVE)
            }
        }
    };
    let mesh = mesh(index);
    MeshQuery {
        kind,
        index,
        mesh: if one_sided { mesh.one_sided() } else { mesh },
        ray: ray_or_axis(origin, direction),
        range,
    }
}

/// A shared edge: a vertex and one of the four not opposite it.
fn edge(rng: &mut Rng) -> (usize, usize) {
    let a = rng.below(6) as usize;
    let other = (a / 2 + 1 + rng.below(2) as usize) % 3;
    (a, 2 * other + rng.below(2) as usize)
}

/// A point of a random face, its barycentric weights in (0, 1).
fn face_point(rng: &mut Rng, v: &[Vec3; 6]) -> Vec3 {
    let [a, b, c] = INDICES[rng.below(8) as usize].map(|k| v[k as usize]);
    let (mut s, mut t) = (rng.unit(), rng.unit());
    if s + t > 1.0 {
        (s, t) = (1.0 - s, 1.0 - t);
    }
    a + (b - a) * s + (c - a) * t
}

/// A point inside: the centre plus at most 0.9 of the way to a face point.
fn inside(rng: &mut Rng, m: &Octahedron) -> Vec3 {
    let p = face_point(rng, &m.vertices);
    m.centre + (p - m.centre) * (0.9 * rng.unit())
}
