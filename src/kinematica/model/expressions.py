"""The safe expression language of every formula a user writes.

Driver motions (``{type: expression, value: "0.5 + 2*pi*t"}``), expression loads (``t``) and
``kinematica synth function --f`` (``x``) are written in one small language.  User text is
data, never code: the text is parsed with :mod:`ast` and every node is checked against a
whitelist *before* anything is built, constants are folded in floats, and the result is a
small tree of tuples.  Numbers come from a NumPy evaluator that walks that tree; the exact
first and second derivatives come from the same walk in forward mode (each node carries its
value and two derivatives), whose cost is linear in the size of the formula -- symbolic
differentiation is not used on the hot path because ``sympy.diff`` of a product of 80 factors
swells to millions of terms (minutes of CPU from a 1 kB formula).  :meth:`Expression.sympy`
builds the sympy expression from the checked tree, node by node (``sympy.Symbol``,
``sympy.sin`` ...), for symbolic work and as the tests' cross-check of the derivatives.
Nothing here calls ``eval``, ``exec``, ``sympify``, ``parse_expr`` or ``lambdify``.

The language
------------
* numbers: ``2``, ``0.5``, ``1e-3`` (finite, magnitude at most 1e300);
* the variables of the context (``t`` for motions and loads, ``x`` for synthesis functions)
  and the constants ``pi`` and ``e``;
* ``+ - * / **``, unary ``-`` and ``+``, parentheses;
* the functions ``sin cos tan asin acos atan atan2(y, x) sinh cosh tanh exp log ln log10
  sqrt abs`` (``log`` and ``ln`` are the natural logarithm).

Bounds: at most :data:`MAX_LENGTH` characters, :data:`MAX_NODES` syntax nodes, nesting depth
:data:`MAX_DEPTH`, :data:`MAX_POWER_NESTING` powers inside one another; a constant exponent
has magnitude at most :data:`MAX_EXPONENT`, and every constant part of an expression must be
finite in double precision (``9**9**9`` and ``10.0**400`` are refused before any arithmetic).

Refusals raise :class:`ExpressionError` (a :class:`~kinematica.errors.ModelError`) whose
message names the refused construct, e.g. ``attribute access (.system) is not allowed`` or
``name 'os' is not a known variable; known: t``.  File loaders add the file, line and field.
"""

from __future__ import annotations

import ast
import difflib
import math
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ..errors import ModelError, Problem

__all__ = [
    "Expression",
    "ExpressionError",
    "parse_expression",
    "FUNCTIONS",
    "CONSTANTS",
    "MAX_LENGTH",
    "MAX_NODES",
    "MAX_DEPTH",
    "MAX_EXPONENT",
    "MAX_POWER_NESTING",
]

#: longest accepted expression text, characters
MAX_LENGTH = 2000
#: most syntax nodes in one expression
MAX_NODES = 500
#: deepest nesting of the syntax tree
MAX_DEPTH = 32
#: largest magnitude of a constant exponent
MAX_EXPONENT = 100.0
#: most powers nested inside one another (``a**b**c`` is 2)
MAX_POWER_NESTING = 3
#: largest magnitude of a number or of a constant part of an expression
MAX_CONSTANT = 1e300


class ExpressionError(ModelError):
    """A formula is not in the expression language; the message names the refused construct.

    Attributes
    ----------
    reason : str
        The sentence saying what is wrong (without location).
    text : str or None
        The expression as written.
    """

    what = "expression"

    def __init__(self, reason: str, text: str | None = None):
        self.reason = reason
        self.text = text
        self.problems = [Problem((), reason)]
        self.source = None
        Exception.__init__(self, reason)


def _sympy():
    import sympy

    return sympy


def _log10(x):
    sp = _sympy()
    return sp.log(x) / sp.log(10)


def _functions():
    sp = _sympy()
    return {
        "sin": (sp.sin, 1, math.sin),
        "cos": (sp.cos, 1, math.cos),
        "tan": (sp.tan, 1, math.tan),
        "asin": (sp.asin, 1, math.asin),
        "acos": (sp.acos, 1, math.acos),
        "atan": (sp.atan, 1, math.atan),
        "atan2": (sp.atan2, 2, math.atan2),
        "sinh": (sp.sinh, 1, math.sinh),
        "cosh": (sp.cosh, 1, math.cosh),
        "tanh": (sp.tanh, 1, math.tanh),
        "exp": (sp.exp, 1, math.exp),
        "log": (sp.log, 1, math.log),
        "ln": (sp.log, 1, math.log),
        "log10": (_log10, 1, math.log10),
        "sqrt": (sp.sqrt, 1, math.sqrt),
        "abs": (sp.Abs, 1, abs),
    }


