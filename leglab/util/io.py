"""Atomic output files: write to a temporary file beside the target, then rename over it."""
from __future__ import annotations

import contextlib
import errno
import json
import os
from pathlib import Path


def check_writable(path) -> Path:
    """Resolve ``path`` and fail early, with the reason, if its directory cannot be written.

    A symbolic link is followed: the file written is the link's target (the link stays a link); a link whose target's
    folder does not exist (dangling) is refused."""
    path = Path(path).expanduser()
    if path.is_symlink():
        target = Path(os.path.realpath(path))
        if not target.parent.is_dir():
            raise ValueError(f"output path {str(path)!r} is a symbolic link to {str(target)!r}, whose directory "
                             f"{str(target.parent)!r} does not exist (a dangling link)")
        path = target
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        raise ValueError(f"output path {str(path)!r}: directory {str(parent)!r} does not exist")
    if not os.access(parent, os.W_OK):
        raise ValueError(f"output path {str(path)!r}: directory {str(parent)!r} is not writable")
    if path.is_dir():
        raise ValueError(f"output path {str(path)!r} is a directory; expected a file name")
    return path


#: write errors that mean the disk or a quota is full, or the file is over a size limit
_FULL = {errno.ENOSPC, errno.EFBIG, errno.EDQUOT}

#: bytes a temporary name adds to the target's: ".", ".<pid>.", mkstemp's 8 characters and the suffix's dot
_TEMP_EXTRA = 40


def _temp_stem(path: Path) -> str:
    """The target's name as it starts its temporary's (shortened with a hash where the temporary would be too long
    for the file system: a legal 254-byte name failed after the run)."""
    name = path.name
    if len(name.encode()) + _TEMP_EXTRA <= 255:
        return name
    import hashlib
    digest = hashlib.sha1(name.encode()).hexdigest()[:12]
    return name.encode()[:120].decode(errors="ignore") + "~" + digest


def _remove_stale_temporaries(path: Path, suffix: str) -> None:
    """Remove temporary files of earlier writes to ``path`` whose process no longer runs (killed by SIGKILL)."""
    stem = _temp_stem(path)
    for tmp in path.parent.glob(f".{glob_escape(stem)}.*{suffix}"):
        parts = tmp.name[len(stem) + 2:].split(".", 1)
        if not parts[0].isdigit():
            continue
        pid = int(parts[0])
        try:
            os.kill(pid, 0)
            alive = True
        except ProcessLookupError:
            alive = False
        except PermissionError:  # another user's live process
            alive = True
        if not alive:
            with contextlib.suppress(FileNotFoundError):
                tmp.unlink()


def _unique(parent, prefix: str, suffix: str, make) -> str:
    """``make(name)`` for the first free ``parent/prefix<random>suffix``; the name stays relative as ``parent`` is
    (tempfile's names are absolute, which exceeds PATH_MAX in a deep working directory)."""
    import secrets
    for _ in range(100):
        name = str(Path(parent) / f"{prefix}{secrets.token_hex(4)}{suffix}")
        try:
            make(name)
        except FileExistsError:
            continue
        return name
    raise FileExistsError(f"no free temporary name in {str(parent)!r}")


def _new_temporary(folder: Path, prefix: str, suffix: str) -> str:
    """Create an empty private file ``folder/prefix<random>suffix`` (:func:`_unique`)."""
    return _unique(folder, prefix, suffix, lambda n: os.close(os.open(n, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o600)))


def new_folder(parent: Path, prefix: str) -> Path:
    """Create an empty private folder ``parent/prefix<random>`` (:func:`_unique`)."""
    return Path(_unique(parent, prefix, "", lambda n: os.mkdir(n, 0o700)))


def glob_escape(name: str) -> str:
    import glob
    return glob.escape(name)


@contextlib.contextmanager
def atomic_path(path, suffix=None):
    """Yield a temporary path in the target directory; on success rename it to ``path``.

    On any exception (also KeyboardInterrupt and leglab's SIGTERM exit) the temporary file is removed and the
    target is left untouched.  A temporary file that a killed process (SIGKILL) could not remove is removed by
    the next write to the same target (temporary names carry the writer's process id).
    """
    path = check_writable(path)
    suffix = suffix or path.suffix
    _remove_stale_temporaries(path, suffix)
    tmp = _new_temporary(path.parent, f".{_temp_stem(path)}.{os.getpid()}.", suffix)
    try:
        yield Path(tmp)
        from leglab.util import interrupts
        interrupts.checkpoint()   # a Ctrl-C / SIGTERM that was swallowed on the way leaves the target untouched
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes the file private; give it the usual permissions
        os.replace(tmp, path)
    except BaseException as exc:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        if isinstance(exc, OSError) and exc.errno in _FULL:   # name the file the user asked for, not the temporary
            raise OSError(exc.errno, f"{os.strerror(exc.errno).lower()} while writing {str(path)!r}") from None
        raise


@contextlib.contextmanager
def output_set(paths):
    """Write several files as one set: yields {path: staged name} (a hidden file beside each target); when the block
    ends without an error every staged file is moved onto its target, with SIGINT and SIGTERM held back while the
    renames run, so an interruption or a full disk leaves either the whole new set or the whole earlier one (and no
    staged file).  Targets are checked as :func:`check_writable` does (links followed)."""
    import signal
    paths = list(paths)
    finals = [check_writable(p) for p in paths]
    staged = {}
    try:
        for p, final in zip(paths, finals):
            staged[p] = _new_temporary(final.parent, f".{_temp_stem(final)}.{os.getpid()}.", final.suffix)
        yield staged
        from leglab.util import interrupts
        interrupts.checkpoint()
        umask = os.umask(0)
        os.umask(umask)
        block = {signal.SIGINT, signal.SIGTERM}
        old = signal.pthread_sigmask(signal.SIG_BLOCK, block) if hasattr(signal, "pthread_sigmask") else None
        try:
            for p, final in zip(paths, finals):
                os.chmod(staged[p], 0o666 & ~umask)
                os.replace(staged[p], final)
        finally:
            if old is not None:
                signal.pthread_sigmask(signal.SIG_SETMASK, old)
    except BaseException as exc:
        for name in staged.values():
            with contextlib.suppress(FileNotFoundError):
                os.unlink(name)
        if isinstance(exc, OSError) and exc.errno in _FULL:   # name the file the user asked for, not its staged twin
            text = str(exc.strerror or exc)
            for p, name in staged.items():   # the writer names it as check_writable resolves it, or by its own name
                for written in (str(Path(name).parent.resolve() / Path(name).name), str(name)):
                    text = text.replace(written, str(p))
            raise OSError(exc.errno, text) from None
        raise


def read_text(path, what: str = "file") -> str:
    """Text of a UTF-8 file, or ValueError naming the file and what is wrong with it."""
    path = Path(path)
    try:
        return path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ValueError(f"{what} {str(path)!r} does not exist") from None
    except IsADirectoryError:
        raise ValueError(f"{what} {str(path)!r} is a directory; expected a file") from None
    except UnicodeDecodeError as exc:
        raise ValueError(f"{what} {str(path)!r} is not UTF-8 text (byte {exc.start}: {exc.reason})") from None
    except OSError as exc:
        raise ValueError(f"{what} {str(path)!r} cannot be read: {exc.strerror}") from None


def write_json(path, obj) -> Path:
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(obj, indent=2, sort_keys=True) + "\n")
    return Path(path)


def write_text(path, text: str) -> Path:
    """Write UTF-8 text atomically (:func:`atomic_path`)."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)
