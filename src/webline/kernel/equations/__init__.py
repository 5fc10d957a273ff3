"""The line's equations, once: scalar numba functions (scalars in, scalars out).

One module per element: :mod:`.span` (strain, length, flux, tension rate), :mod:`.roller`
(shaft torque, inertia, wound radius), :mod:`.dancer` (arm), :mod:`.controls` (drive
currents), :mod:`.modes` (the stick/slip and stiction rules). The general kernel
(:mod:`webline.kernel.rhs`, :mod:`webline.kernel.integrate`) calls them on values read
from its arrays; the generated kernel (:mod:`webline.kernel.specialise`) emits calls to
the same functions on its scalar locals. The two paths then compute the same
floating-point operations by construction (tests/test_specialised_kernel.py checks
that they agree bit for bit).

No array indexing inside: what a function reads is its arguments. Small enough for
LLVM to inline at every call site (numba links a callee's code into its caller's
module), so they carry no ``inline="always"``: that would re-type them at every call
site and lengthen the cold compile.
"""
