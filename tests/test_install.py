"""Packaging: every asset folder is a declared data package, so that an installed (non-editable)
wheel holds all the assets and setuptools has nothing to warn about ("Package
'sloshtray.assets.containers' is absent from the `packages` configuration")."""

import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_every_asset_folder_is_a_package_with_its_files_as_package_data():
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    folders = {
        "sloshtray." + ".".join(p.relative_to(ROOT).parts)
        for p in (ROOT / "assets").rglob("*")
        if p.is_dir() and any(f.is_file() for f in p.iterdir())
    } | {"sloshtray.assets.data", "sloshtray.assets.robots"}
    assert folders <= set(config["packages"])
    assert all(config["package-data"][name] == ["*"] for name in folders - {"sloshtray.assets"})
