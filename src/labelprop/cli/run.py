"""`labelprop run NAME [OVERRIDE ...]`: import the saved LabelMe annotations, run the workflow's
propagation for the sequence, and build the review page."""

from __future__ import annotations

from labelprop.classes import ClassSet
from labelprop.cli.ingest import link_source
from labelprop.cli.project import Project
from labelprop.cli.workflow import run_workflow
from labelprop.errors import InputError
from labelprop.io import FrameStore
from labelprop.labelme import import_keyframes
from labelprop.labelme.annotation_folder import changed_annotations

HELP = """Import the LabelMe files saved in results/annotations/NAME/ as keyframes (only new or changed
ones), then run the workflow (the same rules and cache as snakemake) to propagate labels to every
frame, then build the review page. Any Hydra override is accepted, e.g. crf.potts=5.0."""


def add_parser(sub) -> None:
    p = sub.add_parser("run", help="propagate the annotations to every frame", description=HELP)
    p.add_argument("name", metavar="NAME")
    p.add_argument("overrides", nargs="*", metavar="OVERRIDE", help="Hydra overrides (key=value)")
    p.add_argument("--cores", "-j", type=int, default=2, help="jobs side by side (default 2)")
    p.add_argument("--dry-run", "-n", action="store_true", help="list the jobs without running them")
    p.set_defaults(run=run)


def import_annotations(project: Project, config: dict, dry_run: bool = False) -> FrameStore:
    """The changed LabelMe files into the store now (the workflow's ingest reads them too, should
    it write the store again)."""
    source = project.source_link
    if source.is_symlink() and source.resolve().is_dir() and not dry_run:
        link_source(project, source.resolve())  # a project ingested as one link: its ingest gets the annotations too
    store = FrameStore(project.store(config))
    changed = changed_annotations(store, project.annotations)
    if changed and dry_run:
        print(f"{store.name}: would import {len(changed)} annotated frames: {', '.join(p.stem for p in changed)}")
    elif changed:
        classes = ClassSet.from_dict(config["classes"]["propagation"])
        ids = import_keyframes(store.root, changed, classes)
        print(f"{store.name}: imported {len(ids)} annotated frames: {', '.join(ids)}")
        store = FrameStore(store.root)
    if not store.keyframes and not (dry_run and changed):
        raise InputError(
            project.annotations,
            f"no annotated frame yet: run `labelprop suggest {project.name} --budget 5`, "
            "draw polygons in the LabelMe files it writes, save them, and run again",
        )
    return store


def run(args) -> None:
    from labelprop.cli.review import build_review

    project = Project(args.name, args.directory)
    config = project.config(args.overrides)
    store = import_annotations(project, config, args.dry_run)
    target = project.propagated(config)
    run_workflow(project, [target], args.overrides, args.cores, ["--dry-run"] if args.dry_run else [])
    if not args.dry_run:
        page = build_review(project, config, store)
        print(
            f"{store.name}: {len(store.keyframes)} keyframes propagated to {len(store.frame_ids)} frames\n"
            f"  labels   {target}\n  review   {page}\nnext: labelprop review {store.name}   or   "
            f"labelprop export {store.name} --format png"
        )
