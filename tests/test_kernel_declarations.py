"""Parameters declared once: ``param(kernel=...)`` builds the kernel tuple type and its values.

Checked on the Leishman–Beddoes model, whose kernel tuple is generated from its parameter declarations: every
parameter but the meta-option ``profile`` reaches the kernel (a new option cannot be left out of ``pack``), the
conversions (degrees to radians, choices to codes, per-Mach arrays) are those written out by hand below, and bad
declarations are refused.  The rotorcraft and other models whose kernel tuple is generated the same way
(``DECLARED_MODELS``) are checked the same: every parameter is declared unless ``pack`` combines it by hand into a
named field, and ``pack`` fills the declared fields with :func:`kernel_values`.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from dynstall.cases import shipped_data
from dynstall.models.base import Parameters, kernel_declarations, kernel_tuple, kernel_values, param
from dynstall.models.beddoes_leishman import BeddoesLeishman, BeddoesLeishmanParameters, LBKernel
from dynstall.polar import Polar, PolarFamily

#: parameters that select other parameters' values and have no kernel field of their own
META = {"profile"}


def test_every_lb_parameter_reaches_the_kernel():
    declared = {fname for _k, fname, *_ in kernel_declarations(BeddoesLeishmanParameters)}
    names = {f.name for f in dataclasses.fields(BeddoesLeishmanParameters)}
    assert names - declared == META
    kernel_names = [k for k, *_ in kernel_declarations(BeddoesLeishmanParameters)]
    assert len(set(kernel_names)) == len(kernel_names)
    assert set(kernel_names) <= set(LBKernel._fields)


def test_lb_pack_conversions_by_hand():
    fam = PolarFamily([Polar.from_csv(shipped_data("naca0012_m03_static_polar.csv"))] * 2, machs=[0.2, 0.4], name="two")
    over = {"delta_alpha1_deg": 2.5, "static_from_deg": 40.0, "vortex_feed": "openfast", "cm_mode": "xcp-lag",
            "vortex_clip": True, "kqm_form": "squared", "tp_low_mach": 4.0}  # fmt: skip
    mdl = BeddoesLeishman.configure(fam, overrides=over, mach=0.3)
    kp, p, sched = mdl.pack(), mdl.parameters, mdl.schedule()
    assert kp.dalpha1 == 2.5 * math.pi / 180 and kp.static_from == 40.0 * math.pi / 180
    assert kp.feed_limit == 3.0 and kp.cm_mode == 3 and kp.vortex_clip == 1 and kp.kqm_sq == 1 and kp.tp_lo == 4.0
    assert kp.tf == p.tf and kp.m == p.m and kp.onset == 0 and kp.clock == 0
    assert kp.alpha0.shape == (2,) and np.array_equal(kp.alpha0, [q.alpha0_deg * math.pi / 180 for q in sched])
    assert np.array_equal(kp.cn1, [q.cn1 for q in sched])
    no_polar = BeddoesLeishman(None).pack()  # no table to blend into: the blend is moved out of reach
    assert no_polar.static_from == 1e9 and no_polar.static_beyond == 2e9


@dataclasses.dataclass(frozen=True, kw_only=True)
class _Demo(Parameters):
    a_deg: float = param(10.0, "deg", "an angle", kernel="scalar", kernel_name="a")
    b: float = param(2.0, "-", "per Mach", kernel="per_mach")
    mode: str = param("x", choices=("x", "y"), kernel="enum", kernel_values={"x": 0, "y": 7})
    flag: bool = param(True, choices=(True, False), kernel="enum")
    rate: str = param("slow", choices=("slow", "fast"), kernel="enum", kernel_values={"slow": 0.5, "fast": 2.0})
    label: str = param("z", choices=("z",))


def test_kernel_tuple_and_values_of_a_declaration():
    tup = kernel_tuple("DemoKernel", _Demo, __name__, before=(("chord", float),), after=(("tab", np.ndarray),))
    assert tup._fields == ("chord", "a", "b", "mode", "flag", "rate", "tab")
    assert tup.__annotations__["rate"] is float and tup.__annotations__["mode"] is int
    p = _Demo(mode="y", flag=False, rate="fast")
    v = kernel_values(p, [p, p.replace(b=3.0)])
    assert v["a"] == 10.0 * math.pi / 180 and v["mode"] == 7 and v["flag"] == 0 and v["rate"] == 2.0
    assert np.array_equal(v["b"], [2.0, 3.0]) and "label" not in v


def test_bad_kernel_declarations_are_refused():
    with pytest.raises(ValueError, match="kernel must be one of"):
        param(1.0, kernel="vector")
    with pytest.raises(ValueError, match="needs choices"):
        param(1.0, kernel="enum")
    with pytest.raises(ValueError, match="needs kernel_values"):
        param("a", choices=("a", "b"), kernel="enum")
    with pytest.raises(ValueError, match="must map every choice"):
        param("a", choices=("a", "b"), kernel="enum", kernel_values={"a": 0})


def test_ua_family_fixed_kernel_values_are_exactly_the_missing_parameters():
    """HGM, HGM-vortex and Øye share one kernel; a parameter a model lacks has an explicit value in its
    ``KERNEL_FIXED`` (no silent defaults), and a subclass that gets this wrong is refused when it is made."""
    from dynstall.models.hgm import HGM, HGMParameters, HGMVortex, _ContinuousUA
    from dynstall.models.oye import Oye

    for cls in (HGM, HGMVortex, Oye):
        have = set(cls.Parameters.names())
        assert set(cls.KERNEL_FIXED) == {n for n in _ContinuousUA.KERNEL_PARAMETERS if n not in have}, cls
    assert Oye.KERNEL_FIXED["a1"] == Oye.KERNEL_FIXED["a2"] == 0.0  # no shed-wake lag in Øye's model

    @dataclasses.dataclass(frozen=True, kw_only=True)
    class Short(Parameters):
        cl_alpha: float = param(6.0, "1/rad", "slope")

    with pytest.raises(TypeError, match="KERNEL_FIXED must give exactly the kernel parameters it lacks"):

        class Bad(HGM):
            Parameters = Short

    class Fine(HGM):  # same parameters: inherits HGM's fixed values
        Parameters = HGMParameters


#: onera-bh's oscillator parameters ``<name>_l, _d, _m`` and the kernel rows L, D, M that ``pack`` makes of them
OSCILLATOR_ROWS = {"omega": "omega", "mu": "mu", "z": "zamp", "beta": "beta", "zeta": "zeta", "e": "efor"}

#: Models whose kernel tuple is generated from their parameter declarations, with the parameters their ``pack``
#: combines by hand into a derived field (parameter -> kernel field); every other parameter but the meta-options
#: (:data:`META`, the Leishman–Beddoes ``profile`` that leishman-crouse inherits) is declared.
DECLARED_MODELS = {
    "bielawa": {},
    "bl-gonzalez": {"ua_cutout_delta_deg": "cutout_blend"},
    "bl-minnema-pierce": {"ua_cutout_delta_deg": "cutout_blend"},
    "boeing-vertol": {},
    "ericsson": {},
    "gangwani": {f"k{x}_{ph}": f"k{x}" for x in "ac" for ph in ("att", "sep", "ds", "re")},
    "goman-khrabrov": {},
    "iag": {},
    "johnson": {"tau_l": "tau", "tau_d": "tau", "tau_m": "tau"},
    "larsen": {},
    "leishman-crouse": {},
    "onera": {f"{load}{law}": f"s{law}" for load in "ldm" for law in ("a0", "a2", "r0", "r2", "e2")},
    "onera-bh": {f"{osc}_{load}": field for osc, field in OSCILLATOR_ROWS.items() for load in "ldm"},
    "onera-edlin": {
        f"{law}_{load}": field for law, field in (("a", "sa0"), ("r", "sr0"), ("e", "se2")) for load in "ldm"
    },
    "sheng": {},
    "snel": {},
    "openfast-steady": {},
}


def _model_class(name):
    if name == "openfast-steady":
        from dynstall.models.openfast_steady import OpenFASTSteady

        return OpenFASTSteady
    from dynstall.registry import get_model

    return get_model(name)


@pytest.mark.parametrize("name", sorted(DECLARED_MODELS))
def test_every_parameter_of_a_declared_model_reaches_its_kernel(name):
    """A parameter added without ``param(kernel=...)`` (and not combined by hand) fails here, as does a kernel
    field the declarations name but the tuple lacks, or one ``pack`` fills with other values."""
    cls = _model_class(name)
    derived = DECLARED_MODELS[name]
    decl = kernel_declarations(cls.Parameters)
    declared = {fname for _k, fname, *_ in decl}
    assert set(cls.Parameters.names()) - declared - META == set(derived), name
    kernel_names = [k for k, *_ in decl]
    kp_type = type(cls(Polar.from_csv(shipped_data("naca0012_m03_static_polar.csv"))).pack())
    assert len(set(kernel_names)) == len(kernel_names)
    assert set(kernel_names) <= set(kp_type._fields) and set(derived.values()) <= set(kp_type._fields)
    fam = PolarFamily([Polar.from_csv(shipped_data("naca0012_m03_static_polar.csv"))] * 2, machs=[0.2, 0.4])
    mdl = cls(fam, mach=0.3)
    kp, values = mdl.pack(), kernel_values(mdl.parameters, mdl.schedule())
    for k, v in values.items():
        assert np.array_equal(getattr(kp, k), v), (name, k)
