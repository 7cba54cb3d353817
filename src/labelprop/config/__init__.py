"""Configuration: structured schemas for every config group and Hydra composition.

`compose_config(overrides)` returns the validated config as a plain dict; nothing else in
the library sees Hydra or OmegaConf objects.
"""

from labelprop.config.compose import ConfigError, compose_config, default_config_dir

__all__ = ["ConfigError", "compose_config", "default_config_dir"]
