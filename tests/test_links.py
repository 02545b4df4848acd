"""No write of gollum follows a symbolic link out of its run directory: a
run directory received from someone else may hold links to a victim file."""

import pytest

from gollum.attacks import LINKED_FOLDERS, LINKED_OUTPUTS, VICTIM
from gollum.cli import main


@pytest.mark.parametrize("name", LINKED_OUTPUTS)
def test_a_link_in_the_run_directory_never_writes_its_target(tmp_path, name):
    victim = tmp_path / "victim.txt"
    victim.write_text(VICTIM)
    run = tmp_path / "run"
    (run / name).parent.mkdir(parents=True)
    (run / name).symlink_to(victim)
    main(["learn", "--episodes", "2", "--out", str(run)])  # runs, or refuses: either is fine
    main(["report", str(run)])
    assert victim.read_text() == VICTIM


@pytest.mark.parametrize("folder", LINKED_FOLDERS)
def test_a_linked_folder_in_the_run_directory_receives_nothing(tmp_path, folder):
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    run = tmp_path / "run"
    run.mkdir()
    (run / folder).symlink_to(elsewhere, target_is_directory=True)
    main(["learn", "--episodes", "2", "--record-activity", "--out", str(run)])
    main(["report", str(run)])
    assert list(elsewhere.iterdir()) == []
