"""The package gives libentrain's numbers bit for bit: every vectorised call against the C API
called directly (ctypes) on the same inputs, over contiguous, strided, reversed, transposed and
broadcast arrays, and against the C tests' golden values."""

import re

import numpy as np
import pytest

import entrain
from c_api import Batch, CApi, view
from c_api import Error as CError
from conftest import bits, source

SCHEMES = {
    "default": None,
    "table2": source("schemes", "entrain-table2.json"),
    "forms-v2": source("tests", "runtime", "data", "forms-v2.json"),
    "forms-v2-table": source("tests", "runtime", "data", "forms-v2-table.json"),
    "forms-v2-threshold-table": source("tests", "runtime", "data", "forms-v2-threshold-table.json"),
}


def load(key):
    path = SCHEMES[key]
    return entrain.Scheme.load(path) if path else entrain.Scheme.default()


@pytest.fixture(params=sorted(SCHEMES))
def pair(request, lib):
    """(the package's scheme, the C API's) for each scheme: the default, the shipped Table 2
    fit (power-table rates) and the test files of every version 2 form."""
    return load(request.param), CApi(lib, SCHEMES[request.param])


def test_threshold_and_rate_elementwise_equal_the_c_calls(pair):
    py, c = pair
    rng = np.random.default_rng(1)
    d = rng.uniform(100e-6, 800e-6, 40)
    coh = rng.uniform(0.0, 20.0, 40)
    us = rng.uniform(0.0, 3.0, 40)
    for name in py.materials:
        m = c.material(name)
        for kw, kind in ((None, 0), ("f_phi_over_weight", 1), ("f_phi_n", 2), ("gamma_n_m", 3)):
            value = coh * (1e-9 if kind == 2 else 1e-5 if kind == 3 else 1.0)
            got = py.threshold(name, d, **({kw: value} if kw else {}))
            want = [c.threshold(m, d[i], kind, value[i] if kw else 0.0) for i in range(d.size)]
            assert all(st == 0 for st, _ in want)
            assert np.array_equal(bits(got), bits([x for _, x in want])), (name, kw)
        ut = py.threshold(name, d)
        got = py.rate(name, d, us + ut, ut)
        want = [c.rate(m, d[i], us[i] + ut[i], ut[i]) for i in range(d.size)]
        assert all(st == 0 for st, _ in want)
        assert np.array_equal(bits(got), bits([x for _, x in want])), name


def test_threshold_takes_the_hosts_constants(lib):
    py, c = entrain.Scheme.default(), CApi(lib)
    k = (9.81, 1.2, 1.6e-5)
    got = py.threshold("snow", [2e-4, 4e-4], constants=entrain.Constants(*k))
    want = [c.threshold(1, d, constants=k)[1] for d in (2e-4, 4e-4)]
    assert np.array_equal(bits(got), bits(want))
    assert got[0] != py.threshold("snow", 2e-4)


def test_scalars_give_numpy_scalars_and_broadcast_like_ufuncs():
    s = entrain.Scheme.default()
    ut = s.threshold("sand", 2e-4)
    assert isinstance(ut, np.float64)
    d = np.array([2e-4, 3e-4, 4e-4])
    us = np.array([[0.4], [0.5]])
    r = s.rate("sand", d, us, s.threshold("sand", d))
    assert r.shape == (2, 3)
    assert r[1, 2] == s.rate("sand", 4e-4, 0.5, s.threshold("sand", 4e-4))
    with pytest.raises(ValueError, match="could not be broadcast"):
        s.rate("sand", d, np.ones(2), 0.2)
    assert s.threshold("sand", np.zeros((0, 3)) + 2e-4).shape == (0, 3)


LAUNCH_OPTIONS = [
    {},
    {"transform": 1},
    {"model": 1},
    {"model": 2, "transform": 1},
    {"purpose": 77},
    {"constants": (9.81, 1.2, 1.6e-5)},
]


