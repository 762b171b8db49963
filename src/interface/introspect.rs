//! Test helper: a serde serializer that, instead of bytes, reports the ROS 2 type of every
//! field a struct's `Serialize` implementation emits (`f64` → `float64`, `[f64; 3]` →
//! `float64[3]`, `Vec<bool>` → `bool[]`, nested struct `Quaternion` → `Quaternion`). This is
//! what decides the CDR layout, so comparing it with the parsed `.msg` text checks the mirror
//! itself, not a hand-kept copy of it. Sequences must be non-empty to show their element type.

use serde::ser::{self, Impossible, Serialize};
use std::fmt;

#[derive(Debug)]
pub struct IntrospectError(pub String);

impl fmt::Display for IntrospectError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for IntrospectError {}

impl ser::Error for IntrospectError {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        IntrospectError(msg.to_string())
    }
}

type R<T> = Result<T, IntrospectError>;

/// The Rust struct name and the (field name, ROS type) list of `value`'s top-level struct.
pub fn struct_fields<T: Serialize>(value: &T) -> R<(String, Vec<(String, String)>)> {
    value.serialize(FieldLister)
}

macro_rules! unsupported {
    ($($method:ident($($arg:ty),*) -> $ret:ty;)*) => {
        $(fn $method(self, $(_: $arg),*) -> R<$ret> {
            Err(IntrospectError(concat!("unsupported: ", stringify!($method)).into()))
        })*
    };
}

macro_rules! primitive {
    ($($method:ident($t:ty) => $name:literal;)*) => {
        $(fn $method(self, _: $t) -> R<String> {
            Ok($name.to_string())
        })*
    };
}

/// Names the ROS type of one value.
struct TypeNamer;

impl ser::Serializer for TypeNamer {
    type Ok = String;
    type Error = IntrospectError;
    type SerializeSeq = SeqNamer;
    type SerializeTuple = SeqNamer;
    type SerializeTupleStruct = Impossible<String, IntrospectError>;
    type SerializeTupleVariant = Impossible<String, IntrospectError>;
    type SerializeMap = Impossible<String, IntrospectError>;
    type SerializeStruct = StructNamer;
    type SerializeStructVariant = Impossible<String, IntrospectError>;

    primitive! {
        serialize_bool(bool) => "bool";
        serialize_i8(i8) => "int8";
        serialize_i16(i16) => "int16";
        serialize_i32(i32) => "int32";
        serialize_i64(i64) => "int64";
        serialize_u8(u8) => "uint8";
        serialize_u16(u16) => "uint16";
        serialize_u32(u32) => "uint32";
        serialize_u64(u64) => "uint64";
        serialize_f32(f32) => "float32";
        serialize_f64(f64) => "float64";
        serialize_char(char) => "char";
        serialize_str(&str) => "string";
    }

    unsupported! {
        serialize_bytes(&[u8]) -> String;
        serialize_none() -> String;
        serialize_unit() -> String;
        serialize_unit_struct(&'static str) -> String;
        serialize_unit_variant(&'static str, u32, &'static str) -> String;
        serialize_tuple_struct(&'static str, usize) -> Self::SerializeTupleStruct;
        serialize_tuple_variant(&'static str, u32, &'static str, usize) -> Self::SerializeTupleVariant;
        serialize_map(Option<usize>) -> Self::SerializeMap;
        serialize_struct_variant(&'static str, u32, &'static str, usize) -> Self::SerializeStructVariant;
    }

    fn serialize_some<T: ?Sized + Serialize>(self, _: &T) -> R<String> {
        Err(IntrospectError("unsupported: Option".into()))
    }

    fn serialize_newtype_struct<T: ?Sized + Serialize>(self, _: &'static str, v: &T) -> R<String> {
        v.serialize(TypeNamer)
    }

    fn serialize_newtype_variant<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: &T,
    ) -> R<String> {
        Err(IntrospectError("unsupported: enum".into()))
    }

    fn serialize_seq(self, _len: Option<usize>) -> R<SeqNamer> {
        Ok(SeqNamer { elem: None, fixed: None })
    }

    fn serialize_tuple(self, len: usize) -> R<SeqNamer> {
        Ok(SeqNamer { elem: None, fixed: Some(len) })
    }

    fn serialize_struct(self, name: &'static str, _len: usize) -> R<StructNamer> {
        Ok(StructNamer(name))
    }
}

/// Names an array (`fixed`) or sequence from its first element.
struct SeqNamer {
    elem: Option<String>,
    fixed: Option<usize>,
}

impl SeqNamer {
    fn push<T: ?Sized + Serialize>(&mut self, v: &T) -> R<()> {
        let ty = v.serialize(TypeNamer)?;
        match &self.elem {
            None => self.elem = Some(ty),
            Some(first) if *first != ty => {
                return Err(IntrospectError(format!("mixed element types {first} and {ty}")))
            }
            Some(_) => {}
        }
        Ok(())
    }

