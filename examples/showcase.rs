//! The showcase: one scene rendered twice, side by side, with the same camera.
//! On the left every surface uses its robust intersector (`closest_hit`), on
//! the right the textbook form: the quadratic formula for spheres
//! (`closest_hit_naive`), Möller–Trumbore for triangles, the notes' slab test
//! for boxes, the notes' dominant-axis projection for polygons; for primary
//! and shadow rays alike.
//!
//! ```text
//! cargo run --release --example showcase [output.png]
//! ```
//!
//! The scene puts f32 cancellation where real scenes meet it:
//!
//! - the ground is a sphere of radius 10⁷ with the camera 1.4 units above it.
//!   The spacing of f32 at 10⁷ is 1, so the naive o − c rounds the camera's
//!   height to 1.0: its ground rises by 0.4 and swallows the balls' lower
//!   halves and their shadows. (At radius 10⁶ the spacing is 1/16 and the
//!   naive ground is only about 2 % off in depth, which no eye sees.)
//! - a moon of radius 10³ hangs 10⁷ away (D/r = 10⁴), far below a pixel, so
//!   each panel has a telescope inset aimed at it. There the naive
//!   discriminant b² − 4c is rounding noise: the moon dissolves into speckle.
//!
//! Near the camera stand three balls, a crate (an [`Aabb`]), a pyramid of four
//! [`Triangle`]s sharing edges, a star-shaped sign (a concave [`Polygon`]
//! owning its ten vertices), a second crate turned about the vertical (an
//! [`OrientedBox`]: the unit cube through an [`rayhit::Instance`]), a cut
//! gem (a [`ConvexPolyhedron`] of fourteen planes), two [`Csg`] parts (a
//! nut: a hexagonal prism minus a 24-sided one; a block with a ball
//! scooped out of it) and a one-sided wall (a [`Plane`]).

use rayhit::glam::{vec3, Quat, Vec3};
use rayhit::{
    Aabb, ConvexPolyhedron, Csg, Expr, Hit, Interval, OrientedBox, OwnedPolygon, Plane, Ray,
    Sphere, Surface, Triangle,
};
use std::error::Error;
use std::time::Instant;

/// Linear RGB, each channel in [0, 1].
type Color = Vec3;

/// The size of one panel, in pixels.
const PANEL: (usize, usize) = (400, 300);
/// The side of the telescope inset, in pixels.
const INSET: usize = 100;
/// The share of light that reaches surfaces in shadow.
const AMBIENT: f32 = 0.12;
/// The materials: one color an object.
const GRASS: Color = Vec3::new(0.45, 0.55, 0.3);
const RED: Color = Vec3::new(0.85, 0.2, 0.15);
const GOLD: Color = Vec3::new(0.9, 0.75, 0.3);
const BLUE: Color = Vec3::new(0.3, 0.45, 0.9);
const GREY: Color = Vec3::splat(0.7);
const MOON: Color = Vec3::new(0.9, 0.88, 0.8);
const WOOD: Color = Vec3::new(0.6, 0.4, 0.22);
const STONE: Color = Vec3::new(0.8, 0.78, 0.72);
/// Shadow rays look for an occluder anywhere towards the sun, which is at
/// infinity; a point light would end the interval at its distance.
const TOWARDS_SUN: Interval = Interval::new(0.0, f32::INFINITY);

/// Which intersectors a panel uses.
#[derive(Clone, Copy)]
enum Variant {
    Robust,
    Naive,
}

impl Variant {
    /// The panel's label.
    fn name(self) -> &'static str {
        match self {
            Variant::Robust => "ROBUST",
            Variant::Naive => "NAIVE",
        }
    }
}

