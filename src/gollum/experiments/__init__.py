"""The paper's experiments: presets, runner, aggregate results."""
