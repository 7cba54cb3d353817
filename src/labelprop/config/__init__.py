"""Configuration: structured schemas for every config group and Hydra composition.

`compose_config(overrides)` returns the validated config as a plain dict; nothing else in
the library sees Hydra or OmegaConf objects. A module holds the schema of the config group of
its name (config.segnet the settings of nets.segnet, config.classes those of labelprop.classes):
the same concept, at the layer every stage reads its settings from.

The package itself imports nothing, so a job reading one schema does not load Hydra: import
each name from its module (`compose.compose_config`).
"""
