//! The watertightness measurement (issue 4): closed meshes, rays aimed
//! exactly at their shared edges and vertices, and the reference's verdict
//! on how many times each ray crosses the surface.
//!
//! Shared by the report (`benches/tradeoff/watertight.rs`, which writes
//! `watertight.csv`) and by `tests/watertight.rs`, so both count the same
//! rays against the same expectations. Like the rest of this crate it knows
//! nothing of rayhit: meshes are f32 arrays, and a ray is given to
//! [`Classifier::expected`] as the f32 origin and direction the core's `Ray`
//! holds.
//!
//! # Meshes
//!
//! [`meshes`] gives five closed meshes, each wound counter-clockwise seen
//! from outside, and each twice: near the origin and moved by [`FAR`]
//! (coordinates around 10³, `_far` in the name):
//!
//! | name | faces (polygons) | triangles | convex |
//! |---|---|---|---|
//! | `cube` | 6 quads | 12 (quads split on alternating diagonals) | yes |
//! | `icosphere` | 320 triangles (icosahedron subdivided twice) | 320 | yes |
//! | `sliver_prism` | 50 triangles: a triangular prism 8 long and 0.017 wide, sides split into 4 zigzag strips of slivers (aspect ratio about 115), tilted off every axis | 50 | yes |
//! | `pyramid` | a 64-gon base and 64 thin sides meeting at the apex | 126 (base fanned from one vertex) | yes |
//! | `nonconvex` | a five-pointed star prism: two concave 10-gon caps and 10 side quads | 36 (caps as a pentagon fan and five spikes) | no |
//!
//! Every vertex is computed in f64 (the far offset included) and rounded to
//! f32 once; faces and triangles index into the one vertex array, so the
//! faces sharing a vertex share its bits. The polygon faces are exactly
//! planar in f32 (quads and caps lie in axis-aligned or vertical planes;
//! everything else is a triangle). The far copies are rounded at about
//! 6·10⁻⁵, so they are the same meshes only approximately: the sliver
//! prism's straight edges get kinks and its side strips creases, which is
//! why the reference below does not assume convexity.
//!
//! # Rays
//!
//! [`aims`] gives, per mesh, rays aimed exactly at a **target**: a shared
//! vertex (a third of them) or an f32 point `a + (b − a)·λ` of a shared edge
//! (b − a, the product and the sum each rounded in f32, λ in [0.02, 0.98]),
//! edges of the triangulation (so the diagonals inside the polygon faces too).
//! A fifth of the origins are inside the mesh (in a capsule known to be well
//! inside; for the star prism it reaches from the centre into one point, so
//! that rays from it leave and re-enter the solid); the rest are outside, 2 to 6 bounding radii from the centre,
//! cycling through the eight octants around it. The ray a user builds is
//! `Ray::new(origin, target − origin)`, its direction normalised in f32, so
//! its line passes within a few f32 roundings of the target, not exactly
//! through it: the reference judges that line, the f32 origin and the f32
//! unit direction taken as exact.
//!
//! # The reference's verdict: the silhouette rule
//!
//! [`Classifier::expected`] returns the number of times the ray (t > 0)
//! crosses the closed surface in exact arithmetic, or `None` when the ray is
//! not counted. It decides in f64, from the f32 vertices, in three steps:
//!
//! 1. **The target's ring is crossed cleanly.** The ring is the set of
//!    triangles around the target (the two at an edge, the whole fan at a
//!    vertex). Every ring triangle's unit normal n must have n·d of one sign
//!    with |n·d| > [`COS_MARGIN`] = 10⁻³: the ray meets the ring from one
//!    side, away from the silhouette (where n·d changes sign) and at least
//!    0.06° from grazing ([`Skip::Grazing`], [`Skip::Silhouette`]). Then
//!    the ring projects along d onto a fan that covers a disc around the
//!    feature point X nearest the target once (X is the target for a
//!    vertex, and the target moved onto its edge in f64 for an edge point);
//!    the line must pass X within a quarter of that disc's radius, the
//!    projected distance from X to the ring's outer edges
//!    ([`Skip::OffTarget`]). It passes within about 10⁻⁶ near the origin
//!    (the f32 rounding of the direction), and within up to 10⁻⁴ in the far
//!    copies, where the f32 target itself is rounded off its edge. The ring
//!    is then crossed exactly once. The margin on n·d is what the robust
//!    test's own promise needs: rounding the sheared vertices (about
//!    u·|v − o|, u = 2⁻²⁴) must not fold the projected ring, which for the
//!    thinnest ring triangles (heights h down to 0.005 in the pyramid's
//!    base fan, seen from up to |v − o| ≈ 10; 0.017 in the prism, from up
//!    to 30) needs |n·d| well above 2u·|v − o|/h ≈ 2.5·10⁻⁴.
//! 2. **Every other triangle is decided with a margin.** For each triangle
//!    outside the ring, the three Plücker products Wᵢ = d·(a_j × a_k)
//!    (aᵢ = vᵢ − o) say on which side of each edge's line the ray's line
//!    passes; Wᵢ/|a_j × a_k| is the sine of the angle between d and the plane
//!    through o and that edge. A product is *clear* beyond
//!    [`EDGE_MARGIN`] = 10⁻⁶ of that (16 f32 roundings of the ray's
//!    direction; the f64 error is below 10⁻¹²). Two clear products of
//!    opposite signs: a miss. Otherwise, if one is not clear: the line
//!    passes within the margin of an edge or vertex of another part of the
//!    mesh, and the ray is not counted ([`Skip::NearEdge`]). Otherwise (three clear products of
//!    one sign) it is a crossing, counted if t = n·a₀/(n·d) > 0 (origins are
//!    far from the surface, so t is never near 0).
//! 3. **The count is checked against the construction.** The expected count
//!    is 1 (the ring) plus the crossings of step 2. It must be odd for an
//!    origin inside and even for one outside; a contradiction panics, since
//!    it would be a defect of this reference, not of the test subject.
//!
//! For a convex mesh this gives exactly 2 from outside and 1 from inside
//! (a unit test checks it); for the star prism, any count of the right
//! parity, up to 4 and more through two of its points. The rule is
//! conservative: a ray it counts is decided with margins far above f64's
//! error, and a ray it leaves out may well be a clean crossing (a saddle
//! vertex of the star prism, whose fan faces both ways, is left out
//! whatever the ray). [`Tally::skipped`] counts the rays left out per mesh,
//! and the report prints it: in the report's run of 10⁶ rays, 31% in all
//! (7% of the icosphere's, 32% of the pyramid's, 38–40% of the others'),
//! nearly all of them at the silhouette (most vertex rays: a cube corner's
//! three faces face one way from only two octants of eight); grazing, off
//! target and near an edge together are below 1% of the rays, except for
//! the sliver prism (4%, and 3% more off target in its far copy).
//!
//! # Example
//!
//! The report's loop, with a variant's hit count stood in for by the
//! reference's own (a real variant queries every face of the mesh with the
//! core's `Ray::new(aim.origin, aim.direction())`, and passes that ray's
//! origin and unit direction here):
//!
//! ```
//! use rayhit_reference::watertight::{aims, meshes, Classifier, Tally};
//!
//! let cube = &meshes()[0];
//! assert_eq!((cube.name, cube.faces.len(), cube.triangles.len()), ("cube", 6, 12));
//! let classifier = Classifier::new(cube);
//! let mut tally = Tally::default();
//! for aim in aims(cube, 500, 7) {
//!     let d = aim.direction().map(f64::from);
//!     let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
//!     let unit = d.map(|x| (x / len) as f32);
//!     let expected = classifier.expected(&aim, aim.origin, unit);
//!     tally.add(expected, expected.unwrap_or(0));
//! }
//! assert_eq!(tally.rays + tally.skipped, 500);
//! assert!(tally.rays > 250 && tally.leaks == 0 && tally.double_hits == 0);
//! ```

