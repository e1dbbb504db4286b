"""The safe expression language: injection refused, bounds kept, values and derivatives exact."""

from __future__ import annotations

import math
import os
import time

import numpy as np
import pytest
import sympy
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from kinematica.errors import KinematicaError, ModelError
from kinematica.model.expressions import MAX_LENGTH, ExpressionError, parse_expression
from kinematica.model.files import load_mechanism
from kinematica.model.motion import ExpressionMotion
from kinematica.synthesis.design import SynthesisError
from kinematica.synthesis.function import parse_function

HOSTILE = [
    ("__import__('os').system('touch PWNED')", "attribute access (.system) is not allowed"),
    ("__import__('os')", "function '__import__' is not known"),
    ("eval('1')", "function 'eval' is not known"),
    ('exec(\'open("PWNED", "w")\')', "function 'exec' is not known"),
    ("open('PWNED', 'w')", "function 'open' is not known"),
    ("t.__class__", "attribute access (.__class__) is not allowed"),
    ("().__class__.__bases__[0].__subclasses__()", "attribute access"),
    ("(lambda: 1)()", "lambda functions are not allowed"),
    ("[t for t in (1, 2)]", "comprehensions are not allowed"),
    ("sum(t for t in (1, 2))", "function 'sum' is not known"),
    ("{1: 2}", "lists, tuples, sets and dictionaries are not allowed"),
    ("'touch PWNED'", "strings are not allowed"),
    ("f'{t}'", "strings are not allowed"),
    ("t[0]", "subscripts ([...]) are not allowed"),
    ("foo(t)", "function 'foo' is not known"),
    ("sin(t, x=1)", "keyword arguments are not allowed"),
    ("os", "name 'os' is not a known variable; known: t"),
    ("9**9**9", "exponent"),
    ("2**1000", "exponent 1000 is too large"),
    ("1e200 * 1e200", "is not finite"),
    ("1e999", "not finite"),
    ("1/0", "division by zero"),
    ("exp(1000)", "overflows"),
    ("t if t else 1", "conditional expressions"),
    ("t > 1", "comparisons"),
    ("(t := 3)", "assignments"),
    ("t ^ 2", "write '**' for powers"),
    ("t % 2", "'%' is not allowed"),
    ("sine(t)", "did you mean 'sin'?"),
    ("sin", "must be called"),
    ("atan2(t)", "atan2 takes 2 arguments, got 1"),
    ("1j * t", "complex numbers are not allowed"),
    ("t +", "cannot read the expression"),
    ("", "the expression is empty"),
    ("t" + "+t" * 1200, "too long"),
    ("+".join(["t"] * 600), "too large"),
    ("(" * 250 + "t" + ")" * 250, "cannot read the expression"),
    ("sin(" * 80 + "t" + ")" * 80, "nested too deeply"),
    ("t**t**t**t**t", "powers are nested too deeply"),
    ("None", "is not a number"),
    ("True + t", "is not a number"),
]


