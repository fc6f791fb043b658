"""The griffe extensions of the documentation site (``mkdocs.yml``); nothing else uses them.

- ``StubOverloads``: a stub declares an overloaded function by its ``@overload``
  signatures alone (a type checker refuses an implementation there), and griffe, finding
  no implementation, leaves the function out: the site would not show
  ``Detector.update_many``, ``Fault.delta_a_at`` or ``IsolatorParams.to_json``. The last
  overload, which carries the docstring (``scripts/stub_docstrings.py``), becomes the
  documented function, the others its overloads.
- ``SphinxRoles``: the docstrings are written for ``help()`` and numpydoc, with Sphinx
  roles (``:class:`Monitor```) and ``::`` literal blocks, which Markdown would show as
  typed; on the site a role becomes inline code and ``::`` a plain colon.
"""

from __future__ import annotations

import ast
import re
from typing import Any

import griffe

#: ``:class:`Monitor```, ``:meth:`to_bytes```, ``:func:`mrfault.detect``` ...
_ROLE = re.compile(r":(?:class|meth|func|attr|mod|data|exc|obj):`~?([^`]+)`")


class StubOverloads(griffe.Extension):
    """Promote the last ``@overload`` of a name without an implementation to a member."""

    def on_class_members(self, *, cls: griffe.Class, **kwargs: Any) -> None:
        """Fill in the class's overloaded methods, once its members are known.

        Parameters
        ----------
        cls : griffe.Class
            The class just visited.
        **kwargs : Any
            The hook's other arguments (the node, the visitor).
        """
        _promote(cls)

    def on_module_members(self, *, mod: griffe.Module, **kwargs: Any) -> None:
        """Fill in the module's overloaded functions.

        Parameters
        ----------
        mod : griffe.Module
            The module just visited.
        **kwargs : Any
            The hook's other arguments.
        """
        _promote(mod)


class SphinxRoles(griffe.Extension):
    """Rewrite Sphinx roles and ``::`` markers of every docstring for Markdown."""

    def on_package(self, *, pkg: griffe.Module, **kwargs: Any) -> None:
        """Rewrite the docstrings of the whole package, once it is loaded.

        Parameters
        ----------
        pkg : griffe.Module
            The package.
        **kwargs : Any
            The hook's other arguments (the loader).
        """
        _rewrite(pkg, set())


def _promote(obj: Any) -> None:
    for name, overloads in list(obj.overloads.items()):
        if name in obj.members or not overloads:
            continue
        function = overloads[-1]
        function.overloads = list(overloads[:-1])
        obj.set_member(name, function)


def markdown(text: str) -> str:
    """``text`` with its Sphinx roles as inline code and its ``::`` markers as colons.

    Parameters
    ----------
    text : str
        A docstring.

    Returns
    -------
    str
        The same docstring for a Markdown page.
    """
    text = _ROLE.sub(lambda m: f"`{m.group(1)}`", text)
    text = re.sub(r"(?m)^(\s*)::\s*$", "", text)  # a bare "::" introduces the block below
    return re.sub(r"(?m)(\S) ::\s*$", r"\1:", text)


def _rewrite(obj: Any, seen: set[int]) -> None:
    if id(obj) in seen or obj.is_alias:
        return
    seen.add(id(obj))
    if obj.docstring is not None:
        obj.docstring.value = markdown(obj.docstring.value)
    for overload in getattr(obj, "overloads", None) or []:
        if not isinstance(overload, str) and overload.docstring is not None:
            overload.docstring.value = markdown(overload.docstring.value)
    for member in obj.members.values():
        _rewrite(member, seen)


class ForwardedDetect(griffe.Extension):
    """Show ``mrfault.detect`` as ``help()`` does.

    ``python/mrfault/sensors.py``'s ``detect`` declares only the sensor sets' keywords and
    forwards the rest as ``**options`` to ``_core.detect``; at import it takes that
    function's signature and docstring (``_compose_signature``, ``_compose_doc``). The
    site reads the code statically, so the same composition is made here from the stub:
    the stub's keyword options in place of ``**options``, and its docstring with the
    module's ``_SENSOR_PARAMETERS`` before ``Returns``.
    """

    def on_package(self, *, pkg: griffe.Module, **kwargs: Any) -> None:
        """Compose ``mrfault.sensors.detect`` once the package is loaded.

        Parameters
        ----------
        pkg : griffe.Module
            The package.
        **kwargs : Any
            The hook's other arguments (the loader).
        """
        if pkg.name != "mrfault":
            return
        sensors, core = pkg["sensors"], pkg["_core"]
        wrapper, compiled = sensors.members["detect"], core.members["detect"]
        kinds = griffe.ParameterKind
        own = [p for p in wrapper.parameters if p.kind is not kinds.var_keyword]
        positional = [p for p in own if p.kind is not kinds.keyword_only]
        sensor_keywords = [p for p in own if p.kind is kinds.keyword_only]
        options = [p for p in compiled.parameters if p.kind is kinds.keyword_only]
        wrapper.parameters = griffe.Parameters(*positional, *options, *sensor_keywords)
        extra = ast.literal_eval(str(sensors.members["_SENSOR_PARAMETERS"].value))
        head, sep, tail = compiled.docstring.value.partition("\nReturns\n-------")
        wrapper.docstring = griffe.Docstring(
            head.rstrip("\n") + "\n" + extra + "\n" + sep.lstrip("\n") + tail,
            parent=wrapper,
        )