#: the functions of the language (name -> number of arguments)
FUNCTIONS = {
    "sin": 1,
    "cos": 1,
    "tan": 1,
    "asin": 1,
    "acos": 1,
    "atan": 1,
    "atan2": 2,
    "sinh": 1,
    "cosh": 1,
    "tanh": 1,
    "exp": 1,
    "log": 1,
    "ln": 1,
    "log10": 1,
    "sqrt": 1,
    "abs": 1,
}
#: the named constants of the language
CONSTANTS = {"pi": math.pi, "e": math.e}

_BINOPS = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/", ast.Pow: "**"}
_REFUSED_BINOPS = {
    ast.BitXor: "'^' is not a power here; write '**' for powers",
    ast.Mod: "the operator '%' is not allowed",
    ast.FloorDiv: "the operator '//' is not allowed",
    ast.MatMult: "the operator '@' is not allowed",
    ast.LShift: "the operator '<<' is not allowed",
    ast.RShift: "the operator '>>' is not allowed",
    ast.BitOr: "the operator '|' is not allowed",
    ast.BitAnd: "the operator '&' is not allowed",
}
_REFUSED_NODES = [
    (ast.Attribute, "attribute access is not allowed"),
    (ast.Subscript, "subscripts ([...]) are not allowed"),
    (ast.Lambda, "lambda functions are not allowed"),
    ((ast.ListComp, ast.SetComp, ast.DictComp, ast.GeneratorExp), "comprehensions are not allowed"),
    ((ast.Compare, ast.BoolOp), "comparisons and logical operators are not allowed"),
    (ast.IfExp, "conditional expressions (... if ... else ...) are not allowed"),
    ((ast.List, ast.Tuple, ast.Set, ast.Dict), "lists, tuples, sets and dictionaries are not allowed"),
    (ast.NamedExpr, "assignments (:=) are not allowed"),
    (ast.JoinedStr, "strings are not allowed"),
    (ast.Starred, "starred arguments are not allowed"),
    ((ast.Await, ast.Yield, ast.YieldFrom), "await and yield are not allowed"),
]


def _describe_variables(variables):
    return ", ".join(variables) if variables else "(none)"


