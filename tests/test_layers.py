"""Every import inside labelprop goes down the declared layers (labelprop.layers), functions'
imports included, and no two packages depend on each other."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

from labelprop.layers import LAYERS, layer_of

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "labelprop"


def module_name(path: Path, package: Path = PACKAGE) -> str:
    parts = list(path.relative_to(package.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imports_of(path: Path, package: Path = PACKAGE) -> list[tuple[int, str]]:
    """(line, imported labelprop module) of every import statement in a file, at any depth."""
    name = module_name(path, package)
    here = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = []
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = here.split(".")[: len(here.split(".")) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target == "labelprop":  # from labelprop import io, stages: each name is a module
                found += [(node.lineno, f"labelprop.{alias.name}") for alias in node.names]
            else:
                found.append((node.lineno, target))
    return [(line, target) for line, target in found if target.split(".")[0] == "labelprop"]


def top_level(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


def upward_imports(package: Path = PACKAGE) -> list[str]:
    """'file:line: a imports b (layer i -> j)' for each import that does not go down."""
    problems = []
    for path in sorted(package.rglob("*.py")):
        importer = module_name(path, package)
        for line, target in imports_of(path, package):
            if top_level(target) in ("", top_level(importer)):
                continue  # the package root, or inside one package
            mine, theirs = layer_of(importer), layer_of(target)
            if theirs >= mine:
                problems.append(
                    f"{path.relative_to(package.parent)}:{line}: {importer} (layer {mine}) imports {target} "
                    f"(layer {theirs}); move the code, or the layer in labelprop/layers.py"
                )
    return problems


def test_every_import_goes_down_the_layers():
    assert upward_imports() == []


def test_every_top_level_module_and_package_has_a_layer():
    names = {p.stem for p in PACKAGE.glob("*.py") if p.stem != "__init__"} | {
        p.name for p in PACKAGE.iterdir() if p.is_dir() and any(p.glob("*.py"))
    }
    placed = {name for layer in LAYERS for name in layer}
    assert names - placed == set()
    assert placed - names == set(), "layers.py names modules that no longer exist"


def test_an_import_going_up_is_caught(tmp_path):
    """The check fails on a deliberate upward import: io (layer 3) reaching up into propagation."""
    package = tmp_path / "labelprop"
    (package / "io").mkdir(parents=True)
    (package / "propagation").mkdir()
    for folder in (package, package / "io", package / "propagation"):
        (folder / "__init__.py").write_text("")
    (package / "io" / "images.py").write_text("def f():\n    from labelprop.propagation.decode import decode\n")
    (package / "propagation" / "decode.py").write_text("from labelprop.io.images import f\n")
    problems = upward_imports(package)
    assert len(problems) == 1 and "labelprop.io.images (layer 3) imports labelprop.propagation.decode" in problems[0]


def test_a_sideways_import_within_a_layer_is_caught(tmp_path):
    package = tmp_path / "labelprop"
    (package / "poses").mkdir(parents=True)
    (package / "poses" / "__init__.py").write_text("from labelprop import superpixels\n")
    (package / "__init__.py").write_text("")
    problems = upward_imports(package)
    assert len(problems) == 1 and "imports labelprop" in problems[0]


def test_a_module_outside_every_layer_is_named():
    with pytest.raises(KeyError, match="'newstage'"):
        layer_of("labelprop.newstage.run")


CONVENTION_FOLDERS = ("config", "figures", "cli")  # settings, figure and command of a concept


def test_modules_share_a_name_only_as_one_concept_at_two_layers():
    """Two modules of one name are the settings, figure or command of the third (config/,
    figures/, cli/, each package docstring says so), never two different things."""
    places: dict[str, list[str]] = {}
    for path in PACKAGE.rglob("*.py"):
        if path.name not in ("__init__.py", "__main__.py"):
            places.setdefault(path.name, []).append(path.parent.relative_to(PACKAGE).as_posix())
    clashes = {
        name: folders
        for name, folders in places.items()
        if len([f for f in folders if f not in CONVENTION_FOLDERS]) > 1 or len(folders) != len(set(folders))
    }
    assert clashes == {}
