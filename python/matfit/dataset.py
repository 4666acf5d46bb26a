"""Raw files as datasets: read (a FORMATS.md file or an instrument export,
mapped onto the contract) or made from arrays."""
import ctypes
import os
from collections.abc import Mapping

from . import _arr, _lib, options as _opt
from ._lib import lib
from ._handle import Rebuilt

READ_OPTIONS = ("kind", "meta", "map", "delimiter", "decimal", "thousands", "encoding",
                "recipe", "meta_from", "segment", "no_sidecar", "skip_bad_rows", "max_bytes",
                "header_line", "data_line")


class ReadConfig(Rebuilt):
    """An mf_read_config from read(**options): kind, meta (a dict or a list
    of "key=value"), map (a dict NAME: HEADER or a list), delimiter,
    decimal, thousands, segment, no_sidecar, skip_bad_rows, max_bytes."""

    def __init__(self, **options):
        self._h = lib.mf_read_config_alloc()
        if not self._h:
            raise MemoryError("matfit: out of memory")
        for key, value in options.items():
            if value is None:
                continue
            if key not in READ_OPTIONS:
                raise TypeError("matfit: unknown reading option '%s' (there are: %s)"
                                % (key, ", ".join(READ_OPTIONS)))
            values = value
            if key in ("meta", "map", "meta_from"):
                if isinstance(value, Mapping):
                    values = ["%s=%s" % (k, _opt.text(v)) for k, v in value.items()]
                elif isinstance(value, str):
                    values = [value]
            else:
                values = [value]
            for v in values:
                if key in ("no_sidecar", "skip_bad_rows") and v is False:
                    continue
                err = _lib.Error()
                _lib.check(lib.mf_read_config_set(self._h, _lib.b(_opt.name(key)),
                                                  None if v is True else _lib.b(_opt.text(v)),
                                                  ctypes.byref(err)), err)

    @property
    def opts(self):
        return lib.mf_read_config_opts(self._h)

    def __del__(self):
        h, self._h = getattr(self, "_h", None), None
        if h:
            lib.mf_read_config_free(h)


def _arrays(kind, columns, meta, name):
    """A new mf_dataset handle (the caller's) from columns and metadata."""
    if not isinstance(columns, Mapping) and not hasattr(columns, "keys"):
        raise TypeError("matfit: columns must be a mapping of name to array (a dict, a "
                        "DataFrame)")
    names = [str(k) for k in columns.keys()]
    # one column of real numbers each, refused (TypeError naming it) when not
    arrays = [_arr.column(name, str(k), columns[k]) for k in columns.keys()]
    n = len(arrays[0]) if arrays else 0
    for k, a in zip(names, arrays):
        if len(a) != n:
            raise _lib.errors.InputError("%s: column '%s' has %d values, the first %d"
                                         % (name, k, len(a), n), file=name)
    metas = ["%s=%s" % (k, _opt.text(v)) for k, v in (meta or {}).items()]
    cm = (ctypes.c_char_p * max(len(metas), 1))(*[m.encode() for m in metas])
    cn = (ctypes.c_char_p * max(len(names), 1))(*[x.encode() for x in names])
    cc = (_lib.DP * max(len(arrays), 1))(*[_arr.pointer(a) for a in arrays])
    h = ctypes.c_void_p()
    err = _lib.Error()
    _lib.check(lib.mf_dataset_from_arrays(_lib.b(name), _lib.b(kind), cm, len(metas), cn, cc,
                                          len(arrays), n, ctypes.byref(h), ctypes.byref(err)),
               err, name)
    return h


