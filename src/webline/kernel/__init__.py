"""The compiled engine: flat arrays in, time series out (numba).

Nothing here knows about element objects; :mod:`webline.compile` flattens a line and
a scenario into the arrays these functions read. With ``NUMBA_DISABLE_JIT=1`` every
function runs as plain Python and gives the same numbers. The compiled modules take
numba from :mod:`webline.kernel.jit`, which names their cache folders by the layout
first.
"""
