//! The hand-written lexer shared by formulas and spec documents (`docs/semantics.md`, "Lexing").
//!
//! A byte-order mark at the start of the text is skipped. Words are read whole (maximal munch)
//! and classified as keyword, atom or error, which is what makes `GFa` an error with a useful
//! hint instead of a silent atom. The lexer also settles the
//! three places where one character could start two things, so the LR grammar stays LR(1):
//! - `X[!]` (exactly these four characters, no white space inside) is one token, strong next;
//!   any other `[` is a box `[ρ]φ` or, after a name in a spec document, an index;
//! - `<->` and `<=>` are read greedily, so `<` alone always opens a diamond `<ρ>φ`;
//! - in spec documents, `&&` / `||` followed by `[ name in` open a big operator, and a `;` that
//!   is followed by a statement keyword or the end of the text ends a statement (any other `;`
//!   is regular-expression sequencing).
//!
//! Lexing is the same in every dialect: how operators group is decided after the grammar has
//! read a chain of them (see [`precedence`](super::precedence)), and how plain `X` reads, when
//! it is lowered. Cost: one pass over the text, O(length).

use super::Span;

/// A binary temporal operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum TempOp {
    Until,
    Release,
    WeakUntil,
    StrongRelease,
    Since,
}

/// Unary operator keywords (`!` included), kept apart so the grammar has one rule for them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum UnOp {
    Not,
    /// Plain `X`: weak or strong depending on the dialect.
    X,
    StrongX,
    WeakX,
    F,
    G,
    Y,
    WeakY,
    O,
    H,
}

/// The constants.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Const {
    True,
    False,
    Tt,
    Ff,
    Last,
    End,
    Start,
}

/// A token. Spans are kept beside it, as lalrpop wants `(start, token, end)` triples.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Tok {
    Ident(String),
    Quoted(String),
    Int(i64),
    Decimal(f64),
    Const(Const),
    Un(UnOp),
    TBin(TempOp),
    And,
    Or,
    Xor,
    Implies,
    Equiv,
    LParen,
    RParen,
    LBrack,
    RBrack,
    Lt,
    Gt,
    Semi,
    Plus,
    Star,
    Question,
    Minus,
    Slash,
    Percent,
    Comma,
    DotDot,
    Colon,
    Assign,
    BigAnd,
    BigOr,
    End,
    KwParam,
    KwFluent,
    KwLet,
    KwFormula,
    KwReward,
    KwIn,
    KwDialect,
}

/// What is being lexed: spec documents have a few more keywords and tokens.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Mode {
    Formula,
    Spec,
}

/// A located error found by the lexer or the grammar's actions.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct UserError {
    pub span: Span,
    pub message: String,
}

impl UserError {
    pub fn new(span: Span, message: impl Into<String>) -> Self {
        UserError {
            span,
            message: message.into(),
        }
    }
}

/// The keywords of formulas (`docs/semantics.md`, "Lexing").
pub(crate) const FORMULA_KEYWORDS: [&str; 24] = [
    "true", "false", "tt", "ff", "last", "end", "start", "first", "X", "N", "F", "G", "U", "R",
    "V", "W", "M", "Y", "O", "H", "S", "WX", "WY", "xor",
];

/// The extra keywords of spec documents.
pub(crate) const SPEC_KEYWORDS: [&str; 7] = [
    "param", "fluent", "let", "formula", "reward", "in", "dialect",
];

/// The most characters of the input a message quotes.
pub(crate) const EXCERPT: usize = 40;

/// `s` as quoted in a message: its first [`EXCERPT`] characters, and `…` when it is longer, so
/// that an error about a huge token stays short.
pub(crate) fn excerpt(s: &str) -> std::borrow::Cow<'_, str> {
    match s.char_indices().nth(EXCERPT) {
        None => s.into(),
        Some((cut, _)) => format!("{}…", &s[..cut]).into(),
    }
}

/// Is `word` a keyword of formulas or of spec documents?
pub(crate) fn is_keyword(word: &str) -> bool {
    FORMULA_KEYWORDS.contains(&word) || SPEC_KEYWORDS.contains(&word)
}

/// Is `name` written as a plain atom (lowercase or `_` first, then letters, digits, `_`)?
pub(crate) fn is_plain_atom(name: &str) -> bool {
    let mut chars = name.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_lowercase() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && !is_keyword(name)
}

