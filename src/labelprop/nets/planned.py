"""Which SegNet models paper 1's Table III trains: its training sets, their iteration counts
under each schedule, and the (set, iterations, seed) models the cells share.

Its own module, importing no torch, because the workflow plans every SegNet job from it each time
it builds the DAG."""

from __future__ import annotations

from labelprop.config.segnet import ScheduleConfig, StoppingConfig

# slug (used in paths) -> the paper's name
TRAINSETS = {
    "gt": "GT",
    "prop-small": "Prop-small",
    "prop-large": "Prop-large",
    "gt+prop-small": "GT+Prop-small",
    "gt+prop-large": "GT+Prop-large",
}
LARGE_SETS = ("prop-large", "gt+prop-large")  # paper 1 trains these longer (50k vs 40k iterations)


SCHEDULES = {
    "paper": "paper 1's schedule (the Prop-large sets train longer)",
    "equal": "every set trains equally long",
    "converged": "every set trains until its validation loss stops improving",
}


def converges(stopping: StoppingConfig | None) -> bool:
    """Whether the models train to convergence on the validation sequences (segnet.stopping)."""
    return stopping is not None and stopping.validate_every is not None


def iterations_for(
    trainset: str, schedule_config: ScheduleConfig, schedule: str = "paper", stopping: StoppingConfig | None = None
) -> int:
    """Training iterations of a set: paper 1's split between small and large sets, under the
    equal budget `equal_iterations` for every set, or, training to convergence, the cap."""
    if trainset not in TRAINSETS:
        raise ValueError(f"unknown training set {trainset!r}; choose from {list(TRAINSETS)}")
    if schedule == "converged":
        if not converges(stopping):
            raise ValueError("the converged schedule needs segnet.stopping.validate_every")
        return int(stopping.max_iterations)
    if schedule == "equal":
        return int(schedule_config.equal_iterations)
    if schedule != "paper":
        raise ValueError(f"unknown training schedule {schedule!r}; choose from {list(SCHEDULES)}")
    return schedule_config.iterations_large if trainset in LARGE_SETS else schedule_config.iterations_small


def schedules(schedule_config: ScheduleConfig, stopping: StoppingConfig | None = None) -> list[str]:
    """The schedules Table III compares: the paper's, and the equal budget when one is set; a
    run trained to convergence has that one schedule (iteration counts are no longer chosen)."""
    if converges(stopping):
        return ["converged"]
    return ["paper"] + (["equal"] if schedule_config.equal_iterations else [])


def planned_runs(schedule_config: ScheduleConfig, stopping: StoppingConfig | None = None) -> list[dict]:
    """Every (schedule, training set, seed) cell of Table III with the iterations it trains (the
    cap, when training to convergence). Cells with the same set, iterations and seed are one
    model (GT under both schedules when the equal budget is the small sets' iterations), so
    `unique_models` trains it once."""
    seeds = list(dict.fromkeys(int(s) for s in schedule_config.seeds))
    return [
        {
            "schedule": schedule,
            "trainset": trainset,
            "iterations": iterations_for(trainset, schedule_config, schedule, stopping),
            "seed": seed,
        }
        for schedule in schedules(schedule_config, stopping)
        for trainset in schedule_config.trainsets
        for seed in seeds
    ]


def unique_models(runs: list[dict]) -> list[tuple[str, int, int]]:
    """(training set, iterations, seed) of each model the runs need, in first-use order."""
    return list(dict.fromkeys((r["trainset"], r["iterations"], r["seed"]) for r in runs))
