"""The one error type for bad input: it names the field and the problem, so the CLI can
report it as a single line (``field: problem``) and exit with status 2."""


class InputError(ValueError):
    """Bad input from a user: a task file, a command-line option or an argument."""

    def __init__(self, field: str, problem: str):
        self.field = field
        self.problem = problem
        super().__init__(f"{field}: {problem}")
