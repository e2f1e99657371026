import sys

from leglab.cli import main

sys.exit(main())