/// A surface of the scene; a new kind of surface is one more variant.
enum Object {
    Sphere(Sphere),
    Plane(Plane),
    Triangle(Triangle),
    Box(Aabb),
    Polygon(OwnedPolygon<10>),
    OrientedBox(OrientedBox),
    // Boxed: 480 bytes of planes would make every object that large.
    Polyhedron(Box<ConvexPolyhedron<14>>),
    // Over leaves that live as long as the scene (leaked in `scene()`).
    Csg(Box<Csg<'static, 3>>),
}

impl Object {
    /// The closest hit in `range`, with the intersector `variant` names.
    fn closest_hit(&self, ray: &Ray, range: Interval, variant: Variant) -> Option<Hit> {
        match (self, variant) {
            (Object::Sphere(s), Variant::Robust) => s.closest_hit(ray, range),
            (Object::Sphere(s), Variant::Naive) => s.closest_hit_naive(ray, range),
            (Object::Plane(p), _) => p.closest_hit(ray, range),
            (Object::Triangle(t), Variant::Robust) => t.closest_hit(ray, range),
            (Object::Triangle(t), Variant::Naive) => {
                t.closest_hit_moller_trumbore(ray, range).map(|h| h.hit)
            }
            (Object::Box(b), Variant::Robust) => b.closest_hit(ray, range),
            (Object::Box(b), Variant::Naive) => b.closest_hit_naive(ray, range),
            (Object::Polygon(p), Variant::Robust) => p.closest_hit(ray, range),
            (Object::Polygon(p), Variant::Naive) => p.closest_hit_dominant_axis(ray, range),
            // The instance's robust form on both panels: its textbook form
            // (transform and slab test in plain f32) is a row of the report.
            (Object::OrientedBox(b), _) => b.closest_hit(ray, range),
            (Object::Polyhedron(p), Variant::Robust) => p.closest_hit(ray, range),
            (Object::Polyhedron(p), Variant::Naive) => p.closest_hit_naive(ray, range),
            // CSG has no textbook numerics of its own (its leaves are
            // robust): the single-hit evaluator on both panels.
            (Object::Csg(c), _) => c.closest_hit(ray, range),
        }
    }

    /// Whether anything lies in `range` (a shadow test), with the same intersector.
    fn any_hit(&self, ray: &Ray, range: Interval, variant: Variant) -> bool {
        match (self, variant) {
            (Object::Sphere(s), Variant::Robust) => s.any_hit(ray, range),
            (Object::Plane(p), _) => p.any_hit(ray, range),
            (Object::Triangle(t), Variant::Robust) => t.any_hit(ray, range),
            (Object::Box(b), Variant::Robust) => b.any_hit(ray, range),
            (Object::Polygon(p), Variant::Robust) => p.any_hit(ray, range),
            (Object::OrientedBox(b), _) => b.any_hit(ray, range),
            (Object::Polyhedron(p), Variant::Robust) => p.any_hit(ray, range),
            (Object::Csg(c), _) => c.any_hit(ray, range),
            (_, Variant::Naive) => self.closest_hit(ray, range, variant).is_some(),
        }
    }
}

impl From<Sphere> for Object {
    /// Lets [`Scene::add`] take a sphere as it is.
    fn from(sphere: Sphere) -> Object {
        Object::Sphere(sphere)
    }
}

impl From<Plane> for Object {
    /// Lets [`Scene::add`] take a plane as it is.
    fn from(plane: Plane) -> Object {
        Object::Plane(plane)
    }
}

impl From<Triangle> for Object {
    /// Lets [`Scene::add`] take a triangle as it is.
    fn from(triangle: Triangle) -> Object {
        Object::Triangle(triangle)
    }
}

impl From<Aabb> for Object {
    /// Lets [`Scene::add`] take a box as it is.
    fn from(aabb: Aabb) -> Object {
        Object::Box(aabb)
    }
}

impl From<OwnedPolygon<10>> for Object {
    /// Lets [`Scene::add`] take a polygon as it is.
    fn from(polygon: OwnedPolygon<10>) -> Object {
        Object::Polygon(polygon)
    }
}

impl From<OrientedBox> for Object {
    /// Lets [`Scene::add`] take an oriented box as it is.
    fn from(oriented: OrientedBox) -> Object {
        Object::OrientedBox(oriented)
    }
}

impl From<ConvexPolyhedron<14>> for Object {
    /// Lets [`Scene::add`] take a polyhedron as it is.
    fn from(polyhedron: ConvexPolyhedron<14>) -> Object {
        Object::Polyhedron(Box::new(polyhedron))
    }
}

impl From<Csg<'static, 3>> for Object {
    /// Lets [`Scene::add`] take a CSG part as it is.
    fn from(csg: Csg<'static, 3>) -> Object {
        Object::Csg(Box::new(csg))
    }
}

