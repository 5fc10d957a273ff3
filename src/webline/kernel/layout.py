"""Column indices of the flat arrays the kernel reads and writes.

A compiled line is a handful of 2-D arrays, one row per roller or span, with the
columns named here. numba treats these module-level integers as compile-time
constants, so naming them costs nothing in the hot loop.
"""

# --- roller kinds ------------------------------------------------------------
KIND_UNWIND = 0
KIND_IDLER = 1
KIND_DANCER = 2
KIND_DRIVEN = 3
KIND_REWIND = 4

# --- roller control modes ----------------------------------------------------
CTRL_NONE = 0  # undriven (idler, dancer roller)
CTRL_SPEED_PI = 1  # PI speed loop on the roller's surface speed
CTRL_IDEAL = 2  # surface speed prescribed exactly
CTRL_DANCER_TRIM = 3  # speed PI with a dancer-position PI trim on its reference
CTRL_TORQUE = 4  # open-loop torque holding a tension: |torque| = tension * R
CTRL_CURRENT = 5  # constant motor current (RP_HOLD_TENSION [A]), clipped at the current limit
CTRL_SHAFT_TORQUE = 6  # constant torque at the roller shaft (RP_SHAFT_TORQUE), no motor constant used

# --- slip models (per roller) -------------------------------------------------
SLIP_NONE = 0  # adhesion
SLIP_WHITWORTH = 1  # criteria {12}, {13} on adhesion tensions, redistribution {14}, {15}
SLIP_SFDR = 2  # Whitworth tensions, roller driven by sliding friction {16}, {17}
SLIP_STICK_SLIP = 3  # stick / slip+ / slip-, algebraic web flux (physics-notes 4)
SLIP_DWIVEDULA_PAGILLA = 4  # slip web speed from {2}, entered at the static capstan limit
SLIP_REGULARIZED = 5  # tanh-smoothed capstan traction on a web arc with mass (cross-check)

# --- roller integer columns (ri) ---------------------------------------------
RI_KIND = 0
RI_CONTROL = 1
RI_OMEGA = 2  # state index of the angular speed
RI_RADIUS = 3  # state index of the radius (wound rolls), else -1
RI_SPEED_INT = 4  # state index of the speed-loop integrator, else -1
RI_TRIM_INT = 5  # state index of the dancer-trim integrator, else -1
RI_GAMMA = 6  # state index of the dancer angle, else -1
RI_GAMMA_RATE = 7  # state index of the dancer angular rate, else -1
RI_TRIM_DANCER = 8  # roller index of the dancer the trim watches, else -1
RI_HAS_COULOMB = 9  # 1 if the roller has Coulomb/static friction (stiction logic)
RI_SLIP_MODEL = 10  # SLIP_* code
RI_SLIDE = 11  # state index of the sliding distance, else -1
RI_ENERGY = 12  # state index of the frictional energy, else -1
RI_SFDR_TORQUE = 13  # stick_slip: 1 to drive the roller by the SFDR torque in slip
RI_WEB_SPEED = 14  # regularized: state index of the web speed over the roller, else -1
RI_BAND_BRAKE = 15  # 1 if a band brake (hanging-weight cloth) acts on the roller
RI_VARIABLE_COF = 16  # 1 if the capstan limits change along the run (air, slip-speed COF)
RI_FRICTION_BRAKE = 17  # 1 if a friction brake (a Coulomb torque following a schedule) acts on the roller
N_RI = 18

