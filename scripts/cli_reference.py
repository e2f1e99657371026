"""Write the command reference into README.md (between the cli-reference markers) from leglab's parser.

Usage: python scripts/cli_reference.py [--check]
"""
import argparse
import sys
from pathlib import Path

from leglab.cli import reference

README = Path(__file__).resolve().parents[1] / "README.md"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--check", action="store_true", help="exit 1 if README.md does not hold the current reference")
    args = ap.parse_args()
    text = README.read_text()
    start, end = text.index(reference.START), text.index(reference.END) + len(reference.END)
    new = text[:start] + reference.markdown() + text[end:]
    if args.check:
        sys.exit(0 if new == text else "README.md's command reference is stale: python scripts/cli_reference.py")
    README.write_text(new)


if __name__ == "__main__":
    main()
