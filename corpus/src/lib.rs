//! # rayhit-corpus
//!
//! The fixed query corpus that the Cortex-M firmware (`examples/firmware/`)
//! and the host both run, and a digest of every result's bits. Comparing the
//! digests checks the README's determinism promise: x86_64, a Cortex-M4F
//! (hardware f32) and a soft-float Cortex-M0 return the same bits.
//!
//! - A [`Family`] is one kind of surface (`sphere`, `plane`, …): a generator
//!   that builds query number `i` from `i` alone, and the table of its
//!   [`Variant`]s, the public queries as plain fn pointers under their report
//!   names (`naive`, `robust`, `fast_math`, …, and `any_hit` and `spans`).
//! - Queries are built on the fly from their index, not stored: a thousand
//!   of them would not fit the micro:bit's 16 KiB of RAM, and this way the
//!   firmware needs no table in flash either. The generator draws from a
//!   SplitMix64 seeded with the index and uses only integer operations and
//!   correctly rounded f32 ones (`+ − × ÷` and rayhit's own normalisation),
//!   so it builds the same queries on every target; the digests check that
//!   as well, since a different query gives a different answer.
//! - A [`Digest`] is FNV-1a (64 bits) over the u32 words of every [`Answer`]
//!   of one variant, in corpus order: each hit's t, normal, error bound and
//!   entering flag, and a tag saying hit or miss (and which kind of answer).
//!
//! Every family has at least [`MIN_QUERIES`] queries, with hits and misses,
//! near and far (distance-to-size ratios 1 … 10⁶), rays that start inside,
//! on the surface, that graze it, and the cases peculiar to the family (for
//! the plane: parallel rays and one-sided planes).
//!
//! ```
//! use rayhit_corpus::{visit, Family, Visitor};
//!
//! // Print every (family, variant) digest, as the firmware does.
//! struct Print;
//! impl Visitor for Print {
//!     fn family<Q>(&mut self, family: &Family<Q>) {
//!         for variant in family.variants {
//!             let s = family.summary(variant);
//!             println!("{} {} {} {}/{}", family.name, variant.name, s.digest, s.hits, s.queries);
//!         }
//!     }
//! }
//! visit(&mut Print);
//! ```
//!
//! ## Adding a surface family
//!
//! A module beside `sphere.rs` with its query type, a generator
//! `fn query(i: u32) -> Q`, its variants and a `FAMILY` constant; a feature
//! in `Cargo.toml` passing through to rayhit's; one line in [`visit`]. The
//! firmware, the host check and the instruction counts pick it up from there.
#![no_std]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

use rayhit::{Hit, Spans};

mod rng;

#[cfg(feature = "box")]
pub mod boxes;
#[cfg(feature = "csg")]
pub mod csg;
#[cfg(feature = "kdop")]
pub mod kdop;
#[cfg(feature = "mesh")]
pub mod mesh;
#[cfg(feature = "oriented_box")]
pub mod oriented_box;
#[cfg(feature = "plane")]
pub mod plane;
#[cfg(feature = "polygon")]
pub mod polygon;
#[cfg(feature = "polyhedron")]
pub mod polyhedron;
#[cfg(feature = "slab")]
pub mod slab;
#[cfg(feature = "sphere")]
pub mod sphere;
#[cfg(feature = "triangle")]
pub mod triangle;

/// The least number of queries each family holds.
pub const MIN_QUERIES: u32 = 1000;

/// The capacity of the span list of an [`Answer::Spans`]. Spheres and
/// half-spaces have at most one span, so a second one would be a defect, and
/// room for it makes such a defect show up in the digest rather than as
/// [`rayhit::Full`].
pub const SPAN_CAPACITY: usize = 2;

/// The capacity of the span list of an [`Answer::SpanList`]: a CSG
/// program's spans. Twice the most that a ray of the corpus meets (2), so
/// that a defect shows up in the digest rather than as [`rayhit::Full`];
/// half the evaluator's own default lists (8), which would make every
/// [`Answer`] 400 bytes.
pub const SPAN_LIST_CAPACITY: usize = 4;

/// What one query returned, whichever public query it was.
///
/// One type for every variant, so that a family's variants are plain
/// `fn(&Q) -> Answer` pointers that the firmware can time, measure and
/// digest alike.
#[derive(Clone, Debug)]
pub enum Answer {
    /// A closest-hit query (`naive`, `early_reject`, `robust`, `fast_math`).
    Closest(Option<Hit>),
    /// `any_hit`.
    Any(bool),
    /// `spans`: the list, or [`rayhit::Full`] if it did not fit.
    Spans(Result<Spans<SPAN_CAPACITY>, rayhit::Full>),
    /// A closest hit with the barycentric weights of its point's vertices
    /// (triangles), so the digest covers those bits too.
    Barycentric(Option<(Hit, [f32; 3])>),
    /// A bounding volume's conservative t interval (k-DOPs): its two ends,
    /// or `None` if the ray certainly misses.
    Interval(Option<(f32, f32)>),
    /// A mesh's closest hit: the triangle's index, the hit and its
    /// barycentrics.
    Mesh(Option<(u32, Hit, [f32; 3])>),
    /// Every crossing of a mesh, in index order (`for_each_hit`).
    Crossings(Crossings),
    /// A CSG program's `spans`, in a longer list: the list, or
    /// [`rayhit::Full`] if it did not fit.
    SpanList(Result<Spans<SPAN_LIST_CAPACITY>, rayhit::Full>),
}

