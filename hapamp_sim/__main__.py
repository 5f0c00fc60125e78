"""`python -m hapamp_sim ...` is the `hapamp` command."""
import sys

from .cli import main

sys.exit(main())
