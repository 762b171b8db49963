"""Shared helpers for the independent checks of mats messages and recordings.

Builds a rosbags typestore from the .msg texts in the repository (msg/msg/ for mats_msgs,
src/interface/std_msgs_text/ for the standard types) and converts between JSON-like values and
rosbags message objects. Needs: rosbags (tested with 0.11.9), numpy.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any

import numpy as np
from rosbags.typesys import Stores, get_typestore, get_types_from_msg
from rosbags.typesys.base import Nodetype

REPO = Path(__file__).resolve().parents[2]
MATS_MSG_DIR = REPO / "msg" / "msg"
STD_MSG_DIR = REPO / "src" / "interface" / "std_msgs_text"

NUMPY_DTYPES = {
    "bool": np.bool_,
    "byte": np.uint8,
    "char": np.uint8,
    "int8": np.int8,
    "uint8": np.uint8,
    "int16": np.int16,
    "uint16": np.uint16,
    "int32": np.int32,
    "uint32": np.uint32,
    "int64": np.int64,
    "uint64": np.uint64,
    "float32": np.float32,
    "float64": np.float64,
}


def repo_msg_files() -> dict[str, Path]:
    """Full ROS type name (pkg/msg/Type) -> .msg file, for every type mats defines or uses."""
    files = {f"mats_msgs/msg/{p.stem}": p for p in sorted(MATS_MSG_DIR.glob("*.msg"))}
    for p in sorted(STD_MSG_DIR.glob("*/*.msg")):
        files[f"{p.parent.name}/msg/{p.stem}"] = p
    return files


def repo_typestore():
    """A rosbags typestore holding exactly the repository's .msg definitions."""
    store = get_typestore(Stores.EMPTY)
    types: dict[str, Any] = {}
    for name, path in repo_msg_files().items():
        types.update(get_types_from_msg(path.read_text(), name))
    store.register(types)
    return store


def from_json(store, typename: str, value: dict) -> Any:
    """Builds a rosbags message object of `typename` from a JSON-like dict."""
    cls = store.types[typename]
    _consts, fields = store.fielddefs[typename]
    kwargs = {}
    for fname, desc in fields:
        kwargs[fname] = _value_from_json(store, desc, value[fname])
    return cls(**kwargs)


def _value_from_json(store, desc, value):
    nodetype, detail = desc
    if nodetype == Nodetype.BASE:
        return value
    if nodetype == Nodetype.NAME:
        return from_json(store, detail, value)
    (subtype, subdetail), _length = detail
    if subtype == Nodetype.BASE and subdetail[0] != "string":
        return np.array(value, dtype=NUMPY_DTYPES[subdetail[0]])
    return [_value_from_json(store, (subtype, subdetail), v) for v in value]


def to_plain(msg: Any) -> Any:
    """Turns a decoded message (rosbags or mcap-ros2-support object) into dicts, lists and
    scalars, so that decoders can be compared with each other."""
    if dataclasses.is_dataclass(msg):
        # rosbags lists the .msg constants (UPPER_CASE by the ROS naming rules) as fields too.
        return {
            f.name: to_plain(getattr(msg, f.name))
            for f in dataclasses.fields(msg)
            if f.name != "__msgtype__" and not f.name.isupper()
        }
    if hasattr(msg, "__slots__") and not isinstance(msg, (str, bytes)):
        return {k: to_plain(getattr(msg, k)) for k in msg.__slots__}
    if isinstance(msg, np.ndarray):
        return [to_plain(x) for x in msg.tolist()]
    if isinstance(msg, (list, tuple)):
        return [to_plain(x) for x in msg]
    if isinstance(msg, np.generic):
        return msg.item()
    return msg


def non_finite_paths(value: Any, path: str = "") -> list[str]:
    """Paths of every float in `value` that is NaN or infinite."""
    bad: list[str] = []
    if isinstance(value, dict):
        for k, v in value.items():
            bad += non_finite_paths(v, f"{path}.{k}" if path else k)
    elif isinstance(value, list):
        for i, v in enumerate(value):
            bad += non_finite_paths(v, f"{path}[{i}]")
    elif isinstance(value, float) and not math.isfinite(value):
        bad.append(path)
    return bad
