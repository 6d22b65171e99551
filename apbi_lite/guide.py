"""The teacher's guide: for each notebook what a class learns, needs first, how long it
takes, its exercises with the mistakes their checks recognise, and questions to discuss.

The lessons are written here, one :class:`Lesson` per notebook (a new notebook is one more
entry of :data:`LESSONS`). The exercises are not: they are read from the notebook itself
(the check each exercise cell calls) and their mistakes from the checks' own tables
(:data:`apbi_lite.exercises.MISTAKES`), so the guide cannot drift from the code. The book
renders the guide as a page (:func:`guide_page`) and the slides use it as speaker notes.
"""

from __future__ import annotations

import html
import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

import nbformat

from .exercises import MISTAKES

#: The page's file name in the book.
GUIDE_HREF = "teachers-guide.html"


@dataclass(frozen=True)
class Lesson:
    """One notebook in class: learning objectives, prerequisites, the time it needs
    (minutes, exercises included) and discussion questions."""

    objectives: tuple[str, ...]
    prerequisites: tuple[str, ...]
    minutes: int
    discussion: tuple[str, ...]


@dataclass(frozen=True)
class Exercise:
    """An exercise as the notebook has it: its heading and the check its answer goes to."""

    title: str
    check: str

    @property
    def mistakes(self) -> list[str]:
        """The mistakes the exercise's check recognises, in its own words (exercises.MISTAKES)."""
        return MISTAKES[self.check]


class Page(Protocol):
    """What the guide needs of a book chapter (:class:`apbi_lite.book.Chapter`)."""

    @property
    def path(self) -> Path: ...

    @property
    def title(self) -> str: ...

    @property
    def href(self) -> str: ...


