"""The receiver convolution taken per wheel over the samples within the kernel's length, in blocks,
against the direct sum over every lag and every sample (the loop railexu had before, written out
here as the independent reference)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from railexu.post import convolution
from railexu.post.convolution import receiver_velocity
from railexu.scenario import load_scenario
from railexu.track.kernel import cross_impulse_response, interpolation_stencil

MODELS = Path(__file__).resolve().parents[1] / "models"


def direct_band_sum(band, forces, xi, n_out):
    """share(t) = sum over every lag c and stencil point k of a_k(t - lag_c) h[r_k(t - lag_c), c],
    the forces held and the wheels moving on at their end speeds beyond the record: one vectorised
    gather over all wheels and samples per lag."""
    dt = band.time_step
    j0 = int(round(band.start_time / dt))
    n_lag = band.values.shape[1]
    before, after = max(j0 + n_lag - 1, 0), max(-j0, 0)
    f = np.pad(forces, ((0, 0), (before, after)), mode="edge")
    head = xi[:, :1] + (xi[:, 1:2] - xi[:, :1]) * np.arange(-before, 0)
    tail = xi[:, -1:] + (xi[:, -1:] - xi[:, -2:-1]) * np.arange(1, after + 1)
    x = np.concatenate([head, xi, tail], axis=1)
    rows, weights = interpolation_stencil(band.distances, x, band.interpolation)
    amplitudes = weights * (f * dt)[..., None]
    out = np.zeros((forces.shape[0], n_out))
    for c in range(n_lag):
        s = before - (j0 + c)
        out += np.sum(amplitudes[:, s:s + n_out] * band.values[rows[:, s:s + n_out], c], axis=-1)
    return out


@pytest.fixture(scope="module")
def kernel():
    track = load_scenario(MODELS / "track_continuous.toml").continuous_track
    return cross_impulse_response(track, length=8.0)


def wheels(duration: float, step: float):
    """Five wheels at 100 km/h and at rest: one passing the receiver, one running away from it,
    one entering the kernel's range late, one never within it, one standing 2 m away (within the
    range throughout: more samples than a block)."""
    t = np.arange(int(round(duration / step)) + 1) * step
    v = 100 / 3.6
    starts = np.array([-4.0, 1.0, -8.0 - 0.5 * v * duration, 40.0, 2.0])
    speeds = np.array([v, v, v, v, 0.0])
    positions = starts[:, None] + speeds[:, None] * t
    rng = np.random.default_rng(3)
    forces = 6e4 + 8e3 * rng.standard_normal(positions.shape)
    return t, forces, positions


def test_the_blocked_convolution_equals_the_direct_sum_within_1e_9_of_the_peak(kernel, monkeypatch):
    # the same products added in another order: rounding only (measured ~3e-14); 1e-9 is the brief's
    t, forces, positions = wheels(1.2, 1e-5)
    monkeypatch.setattr(convolution, "_BLOCK_ROWS", 3000)  # several blocks for the wheel at rest
    fast = receiver_velocity(t, forces, positions, 0.0, kernel, 5e-5)
    monkeypatch.setattr(convolution, "_convolve_band", direct_band_sum)
    direct = receiver_velocity(t, forces, positions, 0.0, kernel, 5e-5)
    peak = np.max(np.abs(direct.shares))
    assert np.max(np.abs(fast.shares - direct.shares)) <= 1e-9 * peak
    assert np.max(np.abs(direct.shares[3])) == 0.0 and np.max(np.abs(fast.shares[3])) == 0.0  # never in range
    assert np.max(np.abs(fast.shares[2])) > 0.01 * peak  # the late one does arrive


@pytest.mark.parametrize("band_name", ["fine", "low"])
def test_each_band_equals_the_direct_sum(kernel, band_name):
    band = kernel if band_name == "fine" else kernel.low_band
    n = int(round(1.0 / band.time_step)) + 1
    t = np.arange(n) * band.time_step
    xi = np.stack([3.0 - 27.8 * t, -9.0 + 27.8 * t, np.full(n, 1.5)])
    forces = 5e4 + 1e4 * np.sin(2 * np.pi * 37.0 * t) * np.array([[1.0], [0.5], [-0.3]])
    direct = direct_band_sum(band, forces, xi, n)
    blocked = convolution._convolve_band(band, forces, xi, n)
    assert np.max(np.abs(blocked - direct)) <= 1e-9 * np.max(np.abs(direct))
