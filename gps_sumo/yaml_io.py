"""YAML reading for every user file and ``--set`` value: ``yaml.safe_load`` with YAML 1.2
numbers, so ``1e-3`` and ``1e30`` are floats as users write them (YAML 1.1, PyYAML's default,
reads a float only with a dot: ``1.0e-3``)."""

from __future__ import annotations

import re
from typing import Any

import yaml


class NumberLoader(yaml.SafeLoader):
    """``yaml.SafeLoader`` whose implicit floats follow YAML 1.2 (``1e-3``, ``-2E+5``, ``.5``)."""


NumberLoader.yaml_implicit_resolvers = {
    k: [(tag, regex) for tag, regex in v if tag != "tag:yaml.org,2002:float"]
    for k, v in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
NumberLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
                    |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
                    |[-+]?\.[0-9_]+(?:[eE][-+]?[0-9]+)?
                    |[-+]?\.(?:inf|Inf|INF)
                    |\.(?:nan|NaN|NAN))$""", re.X),
    list("-+0123456789."),
)


def load_yaml(text: str) -> Any:
    """``text`` parsed like ``yaml.safe_load``, with YAML 1.2 floats (raises ``yaml.YAMLError``)."""
    return yaml.load(text, Loader=NumberLoader)
