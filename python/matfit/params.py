"""Parameter files: every quantity with its unit, uncertainty and
provenance (docs/PARAMS.md), read, evaluated and written by the library."""
import contextlib
import ctypes
import json
import math
import os

from . import _arr, _lib
from ._lib import lib


class Param:
    """One quantity: .name, .value (None for a function), .stderr (None
    where not estimated), .unit, .description, .method, .warnings; a
    function quantity (.form, .variable, .parameters, .range) is called:
    q(T) -> values, q.eval(T) -> (values, stderrs)."""

    def __init__(self, owner, name, doc):
        self._owner = owner
        self.name = name
        self.doc = doc
        self.unit = doc.get("unit", "")
        self.description = doc.get("description", "")
        self.method = doc.get("method", "")
        self.warnings = doc.get("warnings", [])
        fn = doc.get("function")
        self.is_function = fn is not None
        self.form = fn.get("form") if fn else None
        self.variable = fn.get("variable") if fn else None
        self.parameters = fn.get("parameters") if fn else None
        self.range = tuple(fn["range"]) if fn and fn.get("range") else None
        if fn:
            self.value, self.stderr = None, None
        else:
            self.value = doc.get("value")
            self.stderr = doc.get("stderr")

    def eval(self, x):
        """Values and standard errors at x (a number or an array)."""
        return self._owner.eval(self.name, x)

    def __call__(self, x):
        return self.eval(x)[0]

    def __repr__(self):
        if self.is_function:
            return "<Param %s: %s(%s) in %s>" % (self.name, self.form, self.variable, self.unit)
        se = "" if self.stderr is None else " +/- %.4g" % self.stderr
        return "<Param %s = %.6g%s %s>" % (self.name, self.value, se, self.unit)


class ParamSet:
    """A parameter file: ps["tg_dsc"] is a Param, iteration gives the names;
    .save(path) writes it (atomically) byte for byte as the CLI does;
    .to_dict() is its JSON."""

    def __init__(self, handle):
        self._h = handle

    @classmethod
    def _new(cls, material="", batch=""):
        h = lib.mf_params_alloc(_lib.b(material), _lib.b(batch))
        if not h:
            raise MemoryError("matfit: out of memory")
        return cls(h)

    @classmethod
    def _parse(cls, text, name="<params>"):
        h = ctypes.c_void_p()
        err = _lib.Error()
        raw = text.encode()
        _lib.check(lib.mf_params_parse(_lib.b(name), raw, len(raw), ctypes.byref(h),
                                       ctypes.byref(err)), err, name)
        return cls(h)

    def dumps(self):
        return _lib.take_text(lib.mf_params_dumps(self._h))

    # copied and pickled as its text (it is a document; matfit/_handle.py)
    def __reduce__(self):
        return (ParamSet._parse, (self.dumps(),))

    def __copy__(self):
        return ParamSet._parse(self.dumps())

    def __deepcopy__(self, memo):
        return self.__copy__()

    def to_dict(self):
        return json.loads(self.dumps())

    def set(self, *assignments: str, source: str) -> "ParamSet":
        """A new ParamSet with measured values given as `matfit params --set`
        takes them ("bond_strength=0.3 MPa", "k=0.21+-0.01 W/(m*K)"), each
        converted to the unit the file keeps it in, with its method and
        provenance "given: source"; this one is unchanged.  InputError for
        a malformed assignment, a unit of another dimension or an
        impossible value; an implausible one is kept, with its warning on
        the quantity (.warnings)."""
        new = ParamSet._parse(self.dumps())
        err = _lib.Error()
        for a in assignments:
            _lib.check(lib.mf_params_set_text(new._h, _lib.b(a), _lib.b(source),
                                              ctypes.byref(err)), err)
        return new

    def _quantities(self):
        return self.to_dict().get("quantities", {})

    def __getitem__(self, name):
        q = self._quantities()
        if name not in q:
            raise KeyError(name)
        return Param(self, name, q[name])

    def __contains__(self, name):
        return name in self._quantities()

    def __iter__(self):
        return iter(self._quantities())

    def __len__(self):
        return len(self._quantities())

    def keys(self):
        return list(self._quantities())

    def items(self):
        return [(k, self[k]) for k in self]

    def eval(self, name, x):
        """The quantity at x (number or array): (values, standard errors);
        warns (UserWarning) where x lies beyond the fitted range."""
        xs, one = _arr.scalar_or_vector(x)
        y, se = [], []
        out = ctypes.c_int(0)
        beyond = False
        err = _lib.Error()
        for v in xs:
            yy, ss = ctypes.c_double(), ctypes.c_double()
            _lib.check(lib.mf_params_eval(self._h, _lib.b(name), v, ctypes.byref(yy),
                                          ctypes.byref(ss), ctypes.byref(out),
                                          ctypes.byref(err)), err)
            y.append(yy.value)
            se.append(ss.value if math.isfinite(ss.value) else None)
            beyond |= bool(out.value)
        if beyond:
            import warnings
            warnings.warn("matfit: %s evaluated beyond the range it was fitted on" % name)
        if one:
            return y[0], se[0]
        return _arr.floats(y), _arr.floats(se)

    @staticmethod
    @contextlib.contextmanager
    def locked(path):
        """The parameter file's update lock, as the CLI takes it for
        --write-params and params --set: with ParamSet.locked(path): read,
        add, save — another writer (a CLI run, another process) waits."""
        fd = lib.mf_params_lock(_lib.b(os.fspath(path)))
        try:
            yield
        finally:
            lib.mf_params_unlock(fd)

    def save(self, path):
        """Writes the file (a temporary file renamed: never half-written)."""
        err = _lib.Error()
        p = os.fspath(path)
        _lib.check(lib.mf_params_write(self._h, _lib.b(p), ctypes.byref(err)), err, p)

    def __repr__(self):
        d = self.to_dict()
        return "<matfit.ParamSet %s/%s: %s>" % (d.get("material", ""), d.get("batch", ""),
                                                ", ".join(self))

    def _repr_html_(self):
        from . import svg
        return svg.params_table([self[k] for k in self])

    def __del__(self):
        h, self._h = getattr(self, "_h", None), None
        if h:
            lib.mf_params_free(h)


def load_params(path):
    """Reads and validates a parameter file."""
    h = ctypes.c_void_p()
    err = _lib.Error()
    p = os.fspath(path)
    _lib.check(lib.mf_params_read(_lib.b(p), ctypes.byref(h), ctypes.byref(err)), err, p)
    return ParamSet(h)


def as_params(p):
    """A ParamSet from a ParamSet or a path."""
    return p if isinstance(p, ParamSet) else load_params(p)