@pytest.mark.parametrize("opts", LAUNCH_OPTIONS, ids=lambda o: ",".join(f"{k}={v}" for k, v in o.items()) or "defaults")
def test_launch_1d_equals_one_c_batch(pair, opts):
    py, c = pair
    rng = np.random.default_rng(2)
    us = rng.uniform(0.2, 1.5, 1500)
    kw = dict(opts)
    model, transform = kw.pop("model", 0), kw.pop("transform", 0)
    for name in py.materials:
        got = py.sample_launch(name, 2026, 17, us, 250e-6, id_base=123456789, model=model, transform=transform, **kw)
        want, st, _ = c.launch_flat(c.material(name), us, 250e-6, 123456789, 2026, 17, model=model,
                                    transform=transform, **kw)
        assert st == 0
        for g, w in zip(got, want):
            assert np.array_equal(bits(g), bits(w)), (name, opts)


@pytest.mark.parametrize("layout", ["every-third", "reversed", "fortran-2d", "transposed", "broadcast-3d", "int-input"])
def test_launch_of_any_layout_equals_the_c_api(lib, layout):
    """Strided, reversed, column-major and broadcast operands reach the library as views of the
    caller's memory and give exactly a flat C call over the same elements in C order."""
    py, c = load("table2"), CApi(lib, SCHEMES["table2"])
    rng = np.random.default_rng(3)
    base = rng.uniform(0.2, 1.5, 3 * 4 * 5 * 6)
    d = 300e-6
    if layout == "every-third":
        us = base[::3]
    elif layout == "reversed":
        us = base[::-1]
    elif layout == "fortran-2d":
        us = np.asfortranarray(base.reshape(12, 30))
    elif layout == "transposed":
        us = base.reshape(12, 30).T
    elif layout == "broadcast-3d":
        us = base[:20].reshape(4, 1, 5)
        d = np.array([200e-6, 300e-6, 600e-6]).reshape(1, 3, 1)
    else:
        us = np.arange(1, 30)  # integers convert to float64
    for transform in (0, 1):
        got = py.sample_launch("snow", 5, 9, us, d, id_base=1000, transform=transform)
        shape = np.broadcast_shapes(np.shape(us), np.shape(d))
        flat_us = np.broadcast_to(us, shape)
        want, st, _ = c.launch_flat(1, flat_us, np.broadcast_to(d, shape), 1000, 5, 9, transform=transform)
        assert st == 0
        for g, w in zip(got, want):
            assert g.shape == shape
            assert np.array_equal(bits(g.ravel()), bits(w)), (layout, transform)


def test_id_strides_are_the_c_batchs():
    """A host's own numbering: u*[i, j] with ids i + nx j (the C batch {nx, ny, 0, 1, nx} over a
    column-major tile) equals the transposed array with C-order ids."""
    s = entrain.Scheme.default()
    rng = np.random.default_rng(4)
    nx, ny = 7, 5
    us = rng.uniform(0.3, 0.9, (nx, ny))
    a = s.sample_launch("sand", 1, 2, us, 2e-4, id_strides=(1, nx))
    b = s.sample_launch("sand", 1, 2, np.ascontiguousarray(us.T), 2e-4)
    for x, y in zip(a, b):
        assert np.array_equal(bits(x), bits(y.T))
    with pytest.raises(ValueError, match="id_strides has 1 entries"):
        s.sample_launch("sand", 1, 2, us, 2e-4, id_strides=(1,))


