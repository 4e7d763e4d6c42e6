"""The servo-driven LAMMPS run of one compaction: :class:`Run` (every rank runs the same code)."""

from __future__ import annotations

import math
import os
from typing import Any, Callable, Dict, Optional, Tuple

import numpy as np

from .. import _proppack
from .._materials import Material
from .._packing import Packing
from . import _model
from ._model import Equilibrium

__all__ = ["Run", "read_pairs"]


#: The dense random solid fraction the servo's speed estimate assumes.
_SOLID_FRACTION_GUESS = 0.6

#: Checks over which the servo means to close the stress gap.
_RELAX = 3.0

#: Checks over which the servo's integral term builds up a steady gap.
_INTEGRAL_CHECKS = 10.0

#: The gap, as a fraction of the target, within which the integral builds.
_INTEGRAL_BAND = 0.1


class Run:
    """One LAMMPS run: the deck, the servo, the measurements (SI units)."""

    def __init__(
        self,
        lmp: Any,
        pack: Packing,
        data: str,
        grain: Material,
        face: Material,
        equilibrium: Equilibrium,
    ) -> None:
        self.lmp = lmp
        self.equilibrium = equilibrium
        self.grain, self.face = grain, face
        box_m = _proppack.convert_lengths(np.asarray(pack.box, dtype=np.float64), pack.unit, "m")
        radii_m = _proppack.convert_lengths(pack.radii, pack.unit, "m")
        self.width0 = float(box_m[0])
        self.area = float(box_m[1] * box_m[2])
        periodic_y = "y" in pack.periodic
        self.d_mean = float(2.0 * np.mean(radii_m))
        self.dt = _model.time_step(grain, float(radii_m.min()))
        coefficients = _model.face_coefficients(grain, face)
        sides = _model.side_coefficients(grain)
        commands = [
            "units si",
            "atom_style sphere",
            "atom_modify map array",
            "dimension 3",
            f"boundary f {'p' if periodic_y else 'f'} f",
            "comm_modify vel yes",
            f"read_data {data}",
            "pair_style granular",
            f"pair_coeff * * {_model.grain_coefficients(grain)}",
            "fix integrate all nve/sphere",
            f"fix face_lo all wall/gran granular {coefficients} xplane 0.0 NULL contacts",
            "variable d0 internal 0.0",
            "variable t0 internal 0.0",
            "variable speed internal 0.0",
            "variable disp equal v_d0+v_speed*(time-v_t0)",
            f"region piston plane {self.width0!r} 0 0 -1 0 0 side in move v_disp NULL NULL units box",
            f"fix face_hi all wall/gran/region granular {coefficients} region piston contacts",
            f"fix floor all wall/gran granular {sides} zplane 0.0 {float(box_m[2])!r}",
            f"timestep {self.dt!r}",
            "thermo 0",
            "compute pairs all property/local patom1 patom2",
            "compute forces all pair/local dist force p4",
            # Sums over every grain, on any number of MPI ranks.
            "compute force_lo all reduce sum f_face_lo[2]",
            "compute force_hi all reduce sum f_face_hi[2]",
            "compute touching_hi all reduce sum f_face_hi[1]",
            "compute kinetic all ke",
            "compute spin all erotate/sphere",
            "variable net atom sqrt(fx*fx+fy*fy+fz*fz)",
            "compute net_sum all reduce sum v_net",
        ]
        if not periodic_y:
            commands.append(f"fix sides all wall/gran granular {sides} yplane 0.0 {float(box_m[1])!r}")
        for command in commands:
            lmp.command(command)
        self.disp = 0.0
        self.time = 0.0
        self.work = 0.0
        self.target = 0.0
        self.chunk = 0
        self.max_speed = 0.0
        self.approach_estimate = 0.0
        self.stiffness_estimate = 0.0

    def retarget(self, target_pa: float) -> None:
        """Aims the servo at ``target_pa``, with the scales of that stress.

        The scales: the approach at the target, estimated as a column of
        Hertz contacts each carrying ``target * d^2``; the time a wave takes
        to cross the pack at the tangent modulus there (a check comes that
        often); full speed, which covers the approach in five transit times;
        and damping near the critical damping of the slowest mode.
        """
        grain, face, d = self.grain, self.face, self.d_mean
        force = target_pa * d**2
        layers = max(self.width0 / d, 1.0)
        approach = layers * _model.hertz_approach(force, _model.contact_modulus(grain, grain), d / 4)
        approach += 2 * _model.hertz_approach(force, _model.contact_modulus(grain, face), d / 2)
        tangent = 1.5 * target_pa / (approach / self.width0)
        wave_speed = math.sqrt(tangent / (_SOLID_FRACTION_GUESS * grain.density))
        transit = self.width0 / wave_speed
        self.chunk = int(min(max(round(transit / self.dt), 20), 1000))
        self.max_speed = approach / (5.0 * transit)
        self.approach_estimate = approach
        self.stiffness_estimate = tangent / self.width0
        mass = grain.density * math.pi / 6.0 * d**3
        rate = self.equilibrium.damping * math.pi / transit
        if self.target > 0:
            self.lmp.command("unfix damping")
            self.lmp.command("unfix damping_spin")
        # Translation and rotation alike: a grain without contacts (a
        # rattler) would otherwise spin for ever.
        self.lmp.command(f"fix damping all viscous {mass * rate!r}")
        self.lmp.command(f"fix damping_spin all viscous/sphere {0.1 * mass * d**2 * rate!r}")
        self.target = target_pa
        self.work = 0.0

    def _set_speed(self, speed: float) -> None:
        self.lmp.set_internal_variable("d0", self.disp)
        self.lmp.set_internal_variable("t0", self.time)
        self.lmp.set_internal_variable("speed", speed)

    def _sum(self, compute: str) -> float:
        """A global sum over the grains (the same on every MPI rank)."""
        return float(self.lmp.extract_compute(compute, 0, 0))

    def _face_forces(self) -> Tuple[float, float]:
        """Force on the grains along +x from the fixed face and along -x from the moving face, in N."""
        return self._sum("force_lo"), -self._sum("force_hi")

    def until_rest(self, report: Callable[[float], Any]) -> Tuple[int, bool]:
        """Runs the servo until the equilibrium holds or the step limit; (steps, converged).

        The servo moves the face at the speed that would close the stress
        gap in ``_RELAX`` checks at the pack's stiffness, measured as the
        change of the face stress over the face's last move and held within
        a decade of the tangent estimate (full speed until a stiffness has
        been seen), plus an integral of the gap that takes up creep, never
        faster than ``max_speed``.
        """
        eq = self.equilibrium
        held = 0
        steps = 0
        speed = -self.max_speed
        stiffness = 0.0
        integral = 0.0
        previous: Optional[Tuple[float, float]] = None
        self._set_speed(speed)
        while steps < eq.max_steps:
            self.lmp.command(f"run {self.chunk} pre no post no")
            steps += self.chunk
            elapsed = self.chunk * self.dt
            self.disp += speed * elapsed
            self.time += elapsed
            f_lo, f_hi = self._face_forces()
            stress_hi = f_hi / self.area
            self.work += -speed * elapsed * f_hi
            report(0.5 * (f_lo + f_hi) / self.area)
            if previous is not None:
                moved = previous[0] - self.disp
                if abs(moved) > 1e-6 * self.approach_estimate and (stress_hi - previous[1]) * moved > 0:
                    # Within a decade of the tangent estimate either way: a
                    # chunk in which grains slide or lock can show any
                    # stiffness, and the face must keep moving all the same.
                    measured = (stress_hi - previous[1]) / moved
                    stiffness = min(max(measured, 0.1 * self.stiffness_estimate), 10.0 * self.stiffness_estimate)
            previous = (self.disp, stress_hi)
            gap = self.target - stress_hi
            if stiffness > 0:
                # Proportional and integral: the integral takes up a steady
                # creep of the pack (grains sliding under the load), which
                # would otherwise hold the stress a little below the target.
                # It builds only near the target and is dropped when the gap
                # changes sign, so that it never drives the stress past it.
                closing = gap / stiffness
                limit = self.max_speed * _RELAX * elapsed
                if integral * closing < 0:
                    integral = 0.0
                if abs(gap) < _INTEGRAL_BAND * self.target:
                    integral = min(max(integral + closing / _INTEGRAL_CHECKS, -limit), limit)
                wanted = (closing + integral) / (_RELAX * elapsed)
                speed = -min(max(wanted, -self.max_speed), self.max_speed)
            else:
                speed = -self.max_speed * min(max(gap / self.target, -0.5), 1.0)
            self._set_speed(speed)
            if self._at_rest(f_lo, f_hi):
                held += 1
                if held >= eq.hold:
                    return steps, True
            else:
                held = 0
        return steps, False

    def _at_rest(self, f_lo: float, f_hi: float) -> bool:
        eq = self.equilibrium
        target_force = self.target * self.area
        if abs(f_lo / target_force - 1) > eq.stress_tolerance or abs(f_hi / target_force - 1) > eq.stress_tolerance:
            return False
        kinetic = self._sum("kinetic") + self._sum("spin")
        if kinetic > eq.kinetic_ratio * max(self.work, 1e-300):
            return False
        mean_contact = f_hi / max(self._sum("touching_hi"), 1.0)
        mean_net = self._sum("net_sum") / self.lmp.get_natoms()
        return mean_net <= eq.force_ratio * mean_contact

    def state(self, scratch: str) -> Dict[str, Any]:
        """Positions, radii, face contacts and grain contacts at the end (SI units, in atom-ID order).

        Every MPI rank must call it (the gathers are collective); the pairs
        are written by a local dump into ``scratch``, read where it is
        needed.
        """
        lmp = self.lmp
        n = lmp.get_natoms()
        x = np.array(lmp.gather_atoms("x", 1, 3), dtype=np.float64).reshape(n, 3)
        radius = np.array(lmp.gather_atoms("radius", 1, 1), dtype=np.float64)
        lo = np.array(lmp.gather("f_face_lo", 1, 8), dtype=np.float64).reshape(n, 8)
        hi = np.array(lmp.gather("f_face_hi", 1, 8), dtype=np.float64).reshape(n, 8)
        f_lo, f_hi = self._face_forces()
        path = os.path.join(scratch, "pairs.txt")
        lmp.command(
            f"dump pairs all local 1 {path} c_pairs[1] c_pairs[2] c_forces[1] c_forces[2] c_forces[3]"
        )
        lmp.command("dump_modify pairs format float %.17g")
        lmp.command("run 0 post no")
        lmp.command("undump pairs")
        return {
            "x": x,
            "radius": radius,
            "width": self.width0 + self.disp,
            "touch_lo": lo[:, 0] > 0,
            "touch_hi": hi[:, 0] > 0,
            "stress": 0.5 * (f_lo + f_hi) / self.area,
            "pairs_file": path,
        }


def read_pairs(state: Dict[str, Any]) -> None:
    """Reads a local dump of the pairs into ``state`` (``pairs``, ``dist``, ``normal``, ``tangential``)."""
    rows = []
    with open(state.pop("pairs_file")) as f:
        lines = f.read().splitlines()
    # A local dump: "ITEM: ENTRIES ..." then one line per pair.
    at = next(i for i, line in enumerate(lines) if line.startswith("ITEM: ENTRIES")) + 1
    for line in lines[at:]:
        if line.startswith("ITEM:"):
            break
        if line.strip():
            rows.append([float(v) for v in line.split()])
    table = np.array(rows, dtype=np.float64).reshape(-1, 5)
    state["pairs"] = table[:, :2].astype(np.int64) - 1
    state["dist"] = table[:, 2]
    state["normal"] = np.abs(table[:, 3])
    state["tangential"] = table[:, 4]
