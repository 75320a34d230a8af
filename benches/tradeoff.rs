//! The run-time-against-error report (DESIGN.md, "The run-time-against-error
//! report"): every intersector and each of its variants, timed on the same
//! rays and measured against the f64 reference in the same run.
//!
//! `cargo bench --bench tradeoff` prints the table and writes
//! `target/tradeoff/report.csv`, `report.md` and `tradeoff.svg`.
//! `RAYHIT_BENCH_RAYS` overrides the number of rays per row (default 10⁵).
//!
//! Timing: each variant runs over all rays of a row, block by block with the
//! variants taking turns, for [`PASSES`] passes; `ns_per_ray` is the median
//! pass. The
//! whole hit (normal and error bound too) goes through `black_box`, so no
//! variant skips work whose result is unused. All variants see the same
//! `Ray` values (normalised once, outside the timing).

use parry3d::query::RayCast;
use plotters::prelude::*;
use rayhit::glam::Vec3;
use rayhit::math::Fast;
use rayhit::{Hit, Interval, Plane, Ray, Sphere, Surface};
use rayhit_reference::measure::{samples, truths, Case, Truth};
use rayhit_reference::rays::{self, PlaneCase, SphereCase};
use rayhit_reference::stats::{Sample, Stats};
use std::fmt::Write as _;
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Instant;

// Each shape's rows live in `benches/tradeoff/<shape>.rs` (the crate root is
// benches/, hence the path).
#[path = "tradeoff/boxes.rs"]
mod boxes;
#[cfg(feature = "csg")]
#[path = "tradeoff/csg.rs"]
mod csg;
#[cfg(feature = "instance")]
#[path = "tradeoff/instance.rs"]
mod instance;
#[path = "tradeoff/kdop.rs"]
mod kdop;
#[cfg(feature = "polygon")]
#[path = "tradeoff/polygon.rs"]
mod polygon;
#[cfg(feature = "polyhedron")]
#[path = "tradeoff/polyhedron.rs"]
mod polyhedron;
#[path = "tradeoff/slab.rs"]
mod slab;
#[path = "tradeoff/triangle.rs"]
mod triangle;
#[path = "tradeoff/watertight.rs"]
mod watertight;

/// Timed passes per variant; the median is reported.
const PASSES: usize = 7;

/// The header DESIGN.md fixes.
const HEADER: &str =
    "shape,variant,scale,rays,ns_per_ray,hit_rate,max_ulp,p99_ulp,wrong_class_rate,ill_conditioned_rate,exhausted_rate";

/// One line of the report.
struct Row {
    shape: &'static str,
    variant: &'static str,
    scale: f64,
    ns_per_ray: f64,
    stats: Stats,
}

/// A variant under test: its report name and its query on one prepared case
/// (t over the default interval (0, ∞)).
struct Variant<P> {
    name: &'static str,
    query: fn(&P) -> Option<f32>,
}

/// The seed's default interval, t > 0.
const P: Interval = Interval::POSITIVE;

/// Which rays the statistics count (DESIGN.md leaves ill-conditioned rays out;
/// the huge ground's bar is over all rays, since nearly all are
/// ill-conditioned there).
#[derive(Clone, Copy)]
enum Counted {
    WellConditioned,
    AllRays,
}

/// Rays per timed block: small enough that a block of prepared cases stays in
/// cache, so the report times arithmetic, not memory traffic.
const BLOCK: usize = 256;

/// Times every variant on the prepared cases (median of [`PASSES`]; within a
/// pass the variants take turns block by block, so drifts of the machine
/// reach them alike) and measures each against the truths.
fn measure_row<P>(
    shape: &'static str,
    scale: f64,
    prepared: &[P],
    truth: &[Truth],
    variants: &[Variant<P>],
    counted: Counted,
) -> Vec<Row> {
    let mut times = vec![Vec::with_capacity(PASSES); variants.len()];
    let mut answers = vec![vec![None; prepared.len()]; variants.len()];
    for _ in 0..PASSES {
        let mut pass = vec![0.0; variants.len()];
        for (b, block) in prepared.chunks(BLOCK).enumerate() {
            for (k, v) in variants.iter().enumerate() {
                let out = &mut answers[k][b * BLOCK..b * BLOCK + block.len()];
                let start = Instant::now();
                for (slot, p) in out.iter_mut().zip(block) {
                    *slot = (v.query)(black_box(p));
                }
                pass[k] += start.elapsed().as_secs_f64();
            }
        }
        for (k, seconds) in pass.into_iter().enumerate() {
            times[k].push(seconds * 1e9 / prepared.len() as f64);
        }
    }
    variants
        .iter()
        .zip(times)
        .zip(&answers)
        .map(|((v, mut t), t32)| {
            t.sort_by(f64::total_cmp);
            let all: Vec<Sample> = samples(truth, t32);
            let stats = match counted {
                Counted::WellConditioned => Stats::from_samples(&all),
                Counted::AllRays => Stats::from_samples_all_rays(&all),
            };
            Row {
                shape,
                variant: v.name,
                scale,
                ns_per_ray: t[PASSES / 2],
                stats,
            }
        })
        .collect()
}

