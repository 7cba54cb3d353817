"""Configuration: structured schemas for every config group and Hydra composition.

`compose_config(overrides)` returns the validated config as a plain dict; nothing else in
the library sees Hydra or OmegaConf objects. A module holds the schema of the config group of
its name (config.segnet the settings of nets.segnet, config.classes those of labelprop.classes):
the same concept, at the layer every stage reads its settings from.
"""

from labelprop.config.compose import ConfigError, compose_config, default_config_dir

__all__ = ["ConfigError", "compose_config", "default_config_dir"]