/// A solid that lives as long as the program: the scene's CSG leaves.
fn keep<T: 'static>(solid: T) -> &'static T {
    Box::leak(Box::new(solid))
}

/// A prism along y: the k-gon of apothem `a` about `centre` (one face
/// normal along +x), between y = centre.y ± h, as half-spaces.
fn prism(centre: Vec3, k: usize, a: f32, h: f32) -> Vec<[f32; 4]> {
    let mut planes: Vec<[f32; 4]> = (0..k)
        .map(|i| {
            let angle = std::f32::consts::TAU * i as f32 / k as f32;
            let n = vec3(angle.cos(), 0.0, angle.sin());
            [n.x, n.y, n.z, -(n.dot(centre) + a)]
        })
        .collect();
    planes.push([0.0, 1.0, 0.0, -(centre.y + h)]);
    planes.push([0.0, -1.0, 0.0, centre.y - h]);
    planes
}

/// The objects with their colors, and the direction towards the sun.
struct Scene {
    objects: Vec<(Object, Color)>,
    to_sun: Vec3,
}

/// How many rays a panel cast, by kind.
#[derive(Clone, Copy, Default)]
struct Rays {
    primary: u64,
    shadow: u64,
}

impl Scene {
    /// Adds an object of one color: one line a surface.
    fn add(&mut self, object: impl Into<Object>, color: Color) {
        self.objects.push((object.into(), color));
    }

    /// The nearest hit over all objects, with the color of the object hit.
    fn closest_hit(&self, ray: &Ray, variant: Variant) -> Option<(Hit, Color)> {
        let mut range = Interval::POSITIVE;
        let mut nearest = None;
        for (object, color) in &self.objects {
            if let Some(hit) = object.closest_hit(ray, range, variant) {
                range.max = hit.t;
                nearest = Some((hit, *color));
            }
        }
        nearest
    }

    /// Whether anything hides the sun from the origin of the shadow ray `ray`.
    fn occluded(&self, ray: &Ray, variant: Variant) -> bool {
        let mut objects = self.objects.iter();
        objects.any(|(object, _)| object.any_hit(ray, TOWARDS_SUN, variant))
    }

    /// The color seen along a primary ray: Lambert, ambient and a hard shadow, or the sky.
    fn shade(&self, ray: &Ray, variant: Variant, rays: &mut Rays) -> Color {
        rays.primary += 1;
        let Some((hit, color)) = self.closest_hit(ray, variant) else {
            return sky(ray.direction());
        };
        // Light the side the ray sees (a two-sided plane may be seen from behind).
        let facing = hit.normal.dot(ray.direction()) < 0.0;
        let lambert = if facing { hit.normal } else { -hit.normal }.dot(self.to_sun);
        if lambert <= 0.0 {
            return color * AMBIENT;
        }
        rays.shadow += 1;
        let origin = hit.offset_origin(ray, self.to_sun);
        let shadow = Ray::new(origin, self.to_sun).expect("hit points lie within MAX_COORD");
        let lit = !self.occluded(&shadow, variant);
        color * (AMBIENT + (1.0 - AMBIENT) * if lit { lambert } else { 0.0 })
    }
}

/// The background for rays that miss everything: pale at the horizon, blue above.
fn sky(direction: Vec3) -> Color {
    let k = direction.y.max(0.0).sqrt();
    vec3(0.85, 0.9, 1.0).lerp(vec3(0.25, 0.45, 0.85), k)
}

/// A pinhole camera: an eye, an orthonormal frame and a vertical field of view.
struct Camera {
    eye: Vec3,
    forward: Vec3,
    right: Vec3,
    up: Vec3,
    tan_half_fov: f32,
}