fn formula_keyword(word: &str) -> Option<Tok> {
    let temporal = Tok::TBin;
    Some(match word {
        "true" => Tok::Const(Const::True),
        "false" => Tok::Const(Const::False),
        "tt" => Tok::Const(Const::Tt),
        "ff" => Tok::Const(Const::Ff),
        "last" => Tok::Const(Const::Last),
        "end" => Tok::Const(Const::End),
        "start" | "first" => Tok::Const(Const::Start),
        "X" => Tok::Un(UnOp::X),
        "N" | "WX" => Tok::Un(UnOp::WeakX),
        "F" => Tok::Un(UnOp::F),
        "G" => Tok::Un(UnOp::G),
        "Y" => Tok::Un(UnOp::Y),
        "WY" => Tok::Un(UnOp::WeakY),
        "O" => Tok::Un(UnOp::O),
        "H" => Tok::Un(UnOp::H),
        "U" => temporal(TempOp::Until),
        "R" | "V" => temporal(TempOp::Release),
        "W" => temporal(TempOp::WeakUntil),
        "M" => temporal(TempOp::StrongRelease),
        "S" => temporal(TempOp::Since),
        "xor" => Tok::Xor,
        _ => return None,
    })
}

fn spec_keyword(word: &str) -> Option<Tok> {
    Some(match word {
        "param" => Tok::KwParam,
        "fluent" => Tok::KwFluent,
        "let" => Tok::KwLet,
        "formula" => Tok::KwFormula,
        "reward" => Tok::KwReward,
        "in" => Tok::KwIn,
        "dialect" => Tok::KwDialect,
        _ => return None,
    })
}

/// How an uppercase word could be split into operators and an operand, e.g. `GFa` → `G F a`.
fn split_operators(word: &str) -> Option<String> {
    let mut parts = Vec::new();
    let mut rest = word;
    while let Some(c) = rest.chars().next() {
        if !c.is_ascii_uppercase() {
            break;
        }
        let two = rest.get(..2);
        let len = if matches!(two, Some("WX" | "WY")) {
            2
        } else {
            1
        };
        let op = &rest[..len];
        if !FORMULA_KEYWORDS.contains(&op) {
            return None;
        }
        parts.push(op);
        rest = &rest[len..];
    }
    if !rest.is_empty() {
        if !is_plain_atom(rest) {
            return None;
        }
        parts.push(rest);
    }
    (parts.len() > 1).then(|| parts.join(" "))
}

fn unknown_word(word: &str) -> String {
    if word.chars().nth(EXCERPT).is_some() {
        return format!(
            "unknown word `{}`: an atom starts with a lowercase letter or `_`; quote other names",
            excerpt(word)
        );
    }
    match split_operators(word) {
        Some(split) => format!(
            "unknown word `{word}`: write operators apart from their operands, e.g. `{split}`; \
             an atom that does not start with a lowercase letter must be quoted: `\"{word}\"`"
        ),
        None => format!(
            "unknown word `{word}`: an atom starts with a lowercase letter or `_`; \
             quote other names: `\"{word}\"`"
        ),
    }
}

struct Lexer<'t> {
    text: &'t str,
    bytes: &'t [u8],
    pos: usize,
    mode: Mode,
}

/// Split `text` into tokens, or return the first lexical error.
pub(crate) fn lex(text: &str, mode: Mode) -> Result<Vec<(usize, Tok, usize)>, UserError> {
    let mut lexer = Lexer {
        text,
        bytes: text.as_bytes(),
        // A byte-order mark at the very start is skipped (editors write one in UTF-8 files);
        // spans stay offsets into `text`.
        pos: if text.starts_with('\u{feff}') { 3 } else { 0 },
        mode,
    };
    let mut out = Vec::new();
    while let Some(tok) = lexer.next_token()? {
        out.push(tok);
    }
    Ok(out)
}

