"""The launch files (launch_configs/mats_guidance.launch.{xml,py}) and the CLI agree: every flag
the launch files pass to `mats run` is one `mats run --help` lists, and both files pass the
same flags with the same argument defaults. Needs no ROS 2: the files are read as text/XML."""
import ast
import os
import re
import subprocess
import xml.etree.ElementTree as ET

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MATS = os.environ.get("MATS_BIN", os.path.join(ROOT, "target", "debug", "mats"))
LAUNCH = os.path.join(ROOT, "launch_configs")


def xml_launch():
    root = ET.parse(os.path.join(LAUNCH, "mats_guidance.launch.xml")).getroot()
    args = {a.get("name"): a.get("default") for a in root.iter("arg")}
    (mats,) = [e for e in root.iter("executable") if e.get("name") == "mats"]
    return args, re.findall(r"--[a-z-]+", mats.get("cmd"))


def py_launch():
    tree = ast.parse(open(os.path.join(LAUNCH, "mats_guidance.launch.py")).read())
    (arguments,) = [n.value for n in ast.walk(tree) if isinstance(n, ast.Assign)
                    and any(getattr(t, "id", None) == "ARGUMENTS" for t in n.targets)]
    args = {e.elts[0].value: e.elts[1].value for e in arguments.elts}
    (call,) = [n for n in ast.walk(tree) if isinstance(n, ast.Call)
               and any(k.arg == "name" and getattr(k.value, "value", None) == "mats" for k in n.keywords)]
    (cmd,) = [k.value for k in call.keywords if k.arg == "cmd"]
    flags = [e.value for e in cmd.elts if isinstance(e, ast.Constant) and e.value.startswith("--")]
    return args, flags


def test_launch_files_pass_only_flags_the_cli_has():
    if not os.path.exists(MATS):
        pytest.fail(f"{MATS} missing: run `cargo build --bin mats` (or set MATS_BIN)")
    help_text = subprocess.run([MATS, "run", "--help"], capture_output=True, text=True, check=True).stdout
    known = set(re.findall(r"--[a-z-]+", help_text))
    (xa, xf), (pa, pf) = xml_launch(), py_launch()
    assert {"--ros", "--realtime", "--ros-timeout-s", "--ros-namespace", "--ros-domain"} <= set(xf), xf
    assert set(xf) <= known, set(xf) - known
    assert pf == xf, (pf, xf)
    assert xa == pa, (xa, pa)
    # Lockstep by default: a realtime factor of 0.
    assert xa["realtime"] == "0"
