"""Closed-form dynamics of serial chains by the Euler–Lagrange equations (sympy).

A chain is described joint by joint with *standard* Denavit–Hartenberg parameters
(Craig's "distal" convention, as in Spong & Vidyasagar): the transform from frame
``i-1`` to frame ``i`` is ``Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)``, joint ``i`` moves
along or about ``z_{i-1}``, and the joint variable ``q_i`` is *added* to ``theta_i``
(revolute) or to ``d_i`` (prismatic). Link ``i`` is rigidly attached to frame ``i``;
its centre of mass, inertia tensor and point masses are given in that frame.

:func:`derive` returns a frozen :class:`SymbolicDynamics` holding, simplified entry by
entry,

* ``mass_matrix`` ``M(q)`` — Horn's ``I_ij``;
* ``christoffel`` ``Γ_ijk = ½(∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i)``, symmetric in
  ``j, k``;
* ``coriolis`` — Horn's ``C_ijk`` for ``j <= k`` (``C_ijj = Γ_ijj``,
  ``C_ijk = 2 Γ_ijk`` for ``j < k``, zero below the diagonal), so that
  ``Σ_j Σ_k Γ_ijk q̇_j q̇_k = Σ_j Σ_{k>=j} C_ijk q̇_j q̇_k``;
* ``gravity`` ``G_i = ∂V/∂q_i`` with ``V = −Σ m g·r``;

so that the joint forces are ``τ_i = G_i + Σ_j M_ij q̈_j + Σ_j Σ_{k>=j} C_ijk q̇_j q̇_k``
(N·m for revolute joints, N for prismatic ones). SI units throughout: m, kg, kg·m²,
rad, m/s². :func:`horn_chain` and :func:`horn_memo_terms` reproduce Horn, Hirokawa and
Vazirani, *Dynamics of a three degree of freedom kinematic chain* (MIT AI Memo 478,
1977); docs/horn.md has the derivation and the printed equations.

This module imports nothing from the rest of :mod:`kinematica.spatial`; it reads any
chain object through :func:`as_description` (duck typing, attribute names listed there).
"""

from __future__ import annotations

import inspect
from collections import defaultdict
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import sympy as sp

from ..errors import ModelError, Problem

__all__ = [
    "LinkDescription",
    "ChainDescription",
    "SymbolicDynamics",
    "as_description",
    "derive",
    "print_equations",
    "horn_parameters",
    "horn_chain",
    "horn_memo_terms",
    "horn_memo_torques",
    "HornMemoTerms",
    "scheinman_chain",
]

JOINT_KINDS = ("revolute", "prismatic")


# --------------------------------------------------------------------------- descriptions
def _exact(x, *, angle: bool = False):
    """A sympy number/expression; floats become exact rationals (angles: multiples of π/12)."""
    if isinstance(x, sp.Basic):
        return x
    if isinstance(x, (bool, np.bool_)):
        raise TypeError(f"expected a number or a sympy expression, got {x!r}")
    if isinstance(x, (int, np.integer)):
        return sp.Integer(int(x))
    if isinstance(x, (float, np.floating)):
        v = float(x)
        if angle:
            k = v / (np.pi / 12)
            if abs(k - round(k)) < 1e-12:
                return sp.Rational(int(round(k)), 12) * sp.pi
        return sp.nsimplify(v, rational=True)
    if isinstance(x, str):
        return sp.sympify(x)
    raise TypeError(f"expected a number or a sympy expression, got {type(x).__name__} {x!r}")


def _vec3(v, what):
    m = sp.ImmutableMatrix([_exact(c) for c in np.asarray(v, dtype=object).reshape(-1)])
    if m.shape != (3, 1):
        raise ValueError(f"{what}: expected 3 components, got {m.shape[0]}")
    return m


def _mat3(v, what):
    a = np.asarray(v, dtype=object)
    if a.shape == (3,):  # principal moments
        a = np.diag(a)
    if a.shape != (3, 3):
        raise ValueError(f"{what}: expected a 3x3 tensor or 3 principal moments, got shape {a.shape}")
    return sp.ImmutableMatrix(3, 3, [_exact(c) for c in a.reshape(-1)])


@dataclass(frozen=True)
class LinkDescription:
    """One joint and the link it moves (standard DH, SI units).

    Attributes
    ----------
    a, alpha, d, theta : sympy expression or number
        DH parameters of ``Rz(theta) Tz(d) Tx(a) Rx(alpha)`` from frame ``i-1`` to frame
        ``i``: ``a``, ``d`` in m, ``alpha``, ``theta`` in rad. ``theta`` (revolute) or ``d``
        (prismatic) is the constant offset to which the joint variable is added.
    joint : {"revolute", "prismatic"}
    mass : kg
    com : shape (3,), m — centre of mass in frame ``i``.
    inertia : shape (3, 3) or (3,), kg·m² — about the centre of mass, frame ``i`` axes.
    point_masses : tuple of (mass kg, position shape (3,) m in frame ``i``)
        Concentrated masses carried by the link (a load, a motor).
    name : str
    """

    a: Any = 0
    alpha: Any = 0
    d: Any = 0
    theta: Any = 0
    joint: str = "revolute"
    mass: Any = 0
    com: Any = (0, 0, 0)
    inertia: Any = ((0, 0, 0), (0, 0, 0), (0, 0, 0))
    point_masses: tuple = ()
    name: str = ""

    def __post_init__(self):
        set_ = object.__setattr__
        for k in ("a", "d", "mass"):
            set_(self, k, _exact(getattr(self, k)))
        for k in ("alpha", "theta"):
            set_(self, k, _exact(getattr(self, k), angle=True))
        if self.joint not in JOINT_KINDS:
            raise ValueError(f"joint must be one of {JOINT_KINDS}, got {self.joint!r}")
        set_(self, "com", _vec3(self.com, "com"))
        set_(self, "inertia", _mat3(self.inertia, "inertia"))
        pms = []
        for pm in self.point_masses:
            if hasattr(pm, "mass"):
                m, p = pm.mass, getattr(pm, "position", getattr(pm, "at", None))
            else:
                m, p = pm
            pms.append((_exact(m), _vec3(p, "point mass position")))
        set_(self, "point_masses", tuple(pms))


