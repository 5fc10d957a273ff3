"""The web-roller slip models, declared as one family: a scenario chooses one per roller
by name; the kernel switches on the code (kernel/slip.py). One module for the family
because each declaration is a few lines and their equations live in the kernel."""

from __future__ import annotations

from .spec import SlipModel, slots

_SFDR_TORQUE = slots(("RI_SFDR_TORQUE", "stick_slip: 1 to drive the roller by the SFDR torque in slip"),)

#: The work columns of the tridiagonal solve of adjacent slipping rollers (Whitworth, SFDR).
WORK = slots(
    ("RO_TRI_C", "work: tridiagonal solve of adjacent slipping rollers"),
    ("RO_TRI_D", ""),
)

NONE = SlipModel("none", 0, "SLIP_NONE", "adhesion")

WHITWORTH = SlipModel(
    "whitworth", 1, "SLIP_WHITWORTH", "criteria {12}, {13} on adhesion tensions, redistribution {14}, {15}",
    ro=WORK, states=("sliding distance", "friction energy"))

SFDR = SlipModel(
    "sfdr", 2, "SLIP_SFDR", "Whitworth tensions, roller driven by sliding friction {16}, {17}",
    ro=WORK, states=("sliding distance", "friction energy"))

STICK_SLIP = SlipModel(
    "stick_slip", 3, "SLIP_STICK_SLIP", "stick / slip+ / slip-, algebraic web flux (physics-notes 4)",
    ri=_SFDR_TORQUE, states=("sliding distance", "friction energy"))

DWIVEDULA_PAGILLA = SlipModel(
    "dwivedula_pagilla", 4, "SLIP_DWIVEDULA_PAGILLA", "slip web speed from {2}, entered at the static capstan limit",
    rp=slots(("RP_DP_P", "Dwivedula-Pagilla p [-]"), ("RP_DP_B", "Dwivedula-Pagilla b [N s/m]")),
    states=("sliding distance", "friction energy"))

REGULARIZED = SlipModel(
    "regularized", 5, "SLIP_REGULARIZED", "tanh-smoothed capstan traction on a web arc with mass (cross-check)",
    ri=slots(("RI_WEB_SPEED", "regularized: state index of the web speed over the roller, else -1"),),
    rp=slots(
        ("RP_REG_SPEED", "regularized: velocity scale of the tanh [m/s]"),
        ("RP_INV_ARC_MASS", "regularized: 1 / mass of the web on the arc [1/kg]"),
    ),
    states=("sliding distance", "friction energy", "web speed over roller"))

#: In the order of their codes.
ALL = (NONE, WHITWORTH, SFDR, STICK_SLIP, DWIVEDULA_PAGILLA, REGULARIZED)
