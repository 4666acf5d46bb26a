"""The package carries a shared library built for this machine: the wheel
is tagged for its platform (a distribution with "extension modules"), not
py3-none-any with an x86_64 library inside.  The rest is pyproject.toml."""
from setuptools import setup
from setuptools.dist import Distribution


class BinaryDistribution(Distribution):
    def has_ext_modules(self):
        return True


setup(distclass=BinaryDistribution)
