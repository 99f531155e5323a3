"""``python -m rrl.cli`` is the ``rrl`` command."""

from . import main

raise SystemExit(main())
