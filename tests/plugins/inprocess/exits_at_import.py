"""A plugin module that ends the interpreter when imported."""

import sys

sys.exit("this plugin refuses to load")
