"""motiontree.interop — BehaviorTree.CPP v4 XML export and import (Groot2 opens the export).

::

    from motiontree.interop import export_btcpp, load_btcpp

    xml = export_btcpp(tree)                  # str: <root BTCPP_format="4"> ...
    tree2 = load_btcpp("insert.xml", registry)

See ``docs/interop.md`` for the mapping of processors, decorators, ports and conditions.
"""

from motiontree.interop.btcpp_export import export_btcpp
from motiontree.interop.btcpp_import import load_btcpp, load_btcpp_text
from motiontree.interop.errors import InteropError, InteropWarning
from motiontree.interop.yaml_export import tree_to_yaml

__all__ = [
    "InteropError",
    "InteropWarning",
    "export_btcpp",
    "load_btcpp",
    "load_btcpp_text",
    "tree_to_yaml",
]
