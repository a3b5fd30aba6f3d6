//! Parsing formulas: text → tokens ([`lexer`](super::lexer)) → syntax tree (the lalrpop grammar
//! in `grammar/bolt.lalrpop`) → [`Formula`] in an [`Arena`] ([`lower`](super::lower)).
//!
//! This is the one place where lalrpop's errors are turned into [`ParseError`]s; the generated
//! parser stays private. Parsing never panics and never recurses deeper than
//! [`MAX_DEPTH`](crate::syntax::MAX_DEPTH) operators (parentheses do not count), whatever the
//! input; cost is linear in the text.

use super::ast::{GrammarError, Stmt};
use super::lexer::{self, Mode, Tok, UserError, excerpt};
use super::lower::{Plain, lower_formula};
use super::{Arena, Dialect, Formula, Span};

lalrpop_util::lalrpop_mod!(
    #[allow(clippy::all, clippy::pedantic, unused_qualifications)]
    grammar,
    "/bolt.rs"
);

/// A syntax error: where, and what was expected.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct ParseError {
    /// Where the error is (byte offsets into the parsed text).
    pub span: Span,
    /// What is wrong.
    pub message: String,
    /// What would have been accepted there, in readable form (for example `` `)` `` or
    /// `a formula`); empty when the error is not about an unexpected token.
    pub expected: Vec<String>,
}

impl From<UserError> for ParseError {
    fn from(e: UserError) -> Self {
        ParseError {
            span: e.span,
            message: e.message,
            expected: Vec::new(),
        }
    }
}

/// Parse one formula written in `dialect` into `arena`.
///
/// ```
/// use bolt::syntax::{parse_formula, Arena, Dialect, Node};
/// let mut arena = Arena::new();
/// let f = parse_formula(&mut arena, "G(a -> X[!] b)", Dialect::Default).unwrap();
/// assert!(matches!(arena.node(f), Node::Always(_)));
/// // The same text in another dialect can mean something else: plain `X` is weak by default,
/// // strong in `ltlf2dfa`.
/// let weak = parse_formula(&mut arena, "X a", Dialect::Default).unwrap();
/// let strong = parse_formula(&mut arena, "X a", Dialect::Ltlf2dfa).unwrap();
/// assert!(matches!(arena.node(weak), Node::WeakNext(_)));
/// assert!(matches!(arena.node(strong), Node::Next(_)));
/// let err = parse_formula(&mut arena, "a &", Dialect::Default).unwrap_err();
/// assert_eq!(err.span.start, 3);
/// ```
pub fn parse_formula(
    arena: &mut Arena,
    text: &str,
    dialect: Dialect,
) -> Result<Formula, ParseError> {
    let tokens = lexer::lex(text, Mode::Formula)?;
    let tree = grammar::TopParser::new()
        .parse(dialect, tokens)
        .map_err(|e| convert(text, e))?;
    Ok(lower_formula(arena, dialect, &mut Plain, &tree)?)
}

/// The syntax tree of a spec document (for [`crate::spec`]) and the dialect its formulas are
/// written in: the one its first statement `dialect NAME;` names, the default otherwise.
pub(crate) fn parse_spec_tree(text: &str) -> Result<(Dialect, Vec<Stmt>), ParseError> {
    let tokens = lexer::lex(text, Mode::Spec)?;
    let dialect = match tokens.as_slice() {
        [(_, Tok::KwDialect, _), (l, Tok::Ident(name), r), ..] => name
            .parse::<Dialect>()
            .map_err(|m| ParseError::from(UserError::new(Span::new(*l, *r), m)))?,
        _ => Dialect::Default,
    };
    let stmts = grammar::SpecParser::new()
        .parse(dialect, tokens)
        .map_err(|e| convert(text, e))?;
    Ok((dialect, stmts))
}

fn convert(text: &str, e: GrammarError) -> ParseError {
    use lalrpop_util::ParseError as P;
    match e {
        P::User { error } => error.into(),
        P::InvalidToken { location } => ParseError {
            span: Span::new(location, location),
            message: "invalid token".into(),
            expected: Vec::new(),
        },
        P::UnrecognizedEof { location, expected } => ParseError {
            span: Span::new(location, location),
            message: "unexpected end of input".into(),
            expected: readable(expected),
        },
        P::UnrecognizedToken {
            token: (l, _, r),
            expected,
        } => ParseError {
            span: Span::new(l, r),
            message: format!("unexpected `{}`", excerpt(text.get(l..r).unwrap_or("?"))),
            expected: readable(expected),
        },
        P::ExtraToken { token: (l, _, r) } => ParseError {
            span: Span::new(l, r),
            message: format!(
                "unexpected `{}` after a complete formula",
                excerpt(text.get(l..r).unwrap_or("?"))
            ),
            expected: Vec::new(),
        },
    }
}

/// The terminals that may start a formula: when all are expected, say "a formula" instead.
const FORMULA_START: [&str; 9] = [
    "atom",
    "quoted atom",
    "constant",
    "unary operator",
    "(",
    "<",
    "[",
    "&&[",
    "||[",
];

/// Turn lalrpop's terminal names (quoted as in the grammar) into readable names.
fn readable(expected: Vec<String>) -> Vec<String> {
    let names: Vec<String> = expected
        .into_iter()
        .map(|s| s.trim_matches('"').replace("\\\"", "\""))
        .collect();
    let starts_formula = ["atom", "constant", "unary operator", "("]
        .iter()
        .all(|s| names.iter().any(|n| n == s));
    let mut out = Vec::new();
    if starts_formula {
        out.push("a formula".to_owned());
    }
    for n in names {
        if starts_formula && FORMULA_START.contains(&n.as_str()) {
            continue;
        }
        let pretty = match n.as_str() {
            "atom" => "an atom".to_owned(),
            "quoted atom" => "a quoted atom".to_owned(),
            "integer" => "an integer".to_owned(),
            "decimal number" => "a decimal number".to_owned(),
            "constant" => "a constant (true, false, tt, ff, last, end, start)".to_owned(),
            "unary operator" => "a unary operator (! X X[!] WX N F G Y WY O H)".to_owned(),
            "U, R, W, M, V or S" => "a binary temporal operator (U R W M V S)".to_owned(),
            "; (end of statement)" => "`;` (end of statement)".to_owned(),
            other => format!("`{other}`"),
        };
        if !out.contains(&pretty) {
            out.push(pretty);
        }
    }
    out
}