class _Checker:
    """Walks the :mod:`ast` tree once: refuses what is not whitelisted, folds constants in floats.

    :meth:`check` returns the node of the internal tree (tuples, below) that the NumPy
    evaluator walks; a constant part comes back folded as ``("c", value)``.

    * ``("c", value)``, ``("v", name)``;
    * ``("sum", ((sign, node), ...))`` for a chain of ``+``/``-`` (and unary minus);
    * ``("prod", ((power, node), ...))`` for a chain of ``*``/``/`` (power is 1 or -1);
    * ``("pow", base, exponent)``, ``("f", name, (args, ...))``.
    """

    def __init__(self, text, variables, description=None):
        self.text = text
        self.variables = tuple(variables)
        self.description = description
        self.nodes = 0

    def fail(self, reason, node=None):
        col = getattr(node, "col_offset", None)
        where = f" (at column {col + 1})" if col is not None else ""
        raise ExpressionError(f"in {self.text!r}: {reason}{where}", self.text)

    def segment(self, node):
        return ast.get_source_segment(self.text, node) or "a constant"

    def count(self, node, depth):
        self.nodes += 1
        if self.nodes > MAX_NODES:
            self.fail(f"the expression is too large (more than {MAX_NODES} terms and operators)")
        if depth > MAX_DEPTH:
            self.fail(f"the expression is nested too deeply (more than {MAX_DEPTH} levels)", node)

    def check(self, node, depth=0, powers=0):
        """Refuse anything outside the language; return the checked node of the internal tree."""
        self.count(node, depth)
        for kinds, reason in _REFUSED_NODES:
            if isinstance(node, kinds):
                if isinstance(node, ast.Attribute):
                    reason = f"attribute access (.{node.attr}) is not allowed"
                self.fail(reason, node)
        if isinstance(node, ast.Constant):
            v = node.value
            if isinstance(v, bool) or v is None or v is Ellipsis:
                self.fail(f"{v!r} is not a number", node)
            if isinstance(v, (str, bytes)):
                self.fail("strings are not allowed", node)
            if isinstance(v, complex):
                self.fail("complex numbers are not allowed", node)
            if isinstance(v, int):
                if abs(v) > MAX_CONSTANT:
                    self.fail(f"the number {str(v)[:20]}... is too large (at most {MAX_CONSTANT:g})", node)
                return ("c", float(v))
            if isinstance(v, float):
                if not math.isfinite(v) or abs(v) > MAX_CONSTANT:
                    self.fail(
                        f"the number {self.segment(node)!r} is not finite (at most {MAX_CONSTANT:g} in magnitude)", node
                    )
                return ("c", v)
            self.fail(f"{type(v).__name__} constants are not allowed", node)
        if isinstance(node, ast.Name):
            if node.id in self.variables:
                return ("v", node.id)
            if node.id in CONSTANTS:
                return ("c", CONSTANTS[node.id])
            if node.id in FUNCTIONS:
                self.fail(f"the function {node.id!r} must be called, e.g. {node.id}(...)", node)
            msg = f"name {node.id!r} is not a known variable; known: {_describe_variables(self.variables)}"
            close = difflib.get_close_matches(node.id, [*self.variables, *CONSTANTS, *FUNCTIONS], n=1)
            if close:
                msg += f" (did you mean {close[0]!r}?)"
            if self.description:
                msg += f"; the expression may use only {self.description}, pi and e"
            self.fail(msg, node)
        if isinstance(node, ast.UnaryOp):
            if not isinstance(node.op, (ast.USub, ast.UAdd)):
                self.fail(f"the operator {'not' if isinstance(node.op, ast.Not) else '~'!r} is not allowed", node)
            a = self.check(node.operand, depth + 1, powers)
            if isinstance(node.op, ast.UAdd):
                return a
            return ("c", -a[1]) if a[0] == "c" else ("sum", ((-1.0, a),))
        if isinstance(node, ast.BinOp):
            op = type(node.op)
            if op in _REFUSED_BINOPS:
                self.fail(_REFUSED_BINOPS[op], node)
            if op not in _BINOPS:
                self.fail(f"the operator {op.__name__} is not allowed", node)
            if op is ast.Pow:
                return self.power(node, depth, powers)
            return self.chain(node, depth, powers)
        if isinstance(node, ast.Call):
            return self.call(node, depth, powers)
        self.fail(f"{type(node).__name__} is not allowed", node)

    def chain(self, node, depth, powers):
        """A left-leaning chain of + and - (or * and /): long, not deep."""
        additive = isinstance(node.op, (ast.Add, ast.Sub))
        group = (ast.Add, ast.Sub) if additive else (ast.Mult, ast.Div)
        items = []
        cur = node
        while isinstance(cur, ast.BinOp) and isinstance(cur.op, group):
            if cur is not node:
                self.count(cur, depth)
            neg = isinstance(cur.op, (ast.Sub, ast.Div))
            items.append((-1.0 if neg else 1.0, cur.right))
            cur = cur.left
        items.append((1.0, cur))
        items.reverse()
        checked = tuple((sgn, self.check(x, depth + 1, powers)) for sgn, x in items)
        if all(n[0] == "c" for _, n in checked):
            acc = 0.0 if additive else 1.0
            for sgn, n in checked:
                try:
                    if additive:
                        acc += sgn * n[1]
                    elif sgn > 0:
                        acc *= n[1]
                    else:
                        acc /= n[1]
                except ZeroDivisionError:
                    self.fail(f"division by zero in {self.segment(node)}", node)
                if not math.isfinite(acc) or abs(acc) > MAX_CONSTANT:
                    self.fail(
                        f"the constant {self.segment(node)} is not finite (at most {MAX_CONSTANT:g} in magnitude)", node
                    )
            return ("c", acc)
        if not additive:
            for sgn, n in checked:
                if sgn < 0 and n == ("c", 0.0):
                    self.fail(f"division by zero in {self.segment(node)}", node)
        return ("sum" if additive else "prod", checked)

    def power(self, node, depth, powers):
        if powers + 1 > MAX_POWER_NESTING:
            self.fail(f"powers are nested too deeply (at most {MAX_POWER_NESTING} inside one another)", node)
        a = self.check(node.left, depth + 1, powers + 1)
        b = self.check(node.right, depth + 1, powers + 1)
        if b[0] == "c" and abs(b[1]) > MAX_EXPONENT:
            self.fail(f"the exponent {b[1]:g} is too large (at most {MAX_EXPONENT:g} in magnitude)", node)
        if a[0] == "c" and b[0] == "c":
            try:
                out = math.pow(a[1], b[1])
            except ZeroDivisionError:
                self.fail(f"division by zero in {self.segment(node)}", node)
            except (OverflowError, ValueError):
                self.fail(f"the constant {self.segment(node)} overflows or is not real", node)
            return ("c", self.finite(out, node))
        return ("pow", a, b)

    def call(self, node, depth, powers):
        if not isinstance(node.func, ast.Name):
            self.check(node.func, depth + 1, powers)  # refuses attribute access, lambdas, ...
            self.fail("only the functions of the language may be called", node)
        name = node.func.id
        if name not in FUNCTIONS:
            if name in self.variables or name in CONSTANTS:
                self.fail(f"{name!r} is not a function", node)
            msg = f"function {name!r} is not known; known functions: {', '.join(FUNCTIONS)}"
            close = difflib.get_close_matches(name, list(FUNCTIONS), n=1)
            if close:
                msg += f" (did you mean {close[0]!r}?)"
            self.fail(msg, node)
        if node.keywords:
            self.fail(f"keyword arguments are not allowed (in {name}(...))", node)
        n = FUNCTIONS[name]
        if len(node.args) != n:
            self.fail(f"{name} takes {n} argument{'s' if n != 1 else ''}, got {len(node.args)}", node)
        args = tuple(self.check(a, depth + 1, powers) for a in node.args)
        if all(a[0] == "c" for a in args):
            try:
                out = float(_MATH[name](*[a[1] for a in args]))
            except (ValueError, OverflowError, ZeroDivisionError):
                self.fail(f"{self.segment(node)} is outside the function's domain or overflows", node)
            return ("c", self.finite(out, node))
        return ("f", name, args)

    def finite(self, out, node):
        if not math.isfinite(out) or abs(out) > MAX_CONSTANT:
            self.fail(f"the constant {self.segment(node)} is not finite (at most {MAX_CONSTANT:g} in magnitude)", node)
        return out