@dataclass(frozen=True)
class ChainDescription:
    """A serial chain: links from the base outward and the gravity vector (m/s², base frame)."""

    links: tuple
    gravity: Any = (0, 0, -sp.Symbol("g", positive=True))
    name: str = ""

    def __post_init__(self):
        object.__setattr__(self, "links", tuple(self.links))
        object.__setattr__(self, "gravity", _vec3(self.gravity, "gravity"))
        problems = [
            Problem(("links", i), f"expected a LinkDescription, got {type(l).__name__}")
            for i, l in enumerate(self.links)
            if not isinstance(l, LinkDescription)
        ]
        if not self.links:
            problems.append(Problem(("links",), "a chain needs at least one joint"))
        if problems:
            raise ModelError(problems)

    @property
    def n(self) -> int:
        """Number of joints (= degrees of freedom)."""
        return len(self.links)


_ALIASES = {
    "links": ("links", "joints", "rows", "dh"),
    "a": ("a",),
    "alpha": ("alpha",),
    "d": ("d",),
    "theta": ("theta", "theta_offset", "offset"),
    "joint": ("joint", "kind", "joint_type", "type"),
    "mass": ("mass", "m"),
    "com": ("com", "center_of_mass", "centre_of_mass", "com_position", "c"),
    "inertia": ("inertia", "inertia_com", "I"),
    "point_masses": ("point_masses", "loads", "masses"),
    "gravity": ("gravity", "g"),
    "name": ("name",),
}


def _get(obj, key, default=None):
    for name in _ALIASES[key]:
        if isinstance(obj, Mapping) and name in obj:
            return obj[name]
        if not isinstance(obj, Mapping) and hasattr(obj, name):
            v = getattr(obj, name)
            return v() if callable(v) and key == "links" else v
    return default


def as_description(chain) -> ChainDescription:
    """A :class:`ChainDescription` from any object (or mapping) exposing DH rows.

    Accepted attributes (first match wins): the chain has ``links`` (or ``joints``,
    ``rows``, ``dh``) — a sequence of rows — and optionally ``gravity`` (3-vector, m/s²,
    base frame; default ``(0, 0, -g)`` with a symbol ``g``) and ``name``. Each row has
    ``a``, ``alpha``, ``d`` and ``theta`` (or ``theta_offset``/``offset``), standard DH,
    m and rad; ``joint`` (or ``kind``, ``joint_type``, ``type``): ``"revolute"``/``"R"`` or
    ``"prismatic"``/``"P"`` (an enum's ``.value``/``.name`` is read too); ``mass`` (kg);
    ``com`` (or ``center_of_mass``, ``centre_of_mass``, ``com_position``), shape (3,), m,
    in the link frame; ``inertia`` (or ``inertia_com``), 3×3 about the centre of mass in
    the link frame, kg·m²; ``point_masses`` (or ``loads``): pairs ``(mass, position)`` or
    objects with ``mass`` and ``position``. An object with a ``symbolic_description()``
    method is asked for its description instead. Floats become exact rationals.
    """
    if isinstance(chain, ChainDescription):
        return chain
    if hasattr(chain, "symbolic_description"):
        return as_description(chain.symbolic_description())
    rows = _get(chain, "links")
    if rows is None:
        raise ModelError(
            [
                Problem(
                    (),
                    f"{type(chain).__name__} exposes no DH rows (expected one of the attributes {_ALIASES['links']})",
                )
            ]
        )
    links, problems = [], []
    for i, r in enumerate(rows):
        if isinstance(r, LinkDescription):
            links.append(r)
            continue
        kind = _get(r, "joint", "revolute")
        kind = getattr(kind, "value", getattr(kind, "name", kind)) if not isinstance(kind, str) else kind
        kind = {"r": "revolute", "p": "prismatic"}.get(str(kind).lower(), str(kind).lower())
        try:
            links.append(
                LinkDescription(
                    a=_get(r, "a", 0),
                    alpha=_get(r, "alpha", 0),
                    d=_get(r, "d", 0),
                    theta=_get(r, "theta", 0),
                    joint=kind,
                    mass=_get(r, "mass", 0),
                    com=_get(r, "com", (0, 0, 0)),
                    inertia=_get(r, "inertia", np.zeros((3, 3))),
                    point_masses=tuple(_get(r, "point_masses", ()) or ()),
                    name=str(_get(r, "name", "") or ""),
                )
            )
        except (TypeError, ValueError) as e:
            problems.append(Problem(("links", i), str(e)))
    if problems:
        raise ModelError(problems)
    g = _get(chain, "gravity")
    kw = {} if g is None else {"gravity": g}
    return ChainDescription(tuple(links), name=str(_get(chain, "name", "") or ""), **kw)


# --------------------------------------------------------------------------- derivation
def _rot_z(t):
    c, s = sp.cos(t), sp.sin(t)
    return sp.Matrix([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])


def _rot_x(t):
    c, s = sp.cos(t), sp.sin(t)
    return sp.Matrix([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]])


def _trans(x, y, z):
    return sp.Matrix([[1, 0, 0, x], [0, 1, 0, y], [0, 0, 1, z], [0, 0, 0, 1]])


def dh_transform(a, alpha, d, theta) -> sp.Matrix:
    """Standard DH link transform ``Rz(theta) Tz(d) Tx(a) Rx(alpha)``, shape (4, 4)."""
    return _rot_z(theta) * _trans(0, 0, d) * _trans(a, 0, 0) * _rot_x(alpha)


