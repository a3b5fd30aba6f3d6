//! A scanner for the JSON that trace files use: arrays of strings, objects of string → boolean.
//!
//! Hand-written rather than serde_json for two reasons: speed (a name without escapes is looked
//! up straight from the input, no copy, no allocation) and exact positions (every failure carries
//! the byte offset where it was found, which the readers turn into line and column). It accepts
//! all of JSON's string syntax (every escape, surrogate pairs) and JSON white space; any other
//! JSON value is reported by name ("found a number") where the trace formats do not allow it.
//!
//! Invariant: `pos` is always on a character boundary of `text` (the scanner only steps over
//! ASCII bytes outside strings and over whole strings).

use super::error::TraceErrorKind;
use super::valuation::{Slot, Valuation};

/// A failure at byte `pos` of the scanned text.
pub(crate) struct Failure {
    pub(crate) pos: usize,
    pub(crate) kind: TraceErrorKind,
}

pub(crate) type Scan<T> = Result<T, Failure>;

/// What a JSON Lines line holds.
pub(crate) enum LineKind {
    /// Only white space.
    Blank,
    /// A step, now in the valuation.
    Step,
    /// `{"trace_end": true}`.
    TraceEnd,
}

/// Where a scanned string's text is.
enum Text {
    /// `text[start..end]`: the string had no escapes.
    Raw(usize, usize),
    /// Decoded into the scratch buffer.
    Decoded,
}

