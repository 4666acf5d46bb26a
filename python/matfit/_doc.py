"""What every result of the package shares: the library's JSON document
behind it, its keys as attributes."""
import copy


class Document:
    """A result over a library document (self._doc): .to_dict() a copy of
    it, its keys as attributes (lists of numbers as given; subclasses may
    turn them into arrays)."""

    def to_dict(self):
        return copy.deepcopy(self._doc)

    def __getattr__(self, name):
        doc = self.__dict__.get("_doc")
        if doc is not None and name in doc:
            return self._value(doc[name])
        raise AttributeError(name)

    def _value(self, v):
        return v

    def __dir__(self):
        return sorted(set(super().__dir__()) | set(self.__dict__.get("_doc") or {}))


class TextDocument(Document):
    """A Document with the library's text report beside it: .report() and
    str() give the text."""

    def __init__(self, doc, text):
        self._doc = doc
        self._text = text

    def report(self):
        return self._text

    def __str__(self):
        return self._text
