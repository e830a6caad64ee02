"""What the rendering scripts of Data/ share: their common arguments, the
plugin's loading and the setting of a filter's properties."""

import argparse
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def plugin_parser(description, default_input):
    """An argument parser with --plugin (the build tree's) and --input."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--plugin", default=os.path.join(
        ROOT, "build", "lib", "paraview-5.11", "plugins", "Schlieren", "Schlieren.so"))
    parser.add_argument("--input", default=default_input)
    return parser


def add_png_arguments(parser, folder):
    """--output and --schlieren-output, the two PNGs, by default in build/<folder>/."""
    parser.add_argument("--output", default=os.path.join(ROOT, "build", folder, "shadowgraph.png"),
                        help="the shadowgraph PNG")
    parser.add_argument("--schlieren-output",
                        default=os.path.join(ROOT, "build", folder, "schlieren.png"),
                        help="the schlieren PNG")


def add_knife_edge_arguments(parser, source_size):
    """--source-size and --cutoff of a knife-edge schlieren render."""
    parser.add_argument("--source-size", type=float, default=source_size,
                        help="schlieren: height of the slit's image on the knife edge, m")
    parser.add_argument("--cutoff", type=float, default=0.5,
                        help="schlieren: fraction of the slit's image the knife edge covers")


def load_plugin(path, script, how_to_build, namespace):
    """Loads the plugin into namespace, or exits naming the script and how to build it."""
    from paraview.simple import LoadPlugin
    if not os.path.exists(path):
        sys.exit("%s: no plugin at %s (%s)" % (script, path, how_to_build))
    LoadPlugin(path, ns=namespace)


def with_properties(proxy, properties):
    """proxy, with each of properties (name: value) set on it in turn."""
    for name, value in properties.items():
        setattr(proxy, name, value)
    return proxy
