"""How counts read in railcorr's messages and summaries."""

from __future__ import annotations


def count(n: int, noun: str) -> str:
    """`n` and the noun in the number it takes: "1 figure", "4 figures", "0 points"."""
    return f"{n} {noun}" if n == 1 else f"{n} {noun}s"
