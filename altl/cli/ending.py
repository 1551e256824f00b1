"""What ``altl teach`` says at its end: how the session stopped, what the robot learned and how
sure it is, and (unless the session is blind) whether that is what the task file says."""

from __future__ import annotations

from typing import TYPE_CHECKING

from altl.cli.output import counted, percent

if TYPE_CHECKING:
    from altl.sessions.runs import SessionResult


def summary_lines(result: SessionResult, blind: bool = False) -> list[str]:
    """What the session ended with, in plain words: how it stopped, how many questions were asked,
    which actions' criteria and locations are known and which are not; and, unless ``blind`` (a study
    participant must not see the answer key), whether those are the task file's criteria."""
    task, learner = result.config.task, result.learner
    n = result.queries["total"]
    asked = f"{counted(n, 'question')} answered"
    quit_ = result.stopped_by.startswith("teacher")  # the teacher ended it, not the robot
    if quit_:
        why = result.stopped_by.partition(": ")[2] or "stopped"
        lines = [f"Session ended by the teacher ({why}), after {asked}."]
    elif result.stopped_by == "max-undos":
        lines = [f"The session ended after {counted(result.config.options.max_undos, 'undo')}, the most one session "
                 f"takes (max_undos; --set max_undos=N allows more), after {asked}."]
    else:
        lines = [f"The robot stopped asking after {asked}."]
    open_criteria = [a.label for i, a in enumerate(task.actions) if learner.learned_criteria(i) is None]
    shown: dict[int, list[bool]] = {}  # per action, the answers to "can it go here?"
    for e in result.trace:
        if e.location is not None and e.action is not None:
            shown.setdefault(e.action, []).append(bool(e.location["answer"]))
    rejected = [a.label for i, a in enumerate(task.actions) if shown.get(i) and not any(shown[i])]
    options = result.config.options
    if not open_criteria and result.stopped_by == "confident":
        lines.append(f"It is {percent(result.confidence)} sure which objects every action takes "
                     f"(it stops at {percent(options.stop_confidence)}).")
    elif not open_criteria and options.teacher_error > 0:  # a best guess for each, weighed, not yet sure
        lines.append("It has a best guess of which objects every action takes.")
    elif not open_criteria:
        lines.append("It is sure which objects every action takes.")
    else:  # an action with no example yet: the table's "sure" may still be high, with few criteria possible
        unseen = [a.label for i, a in enumerate(task.actions) if not learner.spaces[i].has_positive]
        unsure = [label for label in open_criteria if label not in unseen]
        if unsure:
            lines.append(f"It is not yet sure which objects these take: {', '.join(unsure)}.")
        if unseen:
            lines.append(f"It has seen no example yet of: {', '.join(unseen)}.")
    # blind: neither the task file's criteria nor whether the robot's are the same
    differ = [] if blind else [(a, learned) for i, a in enumerate(task.actions)
                               if (learned := learner.learned_criteria(i)) is not None and learned != a.criteria]
    if differ:  # the task file's criteria are what the simulated teacher answers by: a person may mean others
        lines.append("The task file says otherwise for " + "; ".join(
            f"{a.label}: {a.criteria.describe(task.domain)} (learned: {learned.describe(task.domain)})"
            for a, learned in differ) + ". An answer or a demonstration step may have been wrong (next time, u takes "
            "one back as you go; a demonstration's steps until its last one is given).")
    elif not open_criteria and not blind:
        lines.append("These are the task file's criteria for every action.")
    if options.teacher_error > 0 and result.confidence < options.stop_confidence:
        ended = "It is" if quit_ else f"It stopped ({result.stopped_by})"
        lines.append(f"{ended} only {percent(result.confidence)} sure of what it learned, "
                     f"below the {percent(options.stop_confidence)} it aims for.")
    if rejected:
        lines.append(f"Every place it tried for {', '.join(rejected)} was rejected: there it knows only "
                     "the places of your demonstrations.")
    elif not open_criteria:
        lines.append("Every place it tried was accepted at least once."
                     + ("" if quit_ else " No more questions."))
    return lines