def test_counts_equal_the_c_api_with_and_without_thresholds(pair):
    py, c = pair
    rng = np.random.default_rng(5)
    us = rng.uniform(0.0, 1.2, (6, 50))
    area = rng.uniform(1e-4, 1e-3, 50)
    for name in py.materials:
        m = c.material(name)
        own = py.threshold(name, 3e-4)
        ut = np.full(us.shape, own * 0.9)
        for kw, ut_view in (({}, view()), ({"u_star_t_m_s": ut}, view(ut, 50, 1))):
            for weight in (1.0, 3.5):
                got, ex = py.sample_counts(name, 11, 3, us, 3e-4, area, 1e-3, id_base=40, super_particle_weight=weight,
                                           return_expected=True, **kw)
                out, oe = np.empty(us.shape), np.empty(us.shape)
                dd = np.array(3e-4)
                st, _ = c.counts(m, c.options(weight=weight), 11, 3, Batch(6, 50, 40, 50, 1), view(us, 50, 1),
                                 view(dd, 0, 0), ut_view, view(area, 0, 1), 1e-3, view(out, 50, 1), view(oe, 50, 1))
                assert st == 0
                assert np.array_equal(bits(got), bits(out)) and np.array_equal(bits(ex), bits(oe)), (name, kw, weight)


def test_bad_elements_are_nan_and_counted_as_in_c(lib):
    py, c = entrain.Scheme.default(), CApi(lib)
    us = np.array([0.5, -1.0, np.nan, 0.6, np.inf, 0.7])
    with pytest.warns(entrain.BadElementsWarning) as w:
        got = py.sample_launch("sand", 1, 1, us, 2e-4)
    want, st, n_bad = c.launch_flat(0, us, 2e-4, 0, 1, 1)
    assert st == 1 and n_bad == 3
    assert w[0].message.n_bad == 3 and w[0].message.size == 6
    assert "3 of 6 events had invalid input" in str(w[0].message)
    for g, x in zip(got, want):
        assert np.array_equal(bits(g), bits(x))
        assert np.isnan(g).tolist() == [False, True, True, False, True, False]
    with pytest.warns(entrain.BadElementsWarning) as w:
        counts = py.sample_counts("sand", 1, 1, us, 2e-4, 1e-4, 1e-3)
    assert w[0].message.n_bad == 3 and np.isnan(counts).sum() == 3
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error", entrain.BadElementsWarning)
        with pytest.raises(entrain.BadElementsWarning):
            py.sample_launch("sand", 1, 1, us, 2e-4)
        # Without checks there is no count and the good elements are the same bits.
        fast = py.sample_launch("sand", 1, 1, us, 2e-4, check_inputs=False)
    assert np.array_equal(bits(fast.u_m_s[[0, 3, 5]]), bits(got.u_m_s[[0, 3, 5]]))


def _golden(path):
    """The numbers of a tests/runtime/golden_*.inc file (its // comment line dropped)."""
    with open(path) as f:
        text = "".join(line for line in f if not line.lstrip().startswith("//"))
    return text, [float.fromhex(x) if "0x" in x else float(x)
                  for x in re.findall(r"-?0x[0-9a-f.]+p[+-]?\d+|-?\d+\.\d+", text)]


def test_golden_values_of_the_c_tests():
    """tests/runtime/golden_*.inc: the C tests' pinned first draws (snow, seed 2026, step 17,
    ids 123456789..; sand counts at cells 99..106)."""
    s = entrain.Scheme.default()
    text, vals = _golden(source("tests", "runtime", "golden_launch.inc"))
    transforms = [int(m) for m in re.findall(r"^\s*\{(\d+),", text, re.M)]
    rows = [vals[i:i + 9] for i in range(0, len(vals), 9)]
    assert len(rows) == len(transforms) >= 2
    for t, row in zip(transforms, rows):
        u, v, w = s.sample_launch("snow", 2026, 17, 0.5, np.full(3, 2e-4), id_base=123456789, transform=t)
        assert np.array_equal(bits(np.concatenate([u, v, w])), bits(row)), t
    counts = s.sample_counts("sand", 2026, 17, np.full(8, 0.6), 2e-4, 2e-5, 1e-3, id_base=99)
    assert counts.tolist() == _golden(source("tests", "runtime", "golden_counts.inc"))[1]


