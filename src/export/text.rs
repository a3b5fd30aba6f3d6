//! Shared pieces of the text writers: decimal numbers, edge labels as text, escaping.
//!
//! Writers build each state's lines in a byte buffer and hand the buffer to the caller's
//! writer once per state, so the cost per label is copying the bytes of precomputed literal
//! texts, whatever writer the caller passes.

use crate::automaton::labels::{Cubes, literal_value, literal_var};

/// Append `n` in decimal.
pub(super) fn push_num(buf: &mut Vec<u8>, n: impl itoa::Integer) {
    let mut b = itoa::Buffer::new();
    buf.extend_from_slice(b.format(n).as_bytes());
}

/// A short text packed into one word (most literal texts fit 8 bytes), or a longer one.
enum Packed {
    Short(u64, usize),
    Long(Box<[u8]>),
}

impl Packed {
    fn new(text: &[u8]) -> Packed {
        if text.len() <= 8 {
            let mut word = [0u8; 8];
            word[..text.len()].copy_from_slice(text);
            Packed::Short(u64::from_le_bytes(word), text.len())
        } else {
            Packed::Long(text.into())
        }
    }

    /// Append the text. A short one is written as its whole word and the tail dropped again:
    /// one fixed-size store instead of a copy of a few bytes.
    #[inline]
    fn put(&self, buf: &mut Vec<u8>) {
        match self {
            Packed::Short(word, len) => {
                buf.extend_from_slice(&word.to_le_bytes());
                buf.truncate(buf.len() - (8 - len));
            }
            Packed::Long(text) => buf.extend_from_slice(text),
        }
    }
}

/// How a label is spelled: the text of each literal (alone, and after the conjunction's
/// separator), the disjunction's separator, the text of `true`.
pub(super) struct LabelStyle {
    /// `first[var << 1 | value]`: the literal's text.
    first: Vec<Packed>,
    /// `next[var << 1 | value]`: the conjunction's separator, then the literal's text.
    next: Vec<Packed>,
    or: &'static [u8],
    truth: &'static [u8],
}

impl LabelStyle {
    /// Literals spelled by `spell(var, value)`.
    pub(super) fn new(
        fluents: usize,
        spell: impl Fn(usize, bool) -> String,
        and: &'static str,
        or: &'static str,
        truth: &'static str,
    ) -> LabelStyle {
        let texts: Vec<String> = (0..fluents)
            .flat_map(|v| [spell(v, false), spell(v, true)])
            .collect();
        LabelStyle {
            first: texts.iter().map(|t| Packed::new(t.as_bytes())).collect(),
            next: texts
                .iter()
                .map(|t| Packed::new(format!("{and}{t}").as_bytes()))
                .collect(),
            or: or.as_bytes(),
            truth: truth.as_bytes(),
        }
    }

    /// Append the disjunction of `cubes`.
    pub(super) fn push(&self, buf: &mut Vec<u8>, cubes: &Cubes<'_>) {
        for (i, cube) in cubes.iter().enumerate() {
            if i > 0 {
                buf.extend_from_slice(self.or);
            }
            let index =
                |lit: u32| usize::from(literal_var(lit)) << 1 | usize::from(literal_value(lit));
            match cube.split_first() {
                None => buf.extend_from_slice(self.truth),
                Some((&lit, rest)) => {
                    self.first[index(lit)].put(buf);
                    for &lit in rest {
                        self.next[index(lit)].put(buf);
                    }
                }
            }
        }
    }
}

/// `text` for a double-quoted string where `\` and `"` are escaped (HOA, DOT); in DOT a
/// newline becomes the escape `\n` and a carriage return is dropped.
pub(super) fn quoted(text: &str, dot: bool) -> String {
    let mut out = String::with_capacity(text.len() + 2);
    out.push('"');
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' if dot => out.push_str("\\n"),
            '\r' if dot => {}
            c => out.push(c),
        }
    }
    out.push('"');
    out
}