def _simplify(e, qs):
    """Expand, group terms by their monomial in the parameters, trigsimp each group."""
    e = sp.expand(e)
    if e == 0 or not e.has(*qs):
        return sp.factor_terms(e)
    groups = defaultdict(list)
    for term in sp.Add.make_args(e):
        coeff, rest = term.as_coeff_Mul()
        dep, indep = [coeff], []
        for f in sp.Mul.make_args(rest):
            (dep if f.has(*qs) else indep).append(f)
        groups[sp.Mul(*indep)].append(sp.Mul(*dep))
    simplified = sp.expand(sp.Add(*[k * _undouble(sp.trigsimp(sp.Add(*v)), qs) for k, v in groups.items()]))
    plain = sp.expand(_undouble(e, qs))
    return plain if sp.count_ops(plain) <= sp.count_ops(simplified) else simplified


def _blocks(coeffs):
    """Split an argument ``Σ k_i q_i`` (k_i >= 0 integers) into runs of consecutive q's.

    ``2 q2 + q3 -> [(1, 2), (1, 1)]`` i.e. ``(q2 + q3) + q2`` — sums of the form the memo
    abbreviates (``s23``, ``c2``).
    """
    k = list(coeffs)
    out = []
    while any(k):
        i = next(j for j, v in enumerate(k) if v)
        j = i
        while j + 1 < len(k) and k[j + 1]:
            j += 1
        out.append((i, j))
        for m in range(i, j + 1):
            k[m] -= 1
    return out


def _undouble(e, qs):
    """Rewrite ``sin``/``cos`` of multiple or non-consecutive angle sums by the addition
    formulas into products of ``sin``/``cos`` of consecutive sums (``sin 2q2 -> 2 s2 c2``,
    ``cos 2(q2+q3) -> 1 - 2 s23²``, ``sin(2q2 + q3) -> s2 c23 + c2 s23``), the memo's forms.
    """

    def rewrite(f):
        arg = f.args[0]
        try:
            poly = sp.Poly(arg, *qs)
        except sp.PolynomialError:
            return f
        if poly.total_degree() != 1 or poly.coeff_monomial(1) != 0:
            return f
        k = [poly.coeff_monomial(q) for q in qs]
        if not all(v.is_integer for v in k):
            return f
        sign = 1
        if all(v <= 0 for v in k):
            k, sign = [-v for v in k], (-1 if f.func is sp.sin else 1)
        elif not all(v >= 0 for v in k):
            return f
        blocks = [sp.Add(*qs[i : j + 1]) for i, j in _blocks([int(v) for v in k])]
        if len(blocks) == 1:
            return sign * f.func(blocks[0])
        return sign * _addition(f.func, blocks)

    return e.replace(lambda x: isinstance(x, (sp.sin, sp.cos)), rewrite)


def _addition(func, blocks):
    if len(blocks) == 1:
        return func(blocks[0])
    a, rest = blocks[0], blocks[1:]
    if len(rest) == 1 and rest[0] == a:  # double angle
        return 2 * sp.sin(a) * sp.cos(a) if func is sp.sin else 1 - 2 * sp.sin(a) ** 2
    sa, ca = sp.sin(a), sp.cos(a)
    sb, cb = _addition(sp.sin, rest), _addition(sp.cos, rest)
    return sa * cb + ca * sb if func is sp.sin else ca * cb - sa * sb


