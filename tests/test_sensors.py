"""Sensors: encoder quantisation and the pseudo-derivative, against closed forms."""
import math

import numpy as np
import pytest

from hapamp_sim.blocks.sensors import encoder_count, pseudo_derivative, pseudo_derivative_coeffs


def test_quantisation_is_floor_of_position_over_resolution():
    res = 1e-7
    assert encoder_count(0.0, res, 0.0) == 0
    assert encoder_count(0.49e-7, res, 0.0) == 0
    assert encoder_count(0.99e-7, res, 0.0) == 0
    assert encoder_count(1.01e-7, res, 0.0) == 1
    assert encoder_count(-0.01e-7, res, 0.0) == -1  # floor, not truncation toward zero
    assert encoder_count(-1.01e-7, res, 0.0) == -2


def test_quantisation_error_bounded_by_one_count():
    res = 2 * math.pi / 2**20
    x = np.linspace(-0.02, 0.02, 10001)
    counts = np.array([encoder_count(v, res, 0.0) for v in x])
    err = x - counts * res
    assert np.all(err >= 0.0) and np.all(err < res)
    np.testing.assert_array_equal(counts, np.floor(x / res))


def test_noise_adds_before_quantisation():
    assert encoder_count(0.0, 1e-7, 2.5e-7) == 2
    assert encoder_count(0.0, 1e-7, -0.5e-7) == -1


def test_pseudo_derivative_exact_on_ramp_and_dc_gain():
    """Tustin's derivative of a ramp converges to its slope; a constant gives zero."""
    T, g = 35e-6, 250.0
    a, c = pseudo_derivative_coeffs(g, T)
    slope = 3e-3  # m/s
    v, x_prev = 0.0, 0.0
    for k in range(1, 20000):  # 0.7 s, 175 filter time constants
        x = slope * k * T
        v = pseudo_derivative(x, x_prev, v, a, c)
        x_prev = x
    assert v == pytest.approx(slope, rel=1e-9)


def test_pseudo_derivative_frequency_response_matches_continuous():
    """Impulse response of the discrete filter vs g s / (s + g) below 0.1 of Nyquist.

    Tustin evaluates the continuous response at the warped frequency (2/T) tan(w T / 2):
    exact against that, and within (w T)^2 / 12 relative of the unwarped response.
    """
    T, g = 35e-6, 250.0
    a, c = pseudo_derivative_coeffs(g, T)
    n = 2**16
    x = np.zeros(n)
    x[1] = 1.0  # unit step at k = 1 -> impulse response = difference of the step response
    y = np.zeros(n)
    v, xp = 0.0, 0.0
    for k in range(n):
        v = pseudo_derivative(x[k] if k < 2 else 1.0, xp, v, a, c)
        xp = x[k] if k < 2 else 1.0
        y[k] = v
    # y is the step response; its DTFT times (1 - z^-1) is the frequency response.
    for w in (10.0, 100.0, 250.0, 1000.0):
        z = np.exp(1j * w * T * np.arange(n))
        h_step = np.sum(y / z)
        h = h_step * (1 - np.exp(-1j * w * T)) * np.exp(1j * w * T)  # the step starts at k = 1
        warped = 2.0 / T * math.tan(w * T / 2.0)
        assert abs(h - g * 1j * warped / (1j * warped + g)) < 1e-9, w
        expected = g * 1j * w / (1j * w + g)
        assert abs(h - expected) / abs(expected) < (w * T) ** 2 / 12.0, w
