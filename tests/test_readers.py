"""Issue 24, cases 8, 9 and 16: the readers at the door (CSV tables and the configuration; the
records in tests/literature/test_literature_metadata.py) read what they should and refuse the
rest in one line naming file and key."""

import codecs

import pytest

from attrition.io.config import ConfigError, default_config_path, load_config
from attrition.io.csv_table import csv_rows
from attrition.io.settings import FigureSettings, SettingsError, section
from attrition.literature.psd import SizeDistributionError, read_size_distributions

TABLE = "time,size,cumulative_undersize\n0,100,0\n0,200,0.4\n0,400,1\n60,100,0.05\n60,200,0.45\n"


def test_a_csv_with_a_byte_order_mark_is_read_as_without(tmp_path):
    """Case 8: Excel's "CSV UTF-8" starts with a BOM; it was refused (header '\\ufefftime')."""
    plain, marked = tmp_path / "plain.csv", tmp_path / "marked.csv"
    plain.write_text(TABLE + "60,400,1\n", encoding="utf-8")
    marked.write_bytes(codecs.BOM_UTF8 + plain.read_bytes())
    read = [read_size_distributions(p, time_units="min", size_units="um") for p in (plain, marked)]
    assert read[0].time.tolist() == read[1].time.tolist() == [0.0, 3600.0]
    assert read[0].fraction.tolist() == read[1].fraction.tolist()


@pytest.mark.parametrize(
    ("encoding", "line", "byte"),
    [("latin-1", 3, "0xe9"), ("utf-16", 1, "0xff"), ("utf-16-le", 1, "0x00")],
)
def test_another_encoding_is_refused_naming_file_line_and_byte(tmp_path, encoding, line, byte):
    """Case 9: a Latin-1 or UTF-16 file gave a UnicodeDecodeError naming no file."""
    path = tmp_path / "psd.csv"
    text = "# size distribution\ntime,size,cumulative_undersize\n# mesuré à 20 °C\n0,100,0\n"
    path.write_bytes(text.encode(encoding))
    with pytest.raises(SizeDistributionError) as caught:
        read_size_distributions(path, time_units="min", size_units="um")
    assert str(caught.value).startswith(f"{path}, line {line}: byte {byte} is not UTF-8 text")


def test_the_csv_reader_counts_lines_of_a_bom_file_from_one(tmp_path):
    path = tmp_path / "t.csv"
    path.write_bytes(codecs.BOM_UTF8 + b"# c\na,b\n1,2\n")
    assert csv_rows(path, what="table", error=ValueError) == (2, ["a", "b"], [(3, ["1", "2"])])


@pytest.mark.parametrize("written", ['"1.0e-3"', "1e-3"])
def test_a_number_yaml_reads_as_text_gets_a_hint(tmp_path, written):
    """Case 16: a quoted number, or 1e-3 (text to YAML 1.1), gets a hint how to write it."""
    config = tmp_path / "config.yaml"
    shipped = default_config_path().read_text()
    config.write_text(shipped.replace("  time_step: 1.0e-5", f"  time_step: {written}", 1))
    with pytest.raises(ConfigError) as caught:
        load_config(config)
    message = str(caught.value)
    assert message.startswith(f"{config}: field 'dem.scene.time_step' = '")
    assert "write the number without quotes" in message


def test_a_config_not_in_utf8_is_one_line(tmp_path):
    config = tmp_path / "config.yaml"
    config.write_bytes("model: {}\n# réglé\n".encode("latin-1"))
    with pytest.raises(ConfigError, match=r"config\.yaml, line 2: byte 0xe9 is not UTF-8"):
        load_config(config)


def test_a_quoted_number_in_the_rules_settings_gets_the_hint_too():
    """Case 16, for --settings JSON (what the rules pass): the typed settings say it as well."""
    settings = {"bend": {"figures": {"dpi": "150"}}}
    with pytest.raises(SettingsError, match=r"field 'bend\.figures\.dpi' = '150': expected int; "
                       r"'150' is text: write the number without quotes"):  # fmt: skip
        section(settings, "bend.figures", FigureSettings)