@dataclass(frozen=True)
class SymbolicDynamics:
    """Closed-form equations of motion of a serial chain (all entries simplified).

    ``τ_i = G_i + Σ_j M_ij q̈_j + Σ_j Σ_{k>=j} C_ijk q̇_j q̇_k``, with
    ``Σ_{j<=k} C_ijk q̇_j q̇_k = Σ_j Σ_k Γ_ijk q̇_j q̇_k``.

    Attributes
    ----------
    description : ChainDescription
    q, qd, qdd : tuple of sympy.Symbol, length n — positions (rad or m), velocities,
        accelerations.
    mass_matrix : sympy.ImmutableMatrix, shape (n, n) — ``M_ij`` (Horn's ``I_ij``).
    christoffel : sympy.ImmutableDenseNDimArray, shape (n, n, n) — ``Γ_ijk``, symmetric
        in ``j, k``.
    coriolis : sympy.ImmutableDenseNDimArray, shape (n, n, n) — Horn's ``C_ijk``: zero for
        ``j > k``, ``Γ_ijj`` on ``j = k`` (centrifugal), ``2Γ_ijk`` for ``j < k`` (Coriolis).
    gravity : sympy.ImmutableMatrix, shape (n, 1) — ``G_i = ∂V/∂q_i``.
    kinetic_energy, potential_energy : sympy.Expr — ``T(q, q̇)``, ``V(q)`` (J).
    torque : sympy.ImmutableMatrix, shape (n, 1) — ``τ(q, q̇, q̈)``.
    parameters : tuple of sympy.Symbol — free symbols other than q, q̇, q̈, sorted by name.
    """

    description: ChainDescription
    q: tuple
    qd: tuple
    qdd: tuple
    mass_matrix: sp.ImmutableMatrix
    christoffel: sp.ImmutableDenseNDimArray
    coriolis: sp.ImmutableDenseNDimArray
    gravity: sp.ImmutableMatrix
    kinetic_energy: sp.Expr
    potential_energy: sp.Expr
    torque: sp.ImmutableMatrix
    parameters: tuple = field(default=())

    @property
    def n(self) -> int:
        return len(self.q)

    # ---- printing
    def _terms(self):
        n = self.n
        yield "inertia", [((i, j), self.mass_matrix[i, j]) for i in range(n) for j in range(i, n)]
        yield (
            "velocity",
            [
                ((i, j, k), self.coriolis[i, j, k])
                for i in range(n)
                for j in range(n)
                for k in range(j, n)
                if self.coriolis[i, j, k] != 0
            ],
        )
        yield "gravity", [((i,), self.gravity[i]) for i in range(n)]

    def _masses(self):
        masses = set()
        for link in self.description.links:
            for m in [link.mass, *(pm[0] for pm in link.point_masses)]:
                masses |= sp.sympify(m).free_symbols
            masses |= {x for x in link.inertia if isinstance(x, sp.Symbol)}
        return sorted(masses & set(self.parameters), key=str)

    def _format(self, e, sub, latex):
        """One coefficient as the memo groups it: ``m3*(a2**2*s2**2 + ...) + M3*(...)``."""
        out = (lambda x: sp.latex(x.xreplace(sub))) if latex else (lambda x: sp.sstr(x.xreplace(sub)))
        e = sp.expand(e)
        masses = self._masses()
        if e == 0 or not masses or not e.has(*masses):
            return out(sp.factor_terms(e))
        parts = sp.collect(e, masses, evaluate=False)
        pieces = []
        for k in sorted(parts, key=lambda k: (k == 1, str(k))):
            c, v = sp.factor_terms(parts[k]).as_coeff_Mul()
            if k == 1:
                pieces.append(out(c * v))
            elif isinstance(v, sp.Add):
                pieces.append(f"{out(c * k)} \\left({out(v)}\\right)" if latex else f"{out(c * k)}*({out(v)})")
            else:
                pieces.append(out(c * k * v))
        return _join(pieces)

    def _torque_pieces(self, i, sub, latex):
        n, pieces = self.n, []
        fmt = lambda e: self._format(e, sub, latex)  # noqa: E731
        sym = (lambda x: sp.latex(x)) if latex else str
        wrap = (lambda t: f"\\left({t}\\right)") if latex else (lambda t: f"({t})")
        times = " " if latex else "*"
        if self.gravity[i] != 0:
            pieces.append(wrap(fmt(self.gravity[i])))
        for j in range(n):
            if self.mass_matrix[i, j] != 0:
                pieces.append(f"{wrap(fmt(self.mass_matrix[i, j]))}{times}{sym(self.qdd[j])}")
        for j in range(n):
            for k in range(j, n):
                c = self.coriolis[i, j, k]
                if c != 0:
                    v = sym(self.qd[j] ** 2) if j == k else f"{sym(self.qd[j])}{times}{sym(self.qd[k])}"
                    pieces.append(f"{wrap(fmt(c))}{times}{v}")
        return pieces

    def text(self, abbreviate: bool = True) -> str:
        """Plain-text listing of every ``I_ij`` (upper triangle), non-zero ``C_ijk``, ``G_i``
        and the torques ``tau_i`` (1-based indices as in the memo).

        With ``abbreviate`` the memo's shorthand is used: ``s2 = sin(q2)``,
        ``c23 = cos(q2 + q3)``; ``qd``/``qdd`` are first/second time derivatives.
        """
        sub = _abbreviations(self.q) if abbreviate else {}
        name = self.description.name or "chain"
        kinds = ", ".join(f"{i + 1}:{l.joint[0].upper()}" for i, l in enumerate(self.description.links))
        lines = [
            f"Equations of motion of {name} ({self.n} joints; {kinds})",
            "tau_i = G_i + sum_j I_ij qdd_j + sum_j sum_{k>=j} C_ijk qd_j qd_k",
            "  C_ijk for j <= k: C_ijj = Gamma_ijj (centrifugal), C_ijk = 2 Gamma_ijk (Coriolis),",
            "  Gamma_ijk = (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i)/2",
        ]
        if abbreviate:
            lines.append("  notation: sN = sin(qN), cN = cos(qN), sNM = sin(qN + qM), ...")
        heads = {
            "inertia": "Inertia I_ij = M_ij (symmetric; upper triangle):",
            "velocity": "Velocity-product coefficients C_ijk (non-zero only):",
            "gravity": "Gravity G_i = dV/dq_i:",
        }
        labels = {"inertia": "I", "velocity": "C", "gravity": "G"}
        for kind, items in self._terms():
            lines += ["", heads[kind]]
            for idx, e in items:
                lines.append(f"  {labels[kind]}{''.join(str(i + 1) for i in idx)} = {self._format(e, sub, False)}")
        lines += ["", "Joint torques:"]
        for i in range(self.n):
            pieces = self._torque_pieces(i, sub, False)
            lines.append(f"  tau{i + 1} = " + ("\n      + ".join(pieces) if pieces else "0"))
        return "\n".join(lines) + "\n"

    def latex(self, abbreviate: bool = True) -> str:
        """LaTeX (an ``align*`` block) of every ``I_ij``, non-zero ``C_ijk``, ``G_i`` and ``τ_i``."""
        sub = _abbreviations(self.q, latex=True) if abbreviate else {}
        rows = []
        labels = {"inertia": "I", "velocity": "C", "gravity": "G"}
        for kind, items in self._terms():
            for idx, e in items:
                rows.append(f"{labels[kind]}_{{{''.join(str(i + 1) for i in idx)}}} &= {self._format(e, sub, True)}")
        for i in range(self.n):
            pieces = self._torque_pieces(i, sub, True)
            rows.append(f"\\tau_{{{i + 1}}} &= " + (" \\\\\n&\\quad + ".join(pieces) if pieces else "0"))
        return "\\begin{align*}\n" + " \\\\\n".join(rows) + "\n\\end{align*}\n"

    def _torque_collected(self, i):
        terms = [self.gravity[i]]
        terms += [self.mass_matrix[i, j] * self.qdd[j] for j in range(self.n)]
        terms += [self.coriolis[i, j, k] * self.qd[j] * self.qd[k] for j in range(self.n) for k in range(j, self.n)]
        return sp.Add(*[t for t in terms if t != 0])

    # ---- numerics
    def numpy_function(self, values: Mapping | None = None) -> Callable:
        """A vectorised NumPy function ``tau(q, qd, qdd) -> ndarray, shape (..., n)``.

        Parameters
        ----------
        values : mapping of sympy.Symbol or str (symbol name) to float, optional
            Numbers for every symbol in :attr:`parameters` (masses kg, lengths m,
            gravity m/s², ...). Missing ones raise ``ValueError`` naming them.

        The returned function takes ``q``, ``qd``, ``qdd`` of shape ``(..., n)`` (rad or m,
        per s, per s²), broadcasts them and returns the joint forces, shape ``(..., n)``
        (N·m or N). Its generated source is in its ``source`` attribute.
        """
        subs = _param_subs(self.parameters, values)
        exprs = [self._torque_collected(i).xreplace(subs) for i in range(self.n)]
        args = (*self.q, *self.qd, *self.qdd)
        left = sorted({s for e in exprs for s in e.free_symbols} - set(args), key=str)
        if left:
            raise ValueError(f"numpy_function: no value given for {', '.join(map(str, left))}")
        f = sp.lambdify(args, exprs, modules="numpy", cse=True)
        n = self.n

        def tau(q, qd, qdd):
            q, qd, qdd = (np.asarray(x, dtype=float) for x in (q, qd, qdd))
            for nm, x in (("q", q), ("qd", qd), ("qdd", qdd)):
                if x.ndim == 0 or x.shape[-1] != n:
                    raise ValueError(f"{nm} must have shape (..., {n}), got {x.shape}")
            out = f(*np.moveaxis(q, -1, 0), *np.moveaxis(qd, -1, 0), *np.moveaxis(qdd, -1, 0))
            shape = np.broadcast_shapes(q.shape, qd.shape, qdd.shape)[:-1]
            return np.stack([np.broadcast_to(np.asarray(o, dtype=float), shape) for o in out], axis=-1)

        tau.source = inspect.getsource(f)
        tau.__doc__ = f"Joint forces of {self.description.name or 'the chain'}, shape (..., {n})."
        return tau

    def substitute(self, values: Mapping) -> SymbolicDynamics:
        """The same equations with some parameters replaced by numbers or expressions."""
        subs = _param_subs(self.parameters, values, partial=True)
        rep = lambda e: e.xreplace(subs)  # noqa: E731
        arr = lambda A: sp.ImmutableDenseNDimArray(A.applyfunc(rep))  # noqa: E731
        mat = lambda A: sp.ImmutableMatrix(A.applyfunc(rep))  # noqa: E731
        new = dict(
            mass_matrix=mat(self.mass_matrix),
            christoffel=arr(self.christoffel),
            coriolis=arr(self.coriolis),
            gravity=mat(self.gravity),
            kinetic_energy=rep(self.kinetic_energy),
            potential_energy=rep(self.potential_energy),
            torque=mat(self.torque),
        )
        syms = set().union(*(sp.sympify(v).free_symbols for v in new.values() if hasattr(v, "free_symbols")))
        params = tuple(sorted(syms - set(self.q) - set(self.qd) - set(self.qdd), key=str))
        return SymbolicDynamics(self.description, self.q, self.qd, self.qdd, parameters=params, **new)


