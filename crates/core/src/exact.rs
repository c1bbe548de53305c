//! Fixed-length arrays read from files with exactly their length.
//!
//! serde reads `[T; N]` by taking `N` elements and leaving the rest to the format, and some
//! formats (`toml`, `ciborium`) then drop the rest silently: `[1.0, 2.0, 3.0]` would be read
//! as the point `[1.0, 2.0]`. These readers take every element and fail on any other
//! count, naming both: use them with `#[serde(deserialize_with = "...")]` on every
//! fixed-length field of a file rlpath reads.
//!
//! ```
//! #[derive(serde::Deserialize)]
//! struct Waypoints {
//!     #[serde(deserialize_with = "rlpath_core::exact::vec_of_arrays")]
//!     points: Vec<[f64; 2]>,
//! }
//! let ok: Waypoints = serde_json::from_str(r#"{"points": [[1, 2], [3, 4]]}"#).unwrap();
//! assert_eq!(ok.points, vec![[1.0, 2.0], [3.0, 4.0]]);
//! let e = serde_json::from_str::<Waypoints>(r#"{"points": [[1, 2, 3]]}"#).err().unwrap();
//! assert!(e.to_string().contains("found 3 elements, expected exactly 2"), "{e}");
//! ```

use std::fmt;
use std::marker::PhantomData;

use serde::de::{self, Deserialize, DeserializeSeed, Deserializer, IgnoredAny, SeqAccess, Visitor};

/// An array of exactly `N` elements, as a seed so it can be used element-wise.
struct Exact<T, const N: usize>(PhantomData<T>);

impl<'de, T: Deserialize<'de>, const N: usize> DeserializeSeed<'de> for Exact<T, N> {
    type Value = [T; N];

    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<[T; N], D::Error> {
        d.deserialize_seq(self)
    }
}

impl<'de, T: Deserialize<'de>, const N: usize> Visitor<'de> for Exact<T, N> {
    type Value = [T; N];

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "an array of exactly {N} elements")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<[T; N], A::Error> {
        let mut items = Vec::with_capacity(N);
        while let Some(x) = seq.next_element::<T>()? {
            items.push(x);
            if items.len() == N {
                break;
            }
        }
        let mut count = items.len();
        if count == N {
            while seq.next_element::<IgnoredAny>()?.is_some() {
                count += 1;
            }
        }
        match <[T; N]>::try_from(items) {
            Ok(a) if count == N => Ok(a),
            _ => Err(de::Error::custom(format!(
                "found {count} elements, expected exactly {N}"
            ))),
        }
    }
}

/// Reads `[T; N]`, failing unless the file holds exactly `N` elements.
pub fn array<'de, D, T, const N: usize>(d: D) -> Result<[T; N], D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    Exact::<T, N>(PhantomData).deserialize(d)
}

/// Reads an inclusive range `[min, max]`, or one number `v` as the range `[v, v]`: a
/// parameter drawn from a range can be given a fixed value the way a user writes it.
pub fn range<'de, D, T>(d: D) -> Result<[T; 2], D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de> + Clone,
{
    struct Range<T>(PhantomData<T>);

    impl<T> Range<T> {
        fn one<'de, E: de::Error>(v: impl de::IntoDeserializer<'de, E>) -> Result<[T; 2], E>
        where
            T: Deserialize<'de> + Clone,
        {
            let x = T::deserialize(v.into_deserializer())?;
            Ok([x.clone(), x])
        }
    }

    impl<'de, T: Deserialize<'de> + Clone> Visitor<'de> for Range<T> {
        type Value = [T; 2];

        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            write!(f, "a number or a range [min, max]")
        }

        fn visit_i64<E: de::Error>(self, v: i64) -> Result<[T; 2], E> {
            Self::one(v)
        }

        fn visit_u64<E: de::Error>(self, v: u64) -> Result<[T; 2], E> {
            Self::one(v)
        }

        fn visit_f64<E: de::Error>(self, v: f64) -> Result<[T; 2], E> {
            Self::one(v)
        }

        fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<[T; 2], A::Error> {
            Exact::<T, 2>(PhantomData).visit_seq(seq)
        }
    }

    d.deserialize_any(Range::<T>(PhantomData))
}