/// The capacity of [`Crossings`]: the faces of the corpus's largest mesh
/// (an octahedron), so every crossing fits and a double hit shows up in the
/// digest rather than being cut off.
pub const CROSSING_CAPACITY: usize = 8;

/// The crossings a mesh query reported: (triangle, t, entering) for each,
/// in the order reported, and how many there were in all.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Crossings {
    /// How many crossings the query reported (may exceed `len` only for a
    /// mesh larger than [`CROSSING_CAPACITY`] faces).
    pub count: u32,
    /// How many of `list` are filled.
    pub len: u32,
    /// The first `len` crossings.
    pub list: [(u32, f32, bool); CROSSING_CAPACITY],
}

impl Crossings {
    /// The recorded crossings.
    pub fn as_slice(&self) -> &[(u32, f32, bool)] {
        self.list.get(..self.len as usize).unwrap_or(&self.list)
    }
}

impl Answer {
    /// Whether the query found the surface: a hit, `true`, or at least one
    /// span (a full list counts as found).
    pub fn is_hit(&self) -> bool {
        match self {
            Answer::Closest(hit) => hit.is_some(),
            Answer::Any(any) => *any,
            Answer::Spans(Ok(spans)) => !spans.is_empty(),
            Answer::Spans(Err(_)) => true,
            Answer::Barycentric(hit) => hit.is_some(),
            Answer::Interval(interval) => interval.is_some(),
            Answer::Mesh(hit) => hit.is_some(),
            Answer::Crossings(c) => c.count > 0,
            Answer::SpanList(Ok(spans)) => !spans.is_empty(),
            Answer::SpanList(Err(_)) => true,
        }
    }
}

/// FNV-1a, 64 bits, over u32 words (each fed as its four little-endian
/// bytes). Not cryptographic: it only has to change when any bit of any
/// answer does, and to be a few lines that run the same on every target.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Digest(pub u64);

impl Digest {
    /// FNV-1a's offset basis: the digest of nothing.
    pub const EMPTY: Digest = Digest(0xcbf2_9ce4_8422_2325);
    /// FNV's 64-bit prime.
    const PRIME: u64 = 0x0000_0100_0000_01b3;

    /// Feeds one word.
    pub fn word(&mut self, word: u32) {
        for byte in word.to_le_bytes() {
            self.0 = (self.0 ^ u64::from(byte)).wrapping_mul(Self::PRIME);
        }
    }

    /// Feeds one hit: t, the normal's three components, the error bound (all
    /// as their bit patterns, so −0 differs from +0) and the entering flag.
    pub fn hit(&mut self, hit: &Hit) {
        for x in [hit.t, hit.normal.x, hit.normal.y, hit.normal.z, hit.error] {
            self.word(x.to_bits());
        }
        self.word(u32::from(hit.entering));
    }

    /// Feeds one answer: a tag naming its kind and whether it hit, then its
    /// hits.
    pub fn answer(&mut self, answer: &Answer) {
        match answer {
            Answer::Closest(None) => self.word(0x00),
            Answer::Closest(Some(hit)) => {
                self.word(0x01);
                self.hit(hit);
            }
            Answer::Any(any) => self.word(0x10 | u32::from(*any)),
            Answer::Spans(Err(_)) => self.word(0x20),
            Answer::Spans(Ok(spans)) => {
                self.word(0x21);
                // At most SPAN_CAPACITY, so the cast cannot truncate.
                self.word(spans.len() as u32);
                for span in spans.iter() {
                    self.hit(&span.enter);
                    self.hit(&span.exit);
                }
            }
            Answer::Barycentric(None) => self.word(0x30),
            Answer::Barycentric(Some((hit, weights))) => {
                self.word(0x31);
                self.hit(hit);
                for w in weights {
                    self.word(w.to_bits());
                }
            }
            Answer::Interval(None) => self.word(0x40),
            Answer::Interval(Some((t0, t1))) => {
                self.word(0x41);
                self.word(t0.to_bits());
                self.word(t1.to_bits());
            }
            Answer::Mesh(None) => self.word(0x50),
            Answer::Mesh(Some((triangle, hit, weights))) => {
                self.word(0x51);
                self.word(*triangle);
                self.hit(hit);
                for w in weights {
                    self.word(w.to_bits());
                }
            }
            Answer::Crossings(c) => {
                self.word(0x60);
                self.word(c.count);
                for (triangle, t, entering) in c.as_slice() {
                    self.word(*triangle);
                    self.word(t.to_bits());
                    self.word(u32::from(*entering));
                }
            }
            Answer::SpanList(Err(_)) => self.word(0x70),
            Answer::SpanList(Ok(spans)) => {
                self.word(0x71);
                // At most SPAN_LIST_CAPACITY, so the cast cannot truncate.
                self.word(spans.len() as u32);
                for span in spans.iter() {
                    self.hit(&span.enter);
                    self.hit(&span.exit);
                }
            }
        }
    }
}