def test_threads_share_a_scheme():
    """The numerical calls release the GIL: threads on one scheme give the serial bits."""
    from concurrent.futures import ThreadPoolExecutor

    s = entrain.Scheme.default()
    us = np.linspace(0.3, 1.0, 20000)
    serial = [s.sample_launch("sand", 3, k, us, 2e-4).u_m_s for k in range(8)]
    with ThreadPoolExecutor(4) as ex:
        threaded = list(ex.map(lambda k: s.sample_launch("sand", 3, k, us, 2e-4).u_m_s, range(8)))
    assert all(np.array_equal(bits(a), bits(b)) for a, b in zip(serial, threaded))


def test_out_arrays_are_written_in_place_with_the_same_bits():
    s = entrain.Scheme.default()
    us = np.linspace(0.3, 1.0, 60).reshape(6, 10)
    fresh = s.sample_launch("snow", 4, 5, us, 2e-4, transform=1)
    buf = np.zeros((3, 10, 6)).transpose(0, 2, 1)  # strided views of one block
    got = s.sample_launch("snow", 4, 5, us, 2e-4, transform=1, out=(buf[0], buf[1], buf[2]))
    assert got.u_m_s is buf[0] or np.shares_memory(got.u_m_s, buf)
    for g, f in zip((buf[0], buf[1], buf[2]), fresh):
        assert np.array_equal(bits(g), bits(f))
    counts = np.empty((6, 10))
    assert s.sample_counts("sand", 1, 2, us, 2e-4, 1e-4, 1e-3, out=counts) is counts
    assert np.array_equal(bits(counts), bits(s.sample_counts("sand", 1, 2, us, 2e-4, 1e-4, 1e-3)))
    # An output that is also an input: the input is read as it was.
    u = us.copy()
    s.sample_launch("snow", 4, 5, u, 2e-4, transform=1, out=(u, np.empty_like(u), np.empty_like(u)))
    assert np.array_equal(bits(u), bits(fresh.u_m_s))
    with pytest.raises(ValueError, match=r"out\[1\] must have the broadcast shape \(6, 10\)"):
        s.sample_launch("snow", 4, 5, us, 2e-4, out=(np.empty((6, 10)), np.empty(60), np.empty((6, 10))))
    with pytest.raises(ValueError, match="must be a float64 numpy array"):
        s.sample_counts("sand", 1, 2, us, 2e-4, 1e-4, 1e-3, out=np.empty((6, 10), dtype=np.float32))
    ro = np.empty((6, 10))
    ro.flags.writeable = False
    with pytest.raises(ValueError, match="read-only"):
        s.sample_counts("sand", 1, 2, us, 2e-4, 1e-4, 1e-3, out=ro)


# ---- the calibrated domain (docs/runtime.md, "Calibrated domain") ------------------------------
# The points below sit inside, on the edge and outside the domains of the shipped Table 2 fit
# (power-table rates, eq12-diameter-powers thresholds) and of the default, which states d and
# F_phi/G (d 200-600 um, F_phi/G 0-50) but no u*: there clamp and refuse refuse every rate above
# its threshold and every launch.

DOMAIN_SCHEMES = ("default", "table2")
D_POINTS = (1e-4, 2e-4, 3.5e-4, 6e-4, 3e-3)  # below, lower edge, inside, upper edge, above
F_POINTS = (0.0, 5.0, 50.0, 200.0)  # F_phi/G: lower edge, inside, upper edge, above
RATIOS = (0.8, 1.1, 1.25, 1.6, 2.0, 5.0)  # u*/u*t: below the threshold, ..., the Table 2 edge 2, above
POLICIES = [None, "extrapolate", "clamp", "refuse", entrain.DomainPolicy.CLAMP, 3, 0]
OUTSIDE_DOMAIN = int(entrain.Status.ERR_OUTSIDE_DOMAIN)


def c_policy(policy):
    """The entrain_domain_policy value the package passes for `policy`."""
    if policy is None:
        return int(entrain.DomainPolicy.SCHEME)
    return int(entrain.DomainPolicy[policy.upper()]) if isinstance(policy, str) else int(policy)


