"""``python -m pdlsym``: the same as the ``pdlsym`` command."""

from pdlsym.cli import main

raise SystemExit(main())
