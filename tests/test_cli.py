"""The command line, at tiny budgets."""

from gollum.cli import main


def test_demo_writes_the_activity_figure(tmp_path):
    assert main(["demo", "--out", str(tmp_path)]) == 0
    png = tmp_path / "neural_activity.png"
    assert png.stat().st_size > 10_000