def effective(policy):
    """The policy a call runs under on a fresh handle (whose own is extrapolate)."""
    p = c_policy(policy)
    return int(entrain.DomainPolicy.EXTRAPOLATE) if p == entrain.DomainPolicy.SCHEME else p


@pytest.fixture(params=DOMAIN_SCHEMES)
def domain_pair(request, lib):
    return load(request.param), CApi(lib, SCHEMES[request.param]), request.param


def _same_as_c(py_call, c_result):
    """A scalar Python call against the C call's (status, value, error): the same bits, or the
    same ErrOutsideDomain with the C message and pointer. Returns the status."""
    st, value, e = c_result
    if st == 0:
        assert bits(py_call()).tolist() == bits(value).tolist()
    else:
        assert st == OUTSIDE_DOMAIN, e.message
        with pytest.raises(entrain.ErrOutsideDomain) as x:
            py_call()
        assert x.value.status == st and x.value.message == e.message.decode()
        assert x.value.json_pointer == e.json_pointer.decode() != ""
    return st


def _array_same_as_c(py_call, shape, results):
    """A broadcast Python call over a grid against the C calls at its points (C order): the
    same bits, or ErrOutsideDomain at the first refused element, its index in front."""
    refused = [k for k, (st, _, _) in enumerate(results) if st != 0]
    if not refused:
        assert np.array_equal(bits(py_call()).ravel(), bits([v for _, v, _ in results]))
        return
    k = refused[0]
    index = "(" + ", ".join(str(i) for i in np.unravel_index(k, shape)) + ")"
    with pytest.raises(entrain.ErrOutsideDomain) as x:
        py_call()
    assert x.value.message == f"element {index}: " + results[k][2].message.decode()


def test_domain_is_the_c_query(pair):
    py, c = pair
    for name in py.materials:
        got, want = py.domain(name), c.domain(c.material(name))
        assert got.known is bool(want.known)
        for f in ("diameter_min_m", "diameter_max_m", "F_phi_over_weight_min", "F_phi_over_weight_max",
                  "u_star_over_threshold_min", "u_star_over_threshold_max", "u_star_min_m_s", "u_star_max_m_s"):
            assert bits(getattr(got, f)).tolist() == bits(getattr(want, f)).tolist(), (name, f)
        assert got.diameters_m == tuple(want.diameters_m[:want.n_diameters])
        assert got.F_phi_over_weight == tuple(want.F_phi_over_weight[:want.n_F_phi_over_weight])


@pytest.mark.parametrize("policy", POLICIES, ids=repr)
def test_threshold_under_each_policy_is_the_c_call(domain_pair, policy):
    py, c, _ = domain_pair
    for name in py.materials:
        m = c.material(name)
        results, values = [], {}
        for d in D_POINTS:
            for f in F_POINTS:
                r = c.threshold_with_policy(m, d, 1, f, c_policy(policy))
                st = _same_as_c(lambda: py.threshold(name, d, f_phi_over_weight=f, domain_policy=policy), r)
                outside = not 2e-4 <= d <= 6e-4 or f > 50.0
                assert st == (OUTSIDE_DOMAIN if outside and effective(policy) == entrain.DomainPolicy.REFUSE else 0)
                results.append(r)
                values[d, f] = r[1]
        _array_same_as_c(lambda: py.threshold(name, np.reshape(D_POINTS, (-1, 1)), f_phi_over_weight=F_POINTS,
                                              domain_policy=policy), (len(D_POINTS), len(F_POINTS)), results)
        if effective(policy) == entrain.DomainPolicy.CLAMP:  # the law at the nearest point of the domain
            assert values[3e-3, 5.0] == py.threshold(name, 6e-4, f_phi_over_weight=5.0) != \
                py.threshold(name, 3e-3, f_phi_over_weight=5.0)
            assert values[3.5e-4, 200.0] == py.threshold(name, 3.5e-4, f_phi_over_weight=50.0)
        # The default cohesion and gamma in N/m are placed as F_phi/G too.
        for kind, kw, value in ((0, {}, 0.0), (3, {"gamma_n_m": 1e-3}, 1e-3)):
            for d in D_POINTS:
                _same_as_c(lambda: py.threshold(name, d, domain_policy=policy, **kw),
                           c.threshold_with_policy(m, d, kind, value, c_policy(policy)))