class Dataset(Rebuilt):
    """One raw file (or arrays) as the contract has it.

    .path, .kind, .rows, .metadata (dict of strings), .columns (dict of
    numpy arrays, or array.array('d') without numpy; canonical names and units: temperature_C, heat_flow_mW,
    ...), .format and .segments (how an export was read), .info (the
    whole of `matfit info --json`).  ds["temperature_C"] is a column."""

    def __init__(self, handle, origin):
        self._h = handle
        self._origin = origin  # ("path", path, read options) or ("arrays", kind, cols, meta, name)
        self.info = _lib.take_json(lib.mf_dataset_describe(handle))
        self.path = self.info["file"]
        self.kind = self.info["test"]
        self.rows = self.info["rows"]
        self.metadata = dict(self.info["metadata"])
        src = self.info.get("source") or {}
        self.format = src.get("format", "contract (FORMATS.md v1)")
        self.segments = src.get("segments", [])
        self.columns = {}
        err = _lib.Error()
        for c in self.info["columns"]:
            if not c["read"]:
                continue
            p = lib.mf_dataset_column(handle, c["name"].encode(), ctypes.byref(err))
            if p:
                self.columns[c["name"]] = _arr.from_pointer(p, self.rows)

    def recipe(self) -> str:
        """The import recipe that reads this file as it was read here
        (matfit info --write-recipe): JSON text; read(path, recipe=FILE)
        with it saved reads the lab's next export the same way."""
        if self._origin[0] != "path":
            raise ValueError("matfit: a dataset made from arrays has no recipe")
        cfg = ReadConfig(**(self._origin[2] or {}))
        p = lib.mf_dataset_recipe(self._h, cfg.opts)
        if not p:
            raise MemoryError("matfit: out of memory")
        return _lib.take_text(p)

    def __getitem__(self, name):
        return self.columns[name]

    def keys(self):
        return self.columns.keys()

    def __repr__(self):
        return "<matfit.Dataset %s: test = %s, %d rows, columns %s>" % (
            self.path, self.kind, self.rows, ", ".join(self.columns))

    def _repr_html_(self):
        from . import svg
        rows = "".join("<tr><td>%s</td><td>%s</td></tr>" % (svg.esc(k), svg.esc(v))
                       for k, v in self.metadata.items())
        cols = "".join("<tr><td>%s</td><td>%.6g</td><td>%.6g</td></tr>"
                       % (svg.esc(k), v.min() if len(v) else float("nan"),
                          v.max() if len(v) else float("nan"))
                       for k, v in self.columns.items())
        return ("<div><b>%s</b>: test = %s, %d rows (%s)<table><tr><th>metadata</th>"
                "<th></th></tr>%s</table><table><tr><th>column</th><th>min</th><th>max</th>"
                "</tr>%s</table></div>" % (svg.esc(self.path), svg.esc(self.kind), self.rows,
                                           svg.esc(self.format), rows, cols))

    def _new_handle(self):
        """A fresh mf_dataset of the same data, for a fit set to own: the
        arrays again, or the file read again with the options it was read
        with (hashed as read, for the provenance)."""
        if self._origin[0] == "arrays":
            _, kind, cols, meta, name = self._origin
            return _arrays(kind, cols, meta, name)
        _, path, options = self._origin
        return _open(path, options, READ_SHA256)

    def __del__(self):
        h, self._h = getattr(self, "_h", None), None
        if h:
            lib.mf_dataset_free(h)


# mf_dataset_open's flag (include/matfit/import.h: MF_READ_SHA256)
READ_SHA256 = 1 << 9


def _open(path, options, flags=0):
    """A new mf_dataset handle (the caller's) of the file."""
    cfg = ReadConfig(**options)
    h = ctypes.c_void_p()
    err = _lib.Error()
    _lib.check(lib.mf_dataset_open(_lib.b(path), cfg.opts, flags, ctypes.byref(h),
                                   ctypes.byref(err)), err, path)
    return h


def read(path, **options):
    """Reads a raw file: a FORMATS.md contract file exactly, an instrument
    export by mapping it onto the contract.  options: kind, meta, map,
    delimiter, decimal, thousands, encoding, recipe, meta_from, segment,
    no_sidecar, max_bytes (the CLI's reading
    options).  Raises InputError (file, line, message) or MatfitIOError."""
    p = os.fspath(path)
    ds = Dataset(_open(p, options), ("path", p, options))
    ds._recipe = (read, (p,), options)
    return ds


def dataset(kind, columns, meta=None, name="<arrays>"):
    """A dataset from arrays, as if read from a contract file of test kind
    `kind`: columns maps canonical names (temperature_C, heat_flow_mW, ...)
    to arrays, meta the file's '# key = value' metadata (mass_mg, ...).
    The contract's checks apply; a message names `name` and the row."""
    # _arr.column refuses what a float cast would drop (a mask, imaginary parts)
    # or reshape; the copy is ours, so the caller's array may change after.
    cols = {str(k): _arr.column(name, str(k), columns[k]) for k in columns.keys()}
    meta = dict(meta or {})
    h = _arrays(kind, cols, meta, name)
    ds = Dataset(h, ("arrays", kind, cols, meta, name))
    ds._recipe = (dataset, (kind, cols, meta, name), {})
    return ds
