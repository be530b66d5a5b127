"""The top-level docker-compose.yml, read as the tests need it: services and their commands."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import yaml

ROOT = Path(__file__).resolve().parent.parent
COMPOSE = ROOT / "docker-compose.yml"
_DEFAULT = re.compile(r"\$\{([A-Z0-9_]+):-([^}]*)\}")


def compose() -> dict[str, Any]:
    return yaml.safe_load(COMPOSE.read_text(encoding="utf-8"))


def interpolate(value: str) -> str:
    """``${VAR:-default}`` as compose substitutes it when VAR is unset."""
    return _DEFAULT.sub(lambda m: m.group(2), value)


def service_command(name: str) -> list[str]:
    """Entrypoint and command of a service, as the container runs them."""
    svc = compose()["services"][name]
    return [*svc.get("entrypoint", []), *svc.get("command", [])]


def on_loopback(argv: list[str], ports: dict[int, int]) -> list[str]:
    """A service's command run here: container hosts become loopback, its ports free ones."""
    out = []
    for arg in argv:
        arg = arg.replace("0.0.0.0", "127.0.0.1").replace("scheduler:", "127.0.0.1:")
        for port, free in ports.items():
            arg = re.sub(rf"(^|:){port}$", rf"\g<1>{free}", arg)
        if re.fullmatch(r":\d+", arg):
            arg = "127.0.0.1" + arg
        out.append(arg)
    return out
