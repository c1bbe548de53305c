import os
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture
def root() -> pathlib.Path:
    return ROOT


@pytest.fixture
def map1() -> str:
    return os.fspath(ROOT / "maps" / "map1.toml")


@pytest.fixture
def map2() -> str:
    return os.fspath(ROOT / "maps" / "map2.toml")


@pytest.fixture
def open10() -> str:
    return os.fspath(ROOT / "tests" / "maps" / "open10.toml")


@pytest.fixture
def bad_maps() -> pathlib.Path:
    return ROOT / "tests" / "maps" / "bad"


@pytest.fixture
def movers_map(tmp_path) -> str:
    p = tmp_path / "cross.toml"
    p.write_text(
        'name = "cross"\nwidth = 20.0\nheight = 20.0\nstart = [2.0, 10.0]\ngoal = [18.0, 10.0]\n'
        "[[movers]]\nsize = [1.0, 1.0]\npath = [[10.0, 3.0], [10.0, 17.0]]\nspeed = 0.5\nphase = 3.0\n"
        'mode = "bounce"\n'
    )
    return os.fspath(p)