#: Each notebook's lesson, by the notebook's file name without ``.ipynb``.
LESSONS: dict[str, Lesson] = {
    "01_pomdp_primer": Lesson(
        objectives=(
            "Name the parts of a POMDP, the tuple of section 2.1, on the Tiger problem.",
            "Update a belief by Bayes' rule: predict with T, weight by Z, normalise.",
            "Explain why the finite-horizon value is the upper surface of alpha-vectors, piecewise linear "
            "and convex in the belief.",
            "Run point-based value iteration at a few beliefs, and read its lower bound and its error bound.",
            "Say what APBI keeps of a PBVI backup and what it drops.",
        ),
        prerequisites=(
            "Discrete probability and Bayes' rule.",
            "NumPy arrays and matrix-vector products.",
            "Expected discounted reward (a Markov decision process helps, but is not required).",
        ),
        minutes=90,
        discussion=(
            "Tiger's value at the centre is -1, -1.95, 2.3098 and 1.7955 for horizons 1 to 4: "
            "why can a longer horizon be worth less?",
            "Six evenly spaced beliefs make PBVI exact at the centre and ten do not: what does that say about "
            "choosing belief points by their number?",
            "PBVI's error bound is 22000 where the measured gap is 8.09 (three points): what is such a bound good for?",
            "APBI drops the transition model, the Bayes update inside the backup and pruning: which would you "
            "miss first on a real robot, and why?",
        ),
    ),
    "02_belief_reward_backup": Lesson(
        objectives=(
            "Map section 2.1's value function onto Definitions 1-6: samples for states, T = 1, Gaussians for "
            "the belief, reward and observation functions.",
            "Turn a sensor interval into a Gaussian under a sigma rule, and say why the rule is a choice.",
            "Derive the product of two Gaussians and read its scale as the sensors' agreement.",
            "Compute Algorithm 4's backup and explain why it does not depend on the current sample.",
            "Explain why the summed backup grows with n, and how that moves the optimum.",
        ),
        prerequisites=(
            "Notebook 01 (the value function and backups).",
            "The Gaussian density, and completing the square.",
            "The difference between a sum and a mean over samples.",
        ),
        minutes=100,
        discussion=(
            "With only an interval known, the maximum-entropy density is the uniform one: what justifies a "
            "Gaussian, and what does the choice of sigma rule cost?",
            "Every sample of an axis gets the same backup: what does the policy tree of Fig. 3 reduce to?",
            "In the dense limit, moving the main sensor's x interval leaves the x optimum where it was: what does "
            "APBI then imitate, and is that what goal-directed imitation should do?",
            "APBI's optimum sits 1.88 fused sd from the Bayesian fusion of the sensors on y: when would you "
            "prefer one answer to the other?",
        ),
    ),
    "03_apbi_step_by_step": Lesson(
        objectives=(
            "Trace Algorithms 1-4 line by line: observations outside, horizons counting down inside, V_hor.",
            "Name the three places where a line-by-line transcription must repair the listings, and the "
            "reading each repair is.",
            "Check that vectorised code computes the same numbers as a literal transcription.",
            "Explain why the three-step policy tree decouples into one argmax per axis.",
            "Predict a pick from the sensor table, before running the solver.",
        ),
        prerequisites=(
            "Notebook 02 (the value V(u) and the backup).",
            "Reading pseudocode.",
        ),
        minutes=60,
        discussion=(
            "As printed, Algorithm 1 runs the horizons for the first observation only: how could you have "
            "found that without running it?",
            "The literal code is O(n^2) per horizon and the vectorised code O(n), with the same numbers to "
            "rounding: what makes a transcription a good test oracle?",
            "Six random samples give (36, 46, 36) mm, far from the paper's (37, 43, 40): what does that say "
            "about reporting a single run?",
        ),
    ),
    "04_reading_the_paper": Lesson(
        objectives=(
            "List the choices of arithmetic the paper leaves open, with the words each one resolves.",
            "Say which readings reproduce (37, 43, 40) mm, and how fragile that is.",
            "Explain why, under the summed backup, the objective changes with the sample density, and why the "
            "1 mm grid gives (37, 42, 40).",
            "Show that gamma cancels in the dense limit and that only gamma x density matters at finite n.",
            "Tell the project's reading apart from what the paper states.",
        ),
        prerequisites=(
            "Notebooks 02 and 03.",
            "Gaussian mixtures, and rounding half up.",
        ),
        minutes=90,
        discussion=(
            "The paper's y = 43 hangs on 0.034 mm: how much evidence for a reading is a reproduced number?",
            "Read literally, Definition 6 makes the backup irrelevant while Algorithm 2 multiplies it into the "
            "belief: when text and pseudocode disagree, which do you follow, and why?",
            "The 1 mm grid gives y = 42 under every reading tried: what could explain the paper's (37, 43, 40), "
            "and how would you tell the explanations apart?",
            "Moving the main sensor's z interval by 0.7 mm moves y's optimum by 3.5 mm, while y's own main "
            "sensor moves it not at all: what does that say about which readings APBI listens to?",
            "Which open choice would you ask the authors about first?",
        ),
    ),
    "05_sample_count_study": Lesson(
        objectives=(
            "Run Table 2 for one seed, and explain why its individual rows cannot be reproduced.",
            "Summarise a study over 1,000 seeds: medians, 95th percentiles, shares with Wilson intervals.",
            "Tell the paper's sense of \"converged by 54 samples\" from the plain one.",
            "Read error slopes on log-log axes (1/sqrt(n), 1/n) and the whole-millimetre floor.",
            "Separate having a sample near the optimum from picking near it.",
        ),
        prerequisites=(
            "Notebooks 02 and 04 (the closed-form optimum, the drift).",
            "Binomial proportions and their confidence intervals.",
            "Log-log plots.",
        ),
        minutes=75,
        discussion=(
            "One seed in a thousand reproduces six of Table 2's nine rows: what would you need to see before "
            "calling an algorithm converged?",
            "At 54 samples the paper's sense of convergence holds for 57.5% of seeds and the plain sense for "
            "38.5%: which should a paper report, and why do they differ?",
            "From 300 samples on the median error stops at 0.68 mm: is that the algorithm or the rounding?",
            "About half the seeds have a sample within 1 mm of y's optimum at 54 samples, yet 7.5% pick within "
            "1 mm on every axis: where do the others go?",
        ),
    ),
    "06_adaptive_sampling": Lesson(
        objectives=(
            "Compare sampling methods on one objective, the continuous limit, and say why they must share one.",
            "Explain why uniform sampling wastes samples, and how rounding makes draws repeat.",
            "Describe the schemes (belief, prior, refine, cem) and the designs (stratified, lattice, Sobol').",
            "Use the ablation (prior) to separate knowing where the sensors point from adapting.",
            "Name the task that breaks each scheme, and the assumption it breaks.",
            "Count evaluations to a target on a fine grid, with a bootstrap interval.",
        ),
        prerequisites=(
            "Notebooks 02 and 05.",
            "Importance sampling and the cross-entropy method help; the notebook introduces both.",
            "The bootstrap.",
        ),
        minutes=90,
        discussion=(
            "This objective has a closed-form argmax: what do black-box schemes tell us about it, then?",
            "The saving over uniform sampling comes from knowing where the sensors point, not from adapting: "
            "how would you test a claim that a method is adaptive?",
            "Each scheme fails on the task its assumption names: given a new task, how would you choose one?",
            "Refinement's share is 96.8% at 300 evaluations and 87.8% at 325: what does that teach about "
            "reading a threshold off a coarse grid?",
            "For a class: show the two-peak figure before the error curves, then the ablation table; which "
            "scheme would find a demonstrator none of the observers sees?",
        ),
    ),
    "07_arm_pour": Lesson(
        objectives=(
            "Compute forward kinematics from a DH table, and check it against a URDF.",
            "Explain the damped least-squares IK step, and the null-space term that spends the redundant joint.",
            "Describe what makes a pour executable: timing within joint limits (toppra), clearance (FCL), "
            "tilting about the lip.",
            "Explain the water model (spill tilt, a reservoir draining over a weir of the mouth's shape, a sheet "
            "landed ballistically) and its verdict, and why a quasi-static model is wrong in time.",
            "Read the tolerance map: how much error the pour forgives, and where a physics engine disagrees.",
        ),
        prerequisites=(
            "Homogeneous transforms and rotation matrices; Jacobians.",
            "Notebooks 04-05 for the policies and the study over seeds.",
            "Projectile motion.",
        ),
        minutes=90,
        discussion=(
            "For the seed-0 policies the two verdicts agree (all of the water, 147-150 of 150 spheres), but 40 mm "
            "away from the robot the ballistic sheet lands 18.2% and MuJoCo's spheres 90.7%: which would you "
            "trust near the rim, and what experiment would settle it?",
            "The target glass stands where the demonstrator's stream lands, 22 mm along the pour from the lip: "
            "what would placing it under the lip instead do to the verdicts?",
            "The pour forgives 18.5 mm in every direction, and 99.5% of the 20-sample picks pour in: do APBI's "
            "millimetres matter for this glass, and what should goal-directed imitation be judged on?",
            "A quasi-static water model lets the water above the lip go the moment the tilt brings it there; the "
            "reservoir stores it and lands 100% from a glass 40% full. How would you test which is right?",
            "The frame of the pouring position is the project's reading: how would another convention change "
            "the verdicts?",
        ),
    ),
    "08_continuous_pbvi": Lesson(
        objectives=(
            "Write a belief, an alpha-function and a reward as Gaussian mixtures, and <b, alpha> in closed form.",
            "Follow one backup of continuous-state PBVI: the projection through transition and observation, "
            "the sum over observations, the max over actions.",
            "Explain why mixtures grow at every backup, and what compressing them to K components costs: the "
            "signed loss at the backup's own belief, compounded to about e / (1 - gamma) at the fixed point.",
            "Compare the continuous solution with discrete PBVI on a fine grid of the same corridor: values and "
            "returns, each with an interval.",
            "Say which of this machinery APBI keeps (Gaussian beliefs, closed-form products) and which it drops "
            "(belief updates, transitions, the max over alpha-vectors).",
        ),
        prerequisites=(
            "Notebook 01 (alpha-vectors, point-based backups, belief updates).",
            "Products and convolutions of Gaussians.",
            "Notebooks 02-03 for APBI's backup, to compare.",
        ),
        minutes=75,
        discussion=(
            "The observation likelihoods sum to about 1 only inside the corridor: what does the method assume "
            "there, and what happens at the walls?",
            "Compression keeps the solver tractable at a cost in value: how would you choose K for a new problem?",
            "APBI never updates a belief: for which tasks does that lose nothing, and for which would it matter?",
            "At the defaults both policies earn alike over 150 steps, but the discrete solver values the beliefs "
            "higher (2.895 against 1.261): why can equal returns not validate "
            "values, and which of the two lower bounds is tighter?",
            "Approximate backups move the fixed point: an error e per backup costs about e / (1 - gamma). "
            "Why does a compression that keeps the integral of an alpha still lose value at the backup's "
            "belief, and why does Perseus then stall?",
        ),
    ),
}

