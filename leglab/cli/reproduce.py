"""``leglab reproduce``: every thesis table and figure beside leglab's, with a scorecard."""
from __future__ import annotations

import json

from leglab.cli.common import UsageError, say


def add_parser(sub) -> None:
    """Add the subcommand to the ``leglab`` parser's subparsers ``sub``."""
    from leglab.studies.reproduce import SECTIONS
    rp = sub.add_parser("reproduce", help="every thesis table and figure beside leglab's, with a scorecard")
    rp.add_argument("--out", default="report",
                    help="report folder (default report/; a previous leglab report there is replaced when complete)")
    rp.add_argument("--quick", action="store_true", help="coarse grids (about a minute)")
    rp.add_argument("--only", nargs="+", metavar="SECTION",
                    help=f"run only these sections: {' '.join(SECTIONS)} (default all)")
    rp.add_argument("--json", action="store_true", help="print the verdict counts as JSON")
    rp.add_argument("--force", action="store_true",
                    help="replace --out even if it holds files leglab did not write")
    rp.set_defaults(func=run)


def run(args) -> int:
    from leglab.studies import reproduce
    try:
        sections = reproduce.check_sections(args.only)
        out = reproduce.check_folder(args.out, args.force)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    say(f"reproducing {', '.join(sections)}{' (quick grids)' if args.quick else ''} into {out}/ ...")
    card = reproduce.run(out, sections, quick=args.quick, progress=True, force=args.force)
    if args.json:
        print(json.dumps(card["counts"], sort_keys=True))
    else:
        c = card["counts"]
        print(f"report {out / 'index.md'} (and index.html, scorecard.json): {c['reproduced']} reproduced, "
              f"{c['close']} close, {c['not reproduced']} not reproduced, {c['not comparable']} not comparable")
    return 0
