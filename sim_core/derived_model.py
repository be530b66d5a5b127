"""A frozen pydantic model whose derived values (tables, packed arrays) are cached properties.

``functools.cached_property`` stores its value in the instance ``__dict__``, and pydantic's
``model_copy`` copies that dictionary: a copy made with ``update=`` would keep the arrays of
the original — a still-water copy of an environment would still carry its current. Copies here
drop every cached value, so they are derived again from the copy's own fields.
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import cached_property
from typing import Any, Self

from pydantic import BaseModel


class DerivedModel(BaseModel):
    def model_copy(self, *, update: Mapping[str, Any] | None = None, deep: bool = False) -> Self:
        copy = super().model_copy(update=update, deep=deep)
        for cls in type(self).__mro__:
            for name, attr in vars(cls).items():
                if isinstance(attr, cached_property):
                    copy.__dict__.pop(name, None)
        return copy