impl Camera {
    /// A camera at `eye` looking at `target`, `fov` radians high, with +y up.
    fn look_at(eye: Vec3, target: Vec3, fov: f32) -> Camera {
        let forward = (target - eye).normalize();
        let right = forward.cross(Vec3::Y).normalize();
        let up = right.cross(forward);
        let tan_half_fov = (fov / 2.0).tan();
        Camera {
            eye,
            forward,
            right,
            up,
            tan_half_fov,
        }
    }

    /// The primary ray through the centre of pixel (x, y) of a `w × h` view (y down).
    fn ray(&self, x: usize, y: usize, w: usize, h: usize) -> Ray {
        let s = self.tan_half_fov * 2.0 / h as f32;
        let dx = (x as f32 + 0.5 - w as f32 / 2.0) * s;
        let dy = (h as f32 / 2.0 - y as f32 - 0.5) * s;
        let direction = self.forward + self.right * dx + self.up * dy;
        Ray::new(self.eye, direction).expect("the eye is finite and the direction non-zero")
    }
}

/// An RGB image with 8 bits a channel, in row order.
struct Image {
    width: usize,
    height: usize,
    rgb: Vec<u8>,
}

impl Image {
    /// A black image of `width × height` pixels.
    fn new(width: usize, height: usize) -> Image {
        let rgb = vec![0; width * height * 3];
        Image { width, height, rgb }
    }

    /// Stores the linear `color` at (x, y), gamma-encoded for display.
    fn set(&mut self, x: usize, y: usize, color: Color) {
        let i = (y * self.width + x) * 3;
        for (byte, c) in self.rgb[i..i + 3].iter_mut().zip(color.to_array()) {
            *byte = (c.clamp(0.0, 1.0).powf(1.0 / 2.2) * 255.0 + 0.5) as u8;
        }
    }

    /// Writes the image as an 8-bit RGB PNG.
    fn write_png(&self, path: &str) -> Result<(), Box<dyn Error>> {
        let file = std::io::BufWriter::new(std::fs::File::create(path)?);
        let mut encoder = png::Encoder::new(file, self.width as u32, self.height as u32);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.write_header()?.write_image_data(&self.rgb)?;
        Ok(())
    }
}

/// A rectangle of pixels: left, top, width, height.
#[derive(Clone, Copy)]
struct Rect {
    x: usize,
    y: usize,
    w: usize,
    h: usize,
}

/// Renders `camera`'s view of `scene` into `rect` of `image`, counting the rays.
fn render(image: &mut Image, scene: &Scene, camera: &Camera, variant: Variant, rect: Rect) -> Rays {
    let mut rays = Rays::default();
    for y in 0..rect.h {
        for x in 0..rect.w {
            let color = scene.shade(&camera.ray(x, y, rect.w, rect.h), variant, &mut rays);
            image.set(rect.x + x, rect.y + y, color);
        }
    }
    rays
}

/// Draws a one-pixel white frame just outside `rect`, so the inset stands apart.
fn frame(image: &mut Image, rect: Rect) {
    let (x0, y0, x1, y1) = (rect.x - 1, rect.y - 1, rect.x + rect.w, rect.y + rect.h);
    for x in x0..=x1 {
        image.set(x, y0, Vec3::ONE);
        image.set(x, y1, Vec3::ONE);
    }
    for y in y0..=y1 {
        image.set(x0, y, Vec3::ONE);
        image.set(x1, y, Vec3::ONE);
    }
}

/// The 5×7 glyphs of the letters the labels use, one row of 5 bits between
/// underscores, the top row in the highest bits.
const FONT: [(char, u64); 11] = [
    ('A', 0b01110_10001_10001_11111_10001_10001_10001),
    ('B', 0b11110_10001_10001_11110_10001_10001_11110),
    ('E', 0b11111_10000_10000_11110_10000_10000_11111),
    ('I', 0b01110_00100_00100_00100_00100_00100_01110),
    ('N', 0b10001_10001_11001_10101_10011_10001_10001),
    ('O', 0b01110_10001_10001_10001_10001_10001_01110),
    ('R', 0b11110_10001_10001_11110_10100_10010_10001),
    ('S', 0b01111_10000_10000_01110_00001_00001_11110),
    ('T', 0b11111_00100_00100_00100_00100_00100_00100),
    ('U', 0b10001_10001_10001_10001_10001_10001_01110),
    ('V', 0b10001_10001_10001_10001_10001_01010_00100),
];

