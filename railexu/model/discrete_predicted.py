"""Moving contacts on the discrete rail as loads set once per step from a predicted state (fast).

The implicit contact hub (:class:`railexu.model.discrete_contact.ContactHub`) is one
``ObjectGenericODE2`` over the wheels and every rail DOF the wheels roll over, with a Python force
function: Exudyn hands that function the object's whole coordinate vector (and its velocities) as
Python lists and converts the returned vector back, at every residual evaluation, which costs
about 0.35 ms per call for 1000 coordinates whatever the function does (measured,
``validation/bench_discrete.py``): most of a step.

:class:`PredictedContactHub` applies the same contact forces as ``LoadCoordinate`` items instead:
per wheel one load on the wheel's coordinate (+F) and four on the DOFs of the beam element under
it (-F N_k(x_i(t)), the element's deflection shape functions: Hermite cubics, or the Timoshenko
element's): symbolic load user functions, evaluated in C++, of the time and of two ``exudyn.symbolic`` variables per wheel, the approach u that the
pre-step function sets every step (F = law(u, t), the symbolic contact law itself) and the element
index it sets when the wheel enters the next element (whose markers the four rail loads then move
to). Once per step,
before Exudyn solves step n -> n+1 (the pre-step function is handed t_{n+1}), the force is the
contact law of the approach at t_{n+1} predicted from the state at t_n by its Taylor series,
``q* = q + dt q_t + dt^2/2 q_tt``, ``u* = N(x_i(t_{n+1})) . q*_rail - y*_wheel``.

So the contact is explicit in time (staggered): the contact stiffness (about 1e9 N/m) is not in
the Newton matrix, and the force lags the exact implicit one by the predictor's error,
``O(dt^3)`` in u. The stiffness is a small part of the local rail stiffness (12 EI/h^3 = 8e10 N/m
for h = 0.1 m), and the contact resonance (about 1 kHz) has omega dt = 0.06 at 1e-5 s: the
coupling is stable there and the histories equal the implicit hub's to a fraction of a per cent
(``tests/test_discrete_track.py`` runs the model checks with both). Larger steps (1e-4 s) are
less accurate; use the implicit hub for them.

The recorded contact force and approach are the ones applied (predicted); the rail and sleeper
motion under the wheel are read from the converged state, as with the implicit hub.
"""
from __future__ import annotations

from typing import Any

import exudyn as exu
from exudyn.advancedUtilities import CreateSymbolicUserFunction
from exudyn.itemInterface import LoadCoordinate, MarkerNodeCoordinate

from railexu.model.discrete_contact import ContactHub, wheel_element
from railexu.model.discrete_rail import RailLayout, RailMesh
from railexu.model.rail_elements import deflection_shapes

esym = exu.symbolic


def _wheel_load(law, approach):
    """The wheel's load user function (Exudyn's three arguments): the contact force law of the
    approach variable and the time, N."""
    def user(mbs, t, load):
        return law(approach, t)
    return user


def _rail_load(law, approach, element, k: int, wheel: dict, h: float, phi: float = 0.0):
    """Load user function of DOF k (w0, theta0, w1, theta1) of the element under the wheel:
    ``-F(u, t) N_k(xi)``, xi = (x0 + V t) / h - element, evaluated in C++ at the load's time; N_k
    the element's deflection shapes (Hermite cubics for an Euler rail, ``phi = 0``; the Timoshenko
    element's of :func:`railexu.model.rail_elements.deflection_shapes` for its shear parameter)."""
    x0, speed = float(wheel["position"]), float(wheel["speed"])

    def user(mbs, t, load):
        xi = (esym.Real(x0) + esym.Real(speed) * t) * esym.Real(1.0 / h) - element
        x2 = xi * xi
        x3 = x2 * xi
        if phi == 0.0:
            shape = [esym.Real(1.0) - esym.Real(3.0) * x2 + esym.Real(2.0) * x3,
                     esym.Real(h) * (xi - esym.Real(2.0) * x2 + x3),
                     esym.Real(3.0) * x2 - esym.Real(2.0) * x3,
                     esym.Real(h) * (x3 - x2)][k]
        else:
            p, half, scale = esym.Real(phi), esym.Real(0.5 * phi), esym.Real(1.0 / (1.0 + phi))
            two, three = esym.Real(2.0), esym.Real(3.0)
            shape = [(two * x3 - three * x2 - p * xi + esym.Real(1.0 + phi)) * scale,
                     esym.Real(h) * (x3 - esym.Real(2.0 + 0.5 * phi) * x2 + esym.Real(1.0 + 0.5 * phi) * xi) * scale,
                     (p * xi + three * x2 - two * x3) * scale,
                     esym.Real(h) * (x3 - esym.Real(1.0 - 0.5 * phi) * x2 - half * xi) * scale][k]
        return -law(approach, t) * shape
    return user