_CHECK_CALL = re.compile(r"exercises\.(check_\w+)\(")


def notebook_exercises(nb: nbformat.NotebookNode) -> list[Exercise]:
    """The notebook's exercises in order: each check call, under the nearest heading above it
    that names an exercise (``### Exercise 1: ...`` or ``## 7 · Exercise: ...``)."""
    found, heading = [], ""
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            titles = [line.lstrip("#").strip() for line in cell.source.splitlines()
                      if line.startswith("#") and "Exercise" in line]
            heading = titles[-1] if titles else heading
        elif cell.cell_type == "code":
            found += [Exercise(re.sub(r"^[\d.]+\s*·\s*", "", heading), check)
                      for check in _CHECK_CALL.findall(cell.source)]
    return found


def lesson(path: Path) -> Lesson | None:
    """The notebook's lesson, or None when the guide has no entry for it."""
    return LESSONS.get(path.stem)


def _items(tag: str, texts: Sequence[str]) -> str:
    return f"<{tag}>" + "".join(f"<li>{html.escape(t)}</li>" for t in texts) + f"</{tag}>"


def _section(page: Page, nb: nbformat.NotebookNode, entry: Lesson) -> str:
    exercises = notebook_exercises(nb)
    if exercises:
        listed = "".join(f"<li><strong>{html.escape(e.title)}</strong> (<code>exercises.{e.check}</code>) "
                         f"recognises:{_items('ul', e.mistakes)}</li>" for e in exercises)
        exercise_html = f"<ol class=\"exercises\">{listed}</ol>"
    else:
        exercise_html = "<p>None in this notebook.</p>"
    anchor = page.path.stem
    return f"""<section id="{anchor}">
<h2><a href="{page.href}">{html.escape(page.title)}</a></h2>
<p class="meta">About {entry.minutes} minutes in class, exercises included.
<a href="{page.path.name}" download>The notebook (.ipynb)</a></p>
<h3>Learning objectives</h3>
{_items('ul', entry.objectives)}
<h3>Before this notebook</h3>
{_items('ul', entry.prerequisites)}
<h3>Exercises, and the mistakes their checks recognise</h3>
{exercise_html}
<h3>Questions to discuss</h3>
{_items('ol', entry.discussion)}
</section>"""


