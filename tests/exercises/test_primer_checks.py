"""The check of notebook 01's exercise names a shape slip instead of passing NumPy's error on."""

from apbi_lite.exercises import check_belief_update


def test_belief_update_with_a_row_of_z_is_told_the_shapes():
    """Z[a, o] (a row, one entry per observation) instead of Z[a, :, o] (a column, one per
    next state): right on Tiger, where the two coincide, a broadcast error on three states."""
    def row(model, b, a, o):
        p = b @ model.T[a] * model.Z[a, o]
        return p / p.sum()
    feedback = str(check_belief_update(row))
    assert "three states" in feedback and "could not be broadcast" in feedback, feedback
    assert "Z[a, s', o] = (3, 2)" in feedback and "column model.Z[a, :, o]" in feedback, feedback


def test_the_right_update_passes():
    def right(model, b, a, o):
        p = b @ model.T[a] * model.Z[a, :, o]
        return p / p.sum()
    assert check_belief_update(right).passed
