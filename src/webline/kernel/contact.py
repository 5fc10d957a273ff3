"""Constants of the web-roller contact that the kernel needs and the Python layer shares.

Plain Python (no numba), so that :mod:`webline.air` and the analyses can import them
without loading the compiler, and the kernel does not import the layers above it.
"""

#: Film height, in multiples of the combined roughness, at which traction is gone
#: (the OSU rule: full traction up to 1 sigma, none from 3 sigma; physics-notes 4).
TRACTION_LOST_AT = 3.0

__all__ = ["TRACTION_LOST_AT"]