_MATH = {
    "sin": math.sin,
    "cos": math.cos,
    "tan": math.tan,
    "asin": math.asin,
    "acos": math.acos,
    "atan": math.atan,
    "atan2": math.atan2,
    "sinh": math.sinh,
    "cosh": math.cosh,
    "tanh": math.tanh,
    "exp": math.exp,
    "log": math.log,
    "ln": math.log,
    "log10": math.log10,
    "sqrt": math.sqrt,
    "abs": abs,
}


# --------------------------------------------------------------------------- sympy, built node by node
def _sympy_of(node, symbols):
    """The sympy expression of a checked node of the internal tree, constructed node by node."""
    sp = _sympy()
    kind = node[0]
    if kind == "c":
        v = node[1]
        if v == math.pi:
            return sp.pi
        if v == math.e:
            return sp.E
        return sp.Integer(int(v)) if v.is_integer() and abs(v) < 2**53 else sp.Float(v)
    if kind == "v":
        return symbols[node[1]]
    if kind == "sum":
        return sp.Add(*[_sympy_of(n, symbols) * (1 if s > 0 else -1) for s, n in node[1]])
    if kind == "prod":
        return sp.Mul(*[_sympy_of(n, symbols) ** (1 if s > 0 else -1) for s, n in node[1]])
    if kind == "pow":
        return sp.Pow(_sympy_of(node[1], symbols), _sympy_of(node[2], symbols))
    return _functions()[node[1]][0](*[_sympy_of(a, symbols) for a in node[2]])


# --------------------------------------------------------------------------- numeric evaluation
# Each node evaluates to a jet (value, first, second derivative) with respect to one variable:
# forward-mode differentiation, exact to round-off and linear in the size of the expression
# (sympy.diff of a product of 80 factors swells to millions of terms; a jet does not).


def _chain(f0, f1, f2, a):
    """f(u) for u = a = (u, u', u''): (f, f' u', f'' u'^2 + f' u'')."""
    u, du, ddu = a
    return f0, f1 * du, f2 * du * du + f1 * ddu


