"""The map of a coupled system's degrees of freedom: named blocks with offsets and labels.

Every component of a model (a chord, the supports' caps, a vehicle) declares a block of
degrees of freedom; the :class:`DofMap` places the blocks one after another and keeps a
label for every degree of freedom, so that histories can be addressed by name
(``"chord1/w@3.505"``) rather than by column index.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass


@dataclass(frozen=True)
class DofBlock:
    """One component's degrees of freedom: ``offset .. offset + size - 1`` of the system."""

    name: str
    offset: int
    labels: tuple[str, ...]

    @property
    def size(self) -> int:
        """The number of degrees of freedom in the block."""
        return len(self.labels)

    @property
    def stop(self) -> int:
        """One past the block's last degree of freedom."""
        return self.offset + self.size

    def slice(self) -> slice:
        """The block's degrees of freedom as a slice of the system vector."""
        return slice(self.offset, self.stop)


@dataclass(frozen=True)
class DofMap:
    """The blocks of a system, in order; see the module docstring."""

    blocks: tuple[DofBlock, ...]

    @classmethod
    def of(cls, named: Sequence[tuple[str, Sequence[str]]]) -> DofMap:
        """A map of blocks given as ``(name, labels)`` in order."""
        blocks = []
        offset = 0
        for name, labels in named:
            blocks.append(DofBlock(name, offset, tuple(labels)))
            offset += len(labels)
        names = [block.name for block in blocks]
        if len(set(names)) != len(names):
            raise ValueError(f"block names must be unique: {names}")
        return cls(tuple(blocks))

    @property
    def size(self) -> int:
        """The number of degrees of freedom of the system."""
        return self.blocks[-1].stop if self.blocks else 0

    @property
    def labels(self) -> tuple[str, ...]:
        """Every degree of freedom's label, in system order."""
        return tuple(label for block in self.blocks for label in block.labels)

    def block(self, name: str) -> DofBlock:
        """The block called ``name``."""
        for block in self.blocks:
            if block.name == name:
                return block
        raise KeyError(f"no block {name!r}; blocks: {[b.name for b in self.blocks]}")

    def index(self, label: str) -> int:
        """The system index of the degree of freedom labelled ``label``."""
        try:
            return self.labels.index(label)
        except ValueError:
            raise KeyError(f"no degree of freedom {label!r}") from None
