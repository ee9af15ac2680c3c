"""Named layouts of the flat float64 arrays the flight core works on (the firmware's and the world's).

A :class:`Layout` declares an array's fields once, in order, each with its width: the offsets follow from
the order and are never typed by hand, so inserting a field moves every offset after it consistently.
Each module assigns the offsets it declares to module-level constants (``E_ROLL = F.field("E_ROLL")``),
which compiled code reads as constants; ``tests/test_architecture.py`` checks that every constant names
the field it holds.  :meth:`Layout.name_of` turns an index back into a field name (``"E_FX+2"``), for a
reader of a dumped array.
"""

from __future__ import annotations


class Layout:
    """The fields of one flat array: name -> (offset, width), in declaration order."""

    def __init__(self, what: str) -> None:
        self.what = what          # what the array is, for messages
        self.size = 0
        self.fields: dict[str, tuple[int, int]] = {}

    def field(self, name: str, width: int = 1) -> int:
        """Declare the next field (``width`` values); returns its offset."""
        if name in self.fields:
            raise ValueError(f"{self.what}: field {name} declared twice")
        if width < 1:
            raise ValueError(f"{self.what}: field {name} has width {width}")
        offset = self.size
        self.fields[name] = (offset, width)
        self.size += width
        return offset

    def fields_of(self, *names: str) -> tuple[int, ...]:
        """Declare several fields of one value each, in order; returns their offsets."""
        return tuple(self.field(name) for name in names)

    def offset(self, name: str) -> int:
        return self.fields[name][0]

    def width(self, name: str) -> int:
        return self.fields[name][1]

    def name_of(self, index: int) -> str:
        """The field ``index`` falls in, as ``NAME`` or ``NAME+k``."""
        for name, (offset, width) in self.fields.items():
            if offset <= index < offset + width:
                return name if index == offset else f"{name}+{index - offset}"
        raise IndexError(f"{self.what}: no field at {index} (size {self.size})")

    def __len__(self) -> int:
        return self.size
