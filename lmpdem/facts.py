"""A short description of the main objects for people: one line in a console (``repr``), a small
table in a notebook (``_repr_html_``), from the object's ``facts()`` (label, value pairs)
instead of a dump of every field."""
from __future__ import annotations

import html


class Facts:
    def facts(self) -> list[tuple[str, str]]:
        raise NotImplementedError

    def __repr__(self) -> str:
        return f"{type(self).__name__}({', '.join(f'{k} {v}' for k, v in self.facts())})"

    def _repr_html_(self) -> str:
        rows = "".join(f"<tr><th style='text-align:left'>{html.escape(k)}</th><td style='text-align:left'>"
                       f"{html.escape(v)}</td></tr>" for k, v in self.facts())
        return f"<table><caption style='text-align:left'><b>{type(self).__name__}</b></caption>{rows}</table>"
