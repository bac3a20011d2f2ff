"""Sweep specs: validation messages, grid/block layout, fingerprints."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from geoswim.cli import main
from geoswim.errors import GeoswimError
from geoswim.sweep import load_spec, run_sweep, spec_from_mapping
from geoswim.sweep.run import block_shape, blocks

BASE = {"model": "gait", "fixed": {"swimmer": "purcell", "gait": "ellipse"},
        "axes": {"radius_1": {"start": 0.1, "stop": 0.5, "num": 3}}}


def _with(**changes):
    d = {k: (dict(v) if isinstance(v, dict) else v) for k, v in BASE.items()}
    d.update(changes)
    return d


@pytest.mark.parametrize(("data", "match"), [
    (_with(axes={"radius_9": {"values": [1.0]}}), "unknown parameter 'radius_9'"),
    (_with(fixed={"viscosity": 1.0}), "unknown parameter 'viscosity'"),
    (_with(axes={"radius_1": {"values": []}}), "empty range"),
    (_with(axes={"radius_1": {"start": 0.1, "stop": 0.5, "num": 0}}), "empty range"),
    (_with(axes={"radius_1": {"start": 0.1, "stop": 0.1, "num": 4}}), "empty range"),
    (_with(axes={}), "axes"),
    (_with(axes={"radius_1": {"start": -1.0, "stop": 1.0, "num": 3, "scale": "log"}}),
     "log axis"),
    (_with(axes={"radius_1": {"values": [1.0], "num": 3}}), "not both"),
    (_with(fixed={"swimmer": "eel"}), "swimmer must be one of"),
    (_with(axes={"cycles": {"values": [1.0, 2.0]}}), "cannot be swept"),
    (_with(model="fluid"), "unknown model"),
    (_with(chunk_size=0), "chunk_size"),
    (_with(fixed={"radius_1": 0.2, "swimmer": "purcell"}), "both fixed and swept"),
])
def test_bad_specs_give_clear_errors(data, match):
    with pytest.raises(GeoswimError, match=match):
        spec_from_mapping(data)


def test_cli_reports_bad_spec(tmp_path, capsys):
    p = tmp_path / "bad.toml"
    p.write_text('model = "magnetic"\n[axes.frequency]\nstart = 1.0\nstop = 2.0\nnum = 0\n')
    with pytest.raises(SystemExit) as exc:
        main(["sweep", str(p), "--out", str(tmp_path / "s.zarr")])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "empty range" in err
    assert "axes.frequency" in err
    assert not (tmp_path / "s.zarr").exists()


@pytest.mark.parametrize("shape", [(7,), (3, 5), (4, 1, 6), (2, 3, 4, 5)])
@pytest.mark.parametrize("chunk", [1, 4, 13, 1000])
def test_blocks_tile_the_grid_exactly_once(shape, chunk):
    bs = block_shape(shape, chunk)
    assert np.prod(bs) <= max(chunk, 1)
    count = np.zeros(shape, dtype=int)
    for sl in blocks(shape, bs):
        count[sl] += 1
        # every block starts on a chunk boundary of the store (aligned writes)
        assert all(s.start % b == 0 for s, b in zip(sl, bs, strict=True))
    assert np.all(count == 1)


def test_fingerprint_ignores_formatting_and_sees_changes(tmp_path):
    a = tmp_path / "a.toml"
    b = tmp_path / "b.toml"
    a.write_text('model = "gait"\n[axes.radius_1]\nvalues = [0.1, 0.2]\n')
    b.write_text('# same sweep\nmodel="gait"\nchunk_size=1000\n[axes]\n'
                 'radius_1 = {values=[0.1,0.2]}\n')
    assert load_spec(a).fingerprint() == load_spec(b).fingerprint()
    c = spec_from_mapping({"model": "gait", "axes": {"radius_1": {"values": [0.1, 0.3]}}})
    assert c.fingerprint() != load_spec(a).fingerprint()


def test_store_of_another_spec_is_refused_and_kept(tmp_path):
    out = tmp_path / "s.zarr"
    s1 = spec_from_mapping(_with(fixed={"swimmer": "purcell", "gait": "ellipse",
                                        "steps_per_cycle": 16}))
    run_sweep(s1, out, workers=1, progress=False)
    files = {p: p.read_bytes() for p in out.rglob("*") if p.is_file()}
    s2 = spec_from_mapping(_with(fixed={"swimmer": "purcell", "gait": "ellipse",
                                        "steps_per_cycle": 32}))
    with pytest.raises(GeoswimError, match=r"different sweep spec.*fixed"):
        run_sweep(s2, out, workers=1, progress=False)
    assert {p: p.read_bytes() for p in out.rglob("*") if p.is_file()} == files
    (tmp_path / "junk.zarr").mkdir()
    with pytest.raises(GeoswimError, match="not a geoswim sweep store"):
        run_sweep(s1, tmp_path / "junk.zarr", workers=1, progress=False)


def test_grid_order_and_units(tmp_path):
    spec = spec_from_mapping({"model": "gait", "chunk_size": 5,
                              "fixed": {"swimmer": "purcell", "gait": "ellipse",
                                        "steps_per_cycle": 16},
                              "axes": {"radius_2": {"values": [0.2, 0.4, 0.3]},
                                       "radius_1": {"start": 0.1, "stop": 0.9, "num": 4,
                                                    "scale": "log"}}})
    out = tmp_path / "s.zarr"
    run_sweep(spec, out, workers=1, progress=False)
    from geoswim.sweep import open_sweep

    ds = open_sweep(out)
    assert ds["x"].dims == ("radius_2", "radius_1")
    assert ds["radius_1"].attrs["units"] == "rad"
    assert ds["x"].attrs["units"] == "body lengths"
    np.testing.assert_allclose(ds["radius_1"], np.geomspace(0.1, 0.9, 4))
    assert ds.attrs["complete"]
    # a swept point equals the model run on that point alone
    from geoswim.sweep import MODELS

    m = MODELS["gait"]
    for i, j in itertools.product(range(3), range(4)):
        one = m.compute(m.values({"radius_2": np.array([ds.radius_2.values[i]]),
                                  "radius_1": np.array([ds.radius_1.values[j]])},
                                 spec.fixed))
        assert one["x"][0] == pytest.approx(float(ds["x"][i, j]), abs=1e-14)
