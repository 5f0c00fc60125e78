"""`python -m hapamp_sim.batch`: the same as `hapamp batch`."""
import sys

from hapamp_sim.batch import main  # the package itself, not __main__, so workers unpickle its names

sys.exit(main())
