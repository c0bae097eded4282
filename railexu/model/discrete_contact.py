"""The moving wheel-rail contacts on the discrete rail: one Exudyn object for all wheels of a track.

See :mod:`railexu.model.discrete_track` for the model and why the contacts are a Python function.
"""
from __future__ import annotations

from typing import Any

import exudyn as exu
import numpy as np
from exudyn.itemInterface import ObjectGenericODE2, SensorUserFunction

from railexu.model.discrete_rail import RailLayout, RailMesh
from railexu.model.joints import ForceLaw, WheelAttachment
from railexu.model.rail_elements import deflection_shapes

esym = exu.symbolic


class ContactHub:
    """The moving contacts of all wheels on one rail, as one ``ObjectGenericODE2``.

    Every :meth:`DiscreteContactPoint.add_connector` registers its wheel here; the object (added at
    the first wheel) spans the wheel nodes and the rail blocks the wheels roll over, and its force
    function evaluates all contacts at once (one Python call per residual evaluation, whatever the
    number of wheels). Its Jacobian is the exact contact stiffness, returned sparse.
    """

    def __init__(self, mesh: RailMesh, layout: RailLayout):
        self.mesh, self.layout = mesh, layout
        self.item: int | None = None
        self.wheels: list[dict] = []
        self._sensor_time = None
        self._sensor_values = None
        #: (time, q, q_t) of the last state the wheel sensor read (the predicted hub reuses it)
        self.state_cache = None

    def _rebuild(self, mbs):
        wheel_nodes = []
        for w in self.wheels:
            if w["node"] not in wheel_nodes:
                wheel_nodes.append(w["node"])
        blocks = sorted(set().union(*(w["blocks"] for w in self.wheels)))
        offset, start = {}, 0
        for node in wheel_nodes:
            offset[("w", node)] = start
            start += len(mbs.GetNode(node)["referenceCoordinates"])
        local = np.full(self.mesh.nodes + 1, -10**9, dtype=np.int64)
        for b in blocks:
            first = self.layout.block_first[b]
            count = self.layout.block_size(b, self.mesh.nodes)
            local[first:first + count] = start + 2 * np.arange(count)
            start += 2 * count
        self.size = start
        self.local = local
        self.ycoord = np.array([offset[("w", w["node"])] + w["coordinate"] for w in self.wheels])
        self.x0 = np.array([w["position"] for w in self.wheels])
        self.speed = np.array([w["speed"] for w in self.wheels])
        self.x_min = np.array([w["x_min"] for w in self.wheels])
        self.x_max = np.array([w["x_max"] for w in self.wheels])
        self._local_list = [int(v) for v in local]
        self._fast = [(float(w["position"]), float(w["speed"]), int(yc), w["law"], float(w["x_min"]),
                       float(w["x_max"]), w["label"]) for w, yc in zip(self.wheels, self.ycoord)]
        self._ltg = None
        nodes = wheel_nodes + [self.layout.blocks[b] for b in blocks]
        if self.item is None:
            self.item = mbs.AddObject(ObjectGenericODE2(nodeNumbers=nodes, forceUserFunction=self.force,
                                                        jacobianUserFunction=self.jacobian))
        else:
            mbs.SetObjectParameter(self.item, "nodeNumbers", nodes)

    def register(self, mbs, wheel: dict) -> int:
        self.wheels.append(wheel)
        self._rebuild(mbs)
        return self.item

    def _geometry(self, t: float):
        x = self.x0 + self.speed * t
        bad = (x < self.x_min - 1e-9) | (x > self.x_max + 1e-9)
        if bad.any():
            i = int(np.argmax(bad))
            raise RuntimeError(f"wheel {self.wheels[i]['label']!r} at x = {x[i]:.3f} m has left its contact "
                               f"path [{self.x_min[i]:.3f}, {self.x_max[i]:.3f}] m (raise 'travel')")
        h = self.mesh.element_length
        s = x / h
        e = np.clip(np.floor(s).astype(np.int64), 0, self.mesh.elements - 1)
        xi = s - e
        shape = deflection_shapes(xi, h, self.mesh.shear_parameter).T
        le, le1 = self.local[e], self.local[e + 1]
        dofs = np.stack([le, le + 1, le1, le1 + 1], axis=1)
        return dofs, shape

    def _forces(self, q, t, dofs, shape):
        u = np.sum(shape * q[dofs], axis=1) - q[self.ycoord]
        return u, np.array([w["law"](float(ui), t) for w, ui in zip(self.wheels, u)])

    def force(self, mbs, t, itemNumber, q, q_t):  # noqa: N803 (Exudyn's signature)
        # plain Python on floats: for a handful of wheels several times faster than numpy on tiny arrays
        f = np.zeros(self.size)
        local, h, last = self._local_list, self.mesh.element_length, self.mesh.elements - 1
        phi = self.mesh.shear_parameter          # 0: Hermite cubics (Euler); Timoshenko element's shapes
        for x0, speed, yc, law, x_min, x_max, label in self._fast:
            e, xi = wheel_element(x0 + speed * t, h, last, x_min, x_max, label)
            n1, n2, n3, n4 = element_shapes(xi, h, phi)
            a, b = local[e], local[e + 1]
            u = n1 * q[a] + n2 * q[a + 1] + n3 * q[b] + n4 * q[b + 1] - q[yc]
            force = law(u, t)
            f[yc] += force
            f[a] -= force * n1
            f[a + 1] -= force * n2
            f[b] -= force * n3
            f[b + 1] -= force * n4
        return f

    def jacobian(self, mbs, t, itemNumber, q, q_t, f_ode2, f_ode2_t):  # noqa: N803
        q = np.asarray(q)
        dofs, shape = self._geometry(t)
        u, _ = self._forces(q, t, dofs, shape)
        du = 1e-9
        rows, cols, vals = [], [], []
        for i, w in enumerate(self.wheels):
            stiffness = (w["law"](float(u[i]) + du, t) - w["law"](float(u[i]) - du, t)) / (2.0 * du)
            # f = F(u) (e_y - N), u = N.q - y  ->  d(-f)/dq = F'(u) g g^T with g = N - e_y
            index = np.concatenate([[self.ycoord[i]], dofs[i]])
            g = np.concatenate([[-1.0], shape[i]])
            rows.append(np.repeat(index, 5))
            cols.append(np.tile(index, 5))
            vals.append(f_ode2 * stiffness * np.outer(g, g).ravel())
        triplets = np.stack([np.concatenate(rows), np.concatenate(cols), np.concatenate(vals)], axis=1)
        container = exu.MatrixContainer()
        container.SetWithSparseMatrix(triplets, self.size, self.size, useDenseMatrix=False)
        return container

    def sensor_values(self, mbs, t: float) -> tuple[list, list]:
        """(approach m, contact force N) of every wheel from the current state, cached per time."""
        if self._sensor_time != t:
            q = mbs.systemData.GetODE2Coordinates()
            if self._ltg is None:
                self._ltg = [int(v) for v in mbs.systemData.GetObjectLTGODE2(self.item)]
            ltg, local, h, last = self._ltg, self._local_list, self.mesh.element_length, self.mesh.elements - 1
            approach, force = [], []
            for x0, speed, yc, law, _x_min, _x_max, _label in self._fast:
                s = (x0 + speed * t) / h
                e = min(max(int(s), 0), last)
                xi = s - e
                n1, n2, n3, n4 = deflection_shapes(xi, h, self.mesh.shear_parameter)
                a, b = local[e], local[e + 1]
                u = (n1 * q[ltg[a]] + n2 * q[ltg[a + 1]] + n3 * q[ltg[b]] + n4 * q[ltg[b + 1]] - q[ltg[yc]])
                approach.append(u)
                force.append(law(u, t))
            self._sensor_values = (approach, force)
            self._sensor_time = t
        return self._sensor_values


    def global_indices(self, mbs) -> list[int]:
        """Global ODE2 index of each hub-local coordinate (wheel coordinates, then the rail DOFs)."""
        return [int(v) for v in mbs.systemData.GetObjectLTGODE2(self.item)]

    def contact_values(self, index: int, approach: float, t: float) -> tuple[float, float]:
        """(contact force N, approach m) of wheel ``index`` to record, from the approach of the
        converged state at time t: here the force law of that approach."""
        return self._fast[index][3](approach, t), approach

    def add_wheel_sensor(self, mbs, sleeper_nodes: list[int], sleeper_spacing: float) -> int:
        """One sensor of every wheel's histories, evaluated once per step for all wheels.

        Columns after the time, per wheel i (6 each, from ``1 + 6 i``): contact force (N),
        approach (m), rail displacement and velocity under the wheel at x_i(t) (m, m/s; the rail
        element's deflection shapes of q and q_t, the Hermite cubics on an Euler rail: the shapes the
        contact force is applied through), and the sleeper displacement and velocity at x_i(t)
        (m, m/s; linear between the two sleepers either side of the wheel).

        Parameters
        ----------
        mbs : exudyn.MainSystem
            The system (the hub's object already added).
        sleeper_nodes : list of int or of (int, int)
            The sleepers' ``Node1D`` numbers, in order along x (or, for what carries the pads of a
            floating slab, the (node, coordinate) of the slab's w under each pad).
        sleeper_spacing : float
            d, m (the sleepers at (n + 1/2) d).
        """
        hub = self
        cache: dict[str, Any] = {}

        def values(mbs, t, sensorNumbers, factors, configuration):  # noqa: N803 (Exudyn's signature)
            if "ltg" not in cache:
                cache["ltg"] = hub.global_indices(mbs)
                cache["sleepers"] = [_ode2_index(mbs, n) for n in sleeper_nodes]
            ltg, sl = cache["ltg"], cache["sleepers"]
            q = mbs.systemData.GetODE2Coordinates()
            v = mbs.systemData.GetODE2Coordinates_t()
            hub.state_cache = (t, q, v)
            local, h, last, d = hub._local_list, hub.mesh.element_length, hub.mesh.elements - 1, sleeper_spacing
            phi = hub.mesh.shear_parameter
            out = []
            contact = hub.contact_values
            for i, (x0, speed, yc, law, _x_min, _x_max, _label) in enumerate(hub._fast):
                x = x0 + speed * t
                s = x / h
                e = min(max(int(s), 0), last)
                xi = s - e
                if phi == 0.0:  # the Euler rail: Hermite cubics, inline
                    x2 = xi * xi
                    x3 = x2 * xi
                    n1, n2, n3, n4 = 1.0 - 3.0 * x2 + 2.0 * x3, h * (xi - 2.0 * x2 + x3), 3.0 * x2 - 2.0 * x3, h * (x3 - x2)
                else:  # a Timoshenko rail: its element's deflection shapes, as the contact force's
                    n1, n2, n3, n4 = element_shapes(xi, h, phi)
                a, b = local[e], local[e + 1]
                i1, i2, i3, i4 = ltg[a], ltg[a + 1], ltg[b], ltg[b + 1]
                w = n1 * q[i1] + n2 * q[i2] + n3 * q[i3] + n4 * q[i4]
                wt = n1 * v[i1] + n2 * v[i2] + n3 * v[i3] + n4 * v[i4]
                u = w - q[ltg[yc]]
                r = x / d - 0.5
                k = min(max(int(r) if r >= 0 else -1, 0), len(sl) - 2)
                frac = min(max(r - k, 0.0), 1.0)
                ws = (1.0 - frac) * q[sl[k]] + frac * q[sl[k + 1]]
                vs = (1.0 - frac) * v[sl[k]] + frac * v[sl[k + 1]]
                force, u = contact(i, u, t)
                out += [force, u, w, wt, ws, vs]
            return out

        self._wheel_sensor_function = values
        return mbs.AddSensor(SensorUserFunction(sensorUserFunction=values, storeInternal=True, writeToFile=False))


