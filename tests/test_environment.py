"""The installed environment: the lock matches pyproject.toml, its pins lie in the declared ranges, and numba's
cache never lands in site-packages or the source tree (it would shadow a later editable install)."""
import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import pytest
from packaging.requirements import Requirement
from packaging.version import Version

ROOT = Path(__file__).resolve().parent.parent
spec = importlib.util.spec_from_file_location("lockscript", ROOT / "scripts" / "lock.py")
lockscript = importlib.util.module_from_spec(spec)
spec.loader.exec_module(lockscript)


def _pins() -> dict:
    """name -> version of every unconditional pin in requirements.lock (marker lines kept if they hold here)."""
    from packaging.markers import Marker
    pins = {}
    for line in lockscript.LOCK.read_text().splitlines():
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        req, _, marker = line.partition(";")
        if marker.strip() and not Marker(marker.strip()).evaluate():
            continue
        name, _, version = req.strip().partition("==")
        pins[name.lower()] = Version(version)
    return pins


def test_the_lock_matches_pyproject():
    assert lockscript.recorded_hash() == lockscript.input_hash(), (
        f"requirements.lock does not match pyproject.toml; refresh it with: {lockscript.REFRESH}")


def test_a_changed_pyproject_is_detected(tmp_path):
    text = (ROOT / "pyproject.toml").read_text().replace('"mujoco>=4.0.1,<4.2"', '"mujoco>=4.0.1"')
    assert text != (ROOT / "pyproject.toml").read_text()
    (tmp_path / "pyproject.toml").write_text(text)
    assert lockscript.input_hash(tmp_path / "pyproject.toml") != lockscript.recorded_hash()


def test_every_pin_lies_in_the_declared_ranges():
    import tomllib
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    pins = _pins()
    reqs = [Requirement(r) for r in project["dependencies"]]
    reqs += [Requirement(r) for extra in project["optional-dependencies"].values() for r in extra]
    for req in reqs:
        name = req.name.lower().replace("_", "-")
        assert name in pins, f"{name} is not in requirements.lock"
        assert pins[name] in req.specifier, f"{name}=={pins[name]} is outside pyproject's {req}"


def test_numba_caches_outside_the_package():
    """Compiled kernels go to the per-user cache folder; none lies beside leglab's sources."""
    import leglab
    from leglab.physics import muscle
    from leglab.util import jitcache
    muscle.force_length(1.0, 0.56)  # a cached kernel, compiled or loaded
    pkg = Path(leglab.__file__).resolve().parent
    assert not list(pkg.rglob("*.nbi")) and not list(pkg.rglob("*.nbc"))
    assert jitcache.is_warm()
    assert any(jitcache.cache_dir().rglob("*.nbi"))


@pytest.mark.slow
def test_cache_folder_follows_leglab_cache_dir(tmp_path):
    """LEGLAB_CACHE_DIR moves the cache; a fresh folder is cold (the CLI then says it compiles) and warm after."""
    code = ("from leglab.util import jitcache; import sys; cold = jitcache.is_warm(); "
            "from leglab.jumpers import longjump; longjump.simulate(); print(cold, jitcache.is_warm())")
    env = {**os.environ, "LEGLAB_CACHE_DIR": str(tmp_path)}
    env.pop("NUMBA_CACHE_DIR", None)
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=300)
    assert res.returncode == 0, res.stderr[-2000:]
    assert res.stdout.split() == ["False", "True"]
    assert any((tmp_path / "numba").rglob("*.nbi"))


def test_version_is_one_number_everywhere(capsys):
    """`leglab --version`, the package metadata, CITATION.cff and the CHANGELOG name the same version."""
    import re

    from leglab import cli
    from leglab.util.meta import package_version
    root = Path(__file__).resolve().parents[1]
    version = re.search(r'^version = "([^"]+)"', (root / "pyproject.toml").read_text(), re.M).group(1)
    assert package_version() == version
    with pytest.raises(SystemExit) as exc:
        cli.main(["--version"])
    assert exc.value.code == 0 and capsys.readouterr().out.strip() == f"leglab {version}"
    assert re.search(rf"^version: {re.escape(version)}$", (root / "CITATION.cff").read_text(), re.M)
    assert f"## {version} (" in (root / "CHANGELOG.md").read_text()
    assert "[project.urls]" not in (root / "pyproject.toml").read_text()   # no invented project URLs


def test_a_read_only_home_reports_the_fallback_cache_it_uses(tmp_path, monkeypatch, capsys):
    """Issue 35, class 6: with a home that cannot be written the kernels come from the fallback cache; the compile
    note must look there (it said "first run" on every run) and name it."""
    from leglab.util import jitcache
    monkeypatch.setenv("HOME", "/dev/null")   # ~/.cache cannot be created, even by root
    monkeypatch.delenv("XDG_CACHE_HOME", raising=False)
    monkeypatch.delenv("LEGLAB_CACHE_DIR", raising=False)
    monkeypatch.setattr(jitcache.tempfile, "gettempdir", lambda: str(tmp_path))
    assert jitcache.active_cache_dir() == jitcache._fallback_dir() == tmp_path / f"leglab-{os.getuid()}" / "numba"
    folders = [jitcache._cache_folder_of(jitcache._SOURCE_DIR / name) for name in jitcache.KERNEL_FOLDERS]
    if None in folders:
        pytest.skip("NUMBA_CACHE_DIR is set: numba's own folder applies")
    for f in folders:
        f.mkdir(parents=True, exist_ok=True)
        (f / "kernel.nbi").touch()
    assert jitcache.is_warm()
    jitcache.announce_compilation()
    assert capsys.readouterr().err == ""
    (folders[0] / "kernel.nbi").unlink()
    jitcache.announce_compilation()
    err = capsys.readouterr().err
    assert "compiling" in err and str(jitcache._fallback_dir()) in err and "first run" not in err
