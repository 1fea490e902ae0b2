"""Loads Seahelm's BehaviorTree.CPP export into BehaviorTree.CPP itself and ticks it.

    btcpp_check.py SEAHELM MISSION...

For each mission, `seahelm tree --format btcpp-xml` is read by BehaviorTree.CPP v4 (through
its Python bindings, `behaviortreepy`): the XML must parse, every built-in node and port
Seahelm writes (SequenceWithMemory, RetryUntilSuccessful's num_attempts, Timeout's msec,
Parallel's counts, …) must be one BehaviorTree.CPP knows, and with every Seahelm node
succeeding the tree must tick to SUCCESS, as the helm would run it. The bindings register a node without ports, so the
Seahelm nodes' attributes are checked here against the TreeNodesModel the file declares,
then taken off before BehaviorTree.CPP reads the tree.
"""

import subprocess
import sys
import xml.etree.ElementTree as ET

import behaviortreepy as bt


def check(seahelm: str, mission: str) -> str:
    text = subprocess.run(
        [seahelm, "tree", "--format", "btcpp-xml", mission],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    root = ET.fromstring(text)
    if root.get("BTCPP_format") != "4":
        raise AssertionError("not BTCPP_format 4")
    model = root.find("TreeNodesModel")
    if model is None:
        raise AssertionError("no TreeNodesModel")
    ports = {}
    factory = bt.BehaviorTreeFactory()
    for m in model:
        declared = {p.get("name") for p in m if p.tag.endswith("_port")}
        ports[m.get("ID")] = declared
        if m.tag == "Action":
            factory.register_simple_action(m.get("ID"), lambda node: bt.NodeStatus.SUCCESS)
        elif m.tag == "Condition":
            factory.register_simple_condition(m.get("ID"), lambda node: bt.NodeStatus.SUCCESS)
        else:
            raise AssertionError(f"model {m.get('ID')} is a {m.tag}, not an Action or Condition")
    used = set()
    for tree in root.findall("BehaviorTree"):
        for node in tree.iter():
            if node.tag not in ports:
                continue
            used.add(node.tag)
            extra = set(node.attrib) - ports[node.tag] - {"name"}
            if extra:
                raise AssertionError(f"<{node.tag} name={node.get('name')!r}> has undeclared ports {sorted(extra)}")
            for k in list(node.attrib):
                if k != "name":
                    del node.attrib[k]
    stripped = ET.tostring(root, encoding="unicode")
    tree = factory.create_tree_from_text(stripped)
    status = tree.tick_while_running()
    if status != bt.NodeStatus.SUCCESS:
        raise AssertionError(f"with every Seahelm node succeeding, the tree ended {status.name}")
    return f"{len(used)} Seahelm node types, the tree succeeded"


def main() -> int:
    seahelm, missions = sys.argv[1], sys.argv[2:]
    failed = 0
    for m in missions:
        try:
            print(f"btcpp_check: {m}: ok: {check(seahelm, m)}")
        except Exception as e:  # one line per mission, then the exit status
            print(f"btcpp_check: {m}: {type(e).__name__}: {e}", file=sys.stderr)
            failed += 1
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
