"""The thesis's own numbers: the Chapter 4 tables rerun in both fidelities (with the
original program's quirks and the figures), the tables of Chapters 3 and 5 as data with their
regeneration, and the field measurements beside the model's predictions."""

from railbridge.thesis.chapter4 import Row, reproduce, thesis_cases

__all__ = ["Row", "reproduce", "thesis_cases"]
