"""Submodels declared once: a family's kernel functions, and per variant its compiled
parameter tuple, its resolver and its kernels. Dispatch and registry are generated from the
declarations.

A **family** is one part of the system whose model is chosen before the run: most by name in
``[models]`` (``battery``, ``starter``, ``heat_transfer``...), some by the run itself (the
input tables, the fuel of a start). It declares its kernel functions with
:meth:`Family.function`: a stub with the signature and the docstring. A **variant** is one
model of the family (:meth:`Family.variant`): its name (the schema's ``Literal`` value), its
NamedTuple of compiled parameters (fields named as in the parameter schema, see
:func:`schema_fields`), its resolver (operating point -> tuple) and one compiled kernel per
family function.

How a choice costs nothing per step: compiled code that calls a family function is compiled
for the *type* of the tuple it is given, and the generated ``numba`` overload picks that
variant's kernel then; no flag is tested on any step. Called from Python (the starter
characteristic, tests), the same function looks up the kernel by the tuple's type and calls
it, so studies and the integrator run the very same kernels.

Checked at import (:meth:`Family.check`, called by each family module once its variants are
declared): every variant has a kernel for every function of its family, and the variant
names are exactly the choices the schema allows for the family's ``[models]`` key.
"""

from __future__ import annotations

import functools
import types
import typing
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from cranksim.errors import SimulationError
from cranksim.jit import CALLEE_OPTIONS
from cranksim.model.layouts import Field, named_tuple
from cranksim.params.schema import SECTIONS, Models

#: every family by name, in declaration order (the registry)
FAMILIES: dict[str, Family] = {}


class SubmodelError(SimulationError):
    """A submodel that is not declared, or a kernel missing for a variant."""


@dataclass
class Variant:
    """One declared submodel: its name, compiled tuple type, resolver and kernels."""

    family: Family
    name: str
    cls: type
    resolve: Callable[..., Any]
    kernels: dict[str, Callable[..., Any]] = field(default_factory=dict)
    description: str = ""
    traits: dict[str, Any] = field(default_factory=dict)


class Family:
    """A part of the system with interchangeable submodels (see the module docstring).

    Parameters
    ----------
    name : str
        The family's name (the ``[models]`` key when ``chosen_by_models``).
    description : str
        What the part is.
    chosen_by_models : bool
        True when the user chooses the variant by name in ``[models]``; the variant names must
        then be exactly the schema's choices for that key.
    resolver_arguments : str
        What the variants' resolvers take (documentation, e.g. ``"op"`` or ``"op, theta0"``).
    """

    def __init__(
        self,
        name: str,
        description: str,
        *,
        chosen_by_models: bool = True,
        resolver_arguments: str = "op",
    ) -> None:
        if name in FAMILIES:
            raise SubmodelError(f"submodel family {name!r} declared twice")
        self.name = name
        self.description = description
        self.chosen_by_models = chosen_by_models
        self.resolver_arguments = resolver_arguments
        self.functions: dict[str, Callable[..., Any]] = {}
        self.variants: dict[str, Variant] = {}
        self._tables: dict[str, dict[type, Callable[..., Any]]] = {}
        self._traits: dict[type, dict[str, Any]] = {}
        FAMILIES[name] = self

    # ---- declarations ------------------------------------------------------------------
    def function(self, stub: Callable[..., Any]) -> Callable[..., Any]:
        """Declare a kernel function of the family from its stub (signature, docstring).

        Returns the function to call, from compiled code (the variant's kernel is chosen
        when the caller is compiled, from the type of the first argument) and from Python
        (the kernel is looked up by that type at the call).
        """
        from numba.extending import overload

        table: dict[type, Callable[..., Any]] = {}
        family = self

        @functools.wraps(stub)
        def dispatch(*args: Any) -> Any:
            kernel = table.get(type(args[0]))
            if kernel is None:
                raise SubmodelError(
                    f"{family.name}.{stub.__name__}: no kernel for {type(args[0]).__name__} "
                    f"(declared variants: {', '.join(sorted(family.variants)) or 'none'})"
                )
            return kernel(*args)

        # the kernel compiled for a compiled caller is cached on disk (under its own name, see
        # _in_callers): a caller of another specialisation, in another process, loads it
        @overload(dispatch, jit_options=CALLEE_OPTIONS)
        @functools.wraps(stub)  # numba reads the stub's signature off the typing function
        def _typer(*args: Any) -> Any:
            kernel = table.get(getattr(args[0], "instance_class", None))
            return None if kernel is None else _in_callers(kernel.py_func)

        self.functions[stub.__name__] = dispatch
        self._tables[stub.__name__] = table
        return dispatch

    def variant(
        self,
        name: str,
        cls: type,
        kernels: dict[Callable[..., Any], Callable[..., Any]],
        resolve: Callable[..., Any] | None = None,
        description: str = "",
        traits: dict[str, Any] | None = None,
    ) -> type:
        """Declare the variant ``name``: tuple type ``cls``, ``kernels`` (family function ->
        compiled kernel), ``resolve`` (default: ``cls()``, a variant without parameters) and
        ``traits``, what the variant has that the run set-up asks about (e.g. ``{"cylinders":
        True}``; :meth:`traits_of`). Several names may share one tuple type (the same
        kernels); returns ``cls``."""
        if name in self.variants:
            raise SubmodelError(f"{self.name}: variant {name!r} declared twice")
        by_name: dict[str, Callable[..., Any]] = {}
        for function, kernel in kernels.items():
            fname = function.__name__
            if self.functions.get(fname) is not function:
                raise SubmodelError(
                    f"{self.name}.{name}: {fname} is not a function of the family "
                    f"(its functions: {', '.join(self.functions)})"
                )
            self._tables[fname][cls] = kernel
            by_name[fname] = kernel
        self.variants[name] = Variant(
            self, name, cls, resolve if resolve is not None else _no_parameters(cls), by_name,
            description, dict(traits or {}),
        )  # fmt: skip
        self._traits[cls] = dict(traits or {})
        return cls

    def types(
        self,
        cls: type,
        kernels: dict[Callable[..., Any], Callable[..., Any]],
        traits: dict[str, Any] | None = None,
    ) -> type:
        """Register kernels for a tuple type that no name in ``[models]`` chooses (a bench
        brake for the engine): compiled callers dispatch on it all the same."""
        for function, kernel in kernels.items():
            self._tables[function.__name__][cls] = kernel
        self._traits[cls] = dict(traits or {})
        return cls

    def traits_of(self, instance: Any) -> dict[str, Any]:
        """The declared traits of the variant whose tuple ``instance`` is."""
        try:
            return self._traits[type(instance)]
        except KeyError:
            raise SubmodelError(
                f"{type(instance).__name__} is not a declared {self.name} submodel"
            ) from None

    # ---- use -------------------------------------------------------------------------------
    def resolve(self, name: str, *args: Any) -> Any:
        """The compiled tuple of variant ``name`` from the resolver's arguments."""
        try:
            variant = self.variants[name]
        except KeyError:
            raise SubmodelError(
                f"models.{self.name} = {name!r} has no kernel: allowed "
                f"{', '.join(sorted(self.variants))}"
            ) from None
        return variant.resolve(*args)

    def check(self) -> None:
        """Every variant has a kernel for every function; the names match the schema."""
        for fname, table in self._tables.items():
            for vname, variant in self.variants.items():
                if variant.cls not in table:
                    raise SubmodelError(
                        f"submodel {self.name}.{vname} has no kernel for {fname}: declare it "
                        f"in the kernels of {self.name}.variant({vname!r}, ...)"
                    )
        if self.chosen_by_models:
            allowed = set(typing.get_args(Models.model_fields[self.name].annotation))
            if allowed != set(self.variants):
                raise SubmodelError(
                    f"models.{self.name}: the schema allows {sorted(allowed)} but the declared "
                    f"variants are {sorted(self.variants)}"
                )


