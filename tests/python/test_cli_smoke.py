"""The command the interop checks call runs and reports its version."""


def test_version(run):
    out = run("--version").stdout
    assert out.startswith("trackride "), out
