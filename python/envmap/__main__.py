"""``python -m envmap``: the same as the ``envmap`` command."""

from envmap.cli import main

raise SystemExit(main())
