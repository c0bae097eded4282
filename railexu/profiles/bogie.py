"""The irregularities of the wheels of a bogie: the same rail under wheels at different places.

A wheel component travels with its wheel (every wheel rolls over its own flat at rolled distance
x); a rail component lies on the rail, so a wheel that starts at position p sees rail(p + x). The
wheel part and the rail part of a profile are built apart (the contact filter is linear, so
filtering them apart equals filtering their sum) and recombined per wheel, the rail part shifted by
the wheel's start position.
"""
from __future__ import annotations

import math

import numpy as np

from railexu.profiles.signal import ProfileSignal
from railexu.scenario import Contact, Profile


def build_wheel_profiles(profile: Profile, *, starts: list[float], wheel_radius: float, length: float,
                         step: float, static_force: float, contact: Contact,
                         section: str = "profile",
                         rail_span: tuple[float, float] | None = None) -> list[ProfileSignal]:
    """One :class:`ProfileSignal` per wheel start position (m along the rail).

    Parameters are those of :func:`railexu.profiles.build_profile`, plus ``starts``: the position
    of each wheel along the rail at t = 0 (wheels with the same start share one signal), and
    ``rail_span``: the first and last wheel start of the whole train, m (default: those of
    ``starts``). Calls with the same span lay out the same rail, so that wheels built apart (with
    different static forces, say) meet one rail.
    """
    from railexu.profiles import build_profile, is_wheel_component

    kwargs = dict(wheel_radius=wheel_radius, step=step, static_force=static_force, contact=contact,
                  section=section)
    rail_components = [c for c in profile.components if not is_wheel_component(c)]
    first, last = rail_span if rail_span is not None else (min(starts), max(starts))
    if not rail_components or first == last:
        signal = build_profile(profile, length=length, **kwargs)
        return [signal] * len(starts)
    wheel_components = [c for c in profile.components if is_wheel_component(c)]
    rail_profile = Profile(components=rail_components, contact_filter=profile.contact_filter)
    rail = build_profile(rail_profile, length=length + last - first, **kwargs)
    if len(rail.position) < round((last - first) / rail.step) + math.ceil(length / rail.step - 1e-9) + 2:
        # the last wheel's start rounded up past the rail's end: one step more of rail (only then,
        # so that a random rail realisation that fits stays the same)
        rail = build_profile(rail_profile, length=length + last - first + 2.0 * rail.step, **kwargs)
    wheel = (build_profile(Profile(components=wheel_components, contact_filter=profile.contact_filter),
                           length=length, **kwargs) if wheel_components else None)
    size = math.ceil(length / rail.step - 1e-9) + 2
    signals = []
    for start in starts:
        shift = int(round((start - first) / rail.step))
        eps = rail.radius_reduction[shift:shift + size].copy()
        if wheel is not None:
            eps += wheel.radius_reduction[np.arange(size) % len(wheel.position)]
        harmonics = None
        if wheel is None and rail.harmonics is not None:  # exact sines, shifted by the start
            harmonics = [(a, lam, phase + 2.0 * math.pi * (start - first) / lam)
                         for a, lam, phase in rail.harmonics]
        info = dict(rail.info if wheel is None else wheel.info)
        info.update({"components": (wheel.info["components"] if wheel else []) + rail.info["components"],
                     "kind": [c.kind for c in profile.components] if len(profile.components) > 1
                     else profile.components[0].kind,
                     "rail_start_m": first + shift * rail.step,
                     "rms_m": float(np.sqrt(np.mean(eps**2))), "period_m": None})
        signals.append(ProfileSignal(position=np.arange(size) * rail.step, radius_reduction=eps,
                                     period=None, harmonics=harmonics, info=info))
    return signals


def add_wheel_components(signal: ProfileSignal, extra: ProfileSignal) -> ProfileSignal:
    """``signal`` with the periodic wheel irregularity ``extra`` added (one wheel's own flat, say).

    Both are on the grid of one wheel circumference (the same wheel radius and step give the same
    grid); ``extra`` is periodic and is repeated along ``signal``.
    """
    if extra.period is None:
        raise ValueError("the added components must be wheel components (periodic)")
    if not signal.info.get("components"):  # a perfect wheel on a perfect rail: the extra alone
        return extra
    if len(signal.position) > 1 and abs(signal.step - extra.step) > 1e-12 * extra.step:
        raise ValueError(f"grids differ: {signal.step} m against {extra.step} m")
    eps = signal.radius_reduction + extra.radius_reduction[np.arange(len(signal.position)) % len(extra.position)]
    info = dict(signal.info)
    info.update({"components": list(signal.info.get("components", [])) + list(extra.info.get("components", [])),
                 "kind": _kind(_kinds(signal.info.get("kind")) + _kinds(extra.info.get("kind"))),
                 "rms_m": float(np.sqrt(np.mean(eps**2)))})
    return ProfileSignal(position=signal.position.copy(), radius_reduction=eps, period=signal.period,
                         harmonics=None, info=info)


def _kind(kinds: list):
    return "none" if not kinds else kinds[0] if len(kinds) == 1 else kinds


def _kinds(kind) -> list:
    return [] if kind in (None, "none") else list(kind) if isinstance(kind, list) else [kind]
