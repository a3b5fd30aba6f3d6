"""Shared fixtures: the repository's formula corpus (tests/data/corpus.tsv)."""

from __future__ import annotations

import pathlib

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


def corpus_rows():
    """(line, formula, trace, mode, expected) of every row of the shared corpus; a trace is a
    list of letters, each a set of true fluents."""
    rows = []
    text = (REPO / "tests" / "data" / "corpus.tsv").read_text()
    for i, line in enumerate(text.splitlines(), 1):
        if line.startswith("#") or not line.strip():
            continue
        cols = line.split("\t")
        trace = []
        if cols[1] != "-":
            for letter in cols[1].split(";"):
                trace.append(set() if letter == "{}" else set(letter.split(",")))
        rows.append((i, cols[0], trace, cols[2], cols[3] == "true"))
    return rows


@pytest.fixture(scope="session")
def corpus():
    rows = corpus_rows()
    assert len(rows) >= 55
    return rows
