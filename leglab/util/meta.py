"""The installed package's own metadata (no physics)."""
from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version


def package_version() -> str:
    """leglab's installed version, or "0+unknown" in a checkout that was never installed."""
    try:
        return version("leglab")
    except PackageNotFoundError:  # pragma: no cover - running from a checkout that was never installed
        return "0+unknown"
