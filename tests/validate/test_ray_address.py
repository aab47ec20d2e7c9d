"""A Ray cluster that does not answer is bad input (exit 2, one line naming the address) within
seconds, never a sweep that waits for minutes; the address's forms are parsed as Ray's."""

from __future__ import annotations

import socket
import time

import pytest

from embodied_pet.errors import ConfigError
from embodied_pet.validate.backends import ray_endpoint

from helpers import cli, one_line


def _unused_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.mark.parametrize("form", ["127.0.0.1:{port}", "ray://127.0.0.1:{port}", "auto"])
def test_an_unreachable_ray_cluster_exits_2_naming_the_address_in_seconds(tmp_path, form):
    pytest.importorskip("ray", reason="Ray is the optional extra: pip install -e '.[ray]'")
    port = _unused_port()
    address = form.format(port=port)
    out = tmp_path / "v"
    start = time.monotonic()
    res = cli("validate", "--bodies", "grid", "--ticks", "50", "--seeds", "0", "--workers", "1",
              "--backend", "ray", "--ray-address", address, "--out", str(out),
              env={"RAY_ADDRESS": f"127.0.0.1:{port}"}, timeout=120)  # what auto finds
    assert time.monotonic() - start < 30
    assert res.returncode == 2, res.stderr
    line = one_line(res)
    assert f"--ray-address {address!r}: no Ray cluster answers at" in line and f":{port}" in line
    assert not out.exists()


@pytest.mark.parametrize("address,endpoint", [
    ("10.0.0.5:6380", ("10.0.0.5", 6380)),
    ("head", ("head", 6379)),  # the GCS's default port
    ("ray://head:10002", ("head", 10002)),
    ("ray://head", ("head", 10001)),  # the client server's
    ("[::1]:6379", ("::1", 6379)),
    ("local", None),  # a new local cluster: nothing to reach
])
def test_ray_addresses_name_the_port_ray_connects_to(address, endpoint):
    assert ray_endpoint(address) == endpoint


@pytest.mark.parametrize("address", ["head:", "head:port", "head:0", "head:70000", ":6379",
                                     "ray://"])
def test_a_malformed_ray_address_is_refused(address):
    with pytest.raises(ConfigError, match="must be host:port, ray://host:port or auto"):
        ray_endpoint(address)