class PredictedContactHub(ContactHub):
    """The moving contacts of all wheels on one rail as loads updated once per step (see the module
    docstring); a drop-in for :class:`~railexu.model.discrete_contact.ContactHub`."""

    def __init__(self, mesh: RailMesh, layout: RailLayout):
        super().__init__(mesh, layout)
        self.markers: dict[int, int] = {}          # beam DOF (2 node + c) -> MarkerNodeCoordinate
        self.loads: list[dict[str, Any]] = []      # per wheel: load items, variables, element, state
        self._fast = []
        self._installed = False
        self._last_time = 0.0
        self._global = None

    def _marker(self, mbs, dof: int) -> int:
        if dof not in self.markers:
            block, c = self.layout.locate(dof // 2)
            self.markers[dof] = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=block, coordinate=c + dof % 2))
        return self.markers[dof]

    def register(self, mbs, wheel: dict) -> int:
        """Add wheel ``wheel``'s five loads, the markers along its path and (once) the pre-step function;
        returns the wheel's own load (its "connector")."""
        h = self.mesh.element_length
        first = max(int(wheel["x_min"] // h) - 1, 0)
        last = min(int(wheel["x_max"] // h) + 1, self.mesh.elements - 1)
        for e in range(first, last + 1):
            for dof in range(2 * e, 2 * e + 4):
                self._marker(mbs, dof)
        e, _ = self.mesh.element_at(wheel["position"])
        approach = float(wheel["static_approach"])              # the approach at t = 0 (static)
        recording = esym.GetRecording()
        esym.SetRecording(True)
        index = len(self.loads)
        name = f"discrete_contact_{id(self)}_{index}"
        approach_var = esym.Real(f"{name}_approach", approach)
        element_var = esym.Real(f"{name}_element", float(e))
        esym.SetRecording(recording)
        items, functions = [], []
        law = wheel["force_law"]
        for k, marker in enumerate([wheel["marker"]] + [self.markers[2 * e + j] for j in range(4)]):
            load = mbs.AddLoad(LoadCoordinate(markerNumber=marker, load=0.0))
            user = _wheel_load(law, approach_var) if k == 0 else _rail_load(law, approach_var, element_var, k - 1,
                                                                              wheel, h, self.mesh.shear_parameter)
            function = CreateSymbolicUserFunction(mbs, user, "loadUserFunction", load)
            mbs.SetLoadParameter(load, "loadUserFunction", function)
            items.append(load)
            functions.append(function)
        self._mbs = mbs
        self.wheels.append(wheel)
        self.loads.append(dict(items=items, approach_var=approach_var, element_var=element_var, functions=functions,
                               element=e, approach=approach))
        self._fast.append((float(wheel["position"]), float(wheel["speed"]), index, wheel["law"],
                           float(wheel["x_min"]), float(wheel["x_max"]), wheel["label"]))
        self._local_list = [2 * n for n in range(self.mesh.nodes)]   # beam node -> its w in global_indices
        if not self._installed:
            mbs.SetPreStepUserFunction(self.pre_step)
            self._installed = True
        self.item = items[0] if self.item is None else self.item
        return items[0]

    def global_indices(self, mbs) -> list[int]:
        """Global ODE2 index of each rail DOF (2 node + c), then of each wheel's coordinate."""
        if self._global is None:
            rail = []
            for node in range(self.mesh.nodes):
                block, c = self.layout.locate(node)
                base = int(mbs.GetNodeODE2Index(block)) + c
                rail += [base, base + 1]
            wheels = [int(mbs.GetNodeODE2Index(w["node"])) + int(w["coordinate"]) for w in self.wheels]
            self._global = rail + wheels
            # the sensor's table is (position, speed, hub-local wheel coordinate, law, ...)
            offset = 2 * self.mesh.nodes
            self._fast = [(x0, v, offset + i, law, a, b, label)
                          for i, (x0, v, _i, law, a, b, label) in enumerate(self._fast)]
        return self._global

    def contact_values(self, index: int, approach: float, t: float) -> tuple[float, float]:
        """(contact force N, approach m) of wheel ``index`` as applied in the step ending at t (the
        force: the wheel load's value, evaluated by Exudyn)."""
        state = self.loads[index]
        return float(self._mbs.GetLoadValues(state["items"][0])), state["approach"]

    def sensor_values(self, mbs, t: float) -> tuple[list, list]:
        """(approach m, contact force N) of every wheel as applied in the step ending at t."""
        return ([s["approach"] for s in self.loads],
                [float(mbs.GetLoadValues(s["items"][0])) for s in self.loads])

    def pre_step(self, mbs, t: float) -> bool:
        """Predict every wheel's approach at t (the end of the step) and set its loads."""
        ltg = self.global_indices(mbs)
        previous = self._last_time
        dt = t - previous
        self._last_time = t
        cached = self.state_cache
        if cached is not None and cached[0] == previous:   # the wheel sensor read this state
            q, v = cached[1], cached[2]
        else:
            q = mbs.systemData.GetODE2Coordinates()
            v = mbs.systemData.GetODE2Coordinates_t()
        a = mbs.systemData.GetODE2Coordinates_tt()
        h, last, half = self.mesh.element_length, self.mesh.elements - 1, 0.5 * dt * dt
        phi = self.mesh.shear_parameter  # 0: Euler (Hermite cubics); the Timoshenko element's shapes
        for (x0, speed, yc, _law, x_min, x_max, label), state in zip(self._fast, self.loads):
            e, xi = wheel_element(x0 + speed * t, h, last, x_min, x_max, label)
            x2 = xi * xi
            x3 = x2 * xi
            shape = (deflection_shapes(xi, h, phi) if phi else
                     (1.0 - 3.0 * x2 + 2.0 * x3, h * (xi - 2.0 * x2 + x3), 3.0 * x2 - 2.0 * x3, h * (x3 - x2)))
            if e != state["element"]:
                for j, load in enumerate(state["items"][1:]):
                    mbs.SetLoadParameter(load, "markerNumber", self.markers[2 * e + j])
                state["element"] = e
                state["element_var"].SetValue(float(e))
            u = 0.0
            for n, j in zip(shape, (2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3)):
                g = ltg[j]
                u += n * (q[g] + dt * v[g] + half * a[g])
            g = ltg[yc]
            u -= q[g] + dt * v[g] + half * a[g]
            state["approach"] = u
            state["approach_var"].SetValue(u)
        return True