@functools.cache
def _in_callers(function: Callable[..., Any]) -> Callable[..., Any]:
    """A copy of a kernel's Python function, for the overload to compile into its callers.

    Under its own name (``<name>_in_callers``) so that numba's disk cache keeps what it
    compiles apart from the kernel's own entries: code compiled for a compiled caller has
    no entry point for Python, and a Python call that loaded it would crash.
    """
    code = function.__code__
    name = f"{code.co_name}_in_callers"
    copy = types.FunctionType(
        code.replace(co_name=name, co_qualname=f"{code.co_qualname}_in_callers"),
        function.__globals__,
        name,
        function.__defaults__,
        function.__closure__,
    )
    copy.__qualname__ = f"{function.__qualname__}_in_callers"
    copy.__module__ = function.__module__
    return copy


def _no_parameters(cls: type) -> Callable[..., Any]:
    def resolve(*args: Any) -> Any:
        return cls()

    return resolve


def schema_fields(section: str, keys: Sequence[str]) -> tuple[Field, ...]:
    """Fields named and described as the schema's ``section.key`` (unit from the schema)."""
    from cranksim.params.schema import field_unit

    model = SECTIONS[section]
    out = []
    for key in keys:
        info = model.model_fields[key]
        out.append(Field(key, field_unit(section, key), info.description or ""))
    return tuple(out)


def compiled_tuple(
    name: str,
    module: str,
    fields: Sequence[Field] = (),
    arrays: Sequence[Field] = (),
    parts: Sequence[Field] = (),
) -> type:
    """The NamedTuple of a variant's compiled parameters (:func:`named_tuple`)."""
    return named_tuple(name, fields, module, arrays=arrays, parts=parts)


def pick(cls: type, *sources: Any) -> Any:
    """An instance of ``cls`` with each float field taken by its name from the first of
    ``sources`` (mappings or objects with attributes) that has it."""
    values = {}
    for f in cls.FIELDS:
        for src in sources:
            value = src.get(f.name) if isinstance(src, dict) else getattr(src, f.name, None)
            if value is not None:
                values[f.name] = float(value) if not hasattr(value, "shape") else value
                break
        else:
            raise SubmodelError(f"{cls.__name__}: no value for its field {f.name!r}")
    return cls(**values)


def registry_table() -> list[dict[str, Any]]:
    """The declared families and variants (for the docs and ``tests``): one row per variant."""
    rows = []
    for fam in FAMILIES.values():
        for v in fam.variants.values():
            rows.append(
                {
                    "family": fam.name,
                    "variant": v.name,
                    "type": v.cls.__name__,
                    "fields": [f.name for f in getattr(v.cls, "FIELDS", ())],
                    "chosen_by_models": fam.chosen_by_models,
                }
            )
    return rows