    fn finish(self) -> R<String> {
        let elem = self.elem.ok_or_else(|| IntrospectError("empty sequence: give the sample an element".into()))?;
        Ok(match self.fixed {
            Some(n) => format!("{elem}[{n}]"),
            None => format!("{elem}[]"),
        })
    }
}

impl ser::SerializeSeq for SeqNamer {
    type Ok = String;
    type Error = IntrospectError;
    fn serialize_element<T: ?Sized + Serialize>(&mut self, v: &T) -> R<()> {
        self.push(v)
    }
    fn end(self) -> R<String> {
        self.finish()
    }
}

impl ser::SerializeTuple for SeqNamer {
    type Ok = String;
    type Error = IntrospectError;
    fn serialize_element<T: ?Sized + Serialize>(&mut self, v: &T) -> R<()> {
        self.push(v)
    }
    fn end(self) -> R<String> {
        self.finish()
    }
}

/// Names a nested struct by its Rust name (fields are checked in that type's own test).
struct StructNamer(&'static str);

impl ser::SerializeStruct for StructNamer {
    type Ok = String;
    type Error = IntrospectError;
    fn serialize_field<T: ?Sized + Serialize>(&mut self, _: &'static str, _: &T) -> R<()> {
        Ok(())
    }
    fn end(self) -> R<String> {
        Ok(self.0.to_string())
    }
}

/// Lists the fields of the top-level struct.
struct FieldLister;

struct FieldCollector {
    name: &'static str,
    fields: Vec<(String, String)>,
}

impl ser::SerializeStruct for FieldCollector {
    type Ok = (String, Vec<(String, String)>);
    type Error = IntrospectError;
    fn serialize_field<T: ?Sized + Serialize>(&mut self, key: &'static str, v: &T) -> R<()> {
        let ty = v.serialize(TypeNamer)?;
        self.fields.push((key.to_string(), ty));
        Ok(())
    }
    fn end(self) -> R<Self::Ok> {
        Ok((self.name.to_string(), self.fields))
    }
}

type Listed = (String, Vec<(String, String)>);

impl ser::Serializer for FieldLister {
    type Ok = Listed;
    type Error = IntrospectError;
    type SerializeSeq = Impossible<Listed, IntrospectError>;
    type SerializeTuple = Impossible<Listed, IntrospectError>;
    type SerializeTupleStruct = Impossible<Listed, IntrospectError>;
    type SerializeTupleVariant = Impossible<Listed, IntrospectError>;
    type SerializeMap = Impossible<Listed, IntrospectError>;
    type SerializeStruct = FieldCollector;
    type SerializeStructVariant = Impossible<Listed, IntrospectError>;

    unsupported! {
        serialize_bool(bool) -> Listed;
        serialize_i8(i8) -> Listed;
        serialize_i16(i16) -> Listed;
        serialize_i32(i32) -> Listed;
        serialize_i64(i64) -> Listed;
        serialize_u8(u8) -> Listed;
        serialize_u16(u16) -> Listed;
        serialize_u32(u32) -> Listed;
        serialize_u64(u64) -> Listed;
        serialize_f32(f32) -> Listed;
        serialize_f64(f64) -> Listed;
        serialize_char(char) -> Listed;
        serialize_str(&str) -> Listed;
        serialize_bytes(&[u8]) -> Listed;
        serialize_none() -> Listed;
        serialize_unit() -> Listed;
        serialize_unit_struct(&'static str) -> Listed;
        serialize_unit_variant(&'static str, u32, &'static str) -> Listed;
        serialize_seq(Option<usize>) -> Self::SerializeSeq;
        serialize_tuple(usize) -> Self::SerializeTuple;
        serialize_tuple_struct(&'static str, usize) -> Self::SerializeTupleStruct;
        serialize_tuple_variant(&'static str, u32, &'static str, usize) -> Self::SerializeTupleVariant;
        serialize_map(Option<usize>) -> Self::SerializeMap;
        serialize_struct_variant(&'static str, u32, &'static str, usize) -> Self::SerializeStructVariant;
    }

    fn serialize_some<T: ?Sized + Serialize>(self, _: &T) -> R<Listed> {
        Err(IntrospectError("unsupported: Option".into()))
    }
    fn serialize_newtype_struct<T: ?Sized + Serialize>(self, _: &'static str, _: &T) -> R<Listed> {
        Err(IntrospectError("unsupported: newtype".into()))
    }
    fn serialize_newtype_variant<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: &T,
    ) -> R<Listed> {
        Err(IntrospectError("unsupported: enum".into()))
    }
    fn serialize_struct(self, name: &'static str, len: usize) -> R<FieldCollector> {
        Ok(FieldCollector { name, fields: Vec::with_capacity(len) })
    }
}
