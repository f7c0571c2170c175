"""ROS 2 bags (read with the ``rosbags`` package): the TCP from a PoseStamped topic or from TF, a gripper topic.

One bag is one demonstration (docs/datasets.md). The TCP comes from ``pose_topic`` (``geometry_msgs/msg/
PoseStamped``; by default the bag's only topic of that type) or from ``tf: [parent, tcp]`` (the transforms
published on ``/tf`` directly from ``parent`` to ``tcp``: chains are not composed), each sample at its header's
stamp. The gripper is a field of a topic's messages, ``TOPIC.field[index]`` (``/gripper/joint_states.position[0]``,
``/gripper/width.data``), interpolated onto the TCP's samples.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from skilldsl.datasets.extra import require
from skilldsl.datasets.mapping import Episode, FieldRef, Mapping
from skilldsl.errors import UserError

POSE_STAMPED = "geometry_msgs/msg/PoseStamped"
TF_MESSAGE = "tf2_msgs/msg/TFMessage"


def read_episodes(path, mapping: Mapping) -> tuple[list[Episode], Mapping]:
    """The demonstration in the bag at ``path``, and ``mapping`` completed by the bag's defaults."""
    rosbag2 = require("rosbags.rosbag2")
    typesys = require("rosbags.typesys")
    path = Path(path)
    store = typesys.get_typestore(typesys.Stores.LATEST)
    try:
        reader = rosbag2.Reader(path)
        reader.open()
    except (rosbag2.ReaderError, FileNotFoundError, NotADirectoryError) as error:
        raise UserError(f"cannot read the bag: {error}", str(path)) from None
    try:
        _register_bag_types(store, reader.connections, typesys)
        topics = {c.topic: c.msgtype for c in reader.connections}
        mapping = _defaults(mapping, topics, str(path))
        gripper_topic, gripper_field = _gripper_topic(mapping, topics, str(path))
        poses, frames, grips = [], set(), []
        for connection, stamp, raw in reader.messages():
            if connection.topic not in (mapping.pose_topic, "/tf", gripper_topic):
                continue
            try:
                message = store.deserialize_cdr(raw, connection.msgtype)
            except Exception as error:  # noqa: BLE001 - rosbags raises several kinds for an unknown or bad type
                raise UserError(f"cannot read the {connection.msgtype} messages on {connection.topic}: {error}",
                                str(path)) from None
            if connection.topic == gripper_topic:
                grips.append((stamp * 1e-9, _field(message, gripper_field, mapping, str(path))))
            if connection.topic == mapping.pose_topic:
                frames.add(message.header.frame_id)
                poses.append(_sample(message.header, stamp, message.pose.position, message.pose.orientation))
            elif connection.topic == "/tf" and mapping.tf is not None:
                poses += [_sample(tf.header, stamp, tf.transform.translation, tf.transform.rotation)
                          for tf in message.transforms
                          if (tf.header.frame_id, tf.child_frame_id) == mapping.tf]
    finally:
        reader.close()
    return [_episode(path, poses, frames, grips, mapping)], mapping


def _register_bag_types(store, connections, typesys) -> None:
    """Message types the bag defines (rosbag2 stores each topic's definition) that the store does not know: a
    vendor's gripper message reads like a standard one."""
    for connection in connections:
        definition = getattr(connection, "msgdef", None)
        if connection.msgtype in store.types or definition is None or not getattr(definition, "data", ""):
            continue
        if getattr(definition.format, "name", "MSG") != "MSG":
            continue
        try:
            store.register(typesys.get_types_from_msg(definition.data, connection.msgtype))
        except Exception:  # noqa: BLE001 - a definition rosbags cannot parse: the topic stays unreadable, said below
            continue


