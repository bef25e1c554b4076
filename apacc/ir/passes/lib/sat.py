"""A small CP-SAT model (0-1 and integer variables, linear constraints, a linear objective
to minimise, a hint) built and solved through OR-Tools' C++ core, `cp_model_helper`, for
the exact sign choice (apacc/ir/passes/lib/signs.py, docs/ir.md "signs").

OR-Tools' `cp_model` module is a thin layer over that core, but it imports pandas (0.6 s of
a 1 s compile); since OR-Tools 9.12 its `CpModel` is the core's `CpBaseModel` and its
expressions are the core's, so building the model on the core directly gives the same
model proto, hence (one worker, a fixed seed, a deterministic time limit) the same
solution.  Where the core has no model builder (older OR-Tools), `cp_model` itself is
used; `lean=False` asks for it (tests compare the two protos).
"""

from __future__ import annotations

from typing import Any


def _core():
    """OR-Tools' C++ core and its Domain, or None when the core cannot build models."""
    from ortools.sat.python import cp_model_helper as cmh

    if not hasattr(cmh, "CpBaseModel"):
        return None
    from ortools.util.python import sorted_interval_list
    return cmh, sorted_interval_list.Domain


class Model:
    """One CP-SAT model.  Variables and expressions are OR-Tools' own (`x + y >= 1` builds
    a bounded linear expression); `solve` returns the value of each variable asked for."""

    def __init__(self, lean: bool = True) -> None:
        core = _core() if lean else None
        if core is None:
            from ortools.sat.python import cp_model

            self._cp: Any = cp_model
            self._model: Any = cp_model.CpModel()
        else:
            self._cp = None
            self._cmh, self._domain = core
            self._model = self._cmh.CpBaseModel(None)

    @property
    def proto(self):
        """The model proto (for comparing the two builders)."""
        return self._model.model_proto

    def int_var(self, lb: int, ub: int, name: str):
        if self._cp is not None:
            return self._model.new_int_var(lb, ub, name)
        return (self._cmh.IntVar(self._model.model_proto).with_name(name)
                .with_domain(self._domain(lb, ub)))

    def bool_var(self, name: str):
        return self.int_var(0, 1, name) if self._cp is None else self._model.new_bool_var(name)

    def add(self, constraint) -> None:
        """Add a bounded linear expression (`a + b >= t`)."""
        if self._cp is not None:
            self._model.add(constraint)
        else:
            self._model._add_bounded_linear_expression(constraint)

    def minimize(self, expr) -> None:
        """Minimise an integer linear expression (what `CpModel.minimize` writes)."""
        if self._cp is not None:
            self._model.minimize(expr)
            return
        flat = self._cmh.FlatIntExpr(expr)
        objective = self._model.model_proto.objective
        for var in flat.vars:
            objective.vars.append(var.index)
        objective.scaling_factor = 1.0
        objective.offset = flat.offset
        objective.coeffs.extend(flat.coeffs)

    def hint(self, var, value: int) -> None:
        """Hint var == value (a variable, not a negated literal)."""
        if self._cp is not None:
            self._model.add_hint(var, value)
            return
        hint = self._model.model_proto.solution_hint
        hint.vars.append(var.index)
        hint.values.append(int(value))

    def solve(self, variables, *, seed: int, time_limit: float) -> list[int] | None:
        """Solve with one worker, `seed` and at most `time_limit` units of deterministic
        time; the values of `variables`, or None when no solution was found."""
        if self._cp is not None:
            cp = self._cp
            solver = cp.CpSolver()
            solver.parameters.num_workers = 1
            solver.parameters.random_seed = seed
            solver.parameters.max_deterministic_time = time_limit
            if solver.solve(self._model) not in (cp.OPTIMAL, cp.FEASIBLE):
                return None
            return [solver.value(v) for v in variables]
        cmh = self._cmh
        parameters = cmh.SatParameters()
        parameters.num_workers = 1
        parameters.random_seed = seed
        parameters.max_deterministic_time = time_limit
        wrapper = cmh.SolveWrapper()
        wrapper.set_parameters(parameters)
        response = wrapper.solve(self._model.model_proto)
        if response.status not in (cmh.OPTIMAL, cmh.FEASIBLE):
            return None
        return [response.solution[v.index] for v in variables]
