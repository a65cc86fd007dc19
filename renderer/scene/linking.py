"""Linking a loaded scene file's nodes into a graph: children by id, shared nodes (a DAG) and
the paths limit, checked before any node is attached (``serialize.scene_from_dict`` calls
``link``).  A one-child list is attached without the general check; a node with several
parents is counted with Kahn's algorithm, so a 7 KB file that would make 2^40 paths is refused
at once."""

from __future__ import annotations

from .fields import quote
from .limits import MAX_PATHS
from .node import Node

__all__ = ["link", "is_id"]


def is_id(v) -> bool:
    return isinstance(v, str) and bool(v)


def link(by_id: dict, specs: list, root: Node, err) -> int:
    """Attach every node's children (file order), refusing unknown ids, repeats, cycles and
    graphs whose paths would explode; linear in the size of the graph.  Returns the number of
    instances (paths from the root).  Nodes are attached as they are reached; if the file is
    refused they are all dropped anyway."""
    kid_lists: dict[str, list] = {}
    wheres: dict[str, object] = {}
    for where, node, kids in specs:
        if type(kids) is not list:
            raise err(f"{where}: 'children' must be a list of ids")
        kid_lists[node._id] = kids
        wheres[node._id] = where
    indeg = {root._id: 0}
    stack = [root._id]
    shared = False
    while stack:  # depth-first over what the root reaches: in-degrees, and attach on the way
        nid = stack.pop()
        kids = kid_lists[nid]
        if not kids:
            continue
        node = by_id[nid]
        c = by_id.get(kids[0]) if len(kids) == 1 and type(kids[0]) is str else None
        if c is not None:  # one child (a chain, a transform over its geometry): the common case
            node._children.append(c)
            c._parents.append(node)
        else:
            objs = _kids(by_id, kids, wheres[nid], err)
            node._children.extend(objs)
            for c in objs:
                c._parents.append(node)
        for k in kids:
            if k in indeg:
                indeg[k] += 1
                shared = True
            else:
                indeg[k] = 1
                stack.append(k)
    if len(indeg) < len(kid_lists):  # nodes nothing refers to: dropped, but their lists checked
        for nid, kids in kid_lists.items():
            if nid not in indeg and kids:
                _kids(by_id, kids, wheres[nid], err)
    if indeg[root._id]:
        raise err(f"the root {quote(root.name, 40)} is its own descendant (a cycle)")
    if shared:  # look for cycles and count the paths (a tree has one instance per node)
        return _check_paths(by_id, kid_lists, indeg, root, err)
    return len(indeg)


def _kids(by_id: dict, kids: list, where, err) -> list:
    """The nodes a children list names; unknown ids and repeats are refused."""
    try:
        objs = [by_id[k] for k in kids]
    except (KeyError, TypeError):  # (TypeError: an unhashable "id" such as a list)
        bad = next(k for k in kids if not (type(k) is str and k in by_id))
        raise err(f"{where}: child id {quote(bad)} is not a node in this file") from None
    if len(objs) > 1 and len(set(map(id, objs))) != len(objs):
        raise err(f"{where}: a child is listed twice")
    return objs


def _check_paths(by_id, kid_lists, indeg, root, err) -> int:
    """Kahn's algorithm over the reachable graph: a cycle leaves nodes unvisited; on the way,
    count the paths to each node (a tree, where every in-degree is 1, needs neither)."""
    indeg = dict(indeg)
    paths = {root.id: 1}
    ready, done, total = [root.id], 0, 0
    while ready:
        nid = ready.pop()
        done += 1
        p = paths[nid]
        total += p
        if p > MAX_PATHS or total > MAX_PATHS:
            what = f"node {quote(by_id[nid].name, 40)} is reached by {p:,} paths" if p > MAX_PATHS else \
                f"the scene has more than {MAX_PATHS:,} instances (paths from the root)"
            raise err(f"{what}: the limit is {MAX_PATHS:,} (a shared node under a shared node "
                      "multiplies its instances)")
        for k in kid_lists[nid]:
            paths[k] = min(paths.get(k, 0) + p, MAX_PATHS + 1)
            indeg[k] -= 1
            if not indeg[k]:
                ready.append(k)
    if done < len(indeg):
        stuck = by_id[next(k for k, v in indeg.items() if v > 0)]
        raise err(f"node {quote(stuck.name, 40)} ({quote(stuck.id, 40)}) is part of a cycle: a node "
                  "cannot be its own descendant")
    return total


