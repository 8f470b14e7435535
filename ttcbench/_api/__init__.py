"""The plugin API: value types, interfaces, parameters, hooks, discovery, contract."""
