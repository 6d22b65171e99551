"""apbi-lite: the model, algorithm and study of Adaptive Point-Based Value Iteration (APBI).

The paper's continuous-state POMDP for goal-directed imitation (sections 4-5) as a small
package: the task (Table 1), the Gaussian belief/reward/observation functions
(Definitions 3-4), Algorithms 1-4 (literal and vectorised), exact references, and the
sample-count study behind Table 2. The robot arm (torch, pytorch-kinematics, meshcat)
lives in ``apbi_lite.robot`` and is imported only when used.
"""

from .errors import InputError
from .readings import DEFAULT, Reading
from .solver import Solution, solve
from .study_engine import PAPER_TABLE2, TABLE2_SAMPLES, study
from .task import Task, load_task, paper_task, task_from_dict

__all__ = [
    "DEFAULT", "InputError", "PAPER_TABLE2", "Reading", "Solution", "TABLE2_SAMPLES", "Task",
    "load_task", "paper_task", "solve", "study", "task_from_dict",
]