class DiscreteContactPoint:
    """Where one wheel meets the shared discrete rail (implements :class:`~railexu.model.joints.ContactPoint`).

    All contact points of one track share one Exudyn object (see ``add_connector``).

    Attributes
    ----------
    static_rail_displacement : float
        Static rail displacement under the wheel at t = 0, m (upward positive).
    position : float
        Wheel position at t = 0, m.
    speed : float
        m/s.
    travel : float
        Distance the wheel may roll, m.
    """

    def __init__(self, *, hub: ContactHub, position: float, speed: float, travel: float,
                 static_rail_displacement: float):
        self.hub = hub
        self.position, self.speed, self.travel = float(position), float(speed), float(travel)
        self.static_rail_displacement = float(static_rail_displacement)
        self.index: int | None = None

    def add_connector(self, mbs, wheel: WheelAttachment, force_law: ForceLaw) -> tuple[int, Any]:
        """Add the moving contact between ``wheel`` and the rail; see ``ContactPoint.add_connector``.

        The wheels of one track share one ``ObjectGenericODE2``: the object number returned is the
        same for all of them (the sensors of :meth:`add_sensors` are per wheel).
        """
        hub = self.hub
        recording = esym.GetRecording()
        esym.SetRecording(True)
        approach_var = esym.Real("approach", 0.0)
        time_var = esym.Real("time", 0.0)
        expression = force_law(approach_var, time_var)
        esym.SetRecording(recording)

        def law(u, t):
            approach_var.SetValue(u)
            time_var.SetValue(t)
            return expression.Evaluate()

        x_min = self.position + min(0.0, self.travel)
        x_max = self.position + max(0.0, self.travel)
        h = hub.mesh.element_length
        first = max(int(np.floor(x_min / h)) - 1, 0)
        last = min(int(np.ceil(x_max / h)) + 1, hub.mesh.nodes - 1)
        blocks = set(int(b) for b in hub.layout.block_of_node[first:last + 1])
        self.index = len(hub.wheels)
        item = hub.register(mbs, dict(label=wheel.label, node=int(wheel.node), coordinate=int(wheel.coordinate),
                                      position=self.position, speed=self.speed, x_min=x_min, x_max=x_max,
                                      blocks=blocks, law=law, force_law=force_law, marker=int(wheel.marker),
                                      static_approach=self.static_rail_displacement - wheel.static_displacement))
        return item, (expression, approach_var, time_var, law)

    def add_sensors(self, mbs, connector: int) -> dict[str, int]:
        """``contact_force`` (N) and ``approach`` (m) sensors (sensor user functions, every step)."""
        hub, index = self.hub, self.index

        def approach_sensor(mbs, t, sensorNumbers, factors, configuration):
            return [float(hub.sensor_values(mbs, t)[0][index])]

        def force_sensor(mbs, t, sensorNumbers, factors, configuration):
            return [float(hub.sensor_values(mbs, t)[1][index])]

        self._sensor_functions = (approach_sensor, force_sensor)
        return {
            "contact_force": mbs.AddSensor(SensorUserFunction(sensorUserFunction=force_sensor,
                                                              storeInternal=True, writeToFile=False)),
            "approach": mbs.AddSensor(SensorUserFunction(sensorUserFunction=approach_sensor,
                                                         storeInternal=True, writeToFile=False)),
        }


