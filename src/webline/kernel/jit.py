"""numba for the kernel, with webline's cache locator registered before any kernel
function is decorated (:func:`webline.kernel.cache_key.use_layout_cache`: the cache
folders are named by the layout). Every compiled kernel module takes numba from here;
the kernel's plain-Python modules (layout, profile_shape, load_window) do not, so that
reading a speed profile or the layout imports no compiler.
"""

import numba

from .cache_key import use_layout_cache

use_layout_cache()

__all__ = ["numba"]