def guide_page(pages: Sequence[Page], notebooks: Sequence[nbformat.NotebookNode]) -> str:
    """The guide as one HTML page: a section for every notebook that has a lesson, and a
    line naming any notebook that has none yet."""
    sections = [_section(p, nb, entry) for p, nb in zip(pages, notebooks) if (entry := lesson(p.path))]
    missing = [p.path.name for p in pages if lesson(p.path) is None]
    gap = (f'<p class="missing">No guide entry yet for: {html.escape(", ".join(missing))}.</p>' if missing else "")
    contents = "".join(f'<li><a href="#{p.path.stem}">{html.escape(p.title)}</a></li>'
                       for p in pages if lesson(p.path))
    body = "\n".join(sections)
    return f"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1.0">
<title>apbi-lite: the teacher's guide</title>
<style>
  body {{ font: 16px/1.5 system-ui, sans-serif; max-width: 50em; margin: 2em auto; padding: 0 1em; color: #222; }}
  a {{ color: #1a5fb4; text-decoration: none; }} h2 a {{ color: inherit; }}
  section {{ border-top: 1px solid #ddd; margin-top: 2em; }} .meta {{ color: #555; }}
  .exercises > li {{ margin: 0.6em 0; }} .exercises ul {{ color: #444; font-size: 95%; }}
  .missing {{ color: #a51d2d; font-weight: 600; }}
</style>
</head>
<body>
<p><a href="index.html">&larr; Contents</a></p>
<h1>The teacher's guide</h1>
<p>For each notebook: what the class should be able to do afterwards, what it needs first, about how long
it takes, the exercises with the mistakes their checks name (a student who makes one is told which), and
questions to discuss. <code>make student</code> writes the students' copies (no solutions, no outputs),
<code>make lab-student</code> opens them, and <code>make slides</code> writes slides of every notebook
with these notes as speaker notes (press <kbd>s</kbd> in the slides).</p>
{gap}
<ol>{contents}</ol>
{body}
</body>
</html>
"""


def speaker_notes(path: Path, nb: nbformat.NotebookNode) -> dict[str, str]:
    """The guide's notes for a notebook's slides, in Markdown: ``"title"`` (time,
    prerequisites, objectives), ``"takeaway"`` (the discussion questions) and, under each
    exercise's title, the mistakes its check recognises; empty without a lesson."""
    entry = lesson(path)
    if entry is None:
        return {}

    def bullets(texts: Sequence[str]) -> str:
        return "\n".join(f"- {t}" for t in texts)

    notes = {
        "title": f"About {entry.minutes} minutes.\n\nBefore it:\n\n{bullets(entry.prerequisites)}\n\n"
                 f"Objectives:\n\n{bullets(entry.objectives)}",
        "takeaway": "Questions to discuss:\n\n" + "\n".join(f"{i}. {q}" for i, q in enumerate(entry.discussion, 1)),
    }
    for exercise in notebook_exercises(nb):
        notes[exercise.title] = f"The check recognises:\n\n{bullets(exercise.mistakes)}"
    return notes