use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

/// The far copies' offset, added in f64 before the rounding to f32.
pub const FAR: [f64; 3] = [1024.5, -1536.25, 1100.0];

/// Smallest |n·d| of a ring triangle for a counted ray (step 1).
pub const COS_MARGIN: f64 = 1e-3;

/// Smallest |Wᵢ|/|a_j × a_k| of a clear edge decision (step 2).
pub const EDGE_MARGIN: f64 = 1e-6;

/// A closed, consistently wound mesh in f32.
#[derive(Clone, Debug)]
pub struct Mesh {
    /// `cube`, `icosphere`, … with `_far` for the far copies.
    pub name: &'static str,
    /// The shared vertices.
    pub vertices: Vec<[f32; 3]>,
    /// The faces as polygons (vertex indices, counter-clockwise seen from
    /// outside); each is planar in f32 exactly.
    pub faces: Vec<Vec<u32>>,
    /// The faces triangulated, wound as their faces.
    pub triangles: Vec<[u32; 3]>,
    /// Whether the mesh (before rounding) is convex.
    pub convex: bool,
    /// Centre and bounding radius, for the outside origins.
    centre: [f64; 3],
    radius: f64,
    /// A capsule well inside the mesh (segment ends, radius) for the inside
    /// origins.
    core: ([f64; 3], [f64; 3], f64),
}

