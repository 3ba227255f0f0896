# SPDX-License-Identifier: GPL-2.0-or-later
"""Fixtures for the add-on tests (run inside Blender by run.py)."""

from __future__ import annotations

import os

import addon_utils
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
ADDON = "constrained_uv"


def _raise(error: Exception) -> None:
    raise error


@pytest.fixture(scope="session", autouse=True)
def addon():
    """The add-on from this checkout, enabled for the whole session."""
    import constrained_uv

    expected = os.path.join(ROOT, "addon", ADDON, "__init__.py")
    assert os.path.samefile(constrained_uv.__file__, expected), constrained_uv.__file__
    addon_utils.enable(ADDON, default_set=True, handle_error=_raise)
    yield constrained_uv
    addon_utils.disable(ADDON, default_set=True, handle_error=_raise)


@pytest.fixture
def solver(addon):
    """The native module; a missing module fails the test (never skips it)."""
    from constrained_uv import native

    native.reset()
    if not native.available():
        pytest.fail(native.load_error())
    return native.load()