/// The t of a hit, after the whole hit has gone through `black_box`.
fn t_of(hit: Option<Hit>) -> Option<f32> {
    black_box(hit).map(|h| h.t)
}

/// glam 0.34 (ours) to glam 0.33 (parry's): the same three f32.
fn to_parry(v: Vec3) -> parry3d::math::Vector {
    parry3d::math::Vector::new(v.x, v.y, v.z)
}

fn ray_of(origin: [f32; 3], direction: [f32; 3]) -> Ray {
    Ray::new(Vec3::from(origin), Vec3::from(direction)).expect("the distributions give valid rays")
}

/// A sphere case ready for every variant: ours and parry's.
struct SphereInput {
    sphere: Sphere,
    ray: Ray,
    ball: parry3d::shape::Ball,
    pose: parry3d::math::Pose,
    parry_ray: parry3d::query::Ray,
}

fn prepare_sphere(c: &SphereCase) -> SphereInput {
    let sphere = Sphere::new(Vec3::from(c.centre), c.radius).expect("valid sphere");
    let ray = ray_of(c.origin, c.direction);
    SphereInput {
        sphere,
        ray,
        ball: parry3d::shape::Ball::new(c.radius),
        pose: parry3d::math::Pose::from_translation(to_parry(sphere.centre())),
        parry_ray: parry3d::query::Ray::new(to_parry(ray.origin()), to_parry(ray.direction())),
    }
}

fn sphere_variants() -> Vec<Variant<SphereInput>> {
    vec![
        Variant {
            name: "naive",
            query: |s: &SphereInput| t_of(s.sphere.closest_hit_naive(&s.ray, P)),
        },
        Variant {
            name: "early_reject",
            query: |s: &SphereInput| t_of(s.sphere.closest_hit_early_reject(&s.ray, P)),
        },
        Variant {
            name: "robust",
            query: |s: &SphereInput| t_of(s.sphere.closest_hit(&s.ray, P)),
        },
        Variant {
            name: "fast_math",
            query: |s: &SphereInput| t_of(s.sphere.closest_hit_with::<Fast>(&s.ray, P)),
        },
        Variant {
            name: "parry3d",
            query: |s: &SphereInput| {
                black_box(
                    s.ball
                        .cast_ray_and_get_normal(&s.pose, &s.parry_ray, f32::MAX, true),
                )
                .map(|h| h.time_of_impact)
            },
        },
    ]
}

/// A plane case ready for every variant.
struct PlaneInput {
    plane: Plane,
    ray: Ray,
    half_space: parry3d::shape::HalfSpace,
    pose: parry3d::math::Pose,
    parry_ray: parry3d::query::Ray,
}

fn prepare_plane(c: &PlaneCase) -> PlaneInput {
    let [a, b, cc, d] = c.coeffs;
    let plane = Plane::new(a, b, cc, d).expect("valid plane");
    let ray = ray_of(c.origin, c.direction);
    // parry's half-space is {n·x ≤ 0} for a unit n, placed by a pose: here at
    // the plane's point nearest the origin (rounded, as parry must store it).
    let foot = plane.normal() * -plane.offset();
    PlaneInput {
        plane,
        ray,
        half_space: parry3d::shape::HalfSpace::new(to_parry(plane.normal())),
        pose: parry3d::math::Pose::from_translation(to_parry(foot)),
        parry_ray: parry3d::query::Ray::new(to_parry(ray.origin()), to_parry(ray.direction())),
    }
}

