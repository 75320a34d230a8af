//! With the feature `defmt`, every public type implements `defmt::Format`
//! (DESIGN.md). A compile-time check: this file fails to build if one does
//! not. Run by CI as `cargo test -p rayhit --features defmt,micromath --test formats`.
#![cfg(feature = "defmt")]

use rayhit::math::{Fast, Libm};
use rayhit::{
    Bounds, Budget, Exhausted, Full, Hit, Interval, Plane, PlaneError, Ray, RayError, Span, Spans,
    Sphere, SphereError,
};

fn implements_format<T: defmt::Format + ?Sized>() {}

#[test]
fn every_public_type_is_format() {
    implements_format::<Ray>();
    implements_format::<RayError>();
    implements_format::<Interval>();
    implements_format::<Hit>();
    implements_format::<Span>();
    implements_format::<Spans<4>>();
    implements_format::<Full>();
    implements_format::<Bounds>();
    implements_format::<Budget>();
    implements_format::<Exhausted>();
    implements_format::<Libm>();
    implements_format::<Fast>();
    implements_format::<Sphere>();
    implements_format::<SphereError>();
    implements_format::<Plane>();
    implements_format::<PlaneError>();
}