def _join(pieces):
    out = pieces[0]
    for p in pieces[1:]:
        out += f" - {p[1:]}" if p.startswith("-") else f" + {p}"
    return out


def _param_subs(params, values, partial=False):
    if not values:
        return {}
    by_name = {str(p): p for p in params}
    subs = {}
    for k, v in values.items():
        sym = k if isinstance(k, sp.Symbol) else by_name.get(str(k))
        if sym is None:
            if partial:
                continue
            raise ValueError(f"unknown parameter {k!r}; the equations have {sorted(by_name)}")
        subs[sym] = v if isinstance(v, sp.Basic) else sp.Float(float(v)) if not isinstance(v, int) else sp.Integer(v)
    return subs


def _abbreviations(qs, latex=False):
    """``sin(q2 + q3) -> s23`` style replacements for every subset-sum of consecutive q's."""
    n = len(qs)
    sub = {}
    for i in range(n):
        for j in range(i, n):
            arg = sp.Add(*qs[i : j + 1])
            tag = "".join(str(k + 1) for k in range(i, j + 1))
            if latex:
                sub[sp.sin(arg)] = sp.Symbol(f"s_{{{tag}}}")
                sub[sp.cos(arg)] = sp.Symbol(f"c_{{{tag}}}")
            else:
                sub[sp.sin(arg)] = sp.Symbol(f"s{tag}")
                sub[sp.cos(arg)] = sp.Symbol(f"c{tag}")
    return sub


