"""Issue 24, cases 10-13: the command line reads negative numbers as values, prints numbers as
numbers, refuses before any output, and holds every option that stands for a config key to that
key's bound in the schema."""

import pytest

from attrition.cli import main


def run(argv, capsys):
    capsys.readouterr()
    try:
        code = main(argv)
    except SystemExit as exit:  # argparse's refusals
        code = exit.code
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_a_negative_number_in_exponent_form_is_a_value_not_an_option(capsys):
    """Case 10: `--D -1e-3` said "expected one argument"; now D itself is refused, by value."""
    code, _out, err = run(["evaluate", "1", "--D", "-1e-3"], capsys)
    assert code == 2
    assert "expected one argument" not in err
    assert "D must be >= 0, got minimum -0.001" in err


def test_a_refusal_comes_before_any_output_and_shows_plain_numbers(capsys):
    """Case 11: the refusal was printed after the table header, the value as np.float64(-1.0)."""
    code, out, err = run(["evaluate", "2", "-1", "--D", "1"], capsys)
    assert code == 2 and out == ""
    assert "np.float64" not in err and "got minimum -1.0" in err


@pytest.mark.parametrize(
    ("argv", "option", "key"),
    [
        (["fit", "x.csv", "--profile-threshold", "-1"], "--profile-threshold", "literature.fit"),
        (["fit", "x.csv", "--confidence", "1.5"], "--confidence", "literature.fit.confidence"),
        (["fit-bend", "b.nc", "--out", "f.nc", "--profile-threshold", "0"], "--profile-threshold",
         "bend.fit.profile_threshold"),
        (["fit-psd", "p.csv", "--out", "f.nc", "--confidence", "0"], "--confidence",
         "literature.fit.confidence"),
        (["develop", "--seed", "-5", "--restitution", "0.3", "--out", "d.nc"], "--seed",
         "conveying.seeds"),
        (["develop", "--seed", "1", "--restitution", "1.2", "--out", "d.nc"], "--restitution",
         "conveying.restitutions"),
        (["develop", "--seed", "1", "--restitution", "nan", "--out", "d.nc"], "--restitution",
         "not a finite number"),
        (["bend", "--developed", "d.nc", "--time-step", "-1e-5", "--out", "b.nc"], "--time-step",
         "dem.scene.time_step"),
        (["plot-bend", "fig3", "f.nc", "--dpi", "5", "--out", "f.png"], "--dpi",
         "bend.figures.dpi"),
        (["dem-benchmark", "--particles", "0", "--out", "b.nc"], "--particles",
         "dem.benchmark.particles"),
    ],
)  # fmt: skip
def test_an_option_is_held_to_its_keys_schema_bound(capsys, tmp_path, argv, option, key):
    """Case 12 (`fit --profile-threshold -1` was accepted) and case 13 (`develop --seed -5` did
    not name the seed): refused by argparse, naming the option, before anything is read."""
    code, out, err = run(argv, capsys)
    assert code == 2 and out == ""
    assert f"argument {option}:" in err and key in err
    assert not list(tmp_path.iterdir())
