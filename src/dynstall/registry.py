"""The one table of model names: simulate, calibration, the CLI and the docs dispatch through it."""

from __future__ import annotations

import importlib

from .errors import ModelNotFoundError, SimulationError, unknown_name_message
from .models.base import Model

#: Registered models, in display order: ``(registry name, module of dynstall.models, class)``.  A model's module is
#: imported when the model is first asked for (a run of one model does not import the twenty others: about 0.1 s of
#: the start of every ``dynstall run``); :data:`MODELS` and :data:`REGISTRY` import them all.  The names are the
#: classes' own ``name`` (checked when a class is loaded).
ENTRIES: tuple[tuple[str, str, str], ...] = (
    ("beddoes-leishman", "beddoes_leishman", "BeddoesLeishman"),
    # state-space Leishman-Crouse
    ("leishman-crouse", "leishman_crouse", "LeishmanCrouse"),
    # rotorcraft models
    ("onera", "onera", "Onera"),
    ("onera-edlin", "onera_edlin", "OneraEdlin"),
    ("onera-bh", "onera_bh", "OneraBH"),
    ("johnson", "johnson", "Johnson"),
    ("bielawa", "bielawa", "Bielawa"),
    ("gangwani", "gangwani", "Gangwani"),
    ("goman-khrabrov", "goman_khrabrov", "GomanKhrabrov"),
    ("sheng", "sheng", "Sheng"),
    ("snel", "snel", "Snel"),
    # wind-energy models and OpenFAST variants
    ("hgm", "hgm", "HGM"),
    ("hgm-vortex", "hgm", "HGMVortex"),
    ("ateflap", "ateflap", "ATEFlap"),
    ("oye", "oye", "Oye"),
    ("larsen", "larsen", "Larsen"),
    ("iag", "iag", "IAG"),
    ("boeing-vertol", "boeing_vertol", "BoeingVertol"),
    ("bl-gonzalez", "openfast_bl", "BLGonzalez"),
    ("bl-minnema-pierce", "openfast_bl", "BLMinnemaPierce"),
    ("ericsson", "ericsson", "Ericsson"),
)
_WHERE = {name: (module, cls) for name, module, cls in ENTRIES}
_LOADED: dict[str, type[Model]] = {}


def _load(name: str) -> type[Model]:
    """The class registered under ``name`` (a key of :data:`ENTRIES`), its module imported on first use."""
    if name not in _LOADED:
        module, attr = _WHERE[name]
        cls = getattr(importlib.import_module(f"dynstall.models.{module}"), attr)
        if cls.name != name:  # pragma: no cover - a wrong table entry
            raise RuntimeError(f"registry entry {name!r} names {module}.{attr}, whose name is {cls.name!r}")
        _LOADED[name] = cls
    return _LOADED[name]


def __getattr__(attr: str):
    """``MODELS`` (the registered classes in display order) and ``REGISTRY`` (name: class), every model imported
    on first access (then kept as module attributes)."""
    if attr == "MODELS":
        value = tuple(_load(name) for name, _, _ in ENTRIES)
    elif attr == "REGISTRY":
        value = {name: _load(name) for name, _, _ in ENTRIES}
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {attr!r}")
    globals()[attr] = value
    return value


#: Other spellings accepted for registry names.
ALIASES: dict[str, str] = {
    "leishman-beddoes": "beddoes-leishman",
    "lb": "beddoes-leishman",
    "bl": "beddoes-leishman",
}


def get_model(name: str | type[Model]) -> type[Model]:
    """The model class registered under ``name`` (or ``name`` itself if it is a model class).

    Raises
    ------
    ModelNotFoundError
        Naming the valid models and the closest match.
    """
    if isinstance(name, type) and issubclass(name, Model):
        return name
    key = str(name).strip().lower()
    key = ALIASES.get(key, key)
    if key not in _WHERE:
        raise ModelNotFoundError(unknown_name_message("model", str(name), list(_WHERE)))
    return _load(key)


def model_names() -> list[str]:
    """Registered model names."""
    return list(_WHERE)


def list_models() -> list[dict]:
    """Registry entries (name, title, family, kind, provenance, references) of every model."""
    return [_load(name).info() for name, _, _ in ENTRIES]


def build_model(model, polar=None, *, parameters=None, parameter_set=None, mach: float | None = None) -> Model:
    """A configured model instance from a name, class or instance.

    ``parameters`` may be a parameter dataclass (used as is) or a dictionary of overrides applied to
    the defaults derived from ``polar`` (after ``parameter_set``, a :class:`~dynstall.models.base.ParameterSet`).
    """
    if isinstance(model, Model):
        if parameters is not None or parameter_set is not None:
            raise SimulationError("pass parameters when building the model, not with a model instance")
        return model
    cls = get_model(model)
    if parameters is not None and not isinstance(parameters, dict):
        return cls(polar, parameters)
    return cls.configure(polar, overrides=parameters, parameter_set=parameter_set, mach=mach)
