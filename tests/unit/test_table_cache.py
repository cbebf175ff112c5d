"""Derived tables kept on disk (:mod:`sealehl.table_cache`): the store itself, and the three
tables that go through it (Persson's table at rest, the sliding-speed table, the effective-
medium flow factors), each equal bit for bit to the table built in memory.

Every test points the store at its own ``tmp_path`` (``SEALEHL_TABLE_CACHE`` by monkeypatch,
or a :class:`TableStore` of its own), so none reads or writes the user's folder.
"""

from __future__ import annotations

import numpy as np
import pytest

from sealehl import table_cache as tc
from sealehl.contact import persson as Pe
from sealehl.contact import psd as P
from sealehl.contact import sliding as S
from sealehl.contact.capped_rows import capped_rows
from sealehl.contact.laws import CappedWall
from sealehl.contact.table_arrays import _MEMO, persson_contact_table
from sealehl.film import effective_medium as EM
from sealehl.film.flow_factor_model import FlowFactorInputs
from sealehl.materials.library import nbr70

SURF = P.self_affine(0.8, 1e4, 1e5, 1e8, rms_height=1e-6)
MAT = nbr70()
E_STAR = 12.1e6


def modulus(omega):
    return S.plane_strain_modulus(MAT.complex_modulus(omega), MAT.bulk_modulus)


class Counting(tc.TableStore):
    """A store that counts the tables it had to build."""

    builds = 0

    def cached(self, tag, parts, build):
        def counted():
            self.builds += 1
            return build()

        return super().cached(tag, parts, counted)


def _arrays():
    return {"x": np.geomspace(1e-9, 1e-3, 7), "n": np.arange(4), "form": "corrected",
            "scale": 0.1 + 0.2}


def test_round_trip_is_exact_and_built_once(tmp_path):
    store = Counting(tmp_path / "tables")
    first = store.cached("demo/1", (SURF.q, 0.3, "a"), _arrays)
    again = store.cached("demo/1", (SURF.q, 0.3, "a"), _arrays)
    assert store.builds == 1  # the second call read the file
    assert len(list((tmp_path / "tables").glob("demo_1-*.npz"))) == 1
    for name, value in _arrays().items():
        assert np.array_equal(again[name], np.asarray(value)), name
        assert again[name].dtype == first[name].dtype, name
    assert float(again["scale"]) == 0.1 + 0.2 and str(again["form"]) == "corrected"


