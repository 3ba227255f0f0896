# SPDX-License-Identifier: GPL-2.0-or-later
"""Loads the native solver module ``cuv_native`` once, on first use.

The build puts a copy of the compiled module inside this package
(``constrained_uv/cuv_native*.so``); a ``cuv_native`` found on ``sys.path``
(for example ``build/python``) is the fallback. Nothing here runs at add-on
import time: the operator's ``poll`` and ``execute`` call :func:`available`
and :func:`load`, so a missing or broken binary disables the operator with
an explanation instead of breaking the add-on's registration.

A compiled module cannot be reloaded, so the outcome of the first attempt is
kept for the whole session (see :func:`reset` for tests).

The packaged zip (``scripts/package.sh``) carries the shared libraries the
module needs in ``libs/``; they are loaded first, in the order of
``libs/load_order.txt``, so the module finds them already loaded by their
names and needs no -dev packages (nor any library) on the system.
"""

from __future__ import annotations

import os

_NOT_TRIED = object()
_module = _NOT_TRIED
_error: str | None = None


class NativeUnavailable(ImportError):
    """``cuv_native`` could not be imported; the message says why."""


def _preload_bundled_libraries() -> None:
    folder = os.path.join(os.path.dirname(os.path.abspath(__file__)), "libs")
    order = os.path.join(folder, "load_order.txt")
    if not os.path.isfile(order):
        return  # a checkout: the system's libraries
    import ctypes

    with open(order, encoding="utf-8") as handle:
        for name in handle.read().split():
            try:  # already in the process (Blender's own libgomp, say): use that one
                ctypes.CDLL(name, mode=os.RTLD_NOLOAD | ctypes.RTLD_GLOBAL)
                continue
            except OSError:
                pass
            try:
                ctypes.CDLL(os.path.join(folder, name), mode=ctypes.RTLD_GLOBAL)
            except OSError as error:
                raise NativeUnavailable(
                    f"cuv_native: bundled library {name} failed to load: {error}"
                )


def _import():
    _preload_bundled_libraries()
    try:
        from . import cuv_native  # the copy the build places in the add-on
    except ImportError as bundled_error:
        try:
            import cuv_native  # e.g. build/python on sys.path
        except ImportError as path_error:
            raise NativeUnavailable(
                f"cuv_native failed to load (bundled: {bundled_error}; "
                f"sys.path: {path_error}); build it with scripts/build.sh"
            ) from path_error
    return cuv_native


def load():
    """Return the ``cuv_native`` module.

    :raises NativeUnavailable: when the module cannot be imported.
    """
    global _module, _error
    if _module is _NOT_TRIED:
        try:
            _module = _import()
        except NativeUnavailable as error:
            _module = None
            _error = str(error)
    if _module is None:
        raise NativeUnavailable(_error)
    return _module


def available() -> bool:
    """True when :func:`load` succeeds (tries the import on the first call)."""
    try:
        load()
    except NativeUnavailable:
        return False
    return True


def load_error() -> str | None:
    """Why the module is unavailable, or None when it loaded (or was not tried)."""
    return _error


def reset(module=_NOT_TRIED, error: str | None = None) -> None:
    """Forget the cached import (tests use this to simulate a missing module).

    :arg module: the module to pretend was loaded, None for "failed to load"
       (then ``error`` is the message), or nothing to import again on next use.
    """
    global _module, _error
    _module = module
    _error = error if module is None else None
