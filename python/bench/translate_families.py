"""bolt.translate from Python against the `bolt` command's core time, LTLf2DFA (MONA) and
flloat (pythomata) on the nine scaling families, one run, side by side, printed as a table.

    python bench/translate_families.py [--bolt target/release/bolt] [--repeat 5] [--timeout 60]
        [--families conj_f,gf_resp,...] [--csv out.csv]

bolt (Python): the median over `--repeat` runs of `bolt.translate(text)` in this process (text
parsed, alphabet built, DFA translated and minimized; what a Python user waits for), and of
`bolt.translate(formula)` on the formula parsed once (`py f s`: the same work as the command's
figure, which builds its formula without text).
bolt (command): the median `total_s` of `bolt scale FAMILY --n … --repeat R --no-guards` (the
command's in-process time to the same minimal DFA). `py/cmd` is `py f s` over `cmd s`. LTLf2DFA: translation to a MONA program in
process plus MONA's wall time (with `(0 in $)` conjoined so that the empty trace is rejected,
as bolt does). flloat: `to_automaton()` (pythomata's determinization and minimization) of
`(f) & true`, which rejects the empty trace. The peers run in a child process each, killed at
`--timeout`; a family stops running a peer after its first failure. Peers are imported only
here and must be installed in the interpreter that runs this script (`pip install ltlf2dfa
flloat`, and `apt-get install mona`); a missing one is reported, not fatal.
"""

from __future__ import annotations

import argparse
import csv
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import bolt

SIZES = {
    "conj_f": [4, 8, 12, 14],
    "gf_resp": [4, 6, 8, 9],
    "nested_until": [4, 8, 12, 16],
    "xn": [16, 64, 128],
    "nth_last": [8, 12, 14, 16],
    "breakout_r2": [16, 48, 96],
    "breakout_r3": [16, 64],
    "breakout_ev_r2": [8, 16, 32, 48],
    "sapientino": [16, 64, 128],
}


def peer_ltlf2dfa(formula: str) -> tuple[int, float]:
    from ltlf2dfa.base import MonaProgram
    from ltlf2dfa.parser.ltlf import LTLfParser

    parser = LTLfParser()
    start = time.perf_counter()
    program = MonaProgram(parser(formula)).mona_program().rstrip()
    translate_s = time.perf_counter() - start
    # Conjoin "the trace has a first position" to the program's formula (its last line).
    head, _, last = program.rpartition("\n")
    program = f"{head}\n({last.rstrip(';')}) & (0 in $);\n"
    with tempfile.NamedTemporaryFile("w", suffix=".mona", delete=False) as fh:
        fh.write(program)
    try:
        start = time.perf_counter()
        out = subprocess.run(["mona", "-q", "-u", "-w", fh.name], capture_output=True, text=True).stdout
        mona_s = time.perf_counter() - start
    finally:
        os.unlink(fh.name)
    m = re.search(r"Automaton has (\d+) states?", out)
    if not m:
        raise RuntimeError(out.strip().splitlines()[-1] if out.strip() else "no output")
    return int(m.group(1)) - 1, translate_s + mona_s  # MONA adds a dummy initial state


def peer_flloat(formula: str) -> tuple[int, float]:
    from flloat.parser.ltlf import LTLfParser

    parsed = LTLfParser()(f"({formula}) & true")
    start = time.perf_counter()
    dfa = parsed.to_automaton()
    return len(dfa.states), time.perf_counter() - start


PEERS = {"ltlf2dfa": peer_ltlf2dfa, "flloat": peer_flloat}


def run_peer(tool: str, formula: str, timeout: float) -> tuple[str, float | None]:
    """(states or a failure word, seconds) of one peer run in a child process."""
    try:
        p = subprocess.run(
            [sys.executable, __file__, "--peer", tool, formula],
            capture_output=True, text=True, timeout=timeout,
        )
    except subprocess.TimeoutExpired:
        return "timeout", None
    if p.returncode != 0:
        last = (p.stderr.strip().splitlines() or ["error"])[-1]
        return ("missing" if "ModuleNotFoundError" in last or "No such file" in last else "error"), None
    states, seconds = p.stdout.split()
    return states, float(seconds)


def bolt_command(binary: str, family: str, sizes: list[int], repeat: int, timeout: float) -> dict[int, float]:
    with tempfile.TemporaryDirectory() as out:
        subprocess.run(
            [binary, "scale", family, "--n", ",".join(map(str, sizes)), "--repeat", str(repeat),
             "--no-guards", "--timeout", str(int(timeout)), "--out", out],
            check=True, capture_output=True,
        )
        rows = list(csv.DictReader(open(Path(out) / "scale.csv")))
    return {int(r["n"]): float(r["total_s"]) for r in rows if r["status"] == "ok"}


def bolt_python(text: str, repeat: int) -> tuple[int, float, float]:
    """States, and the median seconds of translating the text and the parsed formula."""
    times, formula_times, states = [], [], 0
    formula = bolt.parse(text, dialect="ltlf2dfa")
    for _ in range(repeat):
        start = time.perf_counter()
        dfa = bolt.translate(text, dialect="ltlf2dfa")
        times.append(time.perf_counter() - start)
        start = time.perf_counter()
        bolt.translate(formula)
        formula_times.append(time.perf_counter() - start)
        states = dfa.num_states
    return states, statistics.median(times), statistics.median(formula_times)


def main() -> None:
    if len(sys.argv) == 4 and sys.argv[1] == "--peer":
        states, seconds = PEERS[sys.argv[2]](sys.argv[3])
        print(states, f"{seconds:.6f}")
        return
    repo = Path(__file__).resolve().parents[2]
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bolt", default=str(repo / "target" / "release" / "bolt"))
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--timeout", type=float, default=60)
    parser.add_argument("--families", default=",".join(SIZES))
    parser.add_argument("--peers", default="ltlf2dfa,flloat")
    parser.add_argument("--csv")
    args = parser.parse_args()
    peers = [p for p in args.peers.split(",") if p]
    rows = []
    header = f"{'family':15} {'n':>4} {'states':>7} {'py s':>9} {'py f s':>9} {'cmd s':>9} {'py/cmd':>6}"
    for p in peers:
        header += f" {p + ' s':>12} {'×py':>8}"
    print(header)
    for family in args.families.split(","):
        sizes = SIZES[family]
        command = bolt_command(args.bolt, family, sizes, args.repeat, args.timeout)
        failed: set[str] = set()
        for n in sizes:
            text = bolt.family(family, n, dialect="ltlf2dfa")
            states, py_s, py_f_s = bolt_python(text, args.repeat)
            cmd_s = command.get(n)
            row = {"family": family, "n": n, "states": states, "python_s": py_s,
                   "python_formula_s": py_f_s, "command_s": cmd_s}
            line = f"{family:15} {n:4d} {states:7d} {py_s:9.2e} {py_f_s:9.2e} "
            line += f"{cmd_s:9.2e} {py_f_s / cmd_s:6.2f}" if cmd_s else f"{'—':>9} {'—':>6}"
            for p in peers:
                if p in failed:
                    got, secs = "not run", None
                else:
                    got, secs = run_peer(p, text, args.timeout)
                    if secs is None:
                        failed.add(p)
                    elif int(got) != states:
                        got = f"MISMATCH {got}"
                row[f"{p}_s"], row[f"{p}_states"] = secs, got
                line += f" {secs:12.2e} {secs / py_s:8.0f}" if secs else f" {got:>12} {'—':>8}"
            print(line, flush=True)
            rows.append(row)
    if args.csv:
        with open(args.csv, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)


if __name__ == "__main__":
    main()
