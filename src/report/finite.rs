//! Finds a non-finite number anywhere in a report before it is printed: JSON has no NaN or
//! infinity (serde_json would write `null`), and a report that holds one is a wrong answer.
//!
//! A serde serializer that writes nothing: it walks the report as its JSON would be written and
//! stops at the first `f32`/`f64` that is not finite, with the dotted path to it.

use serde::Serialize;
use serde::ser;
use std::fmt;

/// The dotted path (`as_built.barrier.forward`, `stable_states[1].L`) of the first non-finite
/// number in `value`, or `None` when every number in it is finite.
pub fn first_non_finite<T: Serialize + ?Sized>(value: &T) -> Option<String> {
    match value.serialize(Probe { path: String::new() }) {
        Ok(()) => None,
        Err(Found(path)) => Some(path),
    }
}

/// The path of a non-finite number: the "error" that ends the walk.
#[derive(Debug)]
struct Found(String);

impl fmt::Display for Found {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "non-finite number at {}", self.0)
    }
}

impl std::error::Error for Found {}

impl ser::Error for Found {
    fn custom<T: fmt::Display>(message: T) -> Self {
        Found(message.to_string())
    }
}

/// Walks one value at `path`.
struct Probe {
    path: String,
}

impl Probe {
    fn child(&self, key: &str) -> Probe {
        let path = if self.path.is_empty() { key.to_string() } else { format!("{}.{key}", self.path) };
        Probe { path }
    }

    fn number(self, value: f64) -> Result<(), Found> {
        if value.is_finite() { Ok(()) } else { Err(Found(self.path)) }
    }
}

/// Walks the elements of a sequence, a tuple or a map, numbering them.
struct Items {
    path: String,
    index: usize,
}

impl Items {
    fn next<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        let probe = Probe { path: format!("{}[{}]", self.path, self.index) };
        self.index += 1;
        value.serialize(probe)
    }
}

impl Items {
    fn child(&self, key: &str) -> Probe {
        Probe { path: self.path.clone() }.child(key)
    }
}

/// Walks a map, naming string keys and numbering the rest.
struct Entries {
    items: Items,
    key: Option<String>,
}

/// Walks the fields of a struct, naming them.
struct Fields {
    probe: Probe,
}

macro_rules! finite_by_type {
    ($($method:ident: $ty:ty),* $(,)?) => {
        $(fn $method(self, _: $ty) -> Result<(), Found> { Ok(()) })*
    };
}

impl ser::Serializer for Probe {
    type Ok = ();
    type Error = Found;
    type SerializeSeq = Items;
    type SerializeTuple = Items;
    type SerializeTupleStruct = Items;
    type SerializeTupleVariant = Items;
    type SerializeMap = Entries;
    type SerializeStruct = Fields;
    type SerializeStructVariant = Fields;

    finite_by_type!(
        serialize_bool: bool, serialize_i8: i8, serialize_i16: i16, serialize_i32: i32, serialize_i64: i64,
        serialize_u8: u8, serialize_u16: u16, serialize_u32: u32, serialize_u64: u64, serialize_char: char,
        serialize_str: &str, serialize_bytes: &[u8],
    );

    fn serialize_f32(self, value: f32) -> Result<(), Found> {
        self.number(f64::from(value))
    }
    fn serialize_f64(self, value: f64) -> Result<(), Found> {
        self.number(value)
    }
    fn serialize_none(self) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<(), Found> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(self, _: &'static str, value: &T) -> Result<(), Found> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        value: &T,
    ) -> Result<(), Found> {
        value.serialize(self.child(variant))
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Items, Found> {
        Ok(Items { path: self.path, index: 0 })
    }
    fn serialize_tuple(self, _: usize) -> Result<Items, Found> {
        Ok(Items { path: self.path, index: 0 })
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Items, Found> {
        Ok(Items { path: self.path, index: 0 })
    }
    fn serialize_tuple_variant(self, _: &'static str, _: u32, _: &'static str, _: usize) -> Result<Items, Found> {
        Ok(Items { path: self.path, index: 0 })
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Entries, Found> {
        Ok(Entries { items: Items { path: self.path, index: 0 }, key: None })
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Fields, Found> {
        Ok(Fields { probe: self })
    }
    fn serialize_struct_variant(self, _: &'static str, _: u32, _: &'static str, _: usize) -> Result<Fields, Found> {
        Ok(Fields { probe: self })
    }
}

impl ser::SerializeSeq for Items {
    type Ok = ();
    type Error = Found;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        self.next(value)
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}

impl ser::SerializeTuple for Items {
    type Ok = ();
    type Error = Found;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        self.next(value)
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}

impl ser::SerializeTupleStruct for Items {
    type Ok = ();
    type Error = Found;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        self.next(value)
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}

impl ser::SerializeTupleVariant for Items {
    type Ok = ();
    type Error = Found;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        self.next(value)
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}

impl ser::SerializeMap for Entries {
    type Ok = ();
    type Error = Found;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), Found> {
        // Struct fields flattened into a map arrive as string keys: keep their names in the path.
        self.key = serde_json::to_value(key).ok().and_then(|key| key.as_str().map(str::to_string));
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        match self.key.take() {
            Some(key) => value.serialize(self.items.child(&key)),
            None => self.items.next(value),
        }
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}

impl ser::SerializeStruct for Fields {
    type Ok = ();
    type Error = Found;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, key: &'static str, value: &T) -> Result<(), Found> {
        value.serialize(self.probe.child(key))
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}

impl ser::SerializeStructVariant for Fields {
    type Ok = ();
    type Error = Found;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, key: &'static str, value: &T) -> Result<(), Found> {
        value.serialize(self.probe.child(key))
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize)]
    struct Inner {
        values: Vec<f64>,
        maybe: Option<f64>,
    }

    #[derive(Serialize)]
    struct Outer {
        name: String,
        #[serde(flatten)]
        inner: Inner,
        pair: [f64; 2],
    }

    #[test]
    fn names_the_path_of_the_first_non_finite_number() {
        let finite = Outer { name: "x".into(), inner: Inner { values: vec![1.0, 2.0], maybe: None }, pair: [0.0, 1.0] };
        assert_eq!(first_non_finite(&finite), None);
        let nan =
            Outer { name: "x".into(), inner: Inner { values: vec![1.0, f64::NAN], maybe: None }, pair: [0.0, 1.0] };
        assert_eq!(first_non_finite(&nan).as_deref(), Some("values[1]"));
        let inf = Outer { name: "x".into(), inner: Inner { values: vec![], maybe: None }, pair: [0.0, f64::INFINITY] };
        assert_eq!(first_non_finite(&inf).as_deref(), Some("pair[1]"));
    }
}
