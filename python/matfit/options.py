"""Keyword arguments as the library's option texts: the CLI's names with
'_' for '-' (filler_fraction= for --filler-fraction), values as the CLI
writes them."""
import os


def name(key):
    return key.replace("_", "-")


def text(value):
    """The CLI's text of a value: True "1", False "0", a pair "A:B", a list
    "a,b,c", a path as it is."""
    if value is True:
        return "1"
    if value is False:
        return "0"
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    if isinstance(value, (tuple, list)):
        return ",".join(text(v) for v in value)
    if isinstance(value, float):
        return repr(value)
    return str(value)


def pair(value):
    """A range option (tg_before=(40, 50)) as "A:B"."""
    if isinstance(value, (tuple, list)) and len(value) == 2:
        return "%r:%r" % (float(value[0]), float(value[1]))
    return text(value)
