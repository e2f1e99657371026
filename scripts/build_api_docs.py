"""Build leglab's API reference (HTML, from the docstrings) with pdoc.

Usage: python scripts/build_api_docs.py [--out docs/api]        (needs: pip install -e ".[docs]")
Fails (exit 1) when a module cannot be imported or pdoc warns, so the reference cannot rot: tests/test_api_docs.py
runs it.
"""
import argparse
import os
import subprocess
import sys


def build(out: str) -> subprocess.CompletedProcess:
    # pdoc imports every module; leglab.tasks.gym pulls in glfw, which probes its library in a subprocess that pdoc
    # blocks unless allowed.  Rendering needs no GL: the models are only imported, not drawn.
    env = {**os.environ, "PDOC_ALLOW_EXEC": "1", "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
    return subprocess.run([sys.executable, "-m", "pdoc", "leglab", "!leglab.__main__", "--docformat", "google",
                           "-o", out], env=env, capture_output=True, text=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default="docs/api")
    args = ap.parse_args()
    res = build(args.out)
    sys.stderr.write(res.stderr)
    if res.returncode != 0 or "Warn" in res.stderr:
        sys.exit(1)
    print(f"API reference written to {args.out}/index.html")


if __name__ == "__main__":
    main()
