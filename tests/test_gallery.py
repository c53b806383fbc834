"""The gallery (examples/GALLERY.md, made by examples/make_gallery.py) lists every
scenario of examples/ with its image, and the README shows three of them."""

from __future__ import annotations

import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"


def _scenarios() -> list[Path]:
    sys.path.insert(0, str(EXAMPLES))
    try:
        from make_gallery import scenarios
    finally:
        sys.path.remove(str(EXAMPLES))
    return scenarios()


def test_every_scenario_is_in_the_gallery_with_its_image():
    gallery = (EXAMPLES / "GALLERY.md").read_text(encoding="utf-8")
    names = [p.name for p in _scenarios()]
    assert len(names) >= 20
    for name in names:
        assert f"`{name}`" in gallery, f"{name}: run python examples/make_gallery.py"
    for image in re.findall(r"!\[[^]]*\]\((gallery/[^)]+\.png)\)", gallery):
        assert (EXAMPLES / image).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", image
    assert len(re.findall(r"!\[", gallery)) == len(names)


def test_readme_shows_three_gallery_images():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    images = re.findall(r"!\[[^]]*\]\((examples/gallery/[^)]+\.png)\)", readme)
    assert len(images) == 3
    assert all((ROOT / image).is_file() for image in images)
