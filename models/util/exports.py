"""Curated package exports imported on first use (PEP 562), so that importing a package of
limstab costs nothing until a name is used (``limstab --help`` stays fast)."""

from __future__ import annotations

from importlib import import_module


def lazy_exports(package: str, exports: dict, namespace: dict):
    """``(__getattr__, __dir__)`` for ``package``: ``exports`` maps a public name to the
    submodule (relative to ``package``) that defines it; a name is imported on first access
    and kept in ``namespace`` (the package's globals)."""

    def __getattr__(name):
        if name not in exports:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(import_module(f".{exports[name]}", package), name)
        namespace[name] = value
        return value

    def __dir__():
        return sorted(set(namespace) | set(exports))

    return __getattr__, __dir__
