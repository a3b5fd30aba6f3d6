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

/// How a label is spelled: the text of each literal, the separators, the text of `true`.
pub(super) struct LabelStyle {
    /// `literals[var << 1 | value]`.
    literals: Vec<Vec<u8>>,
    and: &'static [u8],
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
        let literals = (0..fluents)
            .flat_map(|v| [spell(v, false).into_bytes(), spell(v, true).into_bytes()])
            .collect();
        LabelStyle {
            literals,
            and: and.as_bytes(),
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
            if cube.is_empty() {
                buf.extend_from_slice(self.truth);
            }
            for (j, &lit) in cube.iter().enumerate() {
                if j > 0 {
                    buf.extend_from_slice(self.and);
                }
                let index = usize::from(literal_var(lit)) << 1 | usize::from(literal_value(lit));
                buf.extend_from_slice(&self.literals[index]);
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
