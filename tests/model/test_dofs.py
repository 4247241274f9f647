"""The DOF map: one source of DOF names; constrained DOF get no index.

Reference: the global ordering of docs/conventions.md (rotor nodes, five DOF each, then
pedestals, then the housing); elimination of constrained DOF keeps the others in order.
"""

from __future__ import annotations

import numpy as np
import pytest

from rubsim.dofs import HOUSING_DOF, ROTOR_DOF, DofMap, node_keys


def test_layout_without_constraints():
    """Index = 5 node + position in ROTOR_DOF, then pedestals, then the housing."""
    d = DofMap(n_nodes=3, n_pedestals=1, has_housing=True, labels={"seal": 2})
    assert d.size == 15 + 2 + 6
    assert [d.rotor(i, n) for i in range(3) for n in ROTOR_DOF] == list(range(15))
    assert d.pedestal(0, "y") == 16 and d.housing("rz") == 22
    assert d.rotor("seal", "ry") == 13
    assert d.names()[13] == "node 3 (seal) ry" and len(d.names()) == d.size
    assert d.keys[22] == ("housing", 0, HOUSING_DOF[-1])


def test_constrained_dofs_are_eliminated():
    """Pinning node 1's x and y removes two indices; the rest move up in order, lookups of
    the held DOF fail naming them, and per-node fields put 0 there."""
    held = frozenset(node_keys(0, ("x", "y")))
    d = DofMap(n_nodes=2, has_housing=True, constrained=held)
    assert d.size == 10 - 2 + 6
    assert d.rotor(0, "rx") == 0 and d.rotor(1, "x") == 3 and d.housing("x") == 8
    assert not d.is_free(0, "x") and d.is_free(0, "rz")
    with pytest.raises(KeyError, match="node 1 x is constrained"):
        d.rotor(0, "x")
    assert d.rotor_dofs("x") == [3] and d.rotor_nodes("x") == [1]
    q = np.arange(d.size, dtype=float)
    np.testing.assert_array_equal(d.node_values(q, "y"), [0.0, 4.0])
    assert list(d.locate(node_keys(0))) == [-1, -1, 0, 1, 2]
    e_y = d.unit_translation("y")
    assert e_y.sum() == 2 and e_y[d.rotor(1, "y")] == 1 and e_y[d.housing("y")] == 1
