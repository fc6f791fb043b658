"""The HTTP side over TLS, for real: a certificate made by the test (Debian's ``openssl``
command, installed by scripts/install-service-test-deps.sh) for 127.0.0.1, the service
bound to every interface (so it needs its token) with that certificate, and clients that
verify the server against it. A client that does not trust the certificate is refused,
plain HTTP gets no answer, the token is required for every path (the dashboard's
server-sent stream too), and a certificate that does not fit its key is refused before
anything is read.
"""

from __future__ import annotations

import http.client
import ssl
import subprocess
import urllib.error
from pathlib import Path

import pytest
from service_support import (
    free_port,
    get,
    lines_of,
    quake_channels,
    require_tool,
    service_command,
    wait_for,
)

TOKEN = "tls-test-token"


def make_certificate(directory: Path, name: str) -> tuple[Path, Path]:
    """A self-signed certificate for 127.0.0.1 and localhost, and its key (PEM). Its key
    comes from openssl's own generator: a key pair is not test data, and no test result
    depends on its bits."""
    openssl = require_tool("openssl")
    cert, key = directory / f"{name}.pem", directory / f"{name}-key.pem"
    subprocess.run(
        [
            openssl,
            "req",
            "-x509",
            "-newkey",
            "ec",
            "-pkeyopt",
            "ec_paramgen_curve:prime256v1",
            "-nodes",
            "-days",
            "2",
            "-subj",
            "/CN=mrfault test",
            "-addext",
            "subjectAltName=IP:127.0.0.1,DNS:localhost",
            "-keyout",
            str(key),
            "-out",
            str(cert),
        ],
        check=True,
        capture_output=True,
        timeout=60,
    )
    return cert, key


@pytest.fixture(scope="module")
def certificate(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    return make_certificate(tmp_path_factory.mktemp("tls"), "server")


def test_https_with_a_verified_certificate_and_the_token(
    tmp_path: Path, certificate: tuple[Path, Path]
) -> None:
    cert, key = certificate
    port = free_port()
    lines = lines_of(quake_channels((22,))[:3000])
    proc = subprocess.Popen(
        service_command(
            tmp_path / "m.sqlite",
            "--http",
            f"0.0.0.0:{port}",
            "--token",
            TOKEN,
            "--tls-cert",
            str(cert),
            "--tls-key",
            str(key),
        ),
        stdin=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    trusting = ssl.create_default_context(cafile=str(cert))  # verifies chain and host
    url = f"https://127.0.0.1:{port}"
    try:
        wait_for(lambda: get(url + "/healthz", TOKEN, trusting)[0] in (200, 503), 30, "HTTPS")
        assert proc.stdin is not None
        proc.stdin.write(("\n".join(lines) + "\n").encode())
        proc.stdin.flush()
        wait_for(lambda: get(url + "/healthz", TOKEN, trusting)[0] == 200, 30, "samples over HTTPS")
        # Without the token, or with a wrong one: refused, on every path.
        for path in ("/", "/healthz", "/metrics", "/api/events", "/api/stream"):
            assert get(url + path, context=trusting)[0] == 401, path
            assert get(url + path, "wrong", trusting)[0] == 401, path
        status, body = get(url + "/metrics?token=" + TOKEN, context=trusting)
        assert status == 200 and b'mrfault_samples_total{monitor="default"} 3000' in body
        # The dashboard's server-sent stream, over TLS.
        conn = http.client.HTTPSConnection("127.0.0.1", port, context=trusting, timeout=10)
        conn.request("GET", "/api/stream", headers={"Authorization": f"Bearer {TOKEN}"})
        reply = conn.getresponse()
        assert reply.status == 200
        assert reply.getheader("Content-Type") == "text/event-stream"
        assert reply.readline().startswith(b"data: {")
        conn.close()
        # A client that does not trust this certificate (the system's store) is refused.
        with pytest.raises(urllib.error.URLError) as refused:
            get(url + "/healthz", TOKEN, ssl.create_default_context())
        assert isinstance(refused.value.reason, ssl.SSLCertVerificationError)
        # Nor does plain HTTP get an answer from the TLS port.
        with pytest.raises((http.client.HTTPException, ConnectionError, OSError)):
            get(f"http://127.0.0.1:{port}/healthz", TOKEN)
    finally:
        assert proc.stdin is not None
        proc.stdin.close()
        proc.wait(60)
    assert proc.returncode == 0, proc.stderr.read() if proc.stderr else b""


def test_a_certificate_that_does_not_fit_its_key_is_refused_at_start(
    tmp_path: Path, certificate: tuple[Path, Path]
) -> None:
    cert, _ = certificate
    _, other_key = make_certificate(tmp_path, "other")
    for extra, fragment in (
        (["--tls-cert", str(cert), "--tls-key", str(other_key)], b"`tls_cert`"),
        (["--tls-cert", str(cert), "--tls-key", str(tmp_path / "none.pem")], b"does not exist"),
        (["--tls-cert", str(cert)], b"TLS needs both"),
    ):
        done = subprocess.run(
            service_command(tmp_path / "m.sqlite", "--http", f"127.0.0.1:{free_port()}", *extra),
            input=b"t,x,v,phi\n",
            capture_output=True,
            timeout=60,
        )
        assert done.returncode == 2, done.stderr
        assert b"mrfault: error: monitor:" in done.stderr and fragment in done.stderr, done.stderr
    assert not (tmp_path / "m.sqlite").exists()


def test_off_localhost_without_a_token_is_refused_with_tls_too(
    tmp_path: Path, certificate: tuple[Path, Path]
) -> None:
    cert, key = certificate
    done = subprocess.run(
        service_command(
            tmp_path / "m.sqlite",
            "--http",
            f"0.0.0.0:{free_port()}",
            "--tls-cert",
            str(cert),
            "--tls-key",
            str(key),
        ),
        input=b"t,x,v,phi\n",
        capture_output=True,
        timeout=60,
    )
    assert done.returncode == 2 and b"give a `token`" in done.stderr, done.stderr