/// Reads a list of `[T; N]`, failing unless every element holds exactly `N` elements.
pub fn vec_of_arrays<'de, D, T, const N: usize>(d: D) -> Result<Vec<[T; N]>, D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    struct List<T, const N: usize>(PhantomData<T>);

    impl<'de, T: Deserialize<'de>, const N: usize> Visitor<'de> for List<T, N> {
        type Value = Vec<[T; N]>;

        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            write!(f, "a list of arrays of exactly {N} elements")
        }

        fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
            let mut out = Vec::with_capacity(seq.size_hint().unwrap_or(0).min(1 << 16));
            while let Some(a) = seq.next_element_seed(Exact::<T, N>(PhantomData))? {
                out.push(a);
            }
            Ok(out)
        }
    }

    d.deserialize_seq(List::<T, N>(PhantomData))
}

#[cfg(test)]
mod tests {
    use serde::Deserialize;

    #[derive(Debug, Deserialize, PartialEq)]
    struct Point {
        #[serde(deserialize_with = "super::array")]
        p: [f64; 2],
    }

    #[derive(Debug, Deserialize, PartialEq)]
    struct Seed {
        #[serde(deserialize_with = "super::array")]
        s: [u8; 4],
    }

    #[derive(Debug, Deserialize, PartialEq)]
    struct Ranges {
        #[serde(deserialize_with = "super::range")]
        width: [f64; 2],
        #[serde(deserialize_with = "super::range")]
        count: [u32; 2],
    }

    #[test]
    fn a_range_is_two_numbers_or_one() {
        let r: Ranges = toml::from_str("width = 0.5\ncount = [2, 4]").unwrap();
        assert_eq!(
            r,
            Ranges {
                width: [0.5, 0.5],
                count: [2, 4]
            }
        );
        let r: Ranges = toml::from_str("width = [0.5, 1]\ncount = 3").unwrap();
        assert_eq!(
            r,
            Ranges {
                width: [0.5, 1.0],
                count: [3, 3]
            }
        );
        let r: Ranges = serde_json::from_str(r#"{"width": 2, "count": 3}"#).unwrap();
        assert_eq!(
            r,
            Ranges {
                width: [2.0, 2.0],
                count: [3, 3]
            }
        );
        for (src, want) in [
            (
                "width = [1.0, 2.0, 3.0]\ncount = 1",
                "found 3 elements, expected exactly 2",
            ),
            ("width = 1.0\ncount = -1", "invalid value"),
            ("width = 1.0\ncount = 1.5", "invalid type"),
            (
                "width = \"wide\"\ncount = 1",
                "a number or a range [min, max]",
            ),
        ] {
            let e = toml::from_str::<Ranges>(src).unwrap_err();
            assert!(e.message().contains(want), "{src}: {e}");
        }
    }

    #[test]
    fn toml_with_a_third_number_is_an_error_not_a_truncation() {
        let ok: Point = toml::from_str("p = [1.0, 2]").unwrap();
        assert_eq!(ok.p, [1.0, 2.0]);
        for (src, count) in [("p = [1.0, 2.0, 3.0]", 3), ("p = [1.0]", 1), ("p = []", 0)] {
            let e = toml::from_str::<Point>(src).unwrap_err();
            assert!(
                e.message()
                    .contains(&format!("found {count} elements, expected exactly 2")),
                "{src}: {e}"
            );
        }
    }

    #[test]
    fn json_counts_every_element() {
        let e = serde_json::from_str::<Seed>(r#"{"s": [1, 2, 3, 4, 5, 6]}"#).unwrap_err();
        assert!(
            e.to_string()
                .contains("found 6 elements, expected exactly 4"),
            "{e}"
        );
        let ok: Seed = serde_json::from_str(r#"{"s": [1, 2, 3, 4]}"#).unwrap();
        assert_eq!(ok.s, [1, 2, 3, 4]);
        assert!(serde_json::from_str::<Seed>(r#"{"s": [1, 2, 3, "x"]}"#).is_err());
    }
}