def _defaults(mapping: Mapping, topics: dict[str, str], where: str) -> Mapping:
    mapping = mapping.with_defaults(position=FieldRef.parse("pose.position", "the bag's TCP"),
                                    orientation=FieldRef.parse("pose.orientation", "the bag's TCP"))
    listing = ", ".join(f"{t} ({m})" for t, m in sorted(topics.items())) or "none"
    if mapping.tf is not None:
        if "/tf" not in topics:
            raise UserError(f"tf {list(mapping.tf)} ({mapping.origin('tf')}): the bag has no /tf topic (its topics: "
                            f"{listing})", where)
        return mapping
    if mapping.pose_topic is None:
        candidates = [t for t, m in topics.items() if m == POSE_STAMPED]
        if len(candidates) != 1:
            raise UserError(f"{'several' if candidates else 'no'} {POSE_STAMPED} topics: name the TCP's with "
                            f"--pose-topic TOPIC or --tf PARENT CHILD (the bag's topics: {listing})", where)
        return mapping.with_defaults(pose_topic=candidates[0])
    if mapping.pose_topic not in topics:
        raise UserError(f"pose_topic {mapping.pose_topic!r} ({mapping.origin('pose_topic')}): the bag has no such "
                        f"topic (its topics: {listing})", where)
    if topics[mapping.pose_topic] != POSE_STAMPED:
        raise UserError(f"pose_topic {mapping.pose_topic!r} ({mapping.origin('pose_topic')}) carries "
                        f"{topics[mapping.pose_topic]}, not {POSE_STAMPED}", where)
    return mapping


def _gripper_topic(mapping: Mapping, topics: dict[str, str], where: str) -> tuple[str | None, list[str]]:
    """The gripper field's topic (the longest topic its name starts with) and its attribute path."""
    if mapping.gripper is None:
        return None, []
    name = mapping.gripper.name
    matches = [t for t in topics if name == t or name.startswith(t + ".")]
    if not matches:
        raise UserError(f"gripper {mapping.gripper.text!r} ({mapping.origin('gripper')}): no topic of the bag starts "
                        f"it; write TOPIC.field (its topics: {', '.join(sorted(topics))})", where)
    topic = max(matches, key=len)
    return topic, [part for part in name[len(topic):].split(".") if part]


def _field(message, path: list[str], mapping: Mapping, where: str) -> np.ndarray:
    value = message
    for part in path:
        if not hasattr(value, part):
            known = [k for k in getattr(value, "__dataclass_fields__", {}) if not k.startswith("_")]
            raise UserError(f"gripper {mapping.gripper.text!r} ({mapping.origin('gripper')}): {type(value).__name__} "
                            f"has no field {part!r} (it has: {', '.join(known)})", where)
        value = getattr(value, part)
    try:
        return np.atleast_1d(np.asarray(value, dtype=float))
    except (TypeError, ValueError):
        raise UserError(f"gripper {mapping.gripper.text!r}: the field is not a number or a list of numbers",
                        where) from None


def _sample(header, stamp: int, position, orientation) -> tuple[float, list[float], list[float]]:
    t = header.stamp.sec + header.stamp.nanosec * 1e-9
    return (t if t > 0 else stamp * 1e-9, [position.x, position.y, position.z],
            [orientation.x, orientation.y, orientation.z, orientation.w])


def _episode(path: Path, poses, frames: set[str], grips, mapping: Mapping) -> Episode:
    where = str(path)
    if len(frames) > 1:
        raise UserError(f"the TCP poses on {mapping.pose_topic} are in several frames ({', '.join(sorted(frames))})",
                        where)
    if not poses:
        source = f"tf {list(mapping.tf)}" if mapping.tf else f"topic {mapping.pose_topic}"
        raise UserError(f"no TCP poses in the bag ({source})", where)
    poses.sort(key=lambda sample: sample[0])
    t = np.array([p[0] for p in poses])
    fields = {"pose.position": np.array([p[1] for p in poses]), "pose.orientation": np.array([p[2] for p in poses])}
    if mapping.gripper is not None:
        if not grips:
            raise UserError(f"gripper {mapping.gripper.text!r}: the topic has no messages", where)
        times = np.array([g[0] for g in grips])
        widths = {len(g[1]) for g in grips}
        if len(widths) > 1:
            raise UserError(f"gripper {mapping.gripper.text!r}: the messages' field has {sorted(widths)} components",
                            where)
        values = np.array([g[1] for g in grips])
        fields[mapping.gripper.name] = np.column_stack([np.interp(t, times, values[:, k])
                                                        for k in range(values.shape[1])])
    return Episode(path.name, t, fields, where)
