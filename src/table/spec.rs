//! The deck form of a table (serde) and the per-dimension choices: method, extremity,
//! breakpoints.

use std::fmt;
use std::marker::PhantomData;

use serde::de::{self, value::MapAccessDeserializer, value::SeqAccessDeserializer};
use serde::de::{IntoDeserializer, MapAccess, SeqAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize};

/// A table as written in a deck.
///
/// ```toml
/// name = "cd"
/// args = ["mach", "alpha_deg"]
/// breakpoints = [[0.0, 0.8, 1.2, 2.0], { start = 0.0, step = 5.0, count = 3 }]
/// values = [[0.30, 0.35, 0.42], [0.32, 0.38, 0.46], [0.60, 0.66, 0.75], [0.45, 0.50, 0.58]]
/// method = ["akima", "linear"]
/// extremity = "clamp"
/// ```
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TableSpec {
    /// Name used in error messages and prints; optional.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Unit of the tabulated value, for prints only; optional.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub units: Option<String>,
    /// Argument of each dimension: the name of a computed variable (bound by the caller).
    pub args: Vec<String>,
    /// Breakpoints of each dimension, same order as `args`.
    pub breakpoints: Vec<Breakpoints>,
    /// Tabulated values: one flat row-major array (last dimension fastest) or nested arrays
    /// (outermost = first dimension).
    pub values: Values,
    /// Interpolation method: one for all dimensions or one per dimension.
    pub method: PerDim<Method>,
    /// Behaviour outside the breakpoint range: one for all dimensions or one per dimension.
    pub extremity: PerDim<Extremity>,
}

/// Breakpoints of one dimension, strictly ascending or strictly descending.
///
/// Deck form: an array `[0.0, 0.5, 2.0]` (stored) or `{ start = 0.0, step = 0.5, count = 10 }`
/// (equally spaced; a negative step gives a descending dimension). Equally spaced breakpoint
/// `i` is `start + i as f64 * step`.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Breakpoints {
    /// Explicit breakpoints.
    Stored(Vec<f64>),
    /// `count` breakpoints `start + i * step`, `i = 0..count`.
    Equal {
        /// First breakpoint, in the argument's unit.
        start: f64,
        /// Spacing, non-zero; negative for descending.
        step: f64,
        /// Number of breakpoints, at least 1.
        count: usize,
    },
}

impl Breakpoints {
    /// Number of breakpoints.
    pub fn len(&self) -> usize {
        match self {
            Breakpoints::Stored(v) => v.len(),
            Breakpoints::Equal { count, .. } => *count,
        }
    }

    /// True when there are no breakpoints.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct EqualRepr {
    start: f64,
    step: f64,
    count: usize,
}

impl<'de> Deserialize<'de> for Breakpoints {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Breakpoints;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("an array of breakpoints or { start, step, count }")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<Breakpoints, A::Error> {
                Vec::<f64>::deserialize(SeqAccessDeserializer::new(seq)).map(Breakpoints::Stored)
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Breakpoints, A::Error> {
                let e = EqualRepr::deserialize(MapAccessDeserializer::new(map))?;
                Ok(Breakpoints::Equal { start: e.start, step: e.step, count: e.count })
            }
        }
        d.deserialize_any(V)
    }
}

/// Tabulated values as written: flat (row-major, last dimension fastest) or nested.
///
/// A 1-D table's values are always `Flat`. `Nested` holds one entry per breakpoint of the
/// outermost remaining dimension; its innermost arrays are `Flat`.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Values {
    /// Numbers, row-major with the last dimension fastest (or the innermost nested level).
    Flat(Vec<f64>),
    /// One sub-array per breakpoint of the outermost remaining dimension.
    Nested(Vec<Values>),
}

enum Item {
    Num(f64),
    List(Values),
}

struct ValuesVisitor;

impl<'de> Visitor<'de> for ValuesVisitor {
    type Value = Values;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("an array of numbers or nested arrays of numbers")
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Values, A::Error> {
        let mut nums = Vec::new();
        let mut lists = Vec::new();
        while let Some(item) = seq.next_element::<Item>()? {
            match item {
                Item::Num(x) => nums.push(x),
                Item::List(v) => lists.push(v),
            }
            if !nums.is_empty() && !lists.is_empty() {
                return Err(de::Error::custom("table values mix numbers and arrays at the same nesting level"));
            }
        }
        Ok(if lists.is_empty() { Values::Flat(nums) } else { Values::Nested(lists) })
    }
}

impl<'de> Deserialize<'de> for Item {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Item;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number or an array of numbers")
            }
            fn visit_f64<E: de::Error>(self, x: f64) -> Result<Item, E> {
                Ok(Item::Num(x))
            }
            fn visit_i64<E: de::Error>(self, x: i64) -> Result<Item, E> {
                Ok(Item::Num(x as f64))
            }
            fn visit_u64<E: de::Error>(self, x: u64) -> Result<Item, E> {
                Ok(Item::Num(x as f64))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<Item, A::Error> {
                ValuesVisitor.visit_seq(seq).map(Item::List)
            }
        }
        d.deserialize_any(V)
    }
}

