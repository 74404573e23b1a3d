"""The `lemmo` command line: a thin layer over library calls."""