def element_shapes(xi: float, h: float, phi: float) -> tuple[float, float, float, float]:
    """The rail element's deflection shapes N_w of (w0, theta0, w1, theta1) at xi in [0, 1] on plain
    floats (:func:`railexu.model.rail_elements.deflection_shapes` without numpy, for the per-wheel
    loops): element length h (m), shear parameter phi (0: the Euler rail's Hermite cubics)."""
    scale, half = 1.0 / (1.0 + phi), 0.5 * phi
    x2 = xi * xi
    x3 = x2 * xi
    n3 = -(2.0 * x3 - 3.0 * x2 - phi * xi) * scale
    return (1.0 - n3, h * (x3 - (2.0 + half) * x2 + (1.0 + half) * xi) * scale, n3,
            h * (x3 - (1.0 - half) * x2 - half * xi) * scale)


def wheel_element(x: float, h: float, last: int, x_min: float, x_max: float, label: str) -> tuple[int, float]:
    """(element, xi in [0, 1]) of the rail under a wheel at x (m), on elements of length h (m) numbered
    0 .. ``last``; RuntimeError once the wheel has left its contact path [x_min, x_max] (m, 1 nm of
    slack). Plain floats, no mesh lookups: it runs per wheel in every residual evaluation."""
    if x < x_min - 1e-9 or x > x_max + 1e-9:
        raise RuntimeError(f"wheel {label!r} at x = {x:.3f} m has left its contact path "
                           f"[{x_min:.3f}, {x_max:.3f}] m (raise 'travel')")
    s = x / h
    e = min(max(int(s), 0), last)
    return e, s - e


def _ode2_index(mbs, node) -> int:
    """Global ODE2 index of a node's first coordinate, or of (node, coordinate)."""
    if isinstance(node, tuple):
        return int(mbs.GetNodeODE2Index(node[0])) + int(node[1])
    return int(mbs.GetNodeODE2Index(node))
