"""The package's version (hapamp_sim.__version__), here so that every layer can name it without importing the
root package, which is the API layer (docs/architecture.md, "Layers")."""
__version__ = "0.1.0"
