"""Reproduction of the thesis's published tables."""

from railbridge.reproduce.chapter4 import Row, reproduce, thesis_cases

__all__ = ["Row", "reproduce", "thesis_cases"]
