"""Representations: tile indices of known inputs, ranges, hashing, specs."""

import numpy as np
import pytest

from learners import OneDTiles, State, Tabular, TileCoding, make_representation


# ------------------------------------------------------------------ OneDTiles

def _one_feature(rep, x, d=0):
    """Active tile indices (0..9) of feature d when only that feature is x (others 0)."""
    obs = np.zeros(rep.n_dims)
    obs[d] = x
    key = rep.encode(obs).key
    return [t - d * rep.n_tiles for t in key if d * rep.n_tiles <= t < (d + 1) * rep.n_tiles]


@pytest.mark.parametrize("x, tiles", [
    (-1.0, [0]),            # [-1, -0.5) only; tile 1 starts at -0.8
    (-0.9, [0]),
    (-0.8, [0, 1]),         # lower bound is inclusive
    (-0.5, [1, 2]),         # upper bound of tile 0 is exclusive
    (0.0, [3, 4, 5]),       # [-0.4, 0.1), [-0.2, 0.3), [0, 0.5)
    (0.3, [5, 6]),          # 0.3 is the (exclusive) top of tile 4
    (0.95, [8, 9]),
    (1.0, [8, 9]),          # tile 8 = [0.6, 1.1), tile 9 = [0.8, 1.3)
])
def test_one_d_tiles_known_inputs(x, tiles):
    rep = OneDTiles()
    assert _one_feature(rep, x) == tiles
    assert _one_feature(rep, x, d=4) == tiles


def test_one_d_tiles_bounds_are_the_spec_decimals():
    rep = OneDTiles()
    assert rep.tile_low == [-1.0, -0.8, -0.6, -0.4, -0.2, 0.0, 0.2, 0.4, 0.6, 0.8]
    assert rep.tile_high == [-0.5, -0.3, -0.1, 0.1, 0.3, 0.5, 0.7, 0.9, 1.1, 1.3]


def test_one_d_tiles_every_value_in_range_is_covered():
    rep = OneDTiles()
    for x in np.linspace(-1.0, 1.0, 2001):
        active = list(rep.active_tiles(0, float(x)))
        assert 1 <= len(active) <= 3
        for i in active:
            assert rep.tile_low[i] <= x < rep.tile_high[i]
        for i in set(range(10)) - set(active):
            assert not (rep.tile_low[i] <= x < rep.tile_high[i])


def test_one_d_tiles_key_is_global_ids_of_all_features():
    rep = OneDTiles()
    s = rep.encode(np.array([1.0, -1.0, 0.0, -0.8, 0.3, -0.5]))
    assert isinstance(s, State)
    assert s.key == s.tiles == (8, 9, 10, 23, 24, 25, 30, 31, 45, 46, 51, 52)
    assert rep.n_features is None


def test_one_d_tiles_tolerance_and_errors():
    rep = OneDTiles()
    assert rep.encode(np.array([1 + 1e-12, -1 - 1e-12, 0, 0, 0, 0])).key == \
        rep.encode(np.array([1.0, -1.0, 0, 0, 0, 0])).key
    with pytest.raises(ValueError, match=r"dim 2 .*\[-1.0, 1.0\]"):
        rep.encode(np.array([0, 0, 1.01, 0, 0, 0]))
    with pytest.raises(ValueError, match="dim 5"):
        rep.encode(np.array([0, 0, 0, 0, 0, -2.0]))  # a missing teammate's -2 is out of range
    with pytest.raises(ValueError, match="dim 0"):
        rep.encode(np.array([np.nan, 0, 0, 0, 0, 0]))
    with pytest.raises(ValueError, match=r"shape \(6,\)"):
        rep.encode(np.zeros(5))
    with pytest.raises(ValueError, match="cover"):
        OneDTiles(n_tiles=5)  # 5 tiles reach only -1 + 0.8 + 0.5 = 0.3


# ------------------------------------------------------------------ Tabular

def test_tabular_int_and_tuple_observations():
    rep = Tabular()
    assert rep.encode(7) == State(7, (7,))
    s = rep.encode((2, -1, 3))
    assert s.key == (2, -1, 3) and len(s.tiles) == 1
    assert rep.encode(np.array([2, -1, 3])) == s
    assert rep.encode((2, -1, 3)).tiles == s.tiles  # deterministic index
    with pytest.raises(TypeError, match="ints"):
        rep.encode(np.array([0.5, 0.25]))


def test_tabular_scaled_floats_spread():
    rep = Tabular(scale=6)
    obs = np.array([1, -2, 0, 5, -6, 6]) / 6.0
    s = rep.encode(obs)
    assert s.key == (1, -2, 0, 5, -6, 6)
    # mixed radix, v_min = -6, R = 13: digits 7, 4, 6, 11, 0, 12
    index = ((((7 * 13 + 4) * 13 + 6) * 13 + 11) * 13 + 0) * 13 + 12
    assert s.tiles == (index,)
    with pytest.raises(ValueError, match=r"dim 1 .*\[-1.0, 1.0\]"):
        rep.encode(np.array([0.0, 1.5]))
    with pytest.raises(ValueError, match=r"shape \(3,\)"):
        Tabular(scale=6, n_dims=3).encode(np.zeros(2))
    with pytest.raises(ValueError, match="scale"):
        Tabular(scale=-1)


