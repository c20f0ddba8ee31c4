"""ctypes declarations of libliftvib's flat API (include/liftvib/api.h).

Only declarations live here: every computation is in the library. ctypes releases the GIL
for the duration of each call.
"""
import ctypes
import os

c_double, c_long, c_int, c_size_t, c_char_p, c_void_p = (
    ctypes.c_double, ctypes.c_long, ctypes.c_int, ctypes.c_size_t, ctypes.c_char_p,
    ctypes.c_void_p)


class LvError(ctypes.Structure):
    """lv_error of include/liftvib/status.h."""
    _fields_ = [("status", c_int), ("file", ctypes.c_char * 256), ("line", c_int),
                ("key", ctypes.c_char * 128), ("message", ctypes.c_char * 1024)]


def _library_path():
    env = os.environ.get("LIFTVIB_LIBRARY")
    if env:
        return env
    try:
        from ._paths import LIBRARY
    except ImportError:  # a copy of the sources without the generated file
        LIBRARY = None
    if LIBRARY and os.path.exists(LIBRARY):
        return LIBRARY
    return "libliftvib.so.0"  # the dynamic loader's search path


lib = ctypes.CDLL(_library_path())

_OUT = ctypes.POINTER(c_void_p)
_ERR = ctypes.POINTER(LvError)

_SIGNATURES = {
    # results
    "lv_api_result_columns": (c_size_t, [c_void_p]),
    "lv_api_result_rows": (c_size_t, [c_void_p]),
    "lv_api_result_name": (c_char_p, [c_void_p, c_size_t]),
    "lv_api_result_column": (ctypes.POINTER(c_double), [c_void_p, c_size_t]),
    "lv_api_result_json": (c_char_p, [c_void_p]),
    "lv_api_result_warnings": (c_size_t, [c_void_p]),
    "lv_api_result_warning": (c_char_p, [c_void_p, c_size_t]),
    "lv_api_result_free": (None, [c_void_p]),
    "lv_api_result_create": (c_void_p, [c_size_t, c_size_t]),
    "lv_api_result_set": (c_int, [c_void_p, c_size_t, c_char_p, ctypes.POINTER(c_double), _ERR]),
    "lv_api_read": (c_int, [c_char_p, c_char_p, c_char_p, _OUT, _ERR]),
    # installations
    "lv_api_installation_load": (c_void_p, [c_char_p, _ERR]),
    "lv_api_installation_parse": (c_void_p, [c_char_p, c_char_p, _ERR]),
    "lv_api_installation_default": (c_void_p, []),
    "lv_api_installation_free": (None, [c_void_p]),
    "lv_api_installation_warnings": (c_size_t, [c_void_p]),
    "lv_api_installation_warning": (c_char_p, [c_void_p, c_size_t]),
    "lv_api_installation_yaml": (c_void_p, [c_void_p, _ERR]),
    "lv_api_free": (None, [c_void_p]),
    # commands
    "lv_api_modes": (c_int, [c_void_p, c_double, c_double, c_char_p, c_long, c_long, c_double,
                             _OUT, _ERR]),
    "lv_api_sweep": (c_int, [c_void_p, c_char_p, c_double, c_double, c_long, c_char_p, c_long,
                             c_long, _OUT, _ERR]),
    "lv_api_simulate_with": (c_int, [c_void_p, c_char_p, c_long, c_long, c_double, c_double,
                                     c_long, c_char_p, c_int, c_int, c_double, _OUT, _ERR]),
    "lv_api_psd": (c_int, [c_void_p, c_char_p, c_char_p, c_char_p, c_double, c_char_p, c_long,
                           c_long, c_double, c_char_p, c_long, c_double, _OUT, _ERR]),
    "lv_api_spectrogram": (c_int, [c_void_p, c_char_p, c_char_p, c_char_p, c_double, c_char_p,
                                   c_long, c_double, c_long, c_double, c_char_p, c_long, _OUT,
                                   _ERR]),
    "lv_api_ride_with": (c_int, [c_void_p, c_char_p, c_char_p, c_char_p, c_char_p, c_char_p,
                                 c_char_p, c_int, c_double, c_double, _OUT, _ERR]),
    "lv_api_resonance": (c_int, [c_void_p, c_double, c_double, c_long, c_long, _OUT, _ERR]),
    "lv_status_str": (c_char_p, [c_int]),
}

for _name, (_res, _args) in _SIGNATURES.items():
    _f = getattr(lib, _name)
    _f.restype = _res
    _f.argtypes = _args

# As the command line does (cli/main.c): OpenBLAS on one thread. liftvib's LAPACK calls are
# small, worker threads only spin between them, and a threaded BLAS sums in another order:
# one thread gives the CLI's results to the last bit. The setting is the process's: numpy,
# when it uses the same OpenBLAS, then also runs its BLAS on one thread (docs/python.md).
try:
    lib.openblas_set_num_threads.argtypes = [c_int]
    lib.openblas_set_num_threads.restype = None
    lib.openblas_set_num_threads(1)
except AttributeError:  # another BLAS: nothing to set
    pass