def _rate_points(c, m):
    """(d, u*, u*t, F_phi/G, u*/u*t) at every D_POINTS x F_POINTS x RATIOS: u*t the scheme's
    threshold at (d, F) (extrapolated), so the F_POINTS put it inside, on the edge of and above
    the band of thresholds the domain's cohesions span at d."""
    pts = []
    for d in D_POINTS:
        for f in F_POINTS:
            st, ut, _ = c.threshold_with_policy(m, d, 1, f, int(entrain.DomainPolicy.EXTRAPOLATE))
            assert st == 0
            pts += [(d, r * ut, ut, f, r) for r in RATIOS]
    return np.array(pts)


def _rate_placement(key, policy, d, f, ratio):
    """(outside, refused) for a rate at the point, as the C API documents it: outside the domain
    (counted in a batch) and refused (ErrOutsideDomain; NaN in a batch) where it lies outside
    under refuse, and wherever the domain cannot place it (the default's missing u*/u*t range,
    above the threshold) under clamp and refuse; the u*/u*t axis is not checked at or below the
    threshold."""
    pol = effective(policy)
    if pol == entrain.DomainPolicy.EXTRAPOLATE:
        return False, False
    if key == "default" and ratio > 1.0:
        return True, True
    outside = not 2e-4 <= d <= 6e-4 or f > 50.0 or ratio > 2.0
    return outside, outside and pol == entrain.DomainPolicy.REFUSE


@pytest.mark.parametrize("policy", POLICIES, ids=repr)
def test_rate_and_expected_count_under_each_policy_are_the_c_calls(domain_pair, policy):
    py, c, key = domain_pair
    shape = (len(D_POINTS), len(F_POINTS), len(RATIOS))
    for name in py.materials:
        m = c.material(name)
        pts = _rate_points(c, m)
        rates, counts = [], []
        for d, us, ut, f, ratio in pts:
            r = c.rate_with_policy(m, d, us, ut, c_policy(policy))
            st = _same_as_c(lambda: py.rate(name, d, us, ut, domain_policy=policy), r)
            assert st == (OUTSIDE_DOMAIN if _rate_placement(key, policy, d, f, ratio)[1] else 0), (name, d, f, ratio)
            rates.append(r)
            e = c.expected_count_with_policy(m, d, us, ut, 1e-4, 1e-3, c_policy(policy))
            _same_as_c(lambda: py.expected_count(name, d, us, ut, 1e-4, 1e-3, domain_policy=policy), e)
            counts.append(e)
        grid = [a.reshape(shape) for a in pts[:, :3].T]
        _array_same_as_c(lambda: py.rate(name, *grid, domain_policy=policy), shape, rates)
        _array_same_as_c(lambda: py.expected_count(name, *grid, 1e-4, 1e-3, domain_policy=policy), shape, counts)


def _record(call):
    """A batched Python call's result and its BadElementsWarning (None without one)."""
    import warnings

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", entrain.BadElementsWarning)
        result = call()
    bad = [w.message for w in caught if issubclass(w.category, entrain.BadElementsWarning)]
    assert len(bad) <= 1
    return result, bad[0] if bad else None


def _same_count(warning, st, n_bad, err):
    """The package's BadElementsWarning is the C call's ENTRAIN_BAD_ELEMENTS, count and message."""
    if n_bad == 0:
        assert st == 0 and warning is None
    else:
        assert st == 1 and warning.n_bad == n_bad and warning.message == err.message.decode()


