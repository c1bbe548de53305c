//! [`Discount`]: the discount factor `gamma`, a number or `"auto"`, which follows the map.
//!
//! A discount of `gamma` looks about `1 / (1 - gamma)` steps ahead: 0.98 sees 50 steps,
//! fewer than a 76-step detour needs before its goal's reward reaches the start. `"auto"`
//! makes that horizon [`Discount::AUTO_HORIZONS`] times the map's optimal number of steps,
//! and never shorter than [`Discount::AUTO_FLOOR`]'s: on short maps it is 0.98.

use std::fmt;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// The discount factor: a number in `[0, 1]`, or `"auto"`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Discount {
    /// This discount on every map.
    Fixed(f64),
    /// A horizon `1 / (1 - gamma)` of [`Discount::AUTO_HORIZONS`] optimal paths' worth of
    /// steps, at least [`Discount::AUTO_FLOOR`]; the floor where the map is not one known
    /// map (training over many maps).
    Auto,
}

impl Discount {
    /// The smallest discount `auto` gives (a horizon of 50 steps).
    pub const AUTO_FLOOR: f64 = 0.98;
    /// How many optimal paths' worth of steps the horizon of `auto` spans.
    pub const AUTO_HORIZONS: f64 = 2.0;

    /// The discount on a map whose optimal path takes `optimal_steps` steps (`None`: no one
    /// map, or not known; then `auto` is its floor).
    pub fn value(self, optimal_steps: Option<f64>) -> f64 {
        match self {
            Discount::Fixed(g) => g,
            Discount::Auto => match optimal_steps {
                Some(steps) if steps.is_finite() && steps > 0.0 => {
                    (1.0 - 1.0 / (Self::AUTO_HORIZONS * steps)).max(Self::AUTO_FLOOR)
                }
                _ => Self::AUTO_FLOOR,
            },
        }
    }

    /// The fixed value, or `auto`'s floor: what an agent built without a map uses.
    pub fn fixed(self) -> f64 {
        self.value(None)
    }
}

impl Serialize for Discount {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Discount::Fixed(g) => s.serialize_f64(*g),
            Discount::Auto => s.serialize_str("auto"),
        }
    }
}

impl<'de> Deserialize<'de> for Discount {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl serde::de::Visitor<'_> for Visitor {
            type Value = Discount;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a number in [0, 1] or \"auto\"")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Discount, E> {
                Ok(Discount::Fixed(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Discount, E> {
                Ok(Discount::Fixed(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Discount, E> {
                Ok(Discount::Fixed(v as f64))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Discount, E> {
                if v == "auto" {
                    Ok(Discount::Auto)
                } else {
                    Err(E::custom(format!(
                        "expected a number in [0, 1] or \"auto\", found \"{v}\""
                    )))
                }
            }
        }
        d.deserialize_any(Visitor)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn auto_spans_two_optimal_paths_and_never_drops_below_the_floor() {
        // 100 optimal steps: a horizon of 200, gamma 0.995.
        assert!((Discount::Auto.value(Some(100.0)) - 0.995).abs() < 1e-12);
        let g = Discount::Auto.value(Some(76.0));
        assert!((1.0 / (1.0 - g) - 152.0).abs() < 1e-6);
        // 20 steps would be a horizon of 40: the floor's 50 instead.
        assert_eq!(Discount::Auto.value(Some(20.0)), Discount::AUTO_FLOOR);
        for unknown in [None, Some(0.0), Some(f64::NAN), Some(f64::INFINITY)] {
            assert_eq!(Discount::Auto.value(unknown), Discount::AUTO_FLOOR);
        }
        assert_eq!(Discount::Fixed(0.9).value(Some(1000.0)), 0.9);
    }

    #[derive(Serialize, Deserialize, PartialEq, Debug)]
    struct Holder {
        gamma: Discount,
    }

    #[test]
    fn reads_numbers_and_auto_and_writes_them_back() {
        for (src, want) in [
            ("gamma = 0.99", Discount::Fixed(0.99)),
            ("gamma = 1", Discount::Fixed(1.0)),
            ("gamma = \"auto\"", Discount::Auto),
        ] {
            let h: Holder = toml::from_str(src).expect(src);
            assert_eq!(h.gamma, want);
            let back: Holder =
                toml::from_str(&toml::to_string(&h).expect("writes")).expect("reads");
            assert_eq!(back, h);
        }
        let err = toml::from_str::<Holder>("gamma = \"long\"").expect_err("not a discount");
        assert!(err.to_string().contains("\"auto\""), "{err}");
    }
}
