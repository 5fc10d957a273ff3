"""Column indices of the flat arrays the kernel reads and writes.

A compiled line is a handful of 2-D arrays, one row per roller or span, with the
columns named here. numba treats these module-level integers as compile-time
constants, so naming them costs nothing in the hot loop. The roller columns are derived
from the element declarations (:mod:`webline.kinds`); a compiled kernel keeps the numbers
it was compiled with, so the numba cache folder is named by :data:`LAYOUT_HASH`
(:mod:`webline.cache`).
"""

from .. import kinds as _kinds

# --- roller kinds, control modes, slip models and the roller columns -------------
# Derived from the declarations (webline.kinds): each kind, part, control and slip model
# declares the columns it uses and its code; here they become the module-level integers
# the kernel imports by name (KIND_IDLER, CTRL_SPEED_PI, SLIP_STICK_SLIP, RI_OMEGA,
# RP_RADIUS, RO_SPEED, ... and the counts N_RI, N_RP, N_RO). What each column holds is
# written on its declaration; ``python -m webline.kinds`` prints the table.
_DERIVED = _kinds.layout()
globals().update(_DERIVED)
#: Hash of the derived layout; part of the numba cache key (webline.cache).
LAYOUT_HASH = _kinds.layout_hash(_DERIVED)

# --- span integer columns (si) -----------------------------------------------
SI_TENSION = 0  # state index of the span's virtual tension z = EA e: tension max(z, 0), slack while z < 0 (physics-notes 10)
SI_DANCER_UP = 1  # roller index of the upstream roller if it is a dancer (pendulum or linear), else -1
SI_DANCER_DOWN = 2  # roller index of the downstream roller if it is a dancer (pendulum or linear), else -1
SI_DAMPED = 3  # 1 if the span is a Kelvin-Voigt span (web damping > 0), else 0 or -1
N_SI = 4

# --- span float columns (sp) -------------------------------------------------
SP_LENGTH = 0  # free length at dancer angle 0 [m]
SP_EA = 1  # axial stiffness [N]
SP_INV_EA = 2  # 1 / EA [1/N]
SP_INV_LENGTH = 3  # 1 / free length at dancer angle 0 [1/m]
SP_RETARDATION = 4  # Kelvin-Voigt retardation time d_r [s]: t = EA (e + d_r de/dt) (physics-notes 10)
N_SP = 5

# --- global parameters (gp) --------------------------------------------------
GP_ROUNDING = 0  # profile corner duration [s]
GP_EXIT_TENSION = 1  # tension downstream of the last roller [N]
GP_WOUND_STRAIN = 2  # strain of the web in the unwind roll
GP_TENSION_RUNAWAY = 3  # tension above which the run is declared divergent [N]
GP_SPEED_RUNAWAY = 4  # speed above which the run is declared divergent [m/s]
GP_INFLOW = 5  # state index of the unstretched length paid out by roller 1
GP_OUTFLOW = 6  # state index of the unstretched length taken up by the last roller
GP_ANY_SLIP = 7  # 1.0 if any roller has a slip model
GP_ENTRY_TENSION = 8  # tension of the web upstream of the first roller, pulling it back [N]: the
#                       section boundary's (the wound-in tension) for a driven first roller, 0 for an unwind
GP_EXIT_STRAIN = 9  # strain of the web downstream of the last roller, exit tension / EA: what enters
#                     the last span when the web runs backwards (physics-notes 9)
GP_NIP_PROFILE = 10  # 1.0 if a nip's force follows a profile (kinds/nip.py)
N_GP = 11

# --- scheduled roller loads: one row per linear piece (di, df) ------------------
# Applied torque disturbances, and the profiles of brake levels: inside [start, end)
# a row contributes torque + rate (t - start) to its roller's load of kind DI_KIND.
LOAD_TORQUE = 0  # an applied torque (a disturbance), signed [N m]
LOAD_FRICTION_BRAKE = 1  # a friction brake's Coulomb torque level, >= 0 [N m]
LOAD_BAND_WEIGHT = 2  # a band brake's hanging weight, >= 0 [N]
LOAD_ACTUATOR_FORCE = 3  # a linear dancer's actuator force from a pressure profile, along +x [N]
LOAD_NIP_FORCE = 4  # a nip's force N(t), > 0 [N] (kinds/nip.py)
DI_ROLLER = 0
DI_KIND = 1  # LOAD_* code
N_DI = 2
DF_TORQUE = 0  # the row's level at its start: [N m], [N] for a band weight; an applied torque is + in the web direction
DF_START = 1  # [s]
DF_END = 2  # [s]
DF_RATE = 3  # [N m/s], torque = torque + rate (t - start) inside the window
N_DF = 4

# --- per-span outputs (so) ----------------------------------------------------
SO_LENGTH = 0  # [m]
SO_LENGTH_RATE = 1  # [m/s]
SO_STRAIN = 2  # strain of the web in the span, max(z, 0) / EA (0 while slack)
SO_TENSION = 3  # tension the rollers feel [N]: max(z, 0), plus EA d_r de/dt on a Kelvin-Voigt span, >= 0
SO_SLACK = 4  # slack length S = max(-z, 0) L / EA [m] (physics-notes 10)
N_SO = 5

# --- run status codes ----------------------------------------------------------
STATUS_OK = 0
STATUS_NOT_FINITE = 1
STATUS_RUNAWAY_TENSION = 2
STATUS_RUNAWAY_SPEED = 3
STATUS_SLACK = 4  # no longer raised: a slack span is physics (physics-notes 10); kept so codes keep their numbers
STATUS_CORE_REACHED = 5
STATUS_DANCER_STOP = 6
