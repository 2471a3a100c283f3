//! The one JSON representation of a real number that may be non-finite (docs/design.md §7):
//! finite values are JSON numbers, NaN and the infinities are the strings `"NaN"`, `"inf"`
//! and `"-inf"`. Readers also take `null` for NaN, which is how reports of schema version 0
//! stored it (serde_json writes a NaN as `null`), and `"Infinity"`/`"-Infinity"`.

use serde::de::{self, Deserializer, Visitor};
use serde::{Deserialize, Serialize, Serializer};

/// A real number as reports store it; use through `#[serde(with = "real")]` and friends.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Real(f64);

impl Serialize for Real {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let v = self.0;
        if v.is_finite() {
            s.serialize_f64(v)
        } else if v.is_nan() {
            s.serialize_str("NaN")
        } else if v > 0.0 {
            s.serialize_str("inf")
        } else {
            s.serialize_str("-inf")
        }
    }
}

struct RealVisitor;

impl<'de> Visitor<'de> for RealVisitor {
    type Value = Real;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a number, \"NaN\", \"inf\", \"-inf\" or null")
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Real, E> {
        Ok(Real(v))
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Real, E> {
        Ok(Real(v as f64))
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Real, E> {
        Ok(Real(v as f64))
    }

    fn visit_unit<E: de::Error>(self) -> Result<Real, E> {
        Ok(Real(f64::NAN))
    }

    fn visit_none<E: de::Error>(self) -> Result<Real, E> {
        Ok(Real(f64::NAN))
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<Real, E> {
        match v {
            "NaN" | "nan" => Ok(Real(f64::NAN)),
            "inf" | "Infinity" => Ok(Real(f64::INFINITY)),
            "-inf" | "-Infinity" => Ok(Real(f64::NEG_INFINITY)),
            _ => Err(E::invalid_value(de::Unexpected::Str(v), &self)),
        }
    }
}

impl<'de> Deserialize<'de> for Real {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(RealVisitor)
    }
}

/// Writes an `f64` field.
pub(crate) fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
    Real(*v).serialize(s)
}

/// Reads an `f64` field.
pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Real::deserialize(d).map(|r| r.0)
}

/// `#[serde(with = "real::option")]` for `Option<f64>`: `null` is none.
pub(crate) mod option {
    use super::*;

    /// Writes an `Option<f64>` field.
    pub(crate) fn serialize<S: Serializer>(v: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
        v.map(Real).serialize(s)
    }

    /// Reads an `Option<f64>` field.
    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
        Option::<Real>::deserialize(d).map(|o| o.map(|r| r.0))
    }
}

/// `#[serde(with = "real::vec")]` for `Vec<f64>`.
pub(crate) mod vec {
    use super::*;

    /// Writes a `Vec<f64>` field.
    pub(crate) fn serialize<S: Serializer>(v: &[f64], s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(v.iter().map(|&x| Real(x)))
    }

    /// Reads a `Vec<f64>` field.
    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
        Vec::<Real>::deserialize(d).map(|v| v.into_iter().map(|r| r.0).collect())
    }
}

#[cfg(test)]
mod tests {
    use serde::{Deserialize, Serialize};

    #[derive(Debug, Serialize, Deserialize)]
    struct Row {
        #[serde(with = "super")]
        a: f64,
        #[serde(with = "super::option")]
        b: Option<f64>,
        #[serde(with = "super::vec")]
        c: Vec<f64>,
    }

    #[test]
    fn non_finite_values_round_trip_through_json() {
        let row = Row {
            a: f64::NAN,
            b: Some(f64::NEG_INFINITY),
            c: vec![1.5, f64::INFINITY, f64::NAN],
        };
        let text = serde_json::to_string(&row).unwrap();
        assert_eq!(text, r#"{"a":"NaN","b":"-inf","c":[1.5,"inf","NaN"]}"#);
        let back: Row = serde_json::from_str(&text).unwrap();
        assert!(back.a.is_nan());
        assert_eq!(back.b, Some(f64::NEG_INFINITY));
        assert_eq!(back.c[..2], [1.5, f64::INFINITY]);
        assert!(back.c[2].is_nan());
    }

    #[test]
    fn version_0_nulls_read_as_nan_and_none() {
        let back: Row = serde_json::from_str(r#"{"a":null,"b":null,"c":[null,2]}"#).unwrap();
        assert!(back.a.is_nan());
        assert_eq!(back.b, None);
        assert!(back.c[0].is_nan() && back.c[1] == 2.0);
        assert!(serde_json::from_str::<Row>(r#"{"a":"x","b":null,"c":[]}"#).is_err());
    }
}
