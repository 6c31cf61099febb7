"""Every bad command line is one line on stderr and exit 2, before any work is done.

Each case names the option or parameter that the message must contain; a traceback, another
exit status or a message that does not name the culprit fails the case.
"""

from __future__ import annotations

import pytest

from pdlsym.cli import main


@pytest.fixture()
def paths(tmp_path):
    """A plain file, an existing directory and a spec file, for the path cases."""
    (tmp_path / "plain").write_text("x")
    (tmp_path / "dir").mkdir()
    return tmp_path


def _cases(p):
    f, d = str(p / "plain"), str(p / "dir")
    return [
        (["stress", "--phi", ""], "phi=''"),
        (["stress", "--phi", ","], "phi=','"),
        (["stress", "--phi", "pi/0"], "phi='pi/0'"),
        (["stress", "--r", ","], "r=''"),
        (["stress", "--load", "step:1e300m"], "load"),
        (["reproduce", "--out", f], "--out="),
        (["reproduce", "--out", f + "/sub"], "is a file"),
        (["generate", "--out", f], "--out="),
        (["generate", "--out", f + "/gen"], "is a file"),
        (["generate", "--spec", d, "--out", str(p / "g")], "is a directory"),
        (
            ["sweep", "--param", "nu=0.3,0.4", "--quantity", "srr_outer", "--t", "1h", "--out", d],
            "--out=",
        ),
        (
            [
                "sweep",
                "--param",
                "nu=0.3,0.4",
                "--quantity",
                "srr_outer",
                "--t",
                "1h",
                "--out",
                f + "/x.nc",
            ],
            "is a file",
        ),
        (["audit", "--markdown", d], "--markdown="),
        (["audit", "--markdown", f + "/a.md"], "is a file"),
    ]


@pytest.mark.parametrize("k", range(14))
def test_bad_command_line_is_one_line_exit_2(k, paths, capsys, monkeypatch):
    argv, named = _cases(paths)[k]
    # the work must not start: the study and the audit are replaced by failures
    import pdlsym.sweep as sweep_pkg

    monkeypatch.setattr(sweep_pkg, "sweep", _must_not_run)
    monkeypatch.setattr("pdlsym.report.reproduce.reproduce", _must_not_run)
    try:
        import pdlsym_audit

        monkeypatch.setattr(pdlsym_audit, "run_audit", _must_not_run)
    except ImportError:
        pass
    rc = main(argv)
    err = capsys.readouterr().err
    assert rc == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"pdlsym {argv[0]}: error: "), err
    assert named in lines[0], lines[0]
    assert "Traceback" not in err


def _must_not_run(*args, **kwargs):
    raise AssertionError("the work started before the output path was checked")
