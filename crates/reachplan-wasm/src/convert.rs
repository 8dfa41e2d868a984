//! Decoding of the flat encodings the JavaScript wrapper sends (js/encode.js) into the core's
//! plain values. No value is checked here (the core checks); only the shape of the encoding,
//! which the wrapper writes, is (a malformed one is a bug: [`CoreFailure::internal`]).
//!
//! Values: `[count, v_0, ..., v_{k-1}]`, `count = -1` for one number for every axis (then one
//! value follows), else the `count` numbers of a vector.
//! Entries: a sequence of records `[tag, ...]`: tag 0 a value (`Values` follows), 1 natural,
//! 2 weighted with a physical weight and 3 with a normalised weight (`Values` of the target,
//! then the weight).

use crate::errors::{CoreFailure, Result};
use reachplan_core::request::{Entry, Order, Values, Weight};
use reachplan_core::CoreError;

/// Reads numbers off an encoding.
struct Reader<'a> {
    name: &'a str,
    stream: &'a [f64],
    at: usize,
}

impl<'a> Reader<'a> {
    fn new(name: &'a str, stream: &'a [f64]) -> Reader<'a> {
        Reader { name, stream, at: 0 }
    }

    fn done(&self) -> bool {
        self.at >= self.stream.len()
    }

    fn number(&mut self) -> Result<f64> {
        let value = *self.stream.get(self.at).ok_or_else(|| CoreFailure::internal(self.name, "too short"))?;
        self.at += 1;
        Ok(value)
    }

    fn values(&mut self) -> Result<Values> {
        let count = self.number()?;
        if count == -1.0 {
            return Ok(Values::scalar(self.number()?));
        }
        if !(count >= 0.0 && count.fract() == 0.0) || self.at + count as usize > self.stream.len() {
            return Err(CoreFailure::internal(self.name, "a bad count"));
        }
        let numbers = &self.stream[self.at..self.at + count as usize];
        self.at += count as usize;
        Ok(Values::vector(numbers))
    }

    fn entry(&mut self) -> Result<Entry> {
        let tag = self.number()?;
        Ok(match tag as i32 {
            0 => Entry::Value(self.values()?),
            1 => Entry::Natural,
            2 | 3 => {
                let target = self.values()?;
                let w = self.number()?;
                let weight = if tag == 2.0 { Weight::Physical(w) } else { Weight::Normalized(w) };
                Entry::Weighted { target, weight }
            }
            _ => return Err(CoreFailure::internal(self.name, "an unknown entry tag")),
        })
    }

    fn finish<T>(self, value: T) -> Result<T> {
        if self.done() {
            Ok(value)
        } else {
            Err(CoreFailure::internal(self.name, "trailing numbers"))
        }
    }
}

/// A position or per-axis parameter.
pub fn values(name: &str, stream: &[f64]) -> Result<Values> {
    let mut reader = Reader::new(name, stream);
    let values = reader.values()?;
    reader.finish(values)
}

/// A list of positions (via points).
pub fn values_list(name: &str, stream: &[f64]) -> Result<Vec<Values>> {
    let mut reader = Reader::new(name, stream);
    let mut list = Vec::new();
    while !reader.done() {
        list.push(reader.values()?);
    }
    Ok(list)
}

/// One boundary entry (a position of minimum effort).
pub fn entry(name: &str, stream: &[f64]) -> Result<Entry> {
    let mut reader = Reader::new(name, stream);
    let entry = reader.entry()?;
    reader.finish(entry)
}

/// The entries of a boundary state (derivatives 1, 2, ...).
pub fn entries(name: &str, stream: &[f64]) -> Result<Vec<Entry>> {
    let mut reader = Reader::new(name, stream);
    let mut list = Vec::new();
    while !reader.done() {
        list.push(reader.entry()?);
    }
    Ok(list)
}

/// An order given as a JavaScript number: an integral number in the index range is an integer
/// order, anything else a real one (the core makes the canonical form and checks the range).
pub fn order(value: f64) -> Order {
    if value.fract() == 0.0 && value >= 0.0 && value <= usize::MAX as f64 {
        Order::Integer(value as usize)
    } else {
        Order::Real(value)
    }
}

/// A count or derivative order given as an integral JavaScript number (the wrapper checks it is
/// an integer): the core's message for one out of range, as in the Python binding.
pub fn count(name: &str, value: f64) -> Result<usize> {
    if value >= 0.0 && value <= usize::MAX as f64 {
        return Ok(value as usize);
    }
    let shown = if value.fract() == 0.0 && value.abs() < 1e18 { format!("{}", value as i64) } else { reachplan_core::error::show(value) };
    Err(CoreError::invalid(name, format!("an integer >= 0 and <= {}", usize::MAX), shown).into())
}