/// Writes `text` in [`FONT`] at twice its size on a dark box, to name a panel.
fn label(image: &mut Image, x: usize, y: usize, text: &str) {
    for py in 0..18 {
        for px in 0..text.len() * 12 + 4 {
            image.set(x + px, y + py, Vec3::splat(0.02));
        }
    }
    for (i, ch) in text.chars().enumerate() {
        let Some(&(_, bits)) = FONT.iter().find(|glyph| glyph.0 == ch) else {
            continue;
        };
        for (row, col) in (0..7).flat_map(|row| (0..5).map(move |col| (row, col))) {
            if (bits >> (34 - row * 5 - col)) & 1 == 1 {
                let (gx, gy) = (x + 4 + (i * 6 + col) * 2, y + 2 + row * 2);
                for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                    image.set(gx + dx, gy + dy, Vec3::ONE);
                }
            }
        }
    }
}

/// The scene, and the moon in it for the telescope to aim at.
fn scene() -> Result<(Scene, Sphere), Box<dyn Error>> {
    let moon = Sphere::new(vec3(0.5, 0.32, 1.0).normalize() * 1.0e7, 1.0e3)?;
    let to_sun = vec3(0.6, 0.7, -0.4).normalize();
    let objects = Vec::new();
    let mut scene = Scene { objects, to_sun };
    scene.add(Sphere::new(vec3(0.0, -1.0e7, 0.0), 1.0e7)?, GRASS);
    scene.add(Sphere::new(vec3(-1.6, 1.0, 5.5), 1.0)?, RED);
    scene.add(Sphere::new(vec3(1.2, 1.0, 7.5), 1.0)?, GOLD);
    scene.add(Sphere::new(vec3(0.3, 0.5, 4.0), 0.5)?, BLUE);
    scene.add(Plane::new(1.0, 0.0, 0.0, 5.0)?.one_sided(), GREY); // x = −5, facing +x
    scene.add(Aabb::new(vec3(-2.1, 0.0, 3.0), vec3(-1.4, 0.6, 3.7))?, WOOD);
    // A pyramid on the ground: four faces, each edge shared by two of them.
    let apex = vec3(2.4, 1.4, 5.6);
    let base = [
        vec3(1.8, 0.0, 5.0),
        vec3(3.0, 0.0, 5.0),
        vec3(3.0, 0.0, 6.2),
        vec3(1.8, 0.0, 6.2),
    ];
    for k in 0..4 {
        scene.add(Triangle::new(base[k], base[(k + 1) % 4], apex)?, STONE);
    }
    // A five-pointed star standing on one point, facing the camera (−z):
    // concave, so the crossings test decides the notches.
    let (centre, outer, inner) = (vec3(-0.4, 1.35, 8.5), 0.75, 0.3);
    let star: Vec<Vec3> = (0..10)
        .map(|k| {
            let angle = std::f32::consts::PI * (0.5 - k as f32 / 5.0);
            let r = if k % 2 == 0 { outer } else { inner };
            centre + vec3(-angle.cos(), angle.sin(), 0.0) * r
        })
        .collect();
    scene.add(OwnedPolygon::<10>::new(&star)?, GOLD);
    // A crate turned 35° about the vertical, resting on the ground.
    let turned = Quat::from_rotation_y(35f32.to_radians());
    let half = vec3(0.4, 0.3, 0.3);
    scene.add(
        OrientedBox::oriented_box(vec3(1.5, 0.3, 3.6), half, turned)?,
        WOOD,
    );
    // A gem resting on the ground: a cube with its eight corners cut,
    // fourteen half-spaces a·x + b·y + c·z + d ≤ 0 around `gem`.
    // Each corner is cut by the plane at 1.08·size from the centre along its
    // diagonal (the corner itself is at √3·size).
    let (gem, size, cut) = (vec3(-0.9, 0.45, 4.6), 0.45, 1.08 * 0.45);
    let mut planes = Vec::new();
    for axis in [Vec3::X, Vec3::Y, Vec3::Z] {
        for n in [axis, -axis] {
            planes.push([n.x, n.y, n.z, -(n.dot(gem) + size)]);
        }
    }
    for k in 0..8 {
        let sign = |bit: i32| if k & bit == 0 { 1.0 } else { -1.0 };
        let n = vec3(sign(1), sign(2), sign(4)).normalize();
        planes.push([n.x, n.y, n.z, -(n.dot(gem) + cut)]);
    }
    scene.add(ConvexPolyhedron::<14>::from_planes(&planes)?, BLUE);
    // A nut lying on the ground: a hexagonal prism minus a 24-sided one
    // (rayhit has no cylinder yet) through it.
    let nut = vec3(0.85, 0.14, 2.7);
    let body = keep(ConvexPolyhedron::<8>::from_planes(&prism(
        nut, 6, 0.3, 0.14,
    ))?);
    let hole = keep(ConvexPolyhedron::<26>::from_planes(&prism(
        nut, 24, 0.15, 0.3,
    ))?);
    scene.add(Expr::leaf(body).difference(Expr::leaf(hole)).build()?, GREY);
    // A block with a ball scooped out of its top.
    let block = keep(Aabb::new(vec3(-1.1, 0.0, 2.3), vec3(-0.5, 0.5, 2.9))?);
    let scoop = keep(Sphere::new(vec3(-0.8, 0.55, 2.6), 0.28)?);
    scene.add(
        Expr::leaf(block).difference(Expr::leaf(scoop)).build()?,
        RED,
    );
    scene.add(moon, MOON);
    Ok((scene, moon))
}

