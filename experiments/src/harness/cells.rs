//! A serde serializer that turns one flat record (a struct of scalars) into its named cells, in
//! declaration order. Tables are built from these cells, so their columns are the `Row` type's
//! serde field names, never a hand-written list.

use serde::Serialize;
use serde::ser::{self, Impossible};

use super::HarnessError;

/// One value of a record.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// Text (strings, chars and unit enum variants).
    Str(String),
    /// Floating point (f32 widened).
    F64(f64),
    /// Unsigned integers.
    U64(u64),
    /// Signed integers.
    I64(i64),
    /// Booleans.
    Bool(bool),
}

/// The `(field name, cell)` pairs of `record`, in declaration order; errors for anything that is
/// not a struct of scalars (an `Option` field is an error too: a column has one type).
pub fn cells<R: Serialize>(record: &R) -> Result<Vec<(&'static str, Cell)>, HarnessError> {
    record.serialize(RecordSerializer)
}

fn unsupported(what: &str) -> HarnessError {
    HarnessError::Table(format!(
        "a table row must be a struct of scalars (strings, numbers, booleans, unit enums), found {what}"
    ))
}

impl ser::Error for HarnessError {
    fn custom<T: std::fmt::Display>(msg: T) -> Self {
        HarnessError::Table(msg.to_string())
    }
}

struct RecordSerializer;

