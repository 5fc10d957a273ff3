"""The nip's part of :mod:`webline.compile` (kinds/nip.py, physics-notes 10): the pair of
rolls as one body on the first roll's shaft and its grip, the slip models it runs."""

from __future__ import annotations

from .errors import LineDefinitionError
from .kernel import layout as K
from .kinds import SLIP_MODELS
from .kinds.nip import NipRoller


# -- the nip (kinds/nip.py, physics-notes 10) ---------------------------------------------
#: The slip models a nip runs: its grip enters the stick/slip cone and constraint only.
NIP_SLIP_MODELS = ("none", "stick_slip")


def compile_nip(i, roller: NipRoller, ri, rp) -> None:
    """The nip pair as one body on the first roll's shaft (inertia and bearings reflected,
    kinds/nip.py) and its grip G = g mu N, which widens the static cone and offsets the
    kinetic constraint (kernel/slip.py). Its models: adhesion and stick_slip."""
    model = next(name for name, slip in SLIP_MODELS.items() if slip.code == ri[i, K.RI_SLIP_MODEL])
    if model not in NIP_SLIP_MODELS:
        raise LineDefinitionError(
            roller.name, "slip model",
            f"'{model}' is not available on a nip: only 'stick_slip' (or 'none', adhesion) carries the nip's grip "
            f"g mu N in its slip limits; set slip_models[{roller.name!r}] = 'stick_slip' in the scenario", model)
    motor = roller.motor
    bearing = roller.reflected_bearing
    rp[i, K.RP_INERTIA] = roller.total_inertia
    rp[i, K.RP_INV_INERTIA] = 1.0 / rp[i, K.RP_INERTIA]
    rp[i, K.RP_VISCOUS] = bearing.viscous + (motor.damping if motor is not None else 0.0)
    rp[i, K.RP_COULOMB] = bearing.coulomb
    rp[i, K.RP_STATIC] = bearing.breakaway
    if bearing.breakaway > 0.0:
        ri[i, K.RI_HAS_COULOMB] = 1
    rp[i, K.RP_NIP_GRIP_STATIC] = roller.grip_static
    rp[i, K.RP_NIP_GRIP_KINETIC] = roller.grip_kinetic
    rp[i, K.RP_NIP_COF_STATIC] = roller.cof_sum_static
    rp[i, K.RP_NIP_COF_KINETIC] = roller.cof_sum_kinetic
    if roller.nip_force_points is not None:
        if not 0 < i < ri.shape[0] - 1:
            raise LineDefinitionError(
                roller.name, "nip_force_points", "a nip whose force follows a profile needs spans on both sides "
                "(not the first or last roller of a section); give a constant nip_force there")
        ri[i, K.RI_NIP_PROFILE] = 1  # N(t) from its load rows (_load_rows), each step (kernel/slip.py)
