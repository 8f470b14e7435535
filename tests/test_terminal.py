"""The terminal summary and the number formats it shares with report.html."""

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from ttcbench._report.display import format_number, format_value
from ttcbench._report.terminal import summary_table
from ttcbench._score.board import BoardRow


@pytest.mark.parametrize(("v", "text"), [(0.030644, "0.0306"), (12345.0, "12300"),
                                         (9.996, "10.0"), (1.0, "1.00"), (-0.5, "-0.500"),
                                         (0.0, "0"), (999.6, "1000")])
def test_three_significant_figures_without_an_exponent(v: float, text: str):
    assert format_number(v) == text


@given(st.floats(min_value=1e-6, max_value=1e9))
def test_a_formatted_number_reads_back_within_half_a_unit_of_its_third_figure(v: float):
    text = format_number(v)
    assert "e" not in text
    assert abs(float(text) - v) <= 0.5 * 10 ** (math.floor(math.log10(v)) - 2) * 1.0001 + 1e-12


@pytest.mark.parametrize(("name", "v", "text"), [
    ("rte_median", 0.0306, "3.06 %"), ("rte_median", 94011715.0, ">10x"),
    ("iou_median", 12.0, "1200 %"),  # higher is better: never '>10x'
    ("us_per_frame", 10001.7, "10.0 ms"), ("cf_err_median_2s", 1.497, "1.50 fr"),
    ("missed_warnings", 2.0, "2"), ("convergence_frames", math.inf, "never"),
    ("rte_median", math.nan, "-"), ("rte_median", None, "-")])
def test_values_read_in_their_units(name: str, v, text: str):
    assert format_value(name, v) == text


def _row(rank, seg, model, rte, **extra):
    return BoardRow.from_columns({
            "rank": float(rank), "rank_range": str(rank), "segmenter": seg, "model": model,
            "status": "ok", "rte_median_1_3s": rte, "rte_median_1_3s_ci_lo": rte / 2,
            "rte_median_1_3s_ci_hi": rte * 2, "rte_median": rte, "cf_err_median_2s": 2.0 * rank,
            "missed_warnings": 0.0, "us_per_frame": 1500.0 * rank,
            "convergence_frames": math.inf, **extra})


def test_the_summary_fits_100_columns_and_leaves_constant_columns_out_with_a_note():
    board = [_row(i, "keypoints", "inverse-kalman(motion=ca,adaptive=True)", 0.01 * i)
             for i in range(1, 31)]
    text = summary_table(board, "rte_median_1_3s", limit=20)
    lines = text.splitlines()
    assert max(map(len, lines)) <= 100
    assert "1.00 [0.500, 2.00]" in text  # the ranking metric in percent with its interval
    assert "missed_warnings: 0 in every row" in text and "missed" not in "".join(lines[:2])
    assert "The best 20 of 30 rows" in text
    assert sum(1 for line in lines if line.startswith("30 ")) == 0


def test_chosen_columns_are_shown_even_when_constant():
    board = [_row(1, "color", "imm", 0.02), _row(2, "color", "arima", 0.03)]
    text = summary_table(board, "rte_median_1_3s", columns=["missed_warnings"])
    assert "missed" in "".join(text.splitlines()[:2]) and "cost" not in text


def test_a_row_that_lost_sequences_is_marked():
    board = [_row(1, "color", "imm", 0.02),
             _row(2, "color", "arima", 0.03, status="failed on 1 of 2 sequences (a: boom)")]
    text = summary_table(board, "rte_median_1_3s")
    assert "2 !" in text and "1 row(s) lost sequences" in text
