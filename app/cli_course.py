"""``frustum course`` and ``frustum traverse``: the course's console programs and Example 4's
traversal printout on the command line.

    frustum course 2|3|3a|4 [--no-notes]       print what the course's Example 2, 3, 3a or 4
                                               prints, then notes (where the course's text differs)
    frustum traverse SCENE [--order dfs-pre|dfs-post|bfs|all] [--style tree|course] [--limit N]
                                               list the nodes of any scene in traversal order

Both are Qt-free (``renderer.course_programs``, ``renderer.traversal_print``).  Bad input (an
unknown program, scene or order) prints one line and exits with status 2.
"""

from __future__ import annotations

import sys

from .cli import _one_line, _Parser, load_any

__all__ = ["cmd_course", "cmd_traverse"]


def cmd_course(argv) -> int:
    from renderer.course_programs import PROGRAMS, run

    p = _Parser(prog="frustum course",
                description="Print the output of one of the course's console programs.")
    p.add_argument("program", choices=list(PROGRAMS), help="the course's example number")
    p.add_argument("--no-notes", action="store_true", help="the program's output only")
    args = p.parse_args(argv)
    prog = run(args.program)
    print("\n".join(prog.output))
    if not args.no_notes:
        print(f"\n-- notes ({prog.title}, course {prog.section}):")
        for note in prog.notes:
            print(f"* {note}")
    return 0


def cmd_traverse(argv) -> int:
    from renderer.traversal_print import ORDERS, traversal_lines

    p = _Parser(prog="frustum traverse",
                description="List a scene's nodes depth first (pre- or post-order) or breadth first.")
    p.add_argument("scene", help="scene file, mesh file or example:KEY (example 4 is the course's graph)")
    p.add_argument("--order", default="dfs-pre", choices=[*ORDERS, "all"])
    p.add_argument("--style", default="tree", choices=["tree", "course"],
                   help="tree: numbered and indented; course: 'Updating NAME scene object'")
    p.add_argument("--limit", type=int, default=10_000, help="list at most this many visits")
    args = p.parse_args(argv)
    if args.limit < 1:
        p.error(f"--limit must be at least 1, got {args.limit}")
    try:
        scene = load_any(args.scene)
    except (ValueError, OSError) as exc:
        print(f"frustum: {_one_line(exc)}", file=sys.stderr)
        return 2
    orders = list(ORDERS) if args.order == "all" else [args.order]
    for i, order in enumerate(orders):
        if len(orders) > 1:
            print(("\n" if i else "") + f"{order}: {ORDERS[order]}")
        print("\n".join(traversal_lines(scene, order, args.style, args.limit)))
    return 0
