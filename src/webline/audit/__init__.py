"""Slip audit of a whole line at steady operating points, without simulating.

For each roller the audit asks the question of the paper's {18}: can the web, through
friction over the wrap, supply the torque the roller needs? At an operating point
(line speed ``v``, line acceleration ``a``, a reference tension) it finds every span
tension from closed forms, and for every idler and dancer roller:

- the **drag torque** the web must supply: bearing ``B omega + M_c`` (physics-notes 5),
  the inertia ``J a / R`` of a roller following the line's acceleration, minus any
  applied torque (positive in the direction of web travel, as
  :class:`~webline.TorqueDisturbance`);
- the **traction capacity** ``R t_low (e^{mu_eff theta} - 1)``, the largest torque the
  web can transmit without slipping (see below), with ``mu_eff`` the friction left by
  the entrained air film (:mod:`webline.air`);
- the **safety factor** capacity / |drag|, the **critical speeds** at which it falls
  to 1 (from bearing drag alone, and with air entrainment too), and the **largest
  acceleration and deceleration** of the line the roller follows without slipping.

Capacity
--------
The capstan (Euler-Eytelwein) limit of a web over a wrap ``theta`` is
``t_high / t_low <= e^{mu theta}`` (paper {12}, {13}). The torque the web exchanges
with the roller is ``R (t_high - t_low)``, so the limit is
``R (t_high - t_low) <= R t_low (e^{mu theta} - 1)``: the capacity is written with the
**lower** of the two tensions. A dragging idler (drag > 0) has ``t_out > t_in`` and the
slack side is the incoming span, as in the paper's {18} (``B v = R^2 (t_n - t_{n-1})``
and slip when ``t_n > t_{n-1} e^{mu theta}``); a roller that must be braked by the web
(deceleration, a driving applied torque) has its slack side downstream. Written with
the incoming tension only, the capacity would be overstated by the factor
``t_in / t_out`` in the braking case.

Tensions without simulating
---------------------------
In steady motion an idler's equation {6} (with Coulomb bearing, inertia and applied
torque) gives the tension step across it (paper {18}, physics-notes 7)::

    t_out - t_in = (B v / R + M_c + J a / R - tau) / R

The audit starts from a reference and walks the line upstream and downstream,
adding or removing each step. Assumptions:

- **Dancer**: its arm holds ``arm_in t_in + arm_out t_out = f_q`` (paper {8} at
  ``gamma = 0``, spring and gravity torques zero there); with the roller's own step
  this fixes both of its spans. With ``tension`` given, the dancer is taken as loaded
  for it, ``f_q = (arm_in + arm_out) tension``; otherwise its own ``loading_torque``.
  A **linear dancer** (:mod:`webline.kinds.linear_dancer`) is audited the same way with
  its guide rates dL/dx for the arms: its carriage at rest at its initial position holds
  ``guide_in t_in + guide_out t_out = F + m g_x - k x`` (standard gravity).
- **Driven rollers, wound rolls and the two end rollers isolate** the line into
  segments. A segment without a dancer takes the reference tension in its first span
  (just downstream of the roll or driven roller that feeds it, as a tension-controlled
  unwind sets span 1), unless ``span_tensions`` names one of its spans. The tension on
  the far side of a driven roller is therefore an assumption, not a result.
- **A driven roller** (lead S-wrap, pull roll) is audited on the tension step its
  contact must carry, ``R |t_out - t_in|`` from the walked tensions on either side (its
  motor supplies its own bearing and inertia torques; the web on the arc is massless,
  physics-notes 4), against the same capacity ``R t_low (e^{mu_eff theta} - 1)``. At
  the first or last roller the far side is the section boundary: audited when
  ``entry_tension`` / ``exit_tension`` give it, else reported ``"driven"`` with no
  safety factor. No critical speeds or acceleration limits are computed for them.
- **A nip** (physics-notes 10, :mod:`webline.kinds.nip`) adds its grip ``G_s = g mu_s N``
  to the capacity, ``R (G_s + t_low (e^{mu theta} - 1))`` (the lowest force of a force
  profile): one with a motor is audited as a driven roller (it isolates two zones), one
  without as an idler whose drag is both rolls' inertia and bearings reflected onto the
  first roll's shaft. No air film forms under a nip.
- Every roller turns at the line speed (draw between driven rollers, a few parts in a
  thousand of strain, is neglected), so ``omega = v / R`` and the air film forms at
  ``U = v``.
- At ``v = 0`` the bearing's breakaway torque ``M_s`` opposes the start (the line about
  to move forward); at ``v > 0`` the running Coulomb torque ``M_c``.
- The film height is computed with the mean of the two span tensions, ``T_w =
  (t_in + t_out) / (2 width)``, as the engine's ``stick_slip`` model does
  (``webline.kernel.slip.update_contact_limits``), so that the audit predicts the
  simulation (physics-notes 4 names "the tension per width" without saying which; the
  two differ by ``drag / (2 R)``, a fraction of a percent at the air critical speed,
  up to ``(e^{mu theta} - 1) / 2`` at a dry acceleration limit). At a roller with one
  span only, that span's tension.
- Rollers and web with no roughness given (neither has one) are not assessed for
  air: ``mu_eff = mu`` is used (``air assessed`` is False in the table). A roughness
  of 0 is a perfectly smooth surface: any film lifts the web off it (``mu_eff = 0``
  as soon as ``h0 > 0``).

With these, span tensions are affine in ``v`` and in ``a`` (the bearing drag is
``B v / R + M_c``), and so are the two branches of the margin
``capacity - |drag| = min(R f t_in - drag, R f t_in + (1 + f) drag)`` with
``f = e^{mu theta} - 1``: the critical speed from bearing drag and the acceleration
limits are found exactly. With air, ``f`` depends on the film and the critical speed
is found by a scan and a bracketed root.

The audit is checked against simulations with the ``stick_slip`` model in
``tests/test_audit_simulation.py`` (docs/audit.md, "Audit against simulation").

Modules: :mod:`~webline.audit.walk` (the line as arrays, the tension walk),
:mod:`~webline.audit.auditor` (one operating point, :func:`audit`),
:mod:`~webline.audit.results` (the tables), :mod:`~webline.audit.plots`; the closed
forms of a roller in steady motion are :mod:`webline.steady`'s.
"""

from __future__ import annotations

from ..steady import critical_speed_from_bearing, viscous_coefficient_for_critical_speed
from .auditor import AUDITED_KINDS, audit, audit_speed_range
from .plots import plot_safety_against_speed, plot_safety_along_line
from .results import LineAudit, PointAudit, RollerAudit

__all__ = [
    "AUDITED_KINDS", "LineAudit", "PointAudit", "RollerAudit", "audit", "audit_speed_range",
    "critical_speed_from_bearing", "plot_safety_against_speed", "plot_safety_along_line",
    "viscous_coefficient_for_critical_speed",
]
