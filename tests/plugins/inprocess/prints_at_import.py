"""A plugin module that prints when imported and when its hook is called."""

import ttcbench

print("hello from a plugin's import")


@ttcbench.hookimpl
def ttcbench_size_models():
    print("hello from a plugin's hook")
    return []