impl<'de> Deserialize<'de> for Values {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_seq(ValuesVisitor)
    }
}

/// One setting for every dimension, or one per dimension.
///
/// Deck form: a single value (`"linear"`) or an array (`["akima", "linear"]`).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum PerDim<T> {
    /// The same setting for all dimensions.
    All(T),
    /// One setting per dimension, in `args` order.
    Each(Vec<T>),
}

impl<T: Copy> PerDim<T> {
    /// Setting of dimension `dim`; `None` when the list is too short.
    pub fn get(&self, dim: usize) -> Option<T> {
        match self {
            PerDim::All(t) => Some(*t),
            PerDim::Each(v) => v.get(dim).copied(),
        }
    }

    /// `Ok` when the setting covers exactly `dims` dimensions, else the list length.
    pub(crate) fn check_len(&self, dims: usize) -> Result<(), usize> {
        match self {
            PerDim::Each(v) if v.len() != dims => Err(v.len()),
            _ => Ok(()),
        }
    }
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for PerDim<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V<T>(PhantomData<T>);
        impl<'de, T: Deserialize<'de>> Visitor<'de> for V<T> {
            type Value = PerDim<T>;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("one setting or an array with one setting per dimension")
            }
            fn visit_str<E: de::Error>(self, s: &str) -> Result<PerDim<T>, E> {
                T::deserialize(s.into_deserializer()).map(PerDim::All)
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<PerDim<T>, A::Error> {
                T::deserialize(MapAccessDeserializer::new(map)).map(PerDim::All)
            }
            fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<PerDim<T>, A::Error> {
                Vec::<T>::deserialize(SeqAccessDeserializer::new(seq)).map(PerDim::Each)
            }
        }
        d.deserialize_any(V(PhantomData))
    }
}

/// Interpolation method of one dimension.
///
/// Every method except `Constant` passes through the tabulated values at the breakpoints.
/// Deck form: `"constant"`, `"step"`, `"linear"`, `"quadratic"`, `"akima"` (alias
/// `"least_oscillatory"`), `{ polynomial = 5 }`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// One value regardless of the argument; the dimension has exactly one breakpoint.
    Constant,
    /// Zero-order hold: the value of the breakpoint at or before the argument in the table's
    /// own order (ascending table: the largest breakpoint <= x; descending table: the
    /// smallest breakpoint >= x). Needs 1 breakpoint.
    Step,
    /// Straight line between the two breakpoints around the argument. Needs 2.
    Linear,
    /// 3-point Lagrange polynomial on the breakpoint nearest the argument and its two
    /// neighbours (same as `Polynomial(2)`). Needs 3. Jumps where the nearest breakpoint
    /// changes (the interval midpoint).
    Quadratic,
    /// Akima's least-oscillatory piecewise cubic (H. Akima, "A new method of interpolation and
    /// smooth curve fitting based on local procedures", J. ACM 17(4), 589-602, 1970),
    /// with Akima's end rule (two extra slopes extrapolated linearly). C1. Needs 2 (with 2 it
    /// is linear).
    #[serde(alias = "least_oscillatory")]
    Akima,
    /// Lagrange polynomial of the given order (1..=7) on order+1 breakpoints around the
    /// argument: for odd orders centred on the interval holding the argument (continuous),
    /// for even orders centred on the nearest breakpoint (jumps at interval midpoints);
    /// shifted inwards near the ends. Needs order+1.
    Polynomial(u8),
}

impl Method {
    /// Largest Lagrange order.
    pub const MAX_ORDER: u8 = 7;

    /// Fewest breakpoints the method needs (for `Constant`, exactly this many).
    pub fn min_points(self) -> usize {
        match self {
            Method::Constant | Method::Step => 1,
            Method::Linear | Method::Akima => 2,
            Method::Quadratic => 3,
            Method::Polynomial(k) => usize::from(k) + 1,
        }
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self {
            Method::Constant => f.write_str("constant"),
            Method::Step => f.write_str("step"),
            Method::Linear => f.write_str("linear"),
            Method::Quadratic => f.write_str("quadratic"),
            Method::Akima => f.write_str("akima"),
            Method::Polynomial(k) => write!(f, "polynomial order {k}"),
        }
    }
}

/// What a dimension does with an argument outside its breakpoint range.
///
/// Deck form: `"clamp"`, `"extrapolate"`, `"error"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Extremity {
    /// Use the nearest end breakpoint's argument (the value is held flat).
    Clamp,
    /// Continue the method's end piece: the end segment (linear), the end polynomial
    /// (quadratic, polynomial), the end cubic (akima), the end value (step).
    Extrapolate,
    /// Return [`TableError::OutOfRange`](super::TableError::OutOfRange).
    Error,
}