def _unary(name, a):
    u = a[0]
    if name == "sin":
        s, c = np.sin(u), np.cos(u)
        return _chain(s, c, -s, a)
    if name == "cos":
        s, c = np.sin(u), np.cos(u)
        return _chain(c, -s, -c, a)
    if name == "tan":
        tn = np.tan(u)
        sec2 = 1 + tn * tn
        return _chain(tn, sec2, 2 * tn * sec2, a)
    if name == "asin":
        w = 1 - u * u
        return _chain(np.arcsin(u), 1 / np.sqrt(w), u / w**1.5, a)
    if name == "acos":
        w = 1 - u * u
        return _chain(np.arccos(u), -1 / np.sqrt(w), -u / w**1.5, a)
    if name == "atan":
        w = 1 + u * u
        return _chain(np.arctan(u), 1 / w, -2 * u / (w * w), a)
    if name == "sinh":
        sh, ch = np.sinh(u), np.cosh(u)
        return _chain(sh, ch, sh, a)
    if name == "cosh":
        sh, ch = np.sinh(u), np.cosh(u)
        return _chain(ch, sh, ch, a)
    if name == "tanh":
        th = np.tanh(u)
        w = 1 - th * th
        return _chain(th, w, -2 * th * w, a)
    if name == "exp":
        ex = np.exp(u)
        return _chain(ex, ex, ex, a)
    if name in ("log", "ln"):
        return _chain(np.log(u), 1 / u, -1 / (u * u), a)
    if name == "log10":
        k = 1 / math.log(10)
        return _chain(np.log10(u), k / u, -k / (u * u), a)
    if name == "sqrt":
        r = np.sqrt(u)
        return _chain(r, 0.5 / r, -0.25 / (r * u), a)
    if name == "abs":
        return _chain(np.abs(u), np.sign(u), 0.0, a)
    raise AssertionError(name)  # pragma: no cover - the checker admits only the functions above


def _atan2(y, x):
    (y0, y1, y2), (x0, x1, x2) = y, x
    r2 = x0 * x0 + y0 * y0
    n = x0 * y1 - y0 * x1
    dn = x0 * y2 - y0 * x2
    dr2 = 2 * (x0 * x1 + y0 * y1)
    return np.arctan2(y0, x0), n / r2, (dn * r2 - n * dr2) / (r2 * r2)


def _mul(a, b):
    return a[0] * b[0], a[1] * b[0] + a[0] * b[1], a[2] * b[0] + 2 * a[1] * b[1] + a[0] * b[2]


def _div(a, b):
    q = a[0] / b[0]
    dq = (a[1] - q * b[1]) / b[0]
    return q, dq, (a[2] - 2 * dq * b[1] - q * b[2]) / b[0]


def _pow(a, b, b_const):
    if b_const is not None:
        c = b_const
        if c == 0:
            return np.ones_like(np.asarray(a[0], dtype=float)), 0.0, 0.0
        v = np.power(a[0], c)
        p1 = c * np.power(a[0], c - 1) if c != 1 else 1.0
        p2 = c * (c - 1) * np.power(a[0], c - 2) if c not in (0, 1) else 0.0
        return v, p1 * a[1], p2 * a[1] * a[1] + p1 * a[2]
    # a**b = exp(b log a)
    v = np.power(a[0], b[0])
    lg = np.log(a[0])
    r1 = a[1] / a[0]
    w1 = b[1] * lg + b[0] * r1
    w2 = b[2] * lg + 2 * b[1] * r1 + b[0] * (a[2] / a[0] - r1 * r1)
    return v, v * w1, v * (w2 + w1 * w1)


def _jet(node, env, wrt):
    kind = node[0]
    if kind == "c":
        return node[1], 0.0, 0.0
    if kind == "v":
        return env[node[1]], (1.0 if node[1] == wrt else 0.0), 0.0
    if kind == "sum":
        v = d1 = d2 = 0.0
        for s, n in node[1]:
            a = _jet(n, env, wrt)
            if s > 0:
                v, d1, d2 = v + a[0], d1 + a[1], d2 + a[2]
            else:
                v, d1, d2 = v - a[0], d1 - a[1], d2 - a[2]
        return v, d1, d2
    if kind == "prod":
        acc = (1.0, 0.0, 0.0)
        for s, n in node[1]:
            acc = _mul(acc, _jet(n, env, wrt)) if s > 0 else _div(acc, _jet(n, env, wrt))
        return acc
    if kind == "pow":
        base, ex = _jet(node[1], env, wrt), node[2]
        if ex[0] == "c":
            return _pow(base, None, ex[1])
        return _pow(base, _jet(ex, env, wrt), None)
    name, args = node[1], node[2]
    if name == "atan2":
        return _atan2(_jet(args[0], env, wrt), _jet(args[1], env, wrt))
    return _unary(name, _jet(args[0], env, wrt))


