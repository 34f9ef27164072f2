"""``models.util.jit.bound_call`` (the integrators' copy-free calls) against the plain call of the
same Function: dense and sparse outputs, fixed inputs of every shape, a compiled library and a
Function of the virtual machine, over random inputs (hypothesis). Both routes run the same
code on the same numbers, so the results are equal bit for bit."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from limstab.models.util.jit import bound_call

X = ca.SX.sym("x", 3)
P = ca.SX.sym("p", 2, 2)
Q = ca.SX.sym("q")
VALUE = ca.vertcat(X[0] * P[0, 1] + Q, ca.sin(X[1]) * P[1, 0], X[2] ** 2 * P[1, 1])
FUNCTIONS = {
    "dense": ca.Function("dense", [X, P, Q], [VALUE]),
    "sparse Jacobian": ca.Function("sparse", [X, P, Q], [ca.jacobian(VALUE, X)]),
    "two outputs": ca.Function("two", [X, P, Q], [VALUE, ca.sum1(X)]),
}
finite = st.floats(-1e3, 1e3, allow_nan=False)


@pytest.mark.parametrize("name", sorted(FUNCTIONS))
@given(x=st.lists(finite, min_size=3, max_size=3), p=st.lists(finite, min_size=4, max_size=4),
       q=finite)
def test_bound_call_is_the_plain_call(name, x, p, q):
    f = FUNCTIONS[name]
    Pm = np.array(p).reshape(2, 2)
    g = bound_call(f, Pm, q)
    want = np.array(f(np.array(x), Pm, q)[0] if f.n_out() > 1 else f(np.array(x), Pm, q))
    got = g(np.array(x))
    assert got.shape == want.shape
    np.testing.assert_array_equal(got, want)
    assert g(np.zeros(3)) is not g(np.zeros(3))  # a new array each call


def test_bound_call_checks_the_sizes():
    with pytest.raises(ValueError, match="sizes"):
        bound_call(FUNCTIONS["dense"], np.zeros(3), 1.0)


def test_bound_call_of_a_compiled_library(tmp_path, monkeypatch):
    from limstab.models.util.jit import compiled

    monkeypatch.setenv("LIMSTAB_CACHE", str(tmp_path))
    f = FUNCTIONS["sparse Jacobian"]
    lib = compiled(f, opt="-O1")
    assert lib.class_name() == "External"
    Pm = np.array([[1.0, 2.0], [3.0, 4.0]])
    x = np.array([0.3, -0.5, 0.7])
    np.testing.assert_array_equal(bound_call(lib, Pm, 0.5)(x), np.array(f(x, Pm, 0.5)))