# ------------------------------------------------------------------ TileCoding

def test_tile_coding_coordinates_hand_computed():
    rep = TileCoding(2, n_tilings=4, tile_width=0.5)
    # x0 = 0.3: u = 1.3 / 0.5 = 2.6, q = floor(2.6 * 4) = 10, c_t = (10 + t) // 4 = 2, 2, 3, 3
    # x1 = -1: q = 0, c_t = (0 + 3 t) // 4 = 0, 0, 1, 2
    assert rep.tile_coords(np.array([0.3, -1.0])).tolist() == [[2, 0], [2, 0], [3, 1], [3, 2]]


def test_tile_coding_hash_follows_the_documented_formula():
    rep = TileCoding(3, n_tilings=8, tile_width=0.5, memory_size=1000)  # not a power of two
    x = np.array([0.77, -0.12, -1.0])
    coords = rep.tile_coords(x).tolist()
    m = rep.multipliers
    expected = []
    for t, c in enumerate(coords):
        h = (t * m[0] + sum(cd * m[d + 1] for d, cd in enumerate(c))) % 2 ** 64
        expected.append(((h >> 32) * 1000) >> 32)
    assert rep.encode(x).tiles == tuple(expected)


def test_tile_coding_tiles_deterministic_and_in_memory():
    a = TileCoding(8, n_tilings=8, tile_width=0.5, memory_size=2 ** 16)
    b = TileCoding(8, n_tilings=8, tile_width=0.5, memory_size=2 ** 16)
    rng = np.random.default_rng(3)
    for _ in range(50):
        x = rng.uniform(-1, 1, 8)
        s = a.encode(x)
        assert s == b.encode(x.copy())
        assert s.key == s.tiles and len(s.tiles) == 8
        assert all(0 <= t < 2 ** 16 for t in s.tiles)
    # fixed values: a change of the hash function must be a conscious decision (saved agents)
    assert TileCoding(2, n_tilings=4).encode([0.3, -1.0]).tiles == (2074, 10796, 64070, 50771)
    assert a.n_features == 2 ** 16 and a.n_active == 8


def test_tile_coding_generalises_locally():
    rep = TileCoding(3, n_tilings=8, tile_width=0.5)
    base = np.array([0.1, -0.3, 0.55])
    near = base + np.array([0.5 / 8 * 0.9, 0.0, 0.0])   # less than one tiling offset in one dim
    far = base + np.array([0.0, 1.0, 0.0])               # two tile widths away
    t0, t1, t2 = (set(rep.encode(v).tiles) for v in (base, near, far))
    assert len(t0 & t1) >= 7
    assert len(t0 & t2) == 0


def test_tile_coding_errors():
    rep = TileCoding(4)
    with pytest.raises(ValueError, match=r"dim 3 .*\[-1.0, 1.0\]"):
        rep.encode(np.array([0, 0, 0, 1.2]))
    with pytest.raises(ValueError, match=r"shape \(4,\)"):
        rep.encode(np.zeros(8))
    with pytest.raises(ValueError, match="dim 2"):
        rep.encode(np.array([0.5, 0.1, np.nan, 0.0]))
    with pytest.raises(ValueError, match="n_tilings"):
        TileCoding(4, n_tilings=0)


# ------------------------------------------------------------------ specs

def test_make_representation_specs():
    tab = make_representation({"kind": "tabular", "scale": 6})
    assert isinstance(tab, Tabular) and tab.scale == 6.0
    one = make_representation({"kind": "one_d_tiles"})
    assert isinstance(one, OneDTiles) and (one.n_dims, one.n_tiles, one.width, one.offset) == (6, 10, 0.5, 0.2)
    tc = make_representation({"kind": "tile_coding", "n_tilings": 8, "tile_width": 0.5, "memory_size": 2 ** 16},
                             n_dims=8)
    assert isinstance(tc, TileCoding) and (tc.n_dims, tc.n_tilings, tc.memory_size) == (8, 8, 2 ** 16)
    for rep in (tab, one, tc):
        again = make_representation(rep.spec)
        assert again.spec == rep.spec
    x = np.linspace(-1, 1, 8)
    assert make_representation(tc.spec).encode(x) == tc.encode(x)


def test_tile_coding_dimension_from_first_observation():
    rep = make_representation({"kind": "tile_coding", "n_tilings": 8, "tile_width": 0.5})  # a grid spec
    assert rep.n_dims is None
    x = np.linspace(-1, 1, 8)
    s = rep.encode(x)
    assert rep.n_dims == 8 and rep.spec["n_dims"] == 8
    assert s == TileCoding(8, n_tilings=8, tile_width=0.5).encode(x)
    with pytest.raises(ValueError, match=r"shape \(8,\)"):
        rep.encode(np.zeros(6))


def test_make_representation_errors():
    with pytest.raises(ValueError, match="kind must be one of"):
        make_representation({"kind": "neural"})
    with pytest.raises(ValueError, match="bad key"):
        make_representation({"kind": "one_d_tiles", "tiles": 3})
    with pytest.raises(TypeError, match="dict"):
        make_representation("tabular")
