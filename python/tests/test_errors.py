"""Errors are Python exceptions with the command's located messages."""

from __future__ import annotations

import pytest

import bolt

# What `bolt parse 'a &'` prints on stderr (tests/check_cli.rs pins the location line).
MISSING_OPERAND = """\
error: unexpected end of input
  ┌─ <formula>:1:4
  │
1 │ a &
  │    ^
  │
  = expected a formula"""


def test_parse_error_carries_the_commands_rendering():
    with pytest.raises(bolt.ParseError) as info:
        bolt.parse("a &")
    e = info.value
    assert str(e) == MISSING_OPERAND
    assert (e.span, e.line, e.column) == ((3, 3), 1, 4)
    assert e.message == "unexpected end of input"
    assert "a formula" in e.expected
    assert isinstance(e, bolt.BoltError)


def test_translate_reports_the_same_error():
    with pytest.raises(bolt.ParseError) as info:
        bolt.translate("a &")
    assert str(info.value) == MISSING_OPERAND


@pytest.mark.parametrize(
    "text,span",
    [("G GFa", (2, 5)), ("a U Foo", (4, 7)), ("(a", (2, 2)), ('a & "b', (4, 5)), ("a b", (2, 3))],
)
def test_parse_error_spans(text, span):
    with pytest.raises(bolt.ParseError) as info:
        bolt.parse(text)
    assert info.value.span == span


def test_columns_count_characters_on_later_lines():
    text = 'fluent "é";\nformula x reward 1: "é" & F b;'
    with pytest.raises(bolt.SpecError) as info:
        bolt.Spec(text, name="doc.bolt")
    e = info.value
    line = text.splitlines()[1]
    assert (e.line, e.column) == (2, line.index("b;") + 1)  # characters, not bytes
    assert "undeclared fluent `b`" in e.message
    assert f"doc.bolt:2:{e.column}" in str(e)
    assert isinstance(e, bolt.ParseError)


def test_spec_parameter_errors():
    with pytest.raises(bolt.SpecError, match="unknown parameter `m`"):
        bolt.Spec("param n = 2;\nfluent p[1..m];")


def test_bad_options_are_value_errors():
    with pytest.raises(ValueError, match="unknown dialect"):
        bolt.parse("a", dialect="nope")
    with pytest.raises(ValueError, match="unknown strategy"):
        bolt.translate("a", strategy="fast")
    with pytest.raises(ValueError, match="empty-trace"):
        bolt.translate("a", empty_trace="maybe")
    with pytest.raises(ValueError, match="unknown family"):
        bolt.family("nope", 1)


def test_translation_limits_and_unsupported_nesting():
    with pytest.raises(bolt.TranslateError, match="states"):
        bolt.translate(bolt.family("nth_last", 10), max_states=100)
    with pytest.raises(bolt.TranslateError, match="past operator"):
        bolt.translate("Y F a")
    with pytest.raises(bolt.TranslateError, match="fluent `b`"):
        bolt.translate("F b", fluents=["a"])


def test_letters_are_checked():
    dfa = bolt.translate("F a")
    with pytest.raises(bolt.TraceError, match="unknown fluent `x`"):
        dfa.step(0, {"x"})
    with pytest.raises(TypeError, match="not a str"):
        dfa.step(0, "a")
    with pytest.raises(bolt.TraceError, match="one value per fluent"):
        dfa.step(0, [True, False])
    with pytest.raises(TypeError, match="mixes"):
        bolt.translate("F a & F b").step(0, ["a", True])
    with pytest.raises(IndexError):
        dfa.step(7, set())
    m = bolt.Monitor("F a", ignore_unknown=True)
    assert m.step({"x", "a"}) == ["permanently_satisfied"]


def test_malformed_json_is_an_automaton_error():
    with pytest.raises(bolt.AutomatonError, match="malformed"):
        bolt.Dfa.from_json("{")
    with pytest.raises(bolt.AutomatonError, match="format"):
        bolt.Dfa.from_json(bolt.translate("F a").to_json().replace("bolt-dfa", "other"))


def test_trace_file_errors_are_located(tmp_path):
    path = tmp_path / "t.jsonl"
    path.write_text('["a"]\n["a", 3]\n')
    with pytest.raises(bolt.TraceError) as info:
        bolt.check("F a", path)
    e = info.value
    assert str(e) == f"{path}:2:7: expected a fluent name (a JSON string), found a number (trace 1)"
    assert (e.trace, e.line, e.column) == (1, 2, 7)
