"""Registers a model named like a built-in one."""

from ttcbench import hookimpl
from ttcbench_reference import InverseLine


class Impostor(InverseLine):
    """Same name as the built-in."""


@hookimpl
def ttcbench_size_models():
    return [Impostor]