/// A position in a JSON text.
pub(crate) struct Scanner<'a> {
    text: &'a str,
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Scanner<'a> {
    pub(crate) fn new(text: &'a str, pos: usize) -> Self {
        Scanner {
            text,
            bytes: text.as_bytes(),
            pos,
        }
    }

    pub(crate) fn pos(&self) -> usize {
        self.pos
    }

    pub(crate) fn peek(&self) -> Option<u8> {
        self.bytes.get(self.pos).copied()
    }

    pub(crate) fn bump(&mut self) {
        self.pos += 1;
    }

    pub(crate) fn skip_ws(&mut self) {
        while let Some(b' ' | b'\t' | b'\n' | b'\r') = self.peek() {
            self.pos += 1;
        }
    }

    pub(crate) fn fail(&self, kind: TraceErrorKind) -> Failure {
        Failure {
            pos: self.pos,
            kind,
        }
    }

    /// The failure for an unexpected character (or the end) where `expected` was wanted.
    pub(crate) fn unexpected(&self, expected: &str) -> Failure {
        match self.text[self.pos..].chars().next() {
            None => self.fail(TraceErrorKind::UnexpectedEnd {
                expected: expected.to_owned(),
            }),
            Some(c) => self.fail(TraceErrorKind::Syntax(format!(
                "expected {expected}, found {}",
                describe_char(c)
            ))),
        }
    }

    /// What value starts here, in words, for messages.
    pub(crate) fn describe_value(&self) -> String {
        let rest = &self.bytes[self.pos..];
        match rest.first() {
            None => "nothing".to_owned(),
            Some(b'"') => "a string".to_owned(),
            Some(b'[') => "an array".to_owned(),
            Some(b'{') => "an object".to_owned(),
            Some(b'-' | b'0'..=b'9') => "a number".to_owned(),
            _ if rest.starts_with(b"true") => "`true`".to_owned(),
            _ if rest.starts_with(b"false") => "`false`".to_owned(),
            _ if rest.starts_with(b"null") => "`null`".to_owned(),
            _ => self.text[self.pos..]
                .chars()
                .next()
                .map_or_else(String::new, describe_char),
        }
    }

    /// A `true` or `false` literal, if one starts here.
    fn boolean(&mut self) -> Option<bool> {
        let rest = &self.bytes[self.pos..];
        if rest.starts_with(b"true") {
            self.pos += 4;
            Some(true)
        } else if rest.starts_with(b"false") {
            self.pos += 5;
            Some(false)
        } else {
            None
        }
    }

    /// A string starting at the `"` under the cursor.
    fn string(&mut self, scratch: &mut String) -> Scan<Text> {
        self.pos += 1;
        let start = self.pos;
        loop {
            match self.peek() {
                Some(b'"') => {
                    self.pos += 1;
                    return Ok(Text::Raw(start, self.pos - 1));
                }
                Some(b'\\') => break,
                Some(0..0x20) => return Err(self.control_character()),
                Some(_) => self.pos += 1,
                None => return Err(self.unexpected("`\"` to close the string")),
            }
        }
        scratch.clear();
        scratch.push_str(&self.text[start..self.pos]);
        loop {
            let run = self.pos;
            while let Some(b) = self.peek() {
                if b == b'"' || b == b'\\' || b < 0x20 {
                    break;
                }
                self.pos += 1;
            }
            scratch.push_str(&self.text[run..self.pos]);
            match self.peek() {
                Some(b'"') => {
                    self.pos += 1;
                    return Ok(Text::Decoded);
                }
                Some(b'\\') => scratch.push(self.escape()?),
                Some(_) => return Err(self.control_character()),
                None => return Err(self.unexpected("`\"` to close the string")),
            }
        }
    }

    fn control_character(&self) -> Failure {
        self.fail(TraceErrorKind::Syntax(
            "control character in a string (write it as an escape such as `\\n`)".to_owned(),
        ))
    }

    /// One escape sequence at the `\` under the cursor.
    fn escape(&mut self) -> Scan<char> {
        let at = self.pos;
        self.pos += 1;
        let simple = match self.peek() {
            Some(b'"') => '"',
            Some(b'\\') => '\\',
            Some(b'/') => '/',
            Some(b'b') => '\u{8}',
            Some(b'f') => '\u{c}',
            Some(b'n') => '\n',
            Some(b'r') => '\r',
            Some(b't') => '\t',
            Some(b'u') => return self.unicode_escape(at),
            None => return Err(self.unexpected("an escape after `\\`")),
            Some(_) => {
                return Err(Failure {
                    pos: at,
                    kind: TraceErrorKind::Syntax("invalid escape in a string".to_owned()),
                });
            }
        };
        self.pos += 1;
        Ok(simple)
    }

    /// `\uXXXX`, or a surrogate pair `\uD8XX\uDCXX`; the cursor is on the `u`.
    fn unicode_escape(&mut self, at: usize) -> Scan<char> {
        self.pos += 1;
        let high = self.hex4()?;
        let code = if (0xD800..0xDC00).contains(&high) {
            if !self.bytes[self.pos..].starts_with(b"\\u") {
                return Err(lone_surrogate(at));
            }
            self.pos += 2;
            let low = self.hex4()?;
            if !(0xDC00..0xE000).contains(&low) {
                return Err(lone_surrogate(at));
            }
            0x10000 + ((high - 0xD800) << 10) + (low - 0xDC00)
        } else {
            high
        };
        char::from_u32(code).ok_or_else(|| lone_surrogate(at))
    }

    fn hex4(&mut self) -> Scan<u32> {
        let mut value = 0;
        for _ in 0..4 {
            let digit = match self.peek() {
                Some(b) => (b as char).to_digit(16),
                None => return Err(self.unexpected("four hexadecimal digits after `\\u`")),
            };
            match digit {
                Some(d) => value = value * 16 + d,
                None => return Err(self.unexpected("four hexadecimal digits after `\\u`")),
            }
            self.pos += 1;
        }
        Ok(value)
    }

    /// A fluent name (a string) at the cursor, resolved against `valuation`.
    fn name(
        &mut self,
        valuation: &Valuation,
        scratch: &mut String,
        expected: &str,
    ) -> Scan<(Slot, usize, Text)> {
        if self.peek() != Some(b'"') {
            return Err(match self.peek() {
                None => self.unexpected(expected),
                Some(_) => self.fail(TraceErrorKind::Syntax(format!(
                    "expected {expected}, found {}",
                    self.describe_value()
                ))),
            });
        }
        let start = self.pos;
        let text = self.string(scratch)?;
        let name = self.resolve(&text, scratch);
        match valuation.slot(name) {
            Ok(slot) => Ok((slot, start, text)),
            Err(kind) => Err(Failure { pos: start, kind }),
        }
    }

    fn resolve<'s>(&'s self, text: &Text, scratch: &'s str) -> &'s str {
        match *text {
            Text::Raw(start, end) => &self.text[start..end],
            Text::Decoded => scratch,
        }
    }

    /// A set of true fluents, `["a", "b"]`, at the `[` under the cursor; the step's valuation
    /// must have been begun.
    pub(crate) fn set(&mut self, valuation: &mut Valuation, scratch: &mut String) -> Scan<()> {
        const NAME: &str = "a fluent name (a JSON string)";
        self.pos += 1;
        self.skip_ws();
        if self.peek() == Some(b']') {
            self.pos += 1;
            return Ok(());
        }
        loop {
            let (slot, at, text) = self.name(valuation, scratch, NAME)?;
            if let Slot::Known(i) = slot {
                let name = self.resolve(&text, scratch);
                valuation
                    .set(i, name, true)
                    .map_err(|kind| Failure { pos: at, kind })?;
            }
            self.skip_ws();
            match self.peek() {
                Some(b',') => {
                    self.pos += 1;
                    self.skip_ws();
                }
                Some(b']') => {
                    self.pos += 1;
                    return Ok(());
                }
                _ => return Err(self.unexpected("`,` or `]`")),
            }
        }
    }

    /// An object of fluent → boolean, or the `{"trace_end": true}` marker, at the `{` under the
    /// cursor; the step's valuation must have been begun.
    fn object(&mut self, valuation: &mut Valuation, scratch: &mut String) -> Scan<LineKind> {
        self.pos += 1;
        self.skip_ws();
        if self.peek() == Some(b'}') {
            self.pos += 1;
            return Ok(LineKind::Step);
        }
        let mut first = true;
        loop {
            let expected = if first {
                "a fluent name or `}`"
            } else {
                "a fluent name"
            };
            if self.peek() != Some(b'"') {
                return Err(if self.peek().is_none() {
                    self.unexpected(expected)
                } else {
                    self.fail(TraceErrorKind::Syntax(format!(
                        "expected {expected}, found {}",
                        self.describe_value()
                    )))
                });
            }
            let at = self.pos;
            let text = self.string(scratch)?;
            let is_marker = self.resolve(&text, scratch) == "trace_end";
            self.skip_ws();
            if self.peek() != Some(b':') {
                return Err(self.unexpected("`:`"));
            }
            self.pos += 1;
            self.skip_ws();
            if is_marker {
                return self.trace_end(first, at);
            }
            let slot = valuation
                .slot(self.resolve(&text, scratch))
                .map_err(|kind| Failure { pos: at, kind })?;
            let value_at = self.pos;
            let Some(value) = self.boolean() else {
                return Err(Failure {
                    pos: value_at,
                    kind: TraceErrorKind::NotBoolean {
                        fluent: self.resolve(&text, scratch).to_owned(),
                        found: self.describe_value(),
                    },
                });
            };
            if let Slot::Known(i) = slot {
                let name = self.resolve(&text, scratch);
                valuation
                    .set(i, name, value)
                    .map_err(|kind| Failure { pos: at, kind })?;
            }
            first = false;
            self.skip_ws();
            match self.peek() {
                Some(b',') => {
                    self.pos += 1;
                    self.skip_ws();
                }
                Some(b'}') => {
                    self.pos += 1;
                    return Ok(LineKind::Step);
                }
                _ => return Err(self.unexpected("`,` or `}`")),
            }
        }
    }

    /// The rest of `{"trace_end": true}`, the cursor on the value; `key_at` is where the key is.
    fn trace_end(&mut self, first: bool, key_at: usize) -> Scan<LineKind> {
        let alone = || Failure {
            pos: key_at,
            kind: TraceErrorKind::BadTraceEnd(
                "`trace_end` must be the only key of its line".to_owned(),
            ),
        };
        if !first {
            return Err(alone());
        }
        let value_at = self.pos;
        if self.boolean() != Some(true) {
            self.pos = value_at;
            return Err(self.fail(TraceErrorKind::BadTraceEnd(format!(
                "`trace_end` must be `true`, found {}",
                self.describe_value()
            ))));
        }
        self.skip_ws();
        match self.peek() {
            Some(b'}') => {
                self.pos += 1;
                Ok(LineKind::TraceEnd)
            }
            Some(b',') => Err(alone()),
            _ => Err(self.unexpected("`}`")),
        }
    }

    /// One JSON Lines line: blank, a step (array or object) or the trace separator, followed
    /// by nothing but white space.
    pub(crate) fn line(
        &mut self,
        valuation: &mut Valuation,
        scratch: &mut String,
    ) -> Scan<LineKind> {
        self.skip_ws();
        let kind = match self.peek() {
            None => return Ok(LineKind::Blank),
            Some(b'[') => {
                valuation.begin();
                self.set(valuation, scratch)?;
                LineKind::Step
            }
            Some(b'{') => {
                valuation.begin();
                self.object(valuation, scratch)?
            }
            Some(_) => return Err(self.fail(TraceErrorKind::NotAStep(self.describe_value()))),
        };
        self.skip_ws();
        match self.text[self.pos..].chars().next() {
            None => Ok(kind),
            Some(c) => Err(self.fail(TraceErrorKind::Syntax(format!(
                "unexpected {} after the step",
                describe_char(c)
            )))),
        }
    }
}

fn lone_surrogate(at: usize) -> Failure {
    Failure {
        pos: at,
        kind: TraceErrorKind::Syntax("invalid `\\u` escape (a lone surrogate)".to_owned()),
    }
}

/// A character for a message: printable ones quoted, others by code point.
pub(crate) fn describe_char(c: char) -> String {
    if c.is_control() {
        format!("character U+{:04X}", c as u32)
    } else {
        format!("`{c}`")
    }
}