fn plane_variants() -> Vec<Variant<PlaneInput>> {
    vec![
        Variant {
            name: "naive",
            query: |s: &PlaneInput| t_of(s.plane.closest_hit_naive(&s.ray, P)),
        },
        Variant {
            name: "robust",
            query: |s: &PlaneInput| t_of(s.plane.closest_hit(&s.ray, P)),
        },
        Variant {
            name: "fast_math",
            query: |s: &PlaneInput| t_of(s.plane.closest_hit_with::<Fast>(&s.ray, P)),
        },
        Variant {
            name: "parry3d",
            query: |s: &PlaneInput| {
                // parry reports an origin inside the solid half-space as a hit
                // at 0; the half-space's surface crossing is what we compare.
                black_box(s.half_space.cast_ray_and_get_normal(
                    &s.pose,
                    &s.parry_ray,
                    f32::MAX,
                    false,
                ))
                .map(|h| h.time_of_impact)
                .filter(|&t| t > 0.0)
            },
        },
    ]
}

/// The truths of a distribution, with a progress line (they dominate the
/// run time: 33 reference queries per ray).
fn truths_of<C: Case>(what: &str, scale: f64, cases: &[C], seed: u64) -> Vec<Truth> {
    eprintln!(
        "reference: {what} at scale {scale:e} ({} rays)",
        cases.len()
    );
    truths(cases, seed)
}

fn main() {
    let n: usize = std::env::var("RAYHIT_BENCH_RAYS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(100_000);
    // One part alone, for tuning: the watertightness table, or a family's
    // rows printed (the box and the polyhedron against parry3d).
    match std::env::var("RAYHIT_BENCH_ONLY").as_deref() {
        Ok("watertight") => return watertight::write(&output_dir()),
        Ok("box") => return println!("{}", markdown(&boxes::rows(n))),
        #[cfg(feature = "polyhedron")]
        Ok("polyhedron") => return println!("{}", markdown(&polyhedron::rows(n))),
        #[cfg(feature = "csg")]
        Ok("csg") => return println!("{}", markdown(&csg::rows(n))),
        _ => {}
    }
    let mut rows = Vec::new();

    for (k, scale) in [1.0, 1e2, 1e4, 1e6].into_iter().enumerate() {
        let cases = rays::sphere_cases(scale, n, 1000 + k as u64);
        let truth = truths_of("sphere", scale, &cases, 2000 + k as u64);
        let prepared: Vec<_> = cases.iter().map(prepare_sphere).collect();
        rows.extend(measure_row(
            "sphere",
            scale,
            &prepared,
            &truth,
            &sphere_variants(),
            Counted::WellConditioned,
        ));

        // The same rays reversed: every one points away from the sphere, the
        // miss the notes' early rejection is for.
        if scale == 1.0 || scale == 1e4 {
            let away: Vec<SphereCase> = cases
                .iter()
                .map(|c| SphereCase {
                    direction: c.direction.map(|x| -x),
                    ..*c
                })
                .collect();
            let truth = truths_of("sphere_away", scale, &away, 2100 + k as u64);
            let prepared: Vec<_> = away.iter().map(prepare_sphere).collect();
            rows.extend(measure_row(
                "sphere_away",
                scale,
                &prepared,
                &truth,
                &sphere_variants(),
                Counted::WellConditioned,
            ));
        }
    }

    for radius in [1e4_f32, 1e5, 1e6] {
        let cases = rays::sphere_ground_cases(radius, n, radius as u64);
        let truth = truths_of("sphere_ground", f64::from(radius), &cases, 7);
        let prepared: Vec<_> = cases.iter().map(prepare_sphere).collect();
        rows.extend(measure_row(
            "sphere_ground",
            f64::from(radius),
            &prepared,
            &truth,
            &sphere_variants(),
            Counted::AllRays,
        ));
    }

    for (k, scale) in [1.0, 1e2, 1e4, 1e6].into_iter().enumerate() {
        let cases = rays::plane_cases(scale, n, 3000 + k as u64);
        let truth = truths_of("plane", scale, &cases, 4000 + k as u64);
        let prepared: Vec<_> = cases.iter().map(prepare_plane).collect();
        rows.extend(measure_row(
            "plane",
            scale,
            &prepared,
            &truth,
            &plane_variants(),
            Counted::WellConditioned,
        ));
    }

    rows.extend(boxes::rows(n));
    rows.extend(slab::rows(n));
    rows.extend(kdop::rows(n));
    rows.extend(triangle::rows(n));
    #[cfg(feature = "polygon")]
    rows.extend(polygon::rows(n));
    #[cfg(feature = "instance")]
    rows.extend(instance::rows(n));
    #[cfg(feature = "polyhedron")]
    rows.extend(polyhedron::rows(n));
    #[cfg(feature = "csg")]
    rows.extend(csg::rows(n));

    let dir = output_dir();
    std::fs::create_dir_all(&dir).expect("create target/tradeoff");
    let table = markdown(&rows);
    println!("{table}");
    std::fs::write(dir.join("report.csv"), csv(&rows)).expect("write report.csv");
    std::fs::write(dir.join("report.md"), &table).expect("write report.md");
    watertight::write(&dir);
    plot(&rows, &dir.join("tradeoff.svg")).expect("write tradeoff.svg");
    println!("wrote {}", dir.join("report.{csv,md}").display());
    println!("wrote {}", dir.join("tradeoff.svg").display());
}

/// `target/tradeoff` under the workspace's target directory.
fn output_dir() -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target"));
    target.join("tradeoff")
}

