"""The built-in rigs: TOML rig files read by :func:`rubsim.config.loader.load_rig` by name."""
