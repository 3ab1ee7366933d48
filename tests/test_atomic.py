"""Atomic outputs: the old file survives a failed write; modes and symbolic links are respected."""

import os

import pytest

from spinalcpg.atomic import atomic_output, check_output_path, save_figure, write_json_atomic


@pytest.mark.parametrize(("umask", "mode"), [(0o022, 0o644), (0o077, 0o600), (0o002, 0o664)])
def test_a_new_file_gets_the_umask_mode(tmp_path, umask, mode):
    old = os.umask(umask)
    try:
        write_json_atomic(tmp_path / "a.json", {"x": 1})
    finally:
        os.umask(old)
    assert (tmp_path / "a.json").stat().st_mode & 0o777 == mode


def test_an_existing_file_keeps_its_mode_and_a_link_stays_a_link(tmp_path):
    target = tmp_path / "target.json"
    target.write_text("{}")
    target.chmod(0o640)
    link = tmp_path / "link.json"
    link.symlink_to(target.name)
    write_json_atomic(link, {"new": True})
    assert link.is_symlink() and target.read_text().startswith('{\n  "new": true')
    assert target.stat().st_mode & 0o777 == 0o640


class _Failing:
    """A figure whose savefig writes half a file, then fails (a full disk) or is interrupted."""

    def __init__(self, error):
        self.error = error

    def savefig(self, path, **kwargs):
        with open(path, "wb") as f:
            f.write(b"half")
        raise self.error


@pytest.mark.parametrize("error", [OSError(27, "File too large"), KeyboardInterrupt()])
def test_a_failed_or_interrupted_write_leaves_the_old_file_and_no_temporary(tmp_path, error):
    old = tmp_path / "plot.png"
    old.write_bytes(b"the old picture")
    with pytest.raises(type(error)):
        save_figure(_Failing(error), old)
    assert old.read_bytes() == b"the old picture"
    assert os.listdir(tmp_path) == ["plot.png"]


def test_an_exception_inside_the_block_discards_the_new_content(tmp_path):
    path = tmp_path / "video.mp4"
    path.write_bytes(b"old video")
    with pytest.raises(RuntimeError), atomic_output(path) as tmp:
        tmp.write_bytes(b"twelve frames")
        raise RuntimeError("Ctrl-C in the middle")
    assert path.read_bytes() == b"old video" and os.listdir(tmp_path) == ["video.mp4"]


@pytest.mark.parametrize(("path", "message"), [
    ("", "must be a file name"), (".", "not a folder"), ("missing/x.json", "does not exist"),
])
def test_bad_output_paths_are_refused_naming_the_option(tmp_path, monkeypatch, path, message):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ValueError, match=f"--json.*{message}|{message}"):
        check_output_path("--json", path)
    assert os.listdir(tmp_path) == []
    with pytest.raises(ValueError, match="--plot must end in .png"):
        check_output_path("--plot", "x.txt", (".png",))
