"""Sensors: quantised encoders and the pseudo-derivative velocity.

The controller sees only encoder counts. Sensor imperfections are declared
here, apart from the physics:

- quantisation: count = floor((x + n) / resolution), the transition-counting
  behaviour of an incremental encoder (x in m or rad, n seeded white noise of
  the scenario's rms, 0 by default);
- velocity: the pseudo-derivative g_pd s / (s + g_pd) of the quantised
  position, discretised with the bilinear (Tustin) transform at the control
  period T:  v_k = a v_{k-1} + c (x_k - x_{k-1}),
  a = (2 - g T) / (2 + g T),  c = 2 g / (2 + g T).
  It never reads MuJoCo's qvel.
"""
from __future__ import annotations

import math
from ..jit import jitable


@jitable
def encoder_count(x, resolution, noise):
    """Encoder count (float holding an integer) of true position x plus noise."""
    return math.floor((x + noise) / resolution)


def pseudo_derivative_coeffs(cutoff, period):
    """(a, c) of the Tustin pseudo-derivative; cutoff in rad/s, period in s."""
    gt = cutoff * period
    return (2.0 - gt) / (2.0 + gt), 2.0 * cutoff / (2.0 + gt)


@jitable
def pseudo_derivative(x, x_prev, v_prev, a, c):
    """One step of the pseudo-derivative: velocity estimate (units of x per s)."""
    return a * v_prev + c * (x - x_prev)


def encoder_linear_form():
    """Linear form of encoder_count times its resolution: position (m or rad) -> what the axis reads.

    floor((x + n) / res) res = x - e with the quantisation error e in [0, res): as a gain the resolution
    cancels (gain 1); e's mean res/2 is a constant that only shifts the operating point and drops out, its
    fluctuation is the quantisation noise the linear model leaves out.
    """
    from .linear_form import static
    return static(("x",), ("x_enc",), {("x_enc", "x"): 1.0})


def pseudo_derivative_linear_form(a, c):
    """Linear form of pseudo_derivative (exact: the step is linear). States x_prev, v_prev; input x; output v.
    v_k = a v_{k-1} + c (x_k - x_{k-1}); next (x_prev, v_prev) = (x_k, v_k)."""
    from .linear_form import form
    return form(("x_prev", "v_prev"), ("x",), ("v",),
                A={("v_prev", "v_prev"): a, ("v_prev", "x_prev"): -c},
                B={("x_prev", "x"): 1.0, ("v_prev", "x"): c},
                C={("v", "v_prev"): a, ("v", "x_prev"): -c},
                D={("v", "x"): c})
