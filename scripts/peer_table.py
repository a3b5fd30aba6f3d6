#!/usr/bin/env python3
"""Markdown table of a `compare_peers.sh` CSV: one row per (family, n) with bolt's times, the
LTLf2DFA time and the ratios LTLf2DFA / bolt (to the minimal DFA, then with every guard built).

usage: scripts/peer_table.py compare.csv > table.md
"""
import csv
import sys


def fmt(x):
    if x is None:
        return "—"
    if x >= 100:
        return f"{x:,.0f}"
    if x >= 10:
        return f"{x:.1f}"
    if x >= 1:
        return f"{x:.2f}"
    return f"{x:.2g}" if x >= 0.001 else f"{x:.1e}"


def ratio(a, b):
    if a is None or b is None or b <= 0:
        return "—"
    r = a / b
    return f"{r:,.0f}" if r >= 100 else (f"{r:.1f}" if r >= 10 else f"{r:.2g}")


rows = {}
order = []
for r in csv.DictReader(open(sys.argv[1])):
    key = (r["family"], int(r["n"]))
    if key not in rows:
        rows[key] = {}
        order.append(key)
    rows[key][r["tool"]] = r

print("| family | n | states | bolt s | bolt → MONA file s | LTLf2DFA s | LTLf2DFA/bolt | LTLf2DFA/(bolt → MONA file) |")
print("|---|---|---|---|---|---|---|---|")
for key in order:
    tools = rows[key]

    def secs(tool):
        t = tools.get(tool)
        if t is None or not t["states"].isdigit():
            return None
        return float(t["seconds"])

    def status(tool):
        t = tools.get(tool)
        if t is None:
            return "not run"
        return fmt(float(t["seconds"])) if t["states"].isdigit() else t["states"]

    states = next((t["states"] for t in tools.values() if t["states"].isdigit()), "?")
    b, g, m = secs("bolt"), secs("bolt+mona"), secs("ltlf2dfa")
    print(f"| {key[0]} | {key[1]} | {int(states):,} | {status('bolt')} | {status('bolt+mona')} "
          f"| {status('ltlf2dfa')} | {ratio(m, b)} | {ratio(m, g)} |"
          if states != "?" else
          f"| {key[0]} | {key[1]} | ? | {status('bolt')} | {status('bolt+mona')} | {status('ltlf2dfa')} | — | — |")
