"""``python -m rrl`` is the ``rrl`` command."""

from .cli import main

raise SystemExit(main())
