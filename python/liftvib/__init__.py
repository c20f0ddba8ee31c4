"""liftvib: vertical vibration of traction lifts, from Python (docs/python.md).

A thin layer over the shared library libliftvib: every function calls the library function
the command line uses and converts its results: columns (named as in the command's CSV)
become numpy arrays, the JSON summary (what the command's --json prints) a dict.

    import liftvib
    inst = liftvib.default()                       # or liftvib.load("lift.yaml") / a dict
    modes = liftvib.modes(inst, car_rope=6.6)      # the list of `modes --json`
    cols, summary = liftvib.simulate(inst)         # numpy arrays by CSV name, the summary
    f, _ = liftvib.psd(cols, column="a_car")

Every failure raises liftvib.Error with the attributes file, line, key, message and status.
"""
import ctypes
import json
import math
import os
import warnings

import numpy as np

from ._lib import LvError, lib

__all__ = ["Error", "Warning", "Installation", "load", "default", "modes", "sweep",
           "simulate", "read", "psd", "spectrogram", "ride", "resonance"]

_STATUS = {1: "input", 2: "numeric", 3: "nomem", 4: "io"}


class Error(Exception):
    """A failure of a liftvib call: the lv_error the library filled.

    file, line, key: where bad input was found ("" / 0 when not known); message: the
    sentence the command line prints; status: "input" (CLI exit code 2), "numeric",
    "nomem" or "io" (exit code 1).
    """

    def __init__(self, message, file="", line=0, key="", status="input"):
        super().__init__(message)
        self.message, self.file, self.line, self.key, self.status = (
            message, file, line, key, status)


class Warning(UserWarning):  # noqa: A001 (liftvib.Warning, as the CLI's warnings)
    """A warning of the library (the command line prints these to stderr)."""


def _raise(st, err):
    def text(b):
        return b.decode("utf-8", "replace")
    message = text(err.message) or text(lib.lv_status_str(st))
    raise Error(message, text(err.file), int(err.line), text(err.key), _STATUS.get(st, "input"))


def _check(st, err):
    if st != 0:
        _raise(st, err)


def _s(x):
    """A string option: None stays NULL (the library's default)."""
    if x is None:
        return None
    return os.fspath(x).encode("utf-8")


def _num(x, default):
    return default if x is None else float(x)


def _int(x, default):
    return default if x is None else int(x)


class _Result:
    """Owns one lv_api_result while it is converted."""

    def __init__(self):
        self.ptr = ctypes.c_void_p()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        lib.lv_api_result_free(self.ptr)

    def columns(self):
        r = self.ptr
        n = lib.lv_api_result_rows(r)
        out = {}
        for j in range(lib.lv_api_result_columns(r)):
            name = lib.lv_api_result_name(r, j).decode("utf-8")
            col = lib.lv_api_result_column(r, j)
            out[name] = np.ctypeslib.as_array(col, shape=(n,)).copy() if n else np.zeros(0)
        return out

    def summary(self):
        text = lib.lv_api_result_json(self.ptr)
        return None if text is None else json.loads(text.decode("utf-8"))

    def warn(self):
        for i in range(lib.lv_api_result_warnings(self.ptr)):
            warnings.warn(lib.lv_api_result_warning(self.ptr, i).decode("utf-8"), Warning,
                          stacklevel=3)


class Installation:
    """A loaded, validated installation (load, default). `name` the file or "<dict>"."""

    def __init__(self, handle, name):
        if not handle:
            raise Error("out of memory", status="nomem")
        self._h = ctypes.c_void_p(handle)
        self.name = name
        self.warnings = [lib.lv_api_installation_warning(self._h, i).decode("utf-8")
                         for i in range(lib.lv_api_installation_warnings(self._h))]
        for w in self.warnings:
            warnings.warn(w, Warning, stacklevel=3)

    def __del__(self):
        h = getattr(self, "_h", None)
        if h and lib is not None:  # at interpreter exit the module may be gone already
            lib.lv_api_installation_free(h)
            self._h = None

    def yaml(self):
        """The installation as YAML in the keys of the installation file."""
        err = LvError()
        p = lib.lv_api_installation_yaml(self._h, ctypes.byref(err))
        if not p:
            _raise(err.status or 3, err)
        try:
            return ctypes.string_at(p).decode("utf-8")
        finally:
            lib.lv_api_free(p)

    def __repr__(self):
        return "liftvib.Installation(%r)" % self.name