def derive(description, *, simplify: bool = True) -> SymbolicDynamics:
    """Euler–Lagrange equations of motion of a serial chain, in closed form.

    Parameters
    ----------
    description : ChainDescription or any object :func:`as_description` accepts
    simplify : bool
        Simplify every entry (expand, group by parameter monomial, ``trigsimp``).

    Returns
    -------
    SymbolicDynamics

    Notes
    -----
    The kinetic energy of link ``i`` is ``½ m v_c·v_c + ½ ω·(R I Rᵀ) ω`` with
    ``v_c = J_v q̇`` (``J_v = ∂r_c/∂q``, exact differentiation of the DH forward
    kinematics) and ``ω = Σ_{j<=i, revolute} z_{j-1} q̇_j``; summed over links and point
    masses, ``T = ½ q̇ᵀ M(q) q̇``. Lagrange's equations
    ``d/dt ∂T/∂q̇_i − ∂T/∂q_i + ∂V/∂q_i = τ_i`` then give ``M q̈`` plus the quadratic
    velocity terms with the Christoffel symbols of ``M`` (first kind), and ``G = ∂V/∂q``
    with ``V = −Σ m g·r_c``.
    """
    desc = as_description(description)
    n = desc.n
    q = sp.symbols(f"q1:{n + 1}", real=True)
    qd = sp.symbols(f"qd1:{n + 1}", real=True)
    qdd = sp.symbols(f"qdd1:{n + 1}", real=True)
    qv = sp.Matrix(q)
    g = sp.Matrix(desc.gravity)

    # Each body's contribution to M is simplified on its own (it has the memo's natural
    # form, e.g. c2 c23 + s2 s23 -> c3); the sums are then simplified again, keeping
    # whichever form is shorter (see _simplify).
    body_simp = (lambda e: _simplify(e, q)) if simplify else sp.expand
    T = sp.eye(4)
    axes = []  # z_{i-1} of joint i, base frame
    M = sp.zeros(n, n)
    V = sp.Integer(0)
    for i, link in enumerate(desc.links):
        axes.append((link.joint, T[:3, 2]))
        theta = link.theta + (q[i] if link.joint == "revolute" else 0)
        d = link.d + (q[i] if link.joint == "prismatic" else 0)
        T = (T * dh_transform(link.a, link.alpha, d, theta)).applyfunc(
            lambda e: sp.trigsimp(sp.expand(e)) if simplify else sp.expand(e)
        )
        R, o = T[:3, :3], T[:3, 3]
        Jw = sp.zeros(3, n)
        for j, (kind, z) in enumerate(axes):
            if kind == "revolute":
                Jw[:, j] = z
        bodies = [(link.mass, sp.Matrix(link.com))] + [(m, sp.Matrix(p)) for m, p in link.point_masses]
        for m, c in bodies:
            if m == 0:
                continue
            r = o + R * c
            Jv = r.jacobian(qv)
            M += (m * (Jv.T * Jv)).applyfunc(body_simp)
            V += -m * (g.T * r)[0, 0]
        if link.inertia != sp.zeros(3, 3):
            M += (Jw.T * (R * sp.Matrix(link.inertia) * R.T) * Jw).applyfunc(body_simp)
    simp = (lambda e: _simplify(e, q)) if simplify else sp.expand
    M = M.applyfunc(simp)
    for i in range(n):
        for j in range(i):
            M[i, j] = M[j, i] if simplify else M[i, j]
    V = simp(V)
    G = sp.Matrix([simp(sp.diff(V, qi)) for qi in q])
    dM = [M.diff(qk) for qk in q]
    gam = sp.MutableDenseNDimArray.zeros(n, n, n)
    cor = sp.MutableDenseNDimArray.zeros(n, n, n)
    for i in range(n):
        for j in range(n):
            for k in range(j, n):
                e = simp(sp.Rational(1, 2) * (dM[k][i, j] + dM[j][i, k] - dM[i][j, k]))
                gam[i, j, k] = gam[i, k, j] = e
                cor[i, j, k] = e if j == k else simp(2 * e)
    qdv = sp.Matrix(qd)
    KE = sp.expand((qdv.T * M * qdv)[0, 0] / 2)
    tau = sp.Matrix(
        [
            G[i]
            + sum(M[i, j] * qdd[j] for j in range(n))
            + sum(cor[i, j, k] * qd[j] * qd[k] for j in range(n) for k in range(j, n))
            for i in range(n)
        ]
    )
    syms = set(M.free_symbols) | set(G.free_symbols) | set(V.free_symbols)
    params = tuple(sorted(syms - set(q), key=str))
    return SymbolicDynamics(
        description=desc,
        q=q,
        qd=qd,
        qdd=qdd,
        mass_matrix=sp.ImmutableMatrix(M),
        christoffel=sp.ImmutableDenseNDimArray(gam),
        coriolis=sp.ImmutableDenseNDimArray(cor),
        gravity=sp.ImmutableMatrix(G),
        kinetic_energy=KE,
        potential_energy=V,
        torque=sp.ImmutableMatrix(tau),
        parameters=params,
    )


def print_equations(chain_or_description, *, abbreviate: bool = True, latex: bool = False) -> str:
    """The closed-form equations of motion as plain text (or LaTeX), for ``kinematica arm FILE --symbolic``.

    ``chain_or_description`` is a :class:`ChainDescription`, a :class:`SymbolicDynamics`,
    or any object :func:`as_description` reads (e.g. the numeric ``SerialChain``).
    """
    dyn = chain_or_description if isinstance(chain_or_description, SymbolicDynamics) else derive(chain_or_description)
    return dyn.latex(abbreviate) if latex else dyn.text(abbreviate)


# --------------------------------------------------------------------------- Horn's chain
_HORN_NAMES = ("I1", "m2", "a2", "m3", "a3", "M2", "M3", "g1", "g2", "g3")


def horn_parameters(**overrides) -> dict:
    """The parameters of Horn's chain as positive symbols, by name, with any overrides.

    ``I1`` column inertia about the vertical (kg·m²); ``m2, a2, m3, a3`` rod masses (kg)
    and lengths (m); ``M2, M3`` point masses at the ends of links 2 and 3 (kg);
    ``g1, g2, g3`` the gravitational acceleration in the base frame (m/s², z up).
    """
    p = {k: sp.Symbol(k, positive=True) for k in _HORN_NAMES[:7]}
    p.update({k: sp.Symbol(k, real=True) for k in _HORN_NAMES[7:]})
    unknown = set(overrides) - set(p)
    if unknown:
        raise ValueError(f"unknown Horn parameters {sorted(unknown)}; expected {list(_HORN_NAMES)}")
    p.update({k: _exact(v) for k, v in overrides.items()})
    return p


def _horn_params(params):
    p = horn_parameters()
    if params:
        unknown = set(params) - set(p)
        if unknown:
            raise ValueError(f"unknown Horn parameters {sorted(unknown)}; expected {list(_HORN_NAMES)}")
        p.update(params)
    return p