@pytest.mark.parametrize("damage", [b"", b"not a zip file", "truncated"])
def test_an_unreadable_file_is_rebuilt_and_replaced(tmp_path, damage):
    store = Counting(tmp_path)
    store.cached("demo/1", (1.0,), _arrays)
    (path,) = tmp_path.glob("*.npz")
    good = path.read_bytes()
    path.write_bytes(good[: len(good) // 2] if damage == "truncated" else damage)
    arrays = store.cached("demo/1", (1.0,), _arrays)
    assert store.builds == 2
    assert np.array_equal(arrays["x"], _arrays()["x"])
    assert path.read_bytes() == good  # written again, whole
    assert list(tmp_path.glob(".tmp-*")) == []  # no temporary file left behind


def test_a_file_of_another_key_is_not_used(tmp_path):
    # a file renamed onto the name of another key (or a hash prefix clash) carries its own
    # full key inside and is ignored
    store = Counting(tmp_path)
    store.cached("demo/1", (1.0,), _arrays)
    (path,) = tmp_path.glob("*.npz")
    other = store.path("demo/1", tc.table_key("demo/1", (2.0,)))
    path.rename(other)
    store.cached("demo/1", (2.0,), lambda: {"x": np.zeros(2)})
    assert store.builds == 2


def test_an_unwritable_folder_only_costs_the_rebuild(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("a file where the folder should be")
    store = Counting(blocker / "tables")
    for _ in range(2):
        assert np.array_equal(store.cached("demo/1", (1.0,), _arrays)["n"], np.arange(4))
    assert store.builds == 2


def test_every_input_changes_the_key(monkeypatch):
    base = ("demo/1", (SURF.q, 0.3, "a", 4, None))
    key = tc.table_key(*base)
    assert key == tc.table_key("demo/1", (SURF.q.copy(), 0.3, "a", 4, None))  # by value
    q = SURF.q.copy()
    q[1] = np.nextafter(q[1], np.inf)  # one ulp in one wavenumber
    changed = [
        ("demo/2", base[1]),
        ("demo/1", (q, 0.3, "a", 4, None)),
        ("demo/1", (SURF.q, np.nextafter(0.3, 1.0), "a", 4, None)),
        ("demo/1", (SURF.q, 0.3, "b", 4, None)),
        ("demo/1", (SURF.q, 0.3, "a", 5, None)),
        ("demo/1", (SURF.q, 0.3, "a", 4.0, None)),  # an int is not a float
        ("demo/1", (SURF.q.astype(np.float32), 0.3, "a", 4, None)),
        ("demo/1", (SURF.q, (0.3, "a"), 4, None)),  # nesting counts
    ]
    keys = {tc.table_key(*c) for c in changed}
    assert key not in keys and len(keys) == len(changed)
    # an edit of the code that computes tables makes new keys
    assert len(tc.code_fingerprint()) == 64
    monkeypatch.setattr(tc, "code_fingerprint", lambda: "edited")
    assert tc.table_key(*base) != key
    with pytest.raises(TypeError, match="cannot hash an input of type object"):
        tc.table_key("demo/1", (object(),))


def test_the_folder_follows_the_environment(tmp_path, monkeypatch):
    monkeypatch.setenv(tc.ENV_VAR, str(tmp_path / "here"))
    assert tc.table_store().folder == tmp_path / "here"
    monkeypatch.delenv(tc.ENV_VAR)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert tc.table_store().folder == tmp_path / "xdg" / "sealehl" / "tables"
    monkeypatch.setenv(tc.ENV_VAR, "")
    assert tc.table_store() is None


def _same_table(a, b):
    for name in ("separation", "pressure", "area"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    for name in ("E_star", "gamma", "p_area", "u0", "form"):
        assert getattr(a, name) == getattr(b, name), name
    for c in "xyd":
        assert np.array_equal(getattr(a.log_pressure, c), getattr(b.log_pressure, c)), c


def test_persson_table_from_disk_equals_the_fresh_one(tmp_path):
    fresh = Pe.contact_table(SURF, E_STAR)
    store = Counting(tmp_path)
    _MEMO.clear()
    persson_contact_table(SURF, E_STAR, store=store)
    _MEMO.clear()
    loaded = persson_contact_table(SURF, E_STAR, store=store)
    assert store.builds == 1
    _same_table(loaded, fresh)
    h = np.geomspace(1e-9, 3e-6, 50)
    assert np.array_equal(np.asarray(loaded.pressure_at(h)), np.asarray(fresh.pressure_at(h)))


def test_sliding_table_from_disk_equals_the_fresh_one(tmp_path):
    args = (SURF, modulus, 1e-6, 1e-3)
    S._CACHE.clear()
    fresh = S.sliding_contact_table(*args)  # no key: built in memory, never stored
    store = Counting(tmp_path)
    S.sliding_contact_table(*args, key="nbr70-test", store=store)
    S._CACHE.clear()
    loaded = S.sliding_contact_table(*args, key="nbr70-test", store=store)
    assert store.builds == 1
    assert np.array_equal(loaded.speeds, fresh.speeds) and len(loaded.rows) == len(fresh.rows)
    F = S.SlidingModulus.of(modulus, SURF.q0 * 1e-6, SURF.q1 * 1e-3)
    _same_table(loaded.rows[2], S.sliding_row(SURF, F, float(fresh.speeds[2])))
    for a, b in zip(loaded.rows, fresh.rows, strict=True):
        _same_table(a, b)
    h, v = np.geomspace(1e-8, 3e-6, 20), np.full(20, 3e-5)
    assert np.array_equal(np.asarray(loaded(h, v)), np.asarray(fresh(h, v)))
    # another modulus (key) is another table
    S._CACHE.clear()
    S.sliding_contact_table(*args, key="another rubber", store=store)
    assert store.builds == 2


def test_flow_factors_from_disk_equal_the_fresh_ones(tmp_path):
    law = Pe.contact_table(SURF, E_STAR)
    EM._MODELS.clear()
    fresh = EM.persson_model(FlowFactorInputs(sigma=SURF.rms_height, contact=law))
    store = Counting(tmp_path)
    inputs = FlowFactorInputs(sigma=SURF.rms_height, contact=law, store=store)
    EM._MODELS.clear()
    EM.persson_model(inputs)
    EM._MODELS.clear()
    loaded = EM.persson_model(inputs)
    assert store.builds == 1
    for a, b in zip(loaded._tables, fresh._tables, strict=True):
        assert np.array_equal(a, b)
    H = np.geomspace(1e-4, 1e3, 97)
    for f in ("pressure", "shear"):
        assert np.array_equal(np.asarray(getattr(loaded, f)(H)), np.asarray(getattr(fresh, f)(H)))
    # another rod roughness (sigma) is another table
    EM._MODELS.clear()
    EM.persson_model(inputs._replace(sigma=0.5 * SURF.rms_height))
    assert store.builds == 2


def test_capped_rows_are_the_caps_of_each_row():
    # the vectorized bisection takes the steps of CappedWall.of: equal h* and p*, exactly
    rows = S.sliding_contact_table(SURF, modulus, 1e-6, 1e-3).rows
    for k_max in (1e9, 1e13, 1e20):  # a cap inside the table, near its top, above it
        for got, ref in zip(capped_rows(rows, k_max), (CappedWall.of(r, k_max) for r in rows),
                            strict=True):
            assert (got.h_star, got.p_star) == (ref.h_star, ref.p_star), k_max


def test_cases_write_nothing_with_the_cache_off(tmp_path, monkeypatch, repo):
    import sealehl
    from sealehl.build.contact import contact_table_for_case

    case = sealehl.load_case("test_rig")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    monkeypatch.setenv(tc.ENV_VAR, "")
    _MEMO.clear()
    off = contact_table_for_case(case)
    assert not (tmp_path / "xdg").exists()
    monkeypatch.setenv(tc.ENV_VAR, str(tmp_path / "on"))
    _MEMO.clear()
    on = contact_table_for_case(case)
    assert len(list((tmp_path / "on").glob("persson-contact_1-*.npz"))) == 1
    _same_table(on, off)
