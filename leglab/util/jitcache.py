"""Where numba caches leglab's compiled kernels: a per-user folder, never site-packages or the source tree.

numba's default for ``cache=True`` is the ``__pycache__`` folder beside the source.  For a non-editable install that
is ``site-packages/leglab/*/__pycache__``: pip does not record those files, leaves them on uninstall, and the
leftover ``leglab`` folder then shadows a later editable install (``No module named 'leglab.physics.params'``).

:func:`install` puts a cache locator in front of numba's own that answers only for files of this package and
points at :func:`cache_dir` (``$LEGLAB_CACHE_DIR``, else ``$XDG_CACHE_HOME/leglab``, else ``~/.cache/leglab``),
one sub-folder per source folder (numba hashes the folder's path, so an editable and an installed copy never
share entries).  A user who sets ``NUMBA_CACHE_DIR`` keeps numba's behaviour.  No environment variable is changed
and no other package's functions are affected.  It must run before the first ``@njit(cache=True)`` of leglab is
decorated: ``leglab/__init__.py`` calls it.
"""
from __future__ import annotations

import os
import sys
import tempfile
import warnings
from pathlib import Path

#: this package's source folder; only functions defined below it are cached by leglab's locator
PACKAGE_DIR = Path(__file__).resolve().parent.parent
#: the same as numba sees it (``module.__file__``, not resolved): numba names cache folders after this path
_SOURCE_DIR = Path(os.path.abspath(__file__)).parent.parent
#: the source folders whose kernels the first jump compiles (see :func:`is_warm`)
KERNEL_FOLDERS = ("physics", "sim")

_installed = False


def cache_dir() -> Path:
    """The folder numba's cache files for leglab go to (created on first use)."""
    explicit = os.environ.get("LEGLAB_CACHE_DIR")
    if explicit:
        return Path(explicit).expanduser() / "numba"
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "leglab" / "numba"


def _fallback_dir() -> Path:
    """Used where the per-user folder cannot be written (a read-only home): a private temporary folder."""
    uid = os.getuid() if hasattr(os, "getuid") else "user"
    return Path(tempfile.gettempdir()) / f"leglab-{uid}" / "numba"


def active_cache_dir() -> Path:
    """The folder leglab's kernels are cached in this process: :func:`cache_dir` where it can be written, else the
    fallback (the locator's order, :func:`install`)."""
    for root in (cache_dir(), _fallback_dir()):
        try:
            root.mkdir(parents=True, exist_ok=True)
        except OSError:
            continue
        if os.access(root, os.W_OK | os.X_OK):
            return root
    return cache_dir()


def _numba_internals():
    from numba.core import caching
    impl = getattr(caching, "CacheImpl", None) or getattr(caching, "_CacheImpl", None)
    mixin = getattr(caching, "_SourceFileBackedLocatorMixin", None)
    base = getattr(caching, "_CacheLocator", None)
    if impl is None or mixin is None or base is None or not isinstance(getattr(impl, "_locator_classes", None), list):
        return None
    return impl, mixin, base


def _make_locator(mixin, base):
    class LeglabCacheLocator(mixin, base):
        """numba cache locator for leglab's own source files: the per-user cache folder."""

        def __init__(self, py_func, py_file, root):
            self._py_file = py_file
            self._lineno = py_func.__code__.co_firstlineno
            self._cache_path = os.path.join(str(root), self.get_suitable_cache_subpath(py_file))

        def get_cache_path(self):
            return self._cache_path

        @classmethod
        def from_function(cls, py_func, py_file):
            from numba.core import config
            if config.CACHE_DIR:  # the user chose a folder for all numba caches: numba's own locator applies
                return None
            try:
                inside = Path(py_file).resolve().is_relative_to(PACKAGE_DIR)
            except (OSError, ValueError):
                return None
            if not inside or not os.path.exists(py_file):
                return None
            for root in (cache_dir(), _fallback_dir()):
                self = cls(py_func, py_file, root)
                try:
                    self.ensure_cache_path()
                except OSError:
                    continue
                return self
            return None  # nowhere writable: numba's next locators decide (its user-wide folder, or no cache)

    return LeglabCacheLocator


def install() -> None:
    """Put leglab's cache locator first in numba's list (once per process; harmless if numba changes internals)."""
    global _installed
    if _installed:
        return
    found = _numba_internals()
    if found is None:  # pragma: no cover - a numba release outside the tested range
        warnings.warn("numba's cache internals are not the ones leglab knows; compiled kernels are cached where numba "
                      "puts them by default", RuntimeWarning, stacklevel=2)
        _installed = True
        return
    impl, mixin, base = found
    impl._locator_classes.insert(0, _make_locator(mixin, base))
    _installed = True


def _cache_folder_of(source_folder: Path) -> Path | None:
    from numba.core import config
    if config.CACHE_DIR:
        return None
    probe = source_folder / "__init__.py"
    found = _numba_internals()
    if found is None:  # pragma: no cover
        return None
    _, _, base = found
    return active_cache_dir() / base.get_suitable_cache_subpath(str(probe))


def is_warm() -> bool:
    """True if this install's kernels have been compiled and cached before (the first run compiles for ~15-30 s).

    Answers for leglab's own locator only; with ``NUMBA_CACHE_DIR`` set it reports True (numba's folder, numba's
    business).
    """
    for name in KERNEL_FOLDERS:
        folder = _cache_folder_of(_SOURCE_DIR / name)
        if folder is None:
            return True
        if not any(folder.glob("*.nbi")):
            return False
    return True


def announce_compilation(stream=None) -> None:
    """Tell the user, once, when this process is about to compile the kernels (a silent 30 s wait otherwise)."""
    if not is_warm():
        print(f"compiling leglab's numba kernels (none cached in {active_cache_dir()} yet; up to about 30 s, cached "
              "there for the next runs) ...", file=stream or sys.stderr, flush=True)