/// Collects the fields of the top-level struct.
pub struct FieldCollector(Vec<(&'static str, Cell)>);

macro_rules! reject {
    ($($name:ident($($t:ty),*) $what:literal;)*) => {
        $(fn $name(self, $(_: $t),*) -> Result<Self::Ok, Self::Error> { Err(unsupported($what)) })*
    };
}

impl ser::Serializer for RecordSerializer {
    type Ok = Vec<(&'static str, Cell)>;
    type Error = HarnessError;
    type SerializeSeq = Impossible<Self::Ok, HarnessError>;
    type SerializeTuple = Impossible<Self::Ok, HarnessError>;
    type SerializeTupleStruct = Impossible<Self::Ok, HarnessError>;
    type SerializeTupleVariant = Impossible<Self::Ok, HarnessError>;
    type SerializeMap = Impossible<Self::Ok, HarnessError>;
    type SerializeStruct = FieldCollector;
    type SerializeStructVariant = Impossible<Self::Ok, HarnessError>;

    reject! {
        serialize_bool(bool) "a bare bool";
        serialize_i8(i8) "a bare number"; serialize_i16(i16) "a bare number";
        serialize_i32(i32) "a bare number"; serialize_i64(i64) "a bare number";
        serialize_u8(u8) "a bare number"; serialize_u16(u16) "a bare number";
        serialize_u32(u32) "a bare number"; serialize_u64(u64) "a bare number";
        serialize_f32(f32) "a bare number"; serialize_f64(f64) "a bare number";
        serialize_char(char) "a bare char"; serialize_str(&str) "a bare string";
        serialize_bytes(&[u8]) "bytes"; serialize_none() "None"; serialize_unit() "()";
        serialize_unit_struct(&'static str) "a unit struct";
        serialize_unit_variant(&'static str, u32, &'static str) "an enum";
    }
    fn serialize_some<T: ?Sized + Serialize>(self, _: &T) -> Result<Self::Ok, HarnessError> {
        Err(unsupported("Some"))
    }
    fn serialize_newtype_struct<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        v: &T,
    ) -> Result<Self::Ok, HarnessError> {
        v.serialize(self)
    }
    fn serialize_newtype_variant<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: &T,
    ) -> Result<Self::Ok, HarnessError> {
        Err(unsupported("an enum"))
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Self::SerializeSeq, HarnessError> {
        Err(unsupported("a sequence"))
    }
    fn serialize_tuple(self, _: usize) -> Result<Self::SerializeTuple, HarnessError> {
        Err(unsupported("a tuple"))
    }
    fn serialize_tuple_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleStruct, HarnessError> {
        Err(unsupported("a tuple struct"))
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleVariant, HarnessError> {
        Err(unsupported("an enum"))
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Self::SerializeMap, HarnessError> {
        Err(unsupported("a map"))
    }
    fn serialize_struct(
        self,
        _: &'static str,
        len: usize,
    ) -> Result<Self::SerializeStruct, HarnessError> {
        Ok(FieldCollector(Vec::with_capacity(len)))
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeStructVariant, HarnessError> {
        Err(unsupported("an enum"))
    }
}

impl ser::SerializeStruct for FieldCollector {
    type Ok = Vec<(&'static str, Cell)>;
    type Error = HarnessError;
    fn serialize_field<T: ?Sized + Serialize>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), HarnessError> {
        let cell = value
            .serialize(CellSerializer)
            .map_err(|e| HarnessError::Table(format!("field `{key}`: {e}")))?;
        self.0.push((key, cell));
        Ok(())
    }
    fn end(self) -> Result<Self::Ok, HarnessError> {
        Ok(self.0)
    }
}

/// Serializes one scalar field into a [`Cell`].
struct CellSerializer;

impl ser::Serializer for CellSerializer {
    type Ok = Cell;
    type Error = HarnessError;
    type SerializeSeq = Impossible<Cell, HarnessError>;
    type SerializeTuple = Impossible<Cell, HarnessError>;
    type SerializeTupleStruct = Impossible<Cell, HarnessError>;
    type SerializeTupleVariant = Impossible<Cell, HarnessError>;
    type SerializeMap = Impossible<Cell, HarnessError>;
    type SerializeStruct = Impossible<Cell, HarnessError>;
    type SerializeStructVariant = Impossible<Cell, HarnessError>;

    fn serialize_bool(self, v: bool) -> Result<Cell, HarnessError> {
        Ok(Cell::Bool(v))
    }
    fn serialize_i8(self, v: i8) -> Result<Cell, HarnessError> {
        Ok(Cell::I64(v.into()))
    }
    fn serialize_i16(self, v: i16) -> Result<Cell, HarnessError> {
        Ok(Cell::I64(v.into()))
    }
    fn serialize_i32(self, v: i32) -> Result<Cell, HarnessError> {
        Ok(Cell::I64(v.into()))
    }
    fn serialize_i64(self, v: i64) -> Result<Cell, HarnessError> {
        Ok(Cell::I64(v))
    }
    fn serialize_u8(self, v: u8) -> Result<Cell, HarnessError> {
        Ok(Cell::U64(v.into()))
    }
    fn serialize_u16(self, v: u16) -> Result<Cell, HarnessError> {
        Ok(Cell::U64(v.into()))
    }
    fn serialize_u32(self, v: u32) -> Result<Cell, HarnessError> {
        Ok(Cell::U64(v.into()))
    }
    fn serialize_u64(self, v: u64) -> Result<Cell, HarnessError> {
        Ok(Cell::U64(v))
    }
    fn serialize_f32(self, v: f32) -> Result<Cell, HarnessError> {
        Ok(Cell::F64(v.into()))
    }
    fn serialize_f64(self, v: f64) -> Result<Cell, HarnessError> {
        Ok(Cell::F64(v))
    }
    fn serialize_char(self, v: char) -> Result<Cell, HarnessError> {
        Ok(Cell::Str(v.to_string()))
    }
    fn serialize_str(self, v: &str) -> Result<Cell, HarnessError> {
        Ok(Cell::Str(v.to_string()))
    }
    fn serialize_unit_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
    ) -> Result<Cell, HarnessError> {
        Ok(Cell::Str(variant.to_string()))
    }
    fn serialize_newtype_struct<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        v: &T,
    ) -> Result<Cell, HarnessError> {
        v.serialize(self)
    }
    reject! {
        serialize_bytes(&[u8]) "bytes"; serialize_none() "None (use NaN or a sentinel)";
        serialize_unit() "()"; serialize_unit_struct(&'static str) "a unit struct";
    }
    fn serialize_some<T: ?Sized + Serialize>(self, _: &T) -> Result<Cell, HarnessError> {
        Err(unsupported("an Option"))
    }
    fn serialize_newtype_variant<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: &T,
    ) -> Result<Cell, HarnessError> {
        Err(unsupported("an enum with data"))
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Self::SerializeSeq, HarnessError> {
        Err(unsupported("a sequence"))
    }
    fn serialize_tuple(self, _: usize) -> Result<Self::SerializeTuple, HarnessError> {
        Err(unsupported("a tuple"))
    }
    fn serialize_tuple_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleStruct, HarnessError> {
        Err(unsupported("a tuple struct"))
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleVariant, HarnessError> {
        Err(unsupported("an enum with data"))
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Self::SerializeMap, HarnessError> {
        Err(unsupported("a map"))
    }
    fn serialize_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeStruct, HarnessError> {
        Err(unsupported("a nested struct"))
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeStructVariant, HarnessError> {
        Err(unsupported("an enum with data"))
    }
}