/// What a ray is aimed at.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Feature {
    /// A point on the edge between these two vertices.
    Edge(u32, u32),
    /// This vertex.
    Vertex(u32),
}

/// A ray to build: from `origin` towards `target`, which lies on `feature`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aim {
    /// The f32 origin.
    pub origin: [f32; 3],
    /// The f32 point aimed at (an edge point or a vertex).
    pub target: [f32; 3],
    /// The edge or vertex the target lies on.
    pub feature: Feature,
    /// Whether the origin is inside the mesh (by construction).
    pub inside: bool,
}

impl Aim {
    /// `target − origin` in f32, the direction a user passes to `Ray::new`.
    pub fn direction(&self) -> [f32; 3] {
        [0, 1, 2].map(|i| self.target[i] - self.origin[i])
    }
}

/// Counted rays, skipped rays, and the counted rays with too few or too
/// many hits, for one variant on one mesh.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Tally {
    /// Rays the reference counts.
    pub rays: usize,
    /// Rays the reference does not count (silhouette or near another edge).
    pub skipped: usize,
    /// Counted rays with fewer hits than the reference's count.
    pub leaks: usize,
    /// Counted rays with more.
    pub double_hits: usize,
}

impl Tally {
    /// Adds one ray: the reference's count (`None`: not counted) and the
    /// hits the variant found.
    pub fn add(&mut self, expected: Option<u32>, hits: u32) {
        match expected {
            None => self.skipped += 1,
            Some(e) => {
                self.rays += 1;
                self.leaks += usize::from(hits < e);
                self.double_hits += usize::from(hits > e);
            }
        }
    }
}

// --- small f64 vector helpers -------------------------------------------

type V = [f64; 3];

