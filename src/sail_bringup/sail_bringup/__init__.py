"""sailbot bringup: the ``sailbot`` command line (launcher, engine, bags, analysis, experiments)."""

__version__ = "0.1.0"