@dataclass(frozen=True)
class Expression:
    """A parsed formula: its text, its variables and the checked tree.

    Call it with one array per variable (in the order of ``variables``) for a vectorised
    float result broadcast to the inputs' shape; :meth:`derivatives` gives the value and its
    exact first and second derivatives (forward-mode differentiation of the tree);
    :meth:`sympy` builds the sympy expression from the same tree, node by node.

    Attributes
    ----------
    text : str
        The formula as written.
    variables : tuple of str
    tree : tuple
        The checked internal tree (see :class:`_Checker`).
    """

    text: str
    variables: tuple
    tree: tuple = field(repr=False)

    def _env(self, values):
        if len(values) != len(self.variables):
            raise TypeError(
                f"expected {len(self.variables)} argument(s) ({', '.join(self.variables)}), got {len(values)}"
            )
        arrays = [np.asarray(v, dtype=float) for v in values]
        shape = np.broadcast_shapes(*(a.shape for a in arrays)) if arrays else ()
        return dict(zip(self.variables, arrays)), shape

    def derivatives(self, *values, variable: str | None = None):
        """Value, first and second derivative with respect to *variable* (default: the first).

        Returns
        -------
        value, first, second : ndarray
            Broadcast to the shape of the inputs; NaN/inf where the formula is undefined.
        """
        env, shape = self._env(values)
        wrt = variable or (self.variables[0] if self.variables else None)
        with np.errstate(all="ignore"):
            out = _jet(self.tree, env, wrt)
        return tuple(np.broadcast_to(np.asarray(o, dtype=float), shape).copy() for o in out)

    def __call__(self, *values):
        return self.derivatives(*values)[0]

    def function(self) -> Callable:
        """A vectorised NumPy function of the variables (the same as calling the expression)."""
        return self.__call__

    def sympy(self):
        """The sympy expression, built node by node from the checked tree (never from the text)."""
        sp = _sympy()
        return _sympy_of(self.tree, {v: sp.Symbol(v, real=True) for v in self.variables})


def parse_expression(text, variables=("t",), *, description: str | None = None) -> Expression:
    """Parse a formula of the expression language into an :class:`Expression`.

    Parameters
    ----------
    text : str
        The formula, e.g. ``"0.5 + 2*pi*t + 0.1*sin(4*pi*t)"``.
    variables : sequence of str
        The names the formula may use (besides ``pi``, ``e`` and the functions).
    description : str, optional
        How to name the variables in messages, e.g. ``"the time t"``.

    Raises
    ------
    ExpressionError
        Naming the refused construct: a name that is not a variable, attribute access, a
        call of an unknown function, a string, a too large exponent or expression, ...
    """
    variables = tuple(variables)
    if not isinstance(text, str):
        raise ExpressionError(f"an expression must be text, got {type(text).__name__} {text!r}"[:200])
    shown = text if len(text) <= 60 else text[:57] + "..."
    if len(text) > MAX_LENGTH:
        raise ExpressionError(
            f"the expression {shown!r} is too long ({len(text)} characters; at most {MAX_LENGTH})", text
        )
    if not text.strip():
        raise ExpressionError("the expression is empty", text)
    if "\x00" in text:
        raise ExpressionError("the expression contains a NUL character", text)
    try:
        with warnings.catch_warnings():  # e.g. "invalid escape sequence" in a (refused) string literal
            warnings.simplefilter("ignore")
            tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as exc:
        col = f" at column {exc.offset}" if exc.offset else ""
        raise ExpressionError(f"cannot read the expression {shown!r}: {exc.msg}{col}", text) from None
    except (RecursionError, MemoryError, ValueError):
        raise ExpressionError(f"the expression {shown!r} is nested too deeply", text) from None
    checker = _Checker(text.strip(), variables, description)
    try:
        checked = checker.check(tree.body)
    except RecursionError:
        raise ExpressionError(f"the expression {shown!r} is nested too deeply", text) from None
    return Expression(text, variables, checked)
