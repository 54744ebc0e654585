"""The syntax of ids and marker sizes; option checks name the parameter."""

from __future__ import annotations

import pytest

from routetools.errors import IngestError
from routetools.ingest import IngestOptions, parse_ids, parse_marker_size
from routetools.ingest.options import MarkerIds


def test_ids_ranges_and_lists():
    f = parse_ids("1-9")
    assert [i for i in range(12) if f.accepts(i)] == [1, 2, 3, 4, 5, 6, 7, 8, 9]
    f = parse_ids(" 7, 1-3 ,10")
    assert [i for i in range(12) if f.accepts(i)] == [1, 2, 3, 7, 10]
    assert f.describe() == "1-3,7,10"
    assert parse_ids(None).accepts(999) and parse_ids("all").accepts(0)


@pytest.mark.parametrize("text", ["1-", "a", "1..9", "9-1", "-3", "1,,2", "1.5"])
def test_bad_ids_name_the_part(text):
    with pytest.raises(IngestError, match=f"^ids={text!r}: ") as caught:
        parse_ids(text)
    assert caught.value.parameter == "ids" and "--" not in str(caught.value)


def test_marker_sizes():
    assert parse_marker_size("0.1").size_m(42) == 0.1
    sizes = parse_marker_size("1=0.1,2=0.15")
    assert (sizes.size_m(1), sizes.size_m(2), sizes.size_m(3)) == (0.1, 0.15, 0.5)
    sizes = parse_marker_size("default=0.2, 4=0.05")
    assert (sizes.size_m(4), sizes.size_m(5)) == (0.05, 0.2)
    assert sizes.describe() == {"default": 0.2, "4": 0.05}


@pytest.mark.parametrize("text", ["0", "-1", "big", "1=", "x=0.1", "1=0.1,2", "nan", "1=inf"])
def test_bad_marker_sizes(text):
    with pytest.raises(IngestError, match=r"^marker_size=") as caught:
        parse_marker_size(text)
    assert caught.value.parameter == "marker_size"


def test_option_ranges_are_checked():
    with pytest.raises(IngestError, match=r"^jobs=0 must be at least 1\.$") as caught:
        IngestOptions(jobs=0)
    assert caught.value.parameter == "jobs"
    with pytest.raises(IngestError, match=r"^end_s=1\.0 must be after start_s=2\.0 ") as caught:
        IngestOptions(start_s=2.0, end_s=1.0)
    assert caught.value.parameter == "end_s"
    with pytest.raises(IngestError, match=r"^cell_m=-0\.1 must be a positive") as caught:
        IngestOptions(cell_m=-0.1)
    assert caught.value.parameter == "cell_m"


def test_options_checked_together():
    """The goal ids and the time range are checked when the options are made."""
    with pytest.raises(IngestError, match=r"share an id"):
        IngestOptions(resource_ids=MarkerIds.of([5]), base_ids=MarkerIds.of([5]))
    with pytest.raises(IngestError, match=r"end_s=1\.0 must be after start_s=3\.0"):
        IngestOptions(start_s=3.0, end_s=1.0)