def horn_chain(params: Mapping | None = None, *, d2=0, d3=0, name: str | None = None) -> ChainDescription:
    """Horn, Hirokawa & Vazirani's chain (MIT AI Memo 478) as a standard-DH description.

    Joint 1 turns the column about the vertical ``z``; joint 2 (shoulder) and joint 3
    (elbow) are parallel horizontal axes. ``θ2`` is measured from the upward vertical
    and ``θ3`` relative to link 2, as in the memo: link 2 points along
    ``(c1 s2, s1 s2, c2)``, link 3 along ``(c1 s23, s1 s23, c23)``.

    =====  ====  ========  =====  =========
    joint  a     alpha     d      theta
    =====  ====  ========  =====  =========
    1      0     −π/2      0      0
    2      a2    0         d2     −π/2
    3      a3    0         d3     0
    =====  ====  ========  =====  =========

    The column (link 1) has inertia ``I1`` about the vertical (frame-1 ``y`` axis);
    links 2 and 3 are thin uniform rods (centre of mass at ``−a/2`` on the frame's ``x``,
    inertia ``m a²/12`` about the two transverse axes); the loads ``M2``, ``M3`` sit at the
    rod ends (frame origins). ``d2``, ``d3`` are the lateral offsets along the shoulder
    and elbow axes (zero in the memo's first model; see :func:`scheinman_chain`).

    Parameters
    ----------
    params : mapping, optional
        Values (numbers or sympy expressions) for any of :func:`horn_parameters`' names;
        the rest stay symbols.
    """
    p = _horn_params(params)
    links = (
        LinkDescription(a=0, alpha=-sp.pi / 2, d=0, theta=0, mass=0, inertia=np.diag([0, p["I1"], 0]), name="column"),
        LinkDescription(
            a=p["a2"],
            alpha=0,
            d=d2,
            theta=-sp.pi / 2,
            mass=p["m2"],
            com=(-p["a2"] / 2, 0, 0),
            inertia=np.diag([0, p["m2"] * p["a2"] ** 2 / 12, p["m2"] * p["a2"] ** 2 / 12]),
            point_masses=((p["M2"], (0, 0, 0)),),
            name="upper arm",
        ),
        LinkDescription(
            a=p["a3"],
            alpha=0,
            d=d3,
            theta=0,
            mass=p["m3"],
            com=(-p["a3"] / 2, 0, 0),
            inertia=np.diag([0, p["m3"] * p["a3"] ** 2 / 12, p["m3"] * p["a3"] ** 2 / 12]),
            point_masses=((p["M3"], (0, 0, 0)),),
            name="forearm",
        ),
    )
    default = "Horn's three-link chain" + (" with offsets" if (d2 != 0 or d3 != 0) else "")
    return ChainDescription(links, gravity=(p["g1"], p["g2"], p["g3"]), name=name or default)


def scheinman_chain(params: Mapping | None = None, *, d2=None, d3=None) -> ChainDescription:
    """Horn's chain with the shoulder and elbow offsets of an MIT–Scheinman-type arm.

    The memo's second model (its figures 9–13) displaces link 2 sideways from the
    column axis along the shoulder axis (``d2``) and link 3 from link 2 along the elbow
    axis (``d3``). The memo's numbers are not legible in our copy, so the offsets are
    symbols ``d2``, ``d3`` (m) unless given. For a numeric instance the values of the
    PUMA 560 — the Unimation production version of Scheinman's MIT/Vicarm design —
    are a reasonable choice: ``d2 = 0.2435``, ``d3 = −0.0934`` m (Armstrong, Khatib &
    Burdick 1986; Corke's Robotics Toolbox ``mdl_puma560``).
    """
    d2 = sp.Symbol("d2", real=True) if d2 is None else d2
    d3 = sp.Symbol("d3", real=True) if d3 is None else d3
    return horn_chain(params, d2=d2, d3=d3, name="MIT-Scheinman-type chain (Horn's chain with offsets)")


# --------------------------------------------------------------------------- the memo's closed forms
@dataclass(frozen=True)
class HornMemoTerms:
    """The memo's coefficients, written out by hand (1-based keys as in the memo).

    ``inertia[(i, j)]`` = ``I_ij``; ``coriolis[(i, j, k)]`` = ``C_ijk`` for ``j <= k``
    (only the non-zero ones); ``gravity[i]`` = ``G_i``. Values are sympy expressions or
    NumPy arrays, whichever the inputs were.
    """

    inertia: dict
    coriolis: dict
    gravity: dict


