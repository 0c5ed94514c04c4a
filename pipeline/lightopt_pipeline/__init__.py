"""lightopt's batch pipeline: a TOML manifest of many scenes, seeds and
settings, run as separate processes on a Dask distributed cluster.

    python -m lightopt_pipeline submit manifest.toml [--scheduler ADDRESS] [--workers N]
"""
