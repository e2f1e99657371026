"""Regenerate the OpenSim skeletons shipped under models/ (leglab.outputs.opensim.build_model; needs opensim).

Usage: python scripts/build_osim_models.py [--check]
  --check: exit 1 naming every shipped .osim that differs from a fresh build (tests/test_opensim.py runs it)
"""
import argparse
import sys
import tempfile
from pathlib import Path

from leglab.outputs import opensim as lo

ROOT = Path(__file__).resolve().parent.parent


def shipped(name: str) -> Path:
    return ROOT / "models" / name / f"{name}.osim"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="compare with the shipped files instead of writing them")
    a = ap.parse_args(argv)
    stale = []
    for name in lo.SKELETONS:
        if not a.check:
            print(lo.write_model(name, shipped(name)))
            continue
        with tempfile.TemporaryDirectory() as tmp:
            fresh = lo.write_model(name, Path(tmp) / f"{name}.osim").read_text()
        if not shipped(name).is_file() or shipped(name).read_text() != fresh:
            stale.append(str(shipped(name)))
    for path in stale:
        print(f"{path} differs from a fresh build; run: python scripts/build_osim_models.py", file=sys.stderr)
    return 1 if stale else 0


if __name__ == "__main__":
    sys.exit(main())
