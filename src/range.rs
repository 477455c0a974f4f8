//! Documented ranges of numeric options: every option a user sets goes through one of
//! these, so NaN, infinities and values that would overflow or never finish are refused
//! with the option's name, its value and the range.

/// A number outside its documented range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{name} = {}: must be {expected}", number(*value))]
pub struct OutOfRange {
    pub name: String,
    pub value: f64,
    pub expected: String,
}

/// A number as a reader wants it: plain in the everyday range, in exponent form when tiny or
/// huge (`1e308`, not three hundred digits).
pub fn number(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-4..1e6).contains(&v.abs()) { format!("{v:e}") } else { format!("{v}") }
}

fn out(name: &str, value: f64, expected: String) -> OutOfRange {
    OutOfRange { name: name.to_string(), value, expected }
}

/// `value` in the closed range `[min, max]`.
pub fn within(name: &str, value: f64, min: f64, max: f64) -> Result<f64, OutOfRange> {
    if value.is_finite() && (min..=max).contains(&value) {
        Ok(value)
    } else {
        Err(out(name, value, format!("from {} to {}", number(min), number(max))))
    }
}

/// `value` in `(min, max]`: above `min`, at most `max`.
pub fn above(name: &str, value: f64, min: f64, max: f64) -> Result<f64, OutOfRange> {
    if value.is_finite() && value > min && value <= max {
        Ok(value)
    } else {
        Err(out(name, value, format!("above {} and at most {}", number(min), number(max))))
    }
}

/// A count in `[min, max]`.
pub fn count(name: &str, value: usize, min: usize, max: usize) -> Result<usize, OutOfRange> {
    if (min..=max).contains(&value) { Ok(value) } else { Err(out(name, value as f64, format!("from {min} to {max}"))) }
}

/// A value of a named kind (an enum written as `kebab-case` words) from its name, by its
/// serde names: one spelling for the command line and for files. The error lists the names.
pub fn parse_name<T: serde::de::DeserializeOwned>(name: &str) -> Result<T, String> {
    use serde::de::IntoDeserializer;
    T::deserialize(name.into_deserializer()).map_err(|e: serde::de::value::Error| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_take_their_ends_and_refuse_nan_and_infinities() {
        assert_eq!(within("x", 0.0, 0.0, 1.0), Ok(0.0));
        assert_eq!(within("x", 1.0, 0.0, 1.0), Ok(1.0));
        assert!(above("x", 0.0, 0.0, 1.0).is_err());
        assert_eq!(above("x", 1.0, 0.0, 1.0), Ok(1.0));
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1.5, -0.5] {
            let e = within("damping (s/m)", bad, 0.0, 1.0).unwrap_err();
            assert!(e.to_string().starts_with("damping (s/m) = "), "{e}");
        }
        assert!(count("steps", 0, 1, 10).unwrap_err().to_string().contains("from 1 to 10"));
    }

    #[derive(serde::Deserialize, Debug, PartialEq)]
    #[serde(rename_all = "kebab-case")]
    enum Kind {
        HuntCrossley,
        Rigid,
    }

    #[test]
    fn names_parse_by_their_serde_spelling_and_errors_list_them() {
        assert_eq!(parse_name::<Kind>("hunt-crossley"), Ok(Kind::HuntCrossley));
        let e = parse_name::<Kind>("lava").unwrap_err();
        assert!(e.contains("lava") && e.contains("hunt-crossley") && e.contains("rigid"), "{e}");
    }
}