def horn_memo_terms(params: Mapping | None = None, q=None) -> HornMemoTerms:
    """Horn, Hirokawa & Vazirani's coefficients ``I_ij``, ``C_ijk``, ``G_i`` for the chain
    without offsets: column ``I1``, thin rods ``m2, a2`` and ``m3, a3``, end masses ``M2``
    (end of link 2) and ``M3`` (load at the end of link 3), gravity ``(g1, g2, g3)``.

    Written out from the memo's link-by-link derivation (pp. 11–27): the torques needed
    to move the column, link 2 (p. 14), link 3 (p. 20), the two end masses (pp. 24–26)
    and the gravity terms in the general direction (pp. 22 and 27).

    Parameters
    ----------
    params : mapping, optional — values for :func:`horn_parameters` names (numbers,
        arrays or sympy expressions); missing ones are symbols.
    q : sequence of 3 (sympy expressions or arrays, rad), optional — default symbols
        ``q1, q2, q3``.
    """
    p = _horn_params(params)
    if q is None:
        q = sp.symbols("q1:4", real=True)
    q1, q2, q3 = q
    symbolic = any(isinstance(x, sp.Basic) for x in (q1, q2, q3))
    sin, cos = (sp.sin, sp.cos) if symbolic else (np.sin, np.cos)
    s1, c1, s2, c2, s3, c3 = sin(q1), cos(q1), sin(q2), cos(q2), sin(q3), cos(q3)
    s23, c23 = sin(q2 + q3), cos(q2 + q3)
    I1, m2, a2, m3, a3, M2, M3 = (p[k] for k in ("I1", "m2", "a2", "m3", "a3", "M2", "M3"))
    g1, g2, g3 = p["g1"], p["g2"], p["g3"]
    half, third = (
        (sp.Rational(1, 2), sp.Rational(1, 3))
        if symbolic or any(isinstance(v, sp.Basic) for v in p.values())
        else (0.5, 1 / 3)
    )

    # Column (p. 11): T11 = I1 θ̈1.
    # Link 2 (p. 14): K2 = (m2 a2²/6)(θ̇2² + s2² θ̇1²)
    #   T12 = (m2 a2²/3) [s2² θ̈1 + 2 s2 c2 θ̇1 θ̇2],  T22 = (m2 a2²/3) [θ̈2 − s2 c2 θ̇1²]
    # Link 3 (pp. 16–20): K3 = (m3/2)[(a2² s2² + a2 a3 s2 s23 + a3² s23²/3) θ̇1²
    #                                 + a2² θ̇2² + (a3²/3)(θ̇2+θ̇3)² + a2 a3 c3 θ̇2 (θ̇2+θ̇3)]
    # End of link 2, M2 (p. 24): |v|² = a2² (θ̇2² + s2² θ̇1²)
    # Load M3 (p. 25): |v|² = (a2 s2 + a3 s23)² θ̇1² + a2² θ̇2² + a3² (θ̇2+θ̇3)² + 2 a2 a3 c3 θ̇2 (θ̇2+θ̇3)
    rho3 = a2 * s2 + a3 * s23  # horizontal reach of the load
    z3 = a2 * c2 + a3 * c23  # height of the load
    inertia = {
        (1, 1): I1
        + m2 * third * a2**2 * s2**2
        + m3 * (a2**2 * s2**2 + a2 * a3 * s2 * s23 + third * a3**2 * s23**2)
        + M2 * a2**2 * s2**2
        + M3 * rho3**2,
        (1, 2): 0 * s2,
        (1, 3): 0 * s2,
        (2, 2): m2 * third * a2**2
        + m3 * (a2**2 + a2 * a3 * c3 + third * a3**2)
        + M2 * a2**2
        + M3 * (a2**2 + 2 * a2 * a3 * c3 + a3**2),
        (2, 3): m3 * (half * a2 * a3 * c3 + third * a3**2) + M3 * a3 * (a2 * c3 + a3),
        (3, 3): m3 * third * a3**2 + M3 * a3**2,
    }
    for i, j in list(inertia):
        inertia[(j, i)] = inertia[(i, j)]
    # Coriolis (θ̇1θ̇2, θ̇1θ̇3 in T1 — the ice skater) and centrifugal (θ̇1², θ̇2² in T2, T3).
    coriolis = {
        (1, 1, 2): 2 * m2 * third * a2**2 * s2 * c2
        + m3 * (2 * a2**2 * s2 * c2 + a2 * a3 * (c2 * s23 + s2 * c23) + 2 * third * a3**2 * s23 * c23)
        + 2 * M2 * a2**2 * s2 * c2
        + 2 * M3 * rho3 * z3,
        (1, 1, 3): m3 * (a2 * a3 * s2 * c23 + 2 * third * a3**2 * s23 * c23) + 2 * M3 * a3 * c23 * rho3,
        (2, 1, 1): -(
            m2 * third * a2**2 * s2 * c2
            + m3 * (a2**2 * s2 * c2 + half * a2 * a3 * (c2 * s23 + s2 * c23) + third * a3**2 * s23 * c23)
            + M2 * a2**2 * s2 * c2
            + M3 * rho3 * z3
        ),
        (2, 2, 3): -(m3 + 2 * M3) * a2 * a3 * s3,
        (2, 3, 3): -(m3 * half + M3) * a2 * a3 * s3,
        (3, 1, 1): -(m3 * (half * a2 * a3 * s2 * c23 + third * a3**2 * s23 * c23) + M3 * a3 * c23 * rho3),
        (3, 2, 2): (m3 * half + M3) * a2 * a3 * s3,
    }
    # Gravity (pp. 22, 27): P = −g·(m2 r2 + m3 r3 + M2 r_M2 + M3 r_M3), G_i = ∂P/∂θ_i.
    w2 = (m2 * half + m3 + M2 + M3) * a2  # first moment about the shoulder along link 2
    w3 = (m3 * half + M3) * a3  # first moment about the elbow along link 3
    reach = w2 * s2 + w3 * s23  # Σ m × horizontal distance from the column
    gh = g1 * c1 + g2 * s1  # gravity along the arm's horizontal direction
    gravity = {
        1: (g1 * s1 - g2 * c1) * reach,
        2: -gh * (w2 * c2 + w3 * c23) + g3 * (w2 * s2 + w3 * s23),
        3: -gh * w3 * c23 + g3 * w3 * s23,
    }
    return HornMemoTerms(inertia, coriolis, gravity)


def horn_memo_torques(params: Mapping | None, q, qd, qdd):
    """The memo's joint torques ``T_i = G_i + Σ I_ij θ̈_j + Σ_{j<=k} C_ijk θ̇_j θ̇_k``.

    Parameters
    ----------
    params : mapping — values for :func:`horn_parameters` names (floats for a numeric
        result; missing ones stay symbols).
    q, qd, qdd : array_like, shape (..., 3) — θ (rad), θ̇ (rad/s), θ̈ (rad/s²);
        or sequences of 3 sympy expressions.

    Returns
    -------
    ndarray, shape (..., 3), N·m (or a list of 3 sympy expressions for symbolic input).
    """
    symbolic = any(isinstance(x, sp.Basic) for x in (*np.ravel(np.asarray(q, dtype=object)),))
    if symbolic:
        q, qd, qdd = list(q), list(qd), list(qdd)
        parts = lambda x: x  # noqa: E731
    else:
        q, qd, qdd = (np.asarray(x, dtype=float) for x in (q, qd, qdd))
        parts = lambda x: np.moveaxis(x, -1, 0)  # noqa: E731
    Q, QD, QDD = parts(q), parts(qd), parts(qdd)
    t = horn_memo_terms(params, Q)
    tau = []
    for i in (1, 2, 3):
        ti = t.gravity[i] + sum(t.inertia[(i, j)] * QDD[j - 1] for j in (1, 2, 3))
        ti = ti + sum(c * QD[j - 1] * QD[k - 1] for (ii, j, k), c in t.coriolis.items() if ii == i)
        tau.append(ti)
    if symbolic:
        return tau
    shape = np.broadcast_shapes(q.shape, qd.shape, qdd.shape)[:-1]
    return np.stack([np.broadcast_to(np.asarray(x, dtype=float), shape) for x in tau], axis=-1)
