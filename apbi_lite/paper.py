"""The paper's numbers, transcribed once: Table 1, Table 2 and the optimum it reports.

Everything else reads them from here. Section 5.2 gives the inputs (Table 1, in mm), one
seed's pick per sample count (Table 2, "Seed = 1.98") and calls the 300-sample pick "the
optimal policy". The paper never states its discount factor; :data:`DEFAULT_GAMMA` is
this project's choice (section 2.1 asks only for gamma < 1).
"""

#: The discount factor when a task gives none (the project's choice: the paper has none).
DEFAULT_GAMMA = 0.95

#: Table 1 (section 5.2) in the task file's shape: ranges, main and observer sensors, mm.
TABLE1 = {
    "range": {"x": [0, 150], "y": [0, 300], "z": [0, 150]},
    "main": {"x": [35, 44], "y": [40, 44], "z": [36, 42]},
    "observers": [
        {"x": [33, 40], "y": [41, 44], "z": [33, 40]},
        {"x": [31, 47], "y": [37, 41], "z": [38, 45]},
        {"x": [32, 42], "y": [40, 47], "z": [39, 46]},
    ],
}

#: Table 2 as published: sample count -> (x, y, z) mm.
TABLE2 = {
    20: (32, 32, 32), 40: (39, 39, 39), 50: (39, 40, 40), 54: (39, 41, 40), 60: (39, 41, 40),
    80: (39, 41, 40), 100: (39, 41, 40), 150: (37, 43, 40), 300: (37, 43, 40),
}

#: The sample counts of Table 2.
TABLE2_SAMPLES = tuple(TABLE2)

#: Section 5.2: "the optimal policy for the assumed input sets are (37, 43, 40)" (mm).
REPORTED_OPTIMUM = (37.0, 43.0, 40.0)
