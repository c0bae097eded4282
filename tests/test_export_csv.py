"""The CSV writer of time histories writes what numpy.savetxt writes, faster."""
import numpy as np

from railexu.export import tables
from railexu.export.tables import write_csv


def test_the_csv_is_numpy_savetxt_byte_for_byte(tmp_path, monkeypatch):
    # numbers of every magnitude and sign, inf and nan, over more rows than one chunk
    monkeypatch.setattr(tables, "_CSV_CHUNK_ROWS", 7)
    rng = np.random.default_rng(3)
    data = [rng.normal(size=50) * 10.0 ** rng.integers(-12, 12, size=50), np.arange(50.0),
            np.r_[np.inf, -np.inf, np.nan, np.zeros(47)]]
    write_csv(tmp_path / "ours.csv", ["a_m", "b_s", "c_N"], data)
    np.savetxt(tmp_path / "numpy.csv", np.column_stack(data), delimiter=",", header="a_m,b_s,c_N",
               comments="", fmt="%.10g")
    assert (tmp_path / "ours.csv").read_bytes() == (tmp_path / "numpy.csv").read_bytes()


def test_an_empty_table_is_its_header(tmp_path):
    write_csv(tmp_path / "e.csv", ["t_s", "x_m"], [np.array([]), np.array([])])
    assert (tmp_path / "e.csv").read_text() == "t_s,x_m\n"


def python_text(table):
    """The reference: Python's own ``%`` operator, one row at a time."""
    row = ",".join(["%.10g"] * table.shape[1]) + "\n"
    return "".join(row % tuple(r) for r in table.tolist()).encode()


def test_the_array_formatter_is_pythons_percent_10g_for_numbers_of_every_kind():
    from railexu.export.csv_text import format_rows

    rng = np.random.default_rng(12)
    n = 40000
    ten = 10.0 ** rng.integers(-300, 300, size=n)
    kinds = [
        rng.normal(size=n) * ten,  # every magnitude the writer formats by arrays, and beyond
        rng.normal(size=n) * 10.0 ** rng.integers(-6, 12, size=n),  # fixed notation and its edges
        np.arange(n) * 5e-5,  # a solver's time axis
        np.round(rng.normal(size=n) * 1e6) / 1e4,  # short decimals: trailing zeros to strip
        (rng.integers(10**9, 10**10, size=n) + 0.5) * 10.0 ** rng.integers(-6, 6, size=n),  # near ties
        10.0 ** rng.integers(-20, 20, size=n) * (1 + 5e-11 * rng.integers(-3, 4, size=n)),  # 10^k, carries
        np.nextafter(10.0 ** rng.integers(-12, 12, size=n), rng.choice([0.0, np.inf], size=n)),
    ]
    special = np.array([0.0, -0.0, np.inf, -np.inf, np.nan, -np.nan, 5e-324, -1e-310, 1.7e308, 1e-290, 1e290,
                        9.9999999995e5, 9.99999999949999e-5, 12345678905.0, 123456789050.0, 1e10, 1e9,
                        9999999999.5, 1e-4, 9.9999999999e-5, 1e16, 1e-5, -123456789012.0, 0.5])
    for values in kinds + [np.resize(special, 4 * special.size)]:
        table = values.reshape(-1, 4)
        assert format_rows(table) == python_text(table)


def test_columns_of_nan_and_inf_over_many_blocks_are_python_s_text():
    # a running RMS is nan for its whole first time constant: whole columns of nan (and, rarely,
    # inf) are written at once, not one number at a time, and must still be Python's text
    from railexu.export.csv_text import format_rows

    rng = np.random.default_rng(5)
    table = rng.normal(size=(40_000, 5))
    table[:, 1] = np.nan
    table[::3, 2] = np.inf
    table[1::3, 2] = -np.inf
    table[::5, 3] = -np.nan
    assert format_rows(table) == python_text(table)