# --- roller float columns (rp) -----------------------------------------------
RP_RADIUS = 0  # fixed radius, or initial radius of a wound roll [m]
RP_INERTIA = 1  # constant part of the inertia [kg m^2]
RP_WOUND_COEF = 2  # (pi/2) rho w, wound-material inertia coefficient [kg/m^3 * m]
RP_CORE_RADIUS = 3  # [m]
RP_RADIUS_RATE = 4  # h / (2 pi), times -v/R (unwind) or +v/R (rewind) [m]
RP_VISCOUS = 5  # bearing B plus motor damping C_m [N m s/rad]
RP_COULOMB = 6  # running Coulomb torque [N m]
RP_STATIC = 7  # breakaway torque [N m]
RP_TORQUE_PER_AMP = 8  # K_m / GR [N m/A] at the roller shaft
RP_CURRENT_LIMIT = 9  # [A]
RP_KP = 10  # speed loop proportional gain [A/(m/s)]
RP_KI = 11  # speed loop integral gain [A/m]
RP_FEEDFORWARD = 12  # 1.0: add inertia feed-forward J a / R
RP_SPEED_RATIO = 13  # surface speed reference / line speed (draw)
RP_TRIM_KP = 14  # dancer trim [m/s per rad]
RP_TRIM_KI = 15  # dancer trim [m/s per rad s]
RP_TRIM_SETPOINT = 16  # dancer angle set point [rad]
RP_HOLD_TENSION = 17  # open-loop torque: tension to hold [N]; constant current: [A]
RP_ARM_IN = 18  # dancer: dL/dgamma of incoming span at gamma = 0 [m]
RP_ARM_OUT = 19  # dancer: dL/dgamma of outgoing span at gamma = 0 [m]
RP_ARM_INERTIA = 20  # J_p [kg m^2]
RP_PIVOT_DAMPING = 21  # C_p [N m s/rad]
RP_SPRING = 22  # K_p [N m/rad]
RP_LOADING = 23  # f_q [N m]
RP_GRAVITY = 24  # m_p g l_cg [N m]
RP_ANGLE_LIMIT = 25  # [rad]
RP_INV_INERTIA = 26  # 1 / RP_INERTIA, for rollers of constant inertia
RP_INV_TORQUE_PER_AMP = 27  # 1 / RP_TORQUE_PER_AMP (0 if no motor)
RP_MU_STATIC = 28  # web-roller coefficient of friction (static)
RP_MU_KINETIC = 29  # kinetic coefficient of friction
RP_WRAP = 30  # wrap angle theta [rad]
RP_CAPSTAN_STATIC = 31  # e^{mu_s theta}
RP_CAPSTAN_KINETIC = 32  # e^{mu_k theta}
RP_COS_IN = 33  # direction of travel of the incoming span (unit vector)
RP_SIN_IN = 34
RP_COS_OUT = 35  # direction of travel of the outgoing span
RP_SIN_OUT = 36
RP_BISECTOR_X = 37  # unit vector along the wrap bisector, (d_out - d_in) / |d_out - d_in|
RP_BISECTOR_Y = 38
RP_DP_P = 39  # Dwivedula-Pagilla p [-]
RP_DP_B = 40  # Dwivedula-Pagilla b [N s/m]
RP_REG_SPEED = 41  # regularized: velocity scale of the tanh [m/s]
RP_INV_ARC_MASS = 42  # regularized: 1 / mass of the web on the arc [1/kg]
RP_BRAKE_WEIGHT = 43  # band brake: hanging weight W of the window form [N] (the kernel reads the schedule, di/df)
RP_BRAKE_CAPSTAN = 44  # band brake: e^{mu_c theta_c}
RP_BRAKE_START = 45  # band brake window [s] (points form: 0)
RP_BRAKE_END = 46  # [s] (points form: 1e300)
RP_STRIBECK_SPEED = 47  # bearing Stribeck speed [rad/s]; 0: no Stribeck term
RP_COF_DECAY_SPEED = 48  # slip speed over which the COF falls from mu_s to mu_k [m/s]; 0: none
RP_AIR_FILM_COEF = 49  # air entrainment: h0 = coef (U / t)^(2/3); 0: no air entrainment
RP_ROUGHNESS = 50  # combined roughness sigma = sqrt(Rq_web^2 + Rq_roller^2) [m]; 0: perfectly smooth
RP_SHAFT_TORQUE = 51  # shaft-torque control: torque at the roller shaft [N m], + in the web direction
N_RP = 52

# --- span integer columns (si) -----------------------------------------------
SI_TENSION = 0  # state index of the tension
SI_DANCER_UP = 1  # roller index of the upstream roller if it is a dancer, else -1
SI_DANCER_DOWN = 2  # roller index of the downstream roller if it is a dancer, else -1
N_SI = 3

