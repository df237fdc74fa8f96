"""A size-distribution CSV that cannot be read as distributions is refused at the door, with
an error (a ValueError) naming the file, the line and the value."""

import pytest

from attrition.literature.psd import SizeDistributionError, read_size_distributions

GOOD = ["time,size,cumulative_undersize", "0,100,0", "0,200,0.4", "0,400,1", "60,100,0.05",
        "60,200,0.45", "60,400,1"]  # fmt: skip


def _file(tmp_path, lines):
    path = tmp_path / "psd.csv"
    path.write_text("\n".join(lines) + "\n")
    return path


def test_a_good_file_is_read(tmp_path):
    data = read_size_distributions(_file(tmp_path, GOOD), time_units="min", size_units="um")
    assert data.time.tolist() == [0.0, 3600.0]
    assert data.d0 == pytest.approx(400e-6)
    assert data.x.tolist() == [0.25, 0.5, 1.0]
    assert data.line[1].tolist() == [5, 6, 7]


@pytest.mark.parametrize(
    ("line", "row", "value", "what"),
    [
        (3, "0,100,0.4", "100", "does not increase"),
        (6, "60,200,1.2", "1.2", "outside [0, 1]"),
        (6, "60,200,-0.1", "-0.1", "outside [0, 1]"),
        (6, "60,abc,0.45", "abc", "not a number"),
        (6, "60,200,nan", "nan", "not a finite number"),
        (6, "-60,200,0.45", "-60", "negative"),
        (6, "30,200,0.45", "30", "earlier"),
        (7, "60,800,1", "800", "exceeds d0"),
        (6, "60,0,0.45", "0", "not > 0"),
    ],
)
def test_a_bad_row_names_file_line_and_value(tmp_path, line, row, value, what):
    lines = list(GOOD)
    lines[line - 1] = row
    path = _file(tmp_path, lines)
    with pytest.raises(SizeDistributionError) as error:
        read_size_distributions(path)
    message = str(error.value)
    assert str(path) in message
    assert f"line {line}:" in message
    assert value in message
    assert what in message
    assert isinstance(error.value, ValueError)


def test_a_file_without_a_t_0_distribution_is_refused(tmp_path):
    path = _file(tmp_path, [GOOD[0], *(r.replace("0,", "30,", 1) for r in GOOD[1:4]), *GOOD[4:]])
    with pytest.raises(SizeDistributionError) as error:
        read_size_distributions(path)
    assert f"{path}, line 2: the first time is 30.0 s, not 0" in str(error.value)


def test_a_missing_column_and_a_lone_t_0_are_refused(tmp_path):
    with pytest.raises(SizeDistributionError, match=r"line 1: .* lacks column"):
        read_size_distributions(_file(tmp_path, ["time,size,fraction", "0,100,0"]))
    with pytest.raises(SizeDistributionError, match="at least one later time"):
        read_size_distributions(_file(tmp_path, GOOD[:4]))


def test_a_cumulative_undersize_that_falls_with_size_is_refused(tmp_path):
    """Issue 24, item 14: 0.3 then 0.2 is refused, naming the file, the line and both values."""
    lines = ["time,size,cumulative_undersize", "0,100,0", "0,200,0.3", "0,300,0.2", "0,400,1",
             "60,100,0.05", "60,200,0.45", "60,300,0.5", "60,400,1"]  # fmt: skip
    path = _file(tmp_path, lines)
    with pytest.raises(SizeDistributionError) as error:
        read_size_distributions(path)
    message = str(error.value)
    assert f"{path}, line 4:" in message
    assert "0.2" in message and "0.3" in message and "(line 3)" in message
    assert "cannot fall with size" in message
