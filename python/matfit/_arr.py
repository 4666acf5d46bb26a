"""Columns of numbers with numpy when it is installed, and without it.

The package needs only the standard library: a python3 without numpy (a
pyenv or venv interpreter) gets columns as array.array('d') and results as
lists of floats; with numpy they are numpy arrays.  Either way the values
reach the library as one contiguous block of doubles, and what a cast
would drop (a mask, imaginary parts, a second dimension) is refused."""
import array
import ctypes
import math
import numbers

try:
    import numpy as np
except ImportError:  # the plain interpreter: lists and array.array
    np = None

from . import _lib


def _refuse(name, key, what):
    raise TypeError("matfit: %s: column '%s' %s" % (name, key, what))


def column(name, key, values):
    """One column as contiguous doubles (numpy float64 array, or
    array.array('d')), a new object the caller owns; TypeError naming the
    column when it is not one column of real numbers."""
    if np is not None:
        if np.ma.isMaskedArray(values) and np.ma.getmaskarray(values).any():
            _refuse(name, key, "is a masked array with masked values; expected plain values "
                    "(drop the masked rows, or fill them, first)")
        a = np.asarray(np.ma.getdata(values) if np.ma.isMaskedArray(values) else values)
        if np.iscomplexobj(a):
            _refuse(name, key, "holds complex numbers; expected real values")
        if a.ndim != 1:
            _refuse(name, key, "has shape %s; expected one value per row (a 1-D array)"
                    % (a.shape,))
        try:
            return np.array(a, dtype=float)
        except (TypeError, ValueError) as e:
            _refuse(name, key, "is not numbers: %s" % e)
    if isinstance(values, (str, bytes)) or not hasattr(values, "__iter__"):
        _refuse(name, key, "is %s; expected a sequence of numbers" % type(values).__name__)
    out = array.array("d")
    for i, v in enumerate(values):
        if isinstance(v, complex):
            _refuse(name, key, "holds complex numbers; expected real values")
        if not isinstance(v, numbers.Real):
            _refuse(name, key, "value %d is %s, not a number (one value per row)"
                    % (i, type(v).__name__))
        out.append(float(v))
    return out


def pointer(a):
    """The address of a column's doubles, valid while `a` lives."""
    if np is not None and isinstance(a, np.ndarray):
        return a.ctypes.data_as(_lib.DP)
    if len(a) == 0:
        return ctypes.cast(None, _lib.DP)
    return ctypes.cast((ctypes.c_double * len(a)).from_buffer(a), _lib.DP)


def from_pointer(p, n):
    """A copy of n doubles at p: a numpy array, or a list of floats."""
    if np is not None:
        return np.ctypeslib.as_array(p, (n,)).copy()
    return [p[i] for i in range(n)]


def floats(values):
    """A list of numbers (None for a missing one) as a numpy array with NaN,
    or a list of floats with NaN."""
    v = [math.nan if x is None else float(x) for x in values]
    return np.array(v, dtype=float) if np is not None else v


def scalar_or_vector(x):
    """(the values of x as floats, whether x was one number)."""
    if np is not None:
        xs = np.atleast_1d(np.asarray(x, dtype=float))
        return [float(v) for v in xs.ravel()], np.ndim(x) == 0
    if isinstance(x, numbers.Real):
        return [float(x)], True
    return [float(v) for v in x], False


def scaled(values, factor):
    """values (a list, NaN for none) times factor, as floats() gives them."""
    return floats([None if v is None or math.isnan(v) else v * factor for v in values])
