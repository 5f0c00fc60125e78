"""The linearised closed loop (spec section 9): build, build_batch, analyse, LinearLoop.

Heavy (numpy; python-control for `LinearLoop.to_control`): imported only by the commands that need it.
The model is composed from the blocks' own linear forms (hapamp_sim/blocks/*: linear_form, linear_steps)
in the kernel's order (loop.py); docs/linear-model.md lists its states, inputs, outputs and approximations.
"""
from .analysis import analyse
from .loop import INPUTS, OUTPUTS, LinearLoop, build, build_batch

__all__ = ["analyse", "build", "build_batch", "LinearLoop", "INPUTS", "OUTPUTS"]