@pytest.mark.parametrize("policy", POLICIES, ids=repr)
def test_counts_under_each_policy_are_the_c_call(domain_pair, policy):
    py, c, key = domain_pair
    for name in py.materials:
        m = c.material(name)
        pts = _rate_points(c, m)
        d, us, ut = (np.ascontiguousarray(a) for a in pts[:, :3].T)
        outside, refused = np.array([_rate_placement(key, policy, *p[[0, 3, 4]]) for p in pts]).T
        n = d.size
        area = np.array(1e-4)
        for own in (False, True):  # the cells' u*t, or the material's own threshold (placed too)
            (counts, expected), w = _record(lambda: py.sample_counts(
                name, 7, 2, us, d, area, 1e-3, u_star_t_m_s=None if own else ut, id_base=5, return_expected=True,
                domain_policy=policy))
            out, oe, err = np.empty(n), np.empty(n), CError()
            st, n_bad = c.counts(m, c.options(policy=c_policy(policy)), 7, 2, Batch(n, 1, 5, 1, 0), view(us),
                                 view(d), view() if own else view(ut), view(area, 0, 0), 1e-3, view(out), view(oe), err)
            assert np.array_equal(bits(counts), bits(out)) and np.array_equal(bits(expected), bits(oe)), (name, own)
            _same_count(w, st, n_bad, err)
            if own:  # the own threshold moves the points; that they are placed is enough here
                assert (n_bad > 0) == (effective(policy) != entrain.DomainPolicy.EXTRAPOLATE)
            else:  # refused cells are NaN, clamped ones the law at the nearest point
                assert n_bad == outside.sum() and np.isnan(counts).tolist() == refused.tolist()


@pytest.mark.parametrize("policy", POLICIES, ids=repr)
@pytest.mark.parametrize("model,transform", [(0, 0), (0, 1), (1, 0)],
                         ids=["scheme-exact", "scheme-fast", "anderson-haff"])
def test_launch_under_each_policy_is_the_c_call(domain_pair, policy, model, transform):
    py, c, key = domain_pair
    for name in py.materials:
        m = c.material(name)
        dom = c.domain(m)
        lo, hi = dom.u_star_min_m_s, dom.u_star_max_m_s
        u_points = (0.5 * lo, lo, np.sqrt(lo * hi), hi, 2.0 * hi) if key == "table2" else (0.1, 0.5, 2.0)
        d, us = (a.ravel() for a in np.meshgrid(D_POINTS, u_points, indexing="ij"))
        d, us = np.tile(d, 20), np.tile(us, 20)  # several blocks of the vectorised pass
        got, w = _record(lambda: py.sample_launch(name, 3, 4, us, d, id_base=9, model=model, transform=transform,
                                                  domain_policy=policy))
        err = CError()
        want, st, n_bad = c.launch_flat(m, us, d, 9, 3, 4, err, model=model, transform=transform,
                                        policy=c_policy(policy))
        for g, x in zip(got, want):
            assert np.array_equal(bits(g), bits(x))
        _same_count(w, st, n_bad, err)
        pol = effective(policy)
        if model != 0 or pol == entrain.DomainPolicy.EXTRAPOLATE:
            assert n_bad == 0  # the classic models are no fit of the scheme and are never placed
            continue
        if key == "default":
            assert n_bad == d.size and np.isnan(got.u_m_s).all()
            continue
        outside = (d < 2e-4) | (d > 6e-4) | (us < lo) | (us > hi)
        assert n_bad == outside.sum() > 0
        refused = np.isnan(got.u_m_s)
        assert refused.tolist() == (outside if pol == entrain.DomainPolicy.REFUSE else np.zeros_like(outside)).tolist()


