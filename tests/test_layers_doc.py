"""The README's sentence on the layers is the contract ``make lint`` checks (pyproject.toml,
import-linter): the same layers, in the same order, the same packages in each."""

from __future__ import annotations

import re
import tomllib
from pathlib import Path

ROOT = Path(__file__).parents[1]


def test_the_readme_names_the_layers_of_the_contract() -> None:
    config = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    (contract,) = [c for c in config["tool"]["importlinter"]["contracts"] if c["type"] == "layers"]
    layers = [sorted(p.strip() for p in layer.split("|")) for layer in contract["layers"]]
    text = " ".join((ROOT / "README.md").read_text(encoding="utf-8").split())
    m = re.search(r"The packages are layered, checked by `make lint`.*?: (.*?); each", text)
    assert m, "README: the layers sentence is gone"
    written = [sorted(re.findall(r"`([a-z_]+)`", part)) for part in m.group(1).split(" > ")]
    assert written == layers
    # and every package of motiontree is in a layer
    packages = {
        p.name if p.is_dir() else p.stem
        for p in (ROOT / "src" / "motiontree").iterdir()
        if (p.is_dir() and (p / "__init__.py").exists()) or p.suffix == ".py"
    } - {"__init__"}
    assert packages == {p for layer in layers for p in layer}
