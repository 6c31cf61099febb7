"""``python -m pdlsym.cli``: the same as ``python -m pdlsym``."""

from pdlsym.cli import main

raise SystemExit(main())
