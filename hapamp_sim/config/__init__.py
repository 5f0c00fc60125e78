"""Configuration: the key schema, YAML reading, the scenario and sweep loaders (light: no numpy or MuJoCo)."""
