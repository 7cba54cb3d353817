"""labelprop: semantic label propagation and semantic mapping for RGB-D video."""

__version__ = "0.1.0"
