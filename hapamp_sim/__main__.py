"""`python -m hapamp_sim ...` is the `hapamp` command."""
from .cli import entry

entry()
