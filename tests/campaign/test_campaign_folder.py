"""The campaign's folder: created atomically, resumed only for its own campaign, locked."""

import json

import pytest

from exobench.campaign.campaign_folder import CAMPAIGN_MARKER, POINT_FILE, CampaignFolder
from exobench.campaign.config import CampaignConfig, resolve_points
from exobench.campaign.point_archive import pack_folder, unpack_folder
from exobench.errors import RunDirectoryError
from exobench.io.run_directory import MARKER


def _config(seeds=(1, 2)):
    return CampaignConfig.model_validate(
        {"axes": [{"name": "seed", "path": "sim.noise.seed", "values": list(seeds)}]}
    )


def _result(tmp_path):
    run = tmp_path / "run"
    (run / "conditions" / "lift").mkdir(parents=True)
    (run / MARKER).write_text("{}")
    (run / "summary.json").write_text('{"verdict": "ok"}')
    (run / "conditions" / "lift" / "assist.csv").write_bytes(b"time_s,a\n0,1\n")
    return {
        "archive": pack_folder(run),
        "host": "h",
        "node": "n",
        "pid": 1,
        "wall_s": 1.0,
        "peak_rss_MiB": 100.0,
    }


def test_a_point_appears_whole_and_leftovers_go_on_resume(tmp_path):
    config = _config()
    point = resolve_points(config)[0]
    folder = CampaignFolder(tmp_path / "c", config)
    with folder.opened():
        assert (tmp_path / "c" / CAMPAIGN_MARKER).is_file()
        assert not folder.finished(point.id)
        folder.write_point(point, _result(tmp_path), run=1)
        assert folder.finished(point.id)
        assert (folder.point_dir(point.id) / "conditions/lift/assist.csv").read_bytes() == (
            b"time_s,a\n0,1\n"
        )
        facts = json.loads((folder.point_dir(point.id) / POINT_FILE).read_text())
        assert facts["id"] == point.id and facts["labels"] == {"seed": "1"}
        # What a driver killed while unpacking leaves behind.
        (folder.points_dir / f".{point.id}.partial-x").mkdir()
    with folder.opened():
        assert [p.name for p in folder.points_dir.iterdir()] == [point.id]


def test_only_its_own_campaign_resumes_a_folder(tmp_path):
    with CampaignFolder(tmp_path / "c", _config()).opened():
        pass
    with (
        pytest.raises(RunDirectoryError, match="holds another campaign"),
        CampaignFolder(tmp_path / "c", _config(seeds=(1, 3))).opened(),
    ):
        pass
    with CampaignFolder(tmp_path / "c", _config(seeds=(1, 3))).opened(overwrite=True) as folder:
        assert "3" in (folder.root / "campaign.yaml").read_text()
    (tmp_path / "mine").mkdir()
    for overwrite in (False, True):
        with (
            pytest.raises(RunDirectoryError, match=r"not a campaign folder|not one"),
            CampaignFolder(tmp_path / "mine", _config()).opened(overwrite=overwrite),
        ):
            pass


def test_one_driver_at_a_time(tmp_path):
    with (
        CampaignFolder(tmp_path / "c", _config()).opened(),
        pytest.raises(RunDirectoryError, match="another exobench campaign is running"),
        CampaignFolder(tmp_path / "c", _config()).opened(),
    ):
        pass


def test_an_archive_cannot_write_outside_its_folder(tmp_path):
    import io
    import tarfile

    buffer = io.BytesIO()
    with tarfile.open(fileobj=buffer, mode="w") as archive:
        data = b"x"
        info = tarfile.TarInfo("../escape.txt")
        info.size = len(data)
        archive.addfile(info, io.BytesIO(data))
    (tmp_path / "into").mkdir()
    with pytest.raises(RunDirectoryError, match="could not be unpacked"):
        unpack_folder(buffer.getvalue(), tmp_path / "into")
    assert not (tmp_path / "escape.txt").exists()
    with pytest.raises(RunDirectoryError):
        unpack_folder(b"not a tar archive", tmp_path / "into")
