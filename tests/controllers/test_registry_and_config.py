"""Controller registry and the typed config system."""

from dataclasses import dataclass

import pytest

import controllers
from controllers.base import Controller, VelocityCommand
from controllers.pid import IbvsPid, PidConfig
from controllers.typed_config import ConfigError, from_dict, merge, parse_overrides


def test_make_builds_builtin_with_overrides():
    ctl = controllers.make("pid", k_psi=1.2)
    assert isinstance(ctl, IbvsPid)
    assert ctl.config.k_psi == 1.2
    assert ctl.config.k_x == PidConfig().k_x


def test_unknown_controller_lists_known_ones():
    with pytest.raises(controllers.UnknownControllerError, match="known are .*pid"):
        controllers.make("fancy")


def test_module_class_path_resolves():
    assert controllers.resolve("controllers.pid:IbvsPid") is IbvsPid
    with pytest.raises(controllers.UnknownControllerError, match="has no 'Nope'"):
        controllers.resolve("controllers.pid:Nope")
    with pytest.raises(controllers.UnknownControllerError, match="not a Controller"):
        controllers.resolve("controllers.pid:PidConfig")


def test_unknown_config_key_and_wrong_type_are_named():
    with pytest.raises(ConfigError, match="unknown config key pid.k_bogus: allowed keys are .*k_psi"):
        controllers.make("pid", k_bogus=1.0)
    with pytest.raises(ConfigError, match="pid.k_psi='fast' is invalid: expected a number"):
        controllers.make("pid", k_psi="fast")
    with pytest.raises(ConfigError, match="pid.k_psi=-1.0 is invalid"):
        controllers.make("pid", k_psi=-1.0)


def test_overrides_parse_nested_yaml_scalars():
    assert parse_overrides(["pid.k_psi=1.2", "env.wind.enabled=false", "env.camera.width=640"]) == {
        "pid": {"k_psi": 1.2}, "env": {"wind": {"enabled": False}, "camera": {"width": 640}}}
    assert parse_overrides(["my.pkg:Ctl.gain=2"]) == {"my.pkg:Ctl": {"gain": 2}}
    with pytest.raises(ConfigError, match="expected KEY=VALUE"):
        parse_overrides(["pid.k_psi"])


@dataclass(frozen=True)
class Inner:
    a: float = 1.0
    names: tuple[str, ...] = ("x",)


@dataclass(frozen=True)
class Outer:
    inner: Inner = Inner()
    n: int = 3


def test_from_dict_and_merge_keep_types():
    cfg = from_dict(Outer, {"inner": {"a": 2, "names": ["p", "q"]}})
    assert cfg == Outer(Inner(2.0, ("p", "q")), 3)
    assert merge(cfg, {"n": 5}).inner.names == ("p", "q")
    with pytest.raises(ConfigError, match="n=2.5 is invalid: expected an integer"):
        from_dict(Outer, {"n": 2.5})


class Constant(Controller):
    name = "constant"

    def act(self, measurement):
        return VelocityCommand(vx=0.1)


def test_controller_without_config_takes_no_overrides():
    path = f"{__name__}:Constant"
    assert controllers.make(path).act(None).vx == 0.1
    with pytest.raises(ConfigError, match="takes no configuration"):
        controllers.make(path, gain=1.0)
