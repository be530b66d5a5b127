"""YAML and JSON documents from text, for every file and body the project reads.

One parser with one set of refusals: not YAML/JSON, a lone surrogate escape (no text holds one),
YAML aliases from untrusted text (a few bytes of nested aliases expand into a document too big
to walk), and nesting deeper than ``MAX_NESTING`` (Python's parsers and everything that walks a
document recurse). Each refusal is a ``GlideStationError`` naming where, so a reader turns it
into its own error type.
"""

from __future__ import annotations

import json
from typing import Any

import yaml

from .errors import NESTED_TOO_DEEPLY, GlideStationError, too_deep

# libyaml when PyYAML has it: the pure-Python parser takes ~100 ms for a preset file
_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


class _NoAliasLoader(yaml.SafeLoader):
    def compose_node(self, parent: Any, index: Any) -> Any:
        if self.check_event(yaml.AliasEvent):
            mark = self.peek_event().start_mark
            raise yaml.composer.ComposerError(None, None, "aliases (*name) are not accepted", mark)
        return super().compose_node(parent, index)


def parse_document(text: str, source: str, *, json_only: bool = False, aliases: bool = True) -> Any:
    """The document of a YAML or JSON text (JSON is YAML too; ``json_only``: strict JSON;
    ``aliases=False`` for text from elsewhere). ``source`` names the text in errors."""
    try:
        if json_only:
            doc = json.loads(text)
        else:
            doc = yaml.load(text, Loader=_LOADER if aliases else _NoAliasLoader)
        json.dumps(doc, ensure_ascii=False, default=str).encode("utf-8")
    except (json.JSONDecodeError, yaml.YAMLError) as e:
        raise GlideStationError("(file)", source, f"not valid YAML/JSON: {e}") from None
    except UnicodeEncodeError:
        raise GlideStationError(
            "(file)", source, "holds an escaped lone surrogate: not text"
        ) from None
    except RecursionError:
        raise GlideStationError("(file)", source, NESTED_TOO_DEEPLY) from None
    deep = too_deep(doc, "(file)")
    if deep is not None:
        raise GlideStationError(deep, None, NESTED_TOO_DEEPLY)
    return doc
