"""Registration faults: a hook that raises, and one returning a non-plugin."""

from ttcbench import hookimpl


@hookimpl
def ttcbench_size_models():
    raise RuntimeError("registration exploded")


@hookimpl
def ttcbench_segmenters():
    return [object]