/// Renders both panels, each timed on its own, and writes the PNG.
fn main() -> Result<(), Box<dyn Error>> {
    let path = std::env::args().nth(1);
    let path = path.as_deref().unwrap_or("showcase.png");
    let (scene, moon) = scene()?;
    let eye = vec3(0.0, 1.4, 0.0);
    let view = Camera::look_at(eye, vec3(0.0, 1.0, 6.0), 55f32.to_radians());
    // The moon's disc is 2·10⁻⁴ rad across, a tenth of a pixel of the main
    // view; the telescope makes it two thirds of the inset's height.
    let fov = 3.0 * moon.radius() / moon.centre().distance(eye);
    let telescope = Camera::look_at(eye, moon.centre(), fov);
    let (w, h) = PANEL;
    let mut image = Image::new(2 * w, h);
    let mut total = Rays::default();
    for (x, variant) in [(0, Variant::Robust), (w, Variant::Naive)] {
        let panel = Rect { x, y: 0, w, h };
        let inset = Rect {
            x: x + w - INSET - 6,
            y: 6,
            w: INSET,
            h: INSET,
        };
        let start = Instant::now();
        let main = render(&mut image, &scene, &view, variant, panel);
        let zoom = render(&mut image, &scene, &telescope, variant, inset);
        let seconds = start.elapsed().as_secs_f64();
        frame(&mut image, inset);
        label(&mut image, x + 6, 6, variant.name());
        let (primary, shadow) = (main.primary + zoom.primary, main.shadow + zoom.shadow);
        let rate = (primary + shadow) as f64 / seconds / 1e6;
        let ms = seconds * 1e3;
        println!(
            "{:>6}: {primary} primary + {shadow} shadow rays in {ms:.1} ms: {rate:.2} Mrays/s",
            variant.name()
        );
        total.primary += primary;
        total.shadow += shadow;
    }
    image.write_png(path)?;
    println!(
        "image: {} x {h} pixels (two {w} x {h} panels, {INSET} x {INSET} telescope insets)",
        2 * w
    );
    println!("rays: {} primary + {} shadow", total.primary, total.shadow);
    println!("wrote {path}");
    Ok(())
}
