"""Post-processing of run results: the rail velocity at a fixed receiver (variable-kernel convolution).

The convolution (and with it scipy.signal) is imported on first use of its names, not with the
package: storing a run's histories (:mod:`railexu.post.decimate`) or rounding its numbers does not
pay for it.
"""
from __future__ import annotations

__all__ = ["ReceiverVelocity", "receiver_velocity"]


def __getattr__(name: str):
    if name in __all__:
        from railexu.post import convolution

        return getattr(convolution, name)
    raise AttributeError(f"module 'railexu.post' has no attribute {name!r}")