impl Default for Digest {
    /// [`Digest::EMPTY`].
    fn default() -> Self {
        Digest::EMPTY
    }
}

impl core::fmt::Display for Digest {
    /// Sixteen lower-case hex digits, the form the firmware prints.
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "{:016x}", self.0)
    }
}

/// One public query of a family, under its report name.
pub struct Variant<Q: 'static> {
    /// The name the report and the CSV files use (`robust`, `naive`, …).
    pub name: &'static str,
    /// The query, on one corpus entry.
    pub run: fn(&Q) -> Answer,
}

/// A surface family's corpus: its queries and its variants.
pub struct Family<Q: 'static> {
    /// The shape's name in the report (`sphere`, `plane`, …).
    pub name: &'static str,
    /// The number of queries; at least [`MIN_QUERIES`].
    pub len: u32,
    /// Builds query `i` (for `i < len`) from `i` alone, the same on every
    /// target.
    pub query: fn(u32) -> Q,
    /// The variants, every public query of the surface.
    pub variants: &'static [Variant<Q>],
}

/// One variant over the whole corpus: its digest and how many queries hit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Summary {
    /// The digest of every answer, in corpus order.
    pub digest: Digest,
    /// How many answers were hits ([`Answer::is_hit`]).
    pub hits: u32,
    /// How many queries ran: the family's `len`.
    pub queries: u32,
}

impl<Q> Family<Q> {
    /// Every query, in order.
    pub fn queries(&self) -> impl Iterator<Item = Q> {
        (0..self.len).map(self.query)
    }

    /// The variant named `name`, if the family has one.
    pub fn variant(&self, name: &str) -> Option<&'static Variant<Q>> {
        self.variants.iter().find(|v| v.name == name)
    }

    /// Runs `variant` (which may be a peer's, not one of `variants`) over the
    /// whole corpus.
    pub fn summary(&self, variant: &Variant<Q>) -> Summary {
        let mut digest = Digest::EMPTY;
        let mut hits = 0;
        for query in self.queries() {
            let answer = (variant.run)(&query);
            hits += u32::from(answer.is_hit());
            digest.answer(&answer);
        }
        Summary {
            digest,
            hits,
            queries: self.len,
        }
    }
}

/// What walks the families: [`visit`] calls `family` once for each family
/// that the enabled features name. (A trait with a generic method rather than
/// a list, because each family has its own query type.)
pub trait Visitor {
    /// Called with one family.
    fn family<Q>(&mut self, family: &Family<Q>);
}

/// Calls `visitor` with every enabled family, in a fixed order.
pub fn visit(visitor: &mut impl Visitor) {
    #[cfg(feature = "sphere")]
    visitor.family(&sphere::FAMILY);
    #[cfg(feature = "plane")]
    visitor.family(&plane::FAMILY);
    #[cfg(feature = "triangle")]
    visitor.family(&triangle::FAMILY);
    #[cfg(feature = "box")]
    visitor.family(&boxes::FAMILY);
    #[cfg(feature = "slab")]
    visitor.family(&slab::FAMILY);
    #[cfg(feature = "kdop")]
    visitor.family(&kdop::FAMILY);
    #[cfg(feature = "mesh")]
    visitor.family(&mesh::FAMILY);
    #[cfg(feature = "polygon")]
    visitor.family(&polygon::FAMILY);
    #[cfg(feature = "polyhedron")]
    visitor.family(&polyhedron::FAMILY);
    #[cfg(feature = "oriented_box")]
    visitor.family(&oriented_box::FAMILY);
    #[cfg(feature = "csg")]
    visitor.family(&csg::FAMILY);
}

/// Calls `f(family, variant, summary)` for every variant of every enabled
/// family: the digests the firmware must reproduce.
pub fn digests(f: impl FnMut(&'static str, &'static str, Summary)) {
    struct All<F>(F);
    impl<F: FnMut(&'static str, &'static str, Summary)> Visitor for All<F> {
        fn family<Q>(&mut self, family: &Family<Q>) {
            for variant in family.variants {
                (self.0)(family.name, variant.name, family.summary(variant));
            }
        }
    }
    visit(&mut All(f));
}