def load(source):
    """An installation from a YAML file (a path) or from a dict with the file's keys."""
    err = LvError()
    if isinstance(source, dict):
        try:  # YAML reads JSON; numpy scalars as Python numbers
            text = json.dumps(source, allow_nan=False,
                              default=lambda o: o.item() if hasattr(o, "item") else str(o))
        except ValueError as e:
            raise Error("the dict cannot be written as JSON: %s" % e, file="<dict>") from None
        h = lib.lv_api_installation_parse(text.encode("utf-8"), b"<dict>", ctypes.byref(err))
        name = "<dict>"
    else:
        name = os.fspath(source)
        h = lib.lv_api_installation_load(_s(name), ctypes.byref(err))
    if not h:
        _raise(err.status or 1, err)
    return Installation(h, name)


def default():
    """The built-in default: the reference thesis's 1:1 laboratory rig."""
    return Installation(lib.lv_api_installation_default(), "<default>")


def _inst(inst):
    if not isinstance(inst, Installation):
        raise Error("expected a liftvib.Installation (liftvib.load or liftvib.default), got %s"
                    % type(inst).__name__, key="inst")
    return inst._h


def modes(inst, car_rope=None, counterweight_rope=None, model="dpm", count=6, lpm_masses=None,
          fmax=None, full=False):
    """Natural frequencies and mode shapes at one position (liftvib modes).

    Exactly one of car_rope, counterweight_rope (m). model "dpm", "lpm" or "fe"; lpm_masses
    the discrete models' resolution (None: lpm 1, fe 20); count modes, or count=None with
    fmax (Hz): every mode up to fmax. Returns the list "modes" of `modes --json` (full=True:
    the whole object).
    """
    err = LvError()
    with _Result() as r:
        _check(lib.lv_api_modes(_inst(inst), _num(car_rope, math.nan),
                                _num(counterweight_rope, math.nan), _s(model),
                                _int(lpm_masses, -1), _int(count, 0), _num(fmax, 0.0),
                                ctypes.byref(r.ptr), ctypes.byref(err)), err)
        s = r.summary()
    return s if full else s["modes"]


def sweep(inst, from_=None, to=None, points=200, by="car-rope", models=("dpm", "lpm"),
          count=6, lpm_masses=None):
    """Natural frequencies over the travel (liftvib sweep): the columns of its CSV.

    from_, to: rope lengths of the rope `by` ("car-rope" or "counterweight-rope"; None: the
    installation's travel); models a sequence of "dpm", "lpm", "fe".
    """
    if isinstance(models, str):
        models = [models]
    err = LvError()
    with _Result() as r:
        _check(lib.lv_api_sweep(_inst(inst), _s(by), _num(from_, math.nan), _num(to, math.nan),
                                _int(points, 0), _s(",".join(models)), _int(lpm_masses, -1),
                                _int(count, 0), ctypes.byref(r.ptr), ctypes.byref(err)), err)
        return r.columns()


def simulate(inst, model="lpm", lpm_masses=None, modes=None, rate=None, rtol=None,
             bdf_order=None, integrator=None, ripple=True, modal_damping=True, duration=None):
    """The travel of the installation (liftvib simulate): (columns, summary).

    columns: numpy arrays by the CSV's column names (t, car_rope, ..., a_car, ...); summary:
    the dict `simulate --json` prints. Options as the command's (None: its default):
    model "lpm" or "dpm", lpm_masses N, modes n (dpm), rate Hz, rtol, bdf_order,
    integrator ("bdf", "bdf-structured", "bdf-gmres", "erk"), ripple, modal_damping,
    duration s.
    """
    err = LvError()
    with _Result() as r:
        _check(lib.lv_api_simulate_with(_inst(inst), _s(model), _int(lpm_masses, -1),
                                        _int(modes, -1), _num(rate, 0.0), _num(rtol, 0.0),
                                        _int(bdf_order, 0), _s(integrator), int(bool(ripple)),
                                        int(bool(modal_damping)), _num(duration, 0.0),
                                        ctypes.byref(r.ptr), ctypes.byref(err)), err)
        r.warn()
        return r.columns(), r.summary()


def resonance(inst, margin=None, fmax=None, points=None, closest=None):
    """The resonance (Campbell) map of the reference travel (liftvib resonance):
    (columns of --mat, the dict of --json; closest=K adds the closest approaches)."""
    err = LvError()
    with _Result() as r:
        _check(lib.lv_api_resonance(_inst(inst), _num(margin, -1.0), _num(fmax, 0.0),
                                    _int(points, 0), _int(closest, 0), ctypes.byref(r.ptr),
                                    ctypes.byref(err)), err)
        return r.columns(), r.summary()