fn sub(a: V, b: V) -> V {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn add(a: V, b: V) -> V {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn scale(a: V, s: f64) -> V {
    [a[0] * s, a[1] * s, a[2] * s]
}
fn dot(a: V, b: V) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: V, b: V) -> V {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn norm(a: V) -> f64 {
    dot(a, a).sqrt()
}
fn unit(a: V) -> V {
    scale(a, 1.0 / norm(a))
}
fn wide(a: [f32; 3]) -> V {
    a.map(f64::from)
}

// --- the meshes -----------------------------------------------------------

/// A mesh in f64 before placement and rounding.
struct Shape {
    name: &'static str,
    far_name: &'static str,
    vertices: Vec<V>,
    faces: Vec<Vec<u32>>,
    triangles: Vec<[u32; 3]>,
    convex: bool,
    core: (V, V, f64),
}

impl Shape {
    /// Rounds the shape, moved by `offset`, to f32.
    fn place(&self, offset: V, name: &'static str) -> Mesh {
        let vertices: Vec<[f32; 3]> = self
            .vertices
            .iter()
            .map(|&v| add(v, offset).map(|x| x as f32))
            .collect();
        let n = self.vertices.len() as f64;
        let centre = scale(
            self.vertices.iter().fold([0.0; 3], |s, &v| add(s, v)),
            1.0 / n,
        );
        let radius = self
            .vertices
            .iter()
            .map(|&v| norm(sub(v, centre)))
            .fold(0.0, f64::max);
        let (a, b, r) = self.core;
        Mesh {
            name,
            vertices,
            faces: self.faces.clone(),
            triangles: self.triangles.clone(),
            convex: self.convex,
            centre: add(centre, offset),
            radius,
            core: (add(a, offset), add(b, offset), r),
        }
    }

    /// Winds every face and triangle of a convex shape outward (away from
    /// its centroid).
    fn orient_outward(mut self) -> Shape {
        let n = self.vertices.len() as f64;
        let c = scale(
            self.vertices.iter().fold([0.0; 3], |s, &v| add(s, v)),
            1.0 / n,
        );
        let v = self.vertices.clone();
        let outward = |idx: &[u32]| {
            // Newell's normal of the polygon, against the centroid.
            let mut nrm = [0.0; 3];
            for k in 0..idx.len() {
                let p = v[idx[k] as usize];
                let q = v[idx[(k + 1) % idx.len()] as usize];
                nrm = add(nrm, cross(p, q));
            }
            dot(nrm, sub(v[idx[0] as usize], c)) > 0.0
        };
        for f in &mut self.faces {
            if !outward(f) {
                f.reverse();
            }
        }
        for t in &mut self.triangles {
            if !outward(t) {
                t.swap(1, 2);
            }
        }
        self
    }
}

/// Triangulates faces by fans from their first vertex (convex faces only).
fn fans(faces: &[Vec<u32>]) -> Vec<[u32; 3]> {
    faces
        .iter()
        .flat_map(|f| (1..f.len() - 1).map(move |k| [f[0], f[k], f[k + 1]]))
        .collect()
}

fn cube() -> Shape {
    let vertices = (0..8)
        .map(|i| [1, 2, 4].map(|b| if i & b != 0 { 1.0 } else { -1.0 }))
        .collect();
    let faces: Vec<Vec<u32>> = vec![
        vec![0, 1, 3, 2],
        vec![4, 5, 7, 6],
        vec![0, 1, 5, 4],
        vec![2, 3, 7, 6],
        vec![0, 2, 6, 4],
        vec![1, 3, 7, 5],
    ];
    // Alternating diagonals, so that both kinds of vertex (where diagonals
    // meet and where they do not) occur.
    let mut triangles = Vec::new();
    for (k, f) in faces.iter().enumerate() {
        let [a, b, c, d] = [f[0], f[1], f[2], f[3]];
        if k % 2 == 0 {
            triangles.extend([[a, b, c], [a, c, d]]);
        } else {
            triangles.extend([[a, b, d], [b, c, d]]);
        }
    }
    Shape {
        name: "cube",
        far_name: "cube_far",
        vertices,
        faces,
        triangles,
        convex: true,
        core: ([0.0; 3], [0.0; 3], 0.5),
    }
    .orient_outward()
}

fn icosphere() -> Shape {
    let phi = (1.0 + 5f64.sqrt()) / 2.0;
    let mut vertices: Vec<V> = Vec::new();
    for a in [-1.0, 1.0] {
        for b in [-phi, phi] {
            vertices.extend([[0.0, a, b], [a, b, 0.0], [b, 0.0, a]]);
        }
    }
    let mut tris: Vec<[u32; 3]> = Vec::new();
    let close = |p: V, q: V| (norm(sub(p, q)) - 2.0).abs() < 1e-9;
    for i in 0..12 {
        for j in i + 1..12 {
            for k in j + 1..12 {
                let [p, q, r] = [i, j, k].map(|x| vertices[x]);
                if close(p, q) && close(q, r) && close(p, r) {
                    tris.push([i as u32, j as u32, k as u32]);
                }
            }
        }
    }
    let mut vertices: Vec<V> = vertices.into_iter().map(unit).collect();
    for _ in 0..2 {
        let mut midpoints: Vec<((u32, u32), u32)> = Vec::new();
        let mut mid = |a: u32, b: u32, vertices: &mut Vec<V>| {
            let key = (a.min(b), a.max(b));
            if let Some(&(_, m)) = midpoints.iter().find(|(k, _)| *k == key) {
                return m;
            }
            let m = vertices.len() as u32;
            vertices.push(unit(add(vertices[a as usize], vertices[b as usize])));
            midpoints.push((key, m));
            m
        };
        let mut next = Vec::new();
        for [a, b, c] in tris {
            let ab = mid(a, b, &mut vertices);
            let bc = mid(b, c, &mut vertices);
            let ca = mid(c, a, &mut vertices);
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        tris = next;
    }
    Shape {
        name: "icosphere",
        far_name: "icosphere_far",
        vertices,
        faces: tris.iter().map(|t| t.to_vec()).collect(),
        triangles: tris,
        convex: true,
        core: ([0.0; 3], [0.0; 3], 0.5),
    }
    .orient_outward()
}

/// A triangular prism of length 8 and circumradius 0.01 (edge 0.017), its
/// axis tilted off every coordinate axis, each side split along its length
/// into 4 quads and each quad into two slivers.
fn sliver_prism() -> Shape {
    const SEGMENTS: u32 = 4;
    const LENGTH: f64 = 8.0;
    const WIDTH: f64 = 0.01;
    let axis = unit([1.0, 0.35, -0.2]);
    let u = unit(cross(axis, [0.0, 0.0, 1.0]));
    let w = cross(axis, u);
    let mut vertices = Vec::new();
    // Vertex (corner j, station k) at index j·(SEGMENTS + 1) + k.
    for j in 0..3 {
        let angle = f64::from(j) * std::f64::consts::TAU / 3.0 + 0.3;
        let (s, c) = angle.sin_cos();
        let radial = add(scale(u, WIDTH * c), scale(w, WIDTH * s));
        for k in 0..=SEGMENTS {
            let along = LENGTH * (f64::from(k) / f64::from(SEGMENTS) - 0.5);
            vertices.push(add(radial, scale(axis, along)));
        }
    }
    let at = |j: u32, k: u32| (j % 3) * (SEGMENTS + 1) + k;
    let mut triangles = Vec::new();
    for j in 0..3 {
        for k in 0..SEGMENTS {
            let [a, b, c, d] = [at(j, k), at(j, k + 1), at(j + 1, k + 1), at(j + 1, k)];
            // Zigzag: the diagonal alternates, so the long edges' inner
            // vertices have fans of different shapes.
            if k % 2 == 0 {
                triangles.extend([[a, b, c], [a, c, d]]);
            } else {
                triangles.extend([[a, b, d], [b, c, d]]);
            }
        }
    }
    triangles.push([at(0, 0), at(1, 0), at(2, 0)]);
    triangles.push([at(0, SEGMENTS), at(1, SEGMENTS), at(2, SEGMENTS)]);
    let half = scale(axis, 0.4 * LENGTH);
    Shape {
        name: "sliver_prism",
        far_name: "sliver_prism_far",
        vertices,
        faces: triangles.iter().map(|t| t.to_vec()).collect(),
        triangles,
        convex: true,
        core: (scale(half, -1.0), half, 0.002),
    }
    .orient_outward()
}

/// A pyramid: a regular 64-gon of radius 1 in z = 0 and an apex at z = 1.5.
fn pyramid() -> Shape {
    const SIDES: u32 = 64;
    let mut vertices: Vec<V> = (0..SIDES)
        .map(|k| {
            let (s, c) = (f64::from(k) * std::f64::consts::TAU / f64::from(SIDES) + 0.1).sin_cos();
            [c, s, 0.0]
        })
        .collect();
    vertices.push([0.0, 0.0, 1.5]);
    let apex = SIDES;
    let mut faces: Vec<Vec<u32>> = vec![(0..SIDES).collect()];
    faces.extend((0..SIDES).map(|k| vec![k, (k + 1) % SIDES, apex]));
    let triangles = fans(&faces);
    Shape {
        name: "pyramid",
        far_name: "pyramid_far",
        vertices,
        faces,
        triangles,
        convex: true,
        core: ([0.0, 0.0, 0.5], [0.0, 0.0, 0.5], 0.25),
    }
    .orient_outward()
}

/// A five-pointed star (outer radius 1, inner 0.4) extruded over
/// z ∈ [−0.5, 0.5]: concave caps and ten vertical side quads.
fn star_prism() -> Shape {
    const POINTS: u32 = 5;
    let n = 2 * POINTS;
    let mut vertices = Vec::new();
    for z in [-0.5, 0.5] {
        for k in 0..n {
            let r = if k % 2 == 0 { 1.0 } else { 0.4 };
            let (s, c) = (f64::from(k) * std::f64::consts::PI / f64::from(POINTS) + 0.2).sin_cos();
            vertices.push([r * c, r * s, z]);
        }
    }
    // Bottom vertex k at index k, top at n + k; the star runs
    // counter-clockwise seen from +z.
    let top: Vec<u32> = (0..n).map(|k| n + k).collect();
    let bottom: Vec<u32> = (0..n).rev().collect();
    let mut faces = vec![bottom, top];
    faces.extend((0..n).map(|k| vec![k, (k + 1) % n, n + (k + 1) % n, n + k]));
    // Caps: the inner pentagon (odd vertices) fanned, and the five spikes.
    let cap = |base: u32, flip: bool| {
        let mut out = Vec::new();
        let inner: Vec<u32> = (0..POINTS).map(|i| base + 2 * i + 1).collect();
        for k in 1..POINTS - 1 {
            out.push([inner[0], inner[k as usize], inner[k as usize + 1]]);
        }
        for i in 0..POINTS {
            let tip = base + 2 * i;
            let before = base + (2 * i + n - 1) % n;
            out.push([before, tip, base + 2 * i + 1]);
        }
        if flip {
            for t in &mut out {
                t.swap(1, 2);
            }
        }
        out
    };
    let mut triangles = cap(0, true);
    triangles.extend(cap(n, false));
    for k in 0..n {
        let [a, b, c, d] = [k, (k + 1) % n, n + (k + 1) % n, n + k];
        triangles.extend([[a, b, c], [a, c, d]]);
    }
    Shape {
        name: "nonconvex",
        far_name: "nonconvex_far",
        vertices,
        faces,
        triangles,
        convex: false,
        // From the centre into the first point (the star is star-shaped
        // from its centre, so only origins in a point see it fold).
        core: (
            [0.0; 3],
            [0.7 * 0.2f64.cos(), 0.7 * 0.2f64.sin(), 0.0],
            0.05,
        ),
    }
}

/// The five meshes near the origin, each followed by its far copy (moved by
/// [`FAR`]): ten in all.
pub fn meshes() -> Vec<Mesh> {
    [cube(), icosphere(), sliver_prism(), pyramid(), star_prism()]
        .iter()
        .flat_map(|s| [s.place([0.0; 3], s.name), s.place(FAR, s.far_name)])
        .collect()
}

impl Mesh {
    /// The edges of the triangulation, each once (smaller index first).
    ///
    /// # Panics
    ///
    /// If an edge does not have exactly two triangles, wound opposite ways
    /// (the mesh is not closed and consistently wound).
    pub fn edges(&self) -> Vec<(u32, u32)> {
        let mut directed: Vec<(u32, u32)> = self
            .triangles
            .iter()
            .flat_map(|t| (0..3).map(move |k| (t[k], t[(k + 1) % 3])))
            .collect();
        directed.sort_unstable();
        for w in directed.windows(2) {
            assert!(
                w[0] != w[1],
                "{}: edge {:?} used twice one way",
                self.name,
                w[0]
            );
        }
        for &(a, b) in &directed {
            assert!(
                directed.binary_search(&(b, a)).is_ok(),
                "{}: edge ({a}, {b}) has no opposite",
                self.name
            );
        }
        directed.into_iter().filter(|(a, b)| a < b).collect()
    }

    /// This mesh with triangle `i` removed (no longer closed): what a test
    /// of the harness itself uses.
    pub fn without_triangle(&self, i: usize) -> Vec<[u32; 3]> {
        let mut t = self.triangles.clone();
        t.remove(i);
        t
    }
}

/// `n` rays aimed at `mesh`'s edges and vertices (module docs), seeded.
pub fn aims(mesh: &Mesh, n: usize, seed: u64) -> Vec<Aim> {
    let mut rng = Pcg64::seed_from_u64(seed);
    let edges = mesh.edges();
    let vertex_count = mesh.vertices.len() as u32;
    (0..n)
        .map(|i| {
            let feature = if rng.random_range(0..3) == 0 {
                Feature::Vertex(rng.random_range(0..vertex_count))
            } else {
                let (a, b) = edges[rng.random_range(0..edges.len())];
                Feature::Edge(a, b)
            };
            let target = match feature {
                Feature::Vertex(v) => mesh.vertices[v as usize],
                Feature::Edge(a, b) => {
                    let (pa, pb) = (mesh.vertices[a as usize], mesh.vertices[b as usize]);
                    let lambda: f32 = rng.random_range(0.02..0.98);
                    [0, 1, 2].map(|k| pa[k] + (pb[k] - pa[k]) * lambda)
                }
            };
            let inside = i % 5 == 4;
            let origin = if inside {
                let (a, b, r) = mesh.core;
                let along = add(a, scale(sub(b, a), rng.random::<f64>()));
                let jitter = loop {
                    let p = [(); 3].map(|_| rng.random_range(-1.0..1.0));
                    if dot(p, p) <= 1.0 {
                        break p;
                    }
                };
                add(along, scale(jitter, r))
            } else {
                let octant = i % 8;
                let dir = unit([0, 1, 2].map(|k| {
                    let s = if octant & (1 << k) != 0 { 1.0 } else { -1.0 };
                    s * rng.random_range(0.05..1.0)
                }));
                let distance = mesh.radius * rng.random_range(2.0..6.0);
                add(mesh.centre, scale(dir, distance))
            };
            Aim {
                origin: origin.map(|x| x as f32),
                target,
                feature,
                inside,
            }
        })
        .collect()
}

/// Why [`Classifier::verdict`] does not count a ray.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Skip {
    /// A ring triangle is within [`COS_MARGIN`] of edge-on to the ray.
    Grazing,
    /// The ring faces both ways: the target is on the silhouette.
    Silhouette,
    /// The line passes the feature too far from the target for the ring to
    /// be crossed surely (a far copy's target rounded off its edge).
    OffTarget,
    /// The line passes within [`EDGE_MARGIN`] of another triangle's edge.
    NearEdge,
}

/// The reference's verdict on rays at one mesh (module docs, "the
/// silhouette rule"), with the mesh in f64 and every vertex's ring.
pub struct Classifier {
    vertices: Vec<V>,
    triangles: Vec<[u32; 3]>,
    normals: Vec<V>,
    rings: Vec<Vec<usize>>,
}

impl Classifier {
    /// Prepares `mesh` (closed and consistently wound, checked).
    pub fn new(mesh: &Mesh) -> Classifier {
        mesh.edges();
        let vertices: Vec<V> = mesh.vertices.iter().map(|&v| wide(v)).collect();
        let normals = mesh
            .triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| vertices[i as usize]);
                unit(cross(sub(b, a), sub(c, a)))
            })
            .collect();
        let mut rings = vec![Vec::new(); vertices.len()];
        for (f, t) in mesh.triangles.iter().enumerate() {
            for &v in t {
                rings[v as usize].push(f);
            }
        }
        Classifier {
            vertices,
            triangles: mesh.triangles.clone(),
            normals,
            rings,
        }
    }

    /// The number of crossings of the closed surface by the ray from
    /// `origin` along `direction` (the f32 values of the core's `Ray`, taken
    /// as exact) aimed by `aim`, or `None` if the ray is not counted: near
    /// the silhouette at its target, or passing within [`EDGE_MARGIN`] of
    /// another edge.
    ///
    /// # Panics
    ///
    /// If the count's parity contradicts `aim.inside` (a defect of the
    /// reference).
    pub fn expected(&self, aim: &Aim, origin: [f32; 3], direction: [f32; 3]) -> Option<u32> {
        self.verdict(aim, origin, direction).ok()
    }

    /// [`Classifier::expected`] with the reason a ray is not counted.
    ///
    /// # Panics
    ///
    /// As [`Classifier::expected`].
    pub fn verdict(&self, aim: &Aim, origin: [f32; 3], direction: [f32; 3]) -> Result<u32, Skip> {
        let o = wide(origin);
        let d = unit(wide(direction));
        // The point of the feature nearest the target: an f32 target is on
        // its edge only to within its rounding (6·10⁻⁵ in the far copies).
        let x = match aim.feature {
            Feature::Vertex(v) => self.vertices[v as usize],
            Feature::Edge(a, b) => {
                let (a, b) = (self.vertices[a as usize], self.vertices[b as usize]);
                let ab = sub(b, a);
                let s = (dot(sub(wide(aim.target), a), ab) / dot(ab, ab)).clamp(0.0, 1.0);
                add(a, scale(ab, s))
            }
        };
        let ring: Vec<usize> = match aim.feature {
            Feature::Vertex(v) => self.rings[v as usize].clone(),
            Feature::Edge(a, b) => self.rings[a as usize]
                .iter()
                .copied()
                .filter(|f| self.triangles[*f].contains(&b))
                .collect(),
        };
        // Step 1: the ring is met from one side, away from grazing …
        let cosines = ring.iter().map(|&f| dot(self.normals[f], d));
        let (mut front, mut back) = (false, false);
        for c in cosines {
            if c.abs() <= COS_MARGIN {
                return Err(Skip::Grazing);
            }
            front |= c < 0.0;
            back |= c > 0.0;
        }
        if front && back {
            return Err(Skip::Silhouette);
        }
        // … and the line passes well within the disc the projected ring
        // covers around the target.
        let miss = norm(cross(sub(x, o), d));
        let project = |p: V| {
            let r = sub(p, x);
            sub(r, scale(d, dot(r, d)))
        };
        let mut link = f64::INFINITY;
        for &f in &ring {
            let t = self.triangles[f];
            for k in 0..3 {
                let (p, q) = (t[k], t[(k + 1) % 3]);
                let on_target = match aim.feature {
                    Feature::Vertex(v) => p == v || q == v,
                    Feature::Edge(a, b) => (p == a && q == b) || (p == b && q == a),
                };
                if !on_target {
                    let (p, q) = (
                        project(self.vertices[p as usize]),
                        project(self.vertices[q as usize]),
                    );
                    link = link.min(distance_to_segment(p, q));
                }
            }
        }
        // (Where it does not, a far copy's target rounded off a thin ring
        // triangle, the ray is not aimed at the edge in any useful sense.)
        if miss >= 0.25 * link {
            return Err(Skip::OffTarget);
        }
        // Step 2: every other triangle, decided with a margin.
        let mut count = 1;
        for (f, t) in self.triangles.iter().enumerate() {
            if ring.contains(&f) {
                continue;
            }
            let a = t.map(|i| sub(self.vertices[i as usize], o));
            let (mut pos, mut neg, mut unclear) = (false, false, false);
            for k in 0..3 {
                let plane = cross(a[(k + 1) % 3], a[(k + 2) % 3]);
                let w = dot(d, plane);
                let margin = EDGE_MARGIN * norm(plane);
                pos |= w > margin;
                neg |= w < -margin;
                unclear |= w.abs() <= margin;
            }
            if pos && neg {
                continue;
            }
            if unclear {
                return Err(Skip::NearEdge);
            }
            let n = self.normals[f];
            if dot(n, a[0]) / dot(n, d) > 0.0 {
                count += 1;
            }
        }
        // Step 3: the parity the construction fixes.
        assert_eq!(
            count % 2 == 1,
            aim.inside,
            "reference: {count} crossings for {aim:?} along {direction:?}"
        );
        Ok(count)
    }
}