# --- span float columns (sp) -------------------------------------------------
SP_LENGTH = 0  # free length at dancer angle 0 [m]
SP_EA = 1  # axial stiffness [N]
SP_INV_EA = 2  # 1 / EA [1/N]
SP_INV_LENGTH = 3  # 1 / free length at dancer angle 0 [1/m]
N_SP = 4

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
N_GP = 10

# --- scheduled roller loads: one row per linear piece (di, df) ------------------
# Applied torque disturbances, and the profiles of brake levels: inside [start, end)
# a row contributes torque + rate (t - start) to its roller's load of kind DI_KIND.
LOAD_TORQUE = 0  # an applied torque (a disturbance), signed [N m]
LOAD_FRICTION_BRAKE = 1  # a friction brake's Coulomb torque level, >= 0 [N m]
LOAD_BAND_WEIGHT = 2  # a band brake's hanging weight, >= 0 [N]
DI_ROLLER = 0
DI_KIND = 1  # LOAD_* code
N_DI = 2
DF_TORQUE = 0  # the row's level at its start: [N m], [N] for a band weight; an applied torque is + in the web direction
DF_START = 1  # [s]
DF_END = 2  # [s]
DF_RATE = 3  # [N m/s], torque = torque + rate (t - start) inside the window
N_DF = 4

# --- per-roller outputs recorded at each save (ro) ---------------------------
RO_SPEED = 0  # surface speed [m/s]
RO_CURRENT = 1  # motor current [A]
RO_WEB_SPEED = 2  # web speed arriving on the roller, from the span it comes from (physics-notes 9) [m/s]
RO_RADIUS = 3  # [m]
RO_TORQUE = 4  # net torque on the roller excluding Coulomb friction [N m]
RO_STUCK = 5  # 1 while held by stiction
RO_SPEED_REF = 6  # speed-loop reference [m/s] (driven rollers)
RO_SIN_GAMMA = 7  # dancer: sin of the arm angle
RO_COS_GAMMA = 8  # dancer: cos of the arm angle
RO_FLUX = 9  # unstretched web flux through the roller [m/s]
RO_WEB_SPEED_OUT = 10  # web speed leaving the roller, into the span it goes to [m/s]
RO_SLIP_MODE = 11  # -1 web slower than roller, 0 stick, +1 web faster
RO_SLIP_VELOCITY = 12  # web speed arriving minus roller surface speed [m/s]
RO_CAPACITY = 13  # traction capacity R t_low (e^{mu_s theta} - 1) [N m]
RO_MARGIN = 14  # capacity minus the torque the web transmits, R |t_out - t_in| [N m]
RO_NORMAL_FORCE = 15  # resultant web force along the wrap bisector [N] (SFDR's F_n)
RO_LOAD_X = 16  # resultant web force on the roller, x [N] (load cell)
RO_LOAD_Y = 17  # y [N]
RO_FRICTION_FORCE = 18  # friction force between web and roller [N]
RO_TRI_C = 19  # work: tridiagonal solve of adjacent slipping rollers
RO_TRI_D = 20
RO_BRAKE_METER = 21  # band brake: force meter reading [N]
RO_CAPSTAN_NOW_STATIC = 22  # e^{mu_s,eff theta} now (variable-COF rollers)
RO_CAPSTAN_NOW_KINETIC = 23  # e^{mu_k,eff theta} now
RO_FILM = 24  # air film height h0 [m]
RO_MU_EFF = 25  # effective static COF after air entrainment [-]
RO_BRAKE_TORQUE = 26  # friction brake's torque level at the evaluation time [N m]
RO_BAND_WEIGHT = 27  # band brake's hanging weight at the evaluation time [N]
N_RO = 28

# --- per-span outputs (so) ----------------------------------------------------
SO_LENGTH = 0  # [m]
SO_LENGTH_RATE = 1  # [m/s]
SO_STRAIN = 2  # t / EA
N_SO = 3

# --- run status codes ----------------------------------------------------------
STATUS_OK = 0
STATUS_NOT_FINITE = 1
STATUS_RUNAWAY_TENSION = 2
STATUS_RUNAWAY_SPEED = 3
STATUS_SLACK = 4
STATUS_CORE_REACHED = 5
STATUS_DANCER_STOP = 6