class _Table:
    """The library's input table for a path (read as the commands read recordings) or a
    mapping of equally long 1-d arrays."""

    def __init__(self, source, time_column, time_unit=None):
        self.r = _Result()
        err = LvError()
        if isinstance(source, dict):
            self.file = None
            try:
                arrays = {str(k): np.ascontiguousarray(v, dtype=np.float64)
                          for k, v in source.items()}
            except (TypeError, ValueError) as e:
                raise Error("the columns must be numeric arrays: %s" % e, key="columns") from None
            lengths = {a.shape for a in arrays.values()}
            if len(lengths) > 1 or any(len(s) != 1 for s in lengths):
                raise Error("the columns must be 1-d arrays of one length", key="columns")
            n = next(iter(lengths))[0] if arrays else 0
            self.r.ptr = ctypes.c_void_p(lib.lv_api_result_create(len(arrays), n))
            if not self.r.ptr:
                raise Error("out of memory", status="nomem")
            for j, (name, a) in enumerate(arrays.items()):
                p = a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
                st = lib.lv_api_result_set(self.r.ptr, j, name.encode("utf-8"), p,
                                           ctypes.byref(err))
                if st:
                    self.close()
                    _raise(st, err)
        else:
            self.file = os.fspath(source)
            st = lib.lv_api_read(_s(self.file), _s(time_column), _s(time_unit),
                                 ctypes.byref(self.r.ptr), ctypes.byref(err))
            _check(st, err)
            self.r.warn()

    def close(self):
        self.r.__exit__()
        self.r.ptr = ctypes.c_void_p()


def _analysis(source, time_column, time_unit, call):
    table = _Table(source, time_column, time_unit)
    try:
        err = LvError()
        with _Result() as r:
            _check(call(table.r.ptr, _s(table.file), ctypes.byref(r.ptr), ctypes.byref(err)), err)
            r.warn()
            return r.columns(), r.summary()
    finally:
        table.close()


def read(path, time_column="t", time_unit=None):
    """A recording (CSV, UFF 58, MAT) as the analysis commands read it: a dict of numpy
    arrays in SI units (the time column in s; time_unit "ms", ... when the file does not
    say)."""
    table = _Table(path, time_column, time_unit)
    try:
        return table.r.columns()
    finally:
        table.close()


def psd(source, column, time_column="t", fs=None, method="welch", order=None, segment=None,
        overlap=None, window=None, nfft=None, fmax=None, time_unit=None):
    """Power spectral density of one column (liftvib psd): ({f, psd, psd_db}, settings).

    source: a recording's path or a dict of arrays (e.g. simulate's columns); time from
    time_column, uniformly sampled, or fs (Hz). Options as the command's.
    """
    return _analysis(source, time_column, time_unit, lambda t, f, out, err: lib.lv_api_psd(
        t, f, _s(column), _s(time_column), _num(fs, 0.0), _s(method), _int(order, 0),
        _int(segment, 0), _num(overlap, -1.0), _s(window), _int(nfft, 0), _num(fmax, 0.0),
        out, err))


def spectrogram(source, column, time_column="t", fs=None, method="burg", block=None,
                overlap=None, order=None, fmax=None, window=None, nfft=None, time_unit=None):
    """Time-frequency PSD of one column (liftvib spectrogram): (columns t, f, psd, psd_db in
    the CSV's long form, settings with n_times and n_frequencies).

    psd.reshape(n_times, n_frequencies) gives the grid, a row per block."""
    return _analysis(source, time_column, time_unit, lambda t, f, out, err: lib.lv_api_spectrogram(
        t, f, _s(column), _s(time_column), _num(fs, 0.0), _s(method), _int(block, 0),
        _num(overlap, -1.0), _int(order, 0), _num(fmax, 0.0), _s(window), _int(nfft, 0),
        out, err))


def ride(source, column="a_car", time_column="t", vertical_column=None, units="m/s2", axis="z",
         remove_offset=True, constant_fraction=None, hysteresis=None, time_unit=None):
    """ISO 18738-1 ride quality of one travel (liftvib ride): (columns t, weighted, acc_lp,
    jerk, speed: the evaluated signals, the dict `ride --json` prints)."""
    return _analysis(source, time_column, time_unit, lambda t, f, out, err: lib.lv_api_ride_with(
        t, f, _s(column), _s(time_column), _s(vertical_column), _s(units), _s(axis),
        int(bool(remove_offset)), _num(constant_fraction, -1.0), _num(hysteresis, -1.0),
        out, err))
