//! The README's table of `size_of` is true: every public type's size is
//! listed there and matches.

use core::mem::size_of;
use rayhit::math::{Fast, Libm};
use rayhit::*;

fn sizes() -> Vec<(&'static str, usize)> {
    vec![
        ("Ray", size_of::<Ray>()),
        ("Interval", size_of::<Interval>()),
        ("Hit", size_of::<Hit>()),
        ("Span", size_of::<Span>()),
        ("Spans<1>", size_of::<Spans<1>>()),
        ("Spans<4>", size_of::<Spans<4>>()),
        ("Bounds", size_of::<Bounds>()),
        ("Budget", size_of::<Budget>()),
        ("Exhausted", size_of::<Exhausted>()),
        ("Full", size_of::<Full>()),
        ("Sphere", size_of::<Sphere>()),
        ("Plane", size_of::<Plane>()),
        ("RayError", size_of::<RayError>()),
        ("SphereError", size_of::<SphereError>()),
        ("PlaneError", size_of::<PlaneError>()),
        ("Libm", size_of::<Libm>()),
        ("Fast", size_of::<Fast>()),
    ]
}

#[test]
fn readme_lists_every_size() {
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    for (name, size) in sizes() {
        let row = format!("| `{name}` | {size} |");
        assert!(readme.contains(&row), "README.md lacks the row {row}");
    }
}
