//! Finds a NaN or infinite number anywhere in a summary before it is printed: serde_json
//! writes them as `null`, which would pass a failed computation off as "no value".

use std::fmt;

use serde::ser::{self, Serialize};

/// The path (`a.b[2]`) and value of the first non-finite number in `value`, if any.
pub fn first_non_finite<T: Serialize + ?Sized>(value: &T) -> Option<(String, f64)> {
    let mut c = Checker { path: Vec::new() };
    match value.serialize(&mut c) {
        Err(Stop::Found(path, v)) => Some((path, v)),
        _ => None,
    }
}

struct Checker {
    path: Vec<String>,
}

#[derive(Debug)]
enum Stop {
    Found(String, f64),
    Other(String),
}

impl fmt::Display for Stop {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Stop::Found(p, v) => write!(f, "{p} = {v}"),
            Stop::Other(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for Stop {}

impl ser::Error for Stop {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        Stop::Other(msg.to_string())
    }
}

impl Checker {
    fn number(&self, v: f64) -> Result<(), Stop> {
        if v.is_finite() { Ok(()) } else { Err(Stop::Found(self.path.concat(), v)) }
    }
    fn nested<T: Serialize + ?Sized>(&mut self, segment: String, value: &T) -> Result<(), Stop> {
        self.path.push(segment);
        value.serialize(&mut *self)?;
        self.path.pop();
        Ok(())
    }
    fn field(&self, name: &str) -> String {
        if self.path.is_empty() { name.to_string() } else { format!(".{name}") }
    }
}

macro_rules! fine {
    ($($name:ident: $t:ty),*) => { $(fn $name(self, _: $t) -> Result<(), Stop> { Ok(()) })* };
}

impl<'a> ser::Serializer for &'a mut Checker {
    type Ok = ();
    type Error = Stop;
    type SerializeSeq = Seq<'a>;
    type SerializeTuple = Seq<'a>;
    type SerializeTupleStruct = Seq<'a>;
    type SerializeTupleVariant = Seq<'a>;
    type SerializeMap = Seq<'a>;
    type SerializeStruct = Seq<'a>;
    type SerializeStructVariant = Seq<'a>;

    fine!(serialize_bool: bool, serialize_i8: i8, serialize_i16: i16, serialize_i32: i32, serialize_i64: i64,
          serialize_u8: u8, serialize_u16: u16, serialize_u32: u32, serialize_u64: u64, serialize_char: char,
          serialize_str: &str, serialize_bytes: &[u8]);
    fn serialize_f32(self, v: f32) -> Result<(), Stop> {
        self.number(v as f64)
    }
    fn serialize_f64(self, v: f64) -> Result<(), Stop> {
        self.number(v)
    }
    fn serialize_none(self) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<(), Stop> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(self, _: &'static str, value: &T) -> Result<(), Stop> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        value: &T,
    ) -> Result<(), Stop> {
        let segment = self.field(variant);
        self.nested(segment, value)
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Seq<'a>, Stop> {
        Ok(Seq { c: self, index: 0, key: None })
    }
    fn serialize_tuple(self, _: usize) -> Result<Seq<'a>, Stop> {
        self.serialize_seq(None)
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Seq<'a>, Stop> {
        self.serialize_seq(None)
    }
    fn serialize_tuple_variant(self, _: &'static str, _: u32, _: &'static str, _: usize) -> Result<Seq<'a>, Stop> {
        self.serialize_seq(None)
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Seq<'a>, Stop> {
        self.serialize_seq(None)
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Seq<'a>, Stop> {
        self.serialize_seq(None)
    }
    fn serialize_struct_variant(self, _: &'static str, _: u32, _: &'static str, _: usize) -> Result<Seq<'a>, Stop> {
        self.serialize_seq(None)
    }
}

/// Any compound value: elements are numbered, fields and map entries named.
struct Seq<'a> {
    c: &'a mut Checker,
    index: usize,
    key: Option<String>,
}

impl Seq<'_> {
    fn element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Stop> {
        let segment = format!("[{}]", self.index);
        self.index += 1;
        self.c.nested(segment, value)
    }
    fn named<T: Serialize + ?Sized>(&mut self, name: &str, value: &T) -> Result<(), Stop> {
        let segment = self.c.field(name);
        self.c.nested(segment, value)
    }
}

macro_rules! elements {
    ($($trait:ident :: $method:ident),*) => { $(
        impl ser::$trait for Seq<'_> {
            type Ok = ();
            type Error = Stop;
            fn $method<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Stop> {
                self.element(value)
            }
            fn end(self) -> Result<(), Stop> {
                Ok(())
            }
        }
    )* };
}
elements!(
    SerializeSeq::serialize_element,
    SerializeTuple::serialize_element,
    SerializeTupleStruct::serialize_field,
    SerializeTupleVariant::serialize_field
);

macro_rules! fields {
    ($($trait:ident),*) => { $(
        impl ser::$trait for Seq<'_> {
            type Ok = ();
            type Error = Stop;
            fn serialize_field<T: Serialize + ?Sized>(&mut self, name: &'static str, value: &T) -> Result<(), Stop> {
                self.named(name, value)
            }
            fn end(self) -> Result<(), Stop> {
                Ok(())
            }
        }
    )* };
}
fields!(SerializeStruct, SerializeStructVariant);

impl ser::SerializeMap for Seq<'_> {
    type Ok = ();
    type Error = Stop;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), Stop> {
        // Keys are strings or numbers in our summaries; JSON writes them as text.
        self.key = Some(serde_json::to_value(key).map(|k| k.as_str().map_or_else(|| k.to_string(), str::to_string)).unwrap_or_default());
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Stop> {
        let key = self.key.take().unwrap_or_default();
        self.named(&key, value)
    }
    fn end(self) -> Result<(), Stop> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::first_non_finite;

    #[derive(serde::Serialize)]
    struct Inner {
        values: Vec<f64>,
        none: Option<f64>,
    }

    #[derive(serde::Serialize)]
    struct Outer {
        name: &'static str,
        inner: Inner,
        map: std::collections::BTreeMap<String, f64>,
    }

    #[test]
    fn finds_the_first_nan_with_its_path_and_nothing_in_finite_data() {
        let ok = Outer { name: "a", inner: Inner { values: vec![1.0, 2.0], none: None }, map: [("k".to_string(), 3.0)].into() };
        assert_eq!(first_non_finite(&ok), None);
        let bad = Outer { name: "a", inner: Inner { values: vec![1.0, f64::NAN], none: None }, map: Default::default() };
        let (path, v) = first_non_finite(&bad).unwrap();
        assert_eq!(path, "inner.values[1]");
        assert!(v.is_nan());
        let bad = Outer { name: "a", inner: Inner { values: vec![], none: Some(1.0) }, map: [("knee".to_string(), f64::INFINITY)].into() };
        assert_eq!(first_non_finite(&bad), Some(("map.knee".to_string(), f64::INFINITY)));
    }
}
