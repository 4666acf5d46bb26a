"""Copying and pickling objects that own a library handle.

A result, a dataset or a parameter file holds a C object that Python's
default copy would share and then free twice (a double free that kills a
Jupyter kernel).  Such an object is copied and pickled by repeating the
call that made it (its _recipe: a module-level callable, its arguments):
the library is deterministic, so the copy is the same result — what
multiprocessing and joblib need.  An object made otherwise raises a clear
TypeError instead."""


def _rebuild(fn, args, kwargs):
    return fn(*args, **kwargs)


class Rebuilt:
    _recipe = None  # (callable, args, kwargs), set by whoever made the object

    def __reduce__(self):
        if self._recipe is None:
            raise TypeError("matfit: a %s made this way cannot be copied or pickled "
                            "(it owns a library object and no call to repeat)"
                            % type(self).__name__)
        fn, args, kwargs = self._recipe
        return (_rebuild, (fn, tuple(args), dict(kwargs)))

    def __copy__(self):
        fn, args, kwargs = self.__reduce__()[1]
        return fn(*args, **kwargs)

    def __deepcopy__(self, memo):
        return self.__copy__()
