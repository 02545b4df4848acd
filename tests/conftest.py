"""Test-suite settings: property tests draw the same cases on every run, so a
case that passes here passes in CI (the fuzzing benchmark draws fresh ones)."""

from hypothesis import settings

settings.register_profile("gollum", derandomize=True, deadline=None)
settings.load_profile("gollum")
