"""The rail velocity at the receiver from a run's contact forces, its spectrum and key numbers.

The contact forces come from the Exudyn sensors (``Result.wheels[i].contact_force``), the wheel
positions from the run; :func:`railexu.post.convolution.receiver_velocity` convolves them with
the continuous track's moving cross impulse response.
"""
from __future__ import annotations

import math

import numpy as np

from railexu.bands import band_levels
from railexu.defaults import defaults
from railexu.post.convolution import ReceiverVelocity, receiver_velocity
from railexu.scenario import ContinuousTrack
from railexu.track.kernel import CrossImpulseResponse, cross_impulse_response


def track_kernel(track: ContinuousTrack) -> CrossImpulseResponse:
    """The cross impulse response of the continuous track with railexu's default frequency range,
    resolution and length (``defaults["post.kernel_*"]``)."""
    return cross_impulse_response(track, max_frequency=defaults["post.kernel_max_frequency"],
                                  frequency_step=defaults["post.kernel_frequency_step"],
                                  length=defaults["post.kernel_length"])


def receiver_response(result, receiver_position: float, kernel: CrossImpulseResponse,
                      output_step: float = defaults["post.receiver_output_step"],
                      jobs: int | None = None) -> ReceiverVelocity:
    """Rail velocity at ``receiver_position`` (m) during the run ``result`` (a Result).

    Each wheel's share is its own convolution: with many wheel-samples (at least
    :data:`railexu.processes.PARALLEL_MIN_WHEEL_SAMPLES`) the wheels are split in ``jobs`` consecutive groups
    convolved in parallel processes (``jobs``: default ``RAILEXU_JOBS`` or the processors, see
    :func:`railexu.processes.worker_count`), and the velocity is the sum of the shares as in one
    process (the same numbers to rounding: a group's hysteretic part is extended to its own
    slowest wheel).
    """
    from railexu.processes import PARALLEL_MIN_WHEEL_SAMPLES, map_forked, worker_count

    forces = np.array([w.contact_force for w in result.wheels])
    positions = np.array([w.position for w in result.wheels])
    jobs = worker_count(jobs, forces.size >= PARALLEL_MIN_WHEEL_SAMPLES, forces.shape[0])
    if jobs == 1:
        return receiver_velocity(result.time, forces, positions, receiver_position, kernel, output_step)
    groups = np.array_split(np.arange(forces.shape[0]), jobs)
    parts = map_forked(lambda rows: receiver_velocity(result.time, forces[rows], positions[rows], receiver_position,
                                                      kernel, output_step), groups, jobs)
    shares = np.concatenate([part.shares for part in parts])
    return ReceiverVelocity(time=parts[0].time, velocity=shares.sum(axis=0), shares=shares,
                            receiver_position=parts[0].receiver_position, info=parts[0].info)


def spectrum_range(duration: float, kernel: CrossImpulseResponse) -> tuple[float, float]:
    """Band centres (Hz) the record resolves: a band of width 0.23 f must hold two periodogram
    lines (f >= 8.7/duration), and stay under 0.8 of the kernel's maximum frequency."""
    return 8.7 / duration, 0.8 * kernel.info["max_frequency_Hz"]


def receiver_spectrum(velocity: ReceiverVelocity, kernel: CrossImpulseResponse) -> tuple[np.ndarray, np.ndarray]:
    """One-third-octave band velocity levels (IEC 61260-1 base-10 centres, Hz) in dB re 1e-9 m/s
    (ISO 1683)."""
    step = velocity.time[1] - velocity.time[0]
    low, high = spectrum_range(velocity.time[-1] - velocity.time[0], kernel)
    return band_levels(velocity.velocity, step, low, high, defaults["post.velocity_reference"])


def receiver_metrics(velocity: ReceiverVelocity) -> dict[str, float]:
    """RMS and peak receiver velocity (m/s) and the overall level (dB re 1e-9 m/s)."""
    rms = float(np.sqrt(np.mean(velocity.velocity**2)))
    return {"receiver_position_m": velocity.receiver_position,
            "rms_receiver_velocity_m_s": rms,
            "max_abs_receiver_velocity_m_s": float(np.max(np.abs(velocity.velocity))),
            "receiver_velocity_level_dB": 20.0 * math.log10(rms / defaults["post.velocity_reference"])
            if rms > 0 else float("-inf")}