impl Lexer<'_> {
    fn peek(&self, offset: usize) -> Option<u8> {
        self.bytes.get(self.pos + offset).copied()
    }

    /// Position after white space and comments starting at `from`.
    fn skip_blank_from(&self, mut at: usize) -> usize {
        loop {
            match self.bytes.get(at) {
                Some(b) if b.is_ascii_whitespace() => at += 1,
                Some(b'#') => at = self.line_end(at),
                Some(b'/') if self.bytes.get(at + 1) == Some(&b'/') => at = self.line_end(at),
                _ => return at,
            }
        }
    }

    fn line_end(&self, at: usize) -> usize {
        self.bytes[at..]
            .iter()
            .position(|&b| b == b'\n')
            .map_or(self.bytes.len(), |p| at + p)
    }

    fn word_end(&self, at: usize) -> usize {
        let mut end = at;
        while let Some(b) = self.bytes.get(end) {
            if b.is_ascii_alphanumeric() || *b == b'_' {
                end += 1;
            } else {
                break;
            }
        }
        end
    }

    /// In a spec document: does `[ name in` follow position `at`?
    fn big_operator_follows(&self, at: usize) -> Option<usize> {
        let open = self.skip_blank_from(at);
        if self.bytes.get(open) != Some(&b'[') {
            return None;
        }
        let name = self.skip_blank_from(open + 1);
        let name_end = self.word_end(name);
        if name_end == name {
            return None;
        }
        let kw = self.skip_blank_from(name_end);
        let kw_end = self.word_end(kw);
        (&self.text[kw..kw_end] == "in").then_some(open + 1)
    }

    /// In a spec document: is a `;` at `at` the end of a statement?
    fn ends_statement(&self, at: usize) -> bool {
        let next = self.skip_blank_from(at + 1);
        let end = self.word_end(next);
        next == self.bytes.len()
            || matches!(
                &self.text[next..end],
                "param" | "fluent" | "let" | "formula" | "dialect"
            )
    }

    fn next_token(&mut self) -> Result<Option<(usize, Tok, usize)>, UserError> {
        self.pos = self.skip_blank_from(self.pos);
        let start = self.pos;
        let Some(c) = self.peek(0) else {
            return Ok(None);
        };
        let spec = self.mode == Mode::Spec;
        let (tok, len) = match c {
            b'"' => return self.quoted().map(Some),
            b'0'..=b'9' => return self.number().map(Some),
            b'A'..=b'Z' | b'a'..=b'z' | b'_' => return self.word().map(Some),
            b'!' | b'~' => (Tok::Un(UnOp::Not), 1),
            b'&' | b'|' => {
                let double = self.peek(1) == Some(c);
                let big = if double && spec {
                    self.big_operator_follows(start + 2)
                } else {
                    None
                };
                if let Some(end) = big {
                    let tok = if c == b'&' { Tok::BigAnd } else { Tok::BigOr };
                    self.pos = end;
                    return Ok(Some((start, tok, end)));
                }
                let tok = if c == b'&' { Tok::And } else { Tok::Or };
                (tok, if double { 2 } else { 1 })
            }
            b'^' => (Tok::Xor, 1),
            b'-' if self.peek(1) == Some(b'>') => (Tok::Implies, 2),
            b'=' if self.peek(1) == Some(b'>') => (Tok::Implies, 2),
            b'<' if self.peek(1) == Some(b'-') && self.peek(2) == Some(b'>') => (Tok::Equiv, 3),
            b'<' if self.peek(1) == Some(b'=') && self.peek(2) == Some(b'>') => (Tok::Equiv, 3),
            b'<' => (Tok::Lt, 1),
            b'>' => (Tok::Gt, 1),
            b'(' => (Tok::LParen, 1),
            b')' => (Tok::RParen, 1),
            b'[' => (Tok::LBrack, 1),
            b']' => (Tok::RBrack, 1),
            b';' if spec && self.ends_statement(start) => (Tok::End, 1),
            b';' => (Tok::Semi, 1),
            b'+' => (Tok::Plus, 1),
            b'*' => (Tok::Star, 1),
            b'?' => (Tok::Question, 1),
            b'-' => (Tok::Minus, 1),
            b'/' => (Tok::Slash, 1),
            b'%' => (Tok::Percent, 1),
            b',' => (Tok::Comma, 1),
            b'.' if self.peek(1) == Some(b'.') => (Tok::DotDot, 2),
            b':' => (Tok::Colon, 1),
            b'=' => (Tok::Assign, 1),
            _ => {
                let ch = self.text[start..].chars().next().unwrap_or('?');
                return Err(UserError::new(
                    Span::new(start, start + ch.len_utf8()),
                    format!("unexpected character `{ch}`"),
                ));
            }
        };
        self.pos = start + len;
        Ok(Some((start, tok, self.pos)))
    }

    fn word(&mut self) -> Result<(usize, Tok, usize), UserError> {
        let start = self.pos;
        let end = self.word_end(start);
        let word = &self.text[start..end];
        self.pos = end;
        if word == "X" && self.text[end..].starts_with("[!]") {
            self.pos = end + 3;
            return Ok((start, Tok::Un(UnOp::StrongX), self.pos));
        }
        if let Some(tok) = formula_keyword(word) {
            return Ok((start, tok, end));
        }
        if self.mode == Mode::Spec
            && let Some(tok) = spec_keyword(word)
        {
            return Ok((start, tok, end));
        }
        if word.starts_with(|c: char| c.is_ascii_lowercase() || c == '_') {
            return Ok((start, Tok::Ident(word.to_owned()), end));
        }
        Err(UserError::new(Span::new(start, end), unknown_word(word)))
    }

    fn number(&mut self) -> Result<(usize, Tok, usize), UserError> {
        let start = self.pos;
        let mut end = start;
        while self.bytes.get(end).is_some_and(u8::is_ascii_digit) {
            end += 1;
        }
        let decimal = self.bytes.get(end) == Some(&b'.')
            && self.bytes.get(end + 1).is_some_and(u8::is_ascii_digit);
        if decimal {
            end += 1;
            while self.bytes.get(end).is_some_and(u8::is_ascii_digit) {
                end += 1;
            }
        }
        self.pos = end;
        let text = &self.text[start..end];
        let span = Span::new(start, end);
        let tok = if decimal {
            text.parse()
                .map(Tok::Decimal)
                .map_err(|_| UserError::new(span, format!("bad number `{}`", excerpt(text))))?
        } else {
            text.parse().map(Tok::Int).map_err(|_| {
                UserError::new(
                    span,
                    format!(
                        "integer `{}` is too large (at most 2^63 − 1)",
                        excerpt(text)
                    ),
                )
            })?
        };
        Ok((start, tok, end))
    }

    /// A double-quoted atom; `\"` and `\\` are the only escapes, any other character (line
    /// breaks included) stands for itself, so every atom name can be written — except the empty
    /// one, which is an error.
    fn quoted(&mut self) -> Result<(usize, Tok, usize), UserError> {
        let start = self.pos;
        let mut name = String::new();
        let mut chars = self.text[start + 1..].char_indices();
        while let Some((i, ch)) = chars.next() {
            match ch {
                '"' => {
                    self.pos = start + 1 + i + 1;
                    if name.is_empty() {
                        return Err(UserError::new(
                            Span::new(start, self.pos),
                            "an atom's name cannot be empty: `\"\"` names no fluent",
                        ));
                    }
                    return Ok((start, Tok::Quoted(name), self.pos));
                }
                '\\' => match chars.next() {
                    Some((_, e @ ('"' | '\\'))) => name.push(e),
                    Some((j, other)) => {
                        let at = start + 1 + j;
                        return Err(UserError::new(
                            Span::new(at - 1, at + other.len_utf8()),
                            format!(
                                "unknown escape `\\{other}` in a quoted atom (use `\\\"` or `\\\\`)"
                            ),
                        ));
                    }
                    None => break,
                },
                other => name.push(other),
            }
        }
        Err(UserError::new(
            Span::new(start, start + 1),
            "unterminated quoted atom: a `\"` opens here and is never closed",
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn toks(text: &str, mode: Mode) -> Vec<Tok> {
        lex(text, mode)
            .map(|v| v.into_iter().map(|(_, t, _)| t).collect())
            .unwrap_or_default()
    }

    #[test]
    fn strong_next_is_one_token_only_without_blanks() {
        assert_eq!(toks("X[!]a", Mode::Formula)[0], Tok::Un(UnOp::StrongX));
        assert_eq!(toks("X [!]a", Mode::Formula)[1], Tok::LBrack);
    }

    #[test]
    fn equivalence_is_read_greedily() {
        assert_eq!(toks("<->", Mode::Formula), vec![Tok::Equiv]);
        assert_eq!(toks("<a>b", Mode::Formula)[0], Tok::Lt);
    }

    #[test]
    fn statement_end_only_before_keywords() {
        let t = toks("let a = b ; c; formula", Mode::Spec);
        assert_eq!(t[4], Tok::Semi);
        assert_eq!(t[6], Tok::End);
        assert_eq!(toks("&&[c in 1..2]", Mode::Spec)[0], Tok::BigAnd);
        assert_eq!(toks("a &&[b]c", Mode::Spec)[1], Tok::And);
    }

    #[test]
    fn split_suggestion() {
        assert_eq!(split_operators("GFa").as_deref(), Some("G F a"));
        assert_eq!(split_operators("WXGb").as_deref(), Some("WX G b"));
        assert_eq!(split_operators("Apple"), None);
    }
}