@pytest.mark.parametrize(("text", "reason"), HOSTILE)
def test_hostile_expressions_are_refused_with_the_construct_named(text, reason, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    t0 = time.perf_counter()
    with pytest.raises(ExpressionError) as e:
        parse_expression(text, ("t",))
    assert time.perf_counter() - t0 < 2.0
    assert reason in str(e.value)
    assert isinstance(e.value, KinematicaError) and isinstance(e.value, ModelError)
    assert isinstance(e.value, ValueError)
    assert list(tmp_path.iterdir()) == []  # nothing was created


def test_non_text_is_refused():
    with pytest.raises(ExpressionError, match="must be text"):
        parse_expression(3.0)


def test_synthesis_function_refuses_injection_without_running_it(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    for text in ("__import__('os').system('touch PWNED')", "x.real", "os", "9**9**9"):
        with pytest.raises(SynthesisError, match="the function y = f"):
            parse_function(text)
    with pytest.raises(SynthesisError, match="name 't' is not a known variable; known: x"):
        parse_function("t")
    assert not (tmp_path / "PWNED").exists()
    f = parse_function("log10(x)")
    np.testing.assert_allclose(f(np.array([1.0, 10.0, 100.0])), [0.0, 1.0, 2.0], rtol=0, atol=1e-15)
    np.testing.assert_allclose(f(2.0), math.log10(2.0), rtol=1e-15)


def test_mechanism_file_refuses_an_injected_driver_with_file_line_and_field(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    src = tmp_path / "m.yaml"
    src.write_text("""name: t
bodies: {crank: null}
joints:
  O: {type: revolute, links: [ground, crank], at: [0, 0]}
  P: {type: revolute, links: [crank, ground], at: [1, 0]}
drivers:
  d:
    type: angle
    joint: O
    motion: {type: expression, value: "__import__('os').system('touch PWNED')"}
loads:
  f: {type: torque, body: crank, expression: "open('PWNED2', 'w')"}
""")
    with pytest.raises(ModelError) as e:
        load_mechanism(src)
    msg = str(e.value)
    assert f"{src}:10: drivers.d.motion.value:" in msg and "attribute access (.system) is not allowed" in msg
    assert f"{src}:12: loads.f.expression:" in msg and "function 'open' is not known" in msg
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m.yaml"]


# --------------------------------------------------------------------------- exact values and derivatives
CLOSED_FORMS = [
    # text, f, f', f''
    (
        "0.5 + 2*pi*t + 0.1*sin(4*pi*t)",
        lambda t: 0.5 + 2 * np.pi * t + 0.1 * np.sin(4 * np.pi * t),
        lambda t: 2 * np.pi + 0.4 * np.pi * np.cos(4 * np.pi * t),
        lambda t: -1.6 * np.pi**2 * np.sin(4 * np.pi * t),
    ),
    ("3*t**2 - t**3/2", lambda t: 3 * t**2 - t**3 / 2, lambda t: 6 * t - 1.5 * t**2, lambda t: 6 - 3 * t),
    (
        "exp(-t)*cos(2*t)",
        lambda t: np.exp(-t) * np.cos(2 * t),
        lambda t: -np.exp(-t) * (np.cos(2 * t) + 2 * np.sin(2 * t)),
        lambda t: np.exp(-t) * (-3 * np.cos(2 * t) + 4 * np.sin(2 * t)),
    ),
    (
        "log(1 + t) + ln(2) + log10(e)",
        lambda t: np.log1p(t) + np.log(2) + np.log10(np.e),
        lambda t: 1 / (1 + t),
        lambda t: -1 / (1 + t) ** 2,
    ),
    ("sqrt(1 + t**2)", lambda t: np.sqrt(1 + t * t), lambda t: t / np.sqrt(1 + t * t), lambda t: (1 + t * t) ** -1.5),
    (
        "atan(t) + asin(t/2) + acos(t/3)",
        lambda t: np.arctan(t) + np.arcsin(t / 2) + np.arccos(t / 3),
        lambda t: 1 / (1 + t * t) + 1 / np.sqrt(4 - t * t) - 1 / np.sqrt(9 - t * t),
        lambda t: -2 * t / (1 + t * t) ** 2 + t / (4 - t * t) ** 1.5 - t / (9 - t * t) ** 1.5,
    ),
    (
        "sinh(t) + cosh(2*t) + tanh(t)",
        lambda t: np.sinh(t) + np.cosh(2 * t) + np.tanh(t),
        lambda t: np.cosh(t) + 2 * np.sinh(2 * t) + 1 / np.cosh(t) ** 2,
        lambda t: np.sinh(t) + 4 * np.cosh(2 * t) - 2 * np.tanh(t) / np.cosh(t) ** 2,
    ),
    (
        "atan2(sin(t), 2 + cos(t))",
        lambda t: np.arctan2(np.sin(t), 2 + np.cos(t)),
        lambda t: (2 * np.cos(t) + 1) / (5 + 4 * np.cos(t)),
        lambda t: -6 * np.sin(t) / (5 + 4 * np.cos(t)) ** 2,
    ),
    (
        "abs(t - 0.5)*t",
        lambda t: np.abs(t - 0.5) * t,
        lambda t: np.sign(t - 0.5) * (2 * t - 0.5),
        lambda t: 2 * np.sign(t - 0.5),
    ),
    (
        "-tan(t/2) + 2**t",
        lambda t: -np.tan(t / 2) + 2**t,
        lambda t: -0.5 / np.cos(t / 2) ** 2 + np.log(2) * 2**t,
        lambda t: -0.5 * np.tan(t / 2) / np.cos(t / 2) ** 2 + np.log(2) ** 2 * 2**t,
    ),
]


@pytest.mark.parametrize(("text", "f", "df", "ddf"), CLOSED_FORMS)
def test_values_and_derivatives_match_the_closed_forms(text, f, df, ddf):
    t = np.array([0.05, 0.3, 0.61, 0.97, 1.4])
    m = ExpressionMotion(text)
    v, d1, d2 = m.evaluate(t)
    np.testing.assert_allclose(v, f(t), rtol=1e-13, atol=1e-14)
    np.testing.assert_allclose(d1, df(t), rtol=1e-12, atol=1e-13)
    np.testing.assert_allclose(d2, ddf(t), rtol=1e-11, atol=1e-12)
    assert v.shape == t.shape


def test_constant_expression_broadcasts_to_the_times():
    v, d1, d2 = ExpressionMotion("pi/4").evaluate(np.zeros((3, 2)))
    assert v.shape == d1.shape == d2.shape == (3, 2)
    np.testing.assert_array_equal(v, np.pi / 4)
    np.testing.assert_array_equal(d1, 0.0)


def test_derivatives_stay_cheap_for_long_products():
    # sympy.diff of this swells to millions of terms; the forward-mode jets take milliseconds
    text = "*".join(f"sin(t+{k})" for k in range(80))
    t0 = time.perf_counter()
    v, d1, d2 = ExpressionMotion(text).evaluate(np.linspace(0.01, 1, 10_000))
    assert time.perf_counter() - t0 < 2.0
    ref = np.prod([np.sin(np.linspace(0.01, 1, 10_000) + k) for k in range(80)], axis=0)
    np.testing.assert_allclose(v, ref, rtol=1e-12)
    # d1/v = sum cot(t + k)
    tt = np.linspace(0.01, 1, 10_000)
    np.testing.assert_allclose(d1, ref * sum(1 / np.tan(tt + k) for k in range(80)), rtol=1e-8, atol=1e-40)


def test_sympy_tree_is_built_from_the_checked_tree():
    t = sympy.Symbol("t", real=True)
    e = parse_expression("0.5 + 2*pi*t - sin(4*t)/3 + e**t + log10(t)")
    assert (
        sympy.simplify(
            e.sympy()
            - (
                sympy.Rational(1, 2)
                + 2 * sympy.pi * t
                - sympy.sin(4 * t) / 3
                + sympy.exp(t)
                + sympy.log(t) / sympy.log(10)
            )
        )
        == 0
    )


def test_exponent_bounds_allow_ordinary_powers():
    e = parse_expression("t**100 + (t**2)**-3 + 2**-100 + 9**9")
    assert float(e(1.0)) == pytest.approx(2 + 2.0**-100 + 9**9, rel=1e-15)


# --------------------------------------------------------------------------- hypothesis: random trees
def _leaf():
    return st.one_of(
        st.just(("t", lambda t: t)),
        st.floats(0.1, 5.0, allow_nan=False).map(lambda c: (repr(c), lambda t, c=c: np.full_like(t, c))),
        st.just(("pi", lambda t: np.full_like(t, np.pi))),
    )


def _node(children):
    unary = st.sampled_from(
        [
            ("sin", np.sin),
            ("cos", np.cos),
            ("atan", np.arctan),
            ("tanh", np.tanh),
            ("exp", lambda v: np.exp(np.clip(v, -30, 30))),
        ]
    )
    binary = st.sampled_from([("+", np.add), ("-", np.subtract), ("*", np.multiply)])

    def un(pair):
        (name, fn), (txt, f) = pair
        if name == "exp":
            return (f"exp(atan({txt}))", lambda t: np.exp(np.arctan(f(t))))
        return (f"{name}({txt})", lambda t: fn(f(t)))

    def bi(triple):
        (op, fn), (ta, fa), (tb, fb) = triple
        return (f"({ta} {op} {tb})", lambda t: fn(fa(t), fb(t)))

    return st.one_of(
        st.tuples(unary, children).map(un),
        st.tuples(binary, children, children).map(bi),
        st.tuples(children).map(lambda p: (f"-({p[0][0]})", lambda t: -p[0][1](t))),
        st.tuples(children).map(lambda p: (f"({p[0][0]})**2", lambda t: p[0][1](t) ** 2)),
    )


TREES = st.recursive(_leaf(), _node, max_leaves=12)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(TREES)
def test_random_trees_round_trip_values_and_derivatives(tree):
    text, ref = tree
    e = parse_expression(text)
    t = np.linspace(0.1, 1.3, 7)
    np.testing.assert_allclose(e(t), ref(t), rtol=1e-11, atol=1e-11)
    v, d1, d2 = e.derivatives(t)
    np.testing.assert_array_equal(v, e(t))
    # the forward-mode derivatives against a central difference of the reference ...
    h = 1e-6
    fd = (ref(t + h) - ref(t - h)) / (2 * h)
    np.testing.assert_allclose(d1, fd, rtol=1e-5, atol=1e-5 * (1 + np.max(np.abs(fd))))
    # ... and against sympy.diff of the sympy tree built from the same checked tree
    ts = sympy.Symbol("t", real=True)
    expr = e.sympy()
    assert expr.free_symbols <= {ts}
    s1, s2 = (sympy.lambdify(ts, sympy.diff(expr, ts, n), "numpy") for n in (1, 2))  # test side only
    scale = 1 + np.max(np.abs(d2))
    np.testing.assert_allclose(d1, np.broadcast_to(s1(t), t.shape), rtol=1e-9, atol=1e-9 * scale)
    np.testing.assert_allclose(d2, np.broadcast_to(s2(t), t.shape), rtol=1e-8, atol=1e-8 * scale)


@settings(max_examples=300, deadline=None)
@given(st.text(alphabet="tx()+-*/.0123456789eE_ sincoablmpr'\"[]{},:;=<>!@#$%^&|~`\\", max_size=60))
def test_arbitrary_text_never_escapes_the_error_root(text):
    try:
        e = parse_expression(text)
    except ExpressionError as exc:
        assert str(exc)
        return
    out = e(np.linspace(0, 1, 5))
    assert out.shape == (5,)


def test_nothing_in_the_module_evaluates_text():
    import kinematica.model.expressions as mod

    src = open(mod.__file__, encoding="utf-8").read()
    code = "\n".join(line for line in src.splitlines() if not line.lstrip().startswith(("#", "*", "``")))
    body = code.split('"""', 2)[2]  # past the module docstring
    for bad in ("eval(", "exec(", "sympify(", "lambdify(", "parse_expr(", "compile("):
        assert bad not in body, bad
    assert os.path.basename(mod.__file__) == "expressions.py"
    assert MAX_LENGTH >= 1000
