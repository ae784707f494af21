"""The package version, as in pyproject.toml (the bottom layer: anything may import it)."""

__version__ = "0.1.0"
