"""Sweep files may say ``kind = "sweep"`` like every other configuration file; the run loader
recognises a sweep file (with or without ``kind``) and points to ``geoswim sweep``."""

from __future__ import annotations

from pathlib import Path

import pytest

from geoswim.cli import main
from geoswim.config import load_config
from geoswim.core.errors import GeoswimError
from geoswim.sweep import load_spec, open_sweep

SPEC = 'model = "gait"\nchunk_size = 4\n[axes.radius_1]\nvalues = [0.1, 0.2]\n'
EXAMPLE = Path(__file__).resolve().parent.parent / "examples" / "sweep_gait.toml"


def test_kind_sweep_is_accepted_and_changes_nothing(tmp_path):
    plain, tagged = tmp_path / "plain.toml", tmp_path / "tagged.toml"
    plain.write_text(SPEC)
    tagged.write_text('kind = "sweep"\n' + SPEC)
    assert load_spec(tagged) == load_spec(plain)
    assert load_spec(tagged).fingerprint() == load_spec(plain).fingerprint()


def test_another_kind_in_a_sweep_file_is_refused(tmp_path):
    p = tmp_path / "s.toml"
    p.write_text('kind = "run"\n' + SPEC)
    with pytest.raises(GeoswimError, match=r"field 'kind' = 'run': a sweep file has kind"):
        load_spec(p)


def test_sweep_command_runs_a_file_with_kind(tmp_path, capsys):
    p = tmp_path / "s.toml"
    p.write_text('kind = "sweep"\n' + SPEC)
    out = tmp_path / "s.zarr"
    with pytest.raises(SystemExit) as exc:
        main(["sweep", str(p), "--out", str(out), "--workers", "1", "--no-progress"])
    assert exc.value.code == 0, capsys.readouterr().err
    assert open_sweep(out).attrs["complete"]


@pytest.mark.parametrize("tag", ["", 'kind = "sweep"\n'])
def test_run_loader_names_a_sweep_file(tmp_path, capsys, tag):
    p = tmp_path / "s.toml"
    p.write_text(tag + SPEC)
    with pytest.raises(GeoswimError, match=r"sweep file: run it with geoswim sweep s\.toml"):
        load_config(p)
    with pytest.raises(SystemExit) as exc:
        main(["run", str(p)])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "geoswim sweep s.toml --out" in err
    assert len(err.strip().splitlines()) == 1


def test_the_sweep_example_is_named_as_one():
    with pytest.raises(GeoswimError, match="model and axes make this a sweep file"):
        load_config(EXAMPLE)