fn csv(rows: &[Row]) -> String {
    let mut out = String::from(HEADER);
    out.push('\n');
    for r in rows {
        let s = &r.stats;
        writeln!(
            out,
            "{},{},{:e},{},{:.3},{:.6},{:.3},{:.3},{:.3e},{:.6},{:.6}",
            r.shape,
            r.variant,
            r.scale,
            s.rays,
            r.ns_per_ray,
            s.hit_rate,
            s.max_ulp,
            s.p99_ulp,
            s.wrong_class_rate,
            s.ill_conditioned_rate,
            s.exhausted_rate
        )
        .unwrap();
    }
    out
}

fn markdown(rows: &[Row]) -> String {
    let mut out = String::new();
    let columns: Vec<&str> = HEADER.split(',').collect();
    writeln!(out, "| {} |", columns.join(" | ")).unwrap();
    writeln!(out, "|{}", "---|".repeat(columns.len())).unwrap();
    for r in rows {
        let s = &r.stats;
        writeln!(
            out,
            "| {} | {} | {:e} | {} | {:.2} | {:.3} | {:.2} | {:.2} | {:.1e} | {:.3} | {:.3} |",
            r.shape,
            r.variant,
            r.scale,
            s.rays,
            r.ns_per_ray,
            s.hit_rate,
            s.max_ulp,
            s.p99_ulp,
            s.wrong_class_rate,
            s.ill_conditioned_rate,
            s.exhausted_rate
        )
        .unwrap();
    }
    out
}

/// Time against error, one point per shape and variant: the mean ns/ray and
/// the worst p99 ULP over its scales (shapes whose rows hit).
fn plot(rows: &[Row], path: &std::path::Path) -> Result<(), Box<dyn std::error::Error>> {
    let mut points: Vec<(String, &'static str, f64, f64)> = Vec::new();
    for r in rows.iter().filter(|r| r.stats.hit_rate > 0.0) {
        let key = format!("{} {}", r.shape, r.variant);
        match points.iter_mut().find(|p| p.0 == key) {
            Some(p) => {
                p.2 += r.ns_per_ray;
                p.3 = p.3.max(r.stats.p99_ulp);
            }
            None => points.push((key, r.variant, r.ns_per_ray, r.stats.p99_ulp)),
        }
    }
    for p in points.iter_mut() {
        let scales = rows
            .iter()
            .filter(|r| format!("{} {}", r.shape, r.variant) == p.0)
            .count();
        p.2 /= scales as f64;
        p.3 = p.3.max(0.1);
    }
    let x_max = points.iter().map(|p| p.2).fold(1.0, f64::max) * 1.25;
    let y_max = points.iter().map(|p| p.3).fold(10.0, f64::max) * 3.0;
    let root = SVGBackend::new(path, (900, 600)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "rayhit: run time against error (worst p99 over scales)",
            ("sans-serif", 18),
        )
        .margin(16)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..x_max, (0.1..y_max).log_scale())?;
    chart
        .configure_mesh()
        .x_desc("ns per ray (median pass, mean over scales)")
        .y_desc("p99 error in ULP")
        .draw()?;
    let colour = |variant: &str| match variant {
        "naive" => RED,
        "early_reject" => MAGENTA,
        "robust" => BLUE,
        "fast_math" => CYAN,
        _ => BLACK,
    };
    chart.draw_series(points.iter().map(|(label, variant, x, y)| {
        EmptyElement::at((*x, *y))
            + Circle::new((0, 0), 4, colour(variant).filled())
            + Text::new(label.clone(), (6, -6), ("sans-serif", 11))
    }))?;
    root.present()?;
    Ok(())
}