def test_the_schemes_own_policy_serves_calls_that_name_none(lib):
    py, c = load("table2"), CApi(lib, SCHEMES["table2"])
    assert py.domain_policy == "extrapolate"
    py.domain_policy = "clamp"
    assert c.set_domain_policy(2)[0] == 0
    assert py.domain_policy == "clamp"
    d = np.array(D_POINTS)
    assert np.array_equal(bits(py.threshold("sand", d, f_phi_over_weight=200.0)),
                          bits([c.threshold(0, x, 1, 200.0)[1] for x in D_POINTS]))
    # A call's own policy overrides the scheme's.
    assert np.array_equal(bits(py.threshold("sand", d, f_phi_over_weight=200.0, domain_policy="extrapolate")),
                          bits([c.threshold_with_policy(0, x, 1, 200.0, 1)[1] for x in D_POINTS]))
    us = np.full(d.size, 50.0)
    got, w = _record(lambda: py.sample_launch("sand", 1, 2, us, d))
    want, st, n_bad = c.launch_flat(0, us, d, 0, 1, 2)
    assert n_bad == d.size and w.n_bad == n_bad
    assert all(np.array_equal(bits(g), bits(x)) for g, x in zip(got, want))
    py.domain_policy = entrain.DomainPolicy.REFUSE
    assert py.domain_policy == "refuse"
    with pytest.raises(entrain.ErrOutsideDomain, match="element \\(0,\\): diameter_m = 0.0001 m is outside"):
        py.threshold("sand", d)
    py.domain_policy = 1
    assert py.domain_policy == "extrapolate"


def test_bad_policy_values_raise_the_c_apis_error(lib):
    py, c = entrain.Scheme.default(), CApi(lib)
    for bad in (0, 7, -1):  # a handle's policy is one of the three; the C call says which
        st, e = c.set_domain_policy(bad)
        with pytest.raises(entrain.ErrInvalidArgument) as x:
            py.domain_policy = bad
        assert st == x.value.status == entrain.Status.ERR_INVALID_ARGUMENT
        assert x.value.message == e.message.decode() and "ENTRAIN_DOMAIN_REFUSE (3)" in x.value.message
    assert py.domain_policy == "extrapolate"
    for bad in (4, -1):  # a call's: 0 (the handle's) to 3
        st, _, e = c.threshold_with_policy(0, 3e-4, 0, 0.0, bad)
        with pytest.raises(entrain.ErrInvalidArgument) as x:
            py.threshold("sand", 3e-4, domain_policy=bad)
        assert st == x.value.status and x.value.message == e.message.decode()
        st, _, e = c.rate_with_policy(0, 3e-4, 0.5, 0.2, bad)
        with pytest.raises(entrain.ErrInvalidArgument) as x:
            py.rate("sand", 3e-4, 0.5, 0.2, domain_policy=bad)
        assert st == x.value.status and x.value.message == e.message.decode()
        st, _, e = c.expected_count_with_policy(0, 3e-4, 0.5, 0.2, 1e-4, 1e-3, bad)
        with pytest.raises(entrain.ErrInvalidArgument) as x:
            py.expected_count("sand", 3e-4, 0.5, 0.2, 1e-4, 1e-3, domain_policy=bad)
        assert st == x.value.status and x.value.message == e.message.decode()
        us, d, out, err = np.array([0.5]), np.array([3e-4]), np.empty(1), CError()
        st, _ = c.counts(0, c.options(policy=bad), 1, 1, Batch(1, 1, 0, 1, 0), view(us), view(d), view(),
                         view(np.array(1e-4), 0, 0), 1e-3, view(out), view(), err)
        with pytest.raises(entrain.ErrInvalidArgument) as x:
            py.sample_counts("sand", 1, 1, us, d, 1e-4, 1e-3, domain_policy=bad)
        assert st == x.value.status and x.value.message == err.message.decode()
        err = CError()
        _, st, _ = c.launch_flat(0, us, d, 0, 1, 1, err, policy=bad)
        with pytest.raises(entrain.ErrInvalidArgument) as x:
            py.sample_launch("sand", 1, 1, us, d, domain_policy=bad)
        assert st == x.value.status and x.value.message == err.message.decode()
        assert "options.domain_policy" in x.value.message