/// The distance from the origin to the segment pq.
fn distance_to_segment(p: V, q: V) -> f64 {
    let pq = sub(q, p);
    let len2 = dot(pq, pq);
    let s = if len2 > 0.0 {
        (-dot(p, pq) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    norm(add(p, scale(pq, s)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn meshes_are_closed_and_named() {
        let meshes = meshes();
        assert_eq!(meshes.len(), 10);
        for m in &meshes {
            let edges = m.edges();
            // Euler: V − E + F = 2 for a closed genus-0 triangulation.
            let euler = m.vertices.len() as i64 - edges.len() as i64 + m.triangles.len() as i64;
            assert_eq!(euler, 2, "{}", m.name);
        }
    }

    #[test]
    fn convex_counts_are_two_and_one() {
        for m in &meshes() {
            let c = Classifier::new(m);
            let mut counted = 0;
            let mut skipped = [0; 4];
            for aim in aims(m, 2000, 1) {
                // The direction normalised in f64 and rounded: close to what
                // the core's Ray holds.
                let d = unit(wide(aim.direction())).map(|x| x as f32);
                match c.verdict(&aim, aim.origin, d) {
                    Ok(e) => {
                        if m.convex {
                            assert_eq!(e, if aim.inside { 1 } else { 2 }, "{}", m.name);
                        }
                        counted += 1;
                    }
                    Err(skip) => skipped[skip as usize] += 1,
                }
            }
            // Grazing, silhouette, off target, near an edge: printed for the
            // documentation's figures.
            eprintln!("{}: {counted} counted, skipped {skipped:?}", m.name);
            assert!(counted > 500, "{}: {counted}", m.name);
        }
    }
}
